//! A measured motion-reference-unit record read from CSV.
//!
//! Columns (header names, any order): `time_s`, `heave_m`, and optionally `roll_deg`,
//! `pitch_deg`, `heave_rate_m_s`, `roll_rate_deg_s`, `pitch_rate_deg_s`. Between samples each
//! channel is a cubic Hermite curve; where the record has no rate column, the rate at a sample is
//! the three-point (non-uniform) central difference of the samples (Fritsch–Carlson without
//! limiting), so positions are reproduced exactly at the samples.

use super::motion::{MruSample, VesselMotion};
use crate::numerics::interpolation::hermite;
use std::path::{Path, PathBuf};

/// Why an MRU record cannot be read: the file, and the row and column where one is to blame.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MruRecordError {
    #[error("{}: cannot read MRU record: {message}", file.display())]
    Unreadable { file: PathBuf, message: String },
    #[error("{}: unknown column `{column}`; allowed: {allowed}", file.display())]
    UnknownColumn { file: PathBuf, column: String, allowed: String },
    #[error("{}: needs columns `time_s` and `heave_m`", file.display())]
    MissingColumns { file: PathBuf },
    #[error("{}: row {row}: {message}", file.display())]
    Row { file: PathBuf, row: usize, message: String },
    #[error("{}: row {row}, column `{column}`: `{text}` is not a finite number", file.display())]
    NotANumber { file: PathBuf, row: usize, column: String, text: String },
    #[error("{}: row {row}, column `{column}`: {value} is beyond ±{limit} for a vessel's motion", file.display())]
    Beyond { file: PathBuf, row: usize, column: String, value: f64, limit: f64 },
    #[error("{}: needs at least two samples", file.display())]
    TooShort { file: PathBuf },
    #[error("{}: time_s must increase strictly (row {row})", file.display())]
    NotIncreasing { file: PathBuf, row: usize },
}

/// One channel on a time grid with values and slopes.
#[derive(Debug, Clone)]
struct Channel {
    value: Vec<f64>,
    slope: Vec<f64>,
}

/// An MRU record with cubic Hermite interpolation.
#[derive(Debug, Clone)]
pub struct MruRecord {
    time_s: Vec<f64>,
    heave: Channel,
    roll: Channel,
    pitch: Channel,
}

fn slopes(t: &[f64], x: &[f64]) -> Vec<f64> {
    let n = t.len();
    (0..n)
        .map(|i| {
            if n < 2 {
                0.0
            } else if i == 0 {
                (x[1] - x[0]) / (t[1] - t[0])
            } else if i == n - 1 {
                (x[n - 1] - x[n - 2]) / (t[n - 1] - t[n - 2])
            } else {
                let (h0, h1) = (t[i] - t[i - 1], t[i + 1] - t[i]);
                let (d0, d1) = ((x[i] - x[i - 1]) / h0, (x[i + 1] - x[i]) / h1);
                (h1 * d0 + h0 * d1) / (h0 + h1)
            }
        })
        .collect()
}

impl MruRecord {
    /// Reads a record; errors name the file, the row and the column.
    pub fn read(path: &Path) -> Result<Self, MruRecordError> {
        let file = || path.to_path_buf();
        let mut rdr = csv::ReaderBuilder::new()
            .trim(csv::Trim::All)
            .from_path(path)
            .map_err(|e| MruRecordError::Unreadable { file: file(), message: e.to_string() })?;
        let headers =
            rdr.headers().map_err(|e| MruRecordError::Unreadable { file: file(), message: e.to_string() })?.clone();
        let col = |name: &str| headers.iter().position(|h| h == name);
        let known =
            ["time_s", "heave_m", "roll_deg", "pitch_deg", "heave_rate_m_s", "roll_rate_deg_s", "pitch_rate_deg_s"];
        for h in headers.iter() {
            if !known.contains(&h) {
                return Err(MruRecordError::UnknownColumn {
                    file: file(),
                    column: h.into(),
                    allowed: known.join(", "),
                });
            }
        }
        let (Some(it), Some(iz)) = (col("time_s"), col("heave_m")) else {
            return Err(MruRecordError::MissingColumns { file: file() });
        };
        let opt =
            [col("roll_deg"), col("pitch_deg"), col("heave_rate_m_s"), col("roll_rate_deg_s"), col("pitch_rate_deg_s")];
        let mut cols: Vec<Vec<f64>> = vec![vec![]; 7];
        for (row, rec) in rdr.records().enumerate() {
            let rec = rec.map_err(|e| MruRecordError::Row { file: file(), row: row + 2, message: e.to_string() })?;
            let get = |i: usize| -> Result<f64, MruRecordError> {
                let s = rec.get(i).unwrap_or("");
                s.parse::<f64>().ok().filter(|v| v.is_finite()).ok_or_else(|| MruRecordError::NotANumber {
                    file: file(),
                    row: row + 2,
                    column: headers[i].to_string(),
                    text: s.to_string(),
                })
            };
            // what a vessel's motion can be: heave within ±50 m, roll and pitch within ±45°,
            // their rates within 50 m/s and 90 °/s
            let limits = [f64::INFINITY, 50.0, 45.0, 45.0, 50.0, 90.0, 90.0];
            let bounded = |k: usize, i: usize| -> Result<f64, MruRecordError> {
                let v = get(i)?;
                if v.abs() > limits[k] {
                    return Err(MruRecordError::Beyond {
                        file: file(),
                        row: row + 2,
                        column: headers[i].to_string(),
                        value: v,
                        limit: limits[k],
                    });
                }
                Ok(v)
            };
            cols[0].push(get(it)?);
            cols[1].push(bounded(1, iz)?);
            for (k, c) in opt.iter().enumerate() {
                if let Some(i) = c {
                    cols[2 + k].push(bounded(2 + k, *i)?);
                }
            }
        }
        let t = cols[0].clone();
        if t.len() < 2 {
            return Err(MruRecordError::TooShort { file: file() });
        }
        if let Some(i) = t.windows(2).position(|w| w[1] <= w[0]) {
            return Err(MruRecordError::NotIncreasing { file: file(), row: i + 3 });
        }
        let deg = std::f64::consts::PI / 180.0;
        let n = t.len();
        let chan = |x: Vec<f64>, rate: Option<Vec<f64>>| {
            let slope = rate.unwrap_or_else(|| slopes(&t, &x));
            Channel { value: x, slope }
        };
        let scaled = |v: &Vec<f64>| -> Option<Vec<f64>> {
            if v.is_empty() { None } else { Some(v.iter().map(|x| x * deg).collect()) }
        };
        let heave = chan(cols[1].clone(), if cols[4].is_empty() { None } else { Some(cols[4].clone()) });
        let roll = chan(scaled(&cols[2]).unwrap_or(vec![0.0; n]), scaled(&cols[5]));
        let pitch = chan(scaled(&cols[3]).unwrap_or(vec![0.0; n]), scaled(&cols[6]));
        Ok(MruRecord { time_s: t, heave, roll, pitch })
    }

    /// Duration covered by the record, in s.
    pub fn end_time_s(&self) -> f64 {
        *self.time_s.last().unwrap()
    }

    fn interp(&self, c: &Channel, t: f64) -> (f64, f64, f64) {
        let ts = &self.time_s;
        let t = t.clamp(ts[0], *ts.last().unwrap());
        let i = match ts.binary_search_by(|x| x.partial_cmp(&t).unwrap()) {
            Ok(i) => i.min(ts.len() - 2),
            Err(i) => i.saturating_sub(1).min(ts.len() - 2),
        };
        hermite(ts[i], ts[i + 1], c.value[i], c.value[i + 1], c.slope[i], c.slope[i + 1], t)
    }
}

impl VesselMotion for MruRecord {
    fn sample(&self, t: f64) -> MruSample {
        MruSample::from_channels(self.interp(&self.heave, t), self.interp(&self.roll, t), self.interp(&self.pitch, t))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::io::Write;

    #[test]
    fn reads_a_record_and_interpolates_a_sine() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("mru.csv");
        let mut f = std::fs::File::create(&p).unwrap();
        writeln!(f, "time_s,heave_m,roll_deg").unwrap();
        for i in 0..=400 {
            let t = i as f64 * 0.1;
            writeln!(f, "{t},{},{}", (0.5 * t).sin(), 2.0 * (0.3 * t).cos()).unwrap();
        }
        drop(f);
        let rec = MruRecord::read(&p).unwrap();
        let s = rec.sample(12.34);
        assert!((s.heave_m - (0.5f64 * 12.34).sin()).abs() < 1e-5);
        assert!((s.heave_rate_m_s - 0.5 * (0.5f64 * 12.34).cos()).abs() < 1e-3);
        assert!((s.roll_rad - 2.0f64.to_radians() * (0.3f64 * 12.34).cos()).abs() < 1e-6);
    }

    #[test]
    fn rejects_unknown_columns_and_bad_numbers() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("bad.csv");
        std::fs::write(&p, "time_s,heave_ft\n0,1\n1,2\n").unwrap();
        assert!(
            matches!(MruRecord::read(&p), Err(MruRecordError::UnknownColumn { column, .. }) if column == "heave_ft")
        );
        std::fs::write(&p, "time_s,heave_m\n0,1\n1,x\n").unwrap();
        assert!(MruRecord::read(&p).unwrap_err().to_string().contains("row 3"));
        std::fs::write(&p, "time_s,heave_m\n0,1\n0,2\n").unwrap();
        assert!(matches!(MruRecord::read(&p), Err(MruRecordError::NotIncreasing { row: 3, .. })));
    }
}
