//! The crane-tip vertical motion tabulated on a uniform grid for the simulator's inner loop.
//!
//! The crane is rigid and static, so the tip's vertical position, velocity and acceleration are
//! known functions of time. They are evaluated exactly at the grid points and interpolated with
//! cubic Hermite curves (position with velocity as slope, velocity with acceleration as slope):
//! at a 10 ms grid and wave frequencies below 4 rad/s the interpolation error is below 1e-7 m.

use super::Crane;
use crate::sea::VesselMotion;
use crate::sea::mru_file::hermite;

/// Vertical tip motion relative to its position at t = 0.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct TipVertical {
    /// Displacement from the initial tip height in m (up positive).
    pub z_m: f64,
    /// Vertical velocity in m/s.
    pub v_m_s: f64,
    /// Vertical acceleration in m/s².
    pub a_m_s2: f64,
    /// Heave at the MRU in m.
    pub heave_m: f64,
}

/// Tabulated vertical tip motion.
#[derive(Debug, Clone)]
pub struct TipTable {
    dt_s: f64,
    z: Vec<f64>,
    v: Vec<f64>,
    a: Vec<f64>,
    heave: Vec<f64>,
    heave_rate: Vec<f64>,
    /// Initial tip height in the earth frame, m.
    pub z0_m: f64,
}

impl TipTable {
    /// Tabulates `[0, duration_s]` on a grid of `dt_s`.
    pub fn new(crane: &Crane, motion: &dyn VesselMotion, duration_s: f64, dt_s: f64) -> Self {
        let n = (duration_s / dt_s).ceil() as usize + 2;
        let mut t = TipTable { dt_s, z: Vec::with_capacity(n), v: Vec::with_capacity(n), a: Vec::with_capacity(n), heave: Vec::with_capacity(n), heave_rate: Vec::with_capacity(n), z0_m: 0.0 };
        for i in 0..n {
            let m = motion.sample(i as f64 * dt_s);
            let s = crane.tip_state(&m);
            t.z.push(s.position_m.z);
            t.v.push(s.velocity_m_s.z);
            t.a.push(s.acceleration_m_s2.z);
            t.heave.push(m.heave_m);
            t.heave_rate.push(m.heave_rate_m_s);
        }
        t.z0_m = t.z[0];
        for z in &mut t.z {
            *z -= t.z0_m;
        }
        t
    }

    /// Interpolated tip motion at `t_s` (clamped to the table).
    #[inline]
    pub fn at(&self, t_s: f64) -> TipVertical {
        let last = self.z.len() - 2;
        let x = (t_s / self.dt_s).max(0.0);
        let i = (x as usize).min(last);
        let (t0, t1) = (i as f64 * self.dt_s, (i + 1) as f64 * self.dt_s);
        let (z, v, _) = hermite(t0, t1, self.z[i], self.z[i + 1], self.v[i], self.v[i + 1], t_s);
        let (_, a, _) = hermite(t0, t1, self.v[i], self.v[i + 1], self.a[i], self.a[i + 1], t_s);
        let (h, _, _) = hermite(t0, t1, self.heave[i], self.heave[i + 1], self.heave_rate[i], self.heave_rate[i + 1], t_s);
        TipVertical { z_m: z, v_m_s: v, a_m_s2: a, heave_m: h }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sea::{Harmonics, SpectralSea, Spectrum};

    #[test]
    fn table_matches_exact_kinematics() {
        let s = Spectrum::Jonswap { hs_m: 3.0, tp_s: 7.0, gamma: 3.3 };
        let (lo, hi) = s.default_band_rad_s();
        let sea = SpectralSea {
            heave: Harmonics::from_spectrum(&s, 38, lo, hi, 1.0, 1),
            roll: Harmonics::from_spectrum(&s, 38, lo, hi, 0.02, 2),
            pitch: Harmonics::from_spectrum(&s, 38, lo, hi, 0.01, 3),
        };
        let crane = Crane { d1_m: 3.0, a2_m: 15.0, a3_m: 12.0, q1_rad: 1.57, q2_rad: 0.78, q3_rad: -1.0 };
        let tab = TipTable::new(&crane, &sea, 100.0, 0.01);
        for k in 0..500 {
            let t = 0.1987 * k as f64;
            let exact = crane.tip_state(&sea.sample(t));
            let got = tab.at(t);
            assert!((got.z_m + tab.z0_m - exact.position_m.z).abs() < 1e-6);
            assert!((got.v_m_s - exact.velocity_m_s.z).abs() < 1e-5);
            assert!((got.a_m_s2 - exact.acceleration_m_s2.z).abs() < 1e-3);
        }
    }
}
