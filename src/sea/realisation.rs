//! Seeded sea-state realisation ζ(t) = Σ aᵢ cos(ωᵢ t + φᵢ), aᵢ = √(2 S(ωᵢ) Δωᵢ) (eq. 1.31 at
//! x = y = 0).

use super::spectrum::Spectrum;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// A sum of harmonic components.
#[derive(Debug, Clone, PartialEq)]
pub struct Harmonics {
    /// Amplitudes aᵢ in the signal's unit (m or rad).
    pub amplitude: Vec<f64>,
    /// Frequencies ωᵢ in rad/s.
    pub omega_rad_s: Vec<f64>,
    /// Phases φᵢ in rad.
    pub phase_rad: Vec<f64>,
}

impl Harmonics {
    /// Draws `n` components from `spectrum` on [`lo`, `hi`] rad/s. The band is cut into `n`
    /// equal bins; each frequency is drawn uniformly inside its bin (so the sum has no common
    /// period and does not repeat), each phase uniformly on [0, 2π). `scale` multiplies every
    /// amplitude (used for roll and pitch driven by a wave-shaped spectrum).
    pub fn from_spectrum(spectrum: &Spectrum, n: usize, lo: f64, hi: f64, scale: f64, seed: u64) -> Self {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let dw = (hi - lo) / n as f64;
        let mut out = Harmonics {
            amplitude: Vec::with_capacity(n),
            omega_rad_s: Vec::with_capacity(n),
            phase_rad: Vec::with_capacity(n),
        };
        for i in 0..n {
            let u: f64 = rng.random();
            let phi: f64 = rng.random::<f64>() * std::f64::consts::TAU;
            let w = lo + (i as f64 + u) * dw;
            out.amplitude.push(scale * (2.0 * spectrum.density(w) * dw).sqrt());
            out.omega_rad_s.push(w);
            out.phase_rad.push(phi);
        }
        out
    }

    /// No motion.
    pub fn none() -> Self {
        Harmonics { amplitude: vec![], omega_rad_s: vec![], phase_rad: vec![] }
    }

    /// Value, first and second derivative at `t`.
    pub fn eval(&self, t: f64) -> (f64, f64, f64) {
        let (mut x, mut v, mut a) = (0.0, 0.0, 0.0);
        for i in 0..self.amplitude.len() {
            let (s, c) = (self.omega_rad_s[i] * t + self.phase_rad[i]).sin_cos();
            let (amp, w) = (self.amplitude[i], self.omega_rad_s[i]);
            x += amp * c;
            v -= amp * w * s;
            a -= amp * w * w * c;
        }
        (x, v, a)
    }

    /// Value, first and second derivative at t = k·dt for k < n, each component advanced by a
    /// phasor rotation e^{iωdt} and re-anchored exactly every 512 samples (bounded round-off).
    pub fn eval_grid(&self, dt: f64, n: usize) -> Vec<(f64, f64, f64)> {
        self.eval_grid_from(dt, 0, n)
    }

    /// As [`Self::eval_grid`] for k = k0 … k0 + n − 1. The anchors sit at multiples of 512
    /// (and at k0), so a range starting at a multiple of 512 gives the very bits of the whole
    /// grid.
    pub fn eval_grid_from(&self, dt: f64, k0: usize, n: usize) -> Vec<(f64, f64, f64)> {
        let mut out = vec![(0.0, 0.0, 0.0); n];
        for i in 0..self.amplitude.len() {
            let (amp, w, phi) = (self.amplitude[i], self.omega_rad_s[i], self.phase_rad[i]);
            let (rs, rc) = (w * dt).sin_cos();
            let (mut s, mut c) = (0.0, 0.0);
            for (j, o) in out.iter_mut().enumerate() {
                let k = k0 + j;
                if k % 512 == 0 || j == 0 {
                    (s, c) = (w * (k as f64 * dt) + phi).sin_cos();
                } else {
                    (s, c) = (s * rc + c * rs, c * rc - s * rs);
                }
                o.0 += amp * c;
                o.1 -= amp * w * s;
                o.2 -= amp * w * w * c;
            }
        }
        out
    }

    /// Variance of the signal, Σ aᵢ²/2.
    pub fn variance(&self) -> f64 {
        self.amplitude.iter().map(|a| 0.5 * a * a).sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sea(seed: u64) -> Harmonics {
        let s = Spectrum::Jonswap { hs_m: 2.5, tp_s: 8.0, gamma: 3.3 };
        let (lo, hi) = s.default_band_rad_s();
        Harmonics::from_spectrum(&s, 38, lo, hi, 1.0, seed)
    }

    #[test]
    fn same_seed_same_sea_bit_for_bit() {
        let (a, b) = (sea(7), sea(7));
        assert_eq!(a, b);
        for t in [0.0, 1.234, 599.9] {
            assert_eq!(a.eval(t).0.to_bits(), b.eval(t).0.to_bits());
        }
        assert_ne!(sea(7), sea(8));
    }

    #[test]
    fn grid_evaluation_matches_direct_sums() {
        let h = sea(5);
        let g = h.eval_grid(0.01, 60_000);
        for k in [0, 1, 511, 512, 513, 33_333, 59_999] {
            let (x, v, a) = h.eval(k as f64 * 0.01);
            assert!((g[k].0 - x).abs() < 1e-12 && (g[k].1 - v).abs() < 1e-12 && (g[k].2 - a).abs() < 1e-12, "k = {k}");
        }
        // a range from a multiple of 512 is the same bits as the whole grid
        let part = h.eval_grid_from(0.01, 33_280, 2_000);
        for (j, p) in part.iter().enumerate() {
            let w = g[33_280 + j];
            assert_eq!([p.0.to_bits(), p.1.to_bits(), p.2.to_bits()], [w.0.to_bits(), w.1.to_bits(), w.2.to_bits()]);
        }
    }

    #[test]
    fn realised_variance_matches_spectrum() {
        let s = Spectrum::Jonswap { hs_m: 2.5, tp_s: 8.0, gamma: 3.3 };
        let (lo, hi) = s.default_band_rad_s();
        let h = Harmonics::from_spectrum(&s, 400, lo, hi, 1.0, 1);
        let hs = 4.0 * h.variance().sqrt();
        assert!((hs - 2.5).abs() / 2.5 < 0.02, "Hs of realisation {hs}");
    }

    #[test]
    fn derivatives_are_consistent() {
        let h = sea(3);
        let (t, d) = (12.3, 1e-5);
        let (x0, v0, a0) = h.eval(t);
        let (x1, v1, _) = h.eval(t + d);
        let (xm, vm, _) = h.eval(t - d);
        assert!(((x1 - xm) / (2.0 * d) - v0).abs() < 1e-6);
        assert!(((v1 - vm) / (2.0 * d) - a0).abs() < 1e-6);
        let _ = x0;
    }

    #[test]
    fn does_not_repeat_with_the_bin_period() {
        // An equally spaced comb would repeat after 2π/Δω; jittered frequencies must not.
        let h = sea(11);
        let s = Spectrum::Jonswap { hs_m: 2.5, tp_s: 8.0, gamma: 3.3 };
        let (lo, hi) = s.default_band_rad_s();
        let period = std::f64::consts::TAU / ((hi - lo) / 38.0);
        let (mut num, mut den) = (0.0, 0.0);
        for i in 0..20000 {
            let t = i as f64 * 0.05;
            let a = h.eval(t).0;
            let b = h.eval(t + period).0;
            num += (a - b) * (a - b);
            den += a * a;
        }
        // relative difference of the shifted record: a repeating record gives 0
        assert!(num / den > 0.3, "record repeats: {}", num / den);
    }
}
