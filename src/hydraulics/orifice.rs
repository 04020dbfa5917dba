//! Turbulent orifice law q = C_d A √(2Δp/ρ) (3.2, 3.7) with a C¹ laminar blend near Δp = 0.

/// Flow in m³/s through an orifice with coefficient `k` = C_d A √(2/ρ) in m³/(s·√Pa), for a
/// pressure drop `dp_pa` (sign gives direction). Below `transition_pa` the square root is
/// replaced by the odd cubic 1.25 r − 0.25 r³ (r = Δp/Δp_tr), which meets the square root with
/// equal value and slope at Δp_tr and has a finite slope at zero, so the derivative function
/// stays Lipschitz for the integrator.
#[inline]
pub fn flow(k: f64, dp_pa: f64, transition_pa: f64) -> f64 {
    let a = dp_pa.abs();
    if a >= transition_pa {
        k * a.sqrt() * dp_pa.signum()
    } else {
        let r = dp_pa / transition_pa;
        k * transition_pa.sqrt() * (1.25 * r - 0.25 * r * r * r)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn turbulent_above_transition_and_smooth_through_zero() {
        let (k, tr) = (2e-6, 1e4);
        assert!((flow(k, 4e6, tr) - k * 2000.0).abs() < 1e-15);
        assert!((flow(k, -4e6, tr) + k * 2000.0).abs() < 1e-15);
        assert_eq!(flow(k, 0.0, tr), 0.0);
        // continuity of value and slope at the transition
        let e = 1e-3;
        let slope = k / (2.0 * tr.sqrt());
        assert!((flow(k, tr - e, tr) - flow(k, tr + e, tr)).abs() < 2.0 * e * slope * 1.001);
        let s_in = (flow(k, tr, tr) - flow(k, tr - 1.0, tr)) / 1.0;
        let s_out = (flow(k, tr + 1.0, tr) - flow(k, tr, tr)) / 1.0;
        assert!((s_in - s_out).abs() / s_out < 1e-3);
        // monotone
        let mut last = -1.0;
        for i in -100..=100 {
            let q = flow(k, i as f64 * 150.0, tr);
            assert!(q > last);
            last = q;
        }
    }
}
