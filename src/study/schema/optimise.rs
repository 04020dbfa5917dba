//! Study-file tables of the design optimiser: `[optimise]` and `[[variable]]`.

use crate::params;
use crate::study::params::Acts;
use crate::study::params::Check::*;
use serde::{Deserialize, Serialize};

/// What the optimiser minimises.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum OptimiseObjective {
    /// Pump energy, with the load error held to each of `error_levels` (ε-constraint).
    Energy,
    /// Load error (the `load_error` measure), with the other constraints.
    LoadError,
    /// The site's operability: the occurrence-weighted share of the `[operability]` record's
    /// hours in which the design meets every criterion (worst or weighted over the cases, per
    /// `aggregate`), judged in the frequency domain and maximised.
    Operability,
}

impl OptimiseObjective {
    /// Whether candidates are judged on the site's record rather than on the optimiser's seas.
    pub fn on_the_site(self) -> bool {
        self == OptimiseObjective::Operability
    }
}

/// Load-error measure of one run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum ErrorMeasure {
    Rms,
    /// Largest |error|.
    Peak,
}

/// How load cases are combined.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum CaseAggregate {
    /// The worst case.
    Worst,
    /// Mean weighted by `case_weights`.
    Mean,
}

params! {
    /// The design optimiser: which design, on which cases and seas, against what.
    pub struct OptimiseSpec / RawOptimise ("optimise") {
        /// Name of the design to optimise (or `designs`).
        design: String ["-"] = String::new();
        /// Several designs, each searched on its own with the `[[variable]]`s that name it (or
        /// name no design) and compared in one report: the concepts of a site design, each from
        /// catalogue parts (instead of `design`).
        designs: Vec<String> ["-"] = Vec::new(), acts Acts::Unset("design");
        /// Load cases to optimise over (default: all).
        cases: Option<Vec<String>> ["-"] = None;
        /// Weights of the cases for `mean` (default: equal).
        case_weights: Option<Vec<f64>> ["-"] = None, check Positive;
        /// Simulated time per run (default: `[simulation] duration_s`).
        duration_s: Option<f64> ["s"] = None, check AboveUpTo(0.0, 1e7);
        /// Random-phase seeds of the sea: every candidate sees the same ones.
        seeds: Vec<u64> ["-"] = vec![1u64, 2u64, 3u64];
        /// Scatter of H_s around `[sea] hs_m`, as factors.
        hs_factors: Vec<f64> ["-"] = vec![1.0], check Positive;
        /// Scatter of T_p around `[sea] tp_s`, as factors.
        tp_factors: Vec<f64> ["-"] = vec![1.0], check Positive;
        /// `energy` (ε-constraint on the load error, or on the site's operability with
        /// `min_operability`), `load-error`, or `operability` (the site's, maximised: needs an
        /// `[operability]` table).
        objective: OptimiseObjective ["-"] = OptimiseObjective::Energy;
        /// With `objective = "energy"`: the site's operability every candidate must reach, as a
        /// fraction of the `[operability]` record's hours (worst or weighted over the cases, per
        /// `aggregate`), judged in the frequency domain; the energy is then the pump energy per
        /// operating hour over the site (the operable cells' mean pump power weighted by their
        /// hours) instead of the energy per run on the optimiser's seas.
        min_operability: Option<f64> ["-"] = None, check Range(0.0, 1.0);
        /// Site designs (`objective = "operability"` or `min_operability`): how many points of
        /// the Pareto front of operability against energy — those at or above `min_operability`
        /// (the start's operability without it) — are verified, beside the start and each level's
        /// best, by the `hybrid` operability (the time domain where the frequency domain cannot
        /// decide).
        verify_front: u64 ["-"] = 3u64, check Range(0.0, 100.0);
        /// `rms` or `peak` load error of a run (mean over the seas of a case).
        load_error: ErrorMeasure ["-"] = ErrorMeasure::Rms;
        /// `worst` or `mean` over the cases.
        aggregate: CaseAggregate ["-"] = CaseAggregate::Worst;
        /// ε levels for `energy`: load-error limits as multiples of the start design's error;
        /// the first gives `best.toml`, all of them trace the Pareto front.
        error_levels: Vec<f64> ["-"] = vec![1.0], check Positive;
        /// Absolute load-error limits instead of `error_levels`.
        error_limits_m: Option<Vec<f64>> ["m"] = None, check Positive;
        /// Largest chamber pressure (absolute); default the design's relief pressure.
        max_pressure_bar: Option<f64> ["bar"] = None, check Positive;
        /// Lowest chamber pressure (cavitation, absolute).
        min_pressure_bar: f64 ["bar"] = 2.0, check NonNegative;
        /// Largest stroke used as a fraction of the cylinder stroke.
        max_stroke_fraction: f64 ["-"] = 0.95, check AboveUpTo(0.0, 1.0);
        /// Lowest supply pressure of a pumped supply (`[design.supply] kind` other than `ideal`):
        /// the power unit must hold it; unset: no limit.
        min_supply_pressure_bar: Option<f64> ["bar"] = None, check Positive;
        /// Largest pump flow (pump capacity); unset: no limit.
        max_pump_flow_lpm: Option<f64> ["L/min"] = None, check Positive;
        /// Largest ratio of the accumulator's highest gas pressure to its nameplate precharge
        /// (`accumulator.precharge_bar`), the compression ratio p₂/p₀ its type allows: 4 for a
        /// bladder accumulator (HYDAC, bladder accumulators, catalogue 3.201: p₂ ≤ 4 p₀), more for
        /// a piston accumulator; unset: no limit.
        max_precharge_ratio: Option<f64> ["-"] = None, check AboveUpTo(1.0, 100.0);
        /// Smallest damping ratio of the least-damped mode of the whole closed loop (controller,
        /// valve, actuator, cable, load, accumulator) linearised at rest; 0 admits any design
        /// that is linearly stable.
        min_loop_damping_ratio: f64 ["-"] = 0.01, check Range(-1.0, 1.0);
        /// Smallest stability margin (5.4) of the valve–actuator loop alone, 2ζ_hω_h over the
        /// loop gain K_v; 0: not a constraint.
        min_stability_margin: f64 ["-"] = 0.0, check NonNegative;
        /// Weight of a constraint violation among infeasible candidates, which all rank below
        /// every feasible one.
        penalty: f64 ["-"] = 10.0, check Positive;
        /// Particles of the swarm.
        swarm_size: u64 ["-"] = 12u64, check Range(2.0, 1000.0);
        /// Swarm iterations per level.
        swarm_iterations: u64 ["-"] = 10u64, check Range(0.0, 10000.0);
        /// Nelder–Mead iterations polishing the swarm's best, per level.
        polish_iterations: u64 ["-"] = 20u64, check Range(0.0, 10000.0);
        /// Seed of the search (the swarm's random numbers).
        search_seed: u64 ["-"] = 1u64;
        /// Further searches of every level from other search seeds (the best is kept, every
        /// evaluation journalled, and the spread of their results reported).
        restarts: u64 ["-"] = 0u64, check Range(0.0, 100.0);
        /// Start from the sizing of the design (`[design.sizing]`) instead of its own values.
        start_from_sizing: bool ["-"] = false;
        /// Robust design: run every candidate on each as-built plant of `[uncertainty]` (beside
        /// the seeds and seas) and use its `statistic` of every figure: the load error, the
        /// energy, the pressures, stroke and flow, and the least closed-loop damping of the
        /// as-built plants.
        robust: bool ["-"] = false;
        /// After a robust optimisation, as-built plants drawn afresh (seed
        /// `validation_seed`, never seen by the search) on which the robust optimum, the start
        /// design and (with `compare_nominal`) the nominal optimum are re-evaluated; 0: none.
        validation_samples: u64 ["-"] = 0u64, check Range(0.0, 10000.0);
        /// Seed of the validation draws (must differ from `[uncertainty] seed`).
        validation_seed: u64 ["-"] = 1_000_003u64;
        /// Also run the same search on the nominal plant, and validate its optimum beside the
        /// robust one.
        compare_nominal: bool ["-"] = false;
    }
}

params! {
    /// The `tune` task: each design's controller fitted by the optimiser, the hardware fixed.
    /// The `[[variable]]`s must be controller keys (`controller.*`, `controller_model.*`), set in
    /// every tuned design; the objective is the load error (the `[uncertainty]` statistic over the
    /// as-built plants when `robust`), under the pressure, cavitation, stroke and whole-loop
    /// damping constraints. Writes `tuned.toml`; the study's later tasks run the tuned designs.
    pub struct TuneSpec / RawTune ("tune") {
        /// Designs to tune (default: all).
        designs: Option<Vec<String>> ["-"] = None;
        /// Load cases to tune over (default: all).
        cases: Option<Vec<String>> ["-"] = None;
        /// Simulated time per run (default: `[simulation] duration_s`).
        duration_s: Option<f64> ["s"] = None, check AboveUpTo(0.0, 1e7);
        /// Random-phase seeds of the sea every candidate runs on.
        seeds: Vec<u64> ["-"] = vec![1u64, 2u64, 3u64];
        /// Scatter of H_s around `[sea] hs_m`, as factors.
        hs_factors: Vec<f64> ["-"] = vec![1.0], check Positive;
        /// Scatter of T_p around `[sea] tp_s`, as factors.
        tp_factors: Vec<f64> ["-"] = vec![1.0], check Positive;
        /// `load-error` (on the seas above) or `operability`: the site's, over the study's
        /// `[operability]` record, judged in the frequency domain by the hours the screening can
        /// decide (docs/optimisation.md, "Designing for the site"); the tuned and given
        /// controllers are then verified by the `hybrid` method.
        objective: OptimiseObjective ["-"] = OptimiseObjective::LoadError;
        /// `rms` or `peak` load error of a run (mean over the seas of a case).
        load_error: ErrorMeasure ["-"] = ErrorMeasure::Rms;
        /// `worst` or `mean` over the cases.
        aggregate: CaseAggregate ["-"] = CaseAggregate::Worst;
        /// Judge every candidate on the as-built plants of `[uncertainty]` by its `statistic`
        /// (default: when the study has an `[uncertainty]` table).
        robust: Option<bool> ["-"] = None;
        /// Largest chamber pressure (absolute); default the design's relief pressure.
        max_pressure_bar: Option<f64> ["bar"] = None, check Positive;
        /// Lowest chamber pressure (cavitation, absolute).
        min_pressure_bar: f64 ["bar"] = 2.0, check NonNegative;
        /// Largest stroke used as a fraction of the cylinder stroke.
        max_stroke_fraction: f64 ["-"] = 0.95, check AboveUpTo(0.0, 1.0);
        /// Smallest damping ratio of the least-damped mode of the whole closed loop linearised
        /// at rest (controller, valve, actuator, cable, load); 0 admits any linearly stable loop.
        min_loop_damping_ratio: f64 ["-"] = 0.02, check Range(-1.0, 1.0);
        /// Smallest stability margin (5.4) of the valve–actuator loop, 2ζ_hω_h/K_v; 0: none.
        min_stability_margin: f64 ["-"] = 0.0, check NonNegative;
        /// Particles of the swarm.
        swarm_size: u64 ["-"] = 10u64, check Range(2.0, 1000.0);
        /// Swarm iterations.
        swarm_iterations: u64 ["-"] = 8u64, check Range(0.0, 10000.0);
        /// Nelder–Mead iterations polishing the swarm's best.
        polish_iterations: u64 ["-"] = 20u64, check Range(0.0, 10000.0);
        /// Seed of the search.
        search_seed: u64 ["-"] = 1u64;
        /// Further searches from other search seeds (the best is kept).
        restarts: u64 ["-"] = 0u64, check Range(0.0, 100.0);
        /// As-built plants drawn afresh (never seen by the search) on which each design's tuned
        /// and given controllers are re-evaluated (robust tuning); 0: none.
        validation_samples: u64 ["-"] = 0u64, check Range(0.0, 10000.0);
        /// Seed of the validation draws (must differ from `[uncertainty] seed`).
        validation_seed: u64 ["-"] = 1_000_003u64;
        /// Keep each design with the controller it was given, as `<name>-as-given`, beside the
        /// tuned one for the later tasks and `tuned.toml`.
        keep_untuned: bool ["-"] = false;
    }
}

impl TuneSpec {
    /// The optimiser's settings that fit `design`'s controller (objective: the load error).
    pub fn optimise_spec(&self, design: &str, robust: bool) -> OptimiseSpec {
        OptimiseSpec {
            design: design.to_string(),
            designs: Vec::new(),
            cases: self.cases.clone(),
            case_weights: None,
            duration_s: self.duration_s,
            seeds: self.seeds.clone(),
            hs_factors: self.hs_factors.clone(),
            tp_factors: self.tp_factors.clone(),
            objective: self.objective,
            min_operability: None,
            verify_front: 0,
            load_error: self.load_error,
            aggregate: self.aggregate,
            error_levels: vec![1.0],
            error_limits_m: None,
            max_pressure_bar: self.max_pressure_bar,
            min_pressure_bar: self.min_pressure_bar,
            max_stroke_fraction: self.max_stroke_fraction,
            min_supply_pressure_bar: None,
            max_pump_flow_lpm: None,
            max_precharge_ratio: None,
            min_loop_damping_ratio: self.min_loop_damping_ratio,
            min_stability_margin: self.min_stability_margin,
            penalty: 10.0,
            swarm_size: self.swarm_size,
            swarm_iterations: self.swarm_iterations,
            polish_iterations: self.polish_iterations,
            search_seed: self.search_seed,
            restarts: self.restarts,
            start_from_sizing: false,
            robust,
            validation_samples: if robust { self.validation_samples } else { 0 },
            validation_seed: self.validation_seed,
            compare_nominal: false,
        }
    }
}

/// Key prefixes a `tune` variable may have: the controller's settings and its model of the plant.
pub const TUNABLE_PREFIXES: [&str; 3] = ["controller.", "controller_model.", "heave_predictor."];

/// Controller keys that are the hardware's, not the tuning's, with why: `tune` refuses them.
pub const CONTROLLER_HARDWARE_KEYS: [(&str, &str); 1] = [(
    "controller.cycle_time_s",
    "the controller's cycle time is set by its computer and bus, not chosen by tuning: fix it in the design, or search it as hardware with `optimise`",
)];

params! {
    /// A decision variable: a numeric key of the optimised design (`cylinder.bore_mm`,
    /// `controller.kp_v_per_m`, `accumulator.gas_volume_l`), of a case
    /// (`case.<name>.motor_displacement_l_per_rad`) or of the study (`sea.hs_m`).
    pub struct VariableSpec / RawVariable ("variable") {
        /// Key path.
        key: String ["-"];
        /// Lower bound (with `catalogue`: its smallest size, not given).
        min: f64 ["key's unit"], acts Acts::Unset("catalogue");
        /// Upper bound (with `catalogue`: its largest size, not given).
        max: f64 ["key's unit"], acts Acts::Unset("catalogue");
        /// Catalogue step: values are rounded to min + k·step.
        step: Option<f64> ["key's unit"] = None, check Positive, acts Acts::Unset("catalogue");
        /// Catalogue values (instead of a step): the nearest is used.
        values: Option<Vec<f64>> ["key's unit"] = None, acts Acts::All(&[Acts::Unset("step"), Acts::Unset("catalogue")]);
        /// A catalogue file of sizes (CSV, relative to the study file; instead of `min`, `max`,
        /// `step` and `values`): `#` lines naming its source, a header of keys of the key's
        /// design table in their units — the key's own field first, then the fields each size
        /// sets with it (a cylinder's `rod_mm` with its `bore_mm`) — and one row per size,
        /// increasing in the first column. The search rounds to the nearest size and, at the
        /// end, tries the neighbouring sizes of each level's best (`studies/data/catalogues/`).
        catalogue: Option<String> ["path"] = None;
        /// With `[optimise] designs`: the one design whose search this variable belongs to
        /// (default: every searched design's, each on its own).
        design: Option<String> ["-"] = None;
    }
}

/// Where a reference figure's heavecomp value comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum ReferenceSource {
    /// `summary.json` of a design on a case.
    Run,
    /// The design's object in `sizing.json`.
    Sizing,
}

params! {
    /// A figure of the specification to set beside heavecomp's in the report.
    pub struct ReferenceSpec / RawReference ("reference") {
        /// What is compared, e.g. "load error, max".
        quantity: String ["-"];
        /// The specification's figure as printed, e.g. "+0.40 m (figure 24)".
        report: String ["-"];
        /// `run` or `sizing`.
        source: ReferenceSource ["-"] = ReferenceSource::Run;
        /// Design name.
        design: String ["-"];
        /// Case name (`run`).
        case: Option<String> ["-"] = None;
        /// Key path in summary.json (`load_error_m.max`) or sizing.json (`piston_diameter_m`).
        metric: String ["-"];
        /// Multiplier on heavecomp's value (e.g. 1000 for mm).
        scale: f64 ["-"] = 1.0, check Range(-1e9, 1e9);
        /// Unit of the scaled value.
        unit: String ["-"] = "";
        /// An honest word where they differ and why.
        note: String ["-"] = "";
    }
}

params! {
    /// The frequency sweep of the `bode` task: every `[[rig]]` driven open loop by a spool sine
    /// at each frequency (figures 8 and 12).
    pub struct BodeSpec / RawBode ("bode") {
        /// Frequencies of the sweep.
        omega_rad_s: Vec<f64> ["rad/s"], check Range(0.01, 1e5);
        /// Spool command amplitude (normalised opening, small-signal).
        amplitude: f64 ["-"] = 0.05, check Range(1e-4, 1.0);
        /// Time before the fit starts.
        settle_s: f64 ["s"] = 1.5, check Range(0.0, 60.0);
        /// Periods fitted.
        periods: f64 ["-"] = 20.0, check AboveUpTo(1.0, 1000.0);
        /// RK4 step of the sweep.
        step_s: f64 ["s"] = 2e-5, check Range(1e-7, 1e-3);
    }
}

impl OptimiseSpec {
    /// The designs searched: `designs`, or the one `design`.
    pub fn searched(&self) -> Vec<String> {
        if self.designs.is_empty() { vec![self.design.clone()] } else { self.designs.clone() }
    }

    /// Whether candidates are judged on the site's record (the `[operability]` table) in the
    /// frequency domain.
    pub fn on_the_site(&self) -> bool {
        self.objective.on_the_site() || self.min_operability.is_some()
    }

    /// The optimiser's seas as a study's `[scatter]`.
    pub fn scatter(&self) -> super::tables::Scatter {
        super::tables::Scatter {
            seeds: self.seeds.clone(),
            hs_factors: self.hs_factors.clone(),
            tp_factors: self.tp_factors.clone(),
            // the vessel's own heading (a heading list is a study's `[scatter]`)
            wave_headings_deg: None,
        }
    }
}

params! {
    /// A one-key sweep (the `sweep` task): design `design` on case `case` with `key` set to
    /// each of `values` in turn, everything else as the study says. `key` is a path as a
    /// variable's (`controller.kp_v_per_m`, `controller_model.flow_gain_factor`, a study key
    /// such as `sensors.mru_latency_s`); the report plots `metric` (a number of `summary.json`)
    /// against the value, and `sweeps.csv` lists every point.
    pub struct SweepSpec / RawSweep ("sweep") {
        /// Name of the sweep (its figure and rows).
        name: String ["-"];
        /// The design swept.
        design: String ["-"];
        /// The case it runs on.
        case: String ["-"];
        /// Key path set to each value.
        key: String ["-"];
        /// Values, in the key's unit.
        values: Vec<f64> ["key's unit"];
        /// Figure of `summary.json` plotted (mean over the seas of a `[scatter]`).
        metric: String ["-"] = "load_error_m.rms";
        /// Factor on the metric in the figure and the report (1000: m shown as mm).
        metric_scale: f64 ["-"] = 1000.0, check AboveUpTo(0.0, 1e12);
        /// Axis label of the scaled metric.
        metric_label: String ["-"] = "load-error RMS (mm)";
    }
}
