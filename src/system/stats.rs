//! Running statistics over every integration step.

use serde::{Deserialize, Serialize};

/// A minimum and a maximum.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct MinMax {
    pub min: f64,
    pub max: f64,
}

/// Minimum, maximum and RMS of a signal sampled at every step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MinMaxRms {
    min: f64,
    max: f64,
    sum_sq: f64,
    time: f64,
}

impl Default for MinMaxRms {
    fn default() -> Self {
        MinMaxRms { min: f64::INFINITY, max: f64::NEG_INFINITY, sum_sq: 0.0, time: 0.0 }
    }
}

/// The finished statistic, in the signal's unit.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Extremes {
    pub min: f64,
    pub max: f64,
    pub rms: f64,
}

impl MinMaxRms {
    /// Adds a sample `x` held for `dt` seconds.
    #[inline]
    pub fn add(&mut self, x: f64, dt: f64) {
        self.min = self.min.min(x);
        self.max = self.max.max(x);
        self.sum_sq += x * x * dt;
        self.time += dt;
    }

    /// The statistic; zeros when nothing was added.
    pub fn finish(&self) -> Extremes {
        if self.time == 0.0 {
            return Extremes { min: 0.0, max: 0.0, rms: 0.0 };
        }
        Extremes { min: self.min, max: self.max, rms: (self.sum_sq / self.time).sqrt() }
    }
}

/// Time-weighted mean and standard deviation of a signal sampled at every step.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct MeanStd {
    sum: f64,
    sum_sq: f64,
    time: f64,
}

impl MeanStd {
    /// Adds a sample `x` held for `dt` seconds.
    #[inline]
    pub fn add(&mut self, x: f64, dt: f64) {
        self.sum += x * dt;
        self.sum_sq += x * x * dt;
        self.time += dt;
    }

    /// Standard deviation σ about the time mean (0 when nothing was added).
    pub fn std(&self) -> f64 {
        if self.time == 0.0 {
            return 0.0;
        }
        let m = self.sum / self.time;
        (self.sum_sq / self.time - m * m).max(0.0).sqrt()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn std_of_an_offset_sine_ignores_the_offset() {
        let mut s = MeanStd::default();
        let n = 100_000;
        for i in 0..n {
            let t = i as f64 / n as f64;
            s.add(3.0 + (std::f64::consts::TAU * 5.0 * t).sin() * 2.0, 1.0 / n as f64);
        }
        assert!((s.std() - 2.0 / 2f64.sqrt()).abs() < 1e-6);
        assert_eq!(MeanStd::default().std(), 0.0);
    }

    #[test]
    fn rms_of_a_sine_is_amplitude_over_root_two() {
        let mut s = MinMaxRms::default();
        let n = 100_000;
        for i in 0..n {
            let t = i as f64 / n as f64;
            s.add((std::f64::consts::TAU * 5.0 * t).sin() * 2.0, 1.0 / n as f64);
        }
        let e = s.finish();
        assert!((e.rms - 2.0 / 2f64.sqrt()).abs() < 1e-6);
        assert!((e.max - 2.0).abs() < 1e-6 && (e.min + 2.0).abs() < 1e-6);
    }
}
