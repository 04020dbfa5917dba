//! Numbers as the report's text writes them.

/// Four decimals, or scientific notation outside 1e-3 … 1e6; a dash for a non-finite value.
pub fn num(v: f64) -> String {
    if !v.is_finite() {
        return "–".into();
    }
    let a = v.abs();
    if a != 0.0 && !(1e-3..1e6).contains(&a) { format!("{v:.3e}") } else { format!("{}", (v * 1e4).round() / 1e4) }
}

/// `digits` significant digits (no exponent).
pub fn sig(v: f64, digits: usize) -> String {
    if !v.is_finite() || v == 0.0 {
        return num(v);
    }
    let e = v.abs().log10().floor() as i32;
    let d = (digits as i32 - 1 - e).max(0) as usize;
    format!("{v:.d$}")
}
