//! `based_on`: an array entry starts from a copy of an earlier one and overrides its keys.

use super::params::KeyError;

/// Merges `based_on` entries of the arrays `design`, `case` and `rig`: an entry starts from a
/// copy of the named entry (itself merged first), leaves out the inherited tables or keys it
/// lists in `drop` (dotted, e.g. `drop = ["supply.pump", "accumulator"]`), and its own keys
/// override, table by table.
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
            let drop = own.as_table_mut().and_then(|t| t.remove("drop"));
            let drop_key = format!("{array}[{i}].drop");
            let drop: Vec<String> = match drop {
                None => Vec::new(),
                Some(toml::Value::Array(a)) if a.iter().all(|v| v.is_str()) => {
                    a.iter().filter_map(|v| v.as_str().map(String::from)).collect()
                }
                Some(_) => {
                    return Err(KeyError::new(&drop_key, "must be a list of inherited tables, e.g. [\"supply.pump\"]"));
                }
            };
            if base.is_none() && !drop.is_empty() {
                return Err(KeyError::new(
                    &drop_key,
                    "drops tables inherited with `based_on`, which this entry has not",
                ));
            }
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
                    // the inherited tables this entry leaves out, before its own keys go in
                    for path in &drop {
                        if !remove_path(&mut base, path) {
                            return Err(KeyError::new(
                                &drop_key,
                                format!("`{path}` is not a table or key that `{b}` gives, so there is nothing to drop"),
                            ));
                        }
                    }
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

/// Removes the dotted `path` (`supply.pump`) from `v`; whether it was there.
fn remove_path(v: &mut toml::Value, path: &str) -> bool {
    let (head, rest) = match path.split_once('.') {
        Some((h, r)) => (h, Some(r)),
        None => (path, None),
    };
    let Some(t) = v.as_table_mut() else { return false };
    match rest {
        None => t.remove(head).is_some(),
        Some(r) => t.get_mut(head).is_some_and(|inner| remove_path(inner, r)),
    }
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
