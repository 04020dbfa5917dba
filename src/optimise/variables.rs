//! Decision variables: key paths into the study document, bounds, catalogue rounding, and the
//! unit-box scaling the search works in.

use crate::study::keypath::{KeyPath, KeyPathError};
use crate::study::schema::VariableSpec;

/// A decision variable.
#[derive(Debug, Clone, PartialEq)]
pub struct Variable {
    pub spec: VariableSpec,
    /// Where it lives in the study document.
    pub path: KeyPath,
    /// Its catalogue, whose other columns each size sets with it.
    pub catalogue: Option<crate::study::catalogue::Catalogue>,
    /// A key declared as a whole number (`heave_predictor.order`): searched over whole numbers.
    pub integer: bool,
}

impl Variable {
    /// Parses the key path of `spec`.
    pub fn new(spec: &VariableSpec) -> Result<Self, KeyPathError> {
        Ok(Variable {
            spec: spec.clone(),
            path: KeyPath::parse(&spec.key)?,
            catalogue: None,
            integer: declared_integer(&spec.key),
        })
    }

    /// The variable of `spec` with the catalogue the study read for it.
    pub fn of(
        spec: &VariableSpec,
        catalogue: Option<&crate::study::catalogue::Catalogue>,
    ) -> Result<Self, KeyPathError> {
        Ok(Variable { catalogue: catalogue.cloned(), ..Variable::new(spec)? })
    }

    /// Whether the variable changes the sea or the crane motion (then the crane-tip tables
    /// cannot be shared between candidates).
    pub fn moves_the_sea(&self) -> bool {
        self.path.moves_the_sea()
    }

    /// The value actually simulated: clamped to the bounds and rounded to the catalogue.
    pub fn snap(&self, x: f64) -> f64 {
        let x = self.snap_real(x);
        // a whole-number key: the nearest whole number within the bounds
        if self.integer {
            let r = x.round();
            return if r > self.spec.max {
                r - 1.0
            } else if r < self.spec.min {
                r + 1.0
            } else {
                r
            };
        }
        x
    }

    fn snap_real(&self, x: f64) -> f64 {
        let s = &self.spec;
        let x = x.clamp(s.min, s.max);
        if let Some(step) = s.step {
            let k = ((x - s.min) / step).round();
            return (s.min + k * step).min(s.max);
        }
        if let Some(vals) = &s.values {
            return *vals.iter().min_by(|a, b| (*a - x).abs().total_cmp(&(*b - x).abs())).unwrap();
        }
        x
    }

    /// Value of the unit-box coordinate `u` (0 at `min`, 1 at `max`).
    pub fn from_unit(&self, u: f64) -> f64 {
        self.spec.min + u * (self.spec.max - self.spec.min)
    }

    /// Unit-box coordinate of `x`.
    pub fn to_unit(&self, x: f64) -> f64 {
        (x - self.spec.min) / (self.spec.max - self.spec.min)
    }

    /// Writes `value` into the study document.
    pub fn set(&self, doc: &mut toml::Table, design: &str, value: f64) -> Result<(), KeyPathError> {
        if self.integer && value.fract() == 0.0 {
            self.path.set_value(doc, design, toml::Value::Integer(value as i64))?;
        } else {
            self.path.set(doc, design, value)?;
        }
        // a catalogue size sets its other columns with it (a value off the catalogue, as a
        // study's own start may be, sets only the key)
        if let Some(cat) = &self.catalogue
            && let Some(row) = cat.row_of(value)
        {
            let table = self.spec.key.rsplit_once('.').map_or("", |t| t.0);
            for (col, v) in cat.columns.iter().zip(row).skip(1) {
                KeyPath::parse(&format!("{table}.{col}"))?.set(doc, design, *v)?;
            }
        }
        Ok(())
    }

    /// The value in the study document, if the key is set.
    pub fn get(&self, doc: &toml::Table, design: &str) -> Option<f64> {
        self.path.get(doc, design)
    }

    /// The value in the study document, or the key's declared default when it is not set (a
    /// key whose default is "unset", such as a filter that is off, has none).
    pub fn get_or_default(&self, doc: &toml::Table, design: &str) -> Option<f64> {
        self.get(doc, design).or_else(|| declared_default(&self.spec.key))
    }
}

/// Whether a design key (`heave_predictor.order`) or a study key is declared a whole number.
pub fn declared_integer(key: &str) -> bool {
    let Some((table, name)) = key.rsplit_once('.') else { return false };
    let tables = crate::study::schema::all_tables();
    let doc = tables
        .iter()
        .find(|t| t.table == format!("design.{table}"))
        .or_else(|| tables.iter().find(|t| t.table == table));
    doc.and_then(|d| d.params.iter().find(|p| p.key == name))
        .is_some_and(|p| ["u64", "u32", "usize", "i64"].iter().any(|t| p.ty.replace(' ', "").contains(t)))
}

/// The declared numeric default of a design key (`controller.tension_gain` → 1.0) or a study
/// key (`sensors.mru_latency_s`), from the parameter declarations.
pub fn declared_default(key: &str) -> Option<f64> {
    let (table, name) = key.rsplit_once('.')?;
    let tables = crate::study::schema::all_tables();
    let doc = tables
        .iter()
        .find(|t| t.table == format!("design.{table}"))
        .or_else(|| tables.iter().find(|t| t.table == table))?;
    let p = doc.params.iter().find(|p| p.key == name)?;
    p.default?.trim().trim_end_matches("u64").replace('_', "").parse::<f64>().ok()
}

/// Checks every decision variable's bounds before any work: the study with the key set to the
/// variable's least and to its largest value (after the catalogue's rounding) must not break
/// the key's own declaration (its type and allowed range), so a bound outside it is found here
/// rather than as failed candidates. A bound that breaks a rule across keys (a small bore that
/// only holds the load at a higher supply pressure, itself a variable) is a legitimate corner
/// of the search.
pub fn check_bounds(study: &crate::study::Study) -> Result<(), crate::study::StudyError> {
    use crate::study::params::KeyError;
    use crate::study::schema::Task;
    let designs: Vec<String> = match (&study.optimise, &study.tune) {
        (Some(o), _) if study.meta.tasks.contains(&Task::Optimise) => o.searched(),
        (_, Some(t)) if study.meta.tasks.contains(&Task::Tune) => {
            crate::study::checks::tune::tuned_designs(t, &study.designs)
        }
        (Some(o), _) => o.searched(),
        _ => return Ok(()),
    };
    let mut errors = Vec::new();
    for (i, spec) in study.variables.iter().enumerate() {
        let Ok(v) = Variable::of(spec, study.catalogues.get(i).and_then(Option::as_ref)) else { continue };
        'designs: for design in designs.iter().filter(|d| spec.design.as_ref().is_none_or(|own| own == *d)) {
            // a key left at its default starts there
            if v.get_or_default(&study.document, design).is_none() && !v.moves_the_sea() {
                errors.push(KeyError::value(
                    format!("variable[{i}].key"),
                    format!("`{}` is not set in design `{design}`; give it a starting value", spec.key),
                ));
                continue;
            }
            for (bound, x) in [("min", v.snap(spec.min)), ("max", v.snap(spec.max))] {
                let mut doc = study.document.clone();
                let loaded = v.set(&mut doc, design, x).map_err(|e| e.to_string()).and_then(|()| {
                    crate::study::from_document(&study.path, doc).map(|_| ()).or_else(|e| e.own_value_errors())
                });
                if let Err(e) = loaded {
                    let of = if designs.len() > 1 { format!(" of design `{design}`") } else { String::new() };
                    errors.push(KeyError::value(
                        format!("variable[{i}].{bound}"),
                        format!("{x} set into `{}`{of} is refused: {e}", spec.key),
                    ));
                    break 'designs;
                }
            }
        }
    }
    if errors.is_empty() { Ok(()) } else { Err(crate::study::StudyError { file: study.path.clone(), errors }) }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spec(key: &str, min: f64, max: f64) -> VariableSpec {
        VariableSpec { key: key.into(), min, max, step: None, values: None, catalogue: None, design: None }
    }

    #[test]
    fn snapping_and_paths() {
        let mut s = spec("cylinder.bore_mm", 100.0, 200.0);
        s.step = Some(10.0);
        let v = Variable::new(&s).unwrap();
        assert_eq!(v.snap(134.0), 130.0);
        assert_eq!(v.snap(136.0), 140.0);
        assert_eq!(v.snap(250.0), 200.0);
        let mut s = spec("controller.kp_v_per_m", 1.0, 30.0);
        s.values = Some(vec![2.0, 5.0, 10.0]);
        assert_eq!(Variable::new(&s).unwrap().snap(7.0), 5.0);
        let v = Variable::new(&spec("case.lc2.motor_displacement_l_per_rad", 5.0, 20.0)).unwrap();
        assert!(Variable::new(&spec("sea.hs_m", 1.0, 2.0)).unwrap().moves_the_sea());
        assert!(Variable::new(&spec("case.x", 1.0, 2.0)).is_err());
        let mut doc: toml::Table =
            toml::from_str("[[design]]\nname = \"a\"\n[design.cylinder]\nbore_mm = 150.0\n[[case]]\nname = \"lc2\"")
                .unwrap();
        let b = Variable::new(&spec("cylinder.bore_mm", 100.0, 200.0)).unwrap();
        assert_eq!(b.get(&doc, "a"), Some(150.0));
        b.set(&mut doc, "a", 170.0).unwrap();
        assert_eq!(b.get(&doc, "a"), Some(170.0));
        v.set(&mut doc, "a", 12.0).unwrap();
        assert_eq!(v.get(&doc, "a"), Some(12.0));
        assert_eq!(b.to_unit(b.from_unit(0.3)), 0.3);
        // a key left at its declared default starts there; a filter that is off has none
        let g = Variable::new(&spec("controller.tension_gain", 0.0, 3.0)).unwrap();
        assert_eq!(g.get(&doc, "a"), None);
        assert_eq!(g.get_or_default(&doc, "a"), Some(1.0));
        assert_eq!(declared_default("controller.tension_leak_time_s"), Some(20.0));
        assert_eq!(declared_default("controller.force_low_pass_hz"), None);
        // a whole-number key is searched over whole numbers and written as one
        let o = Variable::new(&spec("heave_predictor.order", 4.0, 32.0)).unwrap();
        assert!(o.integer && !b.integer);
        assert_eq!(o.snap(7.4), 7.0);
        assert_eq!(o.snap(31.9), 32.0);
        let mut d: toml::Table =
            toml::from_str("[[design]]\nname = \"a\"\n[design.heave_predictor]\nhorizon_s = 0.1").unwrap();
        o.set(&mut d, "a", 12.0).unwrap();
        assert_eq!(d["design"][0]["heave_predictor"]["order"].as_integer(), Some(12));
    }
}
