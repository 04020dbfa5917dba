//! A catalogue of hardware sizes for a `[[variable]]` (`catalogue = "…"`): a CSV file, its
//! `#` lines naming its source, a header of keys of one design table in their units — the
//! variable's own key first, then any keys that come with each size (a cylinder's rod with its
//! bore) — and one row per size, increasing in the first column.

use super::params::KeyError;
use std::path::{Path, PathBuf};

/// A catalogue read and checked.
#[derive(Debug, Clone, PartialEq)]
pub struct Catalogue {
    pub path: PathBuf,
    /// Its `#` lines, without the `#`: where the sizes come from.
    pub source: Vec<String>,
    /// The header: the variable's own field first, then the fields set with it.
    pub columns: Vec<String>,
    /// One row per size, increasing in the first column.
    pub rows: Vec<Vec<f64>>,
}

impl Catalogue {
    /// The sizes of the variable's own key.
    pub fn values(&self) -> Vec<f64> {
        self.rows.iter().map(|r| r[0]).collect()
    }

    /// The row whose first column is `value` (a snapped value is one of them).
    pub fn row_of(&self, value: f64) -> Option<&[f64]> {
        self.rows.iter().find(|r| r[0] == value).map(Vec::as_slice)
    }
}

/// Reads the catalogue `file` (relative to the study file `study`) of variable `key` (its
/// `[[variable]]` key path `at`): the file must exist, hold at least one row, name the key's own
/// field first (so a catalogue in another unit, `bore_in`, is refused) and keys of the same
/// table after it, and increase strictly in the first column.
pub fn read(study: &Path, at: &str, key: &str, file: &str) -> Result<Catalogue, KeyError> {
    let path = study.parent().unwrap_or(Path::new(".")).join(file);
    let err = |m: String| KeyError::value(format!("{at}.catalogue"), m);
    let text = std::fs::read_to_string(&path).map_err(|e| err(format!("cannot read {}: {e}", path.display())))?;
    let (table, own) = key.rsplit_once('.').ok_or_else(|| {
        err(format!("`{key}` is not a key of a design table (`cylinder.bore_mm`): a catalogue sets a table's keys"))
    })?;
    let allowed = table_keys(table);
    let mut source = Vec::new();
    let mut columns: Option<Vec<String>> = None;
    let mut rows: Vec<Vec<f64>> = Vec::new();
    // as spreadsheets write it: the dialect of its header (the first line not a comment)
    let text = crate::numerics::delimited::without_bom(&text);
    let mut table_lines = text.lines().map(str::trim).filter(|l| !l.is_empty() && !l.starts_with('#'));
    let header = table_lines.next().unwrap_or("");
    let dialect = crate::numerics::delimited::Dialect::of_header_and_row(header, table_lines.next());
    for (n, line) in text.lines().enumerate() {
        let line = line.trim();
        if let Some(c) = line.strip_prefix('#') {
            source.push(c.trim().to_string());
            continue;
        }
        if line.is_empty() {
            continue;
        }
        let cells: Vec<&str> = dialect.fields(line);
        match &columns {
            None => {
                if cells[0] != own {
                    return Err(err(format!(
                        "{}: the first column is `{}`, not the variable's own key `{own}`: a catalogue's header names the table's keys in their units",
                        path.display(),
                        cells[0]
                    )));
                }
                for c in &cells[1..] {
                    if !allowed.iter().any(|k| k == c) || *c == own {
                        return Err(err(format!(
                            "{}: column `{c}` is not a key of `[design.{table}]` (or is there twice); it allows {}",
                            path.display(),
                            allowed.iter().map(|k| format!("`{k}`")).collect::<Vec<_>>().join(", ")
                        )));
                    }
                }
                columns = Some(cells.iter().map(|c| c.to_string()).collect());
            }
            Some(head) => {
                if cells.len() != head.len() {
                    return Err(err(format!(
                        "{} line {}: {} values for {} columns",
                        path.display(),
                        n + 1,
                        cells.len(),
                        head.len()
                    )));
                }
                let row: Vec<f64> = cells
                    .iter()
                    .map(|c| dialect.number(c).filter(|v| v.is_finite() && *v > 0.0))
                    .collect::<Option<_>>()
                    .ok_or_else(|| {
                        err(format!("{} line {}: every size must be a positive number", path.display(), n + 1))
                    })?;
                if let Some(prev) = rows.last()
                    && row[0] <= prev[0]
                {
                    return Err(err(format!(
                        "{} line {}: `{own}` {} does not increase on {} (a catalogue is sorted by its first column, each size once)",
                        path.display(),
                        n + 1,
                        row[0],
                        prev[0]
                    )));
                }
                rows.push(row);
            }
        }
    }
    let Some(columns) = columns else { return Err(err(format!("{}: no header and no sizes", path.display()))) };
    if rows.is_empty() {
        return Err(err(format!("{}: a header and no sizes", path.display())));
    }
    if source.is_empty() {
        return Err(err(format!("{}: no `#` line naming where the sizes come from", path.display())));
    }
    Ok(Catalogue { path, source, columns, rows })
}

/// The keys `[design.<table>]` declares.
fn table_keys(table: &str) -> Vec<String> {
    let name = format!("design.{table}");
    crate::study::schema::all_tables()
        .iter()
        .find(|t| t.table == name)
        .map(|t| t.params.iter().map(|p| p.key.to_string()).collect())
        .unwrap_or_default()
}
