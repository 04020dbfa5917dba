//! Reading a study file: TOML → `based_on` merge → typed raw tables (unknown keys rejected with
//! their path) → resolved values (defaults, ranges) → cross-checks. Every failure names the file
//! and the key path, and happens before any work.

use super::checks::given_names::{GivenNames, Named, failed};
use super::checks::*;
use super::design_tables::{hydraulics, one_actuator, power_unit_tables};
use super::model::{Case, CaseOperation, Design, RigDef, Study};
use super::params::{KeyError, defaulted, optional, required};
use super::schema::*;
use std::fmt;
use std::path::{Path, PathBuf};

/// Sea-water density when a study has no `[sea]` (rigs only), kg/m³.
const DEFAULT_WATER_DENSITY_KG_M3: f64 = 1025.0;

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
                write!(f, "{}: {}", self.file.display(), cap(&e.message))?;
            } else {
                write!(f, "{}: `{}`: {}", self.file.display(), cap(&e.key), cap(&e.message))?;
            }
        }
        Ok(())
    }
}

impl std::error::Error for StudyError {}

impl Study {
    /// The study with its document changed by `edit`, checked again as a whole.
    pub fn edited(&self, edit: impl FnOnce(&mut toml::Table)) -> Result<Study, StudyError> {
        let mut doc = self.document.clone();
        edit(&mut doc);
        from_document(&self.path, doc)
    }
}

impl StudyError {
    /// True when some value is not one its key admits (not merely a combination that fails).
    pub fn has_value_error(&self) -> bool {
        self.errors.iter().any(|e| e.kind == super::params::ErrorKind::Value)
    }

    /// The errors on one line, `key: message; …` (without the file).
    /// Ok unless a value error (a key's own type or range, an unknown key) is among the
    /// errors; those errors as one line. A value set into a key by a sweep or an optimiser
    /// bound is judged by its own declaration: a rule across keys it breaks may hold at other
    /// values of the other keys.
    pub fn own_value_errors(&self) -> Result<(), String> {
        let own: Vec<String> = self
            .errors
            .iter()
            .filter(|k| k.kind == super::params::ErrorKind::Value)
            .map(|k| format!("{}: {}", k.key, k.message))
            .collect();
        if own.is_empty() { Ok(()) } else { Err(own.join("; ")) }
    }

    pub fn brief(&self) -> String {
        self.errors.iter().map(|k| format!("{}: {}", k.key, k.message)).collect::<Vec<_>>().join("; ")
    }
}

/// Reads and checks a study file.
pub fn load(path: &Path) -> Result<Study, StudyError> {
    let fail = |key: &str, msg: String| StudyError { file: path.to_path_buf(), errors: vec![KeyError::new(key, msg)] };
    let text = std::fs::read_to_string(path).map_err(|e| fail("", format!("cannot read study file: {e}")))?;
    parse(path, &text)
}

/// Parses and checks study text; `path` names the file in errors and anchors relative paths.
pub fn parse(path: &Path, text: &str) -> Result<Study, StudyError> {
    let fail = |msg: String| StudyError { file: path.to_path_buf(), errors: vec![KeyError::value("", msg)] };
    let doc: toml::Table = toml::from_str(text).map_err(|e| fail(toml_error(text, &e)))?;
    resolve_document(path, doc, text.to_string())
}

/// Longest piece of the study's own text an error message quotes.
const QUOTE_CHARS: usize = 120;

/// A TOML syntax error as "line L, column C: what", with at most [`QUOTE_CHARS`] of the line
/// around it (a one-line 50 MB file must not come back whole).
fn toml_error(text: &str, e: &toml::de::Error) -> String {
    let Some(span) = e.span() else { return format!("not valid TOML: {}", cap(e.message())) };
    let at = span.start.min(text.len());
    let line_start = text[..at].rfind('\n').map_or(0, |k| k + 1);
    let line = text[..at].matches('\n').count() + 1;
    let column = text[line_start..at].chars().count() + 1;
    let line_end = text[at..].find('\n').map_or(text.len(), |k| at + k);
    // the quote: up to QUOTE_CHARS characters of the line, centred on the error
    let chars: Vec<char> = text[line_start..line_end].chars().collect();
    let from = (column - 1).saturating_sub(QUOTE_CHARS / 2);
    let to = (from + QUOTE_CHARS).min(chars.len());
    let quote: String = chars[from..to].iter().collect();
    let (pre, post) = (if from > 0 { "…" } else { "" }, if to < chars.len() { "…" } else { "" });
    format!("not valid TOML at line {line}, column {column}: {}: `{pre}{quote}{post}`", cap(e.message()))
}

/// `s` cut to a few hundred characters.
pub fn cap(s: &str) -> String {
    const MAX: usize = 300;
    match s.char_indices().nth(MAX) {
        None => s.to_string(),
        Some((k, _)) => format!("{}… ({} characters in all)", &s[..k], s.chars().count()),
    }
}

/// Checks a study given as a TOML document (as [`parse`] does with text).
pub fn from_document(path: &Path, doc: toml::Table) -> Result<Study, StudyError> {
    let text = toml::to_string(&doc).unwrap_or_default();
    resolve_document(path, doc, text)
}

/// A `[[variable]]` with its `catalogue` read: the bounds and values are the catalogue's (and
/// may not be given beside it).
fn with_catalogue(
    study: &Path,
    at: &str,
    v: &super::schema::RawVariable,
) -> Result<(super::schema::RawVariable, Option<super::catalogue::Catalogue>), KeyError> {
    // `min`, `max`, `step` or `values` beside it: their declarations (study/checks/acts.rs)
    let Some(Some(file)) = &v.catalogue else { return Ok((v.clone(), None)) };
    let key = v.key.as_deref().unwrap_or_default();
    let cat = super::catalogue::read(study, at, key, file)?;
    let mut r = v.clone();
    let values = cat.values();
    r.min = values.first().copied();
    r.max = values.last().copied();
    r.values = Some(Some(values));
    Ok((r, Some(cat)))
}

/// A search judged on the site: it needs the `[operability]` table, and its constraint and
/// objective must not contradict each other.
fn check_site_search(o: &super::schema::OptimiseSpec, has_operability: bool, errs: &mut Vec<KeyError>) {
    use super::schema::OptimiseObjective;
    if !o.on_the_site() {
        return;
    }
    let key = if o.objective.on_the_site() { "optimise.objective" } else { "optimise.min_operability" };
    if !has_operability {
        errs.push(KeyError::value(
            key,
            "judges every candidate on the site's record: the study needs an [operability] table (a `record` or `occurrences`, and its `[[operability.criterion]]`s)",
        ));
    }
    if o.objective == OptimiseObjective::Operability && o.min_operability.is_some() {
        errs.push(KeyError::value(
            "optimise.min_operability",
            "is the least operability of `objective = \"energy\"`; `objective = \"operability\"` maximises it already: remove one",
        ));
    }
    if o.error_limits_m.is_some() {
        errs.push(KeyError::value(
            "optimise.error_limits_m",
            "a search on the site holds the energy to the site's operability (`min_operability`), not to a load error on the optimiser's seas: remove it",
        ));
    }
    if o.robust {
        errs.push(KeyError::value(
            "optimise.robust",
            "a search on the site judges each candidate on the nominal plant in the frequency domain; re-verify the chosen design on the as-built plants (`[uncertainty]`) instead",
        ));
    }
}

/// A table whose task the study does not run is read and checked but never used: a warning,
/// since a user may keep it while switching tasks.
fn unused_tables(s: &Study) {
    use super::schema::Task;
    let unused = [
        ("sweep", !s.sweeps.is_empty(), Task::Sweep),
        // a search on the site judges its candidates on the table
        (
            "operability",
            s.operability.is_some()
                && !(s.meta.tasks.contains(&Task::Optimise) && s.optimise.as_ref().is_some_and(|o| o.on_the_site()))
                && !(s.meta.tasks.contains(&Task::Tune) && s.tune.as_ref().is_some_and(|t| t.objective.on_the_site())),
            Task::Operability,
        ),
        ("optimise", s.optimise.is_some(), Task::Optimise),
        ("tune", s.tune.is_some(), Task::Tune),
        ("bode", s.bode.is_some(), Task::Bode),
    ];
    for (table, present, task) in unused {
        if present && !s.meta.tasks.contains(&task) {
            super::params::warn(
                table,
                &format!(
                    "the study's tasks do not include `{}`, so this table is checked but not run (add the task to `study.tasks`, or remove the table)",
                    task.name()
                ),
            );
        }
    }
}

fn resolve_document(path: &Path, mut doc: toml::Table, source: String) -> Result<Study, StudyError> {
    let file = path.to_path_buf();
    let _ = super::params::take_warnings(); // what an earlier study on this thread left
    let fail = |key: String, msg: String| StudyError { file: file.clone(), errors: vec![KeyError::value(key, msg)] };
    // the document as written, to tell a key an entry sets from one it inherits
    let own = doc.clone();
    super::merge::merge_based_on(&mut doc).map_err(|e| StudyError { file: file.clone(), errors: vec![e] })?;
    let mut infinite = Vec::new();
    non_finite_numbers(&toml::Value::Table(doc.clone()), "", &mut infinite);
    if !infinite.is_empty() {
        return Err(StudyError { file, errors: infinite });
    }
    let raw: RawStudy = serde_path_to_error::deserialize(toml::Value::Table(doc.clone())).map_err(|e| {
        let key = e.path().to_string();
        let msg = super::type_errors::explain(&doc, e.path(), &e.inner().to_string());
        fail(if key == "." { String::new() } else { key }, msg)
    })?;
    let mut errs = Vec::new();
    super::checks::acts::keys_without_effect(&doc, &own, &mut errs);
    let study = resolve(path, &raw, &mut errs);
    if let Some(s) = study.as_ref().filter(|_| errs.is_empty()) {
        // a variable whose key cannot act in a design it searches
        let searched = |v: &VariableSpec| -> Vec<String> {
            let running = |t: Task| s.meta.tasks.contains(&t);
            let of_search: Vec<String> = if running(Task::Tune) {
                s.tune.as_ref().map(|t| super::checks::tune::tuned_designs(t, &s.designs)).unwrap_or_default()
            } else if running(Task::Optimise) {
                s.optimise.as_ref().map(|o| o.searched()).unwrap_or_default()
            } else {
                Vec::new()
            };
            of_search.into_iter().filter(|d| v.design.as_ref().is_none_or(|own| own == d)).collect()
        };
        super::checks::acts::variables_without_effect(&doc, &s.variables, &searched, &mut errs);
    }
    match study {
        Some(mut s) if errs.is_empty() => {
            unused_tables(&s);
            s.document = doc;
            s.source = source;
            s.warnings = super::params::take_warnings();
            Ok(s)
        }
        _ => {
            // a rule that every case breaks the same way is said once
            let mut seen = std::collections::HashSet::new();
            errs.retain(|e| seen.insert((e.key.clone(), e.message.clone())));
            Err(StudyError { file, errors: errs })
        }
    }
}

/// Every `nan` or `inf` in the document (TOML allows them; no study value may be one), with
/// its key path.
fn non_finite_numbers(v: &toml::Value, path: &str, errs: &mut Vec<KeyError>) {
    let join = |k: &str| if path.is_empty() { k.to_string() } else { format!("{path}.{k}") };
    match v {
        toml::Value::Float(x) if !x.is_finite() => {
            errs.push(KeyError::value(path, format!("{x} is not allowed: every number must be finite")))
        }
        toml::Value::Table(t) => t.iter().for_each(|(k, x)| non_finite_numbers(x, &join(k), errs)),
        toml::Value::Array(a) => {
            a.iter().enumerate().for_each(|(i, x)| non_finite_numbers(x, &format!("{path}[{i}]"), errs))
        }
        _ => {}
    }
}

fn label(array: &str, i: usize, name: &Option<String>) -> String {
    match name {
        Some(n) => format!("{array}[{i}]({n})"),
        None => format!("{array}[{i}]"),
    }
}

fn optimise(raw: &Option<RawOptimise>, errs: &mut Vec<KeyError>) -> Option<OptimiseSpec> {
    optional(raw, "optimise", errs)
}

fn resolve(path: &Path, raw: &RawStudy, errs: &mut Vec<KeyError>) -> Option<Study> {
    let names = GivenNames::of(raw);
    let meta = required(&raw.study, "study", errs);
    if let Some(m) = &meta
        && m.name.trim().is_empty()
    {
        errs.push(KeyError::value("study.name", "the study needs a name (it titles the report)"));
    }
    let simulation = required(&raw.simulation, "simulation", errs);
    let crane = defaulted(&raw.crane, "crane", errs);
    let sea = optional(&raw.sea, "sea", errs);
    let scatter = optional(&raw.scatter, "scatter", errs);
    if let Some(sc) = &scatter {
        check_scatter(sc, sea.as_ref(), errs);
    }
    let sensors = defaulted(&raw.sensors, "sensors", errs);
    let uncertainty = optional(&raw.uncertainty, "uncertainty", errs);
    if let (Some(u), Some(se)) = (&uncertainty, &sensors) {
        for (key, msg) in u.problems(se) {
            errs.push(KeyError::value(key, msg));
        }
        // every tolerance 0: the samples are the nominal plant, and their "spread" is none
        if u.relative().iter().all(|(_, t)| *t == 0.0) && u.mru_bias_ug == 0.0 && u.mru_latency_s == 0.0 {
            super::params::warn(
                "uncertainty",
                &format!(
                    "every tolerance is 0: the {} samples are copies of the nominal plant and show no spread",
                    u.samples
                ),
            );
        }
        // one plant has no spread: its mean, p90 and worst are itself
        if u.samples == 1 {
            super::params::warn(
                "uncertainty.samples",
                "1 as-built plant: its mean, p90 and worst are that one plant, not a spread; draw several (the shipped studies draw 8, a P90 is steadier from 20 or more)",
            );
        }
    }
    let study_cable = optional(&raw.cable, "cable", errs);
    let requirements = defaulted(&raw.sizing, "sizing", errs);
    let optimise = optimise(&raw.optimise, errs);
    let (variables, catalogues): (Vec<VariableSpec>, Vec<Option<super::catalogue::Catalogue>>) = raw
        .variable
        .iter()
        .enumerate()
        .filter_map(|(i, v)| {
            let p = format!("variable[{i}]");
            let (v, cat) = with_catalogue(path, &p, v).map_err(|e| errs.push(e)).ok()?;
            let r = v.resolve(&p).map_err(|e| errs.push(e)).ok()?;
            check_variable(&p, &r, errs);
            Some((r, cat))
        })
        .unzip();
    let references: Vec<ReferenceSpec> = raw
        .reference
        .iter()
        .enumerate()
        .filter_map(|(i, r)| r.resolve(&format!("reference[{i}]")).map_err(|e| errs.push(e)).ok())
        .collect();

    let mut designs = Vec::new();
    for (i, d) in raw.design.iter().enumerate() {
        let p = label("design", i, &d.name);
        let head = RawDesignHead { name: d.name.clone(), kind: d.kind }.resolve(&p).map_err(|e| errs.push(e)).ok();
        let h = hydraulics(&p, (&d.supply, &d.fluid, &d.valve), (&d.cylinder, &d.motor), errs);
        let controller = required(&d.controller, &format!("{p}.controller"), errs);
        if let Some(c) = &controller {
            check_controller_filters(&format!("{p}.controller"), c, errs);
        }
        let controller_model = defaulted(&d.controller_model, &format!("{p}.controller_model"), errs);
        if let Some(m) = &controller_model {
            check_controller_model(&p, m, (d.cylinder.is_some(), d.motor.is_some()), d.valve.as_ref(), errs);
        }
        let heave_predictor = optional(&d.heave_predictor, &format!("{p}.heave_predictor"), errs);
        if let (Some(hp), Some(c)) = (&heave_predictor, &controller) {
            check_heave_predictor(&format!("{p}.heave_predictor"), hp, c, errs);
        }
        let drum = optional(&d.drum, &format!("{p}.drum"), errs);
        let (pump, hpu_accumulator) = power_unit_tables(&p, d, h.supply.as_ref(), errs);
        let accumulator = optional(&d.accumulator, &format!("{p}.accumulator"), errs);
        if let Some(a) = &accumulator {
            check_accumulator(&p, a, errs);
            if let Some(c) = &h.cylinder {
                warn_small_gas(&p, a, c.stroke_m);
            }
        }
        let makeup = optional(&d.makeup, &format!("{p}.makeup"), errs);
        if let (Some(m), Some(s)) = (&makeup, &h.supply) {
            check_makeup(&format!("{p}.makeup"), m, s, errs);
        }
        let sizing = optional(&d.sizing, &format!("{p}.sizing"), errs);
        if let Some(s) = &sizing {
            check_sizing(&format!("{p}.sizing"), s, errs);
        }
        if let Some(head) = &head {
            check_name(&format!("{p}.name"), &head.name, errs);
            let rotational = head.kind == DesignKind::Rotational;
            let kind = if rotational { "rotational design" } else { "translational design" };
            one_actuator(&p, kind, !rotational, (d.cylinder.is_some(), d.motor.is_some()), errs);
            if rotational && d.accumulator.is_some() {
                errs.push(KeyError::new(format!("{p}.accumulator"), "an accumulator and passive cylinder belong to a translational design (section 7.3); a rotational design uses variable_displacement"));
            }
            if rotational && d.drum.is_none() {
                errs.push(KeyError::new(format!("{p}.drum"), "a rotational design needs a [drum] table"));
            }
        }
        if let (Some(head), Some(supply), Some(fluid), Some(valve), Some(controller), Some(controller_model)) =
            (head, h.supply, h.fluid, h.valve, controller, controller_model)
        {
            designs.push(Design {
                head,
                supply,
                fluid,
                valve,
                cylinder: h.cylinder,
                motor: h.motor,
                drum,
                accumulator,
                controller,
                controller_model,
                heave_predictor,
                pump,
                hpu_accumulator,
                makeup,
                sizing,
            });
        }
    }

    let mut cases = Vec::new();
    for (i, c) in raw.case.iter().enumerate() {
        let p = label("case", i, &c.name);
        let spec = RawCaseHead {
            name: c.name.clone(),
            depth_m: c.depth_m,
            motor_displacement_l_per_rad: Some(c.motor_displacement_l_per_rad),
        }
        .resolve(&p)
        .map_err(|e| errs.push(e))
        .ok();
        let load = required(&c.load, &format!("{p}.load"), errs);
        let cable = match (&c.cable, &study_cable) {
            (Some(_), _) => optional(&c.cable, &format!("{p}.cable"), errs),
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
        let operation = optional(&c.operation, &format!("{p}.operation"), errs).map(|spec| CaseOperation {
            tip_height_m: spec.crane_base_height_m
                + crane.as_ref().map_or(0.0, |cr| super::build::crane(cr).tip_in_base_m().z),
            spec,
        });
        if let (Some(spec), Some(load), Some(cable)) = (spec, load, cable) {
            let water_density_kg_m3 = sea.as_ref().map_or(DEFAULT_WATER_DENSITY_KG_M3, |s| s.water_density_kg_m3);
            cases.push(Case { spec, load, cable, water_density_kg_m3, operation });
        }
    }

    let mut rigs = Vec::new();
    for (i, r) in raw.rig.iter().enumerate() {
        let p = label("rig", i, &r.name);
        let head = RawRigHead {
            name: r.name.clone(),
            kind: r.kind,
            duration_s: Some(r.duration_s),
            initial_pressure_bar: Some(r.initial_pressure_bar.clone()),
        }
        .resolve(&p)
        .map_err(|e| errs.push(e))
        .ok();
        let h = hydraulics(&p, (&r.supply, &r.fluid, &r.valve), (&r.cylinder, &r.motor), errs);
        let load = defaulted(&r.load, &format!("{p}.load"), errs);
        let control = required(&r.control, &format!("{p}.control"), errs);
        if let Some(s) = &h.supply
            && s.kind != SupplyKind::Ideal
        {
            errs.push(KeyError::new(format!("{p}.supply.kind"), "a rig has an ideal supply (`ideal`)"));
        }
        if let Some(head) = &head {
            check_name(&format!("{p}.name"), &head.name, errs);
            let cyl = head.kind == RigKind::Cylinder;
            one_actuator(
                &p,
                if cyl { "cylinder rig" } else { "motor rig" },
                cyl,
                (r.cylinder.is_some(), r.motor.is_some()),
                errs,
            );
            if let Some(l) = &r.load {
                check_rig_load(&p, cyl, l, errs);
            }
            if let Some(ip) = &head.initial_pressure_bar
                && (ip.len() != 2 || ip.iter().any(|v| !(v.is_finite() && *v > 0.0)))
            {
                errs.push(KeyError::new(
                    format!("{p}.initial_pressure_bar"),
                    "needs two absolute pressures > 0, [p1, p2]",
                ));
            }
        }
        if let Some(l) = &load {
            check_rig_inertia(&p, h.cylinder.as_ref(), h.motor.as_ref(), l, errs);
        }
        if let (Some(head), Some(supply), Some(fluid), Some(valve), Some(load), Some(control)) =
            (head, h.supply, h.fluid, h.valve, load, control)
        {
            rigs.push(RigDef { head, supply, fluid, valve, cylinder: h.cylinder, motor: h.motor, load, control });
        }
    }

    // unique names
    for (what, names) in [
        ("design", designs.iter().map(|d| d.head.name.clone()).collect::<Vec<_>>()),
        ("case", cases.iter().map(|c| c.spec.name.clone()).collect()),
        ("rig", rigs.iter().map(|r| r.head.name.clone()).collect()),
    ] {
        for (i, n) in names.iter().enumerate() {
            if names[..i].contains(n) {
                errs.push(KeyError::new(format!("{what}[{i}].name"), format!("`{n}` is used twice")));
            }
        }
    }
    if raw.design.is_empty() && raw.rig.is_empty() {
        errs.push(KeyError::new("design", "the study has no [[design]] and no [[rig]]: nothing to run"));
    }
    if !raw.design.is_empty() {
        if raw.case.is_empty() {
            errs.push(KeyError::new("case", "designs need at least one [[case]]"));
        }
        if raw.sea.is_none() {
            errs.push(KeyError::new("sea", "designs need a [sea] table (use kind = \"calm\" for none)"));
        }
    }
    // names across tables are checked once every table resolved: a design or case refused
    // above would otherwise read as "no design named …" as well
    let resolved = errs.is_empty();
    for (i, r) in references.iter().enumerate() {
        if !names.check(Named::Design, format!("reference[{i}].design"), &r.design, errs) {
            continue;
        }
        match designs.iter().find(|d| d.head.name == r.design) {
            // given, and refused for its own reasons
            None => {}
            Some(d) => match r.source {
                ReferenceSource::Run => match &r.case {
                    None => {
                        errs.push(KeyError::value(format!("reference[{i}].case"), "a run reference names its case"))
                    }
                    Some(c) => {
                        names.check(Named::Case, format!("reference[{i}].case"), c, errs);
                    }
                },
                ReferenceSource::Sizing if d.sizing.is_none() => errs.push(KeyError::value(
                    format!("reference[{i}].design"),
                    format!("design `{}` has no [design.sizing] table to take a sizing figure from", r.design),
                )),
                ReferenceSource::Sizing => {}
            },
        }
    }
    let tune = optional(&raw.tune, "tune", errs);
    if let Some(o) = optimise.as_ref().filter(|_| !meta.as_ref().is_some_and(|m| m.tasks.contains(&Task::Tune))) {
        check_optimise(o, &variables, errs);
        // a search on the site sets every sea from its record; the others scale `[sea]`
        if !o.on_the_site() {
            super::checks::check_scaled_seas("optimise", sea.as_ref(), &o.hs_factors, &o.tp_factors, errs);
        }
    }
    if let Some(t) = tune.as_ref().filter(|t| !t.objective.on_the_site()) {
        super::checks::check_scaled_seas("tune", sea.as_ref(), &t.hs_factors, &t.tp_factors, errs);
    }
    if let (Some(t), Some(m), true) = (&tune, &meta, resolved) {
        let inputs = super::checks::tune::TuneInputs {
            tune: t,
            variables: &variables,
            designs: &designs,
            cases: &cases,
            tasks: &m.tasks,
            uncertainty: uncertainty.as_ref(),
            has_operability: raw.operability.is_some(),
        };
        super::checks::tune::check_tune(&inputs, errs);
    }
    if let Some(o) = optimise.as_ref().filter(|_| resolved) {
        for (i, c) in o.cases.iter().flatten().enumerate() {
            names.check(Named::Case, format!("optimise.cases[{i}]"), c, errs);
        }
        check_site_search(o, raw.operability.is_some(), errs);
        for (k, name) in o.searched().iter().enumerate().filter(|(_, n)| !n.is_empty()) {
            let key =
                if o.designs.is_empty() { "optimise.design".to_string() } else { format!("optimise.designs[{k}]") };
            if !names.check(Named::Design, key, name, errs) {
                continue;
            }
            let Some(d) = designs.iter().find(|d: &&Design| &d.head.name == name) else { continue };
            if o.min_supply_pressure_bar.is_some() && d.supply.kind == SupplyKind::Ideal {
                errs.push(KeyError::new(
                    "optimise.min_supply_pressure_bar",
                    format!("the optimised design `{name}` has an ideal supply, whose pressure never falls; give it a pumped supply (`supply.kind`)"),
                ));
            }
            // a least supply pressure at or above the set pressure no pumped unit can hold (its
            // pressure only falls from the set pressure), unless the set pressure is searched
            let searched = variables
                .iter()
                .any(|v| v.key.ends_with("supply_pressure_bar") && v.design.as_ref().is_none_or(|own| own == name));
            if let (Some(m), false) = (o.min_supply_pressure_bar, searched)
                && d.supply.kind != SupplyKind::Ideal
                && m >= d.supply.supply_pressure_bar
            {
                errs.push(KeyError::new(
                    "optimise.min_supply_pressure_bar",
                    format!(
                        "{m} bar is not below the set pressure of `{}` ({} bar, supply.supply_pressure_bar), from which a pumped supply only falls: every candidate would fail; lower it, or search the set pressure with a variable",
                        d.head.name, d.supply.supply_pressure_bar
                    ),
                ));
            }
        }
    }
    if let Some(m) = meta.as_ref().filter(|_| resolved) {
        let has = |t: Task| match t {
            Task::Sweep => !raw.sweep.is_empty(),
            Task::Operability => raw.operability.is_some(),
            Task::Optimise => raw.optimise.is_some(),
            Task::Tune => raw.tune.is_some(),
            Task::Bode => raw.bode.is_some() && !raw.rig.is_empty(),
            Task::Size => designs.iter().any(|d| d.sizing.is_some()),
            Task::Inspect => !raw.design.is_empty(),
            Task::Simulate => !raw.design.is_empty() || !raw.rig.is_empty(),
        };
        check_tasks(&m.tasks, has, errs);
    }
    let mut mru = None;
    if let (Some(sea), Some(sim)) = (&sea, &simulation) {
        mru = check_sea(path, sea, sim, errs);
    }
    let vessel = super::checks::vessel::resolve(path, &raw.vessel, sea.as_ref(), errs);
    // a heading list reads the vessel's table: not checked against a `[vessel]` that failed
    let vessel_failed = raw.vessel.is_some() && failed(errs, "vessel");
    super::checks::vessel::check_headings(
        "scatter.wave_headings_deg",
        scatter.as_ref().and_then(|s| s.wave_headings_deg.as_ref()).filter(|_| !vessel_failed),
        vessel.as_ref(),
        errs,
    );
    if let Some(sim) = &simulation {
        if sim.output_interval_s < sim.step_s {
            errs.push(KeyError::new(
                "simulation.output_interval_s",
                format!("{} s is shorter than the step {} s", sim.output_interval_s, sim.step_s),
            ));
        }
        if sim.duration_s < sim.step_s {
            errs.push(KeyError::new("simulation.duration_s", "shorter than one step"));
        }
        if sim.output_interval_s > sim.duration_s {
            errs.push(KeyError::new(
                "simulation.output_interval_s",
                format!(
                    "{} s is longer than the run, {} s: no output row but the first",
                    sim.output_interval_s, sim.duration_s
                ),
            ));
        }
    }
    if let (Some(se), Some(sim)) = (&sensors, &simulation) {
        check_sensors(se, sim, &designs, sea.as_ref().and_then(|s| s.tp_s), errs);
    }
    if let Some(sea) = &sea {
        check_notches_off_the_waves(sea, &designs, errs);
    }
    let sweeps: Vec<SweepSpec> = raw
        .sweep
        .iter()
        .enumerate()
        .filter_map(|(i, r)| {
            let p = format!("sweep[{i}]");
            let sw = r.resolve(&p).map_err(|e| errs.push(e)).ok()?;
            check_sweep(&p, &sw, &names, errs);
            Some(sw)
        })
        .collect();
    let operability = raw.operability.as_ref().and_then(|r| {
        let dt = simulation.as_ref().map_or(f64::INFINITY, |s| s.output_interval_s);
        crate::study::checks::operability::resolve(path, r, sea.as_ref(), dt, (&designs, &cases, &names), errs)
    });
    if let (Some(def), Some(se)) = (&operability, &sensors) {
        crate::study::checks::operability::check_method(def, &designs, se, errs);
    }
    if let Some(r) = &raw.operability {
        let headings = r.wave_headings_deg.as_ref().and_then(Option::as_ref);
        let checked = headings.filter(|_| !vessel_failed);
        super::checks::vessel::check_headings("operability.wave_headings_deg", checked, vessel.as_ref(), errs);
        // two lists of headings: the runs of each table take their own, and what takes one
        // list for the study (the sizing's design heave, the report's vessel figures) the
        // scatter's
        if let (Some(o), Some(sc)) = (headings, scatter.as_ref().and_then(|s| s.wave_headings_deg.as_ref()))
            && o != sc
        {
            super::params::warn(
                "operability.wave_headings_deg",
                &format!(
                    "{o:?} differs from `scatter.wave_headings_deg`, {sc:?}: the operability cells run at these, the scatter's runs at those, and the sizing's design heave and the report's vessel figures take the scatter's; give both tables the same headings to judge the study at one set"
                ),
            );
        }
    }
    if let (true, Some(sim)) = (errs.is_empty(), &simulation) {
        for (ci, c) in cases.iter().enumerate() {
            super::checks::operation::check_operation(ci, c, &designs, sim, sea.as_ref(), errs);
        }
    }
    super::checks::vessel::check_operations(&cases, vessel.as_ref(), errs);
    // whether each design works on each case, once every table is valid on its own
    if errs.is_empty() {
        for (di, d) in designs.iter().enumerate() {
            for c in &cases {
                check_design_case(di, d, c, errs);
            }
        }
    }
    let stem = path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_else(|| "study".into());
    Some(Study {
        path: path.to_path_buf(),
        stem,
        document: toml::Table::new(),
        source: String::new(),
        warnings: Vec::new(),
        meta: meta?,
        simulation: simulation?,
        sea,
        scatter,
        crane: crane?,
        sensors: sensors?,
        uncertainty,
        requirements: requirements?,
        optimise,
        tune,
        variables,
        catalogues,
        references,
        bode: optional(&raw.bode, "bode", errs),
        sweeps,
        operability,
        designs,
        cases,
        rigs,
        mru,
        vessel,
    })
}
