//! Vessel motion at the motion reference unit (MRU): heave, roll and pitch with their first and
//! second time derivatives.

use crate::sea::Harmonics;

/// One MRU sample: heave z in m (up positive), roll φ and pitch θ in rad, and their rates.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct MruSample {
    pub heave_m: f64,
    pub heave_rate_m_s: f64,
    pub heave_accel_m_s2: f64,
    pub roll_rad: f64,
    pub roll_rate_rad_s: f64,
    pub roll_accel_rad_s2: f64,
    pub pitch_rad: f64,
    pub pitch_rate_rad_s: f64,
    pub pitch_accel_rad_s2: f64,
}

impl MruSample {
    /// From (value, rate, acceleration) of heave, roll and pitch.
    pub fn from_channels(heave: (f64, f64, f64), roll: (f64, f64, f64), pitch: (f64, f64, f64)) -> Self {
        MruSample {
            heave_m: heave.0,
            heave_rate_m_s: heave.1,
            heave_accel_m_s2: heave.2,
            roll_rad: roll.0,
            roll_rate_rad_s: roll.1,
            roll_accel_rad_s2: roll.2,
            pitch_rad: pitch.0,
            pitch_rate_rad_s: pitch.1,
            pitch_accel_rad_s2: pitch.2,
        }
    }
}

/// A source of vessel motion.
pub trait VesselMotion: Send + Sync {
    /// The motion at time `t_s`.
    fn sample(&self, t_s: f64) -> MruSample;

    /// The motion at t = k0·dt, (k0 + 1)·dt, … (`n` samples); sources may override with a
    /// faster evaluation on a uniform grid that gives the same values for every k0 that is a
    /// multiple of 512.
    fn samples_from(&self, dt_s: f64, k0: usize, n: usize) -> Vec<MruSample> {
        (k0..k0 + n).map(|k| self.sample(k as f64 * dt_s)).collect()
    }

    /// The wave elevation ζ at the crane base as a sum of harmonics (1.31), when the motion
    /// comes from one (a spectral or regular sea): the sea the load meets in the splash zone.
    fn wave_elevation(&self) -> Option<&Harmonics> {
        None
    }

    /// The vertical motion of the point `r` (m, crane-base frame) as harmonics (amplitude m,
    /// ω rad/s, phase rad; cos(ωt + φ)), when the motion is a sum of harmonics: lets a filter
    /// that has run on it forever start in its steady state.
    fn vertical_harmonics_at(&self, _r_m: [f64; 3]) -> Option<Vec<(f64, f64, f64)>> {
        None
    }
}

/// A vessel at rest.
pub struct Calm;

impl VesselMotion for Calm {
    fn sample(&self, _t_s: f64) -> MruSample {
        MruSample::default()
    }
}
