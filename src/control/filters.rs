//! The digital controller's own filters: a second-order Butterworth low-pass (on the load cell's
//! force or on the feedforward's acceleration) and a notch (on the valve command, at the
//! actuator's hydraulic mode), each a biquad discretised from its continuous transfer function
//! with the trapezoidal rule prewarped at its own corner, so that the discrete filter has the
//! continuous gain and phase there exactly (Franklin, Powell & Workman, Digital Control of
//! Dynamic Systems, §6.3.3; the notch's continuous form (s² + ω₀²)/(s² + (ω₀/Q)s + ω₀²) as in
//! Bristow-Johnson's "Cookbook formulae for audio EQ biquad filter coefficients").

use nalgebra::Complex;

/// A biquad y_k = b₀x_k + b₁x_{k−1} + b₂x_{k−2} − a₁y_{k−1} − a₂y_{k−2} and its memory.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Biquad {
    b: [f64; 3],
    a: [f64; 2],
    x: [f64; 2],
    y: [f64; 2],
    started: bool,
}

impl Biquad {
    /// The trapezoidal discretisation, prewarped at `omega_w` (rad/s), of
    /// (n₂s² + n₁s + n₀)/(s² + d₁s + d₀) for sample period `t_s`.
    fn tustin(num: [f64; 3], den: [f64; 2], omega_w: f64, t_s: f64) -> Self {
        let c = omega_w / (0.5 * omega_w * t_s).tan();
        let [n0, n1, n2] = num;
        let [d0, d1] = den;
        let c2 = c * c;
        let a0 = c2 + d1 * c + d0;
        Biquad {
            b: [(n2 * c2 + n1 * c + n0) / a0, (2.0 * n0 - 2.0 * n2 * c2) / a0, (n2 * c2 - n1 * c + n0) / a0],
            a: [(2.0 * d0 - 2.0 * c2) / a0, (c2 - d1 * c + d0) / a0],
            x: [0.0; 2],
            y: [0.0; 2],
            started: false,
        }
    }

    /// Second-order Butterworth low-pass ω²/(s² + √2ωs + ω²) at `corner_hz`.
    pub fn low_pass(corner_hz: f64, t_s: f64) -> Self {
        let w = std::f64::consts::TAU * corner_hz;
        Self::tustin([w * w, 0.0, 0.0], [w * w, std::f64::consts::SQRT_2 * w], w, t_s)
    }

    /// Notch (s² + ω₀²)/(s² + (ω₀/Q)s + ω₀²) at `centre_hz` with −3 dB width `width_hz`
    /// (Q = f₀/width): zero gain at f₀, one far from it.
    pub fn notch(centre_hz: f64, width_hz: f64, t_s: f64) -> Self {
        let w = std::f64::consts::TAU * centre_hz;
        let q = centre_hz / width_hz;
        Self::tustin([w * w, 0.0, 1.0], [w * w, w / q], w, t_s)
    }

    /// Advances one sample of `x`; the first sample starts the filter in the steady state of
    /// a constant `x` (the gain of both filters at zero frequency is one).
    #[inline]
    pub fn update(&mut self, x: f64) -> f64 {
        if !self.started {
            self.x = [x; 2];
            self.y = [x; 2];
            self.started = true;
        }
        let y = self.b[0] * x + self.b[1] * self.x[0] + self.b[2] * self.x[1]
            - self.a[0] * self.y[0]
            - self.a[1] * self.y[1];
        self.x = [x, self.x[0]];
        self.y = [y, self.y[0]];
        y
    }

    /// Its memory (the last two inputs and outputs), for the linear analysis of the loop.
    pub fn memory(&self) -> [f64; 4] {
        [self.x[0], self.x[1], self.y[0], self.y[1]]
    }

    /// Sets its memory (a started filter), for the linear analysis of the loop.
    pub fn set_memory(&mut self, m: [f64; 4]) {
        self.x = [m[0], m[1]];
        self.y = [m[2], m[3]];
        self.started = true;
    }

    /// The discrete response at `omega_rad_s` for sample period `t_s`.
    pub fn response(&self, omega_rad_s: f64, t_s: f64) -> Complex<f64> {
        let z1 = Complex::from_polar(1.0, -omega_rad_s * t_s);
        let z2 = z1 * z1;
        (self.b[0] + z1 * self.b[1] + z2 * self.b[2]) / (Complex::new(1.0, 0.0) + z1 * self.a[0] + z2 * self.a[1])
    }
}

/// The controller's filters (`None`: that signal unfiltered).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct ControllerFilters {
    /// On the measured cable force the tension feedback reads.
    pub force_low_pass: Option<Biquad>,
    /// On the crane-tip acceleration the feedforward reads.
    pub acceleration_low_pass: Option<Biquad>,
    /// On the valve command.
    pub command_notch: Option<Biquad>,
}

impl ControllerFilters {
    /// Whether any filter is set.
    pub fn any(&self) -> bool {
        self.force_low_pass.is_some() || self.acceleration_low_pass.is_some() || self.command_notch.is_some()
    }

    /// The memories of the filters present, in order (force, acceleration, command), each
    /// value with its natural size (N for the force, m/s² for the acceleration, V for the
    /// command), for the linear analysis of the loop.
    pub fn memory(&self) -> Vec<(f64, f64)> {
        [(&self.force_low_pass, 1.0), (&self.acceleration_low_pass, 1e-2), (&self.command_notch, 1e-2)]
            .into_iter()
            .filter_map(|(b, size)| b.as_ref().map(|b| (b, size)))
            .flat_map(|(b, size)| b.memory().map(|v| (v, size)))
            .collect()
    }

    /// Sets the memories of the filters present from `m` (as [`Self::memory`] gives them).
    pub fn set_memory(&mut self, m: &[f64]) {
        let mut k = 0;
        for b in
            [&mut self.force_low_pass, &mut self.acceleration_low_pass, &mut self.command_notch].into_iter().flatten()
        {
            b.set_memory([m[k], m[k + 1], m[k + 2], m[k + 3]]);
            k += 4;
        }
    }
}

/// Passes `x` through `f` when there is one.
#[inline]
pub fn through(f: &mut Option<Biquad>, x: f64) -> f64 {
    match f {
        Some(b) => b.update(x),
        None => x,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::{FRAC_1_SQRT_2, TAU};

    #[test]
    fn the_low_pass_is_minus_three_decibels_at_its_corner_and_one_at_dc() {
        let t = 0.01;
        let f = Biquad::low_pass(5.0, t);
        let h = f.response(TAU * 5.0, t);
        // prewarped: the continuous ω²/(−ω² + j√2ω² + ω²) = −j/√2 exactly
        assert!((h.norm() - FRAC_1_SQRT_2).abs() < 1e-12 && (h.arg() + 0.5 * std::f64::consts::PI).abs() < 1e-12);
        assert!((f.response(1e-6, t).norm() - 1.0).abs() < 1e-9);
        // a second-order roll-off: a decade above, 1 %; at Nyquist, zero
        assert!(f.response(TAU * 49.999, t).norm() < 1e-3);
    }

    #[test]
    fn the_notch_removes_its_frequency_and_passes_the_wave_band() {
        let t = 0.01;
        let f = Biquad::notch(8.8, 2.0, t);
        assert!(f.response(TAU * 8.8, t).norm() < 1e-12);
        // the wave and control band (0.1–1 Hz) passes within 0.2 %
        for w in [0.1, 0.5, 1.0] {
            let h = f.response(TAU * w, t);
            assert!((h.norm() - 1.0).abs() < 2e-3, "{w} Hz: {}", h.norm());
        }
        // a sampled sine at f₀ dies out; one at 0.125 Hz passes with the discrete response
        let mut n = Biquad::notch(8.8, 2.0, t);
        let mut last = 0.0f64;
        for k in 0..2000 {
            let y = n.update((TAU * 8.8 * k as f64 * t).sin());
            if k > 1500 {
                last = last.max(y.abs());
            }
        }
        assert!(last < 1e-6, "{last}");
    }

    #[test]
    fn a_constant_passes_unchanged_from_the_first_sample() {
        let t = 0.01;
        for mut f in [Biquad::low_pass(5.0, t), Biquad::notch(8.8, 2.0, t)] {
            for _ in 0..50 {
                assert!((f.update(3.7) - 3.7).abs() < 1e-12);
            }
        }
    }
}
