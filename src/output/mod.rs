//! Output files, written under a temporary name and renamed when complete, so a reader never
//! sees half a file and a failed write leaves nothing behind.

pub mod parquet;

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
    fill: impl FnOnce(&mut std::io::BufWriter<std::fs::File>) -> std::io::Result<()>,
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
        out.write_all(&header(columns))?;
        let mut line = Vec::with_capacity(32 * columns.len());
        let mut failed = None;
        rows.for_each_row(|row| {
            if failed.is_some() {
                return;
            }
            line.clear();
            number_line(&mut line, row);
            if let Err(e) = out.write_all(&line) {
                failed = Some(e);
            }
        })?;
        match failed {
            Some(e) => Err(e),
            None => Ok(()),
        }
    })
}

/// CSV text of `columns` and flattened `rows`. Numbers as [`format_number`] writes them, so
/// the same values give the same bytes.
pub fn csv_bytes(columns: &[&str], rows: &[f64]) -> Vec<u8> {
    let mut out = header(columns);
    for row in rows.chunks(columns.len()) {
        number_line(&mut out, row);
    }
    out
}

/// The header line, quoted where a name needs it (the CSV writer's rules).
fn header(columns: &[&str]) -> Vec<u8> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(columns).expect("in-memory write");
    w.into_inner().expect("in-memory write")
}

/// One line of numbers: no number needs quoting, so the fields are written as they are.
fn number_line(out: &mut Vec<u8>, row: &[f64]) {
    for (k, v) in row.iter().enumerate() {
        if k > 0 {
            out.push(b',');
        }
        push_number_bytes(out, *v);
    }
    out.push(b'\n');
}

/// A number for CSV: rounded to 10 significant digits, then in its shortest round-trip form
/// without an exponent (as `f64`'s `Display` writes it): `0.3`, `-1234567.891`, `0.0000001`.
pub fn format_number(v: f64) -> String {
    let mut s = Vec::with_capacity(24);
    push_number_bytes(&mut s, v);
    String::from_utf8(s).expect("ASCII")
}

/// Appends `v` to `out` as [`format_number`] writes it (ASCII), without allocating.
///
/// Most values take [`ten_digits`]: their 10-digit rounding straight from one multiplication by
/// a power of ten. The others take ryu's shortest round-trip digits: when those have at most 10
/// significant digits they are the 10-digit rounding already (the value is within half an ulp of
/// them, far inside half a 10-digit step). With 12 or more, rounding them gives the rounding of the exact value:
/// a rounding boundary (an 11-digit decimal ending in 5) between the value and its shortest
/// digits would itself round-trip and be shorter. Only 11 digits ending in 5 may be the boundary
/// itself; that case, and magnitudes beyond 1e±300, take the exact (slow) path.
pub fn push_number_bytes(out: &mut Vec<u8>, v: f64) {
    if v == 0.0 {
        out.push(b'0');
        return;
    }
    if !v.is_finite() {
        let _ = write!(out, "{v}");
        return;
    }
    if let Some((m, point)) = ten_digits(v.abs()) {
        let mut digits = [0u8; 10];
        let mut m = m;
        for d in digits.iter_mut().rev() {
            *d = b'0' + (m % 10) as u8;
            m /= 10;
        }
        let n = digits.iter().rposition(|&d| d != b'0').map_or(1, |k| k + 1);
        write_decimal(out, v < 0.0, &digits[..n], point);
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
    write_decimal(out, v < 0.0, &digits[..n], point);
}

/// Exact powers of ten 10⁰ … 10²².
const POW10: [f64; 23] = [
    1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20,
    1e21, 1e22,
];

/// The 10 significant digits of `a` > 0 as an integer m in [10⁹, 10¹⁰) and the decimal point's
/// place (a ≈ 0.m × 10^point), when they are certain without exact arithmetic: a·10^(9−e) is
/// computed with one rounding (an exact power of ten, 1e-13 ≤ a < 1e15), so it is within a
/// millionth of the true value and rounds the same unless within 1e-4 of a half (then `None`,
/// and the caller takes a slower path). The digits are then also the shortest form of the
/// value they parse to (see [`push_number`]).
#[inline]
fn ten_digits(a: f64) -> Option<(u64, i32)> {
    if !(1e-13..1e15).contains(&a) {
        return None;
    }
    // floor(log10 a) from the binary exponent: exact or one too small
    let e2 = ((a.to_bits() >> 52) & 0x7ff) as i32 - 1023;
    let mut e = (e2 as f64 * std::f64::consts::LOG10_2).floor() as i32;
    for _ in 0..3 {
        let k = 9 - e;
        if !(-22..=22).contains(&k) {
            return None;
        }
        let p = if k >= 0 { a * POW10[k as usize] } else { a / POW10[(-k) as usize] };
        if p < 1e9 {
            e -= 1;
            continue;
        }
        if p >= 1e10 {
            e += 1;
            continue;
        }
        let frac = p - p.floor();
        if (frac - 0.5).abs() < 1e-4 {
            return None;
        }
        let m = p.round() as u64;
        return Some(if m == 10_000_000_000 { (1_000_000_000, e + 2) } else { (m, e + 1) });
    }
    None
}

/// Writes ±0.d₀d₁…dₙ₋₁ × 10^point without an exponent, as `f64`'s `Display` does.
fn write_decimal(out: &mut Vec<u8>, negative: bool, digits: &[u8], point: i32) {
    let n = digits.len();
    if negative {
        out.push(b'-');
    }
    if point <= 0 {
        out.extend_from_slice(b"0.");
        out.resize(out.len() + (-point) as usize, b'0');
        out.extend_from_slice(digits);
    } else if (point as usize) < n {
        out.extend_from_slice(&digits[..point as usize]);
        out.push(b'.');
        out.extend_from_slice(&digits[point as usize..]);
    } else {
        out.extend_from_slice(digits);
        out.resize(out.len() + (point as usize - n), b'0');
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
