//! Frequency response: harmonic fits, the transfer functions (3.18)/(3.28), and the measured
//! small-signal response of the nonlinear valve–cylinder or valve–motor rig (figures 8 and 12):
//! a sine on the spool at each frequency, the actuator position and the spool position fitted
//! over the last periods, and x_p/x_v compared with (K_q/A_p)/(s(1 + 2ζ_h s/ω_h + s²/ω_h²)).

use super::error::AnalysisError;
use super::hydraulic::mode;
use crate::hydraulics::Actuator;
use crate::study::build::{self, AnyRig};
use crate::study::schema::{BodeSpec, RigMode, SignalKind};
use crate::study::{RigDef, Study};
use crate::system::rig::Rig;
use crate::system::{Integrator, Plant, RunSettings, run};

/// Complex amplitude (re, im) of the component at `omega` in samples (t, x), fitted by least
/// squares with an offset and a linear drift: x ≈ c + d·t + a·cos ωt + b·sin ωt, returned as
/// a − i b.
pub fn harmonic(t: &[f64], x: &[f64], omega: f64) -> Option<(f64, f64)> {
    use nalgebra::{Matrix4, Vector4};
    let mut m = Matrix4::zeros();
    let mut r = Vector4::zeros();
    for (&ti, &xi) in t.iter().zip(x) {
        let phi = Vector4::new(1.0, ti, (omega * ti).cos(), (omega * ti).sin());
        m += phi * phi.transpose();
        r += phi * xi;
    }
    let c = m.lu().solve(&r)?;
    Some((c[2], -c[3]))
}

/// One frequency of a sweep.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BodePoint {
    pub omega_rad_s: f64,
    /// Measured x_p/x_v of the nonlinear model (per unit of normalised spool opening).
    pub measured: (f64, f64),
    /// (3.18)/(3.28) at the same frequency.
    pub analytic: (f64, f64),
    /// ω_h and ζ_h of (3.19)/(3.29) at the start state.
    pub omega_h_rad_s: f64,
    pub zeta_h: f64,
    /// K_q/A_p (or K_q/D_m) of (3.18)/(3.28), 1/s per unit opening.
    pub gain_per_s: f64,
}

/// (3.18)/(3.28) at `omega`: (K_q/A) / (jω (1 − (ω/ω_h)² + j 2ζ ω/ω_h)) as (re, im).
pub fn transfer_function(omega: f64, gain_per_s: f64, omega_h: f64, zeta_h: f64) -> (f64, f64) {
    let (u, v) = (1.0 - (omega / omega_h).powi(2), 2.0 * zeta_h * omega / omega_h);
    // jω (u + jv) = −ωv + jωu
    let (re, im) = (-omega * v, omega * u);
    let q = re * re + im * im;
    (gain_per_s * re / q, -gain_per_s * im / q)
}

/// Magnitude in dB of a complex number.
pub fn db(z: (f64, f64)) -> f64 {
    20.0 * (z.0 * z.0 + z.1 * z.1).sqrt().log10()
}

/// Phase in degrees of a complex number.
pub fn phase_deg(z: (f64, f64)) -> f64 {
    z.1.atan2(z.0).to_degrees()
}

fn run_rig<A: Actuator>(p: &Rig<A>, settings: &RunSettings) -> (crate::system::RunResult, f64, f64, f64) {
    let a = crate::system::rig::RigState::read(&p.initial_state()).actuator;
    let inertia = p.actuator.inertia() + p.load_inertia;
    let u = &p.power;
    let m =
        mode(&p.actuator, &u.fluid, &u.valve, u.supply_pa, u.tank_pa, a.q, a.p1_pa, a.p2_pa, inertia, p.load_damping);
    let kq = u.valve.flow_gain(u.supply_pa, u.tank_pa, 0.0);
    (run(p, settings), m.omega_rad_s, m.damping_ratio, kq / p.actuator.displacement_1())
}

/// The response of rig `def` to a spool sine of `amplitude` (normalised opening) at `omega`,
/// after `settle_s`, fitted over `periods` periods; RK4 at `step_s` with the checks of `base`.
pub fn response(def: &RigDef, base: &RunSettings, omega: f64, b: &BodeSpec) -> Result<BodePoint, AnalysisError> {
    let (amplitude, settle_s, periods, step_s) = (b.amplitude, b.settle_s, b.periods, b.step_s);
    let mut d = def.clone();
    let f = omega / std::f64::consts::TAU;
    d.control.mode = RigMode::OpenLoop;
    d.control.signal = SignalKind::Sine;
    d.control.amplitude = amplitude;
    d.control.frequency_hz = f;
    d.control.initial = 0.0;
    d.control.start_s = 0.0;
    let duration = settle_s + periods / f;
    // at least 50 samples a period
    let every = ((1.0 / f / 50.0) / step_s).floor().max(1.0);
    let settings = RunSettings {
        duration_s: duration,
        step_s,
        output_interval_s: every * step_s,
        integrator: Integrator::Rk4,
        ..*base
    };
    let (r, wh, zh, kq_over_a) = match build::rig(&d) {
        AnyRig::Cylinder(p) => run_rig(&p, &settings),
        AnyRig::Motor(p) => run_rig(&p, &settings),
    };
    if !r.stable {
        return Err(AnalysisError::RigDiverged {
            rig: def.head.name.clone(),
            omega_rad_s: omega,
            reason: r.reason.map(|r| r.to_string()).unwrap_or_default(),
        });
    }
    let t = r.column("time_s");
    let x = r.column(r.columns[2]);
    let xv = r.column("spool_position");
    let start = t.iter().position(|&ti| ti >= settle_s).unwrap_or(0);
    let fit = |v: &[f64]| harmonic(&t[start..], &v[start..], omega).ok_or(AnalysisError::SingularFit);
    let (a, b) = fit(&x)?;
    let (c, dd) = fit(&xv)?;
    let den = c * c + dd * dd;
    let measured = ((a * c + b * dd) / den, (b * c - a * dd) / den);
    Ok(BodePoint {
        omega_rad_s: omega,
        measured,
        analytic: transfer_function(omega, kq_over_a, wh, zh),
        omega_h_rad_s: wh,
        zeta_h: zh,
        gain_per_s: kq_over_a,
    })
}

/// A sweep of every rig of the study over `[bode]`'s frequencies.
pub fn sweep(study: &Study) -> Result<Vec<(String, Vec<BodePoint>)>, AnalysisError> {
    let b = study.bode.as_ref().ok_or(AnalysisError::NoBode)?;
    use rayon::prelude::*;
    study
        .rigs
        .iter()
        .map(|r| {
            let pts: Result<Vec<BodePoint>, AnalysisError> =
                b.omega_rad_s.par_iter().map(|&w| response(r, &build::run_settings(study, 1.0), w, b)).collect();
            pts.map(|p| (r.head.name.clone(), p))
        })
        .collect()
}
