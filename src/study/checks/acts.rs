//! Keys without effect, by one mechanism: a key declares where it acts (`acts` in its
//! [`params!`](crate::params) declaration, an [`Acts`] condition); a key set where its condition
//! fails changes nothing, and is refused with the condition and what the study has instead.
//! Where a `based_on` entry inherited it from its base (a shared base makes that common), it
//! is a warning that says how to leave it out.

use crate::study::params::{Acts, KeyError, ParamDoc, TableDoc, pretty_default, warn};
use crate::study::schema::all_tables;
use toml::Value;

/// One instance of a declared table in the document: its key path as errors write it
/// (`design[2](motor).pump`), its declared path (`design.pump`), the steps from the root to it
/// and its enclosing instance.
struct Instance<'a> {
    label: String,
    steps: Vec<Step>,
    table: &'a toml::Table,
    parent: Option<(&'a toml::Table, String)>,
}

#[derive(Clone)]
enum Step {
    Key(String),
    Index(usize),
}

/// Every instance of the declared table `path` (`design.pump`) in `doc`.
fn instances<'a>(doc: &'a toml::Table, path: &str) -> Vec<Instance<'a>> {
    let mut found = vec![Instance { label: String::new(), steps: Vec::new(), table: doc, parent: None }];
    let mut declared = String::new();
    for seg in path.split('.') {
        let mut next = Vec::new();
        for at in &found {
            let join = |s: String| if at.label.is_empty() { s } else { format!("{}.{s}", at.label) };
            let parent = Some((at.table, declared.clone()));
            match at.table.get(seg) {
                Some(Value::Table(t)) => next.push(Instance {
                    label: join(seg.to_string()),
                    steps: [at.steps.clone(), vec![Step::Key(seg.into())]].concat(),
                    table: t,
                    parent,
                }),
                Some(Value::Array(a)) => {
                    for (i, v) in a.iter().enumerate() {
                        let Value::Table(t) = v else { continue };
                        // the loader's labels: `design[2](motor)` for the named arrays
                        let name = t.get("name").and_then(Value::as_str).filter(|_| at.label.is_empty());
                        let label = match name {
                            Some(n) => format!("{seg}[{i}]({n})"),
                            None => format!("{seg}[{i}]"),
                        };
                        next.push(Instance {
                            label: join(label),
                            steps: [at.steps.clone(), vec![Step::Key(seg.into()), Step::Index(i)]].concat(),
                            table: t,
                            parent: parent.clone(),
                        });
                    }
                }
                _ => {}
            }
        }
        declared = if declared.is_empty() { seg.to_string() } else { format!("{declared}.{seg}") };
        found = next;
    }
    found
}

/// The value at `steps` of `doc`, if the document has it.
fn at<'a>(doc: &'a toml::Table, steps: &[Step]) -> Option<&'a Value> {
    let mut v: Option<&Value> = None;
    for (k, s) in steps.iter().enumerate() {
        v = match (s, k) {
            (Step::Key(key), 0) => doc.get(key),
            (Step::Key(key), _) => v?.as_table()?.get(key),
            (Step::Index(i), _) => v?.as_array()?.get(*i),
        };
    }
    v
}

/// A key's value as a study file writes it: `hull`, `true`, `0.02`.
fn written(v: &Value) -> String {
    match v {
        Value::String(s) => s.clone(),
        other => other.to_string(),
    }
}

/// Where a condition's path leads from `here`: the table it reads (`None` when the study has
/// none there), the key's declaration, the key, and how a message names it; `None` when the path
/// names no declared key.
struct Located<'a> {
    table: Option<&'a toml::Table>,
    doc: &'a ParamDoc,
    key: &'a str,
    name: String,
}

/// `path` from `here`: a sibling (`kind`), a key of the enclosing table (`../supply.kind`) or of
/// the document (`/sea.kind`).
fn locate<'a>(
    root: &'a toml::Table,
    tables: &'a [TableDoc],
    here: &Instance<'a>,
    declared: &str,
    path: &'a str,
) -> Option<Located<'a>> {
    let (table, doc_path, key, name) = match (path.strip_prefix('/'), path.strip_prefix("../")) {
        (Some(abs), _) => {
            let (t, k) = abs.rsplit_once('.')?;
            (root.get(t).and_then(Value::as_table), t.to_string(), k, abs.to_string())
        }
        (None, Some(rest)) => {
            let (parent, parent_path) = here.parent.as_ref()?;
            let (sub, k) = rest.rsplit_once('.')?;
            (parent.get(sub).and_then(Value::as_table), format!("{parent_path}.{sub}"), k, rest.to_string())
        }
        (None, None) => (Some(here.table), declared.to_string(), path, path.to_string()),
    };
    let doc = tables.iter().find(|t| t.table == doc_path).and_then(|t| t.params.iter().find(|p| p.key == key))?;
    Some(Located { table, doc, key, name })
}

/// The defaults read so far, by the address and length of their declared text.
type Defaults = std::sync::Mutex<std::collections::HashMap<(usize, usize), Option<Value>>>;

/// A key's declared default as a TOML value (`None`: unset or required), read once per key.
fn default_value(p: &ParamDoc) -> Option<Value> {
    use std::sync::OnceLock;
    static READ: OnceLock<Defaults> = OnceLock::new();
    let d = p.default?;
    let at = (d.as_ptr() as usize, d.len());
    let cache = READ.get_or_init(Default::default);
    if let Some(v) = cache.lock().expect("not poisoned").get(&at) {
        return v.clone();
    }
    let pretty = pretty_default(d);
    let v = (pretty != "None")
        .then(|| toml::from_str::<toml::Table>(&format!("v = {pretty}")).ok().and_then(|t| t.get("v").cloned()))
        .flatten();
    cache.lock().expect("not poisoned").insert(at, v.clone());
    v
}

/// Whether `v` is the key's declared default (a number whether written `2` or `2.0`).
fn is_default(p: &ParamDoc, v: &Value) -> bool {
    let number = |v: &Value| v.as_float().or(v.as_integer().map(|i| i as f64));
    match default_value(p) {
        Some(d) => d == *v || number(&d).is_some_and(|a| number(v) == Some(a)),
        None => false,
    }
}

/// The value the file gives the key at `path` other than its default (`None`: not given, or
/// given at its default).
fn given(root: &toml::Table, tables: &[TableDoc], here: &Instance, declared: &str, path: &str) -> Option<Value> {
    let at = locate(root, tables, here, declared, path)?;
    let v = at.table?.get(at.key)?;
    (!is_default(at.doc, v)).then(|| v.clone())
}

/// The key a condition says must not be given beside this one, when that is why it fails.
fn contradicted_by(
    root: &toml::Table,
    tables: &[TableDoc],
    here: &Instance,
    declared: &str,
    c: &Acts,
) -> Option<&'static str> {
    match *c {
        Acts::Unset(p) => given(root, tables, here, declared, p).is_some().then_some(p),
        Acts::All(cs) => cs.iter().find_map(|c| contradicted_by(root, tables, here, declared, c)),
        _ => None,
    }
}

/// The condition evaluated: `Some(holds)`, or `None` when a value it reads cannot be told
/// (a required key missing: that key's own error says so). `facts` gathers what the study has.
fn holds(
    root: &toml::Table,
    tables: &[TableDoc],
    here: &Instance,
    declared: &str,
    c: &Acts,
    facts: &mut Vec<String>,
) -> Option<bool> {
    // the value a path reads (its default when not given) and how a message names it; `None`
    // when it cannot be told (a table the study has not, whose key has no default)
    let value = |path: &str, facts: &mut Vec<String>| -> Option<(Option<Value>, String)> {
        let at = locate(root, tables, here, declared, path)?;
        let given = at.table.and_then(|t| t.get(at.key)).cloned();
        if at.table.is_none() && at.doc.default.is_none() {
            return None;
        }
        let r = (given.or_else(|| default_value(at.doc)), at.name);
        let said = match &r.0 {
            Some(v) => format!("`{}` is `{}`", r.1, written(v)),
            None => format!("`{}` is unset", r.1),
        };
        if !facts.contains(&said) {
            facts.push(said);
        }
        Some(r)
    };
    match *c {
        Acts::Set(p) => Some(value(p, facts)?.0.is_some()),
        Acts::Is(p, vs) => {
            let (v, _) = value(p, facts)?;
            let v = v?; // required and missing: its own error
            Some(vs.contains(&written(&v).as_str()))
        }
        Acts::Positive(p) => {
            let (v, _) = value(p, facts)?;
            Some(v.as_ref().and_then(|v| v.as_float().or(v.as_integer().map(|i| i as f64))).is_some_and(|x| x > 0.0))
        }
        Acts::Unset(p) => Some(given(root, tables, here, declared, p).is_none()),
        Acts::Any(cs) => {
            let mut any = Some(false);
            for c in cs {
                match holds(root, tables, here, declared, c, facts) {
                    Some(true) => return Some(true),
                    None => any = None,
                    Some(false) => {}
                }
            }
            any
        }
        Acts::All(cs) => {
            let mut all = Some(true);
            for c in cs {
                match holds(root, tables, here, declared, c, facts) {
                    Some(false) => return Some(false),
                    None => all = None,
                    Some(true) => {}
                }
            }
            all
        }
    }
}

/// Every declared key of `merged` (the document after `based_on`) set where it does not act:
/// refused when `own` (the document as written) sets it there, warned when it was inherited.
pub fn keys_without_effect(merged: &toml::Table, own: &toml::Table, errs: &mut Vec<KeyError>) {
    let tables = all_tables();
    for t in &tables {
        if !t.params.iter().any(|p| p.acts.is_some()) {
            continue;
        }
        for here in instances(merged, t.table) {
            for p in t.params.iter().filter(|p| here.table.contains_key(p.key)) {
                let Some(c) = &p.acts else { continue };
                // a key set to its default says what holds anyway
                if here.table.get(p.key).is_some_and(|v| is_default(p, v)) {
                    continue;
                }
                let mut facts = Vec::new();
                if holds(merged, &tables, &here, t.table, c, &mut facts) != Some(false) {
                    continue;
                }
                let key = format!("{}.{}", here.label, p.key);
                let (message, fix) = match contradicted_by(merged, &tables, &here, t.table, c) {
                    // two keys that say one thing two ways
                    Some(other) => (
                        format!(
                            "contradicts `{}`, which is given too: the two say one thing two ways (it acts only when {c})",
                            other.trim_start_matches('/').trim_start_matches("../")
                        ),
                        "keep one",
                    ),
                    None => (format!("has no effect: it acts only when {c}, and {}", facts.join(", ")), "remove it"),
                };
                let steps = [here.steps.clone(), vec![Step::Key(p.key.into())]].concat();
                if at(own, &steps).is_some() {
                    errs.push(KeyError::new(key, format!("{message}; {fix}")));
                } else {
                    // inherited: the path inside the entry, for its `drop`
                    let inside = key.split_once('.').map_or(p.key, |(_, rest)| rest);
                    warn(
                        &key,
                        &format!("{message}; inherited through `based_on` (leave it out with `drop = [\"{inside}\"]`)"),
                    );
                }
            }
        }
    }
}

/// The search variables (`[[variable]]` of `optimise` or `tune`) whose key has no effect in a
/// design they search: each key set, at its lower bound, in each design `searched` gives it,
/// and refused at `variable[i].key` where it would not act (a notch width searched on a
/// controller without a notch fits nothing).
pub fn variables_without_effect(
    merged: &toml::Table,
    variables: &[crate::study::schema::VariableSpec],
    searched: &dyn Fn(&crate::study::schema::VariableSpec) -> Vec<String>,
    errs: &mut Vec<KeyError>,
) {
    for (i, v) in variables.iter().enumerate() {
        let Ok(path) = crate::study::keypath::KeyPath::parse(&v.key) else { continue };
        for design in searched(v) {
            let mut doc = merged.clone();
            if path.set(&mut doc, &design, v.min).is_err() {
                continue;
            }
            let mut found = Vec::new();
            keys_without_effect(&doc, &doc, &mut found);
            let last = v.key.rsplit('.').next().unwrap_or(&v.key);
            if let Some(e) = found.iter().find(|e| e.key.ends_with(&format!(".{last}"))) {
                let why = e.message.trim_end_matches("; remove it");
                errs.push(KeyError::new(
                    format!("variable[{i}].key"),
                    format!("`{}` in design `{design}` {why}: the search would fit nothing; search another key, or give the design what it needs", v.key),
                ));
                break;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The conditions' leaves: (path, values compared, or none for `Set`/`Positive`).
    fn leaves(c: &Acts, out: &mut Vec<(&'static str, Option<&'static [&'static str]>, bool)>) {
        match *c {
            Acts::Set(p) => out.push((p, None, false)),
            Acts::Is(p, vs) => out.push((p, Some(vs), false)),
            Acts::Positive(p) => out.push((p, None, true)),
            Acts::Unset(p) => out.push((p, None, false)),
            Acts::Any(cs) | Acts::All(cs) => cs.iter().for_each(|c| leaves(c, out)),
        }
    }

    /// A condition that names a key no table declares, or a value its key has not, would
    /// never (or always) hold: every declaration is checked against the schema.
    #[test]
    fn every_condition_names_a_declared_key_and_its_spelling() {
        let tables = all_tables();
        let mut n = 0;
        for t in &tables {
            for p in t.params {
                let Some(c) = &p.acts else { continue };
                let mut ls = Vec::new();
                leaves(c, &mut ls);
                for (path, values, numeric) in ls {
                    let (table, key) = if let Some(abs) = path.strip_prefix('/') {
                        let (t, k) = abs.rsplit_once('.').unwrap();
                        (t.to_string(), k)
                    } else if let Some(rest) = path.strip_prefix("../") {
                        let (sub, k) = rest.rsplit_once('.').unwrap();
                        let parent = t.table.rsplit_once('.').map_or("", |(a, _)| a);
                        (format!("{parent}.{sub}"), k)
                    } else {
                        (t.table.to_string(), path)
                    };
                    let target = tables
                        .iter()
                        .find(|d| d.table == table)
                        .and_then(|d| d.params.iter().find(|q| q.key == key))
                        .unwrap_or_else(|| panic!("{}.{}: `{path}` is not a declared key", t.table, p.key));
                    if numeric {
                        assert!(
                            ["f64", "u64", "Option<f64>"].contains(&target.ty),
                            "{}.{}: `{path}` is not a number",
                            t.table,
                            p.key
                        );
                    }
                    for v in values.unwrap_or(&[]) {
                        let spelled = if target.ty == "bool" {
                            ["true", "false"].contains(v)
                        } else {
                            target.doc.contains(&format!("`{v}`"))
                        };
                        assert!(spelled, "{}.{}: `{v}` is not a value of `{path}` ({})", t.table, p.key, target.doc);
                    }
                    n += 1;
                }
            }
        }
        assert!(n >= 40, "{n} conditions");
    }
}
