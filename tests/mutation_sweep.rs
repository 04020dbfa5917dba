//! The mutation sweep: every key the schema declares, in every table of every shipped study
//! that has that table, given a wrong type, nan, ±inf, 0, −1, 1e300 and 1e-300, deleted, and
//! given an unknown sibling; every table header duplicated. Each mutated study goes through
//! the loader and the work estimate only (no simulation): each must load cleanly or be refused
//! with a key error that names a key, never panic. A key declared later is covered without
//! anyone listing it here. A key that declares where it acts is also set where it may not: it
//! loads, or is refused naming it; a key and the key it contradicts (its declaration's
//! `Unset`) are set together and refused naming both. No message claims the study lacks a
//! table, design or case it has (one error said once: a table that failed is not reported again
//! as absent).

use heavecomp::study::params::ParamDoc;
use heavecomp::study::schema::all_tables;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::{Path, PathBuf};
use toml::Value;

/// The tables at `path` (`design.valve`: the `valve` table of every design) in `doc`, as key
/// paths into it (`design[2].valve`) with a way back to each.
fn instances(doc: &toml::Table, path: &str) -> Vec<Vec<Step>> {
    let mut found = vec![Vec::new()];
    for seg in path.split('.') {
        let mut next = Vec::new();
        for at in found {
            let table = if at.is_empty() { Some(doc) } else { get(doc, &at).and_then(|v| v.as_table()) };
            match table.and_then(|t| t.get(seg)) {
                Some(Value::Table(_)) => next.push([at.clone(), vec![Step::Key(seg.into())]].concat()),
                Some(Value::Array(a)) => {
                    for (i, v) in a.iter().enumerate() {
                        if v.is_table() {
                            next.push([at.clone(), vec![Step::Key(seg.into()), Step::Index(i)]].concat());
                        }
                    }
                }
                _ => {}
            }
        }
        found = next;
    }
    found
}

#[derive(Debug, Clone)]
enum Step {
    Key(String),
    Index(usize),
}

impl Step {
    fn key(&self) -> Option<&str> {
        match self {
            Step::Key(k) => Some(k),
            Step::Index(_) => None,
        }
    }
}

fn get<'a>(doc: &'a toml::Table, at: &[Step]) -> Option<&'a Value> {
    let mut v: &Value = doc.get(match at.first() {
        Some(Step::Key(k)) => k,
        None => return None,
        _ => unreachable!(),
    })?;
    for s in &at[1..] {
        v = match s {
            Step::Key(k) => v.as_table()?.get(k)?,
            Step::Index(i) => v.as_array()?.get(*i)?,
        };
    }
    Some(v)
}

fn table_mut<'a>(doc: &'a mut toml::Table, at: &[Step]) -> &'a mut toml::Table {
    let Step::Key(k) = &at[0] else { unreachable!() };
    let mut v = doc.get_mut(k).unwrap();
    for s in &at[1..] {
        v = match s {
            Step::Key(k) => v.as_table_mut().unwrap().get_mut(k).unwrap(),
            Step::Index(i) => v.as_array_mut().unwrap().get_mut(*i).unwrap(),
        };
    }
    v.as_table_mut().unwrap()
}

/// The mutations of one key: (label, new value or none for deletion).
fn mutations(p: &ParamDoc, present: Option<&Value>) -> Vec<(&'static str, Option<Value>)> {
    let wrong_type = match present {
        Some(Value::String(_)) => Value::Integer(7),
        _ => Value::String("wrong".into()),
    };
    let mut out = vec![
        ("wrong type", Some(wrong_type)),
        ("nan", Some(Value::Float(f64::NAN))),
        ("inf", Some(Value::Float(f64::INFINITY))),
        ("-inf", Some(Value::Float(f64::NEG_INFINITY))),
        ("0", Some(Value::Float(0.0))),
        ("-1", Some(Value::Float(-1.0))),
        ("1e300", Some(Value::Float(1e300))),
        ("1e-300", Some(Value::Float(1e-300))),
    ];
    if present.is_some() {
        out.push(("deleted", None));
    }
    let _ = p;
    out
}

struct Outcome {
    loaded: usize,
    refused: usize,
    /// Messages that say the study lacks a table, design or case it has.
    false_claims: Vec<String>,
    /// Keys that declare where they act, set where they do not, refused as without effect.
    without_effect: usize,
    /// Pairs of keys that say one thing two ways, both set, refused naming both.
    contradictions: usize,
}

/// The sibling keys a declaration says must not be given beside its key.
fn unset_partners(a: &heavecomp::study::params::Acts, out: &mut Vec<&'static str>) {
    use heavecomp::study::params::Acts;
    match *a {
        Acts::Unset(p) if !p.contains('/') => out.push(p),
        Acts::Any(cs) | Acts::All(cs) => cs.iter().for_each(|c| unset_partners(c, out)),
        _ => {}
    }
}

/// A value `p` admits other than its default, for a key that declares where it acts: the
/// opposite of a flag, a number inside its allowed range, a text, a list; `None` for kinds of
/// key not drawn.
fn admissible_other_value(p: &ParamDoc) -> Option<Value> {
    use heavecomp::study::params::Check;
    if p.ty == "bool" {
        return Some(Value::Boolean(p.default != Some("true")));
    }
    if p.ty.contains("String") && !p.ty.contains("Vec") {
        return Some(Value::String("set-by-the-sweep".into()));
    }
    if p.ty == "Option<Vec<f64>>" || p.ty == "Vec<f64>" {
        return Some(Value::Array(vec![Value::Float(0.37), Value::Float(0.5)]));
    }
    if !["f64", "Option<f64>", "u64"].contains(&p.ty) {
        return None;
    }
    let x = match p.check? {
        Check::Range(a, b) | Check::AboveUpTo(a, b) => a + 0.37 * (b - a),
        Check::Positive | Check::NonNegative => 0.37,
    };
    Some(if p.ty == "u64" { Value::Integer(x.round().max(1.0) as i64) } else { Value::Float(x) })
}

/// The study with `key` set at a table where its `acts` condition may fail: it loads (the
/// condition holds), or is refused cleanly; an error saying a key has no effect names that
/// key, none other (the shipped study had none).
fn try_without_effect(path: &Path, doc: toml::Table, key: &str, what: &str, out: &mut Outcome) {
    let r = catch_unwind(AssertUnwindSafe(|| heavecomp::study::from_document(path, doc)));
    match r {
        Err(_) => panic!("{}: {what}: the loader panicked", path.display()),
        Ok(Ok(_)) => out.loaded += 1,
        Ok(Err(e)) => {
            for k in e.errors.iter().filter(|k| k.message.starts_with("has no effect")) {
                assert!(k.key.ends_with(&format!(".{key}")), "{}: {what}: `{}`: {}", path.display(), k.key, k.message);
                out.without_effect += 1;
            }
            out.refused += 1;
        }
    }
}

/// The words before a table's name that say the study does not have it.
const ABSENCE_WORDS: [&str; 6] = ["needs a ", "needs an ", "no ", "has no ", "without a ", "without "];

/// Where `message` (of the error at `key`) says the study lacks a table, or has no design or
/// case of a name, that `doc` has: what it claims. A follow-up error of a table that failed
/// on its own reads this way ("needs a `[vessel]`" of a study whose `[vessel]` was refused).
fn false_absence(doc: &toml::Table, key: &str, message: &str) -> Option<String> {
    // "no design named `x`", "no [[case]] named `x`"
    for array in ["design", "case", "rig"] {
        for lead in [format!("no {array} named `"), format!("no [[{array}]] named `")] {
            if let Some(k) = message.find(&lead) {
                let rest = &message[k + lead.len()..];
                let name = &rest[..rest.find('`').unwrap_or(rest.len())];
                let has = doc
                    .get(array)
                    .and_then(Value::as_array)
                    .is_some_and(|a| a.iter().any(|t| t.get("name").and_then(Value::as_str) == Some(name)));
                if has {
                    return Some(format!("the study has a {array} named `{name}`"));
                }
            }
        }
    }
    // "needs a `[vessel]`", "no [[variable]]", "has no [design.sizing] table"
    let mut at = 0;
    while let Some(k) = message[at..].find('[') {
        let open = at + k;
        let inner_from = if message[open..].starts_with("[[") { open + 2 } else { open + 1 };
        let Some(close) = message[inner_from..].find(']') else { break };
        let name = &message[inner_from..inner_from + close];
        at = inner_from + close;
        let before = message[..open].trim_end_matches('`');
        if !ABSENCE_WORDS.iter().any(|w| before.ends_with(w)) || name.is_empty() || name.contains(' ') {
            continue;
        }
        let present = match name.split_once('.') {
            None => doc.contains_key(name),
            // `[design.sizing]` in an error of `design[2]…`: that design's table
            Some((array, sub)) => {
                let index = key
                    .strip_prefix(array)
                    .and_then(|r| r.strip_prefix('['))
                    .and_then(|r| r[..r.find(']').unwrap_or(0)].parse::<usize>().ok());
                match (index, doc.get(array)) {
                    (Some(i), Some(Value::Array(a))) => a.get(i).and_then(|t| t.get(sub)).is_some(),
                    (None, Some(Value::Table(t))) => t.contains_key(sub),
                    _ => false,
                }
            }
        };
        if present {
            return Some(format!("the study has [{name}]"));
        }
    }
    None
}

/// Loads `doc` as the study at `path` and estimates its work; panics (with what was mutated)
/// on a panic inside, or on a refusal without a key or a message.
fn try_load(path: &Path, doc: toml::Table, what: &str, out: &mut Outcome) {
    let r = catch_unwind(AssertUnwindSafe(|| match heavecomp::study::from_document(path, doc.clone()) {
        Ok(s) => {
            let w = heavecomp::study::budget::study_work(&s);
            assert!(w.steps.is_finite() && w.steps >= 0.0, "{what}: work estimate {}", w.steps);
            let _ = heavecomp::study::budget::check_study(&s, &Default::default());
            Ok(())
        }
        Err(e) => Err(e),
    }));
    match r {
        Err(_) => panic!("{}: {what}: the loader panicked", path.display()),
        Ok(Ok(())) => {
            if std::env::var_os("MUTATION_SWEEP_LIST").is_some() {
                eprintln!("loaded: {}: {what}", path.file_name().unwrap().to_string_lossy());
            }
            out.loaded += 1
        }
        Ok(Err(e)) => {
            assert!(!e.errors.is_empty(), "{}: {what}: refused without an error", path.display());
            for k in &e.errors {
                assert!(!k.message.trim().is_empty(), "{}: {what}: an error without a message", path.display());
                if let Some(claim) = false_absence(&doc, &k.key, &k.message) {
                    out.false_claims.push(format!(
                        "{}: {what}: `{}`: {} — {claim}",
                        path.file_name().unwrap().to_string_lossy(),
                        k.key,
                        k.message
                    ));
                }
            }
            out.refused += 1;
        }
    }
}

fn shipped() -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("studies");
    let mut v: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    v.sort();
    v
}

/// Every mutation of one study: the outcome and the declared keys it reached.
fn sweep_study(
    path: &Path,
    tables: &[heavecomp::study::params::TableDoc],
    create: &[&str],
) -> (Outcome, std::collections::BTreeSet<String>) {
    let path = path.to_path_buf();
    let mut out = Outcome { loaded: 0, refused: 0, false_claims: Vec::new(), without_effect: 0, contradictions: 0 };
    let mut keys_covered = std::collections::BTreeSet::new();
    let text = std::fs::read_to_string(&path).unwrap();
    let mut doc: toml::Table = toml::from_str(&text).unwrap();
    // the site's ten-year record is read at every load (90 s for site A's mutations): its
    // first 2000 hours (tests/data, the same columns) keep every key and take seconds
    if let Some(Value::Table(o)) = doc.get_mut("operability")
        && o.contains_key("record")
    {
        let short = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/sea_states_A_first2000h.csv");
        o.insert("record".into(), Value::String(short.display().to_string()));
    }
    let original = doc;
    for t in tables {
        // a table no shipped study has: created empty under every instance of its parent, for
        // its own mutations only
        let mut doc = original.clone();
        if create.contains(&t.table) {
            let (parent, name) = t.table.rsplit_once('.').unwrap_or(("", t.table));
            let parents = if parent.is_empty() { vec![Vec::new()] } else { instances(&doc, parent) };
            for at in parents {
                let tab = if at.is_empty() { &mut doc } else { table_mut(&mut doc, &at) };
                tab.insert(name.to_string(), Value::Table(toml::Table::new()));
            }
        }
        for at in instances(&doc, t.table) {
            let here = table_mut(&mut doc.clone(), &at).clone();
            for p in t.params {
                keys_covered.insert(format!("{}.{}", t.table, p.key));
                for (label, value) in mutations(p, here.get(p.key)) {
                    let mut m = doc.clone();
                    let tab = table_mut(&mut m, &at);
                    match value {
                        Some(v) => {
                            tab.insert(p.key.into(), v);
                        }
                        None => {
                            tab.remove(p.key);
                        }
                    }
                    try_load(&path, m, &format!("{}.{} = {label}", t.table, p.key), &mut out);
                }
            }
            // a key set where it may not act: loads, or is refused naming it
            for p in t.params.iter().filter(|p| p.acts.is_some() && !here.contains_key(p.key)) {
                let Some(v) = admissible_other_value(p) else { continue };
                let mut m = doc.clone();
                table_mut(&mut m, &at).insert(p.key.into(), v);
                try_without_effect(&path, m, p.key, &format!("{}.{} set", t.table, p.key), &mut out);
            }
            // a key and the key it contradicts, both set: refused naming the first, and the
            // other in its message
            for p in t.params.iter() {
                let mut partners = Vec::new();
                if let Some(a) = &p.acts {
                    unset_partners(a, &mut partners);
                }
                for q in partners.iter().filter_map(|q| t.params.iter().find(|x| x.key == *q)) {
                    let (Some(v), Some(w)) = (admissible_other_value(p), admissible_other_value(q)) else { continue };
                    let mut m = doc.clone();
                    let tab = table_mut(&mut m, &at);
                    tab.insert(p.key.into(), v);
                    tab.insert(q.key.into(), w);
                    let what = format!("{}.{} with {}", t.table, p.key, q.key);
                    let r = catch_unwind(AssertUnwindSafe(|| heavecomp::study::from_document(&path, m)));
                    let e = match r {
                        Err(_) => panic!("{}: {what}: the loader panicked", path.display()),
                        Ok(Ok(_)) => panic!("{}: {what}: loaded", path.display()),
                        Ok(Err(e)) => e,
                    };
                    assert!(
                        e.errors.iter().any(|k| k.key.ends_with(&format!(".{}", p.key))
                            && (k.message.contains(&format!("`{}`", q.key)) || k.message.starts_with("has no effect"))),
                        "{}: {what}: {e}",
                        path.display()
                    );
                    out.contradictions += 1;
                    out.refused += 1;
                }
            }
            // an unknown sibling is refused by name
            let mut m = doc.clone();
            table_mut(&mut m, &at).insert("not_a_key_s".into(), Value::Float(1.0));
            let r = heavecomp::study::from_document(&path, m);
            let e = r.err().unwrap_or_else(|| panic!("{}: an unknown key in {} loaded", path.display(), t.table));
            assert!(e.to_string().contains("not_a_key_s"), "{}: {e}", path.display());
            out.refused += 1;
        }
    }
    // every table header given again at the end: a TOML error with its line, or (a header
    // under an array of tables, which TOML reads as the last entry's) a clean load or key
    // error
    for (n, line) in text.lines().enumerate() {
        let l = line.trim();
        if l.starts_with('[') && !l.starts_with("[[") {
            let twice = format!("{text}\n{l}\n");
            let r = catch_unwind(|| heavecomp::study::parse(&path, &twice))
                .unwrap_or_else(|_| panic!("{}: duplicated {l} (line {}) panicked", path.display(), n + 1));
            match r {
                Ok(_) => out.loaded += 1,
                Err(e) => {
                    assert!(!e.errors.is_empty() && !e.to_string().trim().is_empty(), "{}: {l}", path.display());
                    out.refused += 1;
                }
            }
        }
    }
    (out, keys_covered)
}

#[test]
fn every_declared_key_of_every_shipped_study_mutated_loads_or_is_refused_cleanly() {
    let t0 = std::time::Instant::now();
    let tables = all_tables();
    // the studies in parallel (each mutation is independent; the outcome is a count)
    use rayon::prelude::*;
    let studies = shipped();
    let docs: Vec<toml::Table> =
        studies.iter().map(|p| toml::from_str(&std::fs::read_to_string(p).unwrap()).unwrap()).collect();
    let create: Vec<&str> =
        tables.iter().map(|t| t.table).filter(|t| docs.iter().all(|d| instances(d, t).is_empty())).collect();
    let per_study: Vec<(Outcome, std::collections::BTreeSet<String>)> = studies
        .par_iter()
        .map(|path| {
            // the tables no shipped study has go into the TMS study
            let here: &[&str] = if path.ends_with("tms_rotational.toml") { &create } else { &[] };
            sweep_study(path, &tables, here)
        })
        .collect();
    let mut out = Outcome { loaded: 0, refused: 0, false_claims: Vec::new(), without_effect: 0, contradictions: 0 };
    let mut keys_covered = std::collections::BTreeSet::new();
    for (o, k) in per_study {
        out.loaded += o.loaded;
        out.refused += o.refused;
        out.false_claims.extend(o.false_claims);
        out.without_effect += o.without_effect;
        out.contradictions += o.contradictions;
        keys_covered.extend(k);
    }
    let total = out.loaded + out.refused;
    eprintln!(
        "mutation sweep: {total} mutated studies ({} loaded, {} refused) over {} declared keys in {:.1} s",
        out.loaded,
        out.refused,
        keys_covered.len(),
        t0.elapsed().as_secs_f64()
    );
    // every declared key is reached: each table sits in at least one shipped study
    let declared: std::collections::BTreeSet<String> =
        tables.iter().flat_map(|t| t.params.iter().map(move |p| format!("{}.{}", t.table, p.key))).collect();
    let missed: Vec<&String> = declared.difference(&keys_covered).collect();
    assert!(missed.is_empty(), "declared keys no shipped study reaches: {missed:?}");
    assert!(total >= 30_000, "{total} mutations");
    // keys without effect: refused where they cannot act, across the shipped studies
    eprintln!("mutation sweep: {} keys set where they do not act, refused as without effect", out.without_effect);
    assert!(out.without_effect >= 200, "{} keys without effect refused", out.without_effect);
    eprintln!("mutation sweep: {} pairs of keys that contradict, refused naming both", out.contradictions);
    assert!(out.contradictions >= 20, "{} contradicting pairs refused", out.contradictions);
    // one error said once: no follow-up of a failed table claims the study lacks what it has;
    // grouped by what the message says (its text after the mutation), one example each
    let mut kinds: std::collections::BTreeMap<&str, (usize, &String)> = Default::default();
    for c in &out.false_claims {
        let said = c.splitn(3, ": ").nth(2).unwrap_or(c);
        kinds.entry(said).or_insert((0, c)).0 += 1;
    }
    assert!(
        out.false_claims.is_empty(),
        "{} messages in {} kinds claim the study lacks what it has:\n{}",
        out.false_claims.len(),
        kinds.len(),
        kinds.values().map(|(n, c)| format!("{n} × {c}")).collect::<Vec<_>>().join("\n")
    );
}

/// A CSV line as a spreadsheet in a decimal-comma locale writes it: quoted fields, `;`, commas.
fn as_spreadsheet(text: &str) -> String {
    let lines: Vec<String> = text
        .lines()
        .map(|l| {
            if l.trim_start().starts_with('#') || l.trim().is_empty() {
                l.to_string()
            } else {
                l.split(',').map(|c| format!("\"{}\"", c.trim().replace('.', ","))).collect::<Vec<_>>().join(";")
            }
        })
        .collect();
    format!("\u{feff}{}\r\n", lines.join("\r\n"))
}

/// Tables in other units and files as other programs write them, for every data file a shipped
/// study reads: its `[vessel]` RAO table, its `operability.record` and its `[[variable]]`
/// catalogues, written as a spreadsheet in a decimal-comma locale writes them, load to the same
/// figures; its RAO table in another unit (periods as rad/s, heave in cm, rotations in rad) is
/// refused at `vessel.file`. A table a study reads later is covered without being listed here.
#[test]
fn every_shipped_data_file_as_spreadsheets_write_it_reads_the_same_and_in_other_units_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let (mut read, mut refused) = (0, 0);
    for path in shipped() {
        let mut doc: toml::Table = toml::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
        if let Some(Value::Table(o)) = doc.get_mut("operability")
            && o.contains_key("record")
        {
            let short = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/sea_states_A_first2000h.csv");
            o.insert("record".into(), Value::String(short.display().to_string()));
        }
        let Ok(original) = heavecomp::study::from_document(&path, doc.clone()) else { continue };
        let folder = path.parent().unwrap();
        let stem = path.file_stem().unwrap().to_string_lossy().into_owned();
        // (the key's steps, the file as the study names it)
        let mut files: Vec<(Vec<Step>, String)> = Vec::new();
        let csv_vessel = doc.get("vessel").is_some_and(|v| {
            v.get("kind").and_then(Value::as_str) == Some("rao-table")
                && v.get("format").and_then(Value::as_str).is_none_or(|f| f == "csv")
        });
        if let (true, Some(f)) = (csv_vessel, doc.get("vessel").and_then(|v| v.get("file")).and_then(Value::as_str)) {
            files.push((vec![Step::Key("vessel".into()), Step::Key("file".into())], f.to_string()));
        }
        if let Some(f) = doc.get("operability").and_then(|o| o.get("record")).and_then(Value::as_str) {
            files.push((vec![Step::Key("operability".into()), Step::Key("record".into())], f.to_string()));
        }
        for (i, v) in doc.get("variable").and_then(Value::as_array).into_iter().flatten().enumerate() {
            if let Some(f) = v.get("catalogue").and_then(Value::as_str) {
                files.push((
                    vec![Step::Key("variable".into()), Step::Index(i), Step::Key("catalogue".into())],
                    f.to_string(),
                ));
            }
        }
        for (n, (steps, file)) in files.iter().enumerate() {
            let source = folder.join(file);
            let text = std::fs::read_to_string(&source).unwrap();
            let with_file = |name: &str, content: String| {
                let p = dir.path().join(format!("{stem}-{n}-{name}.csv"));
                std::fs::write(&p, content).unwrap();
                let mut m = doc.clone();
                let (last, table) = steps.split_last().unwrap();
                let Step::Key(last) = last else { unreachable!() };
                table_mut(&mut m, table).insert(last.clone(), Value::String(p.display().to_string()));
                m
            };
            let what = format!("{}: {file}", path.display());
            let sheet = heavecomp::study::from_document(&path, with_file("sheet", as_spreadsheet(&text)))
                .unwrap_or_else(|e| panic!("{what} as a spreadsheet writes it: {e}"));
            // the same figures
            if let (Some(a), Some(b)) = (&original.vessel, &sheet.vessel) {
                for w in [0.3, 0.6, 1.0, 1.5] {
                    for dof in [heavecomp::vessel::rao::Dof::Heave, heavecomp::vessel::rao::Dof::Pitch] {
                        use heavecomp::vessel::rao::Raos;
                        let (x, y) = (a.raos.rao(dof, w, 180.0), b.raos.rao(dof, w, 180.0));
                        assert!((x - y).norm() <= 1e-12 * x.norm().max(1e-9), "{what}: {dof:?} at {w} rad/s");
                    }
                }
            }
            if let (Some(a), Some(b)) = (&original.operability, &sheet.operability) {
                assert_eq!(format!("{:?}", a.table), format!("{:?}", b.table), "{what}: the scatter table");
            }
            for (a, b) in original.catalogues.iter().zip(&sheet.catalogues) {
                if let (Some(a), Some(b)) = (a, b) {
                    assert_eq!((&a.columns, &a.rows), (&b.columns, &b.rows), "{what}: the catalogue");
                }
            }
            read += 1;
            if steps[0].key() != Some("vessel") {
                continue;
            }
            // the RAO table in other units
            let scaled = |f: &dyn Fn(&mut Vec<String>)| -> String {
                text.lines()
                    .map(|l| {
                        if l.starts_with('#') || l.starts_with("period_s") {
                            return l.to_string();
                        }
                        let mut c: Vec<String> = l.split(',').map(String::from).collect();
                        f(&mut c);
                        c.join(",")
                    })
                    .collect::<Vec<_>>()
                    .join("\n")
            };
            let num = |s: &str| s.trim().parse::<f64>().unwrap();
            let slips: [(&str, String); 3] = [
                ("omega", scaled(&|c| c[0] = format!("{}", std::f64::consts::TAU / num(&c[0])))),
                (
                    "cm",
                    scaled(&|c| {
                        if c[2] == "heave" {
                            c[3] = format!("{}", 100.0 * num(&c[3]))
                        }
                    }),
                ),
                (
                    "rad",
                    scaled(&|c| {
                        if ["roll", "pitch", "yaw"].contains(&c[2].as_str()) {
                            c[3] = format!("{}", num(&c[3]).to_radians())
                        }
                    }),
                ),
            ];
            for (name, content) in slips {
                let e = heavecomp::study::from_document(&path, with_file(name, content))
                    .err()
                    .unwrap_or_else(|| panic!("{what} in {name}: loaded"));
                assert!(
                    e.errors.iter().any(|k| k.key == "vessel.file" || k.key == "vessel.wave_heading_deg"),
                    "{what} in {name}: {e}"
                );
                refused += 1;
            }
        }
    }
    eprintln!("data files: {read} read as spreadsheets write them, {refused} tables in other units refused");
    assert!(read >= 10 && refused >= 6, "{read} read, {refused} refused");
}
