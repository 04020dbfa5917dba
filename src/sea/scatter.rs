//! A site's sea states: an hourly record (significant wave height and a period) and the
//! scatter table of occurrences it bins into (Hs × Tz or Hs × Tp cells), the basis of an
//! operability figure (DNV-ST-N001 marine operations: the fraction of time a design's criteria
//! are met at the site).

use std::path::{Path, PathBuf};

/// Which period a record or a table gives.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum PeriodKind {
    /// Zero-up-crossing period Tz (`tz_s`).
    Tz,
    /// Spectral peak period Tp (`tp_s`).
    Tp,
}

impl PeriodKind {
    /// The CSV column that holds it.
    pub fn column(&self) -> &'static str {
        match self {
            PeriodKind::Tz => "tz_s",
            PeriodKind::Tp => "tp_s",
        }
    }
}

/// A bad record: the file, the line (1-based, the header is line 1) when one is to blame, and
/// what is wrong.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{}{}: {message}", file.display(), line.map_or(String::new(), |l| format!(":{l}")))]
pub struct RecordError {
    pub file: PathBuf,
    pub line: Option<u64>,
    pub message: String,
}

/// Which list of bin edges.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EdgeList {
    Hs,
    Period,
}

/// Bin edges that do not make bins.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum BinsError {
    #[error("{n} edge(s): a bin needs two")]
    TooFew { edges: EdgeList, n: usize },
    #[error("edge {k} is {value}")]
    NotFinite { edges: EdgeList, k: usize, value: f64 },
    #[error("edges must increase: edge {} ({above}) is not above edge {k} ({below})", k + 1)]
    NotIncreasing { edges: EdgeList, k: usize, below: f64, above: f64 },
}

impl BinsError {
    /// The list at fault.
    pub fn edges(&self) -> EdgeList {
        match self {
            BinsError::TooFew { edges, .. }
            | BinsError::NotFinite { edges, .. }
            | BinsError::NotIncreasing { edges, .. } => *edges,
        }
    }
}

/// Occurrences whose shape is not that of the bins.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ShapeError {
    #[error("{rows} rows for {hs_bins} H_s bins")]
    Rows { rows: usize, hs_bins: usize },
    #[error("row {row} has {values} values for {period_bins} period bins")]
    Values { row: usize, values: usize, period_bins: usize },
}

/// An hourly record of sea states, in file order.
#[derive(Debug, Clone, PartialEq)]
pub struct SeaStateRecord {
    /// Significant wave height of each hour, m.
    pub hs_m: Vec<f64>,
    /// Its period (`period`), s.
    pub period_s: Vec<f64>,
    pub period: PeriodKind,
    /// The `time_utc` column when the file has one (ISO 8601), as written.
    pub time_utc: Option<Vec<String>>,
}

impl SeaStateRecord {
    /// Reads a CSV with `hs_m` and `tz_s` or `tp_s` (and optionally `time_utc`). Every row must
    /// hold a finite Hs ≥ 0 and a finite period > 0; the first that does not is named by line.
    /// Read as spreadsheets write it too: a byte-order mark, CRLF, quoted fields, and `;` between
    /// the fields with decimal commas (a header with `;` and no `,`).
    pub fn read(path: &Path) -> Result<Self, RecordError> {
        use std::io::BufRead;
        let err = |line: Option<u64>, message: String| RecordError { file: path.to_path_buf(), line, message };
        let mut first = String::new();
        std::fs::File::open(path)
            .and_then(|f| std::io::BufReader::new(f).read_line(&mut first))
            .map_err(|e| err(None, format!("cannot read: {e}")))?;
        let dialect = crate::numerics::delimited::Dialect::of_header(&first);
        let mut r = csv::ReaderBuilder::new()
            .delimiter(dialect.separator as u8)
            .from_path(path)
            .map_err(|e| err(None, format!("cannot read: {e}")))?;
        let header: Vec<String> = r
            .headers()
            .map_err(|e| err(Some(1), format!("no header: {e}")))?
            .iter()
            .map(|h| crate::numerics::delimited::without_bom(h.trim()).to_string())
            .collect();
        if let Some((k, h)) = header.iter().enumerate().find(|(k, h)| header[..*k].contains(h)) {
            return Err(err(Some(1), format!("the column `{h}` is named twice (column {} again)", k + 1)));
        }
        let col = |name: &str| header.iter().position(|h| h == name);
        let hs = col("hs_m");
        let (period, pk) = match (col("tz_s"), col("tp_s")) {
            (Some(k), None) => (Some(k), PeriodKind::Tz),
            (None, Some(k)) => (Some(k), PeriodKind::Tp),
            (Some(_), Some(_)) => return Err(err(Some(1), "both `tz_s` and `tp_s`: give one period".into())),
            (None, None) => (None, PeriodKind::Tz),
        };
        let (Some(hs), Some(period)) = (hs, period) else {
            return Err(err(
                Some(1),
                format!("needs the columns `hs_m` and `tz_s` or `tp_s`; it has {}", header.join(", ")),
            ));
        };
        let time = col("time_utc");
        let mut out =
            SeaStateRecord { hs_m: Vec::new(), period_s: Vec::new(), period: pk, time_utc: time.map(|_| Vec::new()) };
        for (i, rec) in r.records().enumerate() {
            let line = i as u64 + 2;
            let rec = rec.map_err(|e| err(Some(line), e.to_string()))?;
            let num = |k: usize, name: &str| -> Result<f64, RecordError> {
                let s = rec.get(k).unwrap_or("").trim();
                dialect.number(s).ok_or_else(|| err(Some(line), format!("`{name}` = `{s}` is not a number")))
            };
            let h = num(hs, "hs_m")?;
            if !(h.is_finite() && h >= 0.0) {
                return Err(err(Some(line), format!("`hs_m` = {h}: a wave height must be finite and ≥ 0")));
            }
            let p = num(period, pk.column())?;
            if !(p.is_finite() && p > 0.0) {
                return Err(err(Some(line), format!("`{}` = {p}: a period must be finite and > 0", pk.column())));
            }
            out.hs_m.push(h);
            out.period_s.push(p);
            if let (Some(k), Some(t)) = (time, out.time_utc.as_mut()) {
                t.push(rec.get(k).unwrap_or("").trim().to_string());
            }
        }
        if out.hs_m.is_empty() {
            return Err(err(None, "the record has no rows".into()));
        }
        Ok(out)
    }

    /// Number of hours.
    pub fn len(&self) -> usize {
        self.hs_m.len()
    }

    /// True when the record has no hours.
    pub fn is_empty(&self) -> bool {
        self.hs_m.is_empty()
    }
}

/// The hour of each row of `record` since the Unix epoch, from its `time_utc` (ISO 8601, e.g.
/// `1996-01-01T00:00Z`); rows must be in time order. Err names the file and the line.
pub fn hours(record: &SeaStateRecord, file: &Path) -> Result<Vec<i64>, RecordError> {
    let err = |line: Option<u64>, message: String| RecordError { file: file.to_path_buf(), line, message };
    let times =
        record.time_utc.as_ref().ok_or_else(|| err(Some(1), "weather windows need a `time_utc` column".into()))?;
    let mut out = Vec::with_capacity(times.len());
    for (i, t) in times.iter().enumerate() {
        let line = Some(i as u64 + 2);
        let ts: jiff::Timestamp = t.parse().map_err(|e| err(line, format!("`time_utc` = `{t}`: {e}")))?;
        let s = ts.as_second();
        if s % 3600 != 0 {
            return Err(err(line, format!("`time_utc` = `{t}` is not on the hour")));
        }
        let h = s / 3600;
        if out.last().is_some_and(|&p| h <= p) {
            return Err(err(line, format!("`time_utc` = `{t}` is not after the row before")));
        }
        out.push(h);
    }
    Ok(out)
}

/// Bin edges of a scatter table: cell (i, j) holds lo_i ≤ Hs < hi_i and lo_j ≤ T < hi_j.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Bins {
    pub hs_edges_m: Vec<f64>,
    pub period_edges_s: Vec<f64>,
}

impl Bins {
    /// Checks that each list has at least two finite, strictly increasing edges; Err names the
    /// list (`hs` or `period`) and the first bad place.
    pub fn new(hs_edges_m: Vec<f64>, period_edges_s: Vec<f64>) -> Result<Self, BinsError> {
        for (edges, e) in [(EdgeList::Hs, &hs_edges_m), (EdgeList::Period, &period_edges_s)] {
            if e.len() < 2 {
                return Err(BinsError::TooFew { edges, n: e.len() });
            }
            if let Some(k) = e.iter().position(|v| !v.is_finite()) {
                return Err(BinsError::NotFinite { edges, k, value: e[k] });
            }
            if let Some(k) = e.windows(2).position(|w| w[1] <= w[0]) {
                return Err(BinsError::NotIncreasing { edges, k, below: e[k], above: e[k + 1] });
            }
        }
        Ok(Bins { hs_edges_m, period_edges_s })
    }

    /// Bin of `v` among `edges` (half-open, the last edge excluded), or None outside.
    fn bin(edges: &[f64], v: f64) -> Option<usize> {
        if v < edges[0] || v >= *edges.last().unwrap() {
            return None;
        }
        // the last edge at or below v
        Some(edges.partition_point(|e| *e <= v) - 1)
    }

    /// The cell (Hs bin, period bin) of a sea state, or None outside the table.
    pub fn cell(&self, hs_m: f64, period_s: f64) -> Option<(usize, usize)> {
        Some((Self::bin(&self.hs_edges_m, hs_m)?, Self::bin(&self.period_edges_s, period_s)?))
    }

    /// Number of Hs and period bins.
    pub fn shape(&self) -> (usize, usize) {
        (self.hs_edges_m.len() - 1, self.period_edges_s.len() - 1)
    }
}

/// A scatter table of occurrences.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ScatterTable {
    pub bins: Bins,
    pub period: PeriodKind,
    /// Hours in each cell, [Hs bin][period bin].
    pub counts: Vec<Vec<u64>>,
    /// Hours outside every cell.
    pub outside: u64,
}

impl ScatterTable {
    /// Bins `record` into `bins`.
    pub fn from_record(record: &SeaStateRecord, bins: Bins) -> Self {
        let (nh, np) = bins.shape();
        let mut counts = vec![vec![0u64; np]; nh];
        let mut outside = 0;
        for (&h, &p) in record.hs_m.iter().zip(&record.period_s) {
            match bins.cell(h, p) {
                Some((i, j)) => counts[i][j] += 1,
                None => outside += 1,
            }
        }
        ScatterTable { bins, period: record.period, counts, outside }
    }

    /// A table of given occurrences, [Hs bin][period bin]; Err when the shape is not that of
    /// `bins`.
    pub fn from_counts(bins: Bins, period: PeriodKind, counts: Vec<Vec<u64>>) -> Result<Self, ShapeError> {
        let (nh, np) = bins.shape();
        if counts.len() != nh {
            return Err(ShapeError::Rows { rows: counts.len(), hs_bins: nh });
        }
        if let Some(i) = counts.iter().position(|r| r.len() != np) {
            return Err(ShapeError::Values { row: i, values: counts[i].len(), period_bins: np });
        }
        Ok(ScatterTable { bins, period, counts, outside: 0 })
    }

    /// Hours inside the table.
    pub fn total(&self) -> u64 {
        self.counts.iter().flatten().sum()
    }

    /// The occupied cells (count > 0) with their counts, in row order.
    pub fn occupied(&self) -> Vec<((usize, usize), u64)> {
        let mut out = Vec::new();
        for (i, row) in self.counts.iter().enumerate() {
            for (j, &c) in row.iter().enumerate() {
                if c > 0 {
                    out.push(((i, j), c));
                }
            }
        }
        out
    }

    /// Occurrence-weighted fraction of the table's hours in the cells where `passes` holds:
    /// the operability (0 for an empty table).
    pub fn operability(&self, mut passes: impl FnMut(usize, usize) -> bool) -> f64 {
        let total = self.total();
        if total == 0 {
            return 0.0;
        }
        let ok: u64 = self.occupied().into_iter().filter(|((i, j), _)| passes(*i, *j)).map(|(_, c)| c).sum();
        ok as f64 / total as f64
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The same record as a spreadsheet in a decimal-comma locale writes it reads the same.
    #[test]
    fn a_record_reads_as_spreadsheets_write_it() {
        let dir = tempfile::tempdir().unwrap();
        let plain = dir.path().join("plain.csv");
        let sheet = dir.path().join("sheet.csv");
        std::fs::write(&plain, "time_utc,hs_m,tz_s\n1996-01-01T00:00Z,0.2845,4.7252\n1996-01-01T01:00Z,1.5,6.25\n")
            .unwrap();
        std::fs::write(
            &sheet,
            "\u{feff}\"time_utc\";\"hs_m\";\"tz_s\"\r\n1996-01-01T00:00Z;0,2845;4,7252\r\n\"1996-01-01T01:00Z\";\"1,5\";6,25\r\n",
        )
        .unwrap();
        let (a, b) = (SeaStateRecord::read(&plain).unwrap(), SeaStateRecord::read(&sheet).unwrap());
        assert_eq!(a, b);
        assert_eq!(b.hs_m, vec![0.2845, 1.5]);
    }

    #[test]
    fn bins_are_half_open_and_checked() {
        let b = Bins::new(vec![0.0, 1.0, 2.0], vec![4.0, 6.0, 8.0, 10.0]).unwrap();
        assert_eq!(b.cell(0.0, 4.0), Some((0, 0)));
        assert_eq!(b.cell(1.0, 5.99), Some((1, 0)));
        assert_eq!(b.cell(1.999, 9.0), Some((1, 2)));
        assert_eq!(b.cell(2.0, 9.0), None);
        assert_eq!(b.cell(0.5, 3.9), None);
        let e = Bins::new(vec![0.0, 1.0, 1.0], vec![4.0, 6.0]).unwrap_err();
        assert!(matches!(e, BinsError::NotIncreasing { edges: EdgeList::Hs, k: 1, .. }), "{e}");
        assert!(e.to_string().contains("must increase"), "{e}");
        assert_eq!(Bins::new(vec![0.0], vec![4.0, 6.0]).unwrap_err().edges(), EdgeList::Hs);
        assert_eq!(Bins::new(vec![0.0, 1.0], vec![4.0, f64::NAN]).unwrap_err().edges(), EdgeList::Period);
    }

    #[test]
    fn operability_weights_the_passing_cells_by_their_hours() {
        let rec = SeaStateRecord {
            hs_m: vec![0.5, 0.5, 1.5, 1.5, 1.5, 3.0],
            period_s: vec![5.0, 7.0, 5.0, 5.0, 9.0, 5.0],
            period: PeriodKind::Tz,
            time_utc: None,
        };
        let t = ScatterTable::from_record(&rec, Bins::new(vec![0.0, 1.0, 2.0], vec![4.0, 6.0, 8.0, 10.0]).unwrap());
        assert_eq!(t.counts, vec![vec![1, 1, 0], vec![2, 0, 1]]);
        assert_eq!((t.total(), t.outside), (5, 1));
        assert_eq!(t.operability(|i, _| i == 0), 2.0 / 5.0);
        // a stricter criterion passes a subset of the cells: never more operable
        assert!(t.operability(|i, j| i == 0 && j == 0) <= t.operability(|i, _| i == 0));
        assert_eq!(t.operability(|_, _| true), 1.0);
    }
}
