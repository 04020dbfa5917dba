//! RAO tables from files: heavecomp's own CSV and WAMIT's numbered motion output (`.4`).
//!
//! CSV (docs/vessel.md): `#` lines are comments; the header names the columns `period_s`,
//! `heading_deg`, `dof` (surge, sway, heave, roll, pitch, yaw), `amplitude` (m/m, or deg/m for
//! rotations) and `phase_deg` (a lead over the wave elevation at the reference point). Each
//! degree of freedom at each heading lists its periods in increasing order.
//!
//! WAMIT `.4` (WAMIT User Manual, section 4: "Motions"): whitespace-separated
//! `PER BETA I |ξ| PHA Re Im` per line, PER the period in s, BETA the heading in deg, I = 1…6 the
//! mode, the modulus and phase (deg) of ξ/A under WAMIT's e^{iωt}, with rotations made
//! non-dimensional by ULEN (ξ·ULEN/A): their rad/m are |ξ|/ULEN. WAMIT's PER ≤ 0 lines (the
//! zero- and infinite-frequency limits) are skipped. WAMIT's axes are the user's: heavecomp
//! reads them as its own (x to the bow, y to port, z up). Its lines may come in any order of
//! period (WAMIT keeps its input's), with Fortran's `D` exponents.
//!
//! A CSV is read as spreadsheets write it too: a byte-order mark, CRLF line ends, quoted
//! fields, and `;` between fields with decimal commas.

use super::rao::{Dof, RaoError, RaoPoint, RaoTable};
use crate::numerics::delimited;
use std::path::{Path, PathBuf};

/// How a table file is written.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RaoFormat {
    /// heavecomp's CSV.
    Csv,
    /// WAMIT's `.4`, rotations non-dimensional by the given ULEN (m).
    Wamit { ulen_m: f64 },
}

/// Why a table file cannot be read, with the line at fault (0: the file as a whole).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{}{}: {message}", path.display(), if *line > 0 { format!(":{line}") } else { String::new() })]
pub struct RaoFileError {
    pub path: PathBuf,
    pub line: usize,
    pub message: String,
}

/// Reads the table at `path`.
pub fn read(path: &Path, format: RaoFormat) -> Result<RaoTable, RaoFileError> {
    let text = std::fs::read_to_string(path).map_err(|e| RaoFileError {
        path: path.into(),
        line: 0,
        message: format!("cannot read: {e}"),
    })?;
    parse(path, &text, format)
}

/// Reads a table from `text` (named `path` in errors).
pub fn parse(path: &Path, text: &str, format: RaoFormat) -> Result<RaoTable, RaoFileError> {
    let fail = |line: usize, message: String| RaoFileError { path: path.into(), line, message };
    let points = match format {
        RaoFormat::Csv => csv_points(text).map_err(|(l, m)| fail(l, m))?,
        RaoFormat::Wamit { ulen_m } => wamit_points(text, ulen_m).map_err(|(l, m)| fail(l, m))?,
    };
    RaoTable::from_points(&points.iter().map(|(_, p)| *p).collect::<Vec<_>>()).map_err(|e| match e {
        RaoError::Twice { dof, heading_deg, period_s } => {
            let line = points
                .iter()
                .filter(|(_, p)| p.dof.name() == dof && p.heading_deg == heading_deg && p.period_s == period_s)
                .nth(1)
                .map_or(0, |(l, _)| *l);
            fail(line, e.to_string())
        }
        other => fail(0, other.to_string()),
    })
}

/// Checks one point's values; the message names what is wrong.
fn check_point(period_s: f64, heading_deg: f64, amplitude: f64, phase_deg: f64) -> Result<(), String> {
    if !(period_s.is_finite() && period_s > 0.0) {
        return Err(format!("period {period_s} s: a period must be a positive number"));
    }
    if !heading_deg.is_finite() || heading_deg.abs() > 360.0 {
        return Err(format!("heading {heading_deg}°: a heading lies within ±360°"));
    }
    if !amplitude.is_finite() || amplitude < 0.0 {
        return Err(format!("amplitude {amplitude}: an amplitude is 0 or more (the sign is in the phase)"));
    }
    if !phase_deg.is_finite() || phase_deg.abs() > 360.0 {
        return Err(format!("phase {phase_deg}°: a phase lies within ±360°"));
    }
    Ok(())
}

/// Each degree of freedom at each heading lists its periods in increasing order.
struct Order(std::collections::HashMap<(Dof, u64), (f64, usize)>);

impl Order {
    fn check(&mut self, dof: Dof, heading_deg: f64, period_s: f64, line: usize) -> Result<(), String> {
        if let Some(&(last, at)) = self.0.get(&(dof, heading_deg.to_bits()))
            && period_s <= last
        {
            return Err(format!(
                "period {period_s} s of {} at {heading_deg}° after {last} s (line {at}): the periods must increase",
                dof.name()
            ));
        }
        self.0.insert((dof, heading_deg.to_bits()), (period_s, line));
        Ok(())
    }
}

/// Whether every degree of freedom at every heading lists its periods falling.
fn falls_throughout(points: &[(usize, RaoPoint)]) -> bool {
    let mut last: std::collections::HashMap<(Dof, u64), f64> = Default::default();
    points.iter().all(|(_, p)| {
        let falls = last.get(&(p.dof, p.heading_deg.to_bits())).is_none_or(|&t| p.period_s < t);
        last.insert((p.dof, p.heading_deg.to_bits()), p.period_s);
        falls
    })
}

fn csv_points(text: &str) -> Result<Vec<(usize, RaoPoint)>, (usize, String)> {
    // as spreadsheets write it: a byte-order mark, CRLF line ends, quoted fields, and in the
    // locales with a decimal comma `;` between the fields
    let text = delimited::without_bom(text);
    let mut lines =
        text.lines().enumerate().map(|(i, l)| (i + 1, l.trim())).filter(|(_, l)| !l.is_empty() && !l.starts_with('#'));
    let (hl, header) = lines.next().ok_or((0, "no header and no rows".to_string()))?;
    let dialect = delimited::Dialect::of_header(header);
    let names: Vec<&str> = dialect.fields(header);
    let col = |name: &str| -> Result<usize, (usize, String)> {
        names.iter().position(|n| *n == name).ok_or_else(|| {
            (hl, format!("no column `{name}`: the header needs period_s, heading_deg, dof, amplitude, phase_deg"))
        })
    };
    let (cp, ch, cd, ca, cf) =
        (col("period_s")?, col("heading_deg")?, col("dof")?, col("amplitude")?, col("phase_deg")?);
    let mut order = Order(Default::default());
    let mut disorder = None;
    let mut out = Vec::new();
    for (line, l) in lines {
        let cells: Vec<&str> = dialect.fields(l);
        if cells.len() != names.len() {
            return Err((line, format!("{} fields where the header has {}", cells.len(), names.len())));
        }
        let num = |c: usize, what: &str| -> Result<f64, (usize, String)> {
            dialect.number(cells[c]).ok_or_else(|| (line, format!("{what} `{}` is not a number", cells[c])))
        };
        let (period_s, heading_deg, amplitude, phase_deg) =
            (num(cp, "period_s")?, num(ch, "heading_deg")?, num(ca, "amplitude")?, num(cf, "phase_deg")?);
        let dof = Dof::parse(cells[cd])
            .ok_or_else(|| (line, format!("dof `{}` is not one of surge, sway, heave, roll, pitch, yaw", cells[cd])))?;
        check_point(period_s, heading_deg, amplitude, phase_deg).map_err(|m| (line, m))?;
        if let Err(m) = order.check(dof, heading_deg, period_s, line) {
            disorder.get_or_insert((line, m));
        }
        let amplitude = if dof.is_rotation() { amplitude.to_radians() } else { amplitude };
        out.push((line, RaoPoint { period_s, heading_deg, dof, amplitude, phase_rad: phase_deg.to_radians() }));
    }
    // a column that falls throughout is a column of frequencies: read, for the check of the
    // table's periods against the sea's to say so (study/checks/vessel.rs)
    match disorder {
        Some(e) if !falls_throughout(&out) => Err(e),
        _ => Ok(out),
    }
}

/// WAMIT lists its periods in the order of its input (often decreasing, or as frequencies
/// when its input was): any order is read, each point once.
fn wamit_points(text: &str, ulen_m: f64) -> Result<Vec<(usize, RaoPoint)>, (usize, String)> {
    let mut out = Vec::new();
    for (i, l) in text.lines().enumerate() {
        let line = i + 1;
        let f: Vec<&str> = l.split_whitespace().collect();
        if f.is_empty() {
            continue;
        }
        if f.len() < 5 {
            return Err((line, format!("{} fields: a WAMIT .4 line holds PER BETA I |ξ| PHA [Re Im]", f.len())));
        }
        // Fortran may write its exponent with a D
        let num = |k: usize| {
            f[k].replace(['D', 'd'], "E").parse::<f64>().map_err(|_| (line, format!("`{}` is not a number", f[k])))
        };
        let (period_s, heading_deg, mode, modulus, phase_deg) = (num(0)?, num(1)?, num(2)?, num(3)?, num(4)?);
        if period_s <= 0.0 {
            continue; // WAMIT's zero- and infinite-frequency limits
        }
        let dof = (mode.fract() == 0.0 && (1.0..=6.0).contains(&mode))
            .then(|| Dof::ALL[mode as usize - 1])
            .ok_or_else(|| (line, format!("mode {mode}: WAMIT's rigid-body modes are 1 … 6")))?;
        check_point(period_s, heading_deg, modulus, phase_deg).map_err(|m| (line, m))?;
        let amplitude = if dof.is_rotation() { modulus / ulen_m } else { modulus };
        out.push((line, RaoPoint { period_s, heading_deg, dof, amplitude, phase_rad: phase_deg.to_radians() }));
    }
    if out.is_empty() {
        return Err((0, "no motion lines".into()));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::vessel::rao::Raos;

    const CSV: &str = "# a test table\nperiod_s,heading_deg,dof,amplitude,phase_deg\n\
        5,180,heave,0.02,-90\n5,180,roll,0,0\n5,180,pitch,0.5,-90\n\
        10,180,heave,0.6,10\n10,180,roll,0,0\n10,180,pitch,1.2,-95\n";

    fn table(text: &str) -> Result<RaoTable, RaoFileError> {
        parse(Path::new("t.csv"), text, RaoFormat::Csv)
    }

    #[test]
    fn a_csv_table_reads_back_its_points_in_si() {
        let t = table(CSV).unwrap();
        let w = std::f64::consts::TAU / 10.0;
        let p = t.rao(Dof::Pitch, w, 180.0);
        assert!((p.norm() - 1.2f64.to_radians()).abs() < 1e-15 && (p.arg() - (-95f64).to_radians()).abs() < 1e-14);
        assert_eq!(t.periods_s(), vec![5.0, 10.0]);
    }

    #[test]
    fn bad_rows_are_refused_with_their_line() {
        let bad = |from: &str, to: &str, line: usize, what: &str| {
            let e = table(&CSV.replacen(from, to, 1)).unwrap_err();
            assert_eq!(e.line, line, "{e}");
            assert!(e.to_string().contains(what), "{e}");
        };
        bad("10,180,heave,0.6,10", "10,180,heave,-0.6,10", 6, "an amplitude is 0 or more");
        bad("10,180,heave,0.6,10", "10,180,heave,0.6,400", 6, "within ±360°");
        bad("10,180,heave,0.6,10", "4,180,heave,0.6,10", 6, "the periods must increase");
        bad("5,180,roll,0,0", "5,180,rol,0,0", 4, "not one of surge");
        bad("phase_deg", "phase", 2, "no column `phase_deg`");
        let e = table(&CSV.replace("pitch", "yaw")).unwrap_err();
        assert!(e.to_string().contains("no pitch"), "{e}");
    }

    #[test]
    fn a_wamit_file_reads_rotations_by_its_length() {
        // PER BETA I MOD PHA RE IM; pitch 0.05 per ULEN 20 m
        let text = "  -1.0 180.0 3 1.0 0.0 1.0 0.0\n\
            10.0 180.0 3 0.6 10.0 0 0\n10.0 180.0 4 0.0 0.0 0 0\n10.0 180.0 5 0.4 -95.0 0 0\n\
            20.0 180.0 3 0.95 0.0 0 0\n20.0 180.0 4 0.0 0.0 0 0\n20.0 180.0 5 0.2 -90.0 0 0\n";
        let t = parse(Path::new("t.4"), text, RaoFormat::Wamit { ulen_m: 20.0 }).unwrap();
        let p = t.rao(Dof::Pitch, std::f64::consts::TAU / 10.0, 180.0);
        assert!((p.norm() - 0.4 / 20.0).abs() < 1e-15);
        let e = parse(Path::new("t.4"), "10 180 7 1 0 0 0\n", RaoFormat::Wamit { ulen_m: 1.0 }).unwrap_err();
        assert_eq!(e.line, 1);
    }
}
