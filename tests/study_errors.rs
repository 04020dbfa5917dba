//! Malformed study files: each fails before any work, with the file, the key path and what is
//! allowed, exit code 2, and no output.

mod common;
use common::Edit;

const GOOD: &str = include_str!("../studies/tms_rotational.toml");

use common::refused as check;
use std::process::Command;

#[test]
fn the_good_study_is_accepted() {
    heavecomp::study::parse(std::path::Path::new("studies/tms_rotational.toml"), GOOD).unwrap();
}

#[test]
fn unknown_key() {
    check(
        "unknown_key",
        &GOOD.edit("supply_pressure_bar = 320.0", "supply_pressure_bar = 320.0\nsupply_presure_bar = 320.0"),
        &["design[0].supply", "supply_presure_bar", "expected one of"],
    );
}

#[test]
fn wrong_unit_in_the_key() {
    check(
        "wrong_unit",
        &GOOD.edit("displacement_l_per_rad = 23.0", "displacement_cc_per_rev = 144500.0"),
        &["design[0].motor", "displacement_cc_per_rev", "displacement_l_per_rad"],
    );
}

#[test]
fn missing_value() {
    check(
        "missing_value",
        &GOOD.edit("mass_t = 30.0\n", ""),
        &["case[0](3000m-30t).load.mass_t", "missing value", "(t)"],
    );
}

#[test]
fn negative_mass() {
    check(
        "negative_mass",
        &GOOD.edit("mass_t = 30.0", "mass_t = -30.0"),
        &["case[0](3000m-30t).load.mass_t", "0.01 … 20000"],
    );
}

#[test]
fn load_pressure_at_or_above_supply() {
    check(
        "overload",
        &GOOD.edit("mass_t = 30.0", "mass_t = 60.0"),
        &["supply_pressure_bar", "static load pressure", "cannot hold the load"],
    );
}

#[test]
fn zero_stroke() {
    let t = include_str!("../studies/compare_table6.toml").edit("stroke_m = 3.0", "stroke_m = 0.0");
    check("zero_stroke", &t, &["design[0](cylinder).cylinder.stroke_m", "0.01 … 30"]);
}

#[test]
fn depth_longer_than_the_cable_on_the_drum() {
    check(
        "too_deep",
        &GOOD.edit("depth_m = 3000.0", "depth_m = 3100.0"),
        &["3100 m is longer than the 3050 m of cable on the drum"],
    );
}

#[test]
fn string_where_a_number_belongs() {
    check(
        "string_number",
        &GOOD.edit("hs_m = 1.5", "hs_m = \"1.5 m\""),
        &["sea.hs_m", "\"1.5 m\" (a text) is not a number"],
    );
}

#[test]
fn based_on_an_unknown_design() {
    check(
        "bad_base",
        &GOOD.edit("based_on = \"pd\"", "based_on = \"pid\""),
        &["design[1].based_on", "no design named `pid`"],
    );
}

#[test]
fn rod_wider_than_bore() {
    let t = include_str!("../studies/compare_table6.toml").edit("rod_mm = 130.0", "rod_mm = 200.0");
    check("rod", &t, &["cylinder.rod_mm", "does not fit"]);
}

#[test]
fn not_toml() {
    check("not_toml", "[study\nname = 1", &["not valid TOML"]);
}

#[test]
fn output_interval_shorter_than_the_step() {
    check(
        "interval",
        &GOOD.edit("output_interval_s = 0.1", "output_interval_s = 1e-5"),
        &["simulation.output_interval_s", "shorter than the step"],
    );
}

#[test]
fn spectral_sea_without_wave_height() {
    check("no_hs", &GOOD.edit("hs_m = 1.5\n", ""), &["sea.hs_m", "missing value"]);
}

#[test]
fn relief_below_supply() {
    check(
        "relief",
        &GOOD.edit("supply_pressure_bar = 320.0", "supply_pressure_bar = 320.0\nrelief_pressure_bar = 300.0"),
        &["relief_pressure_bar", "above the supply pressure"],
    );
}

#[test]
fn rotational_design_with_a_cylinder_table() {
    check(
        "mixed",
        &GOOD
            .edit("[design.drum]", "[design.cylinder]\nbore_mm = 190.0\nrod_mm = 130.0\nstroke_m = 3.0\n[design.drum]"),
        &["design[0](pd).cylinder", "has no cylinder"],
    );
}

#[test]
fn missing_mru_file() {
    let t = GOOD.edit("kind = \"jonswap\"", "kind = \"mru-file\"\nfile = \"no_such_record.csv\"");
    check("no_mru", &t, &["sea.file", "no_such_record.csv"]);
}

#[test]
fn missing_study_file() {
    let o = Command::new(env!("CARGO_BIN_EXE_heavecomp")).args(["run", "does/not/exist.toml"]).output().unwrap();
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("does/not/exist.toml"));
}

const SIZING: &str = include_str!("../studies/sizing_table6.toml");

#[test]
fn sizing_range_upside_down() {
    check(
        "sizing_range",
        &SIZING.edit("rod_ratio = 0.684\n", "rod_ratio = 0.684\nbore_range_mm = [250.0, 100.0]\n"),
        &["design[0](cylinder).sizing.bore_range_mm", "min < max"],
    );
}

#[test]
fn sizing_efficiency_above_one() {
    check(
        "sizing_efficiency",
        &SIZING.edit_once("mechanical_efficiency = 0.95", "mechanical_efficiency = 1.05"),
        &["design[0](cylinder).sizing.mechanical_efficiency", "1.05", "0.3 … 1"],
    );
}

#[test]
fn sizing_unknown_key() {
    check(
        "sizing_unknown",
        &SIZING.edit_once("volumetric_efficiency = 0.95", "volumetric_efficency = 0.95"),
        &["design[0].sizing", "volumetric_efficency", "expected one of"],
    );
}

const QUICK: &str = include_str!("../studies/optimise_quick.toml");

#[test]
fn empty_lists_of_the_optimiser_are_refused() {
    for (from, to, key) in [
        ("seeds = [11, 12]", "seeds = []", "optimise.seeds"),
        ("seeds = [11, 12]", "seeds = [11, 12]\nhs_factors = []", "optimise.hs_factors"),
        ("seeds = [11, 12]", "seeds = [11, 12]\ntp_factors = []", "optimise.tp_factors"),
        ("seeds = [11, 12]", "seeds = [11, 12]\ncases = []", "optimise.cases"),
        ("error_levels = [1.0, 3.0]", "error_levels = []", "optimise.error_levels"),
    ] {
        check("empty_list", &QUICK.edit(from, to), &[key, "is empty"]);
    }
}

#[test]
fn values_listed_twice_are_refused() {
    check("twice_seed", &QUICK.edit("seeds = [11, 12]", "seeds = [11, 11]"), &["optimise.seeds[1]", "listed twice"]);
    check(
        "twice_variable",
        &QUICK.edit("key = \"supply.supply_pressure_bar\"", "key = \"cylinder.bore_mm\""),
        &["variable[1].key", "`cylinder.bore_mm` is already a variable"],
    );
    check(
        "twice_task",
        &QUICK.edit("tasks = [\"optimise\"]", "tasks = [\"optimise\", \"optimise\"]"),
        &["study.tasks[1]", "listed twice"],
    );
    check("no_task", &QUICK.edit("tasks = [\"optimise\"]", "tasks = []"), &["study.tasks", "is empty"]);
}

#[test]
fn a_task_without_its_table_is_refused() {
    check(
        "no_bode",
        &GOOD.edit("tasks = [\"inspect\", \"simulate\"]", "tasks = [\"bode\"]"),
        &["`bode` needs a [bode] table"],
    );
    check(
        "no_optimise",
        &GOOD.edit("tasks = [\"inspect\", \"simulate\"]", "tasks = [\"optimise\"]"),
        &["`optimise` needs an [optimise] table"],
    );
    check(
        "bad_case",
        &QUICK.edit("seeds = [11, 12]", "seeds = [11, 12]\ncases = [\"lc9\"]"),
        &["optimise.cases[0]", "no case named `lc9`", "`lc1-3000m`"],
    );
}

const TABLE6: &str = include_str!("../studies/compare_table6.toml");

#[test]
fn a_typo_in_a_reference_is_an_error_naming_what_exists() {
    check(
        "ref_metric",
        &TABLE6.edit_once("metric = \"pump_energy_kwh\"", "metric = \"pump_energy_kw\""),
        &["reference[0].metric", "`pump_energy_kw` is not a figure", "`pump_energy_kwh`", "`load_error_m.rms`"],
    );
    check(
        "ref_design",
        &TABLE6.edit_once(
            "design = \"cylinder\"\ncase = \"lc1-3000m\"\nmetric",
            "design = \"cylindre\"\ncase = \"lc1-3000m\"\nmetric",
        ),
        &["reference[0].design", "no design named `cylindre`", "`motor`"],
    );
    check(
        "ref_case",
        &TABLE6.edit_once("case = \"lc1-3000m\"\nmetric", "case = \"lc3\"\nmetric"),
        &["reference[0].case", "no case named `lc3`", "`lc2-100m`"],
    );
    check(
        "ref_sizing",
        &SIZING.edit_once("metric = \"load_force_kn\"", "metric = \"load_force_n\""),
        &["metric", "`load_force_n` is not a figure", "`load_force_kn`"],
    );
}

#[test]
fn physically_meaningless_values_are_refused_at_their_own_key() {
    for (name, from, to, key, allowed) in [
        ("beta", "bulk_modulus_mpa = 1400.0", "bulk_modulus_mpa = 1e-9", "fluid.bulk_modulus_mpa", "50 … 3000"),
        ("hs", "hs_m = 1.5", "hs_m = 1e6", "sea.hs_m", "0.01 … 30"),
        ("tp", "tp_s = 8.0", "tp_s = 1e-6", "sea.tp_s", "1 … 40"),
        ("depth", "depth_m = 3000.0", "depth_m = 1e9", "case[0](3000m-30t).depth_m", "1 … 12000"),
        ("mass", "mass_t = 30.0", "mass_t = 1e9", "case[0](3000m-30t).load.mass_t", "0.01 … 20000"),
    ] {
        let text = GOOD.edit_once(from, to);
        check(name, &text, &[key, allowed]);
    }
    let t = TABLE6.edit("stroke_m = 3.0", "stroke_m = 1e-9");
    check("stroke", &t, &["cylinder.stroke_m", "0.01 … 30"]);
    let t = TABLE6.edit("sheave_ratio = 2.0", "sheave_ratio = 1e9");
    check("sheave", &t, &["cylinder.sheave_ratio", "0.1 … 20"]);
    // a combination that cannot work names the design and the case, not one key of them
    let e = heavecomp::study::parse(std::path::Path::new("x.toml"), &GOOD.edit("mass_t = 30.0", "mass_t = 60.0"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("`design[0](pd)`") && e.contains("case `3000m-30t` (60 t at 3000 m)"), "{e}");
}

#[test]
fn keys_the_sea_does_not_read_and_runs_that_write_nothing_are_refused() {
    let calm = GOOD.edit("kind = \"jonswap\"", "kind = \"calm\"");
    check(
        "calm",
        &calm,
        &[
            "sea.hs_m",
            "has no effect: it acts only when `kind` is `jonswap` or `pierson-moskowitz`, and `kind` is `calm`",
        ],
    );
    let regular = GOOD.edit("kind = \"jonswap\"", "kind = \"regular\"\namplitude_m = 1.0\nperiod_s = 8.0");
    check(
        "regular",
        &regular,
        &["sea.hs_m", "acts only when `kind` is `jonswap` or `pierson-moskowitz`, and `kind` is `regular`"],
    );
    check(
        "interval",
        &GOOD.edit("output_interval_s = 0.1", "output_interval_s = 400.0"),
        &["simulation.output_interval_s", "longer than the run"],
    );
}

#[test]
fn an_mru_record_beyond_a_vessels_motion_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let mut csv = String::from("time_s,heave_m\n");
    for i in 0..=4000 {
        csv.push_str(&format!("{},{}\n", i as f64 * 0.1, if i == 100 { 1e12 } else { 0.5 }));
    }
    std::fs::write(dir.path().join("mru.csv"), csv).unwrap();
    let text = GOOD
        .edit("kind = \"jonswap\"", "kind = \"mru-file\"\nfile = \"mru.csv\"")
        .edit("hs_m = 1.5\n", "")
        .edit("tp_s = 8.0\n", "");
    std::fs::write(dir.path().join("mru.toml"), &text).unwrap();
    let e = heavecomp::study::load(&dir.path().join("mru.toml")).unwrap_err().to_string();
    assert!(e.contains("sea.file") && e.contains("row 102") && e.contains("beyond ±50"), "{e}");
}

#[test]
fn values_outside_their_typical_range_load_with_a_warning() {
    let s = heavecomp::study::parse(std::path::Path::new("x.toml"), &GOOD.edit("hs_m = 1.5", "hs_m = 20.0")).unwrap();
    assert_eq!(s.warnings.len(), 1, "{:?}", s.warnings);
    assert_eq!(s.warnings[0].key, "sea.hs_m");
    assert!(s.warnings[0].message.contains("outside the typical range"), "{}", s.warnings[0].message);
    // and the command line prints it, then runs
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("w.toml");
    std::fs::write(&p, GOOD.edit("hs_m = 1.5", "hs_m = 20.0").edit("duration_s = 300.0", "duration_s = 1.0")).unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_heavecomp")).arg("inspect").arg(&p).output().unwrap();
    assert!(o.status.success());
    assert!(
        String::from_utf8_lossy(&o.stderr).contains("warning:")
            && String::from_utf8_lossy(&o.stderr).contains("sea.hs_m")
    );
    assert!(heavecomp::study::parse(std::path::Path::new("x.toml"), GOOD).unwrap().warnings.is_empty());
}

#[test]
fn a_huge_line_is_quoted_in_part_with_its_line_and_column() {
    let dir = tempfile::tempdir().unwrap();
    for (name, text) in [
        ("syntax", format!("[study]\nname = \"x\" {}\n", "y".repeat(5_000_000))),
        (
            "value",
            format!(
                "{}\n[simulation]\nduration_s = \"{}\"\n",
                GOOD.lines().take(3).collect::<Vec<_>>().join("\n"),
                "z".repeat(5_000_000)
            ),
        ),
    ] {
        let p = dir.path().join(format!("{name}.toml"));
        std::fs::write(&p, text).unwrap();
        let o = Command::new(env!("CARGO_BIN_EXE_heavecomp"))
            .arg("run")
            .arg(&p)
            .arg("--out")
            .arg(dir.path().join("o"))
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2));
        assert!(err.len() < 2000, "{name}: {} bytes of error", err.len());
        assert!(err.contains(&format!("{name}.toml")), "{err}");
        if name == "syntax" {
            assert!(err.contains("line 2, column 12"), "{err}");
        } else {
            assert!(err.contains("simulation.duration_s") && err.contains("characters in all"), "{err}");
        }
    }
}

/// Every shipped study's work is within the default limits without a warning, and its estimate bounds the runs
/// its tasks make: site A's operability is 5 × 2 × 63 × 3 units.
#[test]
fn the_shipped_studies_are_within_the_limits() {
    let dir = common::root().join("studies");
    let mut n = 0;
    for e in std::fs::read_dir(&dir).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_some_and(|x| x == "toml") {
            let s = heavecomp::study::load(&p).unwrap();
            heavecomp::study::budget::check_study(&s, &Default::default()).unwrap_or_else(|e| panic!("{e}"));
            // and none of them is told its values look unintended
            assert!(s.warnings.is_empty(), "{}: {:?}", p.display(), s.warning_lines());
            n += 1;
        }
    }
    assert!(n >= 20, "{n} studies");
    let site = heavecomp::study::load(&dir.join("operability_site_A.toml")).unwrap();
    let w = heavecomp::study::budget::study_work(&site);
    assert_eq!(w.runs, 1890.0);
    // 1200 s at the 10 ms output interval's largest step, or 2.5 steps per 10 ms cycle
    assert!(w.steps >= 1890.0 * 1200.0 / 0.01, "{}", w.steps);
}

#[test]
fn work_that_cannot_fit_is_refused_before_it_starts_with_the_estimate() {
    let t0 = std::time::Instant::now();
    // 1e7 s at 0.1 s: 1e8 rows, a 23 GB CSV (memory stays bounded: the table streams and the
    // rows spill)
    check("forever", &GOOD.edit("duration_s = 300.0", "duration_s = 1e7"), &["GB of timeseries.csv", "--allow-large"]);
    let tiny =
        GOOD.edit("integrator = \"dormand-prince\"", "integrator = \"rk4\"").edit("step_s = 1e-4", "step_s = 1e-7");
    check("tiny_step", &tiny, &["3.00e9 integration steps", "20.0 min", "--allow-large"]);
    // below the smallest step any hydraulic run needs: refused by its range
    let tinier = GOOD.edit("step_s = 1e-4", "step_s = 1e-9");
    check("tinier_step", &tinier, &["simulation.step_s", "1e-9 is not allowed", "1e-7 … 0.01"]);
    // a key that sets the size of a table is in the estimate: 1e-12 s aborted on a 4.8 PB
    // allocation
    check(
        "fine_surface",
        &include_str!("../studies/lowering_3000m.toml")
            .edit_once("target_length_m = 3000.0", "target_length_m = 3000.0\nsurface_table_step_s = 1e-12"),
        &["case[0].operation.surface_table_step_s", "GB", "--allow-large"],
    );
    // every key that multiplies the runs is in one estimate: 10 000 as-built plants of the
    // sensors study are 90 009 runs of a 10 ms controller
    check(
        "many_plants",
        &include_str!("../studies/tms_sensors.toml").edit("samples = 8", "samples = 10000"),
        &[
            "90009 runs",
            "integration steps in all",
            "sweep `latency-typical-mru`: 6 values × 1 seas × 10001 plants",
            "--allow-large",
        ],
    );
    check("huge_optimise", &QUICK.edit("duration_s = 60.0", "duration_s = 1e9"), &["optimise.duration_s", "≤ 1e7"]);
    assert!(t0.elapsed().as_secs() < 10, "refused, not attempted");
}

const BODE: &str = include_str!("../studies/bode_valve_actuators.toml");

#[test]
fn values_found_by_the_mutation_sweep_are_refused() {
    // TOML admits nan and inf; no study value may be one, wherever it sits
    check("nan", &GOOD.edit("mass_t = 30.0", "mass_t = nan"), &["case[0].load.mass_t", "every number must be finite"]);
    check(
        "inf_anywhere",
        &BODE.edit("inertia_kg_m2 = 0.18", "inertia_kg_m2 = 0.18\ninitial = -inf"),
        &["rig[1].load.initial", "-inf is not allowed", "finite"],
    );
    // a valve rated at 1e-12 bar made the adaptive integrator crawl for ever
    check(
        "rated_drop",
        &QUICK.edit("rated_pressure_drop_bar = 58.3", "rated_pressure_drop_bar = 1e-12"),
        &["design[0](cylinder).valve.rated_pressure_drop_bar", "1 … 500"],
    );
    // a motor rig with next to no inertia diverged at t = 0
    check(
        "weightless_rig",
        &BODE.edit("inertia_kg_m2 = 0.18", "inertia_kg_m2 = 1e-12"),
        &["rig[1](motor).load.inertia_kg_m2", "less than the 1e-4 kg·m²"],
    );
    check(
        "long_step",
        &QUICK.edit("max = 380.0\nstep = 5.0", "max = 380.0\nstep = 1e12"),
        &["variable[0].step", "longer than the range"],
    );
    check(
        "no_name",
        &GOOD.edit_once("name = \"TMS rotational", "name = \"\"\n# \"TMS rotational"),
        &["study.name", "needs a name"],
    );
    // a bode sweep that would take hours is refused with its estimate
    check(
        "bode_hours",
        &BODE.edit("settle_s = 1.5", "settle_s = 60.0").edit("step_s = 2e-5\n\n[[rig]]", "step_s = 1e-7\n\n[[rig]]"),
        &["bode", "integration steps", "--allow-large"],
    );
}

/// The TMS study with `[sensors]` table `sensors` and `controller` lines added to the first
/// design's controller.
fn with_sensors(sensors: &str, controller: &str) -> String {
    GOOD.edit("[crane]", &format!("[sensors]\n{sensors}\n\n[crane]"))
        .edit("kd_v_s_per_m = 0.3", &format!("kd_v_s_per_m = 0.3\n{controller}"))
}

#[test]
fn negative_mru_latency() {
    check(
        "negative_latency",
        &with_sensors("preset = \"typical\"\nmru_latency_s = -0.01", "cycle_time_s = 0.01"),
        &["sensors.mru_latency_s", "-0.01 is not allowed", "0 … 2"],
    );
}

#[test]
fn negative_sensor_noise() {
    check(
        "negative_noise",
        &with_sensors("preset = \"typical\"\nload_cell_noise_kn = -1.0", "cycle_time_s = 0.01"),
        &["sensors.load_cell_noise_kn", "-1 is not allowed"],
    );
    check(
        "negative_accel_noise",
        &with_sensors("preset = \"typical\"\nmru_accel_noise_ug_per_sqrt_hz = -5.0", "cycle_time_s = 0.01"),
        &["sensors.mru_accel_noise_ug_per_sqrt_hz", "-5 is not allowed"],
    );
}

#[test]
fn negative_cycle_time() {
    check(
        "negative_cycle",
        &with_sensors("preset = \"typical\"", "cycle_time_s = -0.01"),
        &["design[0](pd).controller.cycle_time_s", "-0.01 is not allowed", "0 … 1"],
    );
}

#[test]
fn real_sensors_with_a_continuous_controller() {
    // the other two designs inherit the cycle time from `pd`; `pd` itself says 0
    check(
        "continuous_with_sensors",
        &with_sensors("preset = \"typical\"", "cycle_time_s = 0.0"),
        &["design[0](pd).controller.cycle_time_s", "a controller that reads real sensors runs in cycles"],
    );
}

#[test]
fn a_sample_rate_above_what_the_simulation_can_honour() {
    // step_s 1e-3: a 5 kHz MRU samples every 2e-4 s
    check(
        "sample_rate_too_high",
        &with_sensors("preset = \"typical\"\nmru_sample_rate_hz = 5000.0", "cycle_time_s = 0.01")
            .edit("step_s = 1e-4", "step_s = 1e-3"),
        &["sensors.mru_sample_rate_hz", "shorter than the simulation step", "cannot honour it"],
    );
    // RK4 lands only on whole steps
    check(
        "cycle_not_whole_steps",
        &with_sensors("preset = \"ideal\"", "cycle_time_s = 0.00125")
            .edit("integrator = \"dormand-prince\"", "integrator = \"rk4\"")
            .edit("step_s = 1e-4", "step_s = 1e-3"),
        &["design[0](pd).controller.cycle_time_s", "not a whole number of RK4 steps"],
    );
}

#[test]
fn a_heave_filter_of_order_one() {
    check(
        "filter_order_one",
        &with_sensors("preset = \"typical\"\nmru_heave_filter_order = 1", "cycle_time_s = 0.01"),
        &["sensors.mru_heave_filter_order", "needs a high-pass of order 2 or more"],
    );
}

#[test]
fn a_controller_model_for_the_wrong_actuator() {
    check(
        "model_bore_on_a_motor",
        &GOOD.edit("kd_v_s_per_m = 0.3", "kd_v_s_per_m = 0.3\n[design.controller_model]\nbore_mm = 200.0"),
        &["design[0](pd).controller_model.bore_mm", "the design has no cylinder"],
    );
    check(
        "model_gain_zero",
        &GOOD.edit("kd_v_s_per_m = 0.3", "kd_v_s_per_m = 0.3\n[design.controller_model]\nflow_gain_factor = 0.0"),
        &["design[0](pd).controller_model.flow_gain_factor", "0 is not allowed"],
    );
}

#[test]
fn a_sweep_of_an_unknown_design_or_no_values() {
    let sweep = |body: &str| {
        GOOD.edit("tasks = [\"inspect\", \"simulate\"]", "tasks = [\"sweep\"]")
            .edit("# The specification's figures", &format!("[[sweep]]\n{body}\n\n# The specification's figures"))
    };
    check(
        "sweep_unknown_design",
        &sweep(
            "name = \"s\"\ndesign = \"nope\"\ncase = \"3000m-30t\"\nkey = \"controller.kp_v_per_m\"\nvalues = [1.0]",
        ),
        &["sweep[0].design", "no design named `nope`"],
    );
    check(
        "sweep_no_values",
        &sweep("name = \"s\"\ndesign = \"pd\"\ncase = \"3000m-30t\"\nkey = \"controller.kp_v_per_m\"\nvalues = []"),
        &["sweep[0].values", "is empty"],
    );
}

#[test]
fn tolerances_that_could_make_a_value_non_physical() {
    let with_uncertainty = |body: &str, sensors: &str| {
        with_sensors(sensors, "cycle_time_s = 0.01").edit("[crane]", &format!("[uncertainty]\n{body}\n\n[crane]"))
    };
    // a normal σ of 40 % cut at 3σ reaches a factor of −0.2: a negative mass
    check(
        "normal_tolerance_too_wide",
        &with_uncertainty("distribution = \"normal\"\nload_mass_percent = 40.0", "preset = \"typical\""),
        &["uncertainty.load_mass_percent", "zero or negative"],
    );
    // ±10 ms around a 5 ms latency would be negative
    check(
        "latency_tolerance_too_wide",
        &with_uncertainty("mru_latency_s = 0.01", "preset = \"typical\""),
        &["uncertainty.mru_latency_s", "negative latency"],
    );
    // an MRU tolerance without an MRU
    check(
        "bias_tolerance_without_mru",
        &with_uncertainty("mru_bias_ug = 100.0", "preset = \"ideal\""),
        &["uncertainty.mru_bias_ug", "no MRU is modelled"],
    );
    // a relative tolerance of 100 % or more
    check(
        "uniform_tolerance_100",
        &with_uncertainty("cable_stiffness_percent = 100.0", "preset = \"typical\""),
        &["uncertainty.cable_stiffness_percent", "100 is not allowed"],
    );
}

const SENSORS: &str = include_str!("../studies/tms_sensors.toml");

/// Combinations that can only be meant otherwise are refused with their key.
#[test]
fn impossible_combinations_are_refused_with_their_key() {
    check(
        "latency_beyond_run",
        &SENSORS
            .edit("[sensors]\npreset = \"typical\"", "[sensors]\npreset = \"typical\"\nmru_latency_s = 1.5")
            .edit("duration_s = 300.0", "duration_s = 1.0"),
        &["sensors.mru_latency_s", "not shorter than the run"],
    );
    check(
        "fractional_count",
        &SENSORS.edit(
            "[sensors]\npreset = \"typical\"",
            "[sensors]\npreset = \"typical\"\nencoder_counts_per_rev = 1000.5",
        ),
        &["sensors.encoder_counts_per_rev", "whole steps"],
    );
}

/// Legal combinations that are almost certainly unintended run (exit 0) with a named warning on
/// stderr, in every summary.json and at the top of the report.
#[test]
fn unintended_combinations_run_with_a_named_warning_everywhere() {
    let text = SENSORS
        .edit("[sensors]\npreset = \"typical\"", "[sensors]\npreset = \"typical\"\nmru_sample_rate_hz = 1.0")
        .edit("duration_s = 300.0", "duration_s = 2.0")
        .edit("tasks = [\"simulate\", \"sweep\"]", "tasks = [\"simulate\"]")
        .edit("samples = 8", "samples = 1");
    let dir = tempfile::tempdir().unwrap();
    let study = dir.path().join("slow_mru.toml");
    std::fs::write(&study, &text).unwrap();
    let out = dir.path().join("out");
    let o =
        Command::new(env!("CARGO_BIN_EXE_heavecomp")).arg("run").arg(&study).arg("--out").arg(&out).output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{err}");
    let expect = "each sample is read 100 times";
    assert!(err.contains("warning:") && err.contains("sensors.mru_sample_rate_hz") && err.contains(expect), "{err}");
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    let head: String = report.lines().take(12).collect::<Vec<_>>().join("\n");
    assert!(head.contains("## Warnings") && head.contains("`sensors.mru_sample_rate_hz`"), "{head}");
    let s = heavecomp::study::parse(&study, &text).unwrap();
    let first = &s.designs[0].head.name;
    let summary: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(out.join(first).join(&s.cases[0].spec.name).join("summary.json")).unwrap(),
    )
    .unwrap();
    let w = summary["study_warnings"].as_array().expect("study_warnings in summary.json");
    assert!(w.iter().any(|x| x.as_str().unwrap().contains(expect)), "{w:?}");

    // the same, read by the library, for the other combinations
    let warned = |text: &str, key: &str, expect: &str| {
        let s = heavecomp::study::parse(std::path::Path::new("studies/x.toml"), text).unwrap();
        assert!(
            s.warnings.iter().any(|w| w.key == key && w.message.contains(expect)),
            "{key}: {:?}",
            s.warning_lines()
        );
    };
    let zero = SENSORS
        .lines()
        .filter(|l| {
            !l.ends_with("_percent = 0.0")
                && !l.contains("_percent = ")
                && !l.starts_with("mru_bias_ug")
                && !l.starts_with("mru_latency_s")
        })
        .collect::<Vec<_>>()
        .join("\n");
    warned(&zero, "uncertainty", "every tolerance is 0");
    warned(
        &SENSORS.edit("samples = 8", "samples = 1"),
        "uncertainty.samples",
        "1 as-built plant: its mean, p90 and worst are that one plant",
    );
}

/// A sweep that could only fail at every point is refused before any work: a key that does not
/// exist or is misspelt, a boolean key, values outside the key's range, a metric the summary
/// does not hold; a table whose task the study does not run warns.
#[test]
fn sweeps_that_can_only_fail_are_refused_with_their_key() {
    let sw =
        |from: &str, to: &str| SENSORS.edit("tasks = [\"simulate\", \"sweep\"]", "tasks = [\"sweep\"]").edit(from, to);
    check(
        "sweep_misspelt",
        &sw("key = \"sensors.mru_latency_s\"", "key = \"sensors.mru_latncy_s\""),
        &["sweep[0](latency-typical-mru).values", "mru_latncy_s"],
    );
    check(
        "sweep_boolean",
        &sw("key = \"sensors.mru_latency_s\"", "key = \"controller.feedforward\""),
        &["sweep[0](latency-typical-mru).key", "holds boolean, not a number"],
    );
    check(
        "sweep_out_of_range",
        &sw("values = [0.005, 0.01, 0.02, 0.05, 0.1, 0.15]", "values = [0.005, 5.0]"),
        &["sweep[0](latency-typical-mru).values", "5 set into `sensors.mru_latency_s` is refused", "0 … 2"],
    );
    check(
        "sweep_metric",
        &sw("values = [0.005, 0.01, 0.02, 0.05, 0.1, 0.15]", "values = [0.005, 0.01]\nmetric = \"load_eror_m.rms\""),
        &["sweep[0](latency-typical-mru).metric", "`load_eror_m.rms` is not a number"],
    );
    let no_task = SENSORS.edit("tasks = [\"simulate\", \"sweep\"]", "tasks = [\"simulate\"]");
    let s = heavecomp::study::parse(std::path::Path::new("studies/x.toml"), &no_task).unwrap();
    assert!(
        s.warning_lines().iter().any(|w| w.starts_with("sweep: the study's tasks do not include `sweep`")),
        "{:?}",
        s.warning_lines()
    );
}

/// An optimiser variable whose bound is outside its key's own range is refused before any
/// candidate runs.
#[test]
fn variable_bounds_outside_the_keys_range_are_refused() {
    check(
        "variable_bound",
        &QUICK.edit("min = 260.0\nmax = 380.0", "min = 260.0\nmax = 3800.0"),
        &["variable[0].max", "3800 set into `supply.supply_pressure_bar` is refused"],
    );
}

const POWER: &str = include_str!("../studies/compare_power_unit.toml");

/// `based_on` may leave out inherited tables with `drop`: a design based on a pumped one goes
/// back to the ideal source; dropping what the base has not, or without `based_on`, is refused.
#[test]
fn based_on_drops_inherited_tables() {
    let back = format!(
        "{POWER}\n[[design]]\nname = \"bank-ideal\"\nbased_on = \"cylinder-bank\"\ndrop = [\"pump\", \"hpu_accumulator\"]\n[design.supply]\nkind = \"ideal\"\n"
    );
    let s = heavecomp::study::parse(std::path::Path::new("studies/x.toml"), &back).unwrap();
    let d = s.design("bank-ideal").unwrap();
    let ideal = s.design("cylinder-ideal").unwrap();
    assert_eq!(format!("{:?}", d.supply), format!("{:?}", ideal.supply));
    // without `drop` it is told to remove the tables it inherits
    let kept = back.replace("drop = [\"pump\", \"hpu_accumulator\"]\n", "");
    assert!(heavecomp::study::parse(std::path::Path::new("studies/x.toml"), &kept).is_err());
    check(
        "drop_missing",
        &back.replace("drop = [\"pump\", \"hpu_accumulator\"]", "drop = [\"pump\", \"hpu_accumulator\", \"sizing\"]"),
        &["design[6].drop", "`sizing` is not a table or key that `cylinder-bank` gives"],
    );
    check(
        "drop_alone",
        &POWER.replacen(
            "name = \"cylinder-peak\"\nbased_on = \"cylinder-ideal\"",
            "name = \"cylinder-peak\"\ndrop = [\"pump\"]",
            1,
        ),
        &["design[2].drop", "which this entry has not"],
    );
}

/// A sweep over a key that sets the work (here the run's duration) is estimated at each of its
/// values: a point beyond the limits is refused with the sweep and the value, before any work.
#[test]
fn a_sweep_point_beyond_the_limits_is_refused_with_its_value() {
    let text = SENSORS
        .edit("key = \"sensors.mru_latency_s\"", "key = \"simulation.duration_s\"")
        .edit("values = [0.005, 0.01, 0.02, 0.05, 0.1, 0.15]", "values = [10.0, 1e6]");
    check(
        "sweep_duration",
        &text,
        &["`sweep[0](latency-typical-mru).values`: the point simulation.duration_s = 1e6", "timeseries.csv"],
    );
    // a sweep of the duration counts the steps of each point, not the study's duration's
    let s = heavecomp::study::parse(
        std::path::Path::new("studies/x.toml"),
        &text.edit("values = [10.0, 1e6]", "values = [10.0, 3000.0]"),
    )
    .unwrap();
    let base = heavecomp::study::parse(
        std::path::Path::new("studies/x.toml"),
        &text.edit("values = [10.0, 1e6]", "values = [300.0, 300.0]"),
    )
    .unwrap();
    let sweep_steps = |s: &heavecomp::study::Study| {
        heavecomp::study::budget::study_work(s).parts.iter().find(|p| p.0.starts_with("sweep")).unwrap().2
    };
    let ratio = sweep_steps(&s) / sweep_steps(&base);
    assert!((ratio - 3010.0 / 600.0).abs() < 1e-9, "{ratio}");
}

/// Pump keys of the other kind are refused, not ignored; a bank precharged next to the set
/// pressure warns with the oil it holds.
#[test]
fn pump_keys_of_the_other_kind_are_refused_and_a_nearly_full_bank_warns() {
    check(
        "droop_on_fixed",
        &POWER.replacen(
            "kind = \"pressure-compensated\"\n[design.pump]\ncount = 3",
            "kind = \"fixed-displacement\"\n[design.pump]\ncount = 3\ndroop_bar = 6.0",
            1,
        ),
        &[
            "design[2](cylinder-peak).pump.droop_bar",
            "acts only when `supply.kind` is `pressure-compensated`, and `supply.kind` is `fixed-displacement`",
        ],
    );
    check(
        "relief_on_compensated",
        &POWER.replacen("[design.pump]\ncount = 3", "[design.pump]\ncount = 3\nrelief_override_bar = 12.0", 1),
        &["pump.relief_override_bar", "acts only when `supply.kind` is `fixed-displacement`"],
    );
    // pumps too small to raise any pressure say by how much they fall short: 3 × 1 cm³ at
    // 1480 rpm deliver 4.44 L/min (no slip at no pressure), against 3 × 2 L/min of standby
    // flow; said once, though both cases find it
    check(
        "pumps_too_small",
        &POWER.replacen("[design.pump]\ncount = 3", "[design.pump]\ncount = 3\ndisplacement_cc = 1.0", 1),
        &[
            "pump",
            "the pumps deliver 4.44 L/min",
            "short by 1.56 L/min",
            "(6.00 L/min by the compensator's standby flow)",
        ],
    );
    let text = POWER.replacen("[design.pump]\ncount = 3", "[design.pump]\ncount = 3\ndisplacement_cc = 1.0", 1);
    let e = heavecomp::study::parse(std::path::Path::new("studies/x.toml"), &text).unwrap_err();
    // (the design based on it inherits the pump and is told too)
    assert_eq!(e.errors.iter().filter(|k| k.key == "design[2](cylinder-peak).pump").count(), 1, "{e}");
    // the bank's power_limit_kw, inherited by a fixed-displacement design, can be dropped
    let fixed = format!(
        "{POWER}\n[[design]]\nname = \"bank-fixed\"\nbased_on = \"cylinder-bank\"\ndrop = [\"pump.power_limit_kw\"]\n[design.supply]\nkind = \"fixed-displacement\"\n"
    );
    heavecomp::study::parse(std::path::Path::new("studies/x.toml"), &fixed).unwrap();
    let near = POWER.replacen("precharge_bar = 279.0", "precharge_bar = 345.0", 1);
    let s = heavecomp::study::parse(std::path::Path::new("studies/x.toml"), &near).unwrap();
    assert!(
        s.warning_lines()
            .iter()
            .any(|w| w.contains("hpu_accumulator.precharge_bar") && w.contains("of its 500 L at the set pressure")),
        "{:?}",
        s.warning_lines()
    );
}

/// What can only fail: a lowering to where it starts, a least supply pressure above the set
/// pressure the optimiser cannot change.
#[test]
fn operations_and_constraints_that_can_only_fail_are_refused() {
    check(
        "lowering_to_its_start",
        &include_str!("../studies/lowering_3000m.toml")
            .edit_once("target_length_m = 3000.0", "target_length_m = 10.0")
            .edit_once("hold_lengths_m = [40.0]\nhold_times_s = [60.0]\nload_height_m", "load_height_m"),
        &["case[0](lower-10-3000m).operation.target_length_m", "would pay out nothing"],
    );
    check(
        "supply_above_set",
        &include_str!("../studies/optimise_power_unit.toml")
            .edit("min_supply_pressure_bar = 320.0", "min_supply_pressure_bar = 360.0"),
        &["optimise.min_supply_pressure_bar", "360 bar is not below the set pressure of `cylinder-bank` (350 bar"],
    );
}

/// An accumulator whose gas is less than the passive cylinder sweeps warns with what follows:
/// the pressure ratio over the stroke, or a gas compressed to nothing before the stroke's end.
#[test]
fn an_accumulator_smaller_than_its_passive_cylinder_warns() {
    let fig17 = include_str!("../studies/accumulator_fig17.toml");
    let warnings =
        |text: &str| heavecomp::study::parse(std::path::Path::new("studies/x.toml"), text).unwrap().warning_lines();
    // 130 mm × 3 m sweeps 39.8 L; the shipped 200 L is 5 × that and does not warn
    assert!(warnings(fig17).is_empty(), "{:?}", warnings(fig17));
    let tiny = warnings(&fig17.replacen("gas_volume_l = 200.0", "gas_volume_l = 0.1", 1));
    assert!(
        tiny.iter().any(|w| w.contains("accumulator.gas_volume_l")
            && w.contains("0.1 L of gas at mid-stroke against the 39.8 L")
            && w.contains("compressed to nothing")),
        "{tiny:?}"
    );
    // 30 L: ((30 + 19.9)/(30 − 19.9))^1.4 = 9.38
    let small = warnings(&fig17.replacen("gas_volume_l = 200.0", "gas_volume_l = 30.0", 1));
    assert!(small.iter().any(|w| w.contains("changes 9.4-fold")), "{small:?}");
    let ok = warnings(&fig17.replacen("gas_volume_l = 200.0", "gas_volume_l = 40.0", 1));
    assert!(ok.is_empty(), "{ok:?}");
    // given by its precharge: the accumulator's size bounds the gas
    let by_precharge =
        warnings(&fig17.replacen("gas_volume_l = 200.0", "precharge_bar = 50.0\naccumulator_volume_l = 20.0", 1));
    assert!(by_precharge.iter().any(|w| w.contains("accumulator.accumulator_volume_l")), "{by_precharge:?}");
}

/// A value of the wrong type is said in the study file's words: what was given, what the key
/// takes, and for a key that takes a name, every name (not the deserializer's "unit variant").
#[test]
fn a_value_of_the_wrong_type_says_what_was_given_and_what_is_taken() {
    check(
        "preset_integer",
        &SENSORS.edit("[sensors]\npreset = \"typical\"", "[sensors]\npreset = 3"),
        &["sensors.preset", "`3` (an integer) is not a name: expected `ideal` or `typical`"],
    );
    check(
        "distribution_list",
        &SENSORS.edit("distribution = \"uniform\"", "distribution = [\"uniform\"]"),
        &["uncertainty.distribution", "a list of 1 item(s) is not a name: expected `uniform` or `normal`"],
    );
    check(
        "samples_fraction",
        &SENSORS.edit("samples = 8", "samples = 8.5"),
        &["uncertainty.samples", "`8.5` (a number with a fraction) is not a whole number, 0 or more"],
    );
    check(
        "latency_boolean",
        &SENSORS.edit("[sensors]\npreset = \"typical\"", "[sensors]\npreset = \"typical\"\nmru_latency_s = true"),
        &["sensors.mru_latency_s", "`true` (a true/false value) is not a number"],
    );
    check(
        "tasks_text",
        &SENSORS.edit("tasks = [\"simulate\", \"sweep\"]", "tasks = \"simulate\""),
        &["study.tasks", "is not a list in brackets"],
    );
}

/// The heave predictor trains before t = 0 on twice its memory: the work estimate counts that
/// training, and a memory beyond an hour (longer than a sea state holds) warns (issue 36: a
/// long memory at a high order trained for minutes that no estimate announced).
#[test]
fn the_predictors_training_is_in_the_work_estimate() {
    let text = std::fs::read_to_string(common::root().join("studies/tms_tuned.toml")).unwrap();
    let with = |memory_s: f64| {
        let t = text
            .edit("tasks = [\"tune\", \"simulate\", \"sweep\"]", "tasks = [\"simulate\"]")
            .edit(
                "based_on = \"pd-ff-tension\"\n[design.controller]",
                &format!("based_on = \"pd-ff-tension\"\n[design.heave_predictor]\nhorizon_s = 0.1\norder = 32\nmemory_s = {memory_s:?}\n[design.controller]"),
            );
        heavecomp::study::parse(&common::root().join("studies/_predictor.toml"), &t).unwrap_or_else(|e| panic!("{e}"))
    };
    let (short, long) = (with(300.0), with(1e5));
    let (a, b) =
        (heavecomp::study::budget::study_work(&short).steps, heavecomp::study::budget::study_work(&long).steps);
    // 2 × (1e5 − 300) s / 0.25 s samples more, at 32²/1500 + components/100 steps each, per run
    // of the predicting design
    let runs_of_tuned = heavecomp::study::budget::study_work(&long).runs / 2.0;
    let components = long.sea.as_ref().unwrap().components as f64;
    let extra = (2.0 * (1e5 - 300.0) / 0.25) * (32.0f64.powi(2) / 1500.0 + components / 100.0) * runs_of_tuned;
    assert!(((b - a) / extra - 1.0).abs() < 1e-6, "{a} → {b}, expected {extra} more");
    assert!(long.warning_lines().iter().any(|w| w.contains("memory_s")), "{:?}", long.warning_lines());
    assert!(!short.warning_lines().iter().any(|w| w.contains("memory_s")));
}
