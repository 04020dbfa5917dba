//! `size`: the sizing of every design as a printed table, `sizing.json`, and `sized_study.toml`
//! (the study with the sized designs, which `simulate` runs as is).

use crate::output::{json_bytes, write_atomic};
use crate::sizing::SizedDesign;
use crate::study::Study;
use crate::study::schema::DesignKind;
use std::fmt::Write as _;
use std::path::Path;

const LPM: f64 = 60e3;

/// The table printed for each design: inputs, every intermediate quantity with its equation,
/// the results, the convex sizing and the catalogue choice.
pub fn report_text(sized: &[SizedDesign]) -> String {
    let mut s = String::new();
    for d in sized {
        let c = &d.classical;
        let rot = d.kind == DesignKind::Rotational;
        let _ = writeln!(s, "== design `{}` ({}) ==", d.design, if rot { "rotational" } else { "translational" });
        let row = |s: &mut String, what: &str, sym: &str, v: String, unit: &str, eq: &str| {
            let _ = writeln!(s, "  {what:<44} {sym:<8} {v:>12} {unit:<9} {eq}");
        };
        let _ = writeln!(s, "requirements");
        let h = &d.heave;
        row(&mut s, "design heave velocity at the tip", "v", format!("{:.3}", h.velocity_m_s), "m/s", "");
        row(&mut s, "design heave amplitude", "z", format!("{:.3}", h.amplitude_m), "m", "");
        row(&mut s, "design heave acceleration", "a", format!("{:.3}", h.acceleration_m_s2), "m/s²", "");
        let _ = writeln!(s, "  ({})", h.source);
        for (t, l) in d.tensions.iter().zip(&c.cases) {
            let _ = writeln!(s, "  case `{}` at {} m:", t.case, t.depth_m);
            row(
                &mut s,
                "    static tension (load + ½ cable, buoyant)",
                "T_s",
                format!("{:.1}", t.static_n * 1e-3),
                "kN",
                "(2.6–2.7)",
            );
            row(&mut s, "    dynamic tension", "ΔT", format!("{:.1}", t.dynamic_n * 1e-3), "kN", "(2.7–2.8)");
            row(
                &mut s,
                "    ratio cable/actuator",
                "i",
                format!("{:.4}", l.ratio),
                if rot { "m" } else { "-" },
                "table 6",
            );
            if let (Some(dd), Some(j)) = (l.drum_diameter_m, l.drum_inertia_kg_m2) {
                row(&mut s, "    drum diameter", "D_dr", format!("{dd:.3}"), "m", "(2.9)");
                row(&mut s, "    drum + wound cable + motor inertia", "J", format!("{:.0}", j), "kg·m²", "(2.11)");
            }
            let (u, k) = if rot { ("kN·m", 1e-3) } else { ("kN", 1e-3) };
            let inc = if c.inertia_included { "included" } else { "not included" };
            row(&mut s, "    actuator inertia load", "", format!("{:.1}", l.inertia * k), u, inc);
            row(
                &mut s,
                "    largest actuator load",
                if rot { "T_l" } else { "F_l" },
                format!("{:.1}", l.load_max * k),
                u,
                "",
            );
            row(&mut s, "    actuator speed", "", format!("{:.4}", l.speed), if rot { "rad/s" } else { "m/s" }, "");
            if let Some(dm) = l.displacement_m3_per_rad {
                row(
                    &mut s,
                    "    variable displacement on this case",
                    "D_m",
                    format!("{:.2}", dm * 1e3),
                    "L/rad",
                    "(3.23)",
                );
            }
        }
        let _ = writeln!(s, "classical sizing");
        row(&mut s, "supply pressure", "p_s", format!("{:.1}", c.supply_pressure_pa * 1e-5), "bar", "");
        row(&mut s, "load pressure", "p_L", format!("{:.1}", c.load_pressure_pa * 1e-5), "bar", "(3.4)");
        if let Some(a) = &c.accumulator {
            row(
                &mut s,
                "accumulator gas model",
                "",
                crate::gas::GasModel::name(&a.gas_model.model()).to_string(),
                "",
                "chapter 4",
            );
            row(
                &mut s,
                "passive force at mid stroke (mean static)",
                "",
                format!("{:.1}", a.balance_force_n * 1e-3),
                "kN",
                "",
            );
            row(&mut s, "gas pressure at mid stroke", "p_mid", format!("{:.1}", a.pressure_mid_pa * 1e-5), "bar", "");
            row(&mut s, "passive bore", "", format!("{:.1}", a.passive_bore_m * 1e3), "mm", "");
            row(
                &mut s,
                "gas pressure over the stroke",
                "",
                format!("{:.1}–{:.1}", a.pressure_min_pa * 1e-5, a.pressure_max_pa * 1e-5),
                "bar",
                "(4.8), isentropic",
            );
            row(&mut s, "gas volume at mid stroke", "V_N2", format!("{:.1}", a.gas_volume_mid_m3 * 1e3), "L", "");
            row(&mut s, "accumulator gas volume", "V_0", format!("{:.1}", a.gas_volume_m3 * 1e3), "L", "");
            row(&mut s, "precharge at ambient temperature", "p_0", format!("{:.1}", a.precharge_pa * 1e-5), "bar", "");
            row(
                &mut s,
                "active push / pull",
                "",
                format!("{:.0}/{:.0}", a.active_push_n * 1e-3, a.active_pull_n * 1e-3),
                "kN",
                "",
            );
        }
        let (u, k) = if rot { ("kN·m", 1e-3) } else { ("kN", 1e-3) };
        row(
            &mut s,
            "design load on the actuator",
            if rot { "T_max" } else { "F_max" },
            format!("{:.1}", c.design_load * k),
            u,
            "",
        );
        if rot {
            row(&mut s, "motor displacement", "D_m", format!("{:.3}", c.capacity * 1e3), "L/rad", "(3.23)");
        } else {
            row(&mut s, "piston area", "A_p", format!("{:.5}", c.capacity), "m²", "(3.5)");
            row(&mut s, "bore", "D", format!("{:.1}", c.bore_m.unwrap_or(0.0) * 1e3), "mm", "");
            row(&mut s, "rod", "", format!("{:.1}", c.rod_m.unwrap_or(0.0) * 1e3), "mm", "");
            row(&mut s, "stroke (2z/i with margin)", "", format!("{:.2}", c.stroke_m.unwrap_or(0.0)), "m", "");
        }
        row(
            &mut s,
            "flow",
            "Q_max",
            format!("{:.0}", c.flow_m3_s * LPM),
            "L/min",
            if rot { "(3.24)" } else { "(3.6)" },
        );
        row(
            &mut s,
            "pressure drop per metering edge",
            "Δp",
            format!("{:.1}", c.valve_edge_drop_pa * 1e-5),
            "bar",
            "(3.7)",
        );
        row(&mut s, "valve flow area per edge", "A_v", format!("{:.1}", c.valve_area_m2 * 1e6), "mm²", "(3.8)");
        row(&mut s, "area gradient", "b", format!("{:.1}", c.area_gradient_m * 1e3), "mm", "(3.9)");
        row(
            &mut s,
            "valve rating at the catalogue Δp per edge",
            "",
            format!("{:.0}", c.valve_rated_flow_m3_s * LPM),
            "L/min",
            "",
        );
        row(&mut s, "pump flow", "Q_pump", format!("{:.0}", c.flow_m3_s * LPM), "L/min", "");
        row(
            &mut s,
            "pump power ⅔p_s·Q/η_p (report's convention)",
            "P_pump",
            format!("{:.0}", c.pump_power_w * 1e-3),
            "kW",
            "(3.1)",
        );
        row(&mut s, "pump power p_s·Q/η_p", "", format!("{:.0}", c.supply_power_w * 1e-3), "kW", "");
        let _ = writeln!(s, "  sized by: {}", c.governing);
        for n in &c.notes {
            let _ = writeln!(s, "  note: {n}");
        }
        for v in &d.violations {
            let _ = writeln!(s, "  REQUIREMENT NOT MET: {v}");
        }
        let _ = writeln!(s, "convex minimum-power sizing");
        match &d.convex {
            Ok(r) => {
                convex_rows(&mut s, r, rot);
                let _ = writeln!(s, "  active constraints (price: % power per % relaxation):");
                for (n, z) in &r.active {
                    let _ = writeln!(s, "    {n:<48} {z:>8.3}");
                }
                let _ = writeln!(s, "  sensitivities (% power per % change):");
                for (n, x) in sorted_sensitivities(&r.sensitivities) {
                    let _ = writeln!(s, "    {n:<48} {x:>+8.3}");
                }
                let _ = writeln!(s, "  {}", driver_sentence(&r.sensitivities));
            }
            Err(e) => {
                let _ = writeln!(s, "  INFEASIBLE: {e}");
            }
        }
        match &d.snapped {
            None => {}
            Some(Ok(sn)) => {
                let _ = writeln!(s, "catalogue ({} of {} combinations feasible)", sn.feasible, sn.tried);
                if let (Some(b), Some(r)) = (sn.bore_m, sn.rod_m) {
                    row(&mut s, "bore / rod", "", format!("{:.0}/{:.0}", b * 1e3, r * 1e3), "mm", "");
                } else if rot {
                    row(&mut s, "displacement", "D_m", format!("{:.2}", sn.capacity * 1e3), "L/rad", "");
                }
                if let Some(v) = sn.valve_rated_flow_m3_s {
                    row(&mut s, "valve (rated flow per edge)", "", format!("{:.0}", v * LPM), "L/min", "");
                }
                convex_rows(&mut s, &sn.result, rot);
            }
            Some(Err(e)) => {
                let _ = writeln!(s, "catalogue: {e}");
            }
        }
        match &d.hpu {
            None => {}
            Some(Ok(h)) => {
                let _ = writeln!(
                    s,
                    "power unit: peak-flow pumps | pumps for the {} flow + accumulator bank ({:.0}–{:.0} bar)",
                    h.pump_basis, h.pressure_band_bar[0], h.pressure_band_bar[1]
                );
                let two = |s: &mut String, what: &str, a: String, b: String, unit: &str| {
                    let _ = writeln!(s, "  {what:<44} {a:>12} | {b:>12} {unit}");
                };
                let (a, b) = (&h.peak_flow, &h.pump_and_accumulator);
                two(&mut s, "pump flow", format!("{:.0}", a.pump_flow_lpm), format!("{:.0}", b.pump_flow_lpm), "L/min");
                two(&mut s, "pumps of [design.pump]", format!("{}", a.pump_count), format!("{}", b.pump_count), "");
                two(
                    &mut s,
                    "shaft power at that flow (motor rating)",
                    format!("{:.0}", a.installed_shaft_kw),
                    format!("{:.0}", b.installed_shaft_kw),
                    "kW",
                );
                two(
                    &mut s,
                    "electric power at that flow",
                    format!("{:.0}", a.installed_electric_kw),
                    format!("{:.0}", b.installed_electric_kw),
                    "kW",
                );
                two(
                    &mut s,
                    "accumulator bank (gas volume, count)",
                    "-".to_string(),
                    format!("{:.0} L, {}", b.bank_volume_l, b.bank_count),
                    "",
                );
                let _ = writeln!(
                    s,
                    "  deficit: design cycle {:.1} L, sea (sequent peak) {:.1} L; mean flow over the sea {:.0} L/min",
                    h.cycle_deficit_l, h.sea_deficit_l, h.sea_mean_flow_lpm
                );
                for n in &h.notes {
                    let _ = writeln!(s, "  note: {n}");
                }
            }
            Some(Err(e)) => {
                let _ = writeln!(s, "power unit: {e}");
            }
        }
        s.push('\n');
    }
    s
}

fn convex_rows(s: &mut String, r: &crate::sizing::convex::ConvexResult, rot: bool) {
    let _ = writeln!(
        s,
        "  p_s {:.1} bar, p_L {:.1} bar, {} {}, Q {:.0} L/min, installed power p_s·Q/η_p {:.0} kW, valve area {:.1} mm²",
        r.supply_pressure_pa * 1e-5,
        r.load_pressure_pa * 1e-5,
        if rot { "D_m" } else { "A_p" },
        if rot {
            format!("{:.3} L/rad", r.capacity * 1e3)
        } else {
            format!("{:.5} m² (Ø {:.1} mm)", r.capacity, (4.0 * r.capacity / std::f64::consts::PI).sqrt() * 1e3)
        },
        r.flow_m3_s * LPM,
        r.power_w * 1e-3,
        r.valve_area_m2 * 1e6
    );
}

fn sorted_sensitivities(s: &[(String, f64)]) -> Vec<(String, f64)> {
    let mut v: Vec<(String, f64)> = s.iter().filter(|(_, x)| x.abs() > 1e-4).cloned().collect();
    v.sort_by(|a, b| b.1.abs().total_cmp(&a.1.abs()).then(a.0.cmp(&b.0)));
    v
}

/// "The pump size is driven by …" from the largest requirement sensitivity.
pub fn driver_sentence(s: &[(String, f64)]) -> String {
    let req = ["load force", "load torque", "piston speed", "shaft speed"];
    let mut v: Vec<&(String, f64)> = s.iter().filter(|(n, _)| req.contains(&n.as_str())).collect();
    v.sort_by(|a, b| b.1.abs().total_cmp(&a.1.abs()));
    let parts: Vec<String> = v.iter().map(|(n, x)| format!("+1 % {n} → {:+.2} % power", x)).collect();
    format!("the pump size is driven by: {}", parts.join(", "))
}

/// Writes `sizing.json`, `sizing.txt` and `sized_study.toml` into `out`.
pub fn write(out: &Path, study: &Study, sized: &[SizedDesign]) -> crate::Result<Vec<String>> {
    write_atomic(&out.join("sizing.json"), &json_bytes(&to_json(sized)))?;
    write_atomic(&out.join("sizing.txt"), report_text(sized).as_bytes())?;
    let toml = crate::sizing::patch::sized_study_toml(study, sized)?;
    let head = format!(
        "# Written by `heavecomp size` from {}: the designs' hardware is the sizing's\n# (catalogue sizes where the study gives a catalogue). Run it with `heavecomp simulate`.\n",
        study.file_name()
    );
    write_atomic(&out.join("sized_study.toml"), format!("{head}{toml}").as_bytes())?;
    Ok(vec![
        format!("sizing: {}", out.join("sizing.json").display()),
        format!("sized study: {}", out.join("sized_study.toml").display()),
    ])
}

/// `sizing.json` as JSON.
pub fn to_json(sized: &[SizedDesign]) -> serde_json::Value {
    serde_json::to_value(crate::sizing::summary::records(sized)).expect("plain values")
}

/// Sizes every design of the study that has a `[design.sizing]` table.
pub fn size(study: &Study) -> crate::Result<Vec<SizedDesign>> {
    if !study.designs.iter().any(|d| d.sizing.is_some()) {
        return Err(crate::Error::Invalid(format!(
            "{}: no design has a [design.sizing] table: nothing to size",
            study.path.display()
        )));
    }
    Ok(crate::sizing::size_study(study)?)
}
