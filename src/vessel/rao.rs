//! Motion response amplitude operators (RAOs): the complex ratio of a vessel motion to the wave
//! amplitude, per wave frequency and heading, and the table that holds them.
//!
//! Conventions (docs/vessel.md): origin at the vessel's reference point; x forward, y to port,
//! z up; roll positive turning the port side up, pitch positive bow down, yaw positive bow to
//! port; the heading is the direction the waves travel to, from x towards y (180° head seas).
//! With the wave ζ(t) = a cos(ωt) at the origin, a motion is a |H| cos(ωt + arg H): arg H is a
//! lead. Translations in m/m, rotations in rad/m.

use nalgebra::Complex;

/// A rigid-body degree of freedom of the vessel.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Dof {
    Surge,
    Sway,
    Heave,
    Roll,
    Pitch,
    Yaw,
}

impl Dof {
    pub const ALL: [Dof; 6] = [Dof::Surge, Dof::Sway, Dof::Heave, Dof::Roll, Dof::Pitch, Dof::Yaw];

    /// Its name in a table, `heave`.
    pub fn name(self) -> &'static str {
        ["surge", "sway", "heave", "roll", "pitch", "yaw"][self as usize]
    }

    /// From its name in a table (any case).
    pub fn parse(name: &str) -> Option<Dof> {
        Dof::ALL.into_iter().find(|d| d.name().eq_ignore_ascii_case(name.trim()))
    }

    /// A rotation (roll, pitch, yaw: rad/m) rather than a translation (m/m).
    pub fn is_rotation(self) -> bool {
        matches!(self, Dof::Roll | Dof::Pitch | Dof::Yaw)
    }
}

/// Anything that gives a vessel's RAOs.
pub trait Raos: Send + Sync {
    /// The RAO of `dof` at wave frequency `omega_rad_s` and heading `heading_deg` (m/m or rad/m).
    fn rao(&self, dof: Dof, omega_rad_s: f64, heading_deg: f64) -> Complex<f64>;
}

/// Why a set of RAO points is not a table.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RaoError {
    #[error("no RAO points")]
    Empty,
    #[error("the table has no {0}: the crane's motion needs heave, roll and pitch")]
    MissingDof(&'static str),
    #[error(
        "{dof} at heading {heading_deg}° has {got} periods where the table has {want}: every degree of freedom and heading needs the same periods"
    )]
    Incomplete { dof: &'static str, heading_deg: f64, got: usize, want: usize },
    #[error("{dof} at heading {heading_deg}° and period {period_s} s is given twice")]
    Twice { dof: &'static str, heading_deg: f64, period_s: f64 },
}

/// One point of a table, in SI: amplitude m/m or rad/m, phase rad (a lead).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RaoPoint {
    pub period_s: f64,
    pub heading_deg: f64,
    pub dof: Dof,
    pub amplitude: f64,
    pub phase_rad: f64,
}

/// One degree of freedom at one heading at the table's longest period, beside its long-wave
/// limit (m/m, or rad/m for rotations).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LongWave {
    pub dof: Dof,
    pub heading_deg: f64,
    pub amplitude: f64,
    pub limit: f64,
}

impl LongWave {
    /// The amplitude over its limit.
    pub fn ratio(&self) -> f64 {
        self.amplitude / self.limit
    }
}

/// RAOs on a grid of wave frequencies and headings, interpolated linearly (in ω and in heading)
/// on the complex values, so that every point of the table is reproduced exactly. Beyond the
/// longest period, translations keep their last value and rotations scale with ω² (the wave
/// slope, the long-wave limit); beyond the shortest period the vessel does not move. A heading
/// outside the table is never asked for: [`RaoTable::covers_heading`] is checked at load.
#[derive(Debug, Clone, PartialEq)]
pub struct RaoTable {
    /// Wave frequencies, rad/s, increasing.
    omega_rad_s: Vec<f64>,
    /// Headings, deg, increasing.
    headings_deg: Vec<f64>,
    /// Per degree of freedom, the values at [heading][frequency] (row-major), when given.
    values: [Option<Vec<Complex<f64>>>; 6],
    /// The headings go round the whole circle evenly from 0°.
    full_circle: bool,
}

impl RaoTable {
    /// The table of `points`: every given degree of freedom at every heading and period of the
    /// table, once.
    pub fn from_points(points: &[RaoPoint]) -> Result<RaoTable, RaoError> {
        if points.is_empty() {
            return Err(RaoError::Empty);
        }
        let mut periods: Vec<f64> = points.iter().map(|p| p.period_s).collect();
        periods.sort_by(f64::total_cmp);
        periods.dedup();
        let mut headings: Vec<f64> = points.iter().map(|p| p.heading_deg).collect();
        headings.sort_by(f64::total_cmp);
        headings.dedup();
        // frequencies increase as periods fall
        let omega: Vec<f64> = periods.iter().rev().map(|t| std::f64::consts::TAU / t).collect();
        let (nw, nh) = (omega.len(), headings.len());
        let mut values: [Option<Vec<Option<Complex<f64>>>>; 6] = Default::default();
        for p in points {
            let w = nw - 1 - periods.iter().position(|&t| t == p.period_s).expect("collected");
            let h = headings.iter().position(|&x| x == p.heading_deg).expect("collected");
            let grid = values[p.dof as usize].get_or_insert_with(|| vec![None; nw * nh]);
            let cell = &mut grid[h * nw + w];
            if cell.is_some() {
                return Err(RaoError::Twice { dof: p.dof.name(), heading_deg: p.heading_deg, period_s: p.period_s });
            }
            *cell = Some(Complex::from_polar(p.amplitude, p.phase_rad));
        }
        for dof in [Dof::Heave, Dof::Roll, Dof::Pitch] {
            if values[dof as usize].is_none() {
                return Err(RaoError::MissingDof(dof.name()));
            }
        }
        let mut done: [Option<Vec<Complex<f64>>>; 6] = Default::default();
        for dof in Dof::ALL {
            let Some(grid) = values[dof as usize].take() else { continue };
            for (h, &heading_deg) in headings.iter().enumerate() {
                let got = grid[h * nw..(h + 1) * nw].iter().filter(|c| c.is_some()).count();
                if got != nw {
                    return Err(RaoError::Incomplete { dof: dof.name(), heading_deg, got, want: nw });
                }
            }
            done[dof as usize] = Some(grid.into_iter().map(|c| c.expect("checked")).collect());
        }
        let full_circle = is_full_circle(&headings);
        Ok(RaoTable { omega_rad_s: omega, headings_deg: headings, values: done, full_circle })
    }

    /// Whether the table gives `dof`.
    pub fn has(&self, dof: Dof) -> bool {
        self.values[dof as usize].is_some()
    }

    /// The table's periods, s, increasing.
    pub fn periods_s(&self) -> Vec<f64> {
        self.omega_rad_s.iter().rev().map(|w| std::f64::consts::TAU / w).collect()
    }

    /// The table's headings, deg, increasing.
    pub fn headings_deg(&self) -> &[f64] {
        &self.headings_deg
    }

    /// The table at its longest period against the long-wave limits a floating body obeys:
    /// heave → 1 m/m, pitch → k·|cos β| and roll → k·|sin β| rad/m, k = ω²/g the wave number of
    /// deep water (DNV-RP-C205 3.2.2.3; β the heading). One row per heading and degree of
    /// freedom where the limit is not small (|cos β|, |sin β| ≥ 0.5 for the rotations).
    pub fn long_wave_ratios(&self) -> Vec<LongWave> {
        let w = self.omega_rad_s[0];
        let k = w * w / crate::constants::GRAVITY_M_S2;
        let mut out = Vec::new();
        for &h in &self.headings_deg {
            let (s, c) = h.to_radians().sin_cos();
            for (dof, limit) in [(Dof::Heave, 1.0), (Dof::Pitch, k * c.abs()), (Dof::Roll, k * s.abs())] {
                let small = dof.is_rotation() && limit < 0.5 * k;
                if small || self.values[dof as usize].is_none() {
                    continue;
                }
                let amplitude = self.rao(dof, w, h).norm();
                out.push(LongWave { dof, heading_deg: h, amplitude, limit });
            }
        }
        out
    }

    /// Whether the table's headings go round the whole circle, evenly from 0°.
    pub fn is_full_circle(&self) -> bool {
        self.full_circle
    }

    /// Whether `heading_deg` lies within the table's headings (no extrapolation; a table round
    /// the whole circle covers every heading).
    pub fn covers_heading(&self, heading_deg: f64) -> bool {
        if self.full_circle {
            return true;
        }
        let (lo, hi) = (self.headings_deg[0], *self.headings_deg.last().expect("not empty"));
        heading_deg >= lo - 1e-9 && heading_deg <= hi + 1e-9
    }

    /// The value at table frequency index `w` and heading `heading_deg` (inside the table),
    /// linear between the two headings around it (round the circle for a full-circle table).
    fn at_heading(&self, grid: &[Complex<f64>], w: usize, heading_deg: f64) -> Complex<f64> {
        let nw = self.omega_rad_s.len();
        let nh = self.headings_deg.len();
        if self.full_circle {
            let step = 360.0 / nh as f64;
            let x = heading_deg.rem_euclid(360.0) / step;
            let h0 = (x.floor() as usize).min(nh - 1);
            let f = x - h0 as f64;
            let a = grid[h0 * nw + w];
            return if f == 0.0 { a } else { a + (grid[((h0 + 1) % nh) * nw + w] - a) * f };
        }
        let (h0, f) = bracket(&self.headings_deg, heading_deg);
        let a = grid[h0 * nw + w];
        if f == 0.0 { a } else { a + (grid[(h0 + 1) * nw + w] - a) * f }
    }
}

/// Whether `headings` (increasing) go round the whole circle: from 0° to 360° less one step,
/// evenly (then a heading between the last and 360° lies between the last and the first).
fn is_full_circle(headings: &[f64]) -> bool {
    let n = headings.len();
    if n < 3 || headings[0] != 0.0 {
        return false;
    }
    let step = 360.0 / n as f64;
    headings.iter().enumerate().all(|(i, &x)| (x - i as f64 * step).abs() < 1e-9)
}

/// The index `i` and fraction `f` with x = xs[i] + f (xs[i+1] − xs[i]), x clamped into the range.
fn bracket(xs: &[f64], x: f64) -> (usize, f64) {
    let n = xs.len();
    if n == 1 || x <= xs[0] {
        return (0, 0.0);
    }
    if x >= xs[n - 1] {
        return (n - 1, 0.0);
    }
    let i = xs.partition_point(|&v| v <= x) - 1;
    let f = (x - xs[i]) / (xs[i + 1] - xs[i]);
    (i, f)
}

impl Raos for RaoTable {
    fn rao(&self, dof: Dof, omega_rad_s: f64, heading_deg: f64) -> Complex<f64> {
        let Some(grid) = &self.values[dof as usize] else { return Complex::new(0.0, 0.0) };
        let (w_lo, w_hi) = (self.omega_rad_s[0], *self.omega_rad_s.last().expect("not empty"));
        if omega_rad_s > w_hi * (1.0 + 1e-12) {
            // waves shorter than the table's shortest: the vessel does not follow them
            return Complex::new(0.0, 0.0);
        }
        if omega_rad_s < w_lo {
            // the long-wave limit: translations follow the wave, rotations the wave slope (∝ ω²)
            let last = self.at_heading(grid, 0, heading_deg);
            return if dof.is_rotation() { last * (omega_rad_s / w_lo).powi(2) } else { last };
        }
        let (w0, f) = bracket(&self.omega_rad_s, omega_rad_s);
        let a = self.at_heading(grid, w0, heading_deg);
        if f == 0.0 { a } else { a + (self.at_heading(grid, w0 + 1, heading_deg) - a) * f }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table() -> RaoTable {
        let mut pts = Vec::new();
        for (h, scale) in [(90.0, 1.0), (180.0, 0.5)] {
            for (t, a) in [(5.0, 0.1), (10.0, 0.8), (20.0, 1.0)] {
                for dof in [Dof::Heave, Dof::Roll, Dof::Pitch] {
                    pts.push(RaoPoint { period_s: t, heading_deg: h, dof, amplitude: a * scale, phase_rad: 0.3 * a });
                }
            }
        }
        RaoTable::from_points(&pts).unwrap()
    }

    #[test]
    fn a_table_reproduces_its_own_points_exactly() {
        let t = table();
        for (h, scale) in [(90.0, 1.0), (180.0, 0.5)] {
            for (p, a) in [(5.0, 0.1), (10.0, 0.8), (20.0, 1.0)] {
                let z = t.rao(Dof::Heave, std::f64::consts::TAU / p, h);
                let want = Complex::from_polar(a * scale, 0.3 * a);
                assert!((z - want).norm() < 1e-15, "{p} s {h}°: {z} against {want}");
            }
        }
    }

    #[test]
    fn between_points_the_complex_values_are_linear_in_frequency_and_heading() {
        let t = table();
        let (w1, w2) = (std::f64::consts::TAU / 10.0, std::f64::consts::TAU / 5.0);
        let mid = t.rao(Dof::Roll, 0.5 * (w1 + w2), 135.0);
        let corners = [(w1, 90.0), (w2, 90.0), (w1, 180.0), (w2, 180.0)].map(|(w, h)| t.rao(Dof::Roll, w, h));
        let avg = (corners[0] + corners[1] + corners[2] + corners[3]) * 0.25;
        assert!((mid - avg).norm() < 1e-15);
    }

    #[test]
    fn outside_the_periods_the_limits_hold() {
        let t = table();
        let w_last = std::f64::consts::TAU / 20.0;
        // longer waves: heave keeps its value, pitch falls with ω² like the wave slope
        let h = t.rao(Dof::Heave, 0.5 * w_last, 90.0);
        assert!((h - t.rao(Dof::Heave, w_last, 90.0)).norm() < 1e-15);
        let p = t.rao(Dof::Pitch, 0.5 * w_last, 90.0);
        assert!((p - t.rao(Dof::Pitch, w_last, 90.0) * 0.25).norm() < 1e-15);
        // shorter waves than the table's: no motion; a degree of freedom not given: none
        assert_eq!(t.rao(Dof::Heave, std::f64::consts::TAU / 2.0, 90.0), Complex::new(0.0, 0.0));
        assert_eq!(t.rao(Dof::Surge, 1.0, 90.0), Complex::new(0.0, 0.0));
        assert!(t.covers_heading(135.0) && !t.covers_heading(200.0) && !t.covers_heading(45.0));
    }

    #[test]
    fn a_full_circle_table_interpolates_across_north() {
        let mut pts = Vec::new();
        for (k, h) in (0..24).map(|k| (k, 15.0 * k as f64)) {
            for dof in [Dof::Heave, Dof::Roll, Dof::Pitch] {
                pts.push(RaoPoint { period_s: 8.0, heading_deg: h, dof, amplitude: k as f64, phase_rad: 0.0 });
            }
        }
        let t = RaoTable::from_points(&pts).unwrap();
        let w = std::f64::consts::TAU / 8.0;
        assert!(t.covers_heading(352.5) && t.covers_heading(-7.5));
        // halfway between 345° (23) and 360° = 0° (0)
        assert!((t.rao(Dof::Heave, w, 352.5).re - 11.5).abs() < 1e-12);
        assert!((t.rao(Dof::Heave, w, -7.5).re - 11.5).abs() < 1e-12);
        assert!((t.rao(Dof::Heave, w, 30.0).re - 2.0).abs() < 1e-12);
    }

    #[test]
    fn incomplete_or_repeated_points_and_a_missing_degree_of_freedom_are_refused() {
        let p = |t: f64, h: f64, dof| RaoPoint { period_s: t, heading_deg: h, dof, amplitude: 1.0, phase_rad: 0.0 };
        let full: Vec<RaoPoint> =
            [Dof::Heave, Dof::Roll, Dof::Pitch].into_iter().flat_map(|d| [p(5.0, 0.0, d), p(9.0, 0.0, d)]).collect();
        assert!(RaoTable::from_points(&full).is_ok());
        let mut gap = full.clone();
        gap.remove(1);
        assert!(matches!(RaoTable::from_points(&gap), Err(RaoError::Incomplete { dof: "heave", .. })));
        let mut twice = full.clone();
        twice.push(p(9.0, 0.0, Dof::Roll));
        assert!(matches!(RaoTable::from_points(&twice), Err(RaoError::Twice { dof: "roll", .. })));
        let no_pitch: Vec<RaoPoint> = full.iter().filter(|x| x.dof != Dof::Pitch).copied().collect();
        assert_eq!(RaoTable::from_points(&no_pitch), Err(RaoError::MissingDof("pitch")));
    }
}
