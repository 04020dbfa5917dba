//! Key paths into a study document (`cylinder.bore_mm`, `case.lc2.depth_m`, `sea.hs_m`): where a
//! key a search or a sweep varies lives, and reading and writing its number.

use std::fmt;

/// Where a key lives in the study document.
#[derive(Debug, Clone, PartialEq)]
pub enum Target {
    /// A key of the varied design, e.g. `["cylinder", "bore_mm"]`.
    Design(Vec<String>),
    /// A key of the named case.
    Case(String, Vec<String>),
    /// A study-level key, e.g. `["sea", "hs_m"]`.
    Study(Vec<String>),
}

/// Why a key path cannot be read or written.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum KeyPathError {
    /// Not of the form `table.key`.
    #[error("`{0}` is not a key path such as `cylinder.bore_mm`")]
    Malformed(String),
    /// `case.<key>` without the case's name.
    #[error("`{0}`: a case key is `case.<name>.<key>`")]
    CaseWithoutName(String),
    /// A table on the way is a value.
    #[error("`{key}`: `{part}` is not a table")]
    NotATable { key: String, part: String },
    /// The design or case named does not exist.
    #[error("no [[{array}]] named `{name}`")]
    NoEntry { array: &'static str, name: String },
    /// An integer key given a fractional value.
    #[error("`{key}` is a whole number; {value} is not")]
    NotWhole { key: String, value: f64 },
    /// The key holds something other than a number.
    #[error("`{key}` holds {found}, not a number")]
    NotANumber { key: String, found: &'static str },
}

/// The study-level tables a key path may start with (anything else is a key of the design).
const STUDY_TABLES: [&str; 6] = ["simulation", "sea", "crane", "cable", "sizing", "sensors"];

/// A parsed key path.
#[derive(Debug, Clone, PartialEq)]
pub struct KeyPath {
    /// The key as written.
    pub key: String,
    pub target: Target,
}

impl fmt::Display for KeyPath {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.key)
    }
}

impl KeyPath {
    /// Parses `key`.
    pub fn parse(key: &str) -> Result<Self, KeyPathError> {
        let parts: Vec<String> = key.split('.').map(String::from).collect();
        if parts.iter().any(|p| p.is_empty()) || parts.len() < 2 && parts[0] != "depth_m" {
            return Err(KeyPathError::Malformed(key.into()));
        }
        let target = match parts[0].as_str() {
            "case" if parts.len() >= 3 => Target::Case(parts[1].clone(), parts[2..].to_vec()),
            "case" => return Err(KeyPathError::CaseWithoutName(key.into())),
            t if STUDY_TABLES.contains(&t) => Target::Study(parts),
            _ => Target::Design(parts),
        };
        Ok(KeyPath { key: key.into(), target })
    }

    /// Whether the key changes the sea or the crane motion (then the crane-tip tables cannot be
    /// shared between values).
    pub fn moves_the_sea(&self) -> bool {
        matches!(&self.target, Target::Study(p) if ["sea", "crane", "simulation"].contains(&p[0].as_str()))
    }

    fn table<'a>(
        &self,
        doc: &'a mut toml::Table,
        design: &str,
    ) -> Result<(&'a mut toml::Table, &[String]), KeyPathError> {
        let (entry, path): (&mut toml::Table, &[String]) = match &self.target {
            Target::Design(p) => (array_entry(doc, "design", design)?, p),
            Target::Case(name, p) => (array_entry(doc, "case", name)?, p),
            Target::Study(p) => (doc, p),
        };
        let mut t = entry;
        for k in &path[..path.len() - 1] {
            t = t
                .entry(k.clone())
                .or_insert_with(|| toml::Value::Table(toml::Table::new()))
                .as_table_mut()
                .ok_or_else(|| KeyPathError::NotATable { key: self.key.clone(), part: k.clone() })?;
        }
        Ok((t, &path[path.len() - 1..]))
    }

    /// Writes `value` into the study document, in design `design` for a design key.
    pub fn set(&self, doc: &mut toml::Table, design: &str, value: f64) -> Result<(), KeyPathError> {
        let key = self.key.clone();
        let (t, last) = self.table(doc, design)?;
        let v = match t.get(&last[0]) {
            Some(toml::Value::Integer(_)) if value.fract() == 0.0 => toml::Value::Integer(value as i64),
            Some(toml::Value::Integer(_)) => return Err(KeyPathError::NotWhole { key, value }),
            Some(toml::Value::Float(_)) | None => toml::Value::Float(value),
            Some(other) => return Err(KeyPathError::NotANumber { key, found: other.type_str() }),
        };
        t.insert(last[0].clone(), v);
        Ok(())
    }

    /// Writes any TOML `value` (a number, a flag, a name, a list) into the study document, in
    /// design `design` for a design key; whether the study admits it is for the study's checks.
    pub fn set_value(&self, doc: &mut toml::Table, design: &str, value: toml::Value) -> Result<(), KeyPathError> {
        let (t, last) = self.table(doc, design)?;
        t.insert(last[0].clone(), value);
        Ok(())
    }

    /// The value the study document gives the key, if it sets it.
    pub fn get_value(&self, doc: &toml::Table, design: &str) -> Option<toml::Value> {
        let mut d = doc.clone();
        let (t, last) = self.table(&mut d, design).ok()?;
        t.get(&last[0]).cloned()
    }

    /// The value in the study document, if the key is set.
    pub fn get(&self, doc: &toml::Table, design: &str) -> Option<f64> {
        match self.get_value(doc, design)? {
            toml::Value::Float(f) => Some(f),
            toml::Value::Integer(i) => Some(i as f64),
            _ => None,
        }
    }
}

fn array_entry<'a>(
    doc: &'a mut toml::Table,
    array: &'static str,
    name: &str,
) -> Result<&'a mut toml::Table, KeyPathError> {
    doc.get_mut(array)
        .and_then(|a| a.as_array_mut())
        .and_then(|a| a.iter_mut().find(|e| e.get("name").and_then(|n| n.as_str()) == Some(name)))
        .and_then(|e| e.as_table_mut())
        .ok_or_else(|| KeyPathError::NoEntry { array, name: name.into() })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paths_parse_read_and_write() {
        let k = KeyPath::parse("cylinder.bore_mm").unwrap();
        assert_eq!(k.target, Target::Design(vec!["cylinder".into(), "bore_mm".into()]));
        let c = KeyPath::parse("case.lc2.motor_displacement_l_per_rad").unwrap();
        assert_eq!(c.target, Target::Case("lc2".into(), vec!["motor_displacement_l_per_rad".into()]));
        assert!(KeyPath::parse("sea.hs_m").unwrap().moves_the_sea());
        assert_eq!(KeyPath::parse("case.x"), Err(KeyPathError::CaseWithoutName("case.x".into())));
        assert_eq!(KeyPath::parse("cylinder..bore"), Err(KeyPathError::Malformed("cylinder..bore".into())));
        let mut doc: toml::Table = toml::from_str(
            "[[design]]\nname = \"a\"\n[design.cylinder]\nbore_mm = 150.0\nn = 2\n[[case]]\nname = \"lc2\"",
        )
        .unwrap();
        assert_eq!(k.get(&doc, "a"), Some(150.0));
        k.set(&mut doc, "a", 170.0).unwrap();
        assert_eq!(k.get(&doc, "a"), Some(170.0));
        c.set(&mut doc, "a", 12.0).unwrap();
        assert_eq!(c.get(&doc, "a"), Some(12.0));
        let n = KeyPath::parse("cylinder.n").unwrap();
        assert!(matches!(n.set(&mut doc, "a", 2.5), Err(KeyPathError::NotWhole { .. })));
        assert!(matches!(k.set(&mut doc, "b", 1.0), Err(KeyPathError::NoEntry { array: "design", .. })));
    }
}
