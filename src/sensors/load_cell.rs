//! Cable-tension load cell: white noise on each sample, then a first-order digital low-pass
//! y ← y + α(F + n − y), α = 1 − e^{−T/τ} (the exact discretisation of τẏ = u − y under a held
//! input).

use rand::Rng;
use rand_distr::{Distribution, StandardNormal};

/// Load-cell parameters (SI).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoadCellSpec {
    /// Sample rate, Hz.
    pub sample_rate_hz: f64,
    /// RMS noise of each sample, N.
    pub noise_n: f64,
    /// Time constant of the first-order filter, s (0: none).
    pub filter_time_s: f64,
}

/// A running load cell.
#[derive(Debug, Clone, PartialEq)]
pub struct LoadCell {
    pub spec: LoadCellSpec,
    alpha: f64,
    value_n: Option<f64>,
}

impl LoadCell {
    pub fn new(spec: LoadCellSpec) -> Self {
        let h = 1.0 / spec.sample_rate_hz;
        let alpha = if spec.filter_time_s > 0.0 { 1.0 - (-h / spec.filter_time_s).exp() } else { 1.0 };
        LoadCell { spec, alpha, value_n: None }
    }

    /// Takes a sample of the true tension `tension_n`.
    pub fn measure<R: Rng>(&mut self, tension_n: f64, rng: &mut R) {
        let n: f64 = if self.spec.noise_n > 0.0 { StandardNormal.sample(rng) } else { 0.0 };
        let u = tension_n + self.spec.noise_n * n;
        // the filter starts settled on the first sample
        let y = self.value_n.unwrap_or(u);
        self.value_n = Some(y + self.alpha * (u - y));
    }

    /// The filtered reading, N (`None` before the first sample).
    pub fn reading_n(&self) -> Option<f64> {
        self.value_n
    }

    /// Sets the filtered reading, N (the linear analysis of the loop perturbs it).
    pub fn set_reading_n(&mut self, value_n: f64) {
        self.value_n = Some(value_n);
    }
}

/// Position encoder of the actuator: the reading is the position rounded to whole counts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Encoder {
    /// One count in actuator units (m of stroke or rad of drum angle); 0 reads exactly.
    pub resolution: f64,
}

impl Encoder {
    /// The reading of position `q`.
    #[inline]
    pub fn read(&self, q: f64) -> f64 {
        if self.resolution > 0.0 { (q / self.resolution).round() * self.resolution } else { q }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn the_filter_has_its_step_response() {
        let mut c = LoadCell::new(LoadCellSpec { sample_rate_hz: 100.0, noise_n: 0.0, filter_time_s: 0.05 });
        let mut rng = ChaCha8Rng::seed_from_u64(0);
        c.measure(0.0, &mut rng);
        // after a step of 1 kN, k samples later: 1 − e^{−kT/τ}
        for k in 1..=20 {
            c.measure(1000.0, &mut rng);
            let expect = 1000.0 * (1.0 - (-(k as f64) * 0.01 / 0.05).exp());
            assert!((c.reading_n().unwrap() - expect).abs() < 1e-9, "{k}");
        }
    }

    #[test]
    fn noise_is_reduced_by_the_filter_as_a_first_order_lag() {
        // white noise σ through y ← y + α(u − y): variance σ²·α/(2 − α)
        let spec = LoadCellSpec { sample_rate_hz: 100.0, noise_n: 1000.0, filter_time_s: 0.1 };
        let mut c = LoadCell::new(spec);
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let (mut s2, n) = (0.0, 400_000);
        for _ in 0..n {
            c.measure(0.0, &mut rng);
            s2 += c.reading_n().unwrap().powi(2);
        }
        let alpha = 1.0 - (-0.1f64).exp();
        let expect = 1000.0 * (alpha / (2.0 - alpha)).sqrt();
        let rms = (s2 / n as f64).sqrt();
        assert!((rms / expect - 1.0).abs() < 0.01, "{rms} vs {expect}");
    }

    #[test]
    fn an_encoder_reads_whole_counts() {
        let e = Encoder { resolution: 1e-4 };
        assert!((e.read(0.123_456) - 0.1235).abs() < 1e-12);
        assert_eq!(Encoder { resolution: 0.0 }.read(0.123_456), 0.123_456);
    }
}
