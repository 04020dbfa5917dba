//! Phase correction of a heave filter: the high-pass that keeps an MRU's double integration from
//! drifting leads the true heave by φ(ω) in the wave band (Butterworth order n at corner ω_c:
//! φ ≈ √2·ω_c/ω for n = 2), and a controller that acts on the estimate compensates the wrong
//! motion by that lead. Cascading all-pass sections, whose gain is one at every frequency and
//! whose phase lag cancels the lead at the heave frequency ω₀ = 2π/T_h, and a gain 1/|H(jω₀)|,
//! gives an estimate exact at ω₀ and close to it across the band around it, at the price of a
//! little more error far from ω₀ (the phase- and gain-corrected heave of Godhavn, "Adaptive
//! tuning of heave filter in motion sensor", OCEANS '98, tuned to the heave period).
//!
//! Each section is A(s) = (ω_a − s)/(ω_a + s), phase −2 atan(ω/ω_a); m sections of lag φ(ω₀)/m
//! each put ω_a = ω₀ / tan(φ(ω₀)/(2m)). Discretised with the trapezoidal rule prewarped at ω₀,
//! s = c (z − 1)/(z + 1) with c = ω₀ / tan(ω₀T/2), so that the discrete section has the
//! continuous phase at ω₀ exactly: A(z) = (z⁻¹ − α)/(1 − α z⁻¹), α = (c − ω_a)/(c + ω_a),
//! y_k = α y_{k−1} − α u_k + u_{k−1} (Franklin, Powell & Workman, Digital Control of Dynamic
//! Systems, §6.3.3, prewarping).

use nalgebra::Complex;

/// Most all-pass sections.
pub const MAX_SECTIONS: usize = 3;

/// One discretised first-order all-pass section and its memory.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
struct Section {
    u_prev: f64,
    y_prev: f64,
}

/// A phase correction of `sections` all-pass sections and a gain, for one signal.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PhaseCorrection {
    sections: usize,
    /// Corner of each section, rad/s.
    omega_a: f64,
    /// Discrete coefficient α of each section.
    alpha: f64,
    /// Gain 1/|H(jω₀)|.
    gain: f64,
    state: [Section; MAX_SECTIONS],
}

impl PhaseCorrection {
    /// The correction of a filter whose response at the heave frequency `omega0_rad_s` is
    /// `lead_rad` ahead with gain `filter_gain`, in `sections` sections (1 … [`MAX_SECTIONS`]),
    /// updated every `sample_period_s`. A lead of zero or less needs no section: the correction
    /// is the gain alone.
    pub fn new(sections: usize, omega0_rad_s: f64, lead_rad: f64, filter_gain: f64, sample_period_s: f64) -> Self {
        assert!((1..=MAX_SECTIONS).contains(&sections), "phase correction sections {sections}");
        let (sections, omega_a) = if lead_rad > 0.0 {
            (sections, omega0_rad_s / (lead_rad / (2.0 * sections as f64)).tan())
        } else {
            (0, 1.0)
        };
        let c = omega0_rad_s / (0.5 * omega0_rad_s * sample_period_s).tan();
        PhaseCorrection {
            sections,
            omega_a,
            alpha: (c - omega_a) / (c + omega_a),
            gain: 1.0 / filter_gain,
            state: [Section::default(); MAX_SECTIONS],
        }
    }

    /// Advances one sample of the filter's output `u`.
    #[inline]
    pub fn update(&mut self, u: f64) -> f64 {
        let mut x = u;
        for s in self.state.iter_mut().take(self.sections) {
            let y = self.alpha * s.y_prev - self.alpha * x + s.u_prev;
            s.u_prev = x;
            s.y_prev = y;
            x = y;
        }
        self.gain * x
    }

    /// The discrete response A(e^{jωT})·gain at `omega_rad_s` for sample period `sample_period_s`.
    pub fn discrete_response(&self, omega_rad_s: f64, sample_period_s: f64) -> Complex<f64> {
        let zi = Complex::from_polar(1.0, -omega_rad_s * sample_period_s);
        let one = Complex::new(1.0, 0.0);
        let a = (zi - self.alpha) / (one - zi * self.alpha);
        a.powu(self.sections as u32) * self.gain
    }

    /// The continuous response Π (ω_a − jω)/(ω_a + jω)·gain.
    pub fn response(&self, omega_rad_s: f64) -> Complex<f64> {
        let jw = Complex::new(0.0, omega_rad_s);
        ((self.omega_a - jw) / (self.omega_a + jw)).powu(self.sections as u32) * self.gain
    }

    /// Starts held on the constant input `x`: every section's input and output at `x`, the
    /// steady state of a constant (a section passes it with gain one).
    pub fn start_at(&mut self, x: f64) {
        for s in self.state.iter_mut().take(self.sections) {
            *s = Section { u_prev: x, y_prev: x };
        }
    }

    /// Starts in the steady state on an input Re Σ Uᵢ e^{jωᵢt} (`phasors`: (Uᵢ, ωᵢ in rad/s)) plus
    /// the constant `dc`, sampled every `sample_period_s`: each section's memory holds its input
    /// and output one sample before t = 0.
    pub fn settle_on(&mut self, phasors: &[(Complex<f64>, f64)], dc: f64, sample_period_s: f64) {
        let zi = |w: f64| Complex::from_polar(1.0, -w * sample_period_s);
        let one = Complex::new(1.0, 0.0);
        let section = |w: f64| (zi(w) - self.alpha) / (one - zi(w) * self.alpha);
        let mut input: Vec<(Complex<f64>, f64)> = phasors.to_vec();
        for s in self.state.iter_mut().take(self.sections) {
            // one sample back: U e^{−jωT}; the section passes DC with gain one
            s.u_prev = dc + input.iter().map(|(u, w)| (u * zi(*w)).re).sum::<f64>();
            for (u, w) in &mut input {
                *u *= section(*w);
            }
            s.y_prev = dc + input.iter().map(|(u, w)| (u * zi(*w)).re).sum::<f64>();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn the_correction_cancels_the_lead_at_the_heave_period_and_keeps_unit_gain() {
        for sections in 1..=MAX_SECTIONS {
            let (w0, lead, gain, t) = (2.0 * PI / 8.0, 0.35, 0.93, 0.01);
            let c = PhaseCorrection::new(sections, w0, lead, gain, t);
            // continuous and (prewarped) discrete responses at ω₀: lag = lead, gain 1/|H|
            for z in [c.response(w0), c.discrete_response(w0, t)] {
                assert!((z.arg() + lead).abs() < 1e-12, "{sections}: {}", z.arg());
                assert!((z.norm() - 1.0 / gain).abs() < 1e-12);
            }
            // all-pass at every frequency
            for w in [0.01, 0.3, 3.0, 30.0] {
                assert!((c.discrete_response(w, t).norm() * gain - 1.0).abs() < 1e-12);
            }
        }
    }

    #[test]
    fn a_sampled_sine_comes_out_with_the_discrete_response_from_the_first_sample() {
        let (w, t) = (2.0 * PI / 7.0, 0.02);
        let mut c = PhaseCorrection::new(2, 2.0 * PI / 9.0, 0.4, 0.9, t);
        let u = Complex::from_polar(1.7, 0.3);
        c.settle_on(&[(u, w)], 0.2, t);
        let h = c.discrete_response(w, t);
        let dc_gain = c.gain;
        let mut worst = 0.0f64;
        for k in 0..3000 {
            let tk = k as f64 * t;
            let x = 0.2 + (u * Complex::from_polar(1.0, w * tk)).re;
            let y = c.update(x);
            let want = 0.2 * dc_gain + (h * u * Complex::from_polar(1.0, w * tk)).re;
            worst = worst.max((y - want).abs());
        }
        assert!(worst < 1e-12, "{worst}");
    }
}
