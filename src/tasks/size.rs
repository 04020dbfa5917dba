//! `size`: the sizing of every design as a printed table, `sizing.json`, and `sized_study.toml`
//! (the study with the sized designs, which `simulate` runs as is).

use crate::output::{json_bytes, write_atomic};
use crate::sizing::{SizedDesign, Snapped};
use crate::study::Study;
use crate::study::schema::DesignKind;
use serde_json::{Value, json};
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
            row(&mut s, "accumulator gas model", "", a.gas_model.clone(), "", "chapter 4");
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

fn convex_json(r: &crate::sizing::convex::ConvexResult, rot: bool) -> Value {
    let mut v = json!({
        "supply_pressure_bar": r.supply_pressure_pa * 1e-5,
        "load_pressure_bar": r.load_pressure_pa * 1e-5,
        "pump_flow_lpm": r.flow_m3_s * LPM,
        "installed_power_kw": r.power_w * 1e-3,
        "valve_area_mm2": r.valve_area_m2 * 1e6,
        "active_constraints": r.active.iter().map(|(n, z)| json!({"constraint": n, "price": z})).collect::<Vec<_>>(),
        "sensitivities": r.sensitivities.iter().map(|(n, x)| json!({"parameter": n, "dlog_power_dlog_value": x})).collect::<Vec<_>>(),
    });
    if rot {
        v["motor_displacement_l_per_rad"] = json!(r.capacity * 1e3);
    } else {
        v["piston_area_m2"] = json!(r.capacity);
        v["piston_diameter_m"] = json!((4.0 * r.capacity / std::f64::consts::PI).sqrt());
    }
    v
}

/// `sizing.json`: one object per design.
pub fn to_json(sized: &[SizedDesign]) -> Value {
    Value::Array(
        sized
            .iter()
            .map(|d| {
                let c = &d.classical;
                let rot = d.kind == DesignKind::Rotational;
                let mut v = json!({
                    "design": d.design,
                    "kind": if rot { "rotational" } else { "translational" },
                    "supply_pressure_bar": c.supply_pressure_pa * 1e-5,
                    "load_pressure_bar": c.load_pressure_pa * 1e-5,
                    "pump_flow_lpm": c.flow_m3_s * LPM,
                    "pump_power_kw": c.pump_power_w * 1e-3,
                    "pump_power_at_supply_pressure_kw": c.supply_power_w * 1e-3,
                    "valve_pressure_drop_per_edge_bar": c.valve_edge_drop_pa * 1e-5,
                    "valve_area_mm2": c.valve_area_m2 * 1e6,
                    "valve_area_gradient_mm": c.area_gradient_m * 1e3,
                    "valve_rated_flow_lpm": c.valve_rated_flow_m3_s * LPM,
                    "sized_by": c.governing,
                    "design_heave": {
                        "velocity_m_s": d.heave.velocity_m_s,
                        "amplitude_m": d.heave.amplitude_m,
                        "acceleration_m_s2": d.heave.acceleration_m_s2,
                        "from_sea": [d.heave.from_sea.0, d.heave.from_sea.1, d.heave.from_sea.2],
                        "source": d.heave.source,
                    },
                    "cases": d.tensions.iter().zip(&c.cases).map(|(t, l)| json!({
                        "case": t.case,
                        "static_tension_kn": t.static_n * 1e-3,
                        "dynamic_tension_kn": t.dynamic_n * 1e-3,
                        "ratio": l.ratio,
                        "drum_diameter_m": l.drum_diameter_m,
                        "inertia_load": l.inertia,
                        "load_max": l.load_max,
                        "speed": l.speed,
                        "displacement_l_per_rad": l.displacement_m3_per_rad.map(|x| x * 1e3),
                    })).collect::<Vec<_>>(),
                    "notes": c.notes,
                    "violations": d.violations,
                });
                if rot {
                    v["load_torque_knm"] = json!(c.design_load * 1e-3);
                    v["motor_displacement_l_per_rad"] = json!(c.capacity * 1e3);
                } else {
                    v["load_force_kn"] = json!(c.design_load * 1e-3);
                    v["piston_area_m2"] = json!(c.capacity);
                    v["piston_diameter_m"] = json!(c.bore_m);
                    v["rod_diameter_m"] = json!(c.rod_m);
                    v["stroke_m"] = json!(c.stroke_m);
                }
                if let Some(a) = &c.accumulator {
                    v["gas_model"] = json!(a.gas_model);
                    v["precharge_pressure_bar"] = json!(a.precharge_pa * 1e-5);
                    v["gas_volume_l"] = json!(a.gas_volume_m3 * 1e3);
                    v["gas_volume_mid_stroke_l"] = json!(a.gas_volume_mid_m3 * 1e3);
                    v["gas_pressure_mid_bar"] = json!(a.pressure_mid_pa * 1e-5);
                    v["gas_pressure_range_bar"] = json!([a.pressure_min_pa * 1e-5, a.pressure_max_pa * 1e-5]);
                    v["passive_bore_m"] = json!(a.passive_bore_m);
                    v["load_force_total_kn"] = json!(c.cases.iter().map(|l| l.load_max).fold(0.0, f64::max) * 1e-3);
                }
                v["convex"] = match &d.convex {
                    Ok(r) => convex_json(r, rot),
                    Err(e) => json!({"infeasible": e}),
                };
                if let Some(sn) = &d.snapped {
                    v["catalogue"] = match sn {
                        Ok(sn) => {
                            let mut x = convex_json(&sn.result, rot);
                            x["bore_m"] = json!(sn.bore_m);
                            x["rod_m"] = json!(sn.rod_m);
                            x["valve_rated_flow_lpm"] = json!(sn.valve_rated_flow_m3_s.map(|q| q * LPM));
                            x["combinations_tried"] = json!(sn.tried);
                            x["combinations_feasible"] = json!(sn.feasible);
                            x
                        }
                        Err(e) => json!({"infeasible": e}),
                    };
                }
                v
            })
            .collect(),
    )
}

/// Rounds to `digits` decimals for a readable study file.
fn r(v: f64, digits: i32) -> f64 {
    let k = 10f64.powi(digits);
    (v * k).round() / k
}

/// The study with each sized design's hardware replaced by the sizing (the catalogue choice
/// when there is one, else the classical design); it runs with `simulate` as is.
pub fn sized_study_toml(study: &Study, sized: &[SizedDesign]) -> Result<String, String> {
    let mut doc = crate::study::merged_document(&study.path).map_err(|e| e.to_string())?;
    if let Some(toml::Value::Table(meta)) = doc.get_mut("study") {
        let name = meta.get("name").and_then(|n| n.as_str()).unwrap_or("study").to_string();
        meta.insert("name".into(), toml::Value::String(format!("{name} (sized by heavecomp size)")));
        meta.insert("tasks".into(), toml::Value::Array(vec!["inspect".into(), "simulate".into()]));
    }
    if let Some(toml::Value::Table(sea)) = doc.get_mut("sea")
        && let Some(toml::Value::String(f)) = sea.get("file").cloned()
    {
        let abs = study.path.parent().unwrap_or(Path::new(".")).join(f);
        sea.insert("file".into(), toml::Value::String(abs.to_string_lossy().into_owned()));
    }
    let Some(toml::Value::Array(designs)) = doc.get_mut("design") else {
        return Err("the study has no [[design]]".into());
    };
    for d in designs.iter_mut() {
        let Some(t) = d.as_table_mut() else { continue };
        let name = t.get("name").and_then(|n| n.as_str()).unwrap_or_default().to_string();
        let Some(sd) = sized.iter().find(|s| s.design == name) else { continue };
        patch_design(t, sd);
    }
    toml::to_string(&doc).map_err(|e| e.to_string())
}

fn table<'a>(t: &'a mut toml::Table, key: &str) -> &'a mut toml::Table {
    t.entry(key).or_insert_with(|| toml::Value::Table(toml::Table::new())).as_table_mut().expect("a table")
}

/// Replaces a design entry's hardware by the sizing of `sd`.
pub fn patch_design(t: &mut toml::Table, sd: &SizedDesign) {
    let c = &sd.classical;
    let snapped: Option<&Snapped> = sd.snapped.as_ref().and_then(|s| s.as_ref().ok());
    let (p_s, p_l, flow) = match snapped {
        Some(sn) => (sn.result.supply_pressure_pa, sn.result.load_pressure_pa, sn.result.flow_m3_s),
        None => (c.supply_pressure_pa, c.load_pressure_pa, c.flow_m3_s),
    };
    table(t, "supply").insert("supply_pressure_bar".into(), r(p_s * 1e-5, 1).into());
    let valve = table(t, "valve");
    for k in ["discharge_coefficient", "area_gradient_mm", "spool_stroke_mm"] {
        valve.remove(k);
    }
    // the valve passes Q_max at the design point's drop per edge (3.7)
    let dp_edge = 0.5 * (p_s - c.tank_pressure_pa - p_l);
    let (q_rated, dp_rated) = match snapped.and_then(|s| s.valve_rated_flow_m3_s) {
        Some(q) => (q, c.valve_rating_drop_pa),
        None => (flow, dp_edge),
    };
    valve.insert("rated_flow_lpm".into(), r(q_rated * LPM, 1).into());
    valve.insert("rated_pressure_drop_bar".into(), r(dp_rated * 1e-5, 2).into());
    match sd.kind {
        DesignKind::Translational => {
            let (bore, rod) = match snapped {
                Some(sn) => (sn.bore_m.unwrap_or(0.0), sn.rod_m.unwrap_or(0.0)),
                None => (c.bore_m.unwrap_or(0.0), c.rod_m.unwrap_or(0.0)),
            };
            let cyl = table(t, "cylinder");
            cyl.insert("bore_mm".into(), r(bore * 1e3, 1).into());
            cyl.insert("rod_mm".into(), r(rod * 1e3, 1).into());
            cyl.insert("stroke_m".into(), r(c.stroke_m.unwrap_or(0.0), 2).into());
            if let Some(a) = &c.accumulator {
                let acc = table(t, "accumulator");
                acc.insert("gas_volume_l".into(), r(a.gas_volume_mid_m3 * 1e3, 1).into());
                acc.insert("passive_bore_mm".into(), r(a.passive_bore_m * 1e3, 1).into());
                acc.remove("gas_pressure_mid_bar");
            }
        }
        DesignKind::Rotational => {
            let dm = snapped.map_or(c.capacity, |s| s.capacity);
            table(t, "motor").insert("displacement_l_per_rad".into(), r(dm * 1e3, 3).into());
        }
    }
}

/// Writes `sizing.json`, `sizing.txt` and `sized_study.toml` into `out`.
pub fn write(out: &Path, study: &Study, sized: &[SizedDesign]) -> Result<Vec<String>, String> {
    let io = |e: std::io::Error| format!("{}: {e}", out.display());
    write_atomic(&out.join("sizing.json"), &json_bytes(&to_json(sized))).map_err(io)?;
    write_atomic(&out.join("sizing.txt"), report_text(sized).as_bytes()).map_err(io)?;
    let toml = sized_study_toml(study, sized)?;
    let head = format!(
        "# Written by `heavecomp size` from {}: the designs' hardware is the sizing's\n# (catalogue sizes where the study gives a catalogue). Run it with `heavecomp simulate`.\n",
        study.path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default()
    );
    write_atomic(&out.join("sized_study.toml"), format!("{head}{toml}").as_bytes()).map_err(io)?;
    Ok(vec![
        format!("sizing: {}", out.join("sizing.json").display()),
        format!("sized study: {}", out.join("sized_study.toml").display()),
    ])
}
