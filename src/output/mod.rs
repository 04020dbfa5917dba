//! Output files, written under a temporary name and renamed when complete, so a reader never
//! sees half a file and a failed write leaves nothing behind.

use std::fmt::Write as _;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

/// An output file that could not be written.
#[derive(Debug, thiserror::Error)]
#[error("cannot write {}: {source}", path.display())]
pub struct WriteError {
    /// The file (not its folder).
    pub path: PathBuf,
    #[source]
    pub source: std::io::Error,
}

/// Writes `bytes` to `path` atomically: a temporary file of a name unique to this process and
/// write in the same folder, then a rename. On any failure the temporary file is removed and the
/// error names `path`.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), WriteError> {
    write_atomic_with(path, |w| w.write_all(bytes))
}

/// As [`write_atomic`], with the contents streamed by `fill` through a buffer (a large file is
/// never held in memory).
pub fn write_atomic_with(
    path: &Path,
    fill: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
) -> Result<(), WriteError> {
    static COUNTER: AtomicU64 = AtomicU64::new(0);
    let fail = |source: std::io::Error| WriteError { path: path.to_path_buf(), source };
    let dir = path.parent().filter(|d| !d.as_os_str().is_empty()).unwrap_or(Path::new("."));
    std::fs::create_dir_all(dir).map_err(fail)?;
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    let unique = COUNTER.fetch_add(1, Ordering::Relaxed);
    let tmp = dir.join(format!(".{name}.{}-{unique}.partial", std::process::id()));
    let written = (|| {
        let mut w = std::io::BufWriter::with_capacity(1 << 16, std::fs::File::create(&tmp)?);
        fill(&mut w)?;
        let f = w.into_inner().map_err(|e| e.into_error())?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    written.map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        fail(e)
    })
}

/// Writes the CSV of `columns` and `rows` (as [`csv_bytes`]) to `path` atomically, streamed:
/// neither the rows nor the text need be held in memory.
pub fn write_csv(path: &Path, columns: &[&str], rows: &crate::system::Rows) -> Result<(), WriteError> {
    write_atomic_with(path, |out| {
        let mut w = csv::Writer::from_writer(out);
        w.write_record(columns)?;
        let mut field = String::with_capacity(32);
        let mut failed = None;
        rows.for_each_row(|row| {
            if failed.is_some() {
                return;
            }
            let mut write = || -> csv::Result<()> {
                for v in row {
                    field.clear();
                    push_number(&mut field, *v);
                    w.write_field(&field)?;
                }
                w.write_record(None::<&[u8]>)
            };
            if let Err(e) = write() {
                failed = Some(e);
            }
        })?;
        if let Some(e) = failed {
            return Err(e.into());
        }
        w.flush()
    })
}

/// CSV text of `columns` and flattened `rows`. Numbers use Rust's shortest round-trip form,
/// so the same values give the same bytes.
pub fn csv_bytes(columns: &[&str], rows: &[f64]) -> Vec<u8> {
    let mut w = csv::Writer::from_writer(Vec::with_capacity(rows.len() * 12));
    w.write_record(columns).expect("in-memory write");
    let mut field = String::with_capacity(32);
    for row in rows.chunks(columns.len()) {
        for v in row {
            field.clear();
            push_number(&mut field, *v);
            w.write_field(&field).expect("in-memory write");
        }
        w.write_record(None::<&[u8]>).expect("in-memory write");
    }
    w.into_inner().expect("in-memory write")
}

/// A number for CSV: rounded to 10 significant digits, then in its shortest round-trip form
/// without an exponent (as `f64`'s `Display` writes it): `0.3`, `-1234567.891`, `0.0000001`.
pub fn format_number(v: f64) -> String {
    let mut s = String::with_capacity(24);
    push_number(&mut s, v);
    s
}

/// Appends `v` to `out` as [`format_number`] writes it, without allocating.
///
/// The shortest round-trip digits come from ryu. When they have at most 10 significant digits
/// they are the 10-digit rounding already (the value is within half an ulp of them, far inside
/// half a 10-digit step). With 12 or more, rounding them gives the rounding of the exact value:
/// a rounding boundary (an 11-digit decimal ending in 5) between the value and its shortest
/// digits would itself round-trip and be shorter. Only 11 digits ending in 5 may be the boundary
/// itself; that case, and magnitudes beyond 1e±300, take the exact (slow) path.
pub fn push_number(out: &mut String, v: f64) {
    if v == 0.0 {
        out.push('0');
        return;
    }
    if !v.is_finite() {
        let _ = write!(out, "{v}");
        return;
    }
    let mut buf = ryu::Buffer::new();
    let text = buf.format_finite(v).as_bytes();
    // the decimal 0.d₀d₁…dₙ₋₁ × 10^point, leading and trailing zeros dropped
    let (mut digits, mut n, mut point) = ([0u8; 24], 0usize, 0i32);
    let (mut seen_point, mut leading) = (false, true);
    let mut i = usize::from(text[0] == b'-');
    while i < text.len() {
        match text[i] {
            b'.' => seen_point = true,
            b'e' | b'E' => {
                let e: i32 = std::str::from_utf8(&text[i + 1..]).ok().and_then(|t| t.parse().ok()).unwrap_or(0);
                point += e;
                break;
            }
            d => {
                if leading && d == b'0' {
                    if seen_point {
                        point -= 1;
                    }
                } else {
                    leading = false;
                    digits[n] = d;
                    n += 1;
                    if !seen_point {
                        point += 1;
                    }
                }
            }
        }
        i += 1;
    }
    while n > 0 && digits[n - 1] == b'0' {
        n -= 1;
    }
    // the exact path: a possible tie, and the ends of the range (a rounding above f64::MAX, a
    // subnormal whose precision is below 10 digits)
    if (n == 11 && digits[10] == b'5') || !(1e-300..1e300).contains(&v.abs()) {
        let rounded: f64 = format!("{v:.9e}").parse().unwrap_or(v);
        let _ = write!(out, "{rounded}");
        return;
    }
    if n > 10 {
        let up = digits[10] >= b'5';
        n = 10;
        if up {
            let mut k = 10;
            loop {
                if k == 0 {
                    // 9.999999999… rounds to 10: one digit, one place up
                    digits[0] = b'1';
                    n = 1;
                    point += 1;
                    break;
                }
                k -= 1;
                if digits[k] == b'9' {
                    digits[k] = b'0';
                } else {
                    digits[k] += 1;
                    break;
                }
            }
        }
        while n > 0 && digits[n - 1] == b'0' {
            n -= 1;
        }
    }
    if v < 0.0 {
        out.push('-');
    }
    let ds = std::str::from_utf8(&digits[..n]).expect("ASCII digits");
    if point <= 0 {
        out.push_str("0.");
        (0..-point).for_each(|_| out.push('0'));
        out.push_str(ds);
    } else if (point as usize) < n {
        out.push_str(&ds[..point as usize]);
        out.push('.');
        out.push_str(&ds[point as usize..]);
    } else {
        out.push_str(ds);
        (n..point as usize).for_each(|_| out.push('0'));
    }
}

/// Pretty JSON with a trailing newline.
pub fn json_bytes(v: &serde_json::Value) -> Vec<u8> {
    let mut s = serde_json::to_vec_pretty(v).expect("JSON of plain values");
    s.push(b'\n');
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn atomic_write_leaves_no_partial_file() {
        let d = tempfile::tempdir().unwrap();
        let p = d.path().join("a/b.csv");
        write_atomic(&p, b"x,y\n").unwrap();
        assert_eq!(std::fs::read(&p).unwrap(), b"x,y\n");
        let names: Vec<_> = std::fs::read_dir(d.path().join("a")).unwrap().map(|e| e.unwrap().file_name()).collect();
        assert_eq!(names.len(), 1);
        assert_eq!(format_number(0.1 + 0.2), "0.3");
        assert_eq!(format_number(-1234567.891234), "-1234567.891");
    }

    /// The definition [`format_number`] must keep: the exact 10-digit rounding, parsed, printed
    /// shortest.
    fn reference(v: f64) -> String {
        if v == 0.0 {
            return "0".into();
        }
        if !v.is_finite() {
            return v.to_string();
        }
        let parsed: f64 = format!("{v:.9e}").parse().unwrap_or(v);
        parsed.to_string()
    }

    #[test]
    fn the_fast_formatter_gives_the_bytes_of_the_exact_one() {
        use rand::{RngExt, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let check = |v: f64| assert_eq!(format_number(v), reference(v), "{v:e} ({:#x})", v.to_bits());
        // every finite bit pattern class: random bits, subnormals, the extremes
        for _ in 0..400_000 {
            let v = f64::from_bits(rng.random::<u64>());
            if v.is_finite() {
                check(v);
            }
        }
        for v in [f64::MIN_POSITIVE, 5e-324, f64::MAX, -f64::MAX, 1e21, 1e-7, 123456789012345680.0, -0.0, 0.5] {
            check(v);
        }
        // values of the size outputs hold, with few and with many digits, and the ties:
        // 11-digit decimals ending in 5 (the exact path) and their neighbours
        for _ in 0..400_000 {
            let e = rng.random_range(-12..12);
            let m: f64 = rng.random_range(-1e4..1e4);
            let v = m * 10f64.powi(e);
            check(v);
            check((v * 1e6).round() / 1e6);
            let tie: f64 = format!("{}5e{e}", rng.random_range(1_000_000_000u64..10_000_000_000)).parse().unwrap();
            check(tie);
            check(f64::from_bits(tie.to_bits() + 1));
            check(f64::from_bits(tie.to_bits() - 1));
            check(9.9999999995 * 10f64.powi(e));
            check(f64::from_bits((9.9999999995 * 10f64.powi(e)).to_bits() + 1));
        }
        for k in 0..100_000u64 {
            check(k as f64 * 0.05);
            check(k as f64 * 0.001 - 37.5);
        }
    }

    fn leftovers(dir: &Path) -> Vec<String> {
        std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect()
    }

    #[test]
    fn a_failed_streamed_write_leaves_nothing_and_names_the_file() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("timeseries.csv");
        let err = write_atomic_with(&path, |w| {
            w.write_all(b"half a file")?;
            Err(std::io::Error::other("disk full"))
        })
        .unwrap_err();
        assert_eq!(err.path, path);
        assert!(err.to_string().contains("timeseries.csv") && err.to_string().contains("disk full"), "{err}");
        assert!(leftovers(dir.path()).is_empty(), "{:?}", leftovers(dir.path()));
    }

    #[test]
    fn concurrent_writers_of_one_file_never_mix() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("runs.csv");
        let contents: Vec<Vec<u8>> = (0..8u8).map(|k| vec![b'a' + k; 200_000]).collect();
        std::thread::scope(|s| {
            for c in &contents {
                let path = &path;
                s.spawn(move || write_atomic(path, c).unwrap());
            }
        });
        let got = std::fs::read(&path).unwrap();
        assert!(contents.contains(&got), "the file is one writer's whole output");
        assert_eq!(leftovers(dir.path()), vec!["runs.csv".to_string()]);
    }
}
