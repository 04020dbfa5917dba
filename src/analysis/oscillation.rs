//! Sustained oscillations in a run, judged against the closed loop's linear modes.

use super::modes::{LoopModes, Mode};

/// The output column (name, values) that shows a mode dominated by a state (`component.state`).
pub type SignalOf<'a> = dyn Fn(&str) -> Option<(&'static str, Vec<f64>)> + 'a;

/// Share of the variance of `x(t)` (offset and drift removed) that one sinusoid at `omega`
/// explains, with that sinusoid's amplitude; `None` when the samples do not resolve it.
pub fn variance_share(t: &[f64], x: &[f64], omega: f64) -> Option<(f64, f64)> {
    let n = t.len();
    if n < 8 {
        return None;
    }
    let (re, im) = super::frequency::harmonic(t, x, omega)?;
    let amp = (re * re + im * im).sqrt();
    // the variance about the fitted offset and drift
    let (tm, xm) = (t.iter().sum::<f64>() / n as f64, x.iter().sum::<f64>() / n as f64);
    let (mut stt, mut stx) = (0.0, 0.0);
    for (ti, xi) in t.iter().zip(x) {
        stt += (ti - tm) * (ti - tm);
        stx += (ti - tm) * (xi - xm);
    }
    let slope = if stt > 0.0 { stx / stt } else { 0.0 };
    let var = x.iter().zip(t).map(|(xi, ti)| (xi - xm - slope * (ti - tm)).powi(2)).sum::<f64>() / n as f64;
    if var.is_nan() || var <= 0.0 {
        return None;
    }
    Some(((0.5 * amp * amp / var).min(1.0), amp))
}

/// How the warning of a closed loop with a growing mode at rest begins (the decision's answer
/// sets such a design aside).
pub const UNSTABLE_AT_REST: &str = "linear analysis: the closed loop is unstable at rest";

/// What a run's output says about the loop's modes: a warning when the linear analysis finds a
/// growing mode, and one for every lightly damped or growing mode that the run shows as a
/// sustained oscillation (a sinusoid within 5 % of the mode's frequency holding 30 % or more of
/// the signal's variance over the last 30 % of the run), saying whether the linear analysis predicts it. Modes inside
/// `sea_band_hz`, where the response to the sea itself is narrow-band, and modes the output
/// interval cannot resolve are not judged from the run. `signal` gives the output column that
/// shows a mode dominated by a state (`None`: no such column).
///
/// `time_s` and the signals hold the output rows from some row on, at least the last 30 % of
/// the run, which spans `run_span_s` (start, end).
pub fn oscillation_warnings(
    modes: &LoopModes,
    run_span_s: (f64, f64),
    time_s: &[f64],
    signal: &SignalOf,
    sea_band_hz: Option<(f64, f64)>,
) -> Vec<String> {
    const LIGHT: f64 = 0.05;
    const SHARE_LIMIT: f64 = 0.3;
    let mut out = Vec::new();
    let states = |m: &Mode| {
        m.dominant_states.iter().map(|p| format!("{} {:.0} %", p.state, 100.0 * p.share)).collect::<Vec<_>>().join(", ")
    };
    for m in modes.modes.iter().filter(|m| m.damping_ratio < 0.0) {
        out.push(format!(
            "{UNSTABLE_AT_REST}, mode at {:.3} Hz with damping ratio {:.4} ({}): expect a limit cycle or divergence",
            m.frequency_hz,
            m.damping_ratio,
            states(m)
        ));
    }
    let (t0, t_end) = run_span_s;
    let (Some(&last), Some(&first)) = (time_s.last(), time_s.first()) else { return out };
    let dt = if time_s.len() > 1 { (last - first) / (time_s.len() - 1) as f64 } else { return out };
    let from = t0 + 0.7 * (t_end - t0);
    let start = time_s.iter().position(|&t| t >= from).unwrap_or(0);
    for m in modes.modes.iter().filter(|m| m.damping_ratio < LIGHT && m.frequency_hz > 0.0) {
        let f = m.frequency_hz;
        let window = t_end - from;
        if f * window < 10.0 || f > 0.25 / dt || sea_band_hz.is_some_and(|(lo, hi)| f >= lo && f <= hi) {
            continue;
        }
        let Some(top) = m.dominant_states.first() else { continue };
        let Some((name, x)) = signal(&top.state) else { continue };
        // a limit cycle settles near, not at, the linear frequency: the best within ±5 %
        let best = (0..=20)
            .filter_map(|k| {
                let w = m.imag_rad_s * (0.95 + 0.005 * k as f64);
                variance_share(&time_s[start..], &x[start..], w).map(|(share, amp)| (share, amp, w))
            })
            .max_by(|a, b| a.0.total_cmp(&b.0));
        let Some((share, amp, w)) = best else { continue };
        let f = w / std::f64::consts::TAU;
        if share >= SHARE_LIMIT {
            let verdict = if m.damping_ratio < 0.0 {
                format!("as the linear analysis predicts (damping ratio {:.4})", m.damping_ratio)
            } else {
                format!(
                    "which the linear analysis does not predict (the mode is damped, ratio {:.4}: a nonlinear effect)",
                    m.damping_ratio
                )
            };
            out.push(format!(
                "sustained oscillation at {f:.3} Hz: ±{amp:.3e} in {name}, {:.0} % of its variance over the last {window:.0} s, {verdict}; mode of {}",
                100.0 * share,
                states(m)
            ));
        }
    }
    out
}
