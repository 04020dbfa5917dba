//! The wave elevation at one horizontal point of the sea chart (1.31), tabulated over a time
//! window for the simulator's inner loop: evaluated exactly at the grid points and interpolated
//! with one quintic Hermite curve per interval, so that the interpolated rate and acceleration
//! are the exact derivatives of the interpolated elevation (as the crane-tip table does).

use super::realisation::Harmonics;
use crate::constants::GRAVITY_M_S2;
use crate::numerics::interpolation::quintic_hermite;

/// The wave elevation at a point, known inside a time window; still water outside it.
#[derive(Debug, Clone, PartialEq)]
pub struct SurfaceTable {
    /// Start of the window, s.
    t0_s: f64,
    /// Grid step, s.
    dt_s: f64,
    /// (ζ m, ζ̇ m/s, ζ̈ m/s²) at t0 + k·dt.
    points: Vec<[f64; 3]>,
    /// Wave number of the largest component k = ω²/g (deep water), 1/m: the decay of the wave
    /// kinematics with depth, e^{kz}.
    pub peak_wave_number_per_m: f64,
}

impl SurfaceTable {
    /// Still water everywhere.
    pub fn still() -> Self {
        SurfaceTable { t0_s: 0.0, dt_s: 1.0, points: Vec::new(), peak_wave_number_per_m: 0.0 }
    }

    /// Bytes a table over `duration_s` on a grid of `dt_s` holds at most (its window is never
    /// longer than the run).
    pub fn held_bytes(duration_s: f64, dt_s: f64) -> f64 {
        ((duration_s + dt_s) / dt_s + 2.0) * std::mem::size_of::<[f64; 3]>() as f64
    }

    /// The elevation ζ(x, y, t) of the harmonics `heave` (the realisation at x = y = 0, the
    /// vessel's heave) at the point (`x_m`, `y_m`) for waves travelling towards `direction_rad`,
    /// on [`t0_s`, `t1_s`] with step `dt_s`: each component's phase shifted by
    /// −k(x cos ψ + y sin ψ), k = ω²/g (1.31 in deep water).
    pub fn at_point(
        heave: &Harmonics,
        x_m: f64,
        y_m: f64,
        direction_rad: f64,
        window_s: (f64, f64),
        dt_s: f64,
    ) -> Self {
        let (t0, t1) = window_s;
        let lever = x_m * direction_rad.cos() + y_m * direction_rad.sin();
        let shifted = Harmonics {
            amplitude: heave.amplitude.clone(),
            omega_rad_s: heave.omega_rad_s.clone(),
            phase_rad: heave
                .omega_rad_s
                .iter()
                .zip(&heave.phase_rad)
                .map(|(w, p)| p - w * w / GRAVITY_M_S2 * lever) // (1.31)
                .collect(),
        };
        let n = if t1 > t0 { ((t1 - t0) / dt_s).ceil() as usize + 2 } else { 0 };
        let points: Vec<[f64; 3]> = (0..n)
            .map(|k| {
                let (z, v, a) = shifted.eval(t0 + k as f64 * dt_s);
                [z, v, a]
            })
            .collect();
        SurfaceTable { t0_s: t0, dt_s, points, peak_wave_number_per_m: Self::peak_wave_number_per_m(heave) }
    }

    /// Wave number k = ω²/g of the largest component of `heave` (deep water), 1/m.
    pub fn peak_wave_number_per_m(heave: &Harmonics) -> f64 {
        let peak = heave
            .amplitude
            .iter()
            .zip(&heave.omega_rad_s)
            .fold((0.0, 0.0), |best, (&a, &w)| if a > best.0 { (a, w) } else { best });
        peak.1 * peak.1 / GRAVITY_M_S2
    }

    /// Elevation, its rate and acceleration at `t_s` (m, m/s, m/s²); still water outside the
    /// window.
    #[inline]
    pub fn at(&self, t_s: f64) -> (f64, f64, f64) {
        let u = (t_s - self.t0_s) / self.dt_s;
        if self.points.len() < 2 || u < 0.0 || u >= (self.points.len() - 1) as f64 {
            return (0.0, 0.0, 0.0);
        }
        let k = u as usize;
        let ta = self.t0_s + k as f64 * self.dt_s;
        quintic_hermite(ta, ta + self.dt_s, self.points[k], self.points[k + 1], t_s)
    }

    /// The vertical water velocity at depth `z_m` (≤ 0 below the mean surface) under the
    /// surface rate `surface_rate_m_s`: decayed by e^{kz} with the peak wave number (deep-water
    /// kinematics of the dominant component), m/s.
    #[inline]
    pub fn velocity_at_depth(&self, surface_rate_m_s: f64, z_m: f64) -> f64 {
        if surface_rate_m_s == 0.0 {
            0.0
        } else {
            surface_rate_m_s * (self.peak_wave_number_per_m * z_m.min(0.0)).exp()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_table_is_the_realisation_shifted_by_the_wave_number_and_still_outside_its_window() {
        let h = Harmonics { amplitude: vec![1.0, 0.3], omega_rad_s: vec![0.8, 1.3], phase_rad: vec![0.2, 1.1] };
        // 20 m down-wave of the origin: the phase lags by k·20 (1.31)
        let s = SurfaceTable::at_point(&h, 20.0, 5.0, 0.0, (10.0, 200.0), 0.05);
        for t in [10.0, 33.3, 99.987, 199.9] {
            let direct: f64 = (0..2)
                .map(|i| {
                    let (a, w, p) = (h.amplitude[i], h.omega_rad_s[i], h.phase_rad[i]);
                    a * (w * t + p - w * w / GRAVITY_M_S2 * 20.0).cos()
                })
                .sum();
            // measured 1.4e-9 m at a 0.05 s grid
            assert!((s.at(t).0 - direct).abs() < 1e-8, "{t}: {} against {direct}", s.at(t).0);
        }
        assert_eq!(s.at(5.0), (0.0, 0.0, 0.0));
        assert_eq!(s.at(400.0), (0.0, 0.0, 0.0));
        assert!((s.peak_wave_number_per_m - 0.64 / GRAVITY_M_S2).abs() < 1e-15);
        // the kinematics decay with depth, none above the surface counts more than at it
        assert_eq!(s.velocity_at_depth(1.0, 3.0), 1.0);
        assert!((s.velocity_at_depth(1.0, -100.0) - (-0.64 / GRAVITY_M_S2 * 100.0f64).exp()).abs() < 1e-15);
        // the interpolated rate is the derivative of the interpolated elevation
        let (t, d) = (57.123, 1e-5);
        let fd = (s.at(t + d).0 - s.at(t - d).0) / (2.0 * d);
        assert!((fd - s.at(t).1).abs() < 1e-7);
    }
}
