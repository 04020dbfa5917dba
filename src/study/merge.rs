//! `based_on`: an array entry starts from a copy of an earlier one and overrides its keys.

use super::params::KeyError;

/// Merges `based_on` entries of the arrays `design`, `case` and `rig`: an entry starts from a
/// copy of the named entry (itself merged first) and its own keys override, table by table.
pub fn merge_based_on(doc: &mut toml::Table) -> Result<(), KeyError> {
    for array in ["design", "case", "rig"] {
        let Some(toml::Value::Array(items)) = doc.get(array).cloned() else {
            continue;
        };
        let names: Vec<Option<String>> =
            items.iter().map(|v| v.get("name").and_then(|n| n.as_str()).map(String::from)).collect();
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
                    let b = b.as_str().ok_or_else(|| KeyError::new(&key, "must be the name of another entry"))?;
                    let j = names.iter().position(|n| n.as_deref() == Some(b)).ok_or_else(|| {
                        let known: Vec<&str> = names.iter().flatten().map(|s| s.as_str()).collect();
                        KeyError::new(&key, format!("no {array} named `{b}`; known: {}", known.join(", ")))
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
