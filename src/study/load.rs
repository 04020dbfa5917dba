//! Reading a study file: TOML → `based_on` merge → typed raw tables (unknown keys rejected with
//! their path) → resolved values (defaults, ranges) → cross-checks. Every failure names the file
//! and the key path, and happens before any work.

use super::params::KeyError;
use super::schema::*;
use std::fmt;
use std::path::{Path, PathBuf};

/// A study that failed to load.
#[derive(Debug, Clone, PartialEq)]
pub struct StudyError {
    pub file: PathBuf,
    pub errors: Vec<KeyError>,
}

impl fmt::Display for StudyError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, e) in self.errors.iter().enumerate() {
            if i > 0 {
                writeln!(f)?;
            }
            if e.key.is_empty() {
                write!(f, "{}: {}", self.file.display(), e.message)?;
            } else {
                write!(f, "{}: `{}`: {}", self.file.display(), e.key, e.message)?;
            }
        }
        Ok(())
    }
}

impl std::error::Error for StudyError {}

/// A resolved design.
#[derive(Debug, Clone, PartialEq)]
pub struct Design {
    pub head: DesignHead,
    pub supply: SupplySpec,
    pub fluid: FluidSpec,
    pub valve: ValveSpec,
    pub cylinder: Option<CylinderSpec>,
    pub motor: Option<MotorSpec>,
    pub drum: Option<DrumSpec>,
    pub controller: ControllerSpec,
}

/// A resolved load case.
#[derive(Debug, Clone, PartialEq)]
pub struct Case {
    pub spec: CaseSpec,
    pub load: LoadSpec,
    pub cable: CableSpec,
}

/// A resolved rig.
#[derive(Debug, Clone, PartialEq)]
pub struct RigDef {
    pub head: RigHead,
    pub supply: SupplySpec,
    pub fluid: FluidSpec,
    pub valve: ValveSpec,
    pub cylinder: Option<CylinderSpec>,
    pub motor: Option<MotorSpec>,
    pub load: RigLoadSpec,
    pub control: RigControlSpec,
}

/// A loaded, checked study.
#[derive(Debug, Clone)]
pub struct Study {
    pub path: PathBuf,
    /// File stem, the default output folder name.
    pub stem: String,
    pub meta: StudyMeta,
    pub simulation: Simulation,
    pub sea: Option<Sea>,
    pub crane: CraneSpec,
    pub designs: Vec<Design>,
    pub cases: Vec<Case>,
    pub rigs: Vec<RigDef>,
    /// The MRU record, read during checking when the sea is `mru-file`.
    pub mru: Option<crate::sea::MruRecord>,
}

/// Merges `based_on` entries of the arrays `design`, `case` and `rig`: an entry starts from a
/// copy of the named entry (itself merged first) and its own keys override, table by table.
fn merge_based_on(doc: &mut toml::Table) -> Result<(), KeyError> {
    for array in ["design", "case", "rig"] {
        let Some(toml::Value::Array(items)) = doc.get(array).cloned() else {
            continue;
        };
        let names: Vec<Option<String>> = items
            .iter()
            .map(|v| v.get("name").and_then(|n| n.as_str()).map(String::from))
            .collect();
        let mut done: Vec<Option<toml::Value>> = vec![None; items.len()];
        fn resolve(
            i: usize,
            items: &[toml::Value],
            names: &[Option<String>],
            done: &mut Vec<Option<toml::Value>>,
            depth: usize,
            array: &str,
        ) -> Result<toml::Value, KeyError> {
            if let Some(v) = &done[i] {
                return Ok(v.clone());
            }
            let mut own = items[i].clone();
            let base = own.as_table_mut().and_then(|t| t.remove("based_on"));
            let merged = match base {
                None => own,
                Some(b) => {
                    let key = format!("{array}[{i}].based_on");
                    let b = b
                        .as_str()
                        .ok_or_else(|| KeyError::new(&key, "must be the name of another entry"))?;
                    let j = names
                        .iter()
                        .position(|n| n.as_deref() == Some(b))
                        .ok_or_else(|| {
                            let known: Vec<&str> =
                                names.iter().flatten().map(|s| s.as_str()).collect();
                            KeyError::new(
                                &key,
                                format!("no {array} named `{b}`; known: {}", known.join(", ")),
                            )
                        })?;
                    if depth > items.len() || j == i {
                        return Err(KeyError::new(&key, "`based_on` chain is circular"));
                    }
                    let mut base = resolve(j, items, names, done, depth + 1, array)?;
                    deep_merge(&mut base, own);
                    base
                }
            };
            done[i] = Some(merged.clone());
            Ok(merged)
        }
        let mut out = Vec::with_capacity(items.len());
        for i in 0..items.len() {
            out.push(resolve(i, &items, &names, &mut done, 0, array)?);
        }
        doc.insert(array.into(), toml::Value::Array(out));
    }
    Ok(())
}

fn deep_merge(base: &mut toml::Value, over: toml::Value) {
    match (base, over) {
        (toml::Value::Table(b), toml::Value::Table(o)) => {
            for (k, v) in o {
                match b.get_mut(&k) {
                    Some(bv) if bv.is_table() && v.is_table() => deep_merge(bv, v),
                    _ => {
                        b.insert(k, v);
                    }
                }
            }
        }
        (b, o) => *b = o,
    }
}

/// Reads and checks a study file.
pub fn load(path: &Path) -> Result<Study, StudyError> {
    let fail = |key: &str, msg: String| StudyError {
        file: path.to_path_buf(),
        errors: vec![KeyError::new(key, msg)],
    };
    let text = std::fs::read_to_string(path)
        .map_err(|e| fail("", format!("cannot read study file: {e}")))?;
    parse(path, &text)
}

/// Parses and checks study text; `path` names the file in errors and anchors relative paths.
pub fn parse(path: &Path, text: &str) -> Result<Study, StudyError> {
    let file = path.to_path_buf();
    let fail = |key: String, msg: String| StudyError {
        file: file.clone(),
        errors: vec![KeyError::new(key, msg)],
    };
    let mut doc: toml::Table = toml::from_str(text).map_err(|e| {
        fail(
            String::new(),
            format!("not valid TOML: {}", e.to_string().trim()),
        )
    })?;
    merge_based_on(&mut doc).map_err(|e| StudyError {
        file: file.clone(),
        errors: vec![e],
    })?;
    let raw: RawStudy = serde_path_to_error::deserialize(toml::Value::Table(doc)).map_err(|e| {
        let key = e.path().to_string();
        let msg = e.into_inner().to_string();
        fail(
            if key == "." { String::new() } else { key },
            msg.trim().to_string(),
        )
    })?;
    let mut errs = Vec::new();
    let study = resolve(path, &raw, &mut errs);
    match study {
        Some(s) if errs.is_empty() => Ok(s),
        _ => Err(StudyError { file, errors: errs }),
    }
}

fn need<'a, T>(v: &'a Option<T>, key: &str, errs: &mut Vec<KeyError>) -> Option<&'a T> {
    if v.is_none() {
        errs.push(KeyError::new(key, "missing table"));
    }
    v.as_ref()
}

fn ok<T>(r: Result<T, KeyError>, errs: &mut Vec<KeyError>) -> Option<T> {
    r.map_err(|e| errs.push(e)).ok()
}

fn label(array: &str, i: usize, name: &Option<String>) -> String {
    match name {
        Some(n) => format!("{array}[{i}]({n})"),
        None => format!("{array}[{i}]"),
    }
}

fn check_name(key: &str, name: &str, errs: &mut Vec<KeyError>) {
    if name.is_empty()
        || name.contains(['/', '\\'])
        || name == "."
        || name == ".."
        || name.starts_with('.')
    {
        errs.push(KeyError::new(
            key,
            format!("`{name}` cannot name an output folder (no slashes, no leading dot)"),
        ));
    }
}

fn resolve(path: &Path, raw: &RawStudy, errs: &mut Vec<KeyError>) -> Option<Study> {
    let meta = need(&raw.study, "study", errs).and_then(|m| ok(m.resolve("study"), errs));
    let simulation =
        need(&raw.simulation, "simulation", errs).and_then(|s| ok(s.resolve("simulation"), errs));
    let crane = ok(raw.crane.clone().unwrap_or_default().resolve("crane"), errs);
    let sea = raw.sea.as_ref().and_then(|s| ok(s.resolve("sea"), errs));
    let study_cable = raw
        .cable
        .as_ref()
        .and_then(|c| ok(c.resolve("cable"), errs));

    let mut designs = Vec::new();
    for (i, d) in raw.design.iter().enumerate() {
        let p = label("design", i, &d.name);
        let head = ok(
            RawDesignHead {
                name: d.name.clone(),
                kind: d.kind,
            }
            .resolve(&p),
            errs,
        );
        let supply = need(&d.supply, &format!("{p}.supply"), errs)
            .and_then(|s| ok(s.resolve(&format!("{p}.supply")), errs));
        let fluid = ok(
            d.fluid
                .clone()
                .unwrap_or_default()
                .resolve(&format!("{p}.fluid")),
            errs,
        );
        let valve = need(&d.valve, &format!("{p}.valve"), errs)
            .and_then(|v| ok(v.resolve(&format!("{p}.valve")), errs));
        let controller = need(&d.controller, &format!("{p}.controller"), errs)
            .and_then(|c| ok(c.resolve(&format!("{p}.controller")), errs));
        let cylinder = d
            .cylinder
            .as_ref()
            .and_then(|c| ok(c.resolve(&format!("{p}.cylinder")), errs));
        let motor = d
            .motor
            .as_ref()
            .and_then(|m| ok(m.resolve(&format!("{p}.motor")), errs));
        let drum = d
            .drum
            .as_ref()
            .and_then(|m| ok(m.resolve(&format!("{p}.drum")), errs));
        if let Some(h) = &head {
            check_name(&format!("{p}.name"), &h.name, errs);
            match h.kind {
                DesignKind::Translational => {
                    if d.cylinder.is_none() {
                        errs.push(KeyError::new(
                            format!("{p}.cylinder"),
                            "a translational design needs a [design.cylinder] table",
                        ));
                    }
                    if d.motor.is_some() {
                        errs.push(KeyError::new(format!("{p}.motor"), "a translational design has no motor; remove the table or use kind = \"rotational\""));
                    }
                }
                DesignKind::Rotational => {
                    if d.motor.is_none() {
                        errs.push(KeyError::new(
                            format!("{p}.motor"),
                            "a rotational design needs a [design.motor] table",
                        ));
                    }
                    if d.drum.is_none() {
                        errs.push(KeyError::new(
                            format!("{p}.drum"),
                            "a rotational design needs a [design.drum] table",
                        ));
                    }
                    if d.cylinder.is_some() {
                        errs.push(KeyError::new(format!("{p}.cylinder"), "a rotational design has no cylinder; remove the table or use kind = \"translational\""));
                    }
                }
            }
        }
        if let Some(v) = &valve {
            check_valve(&format!("{p}.valve"), v, errs);
        }
        if let Some(c) = &cylinder {
            check_cylinder(&format!("{p}.cylinder"), c, errs);
        }
        if let (Some(s), Some(_)) = (&supply, &head) {
            check_supply(&format!("{p}.supply"), s, errs);
        }
        if let (Some(head), Some(supply), Some(fluid), Some(valve), Some(controller)) =
            (head, supply, fluid, valve, controller)
        {
            designs.push(Design {
                head,
                supply,
                fluid,
                valve,
                cylinder,
                motor,
                drum,
                controller,
            });
        }
    }

    let mut cases = Vec::new();
    for (i, c) in raw.case.iter().enumerate() {
        let p = label("case", i, &c.name);
        let spec = ok(
            RawCaseHead {
                name: c.name.clone(),
                depth_m: c.depth_m,
            }
            .resolve(&p),
            errs,
        );
        let load = need(&c.load, &format!("{p}.load"), errs)
            .and_then(|l| ok(l.resolve(&format!("{p}.load")), errs));
        let cable = match (&c.cable, &study_cable) {
            (Some(cc), _) => ok(cc.resolve(&format!("{p}.cable")), errs),
            (None, Some(sc)) => Some(sc.clone()),
            (None, None) => {
                if raw.cable.is_none() {
                    errs.push(KeyError::new(
                        format!("{p}.cable"),
                        "no cable: give [cable] for the study or [case.cable]",
                    ));
                }
                None
            }
        };
        if let Some(s) = &spec {
            check_name(&format!("{p}.name"), &s.name, errs);
        }
        if let (Some(spec), Some(load), Some(cable)) = (spec, load, cable) {
            cases.push(Case { spec, load, cable });
        }
    }

    let mut rigs = Vec::new();
    for (i, r) in raw.rig.iter().enumerate() {
        let p = label("rig", i, &r.name);
        let head = ok(
            RawRigHead {
                name: r.name.clone(),
                kind: r.kind,
                duration_s: Some(r.duration_s),
                initial_pressure_bar: Some(r.initial_pressure_bar.clone()),
            }
            .resolve(&p),
            errs,
        );
        let supply = need(&r.supply, &format!("{p}.supply"), errs)
            .and_then(|s| ok(s.resolve(&format!("{p}.supply")), errs));
        let fluid = ok(
            r.fluid
                .clone()
                .unwrap_or_default()
                .resolve(&format!("{p}.fluid")),
            errs,
        );
        let valve = need(&r.valve, &format!("{p}.valve"), errs)
            .and_then(|v| ok(v.resolve(&format!("{p}.valve")), errs));
        let load = ok(
            r.load
                .clone()
                .unwrap_or_default()
                .resolve(&format!("{p}.load")),
            errs,
        );
        let control = need(&r.control, &format!("{p}.control"), errs)
            .and_then(|c| ok(c.resolve(&format!("{p}.control")), errs));
        let cylinder = r
            .cylinder
            .as_ref()
            .and_then(|c| ok(c.resolve(&format!("{p}.cylinder")), errs));
        let motor = r
            .motor
            .as_ref()
            .and_then(|m| ok(m.resolve(&format!("{p}.motor")), errs));
        if let Some(h) = &head {
            check_name(&format!("{p}.name"), &h.name, errs);
            let (need_t, other_t) = match h.kind {
                RigKind::Cylinder => ("cylinder", "motor"),
                RigKind::Motor => ("motor", "cylinder"),
            };
            let (has_need, has_other) = match h.kind {
                RigKind::Cylinder => (r.cylinder.is_some(), r.motor.is_some()),
                RigKind::Motor => (r.motor.is_some(), r.cylinder.is_some()),
            };
            if !has_need {
                errs.push(KeyError::new(
                    format!("{p}.{need_t}"),
                    format!("a {need_t} rig needs a [rig.{need_t}] table"),
                ));
            }
            if has_other {
                errs.push(KeyError::new(
                    format!("{p}.{other_t}"),
                    format!("a {need_t} rig has no {other_t}"),
                ));
            }
            if let Some(l) = &r.load {
                let wrong: &[(&str, Option<f64>)] = match h.kind {
                    RigKind::Cylinder => &[
                        ("inertia_kg_m2", l.inertia_kg_m2),
                        ("damping_n_m_s_per_rad", l.damping_n_m_s_per_rad),
                        ("stiffness_n_m_per_rad", l.stiffness_n_m_per_rad),
                        ("torque_n_m", l.torque_n_m),
                    ],
                    RigKind::Motor => &[
                        ("mass_kg", l.mass_kg),
                        ("damping_n_s_per_m", l.damping_n_s_per_m),
                        ("stiffness_n_per_m", l.stiffness_n_per_m),
                        ("force_n", l.force_n),
                    ],
                };
                for (k, v) in wrong {
                    if v.is_some() {
                        errs.push(KeyError::new(
                            format!("{p}.load.{k}"),
                            format!("does not apply to a {need_t} rig"),
                        ));
                    }
                }
            }
            if let Some(ip) = &h.initial_pressure_bar
                && (ip.len() != 2 || ip.iter().any(|v| !(v.is_finite() && *v > 0.0)))
            {
                errs.push(KeyError::new(
                    format!("{p}.initial_pressure_bar"),
                    "needs two absolute pressures > 0, [p1, p2]",
                ));
            }
        }
        if let Some(v) = &valve {
            check_valve(&format!("{p}.valve"), v, errs);
        }
        if let Some(c) = &cylinder {
            check_cylinder(&format!("{p}.cylinder"), c, errs);
        }
        if let Some(s) = &supply {
            check_supply(&format!("{p}.supply"), s, errs);
        }
        if let (Some(head), Some(supply), Some(fluid), Some(valve), Some(load), Some(control)) =
            (head, supply, fluid, valve, load, control)
        {
            rigs.push(RigDef {
                head,
                supply,
                fluid,
                valve,
                cylinder,
                motor,
                load,
                control,
            });
        }
    }

    // unique names
    for (what, names) in [
        (
            "design",
            designs
                .iter()
                .map(|d| d.head.name.clone())
                .collect::<Vec<_>>(),
        ),
        ("case", cases.iter().map(|c| c.spec.name.clone()).collect()),
        ("rig", rigs.iter().map(|r| r.head.name.clone()).collect()),
    ] {
        for (i, n) in names.iter().enumerate() {
            if names[..i].contains(n) {
                errs.push(KeyError::new(
                    format!("{what}[{i}].name"),
                    format!("`{n}` is used twice"),
                ));
            }
        }
    }
    if raw.design.is_empty() && raw.rig.is_empty() {
        errs.push(KeyError::new(
            "design",
            "the study has no [[design]] and no [[rig]]: nothing to run",
        ));
    }
    if !raw.design.is_empty() {
        if raw.case.is_empty() {
            errs.push(KeyError::new("case", "designs need at least one [[case]]"));
        }
        if raw.sea.is_none() {
            errs.push(KeyError::new(
                "sea",
                "designs need a [sea] table (use kind = \"calm\" for none)",
            ));
        }
    }
    let mut mru = None;
    if let (Some(sea), Some(sim)) = (&sea, &simulation) {
        mru = check_sea(path, sea, sim, errs);
    }
    if let Some(sim) = &simulation {
        if sim.output_interval_s < sim.step_s {
            errs.push(KeyError::new(
                "simulation.output_interval_s",
                format!(
                    "{} s is shorter than the step {} s",
                    sim.output_interval_s, sim.step_s
                ),
            ));
        }
        if sim.duration_s < sim.step_s {
            errs.push(KeyError::new(
                "simulation.duration_s",
                "shorter than one step",
            ));
        }
    }
    for (di, d) in designs.iter().enumerate() {
        for c in &cases {
            check_design_case(di, d, c, errs);
        }
    }
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "study".into());
    Some(Study {
        path: path.to_path_buf(),
        stem,
        meta: meta?,
        simulation: simulation?,
        sea,
        crane: crane?,
        designs,
        cases,
        rigs,
        mru,
    })
}

fn check_supply(p: &str, s: &SupplySpec, errs: &mut Vec<KeyError>) {
    if s.tank_pressure_bar >= s.supply_pressure_bar {
        errs.push(KeyError::new(
            format!("{p}.tank_pressure_bar"),
            "must be below the supply pressure",
        ));
    }
    if let Some(r) = s.relief_pressure_bar
        && r <= s.supply_pressure_bar
    {
        errs.push(KeyError::new(
            format!("{p}.relief_pressure_bar"),
            format!(
                "{r} bar must be above the supply pressure {} bar",
                s.supply_pressure_bar
            ),
        ));
    }
}

fn check_valve(p: &str, v: &ValveSpec, errs: &mut Vec<KeyError>) {
    let rating = v.rated_flow_lpm.is_some() || v.rated_pressure_drop_bar.is_some();
    let geometry = v.discharge_coefficient.is_some()
        || v.area_gradient_mm.is_some()
        || v.spool_stroke_mm.is_some();
    if rating && geometry {
        errs.push(KeyError::new(p, "give either the rating (rated_flow_lpm, rated_pressure_drop_bar) or the geometry (discharge_coefficient, area_gradient_mm, spool_stroke_mm), not both"));
    } else if rating {
        if v.rated_flow_lpm.is_none() || v.rated_pressure_drop_bar.is_none() {
            errs.push(KeyError::new(
                p,
                "the rating needs both rated_flow_lpm and rated_pressure_drop_bar",
            ));
        }
    } else if geometry {
        if v.discharge_coefficient.is_none()
            || v.area_gradient_mm.is_none()
            || v.spool_stroke_mm.is_none()
        {
            errs.push(KeyError::new(
                p,
                "the geometry needs discharge_coefficient, area_gradient_mm and spool_stroke_mm",
            ));
        }
    } else {
        errs.push(KeyError::new(
            format!("{p}.rated_flow_lpm"),
            "missing value: give the valve rating or its geometry",
        ));
    }
}

fn check_cylinder(p: &str, c: &CylinderSpec, errs: &mut Vec<KeyError>) {
    if c.rod_mm >= c.bore_mm {
        errs.push(KeyError::new(
            format!("{p}.rod_mm"),
            format!("{} mm rod does not fit a {} mm bore", c.rod_mm, c.bore_mm),
        ));
    }
    if let Some(r2) = c.second_rod_mm
        && r2 >= c.bore_mm
    {
        errs.push(KeyError::new(
            format!("{p}.second_rod_mm"),
            "does not fit the bore",
        ));
    }
}

fn check_sea(
    path: &Path,
    sea: &Sea,
    sim: &Simulation,
    errs: &mut Vec<KeyError>,
) -> Option<crate::sea::MruRecord> {
    match sea.kind {
        SeaKind::Jonswap | SeaKind::PiersonMoskowitz => {
            for (k, v) in [("hs_m", sea.hs_m), ("tp_s", sea.tp_s)] {
                if v.is_none() {
                    errs.push(KeyError::new(
                        format!("sea.{k}"),
                        "missing value: a spectral sea needs hs_m and tp_s",
                    ));
                }
            }
            if let (Some(lo), Some(hi)) = (sea.omega_min_rad_s, sea.omega_max_rad_s)
                && lo >= hi
            {
                errs.push(KeyError::new(
                    "sea.omega_max_rad_s",
                    "must be above omega_min_rad_s",
                ));
            }
        }
        SeaKind::Regular => {
            for (k, v) in [("amplitude_m", sea.amplitude_m), ("period_s", sea.period_s)] {
                if v.is_none() {
                    errs.push(KeyError::new(
                        format!("sea.{k}"),
                        "missing value: a regular sea needs amplitude_m and period_s",
                    ));
                }
            }
        }
        SeaKind::MruFile => match &sea.file {
            None => errs.push(KeyError::new(
                "sea.file",
                "missing value: path of the MRU record",
            )),
            Some(f) => {
                let p = path.parent().unwrap_or(Path::new(".")).join(f);
                match crate::sea::MruRecord::read(&p) {
                    Err(e) => errs.push(KeyError::new("sea.file", e)),
                    Ok(r) => {
                        if r.end_time_s() < sim.duration_s {
                            errs.push(KeyError::new(
                                "sea.file",
                                format!(
                                    "the record ends at {} s, before the simulated {} s",
                                    r.end_time_s(),
                                    sim.duration_s
                                ),
                            ));
                        }
                        return Some(r);
                    }
                }
            }
        },
        SeaKind::Calm => {}
    }
    None
}

fn check_design_case(di: usize, d: &Design, c: &Case, errs: &mut Vec<KeyError>) {
    let p = format!("design[{di}]({})", d.head.name);
    let derived = match super::build::operating_point(d, c) {
        Ok(op) => op,
        Err(e) => {
            errs.push(KeyError::new(
                &p,
                format!("with case `{}`: {e}", c.spec.name),
            ));
            return;
        }
    };
    let available = (d.supply.supply_pressure_bar - d.supply.tank_pressure_bar) * 1e5;
    if derived.static_load_pressure_pa >= available {
        errs.push(KeyError::new(
            format!("{p}.supply.supply_pressure_bar"),
            format!(
                "case `{}` needs a static load pressure of {:.1} bar, at or above the available {:.1} bar (p_s − p_t): the actuator cannot hold the load",
                c.spec.name,
                derived.static_load_pressure_pa * 1e-5,
                available * 1e-5
            ),
        ));
    }
}
