//! Short-horizon heave prediction: an autoregressive model of the heave, fitted online by
//! recursive least squares with exponential forgetting, iterated forward to the horizon.
//!
//! x_k = Σᵢ aᵢ x_{k−i} + e_k on samples Δ apart (Box, Jenkins & Reinsel, Time Series
//! Analysis, ch. 3; the RLS update of Ljung & Söderström, Theory and Practice of Recursive
//! Identification, §2.2): K = Pφ/(λ + φᵀPφ), a ← a + K(x_k − φᵀa), P ← (P − KφᵀP)/λ, with φ the
//! last p samples. A sum of n sinusoids is predicted exactly by an AR model of order 2n, so the
//! model assumes the heave is a stationary, narrow-banded process; the error grows with the
//! horizon and with the width of the spectrum (`tests/heave_prediction.rs`). Between samples
//! the prediction is the cubic through the four predicted samples around the horizon.

/// Highest model order.
pub const MAX_ORDER: usize = 32;

/// An AR predictor and its memory (fixed arrays: nothing allocates once it runs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HeavePredictor {
    order: usize,
    /// Sample spacing Δ, s.
    spacing_s: f64,
    /// Forgetting factor λ per sample.
    forgetting: f64,
    coefficients: [f64; MAX_ORDER],
    covariance: [[f64; MAX_ORDER]; MAX_ORDER],
    /// The newest samples, newest first.
    history: [f64; MAX_ORDER],
    samples: usize,
    /// Time of the newest sample, s.
    last_s: f64,
}

impl HeavePredictor {
    /// A predictor of `order` (2 … [`MAX_ORDER`]) on samples `spacing_s` apart, forgetting with
    /// the time constant `memory_s` (λ = e^{−Δ/memory}).
    pub fn new(order: usize, spacing_s: f64, memory_s: f64) -> Self {
        assert!((2..=MAX_ORDER).contains(&order), "predictor order {order}");
        let mut covariance = [[0.0; MAX_ORDER]; MAX_ORDER];
        for (i, row) in covariance.iter_mut().enumerate().take(order) {
            row[i] = 1e4;
        }
        HeavePredictor {
            order,
            spacing_s,
            forgetting: (-spacing_s / memory_s).exp(),
            coefficients: [0.0; MAX_ORDER],
            covariance,
            history: [0.0; MAX_ORDER],
            samples: 0,
            last_s: f64::NEG_INFINITY,
        }
    }

    /// Sample spacing, s.
    pub fn spacing_s(&self) -> f64 {
        self.spacing_s
    }

    /// Adds the sample `x` taken at `t_s` (one every `spacing_s`), updating the model once the
    /// history is full.
    pub fn add(&mut self, t_s: f64, x: f64) {
        let p = self.order;
        if self.samples >= p {
            let phi = &self.history;
            let mut pphi = [0.0; MAX_ORDER];
            for (i, v) in pphi.iter_mut().enumerate().take(p) {
                *v = (0..p).map(|j| self.covariance[i][j] * phi[j]).sum();
            }
            let denom = self.forgetting + (0..p).map(|i| phi[i] * pphi[i]).sum::<f64>();
            let err = x - (0..p).map(|i| self.coefficients[i] * phi[i]).sum::<f64>();
            for (a, k) in self.coefficients.iter_mut().zip(&pphi).take(p) {
                *a += k / denom * err;
            }
            // P ← (P − Pφ φᵀP / denom)/λ (P symmetric: φᵀP = (Pφ)ᵀ)
            for (row, ki) in self.covariance.iter_mut().zip(&pphi).take(p) {
                for (c, kj) in row.iter_mut().zip(&pphi).take(p) {
                    *c = (*c - ki * kj / denom) / self.forgetting;
                }
            }
        }
        self.history.copy_within(0..MAX_ORDER - 1, 1);
        self.history[0] = x;
        self.samples += 1;
        self.last_s = t_s;
    }

    /// Whether the model has seen enough samples to predict (twice its order after the history
    /// filled).
    pub fn ready(&self) -> bool {
        self.samples >= 3 * self.order
    }

    /// The predicted heave at `t_s` (at or after the newest sample; a time before it gets the
    /// newest sample).
    pub fn predict(&self, t_s: f64) -> f64 {
        self.predict_with_slope(t_s).0
    }

    /// The predicted heave at `t_s` and its time derivative there (the cubic's slope, per s).
    pub fn predict_with_slope(&self, t_s: f64) -> (f64, f64) {
        let p = self.order;
        let ahead = ((t_s - self.last_s) / self.spacing_s).max(0.0);
        let n = ahead.floor() as isize;
        // y[j]: the heave at offset n − 1 + j samples from the newest (0: the newest, −1: the
        // one before), the offsets beyond 0 by iterating the model
        let slot = |off: isize| usize::try_from(off - (n - 1)).ok().filter(|&j| j < 4);
        let mut y = [0.0f64; 4];
        for off in [-1isize, 0] {
            if let Some(j) = slot(off) {
                y[j] = self.history[off.unsigned_abs()];
            }
        }
        let mut window = self.history;
        for off in 1..=n + 2 {
            let v = (0..p).map(|i| self.coefficients[i] * window[i]).sum::<f64>();
            window.copy_within(0..MAX_ORDER - 1, 1);
            window[0] = v;
            if let Some(j) = slot(off) {
                y[j] = v;
            }
        }
        // the cubic through the four (Lagrange, on the nodes −1, 0, 1, 2) at the fraction s of
        // [n, n + 1]: value error (ωΔ)⁴·0.023, slope error (ωΔ)³/12 of the rate's amplitude
        let s = ahead - n as f64;
        let [y0, y1, y2, y3] = y;
        let a = -y0 / 3.0 - y1 / 2.0 + y2 - y3 / 6.0;
        let b = 0.5 * (y0 + y2) - y1;
        let c = (y3 - y0) / 6.0 + 0.5 * (y1 - y2);
        let value = y1 + s * (a + s * (b + s * c));
        let slope = (a + s * (2.0 * b + 3.0 * s * c)) / self.spacing_s;
        (value, slope)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::TAU;

    #[test]
    fn a_sum_of_two_sinusoids_is_predicted_to_two_seconds() {
        let z = |t: f64| 0.8 * (TAU * t / 8.0 + 0.3).cos() + 0.3 * (TAU * t / 5.3 - 1.1).cos();
        let mut p = HeavePredictor::new(8, 0.25, 200.0);
        let mut t = 0.0;
        while t < 300.0 {
            p.add(t, z(t));
            t += 0.25;
        }
        assert!(p.ready());
        let now = t - 0.25;
        for h in [0.05, 0.3, 1.0, 2.0] {
            let e = (p.predict(now + h) - z(now + h)).abs();
            // the cubic between samples 0.25 s apart: (ωΔ)⁴·0.023 ≈ 2e-4 of 0.3 m at 5.3 s
            eprintln!("{h} s ahead: {e:.2e} m");
            assert!(e < 1e-3, "{h} s ahead: {e}");
        }
        // at the newest sample itself: the sample
        assert!((p.predict(now) - z(now)).abs() < 1e-12);
        // the slope is the cubic's: against the exact rate, and against the cubic's own
        // difference quotient
        let dz =
            |t: f64| -0.8 * TAU / 8.0 * (TAU * t / 8.0 + 0.3).sin() - 0.3 * TAU / 5.3 * (TAU * t / 5.3 - 1.1).sin();
        // (between samples: the cubics of neighbouring intervals meet with a step in slope)
        for h in [0.05, 0.3, 1.1] {
            let (_, slope) = p.predict_with_slope(now + h);
            let quotient = (p.predict(now + h + 1e-6) - p.predict(now + h - 1e-6)) / 2e-6;
            eprintln!("{h} s ahead: slope error {:.2e} m/s", (slope - dz(now + h)).abs());
            assert!((slope - quotient).abs() < 1e-6, "{h}: {slope} vs {quotient}");
            // the cubic's slope: (ωΔ)³/12 of the rate at the samples, 0.2 % at 5.3 s (measured
            // 7.3e-4 m/s)
            assert!((slope - dz(now + h)).abs() < 1.5e-3, "{h}: {slope} vs {}", dz(now + h));
        }
    }
}
