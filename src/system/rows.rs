//! The output rows of a run: held in memory up to a limit, then spilled to a temporary file
//! that is unlinked at once (nothing is left behind, even by a killed process), so a run of any
//! length needs bounded memory. Readers stream through the rows a chunk at a time.

use std::fs::File;
use std::io::{Read, Seek, SeekFrom, Write};
use std::path::PathBuf;
use std::sync::Mutex;
use std::sync::atomic::{AtomicU64, Ordering};

/// Values held in memory before the rows are spilled to a file: 16 MB (a 24 h run at 0.05 s
/// output with 15 columns holds 207 MB of rows).
pub const MEMORY_LIMIT_VALUES: usize = 2 << 20;
/// Values read back at a time, about 1 MB.
const READ_CHUNK_VALUES: usize = 1 << 17;

/// Output rows of `width` values each.
#[derive(Debug)]
pub struct Rows {
    width: usize,
    limit_values: usize,
    /// Rows not spilled (every row of a short run).
    tail: Vec<f64>,
    spill: Option<Spill>,
    /// Values in the spill file.
    spilled_values: usize,
    /// Why spilling stopped (the rows then stay in memory; nothing is lost).
    pub spill_error: Option<String>,
}

#[derive(Debug)]
struct Spill {
    file: Mutex<File>,
    /// Removed on drop where the system could not unlink an open file.
    path: Option<PathBuf>,
}

impl Drop for Spill {
    fn drop(&mut self) {
        if let Some(p) = &self.path {
            let _ = std::fs::remove_file(p);
        }
    }
}

impl Rows {
    /// Empty rows of `width` values, spilled beyond [`MEMORY_LIMIT_VALUES`].
    pub fn new(width: usize) -> Self {
        Self::with_limit(width, MEMORY_LIMIT_VALUES)
    }

    /// Empty rows spilled beyond `limit_values` values in memory.
    pub fn with_limit(width: usize, limit_values: usize) -> Self {
        Rows { width: width.max(1), limit_values, tail: Vec::new(), spill: None, spilled_values: 0, spill_error: None }
    }

    /// Rows held whole in memory (never spilled).
    pub fn in_memory(width: usize, values: Vec<f64>) -> Self {
        Rows {
            width: width.max(1),
            limit_values: usize::MAX,
            tail: values,
            spill: None,
            spilled_values: 0,
            spill_error: None,
        }
    }

    /// Values per row.
    pub fn width(&self) -> usize {
        self.width
    }

    /// Number of rows.
    pub fn len(&self) -> usize {
        (self.spilled_values + self.tail.len()) / self.width
    }

    /// No rows.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Whether some rows live in the spill file.
    pub fn is_spilled(&self) -> bool {
        self.spilled_values > 0
    }

    /// Bytes of rows held in memory.
    pub fn memory_bytes(&self) -> usize {
        8 * self.tail.capacity()
    }

    /// The buffer a plant appends its next row to; call [`Rows::settle`] after each row.
    pub fn buffer(&mut self) -> &mut Vec<f64> {
        &mut self.tail
    }

    /// Spills the rows in memory to the file once they reach the limit.
    pub fn settle(&mut self) {
        if self.tail.len() < self.limit_values || self.spill_error.is_some() {
            return;
        }
        let whole = self.tail.len() / self.width * self.width;
        match self.spill_values(whole) {
            Ok(()) => {
                self.tail.drain(..whole);
            }
            Err(e) => {
                self.spill_error = Some(format!("rows kept in memory: cannot spill them to a temporary file: {e}"))
            }
        }
    }

    fn spill_values(&mut self, n: usize) -> std::io::Result<()> {
        if self.spill.is_none() {
            self.spill = Some(open_spill()?);
        }
        let spill = self.spill.as_ref().expect("opened above");
        let mut f = spill.file.lock().unwrap_or_else(|e| e.into_inner());
        f.seek(SeekFrom::Start(8 * self.spilled_values as u64))?;
        let mut bytes = Vec::with_capacity(8 * n.min(READ_CHUNK_VALUES));
        for chunk in self.tail[..n].chunks(READ_CHUNK_VALUES) {
            bytes.clear();
            bytes.extend(chunk.iter().flat_map(|v| v.to_le_bytes()));
            f.write_all(&bytes)?;
        }
        self.spilled_values += n;
        Ok(())
    }

    /// Calls `f` with the rows in order, in chunks of whole rows.
    pub fn for_each_chunk(&self, mut f: impl FnMut(&[f64])) -> std::io::Result<()> {
        if let Some(spill) = &self.spill
            && self.spilled_values > 0
        {
            let mut file = spill.file.lock().unwrap_or_else(|e| e.into_inner());
            file.seek(SeekFrom::Start(0))?;
            let per_chunk = (READ_CHUNK_VALUES / self.width).max(1) * self.width;
            let mut bytes = vec![0u8; 8 * per_chunk];
            let mut values = Vec::with_capacity(per_chunk);
            let mut left = self.spilled_values;
            while left > 0 {
                let n = left.min(per_chunk);
                file.read_exact(&mut bytes[..8 * n])?;
                values.clear();
                values
                    .extend(bytes[..8 * n].chunks_exact(8).map(|b| f64::from_le_bytes(b.try_into().expect("8 bytes"))));
                f(&values);
                left -= n;
            }
        }
        if !self.tail.is_empty() {
            f(&self.tail[..self.tail.len() / self.width * self.width]);
        }
        Ok(())
    }

    /// Calls `f` with each row in order.
    pub fn for_each_row(&self, mut f: impl FnMut(&[f64])) -> std::io::Result<()> {
        let w = self.width;
        self.for_each_chunk(|c| c.chunks_exact(w).for_each(&mut f))
    }

    /// The values of column `k`, from row `from` on.
    pub fn column_from(&self, k: usize, from: usize) -> std::io::Result<Vec<f64>> {
        let mut out = Vec::with_capacity(self.len().saturating_sub(from));
        let mut i = 0;
        self.for_each_row(|r| {
            if i >= from {
                out.push(r[k]);
            }
            i += 1;
        })?;
        Ok(out)
    }

    /// Every value, row after row.
    pub fn to_vec(&self) -> std::io::Result<Vec<f64>> {
        let mut out = Vec::with_capacity(self.spilled_values + self.tail.len());
        self.for_each_chunk(|c| out.extend_from_slice(c))?;
        Ok(out)
    }

    /// At most about `2 × buckets` points (x, y) of `point(row)` over the rows: every point when
    /// there are no more than `2 × buckets` rows, otherwise the first, the last and the lowest
    /// and highest y of each of `buckets` runs of consecutive rows, in order (what a plot needs
    /// of a long series). `point` sees every row in order, so it may carry state (a running
    /// integral).
    pub fn envelope(
        &self,
        buckets: usize,
        mut point: impl FnMut(&[f64]) -> (f64, f64),
    ) -> std::io::Result<(Vec<f64>, Vec<f64>)> {
        let n = self.len();
        let (mut xs, mut ys) = (Vec::new(), Vec::new());
        if n <= 2 * buckets.max(1) {
            self.for_each_row(|r| {
                let (x, y) = point(r);
                xs.push(x);
                ys.push(y);
            })?;
            return Ok((xs, ys));
        }
        let mut bucket = usize::MAX;
        let (mut lo, mut hi): (Option<Point>, Option<Point>) = (None, None);
        let flush = |lo: &mut Option<Point>, hi: &mut Option<Point>, xs: &mut Vec<f64>, ys: &mut Vec<f64>| {
            let mut pick: Vec<Point> = lo.take().into_iter().chain(hi.take()).collect();
            pick.sort_by_key(|p| p.0);
            pick.dedup_by_key(|p| p.0);
            for (_, x, y) in pick {
                xs.push(x);
                ys.push(y);
            }
        };
        let mut i = 0;
        self.for_each_row(|r| {
            let (x, y) = point(r);
            if i == 0 || i + 1 == n {
                flush(&mut lo, &mut hi, &mut xs, &mut ys);
                xs.push(x);
                ys.push(y);
            } else {
                let b = (i as u128 * buckets as u128 / n as u128) as usize;
                if b != bucket {
                    flush(&mut lo, &mut hi, &mut xs, &mut ys);
                    bucket = b;
                }
                if y.is_finite() {
                    if lo.is_none_or(|p| y < p.2) {
                        lo = Some((i, x, y));
                    }
                    if hi.is_none_or(|p| y > p.2) {
                        hi = Some((i, x, y));
                    }
                }
            }
            i += 1;
        })?;
        Ok((xs, ys))
    }
}

/// A row's index with its (x, y).
type Point = (usize, f64, f64);

/// A new temporary file for rows, unlinked at once where the system allows.
fn open_spill() -> std::io::Result<Spill> {
    static COUNTER: AtomicU64 = AtomicU64::new(0);
    let path = std::env::temp_dir().join(format!(
        "heavecomp-rows-{}-{}.f64",
        std::process::id(),
        COUNTER.fetch_add(1, Ordering::Relaxed)
    ));
    let file = std::fs::OpenOptions::new().read(true).write(true).create_new(true).open(&path)?;
    let path = match std::fs::remove_file(&path) {
        Ok(()) => None,
        Err(_) => Some(path),
    };
    Ok(Spill { file: Mutex::new(file), path })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn filled(limit: usize, n_rows: usize) -> Rows {
        let mut r = Rows::with_limit(3, limit);
        for i in 0..n_rows {
            let t = i as f64 * 0.1;
            r.buffer().extend_from_slice(&[t, (t * 0.7).sin(), -(i as f64)]);
            r.settle();
        }
        r
    }

    #[test]
    fn spilled_rows_read_back_as_written() {
        let (mem, spilled) = (filled(usize::MAX, 100_000), filled(3 * 1000 + 1, 100_000));
        assert!(!mem.is_spilled() && spilled.is_spilled());
        assert_eq!(spilled.len(), 100_000);
        // the memory held stays near the limit, not the length of the run
        assert!(spilled.memory_bytes() < 8 * 2 * 3 * 1001, "{} bytes in memory", spilled.memory_bytes());
        let (a, b) = (mem.to_vec().unwrap(), spilled.to_vec().unwrap());
        assert_eq!(a.len(), 300_000);
        assert!(a.iter().zip(&b).all(|(x, y)| x.to_bits() == y.to_bits()));
        assert_eq!(spilled.column_from(2, 99_998).unwrap(), vec![-99_998.0, -99_999.0]);
    }

    #[test]
    fn envelope_keeps_the_extremes_of_every_bucket() {
        let r = filled(1 << 12, 10_000);
        let (x, y) = r.envelope(100, |row| (row[0], row[1])).unwrap();
        assert!(x.len() <= 2 * 100 + 2 && x.len() > 100, "{} points", x.len());
        assert!(x.windows(2).all(|w| w[0] < w[1]), "in order");
        assert_eq!((x[0], *x.last().unwrap()), (0.0, 9_999.0 * 0.1), "first and last rows kept");
        let all = r.column_from(1, 0).unwrap();
        let max = all.iter().cloned().fold(f64::MIN, f64::max);
        let min = all.iter().cloned().fold(f64::MAX, f64::min);
        assert_eq!(y.iter().cloned().fold(f64::MIN, f64::max), max);
        assert_eq!(y.iter().cloned().fold(f64::MAX, f64::min), min);
        // few rows: every point
        let short = filled(usize::MAX, 150);
        assert_eq!(short.envelope(100, |row| (row[0], row[2])).unwrap().0.len(), 150);
    }
}
