//! What a run says about each operability criterion: its figure (the worst over the run) and
//! its utilisation against the limit (≤ 1 passes).

use crate::study::schema::{Bound, CriterionKind, CriterionSpec};
use crate::system::RunSummary;

/// The figure of criterion `c` on a finished, stable run, in the criterion's unit; `None` when
/// the run has no such figure. `static_tension_n` is the case's static cable tension (the
/// submerged load and the lower cable half, (2.6)–(2.7)).
pub fn figure(c: &CriterionSpec, summary: &RunSummary, static_tension_n: f64) -> Option<f64> {
    let h = summary.heave()?;
    let v = match c.kind {
        // significant amplitude of a narrow-banded response: 2σ (DNV-RP-H103 4.3)
        CriterionKind::LoadMotionSignificant => 2.0 * h.load_error_m.rms,
        CriterionKind::LoadMotionMax => h.load_error_peak_m(),
        CriterionKind::TipErrorMax => h.tip_error_m.max.abs().max(h.tip_error_m.min.abs()),
        // DNV-RP-H103 4.7.2: slack when the tension falls below 10 % of the static tension
        CriterionKind::Slack => h.cable_tension_kn.min * 1e3 / static_tension_n,
        CriterionKind::Snap => h.cable_tension_kn.max * 1e3 / static_tension_n,
        CriterionKind::PeakPressure => h.peak_pressure_bar,
        CriterionKind::ShaftPower => h.power_unit.map_or(h.peak_pump_power_kw, |u| u.peak_shaft_power_kw),
        CriterionKind::SupplyPressure => h.power_unit?.supply_pressure_bar.min,
        CriterionKind::Summary => {
            let v = serde_json::to_value(summary).ok()?;
            crate::report::json_path(&v, c.metric.as_deref()?)?
        }
    };
    v.is_finite().then_some(v)
}

/// Utilisation of `figure` against the criterion's limit, above 1 failing: figure/limit for an
/// upper bound, limit/figure for a lower one; for the tension ratios, the dynamic part against
/// the dynamic part the limit allows ((1 − T_min/T_0)/(1 − limit) for slack, (T_max/T_0 − 1)/
/// (limit − 1) for snap, so a load at rest uses none of it); infinite for a missing figure (a
/// diverged run) or a lower-bounded figure at or below zero.
pub fn utilisation(c: &CriterionSpec, figure: Option<f64>) -> f64 {
    match (figure, c.kind, c.bound()) {
        (None, ..) => f64::INFINITY,
        (Some(f), CriterionKind::Slack, _) => ((1.0 - f) / (1.0 - c.limit)).max(0.0),
        (Some(f), CriterionKind::Snap, _) => ((f - 1.0) / (c.limit - 1.0)).max(0.0),
        (Some(f), _, b) => bound_utilisation(f, c.limit, b),
    }
}

fn bound_utilisation(f: f64, limit: f64, b: Bound) -> f64 {
    match (Some(f), b) {
        (Some(f), Bound::Max) => f / limit,
        (Some(f), Bound::Min) if f > 0.0 => limit / f,
        (_, Bound::Min) => f64::INFINITY,
        (None, Bound::Max) => f64::INFINITY,
    }
}

/// The worse of two figures of a criterion (the larger for an upper bound, the smaller for a
/// lower one); a missing figure is the worst.
pub fn worse(c: &CriterionSpec, a: Option<f64>, b: Option<f64>) -> Option<f64> {
    match (a, b) {
        (Some(x), Some(y)) => Some(match c.bound() {
            Bound::Max => x.max(y),
            Bound::Min => x.min(y),
        }),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn crit(kind: CriterionKind, limit: f64) -> CriterionSpec {
        CriterionSpec { kind, limit, metric: None, bound: None, name: None }
    }

    #[test]
    fn utilisation_is_one_at_the_limit_from_either_side() {
        let up = crit(CriterionKind::LoadMotionMax, 0.5);
        assert_eq!(utilisation(&up, Some(0.5)), 1.0);
        assert_eq!(utilisation(&up, Some(0.25)), 0.5);
        let low = crit(CriterionKind::Summary, 2.0);
        let low = CriterionSpec { bound: Some(Bound::Min), metric: Some("min_pressure_bar".into()), ..low };
        assert_eq!(utilisation(&low, Some(4.0)), 0.5);
        assert!(utilisation(&low, Some(1.0)) > 1.0);
        assert_eq!(utilisation(&low, Some(0.0)), f64::INFINITY);
        // the tension ratios: the dynamic part against the allowed dynamic part
        let slack = crit(CriterionKind::Slack, 0.1);
        assert_eq!(utilisation(&slack, Some(1.0)), 0.0);
        assert!((utilisation(&slack, Some(0.1)) - 1.0).abs() < 1e-15);
        assert!((utilisation(&slack, Some(0.55)) - 0.5).abs() < 1e-15);
        assert!(utilisation(&slack, Some(-0.2)) > 1.0);
        let snap = crit(CriterionKind::Snap, 1.3);
        assert!((utilisation(&snap, Some(1.15)) - 0.5).abs() < 1e-14);
        assert!(utilisation(&snap, Some(1.31)) > 1.0);
        assert_eq!(utilisation(&up, None), f64::INFINITY);
        assert_eq!(worse(&up, Some(0.2), Some(0.3)), Some(0.3));
        assert_eq!(worse(&slack, Some(0.2), Some(0.3)), Some(0.2));
        assert_eq!(worse(&slack, None, Some(0.3)), None);
    }
}
