//! The crane-tip vertical motion tabulated on a uniform grid for the simulator's inner loop.
//!
//! The crane is rigid and static, so the tip's vertical position, velocity and acceleration are
//! known functions of time. They are evaluated exactly at the grid points and interpolated with
//! one quintic Hermite curve per interval through position, velocity and acceleration at both
//! ends, so the interpolated velocity and acceleration are the exact derivatives of the
//! interpolated position (the energy account stays consistent) and, at the default 20 ms grid and wave
//! frequencies below 4 rad/s, the error is below 1e-9 m.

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
        let mut t = TipTable {
            dt_s,
            z: Vec::with_capacity(n),
            v: Vec::with_capacity(n),
            a: Vec::with_capacity(n),
            heave: Vec::with_capacity(n),
            heave_rate: Vec::with_capacity(n),
            z0_m: 0.0,
        };
        for m in motion.samples(dt_s, n) {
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

    /// A tip that stays still at height `z0_m` (the operating point of a linearisation).
    pub fn still(z0_m: f64) -> Self {
        let zeros = vec![0.0; 3];
        TipTable {
            dt_s: 1.0,
            z: zeros.clone(),
            v: zeros.clone(),
            a: zeros.clone(),
            heave: zeros.clone(),
            heave_rate: zeros,
            z0_m,
        }
    }

    /// Interpolated tip motion at `t_s` (clamped to the table).
    #[inline]
    pub fn at(&self, t_s: f64) -> TipVertical {
        let last = self.z.len() - 2;
        let x = (t_s / self.dt_s).max(0.0);
        let i = (x as usize).min(last);
        let (t0, t1) = (i as f64 * self.dt_s, (i + 1) as f64 * self.dt_s);
        let (z, v, a) = quintic_hermite(
            t0,
            t1,
            [self.z[i], self.v[i], self.a[i]],
            [self.z[i + 1], self.v[i + 1], self.a[i + 1]],
            t_s,
        );
        let (h, _, _) =
            hermite(t0, t1, self.heave[i], self.heave[i + 1], self.heave_rate[i], self.heave_rate[i + 1], t_s);
        TipVertical { z_m: z, v_m_s: v, a_m_s2: a, heave_m: h }
    }
}

/// Quintic Hermite value, first and second derivative on [t0, t1] through (x, ẋ, ẍ) at both ends.
#[inline]
pub fn quintic_hermite(t0: f64, t1: f64, p0: [f64; 3], p1: [f64; 3], t: f64) -> (f64, f64, f64) {
    let h = t1 - t0;
    let s = (t - t0) / h;
    let (s2, s3) = (s * s, s * s * s);
    let (s4, s5) = (s3 * s, s3 * s2);
    let b = [
        1.0 - 10.0 * s3 + 15.0 * s4 - 6.0 * s5,
        s - 6.0 * s3 + 8.0 * s4 - 3.0 * s5,
        0.5 * (s2 - 3.0 * s3 + 3.0 * s4 - s5),
        10.0 * s3 - 15.0 * s4 + 6.0 * s5,
        -4.0 * s3 + 7.0 * s4 - 3.0 * s5,
        0.5 * (s3 - 2.0 * s4 + s5),
    ];
    let d = [
        -30.0 * s2 + 60.0 * s3 - 30.0 * s4,
        1.0 - 18.0 * s2 + 32.0 * s3 - 15.0 * s4,
        0.5 * (2.0 * s - 9.0 * s2 + 12.0 * s3 - 5.0 * s4),
        30.0 * s2 - 60.0 * s3 + 30.0 * s4,
        -12.0 * s2 + 28.0 * s3 - 15.0 * s4,
        0.5 * (3.0 * s2 - 8.0 * s3 + 5.0 * s4),
    ];
    let dd = [
        -60.0 * s + 180.0 * s2 - 120.0 * s3,
        -36.0 * s + 96.0 * s2 - 60.0 * s3,
        0.5 * (2.0 - 18.0 * s + 36.0 * s2 - 20.0 * s3),
        60.0 * s - 180.0 * s2 + 120.0 * s3,
        -24.0 * s + 84.0 * s2 - 60.0 * s3,
        0.5 * (6.0 * s - 24.0 * s2 + 20.0 * s3),
    ];
    let c = [p0[0], h * p0[1], h * h * p0[2], p1[0], h * p1[1], h * h * p1[2]];
    let dot = |w: &[f64; 6]| w.iter().zip(&c).map(|(a, b)| a * b).sum::<f64>();
    (dot(&b), dot(&d) / h, dot(&dd) / (h * h))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quintic_hermite_reproduces_a_quintic() {
        let f = |t: f64| {
            [
                1.0 - t + 2.0 * t.powi(3) - 0.5 * t.powi(5),
                -1.0 + 6.0 * t * t - 2.5 * t.powi(4),
                12.0 * t - 10.0 * t.powi(3),
            ]
        };
        let (t0, t1, t) = (0.3, 1.1, 0.77);
        let (x, v, a) = quintic_hermite(t0, t1, f(t0), f(t1), t);
        let e = f(t);
        assert!((x - e[0]).abs() < 1e-12 && (v - e[1]).abs() < 1e-11 && (a - e[2]).abs() < 1e-10);
    }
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
            assert!((got.z_m + tab.z0_m - exact.position_m.z).abs() < 1e-9);
            assert!((got.v_m_s - exact.velocity_m_s.z).abs() < 1e-7);
            assert!((got.a_m_s2 - exact.acceleration_m_s2.z).abs() < 1e-5);
        }
    }
}
