//! The study with sized hardware: each sized design's entry of the study document patched
//! with the sizing (`sized_study.toml`, and the optimiser's start from the sizing).

use super::{SizedDesign, SizingError, Snapped};
use crate::study::Study;
use crate::study::schema::DesignKind;

const LPM: f64 = 60e3;

/// Rounds to `digits` decimals for a readable study file.
fn r(v: f64, digits: i32) -> f64 {
    let k = 10f64.powi(digits);
    (v * k).round() / k
}

/// The study with each sized design's hardware replaced by the sizing (the catalogue choice
/// when there is one, else the classical design); it runs with `simulate` as is.
pub fn sized_study_toml(study: &Study, sized: &[SizedDesign]) -> Result<String, SizingError> {
    let mut doc = study.document.clone();
    if let Some(toml::Value::Table(meta)) = doc.get_mut("study") {
        let name = meta.get("name").and_then(|n| n.as_str()).unwrap_or("study").to_string();
        meta.insert("name".into(), toml::Value::String(format!("{name} (sized by heavecomp size)")));
        meta.insert("tasks".into(), toml::Value::Array(vec!["inspect".into(), "simulate".into()]));
    }
    if let Some(toml::Value::Table(sea)) = doc.get_mut("sea")
        && let Some(toml::Value::String(f)) = sea.get("file").cloned()
    {
        let abs = study.relative(&f);
        sea.insert("file".into(), toml::Value::String(abs.to_string_lossy().into_owned()));
    }
    let Some(toml::Value::Array(designs)) = doc.get_mut("design") else {
        return Err(SizingError::NoDesigns);
    };
    for d in designs.iter_mut() {
        let Some(t) = d.as_table_mut() else { continue };
        let name = t.get("name").and_then(|n| n.as_str()).unwrap_or_default().to_string();
        let Some(sd) = sized.iter().find(|s| s.design == name) else { continue };
        patch_design(t, sd);
    }
    toml::to_string(&doc).map_err(|e| SizingError::Serialise(e.to_string()))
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
                // the sized gas is given at mid-stroke: a precharge would give it twice
                for k in ["precharge_bar", "precharge_temperature_k", "accumulator_volume_l"] {
                    acc.remove(k);
                }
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
