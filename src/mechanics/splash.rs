//! A load crossing the sea surface (the splash zone, DNV-RP-H103 §4.3 simplified method): its
//! submerged fraction follows the bottom's position against the local wave elevation, and the
//! buoyancy, added mass and drag ramp with it; a slamming force resists water entry.
//!
//! The load is a prism of height `height_m` and horizontal area `plan_area_m2`, up positive. With
//! its bottom at z_b and the surface at η, the submergence is h = clamp(η − z_b, 0, H) and the
//! submerged fraction f = h/H. The slamming force ½ρC_sA_p v_r² (v_r the entry speed relative to
//! the water) acts while the bottom penetrates the first h_s = 2m_a/(ρC_sA_p) of the surface: at a
//! constant entry speed its impulse then equals m_a v_r, the momentum the fully developed added
//! mass takes up (slamming as the rate of change of the fluid's momentum, DNV-RP-H103 §3.2).

use crate::constants::GRAVITY_M_S2;

/// The load's splash-zone properties.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SplashBody {
    /// Height of the load, m.
    pub height_m: f64,
    /// Horizontal (plan) area A_p, the area that slams and that heave drag acts on, m².
    pub plan_area_m2: f64,
    /// Displaced volume when fully submerged, m³.
    pub displaced_volume_m3: f64,
    /// Heave added mass when fully submerged, kg.
    pub added_mass_kg: f64,
    /// Heave drag coefficient C_d.
    pub drag_coefficient: f64,
    /// Slamming coefficient C_s (DNV-RP-H103: ≥ 3 for smooth bodies, typically 5).
    pub slamming_coefficient: f64,
    /// Sea-water density ρ, kg/m³.
    pub water_density_kg_m3: f64,
}

/// What the water does on the load at one state.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct SplashForces {
    /// Submerged fraction f, 0 … 1.
    pub submerged_fraction: f64,
    /// Buoyancy ρ g V f, N (up).
    pub buoyancy_n: f64,
    /// Added mass m_a f, kg.
    pub added_mass_kg: f64,
    /// Drag −½ρ C_d A_p f |v_r| v_r, N (up positive).
    pub drag_n: f64,
    /// Slamming force during entry, N (up).
    pub slamming_n: f64,
}

impl SplashBody {
    /// Depth of surface penetration over which the slamming force acts, m (at most the height).
    pub fn slamming_depth_m(&self) -> f64 {
        let denom = self.water_density_kg_m3 * self.slamming_coefficient * self.plan_area_m2;
        if denom > 0.0 { (2.0 * self.added_mass_kg / denom).min(self.height_m) } else { 0.0 }
    }

    /// The forces with the load's bottom at `bottom_z_m` moving at `v_m_s`, and the water
    /// surface at `eta_m` moving at `eta_dot_m_s` (all up positive, one vertical datum).
    #[inline]
    pub fn forces(&self, bottom_z_m: f64, v_m_s: f64, eta_m: f64, eta_dot_m_s: f64) -> SplashForces {
        let rho = self.water_density_kg_m3;
        let h = (eta_m - bottom_z_m).clamp(0.0, self.height_m);
        let f = if self.height_m > 0.0 { h / self.height_m } else { 0.0 };
        // relative to the water at the surface (its vertical particle velocity there is η̇)
        let v_r = v_m_s - eta_dot_m_s;
        let entering = h > 0.0 && h <= self.slamming_depth_m() && v_r < 0.0;
        SplashForces {
            submerged_fraction: f,
            buoyancy_n: rho * GRAVITY_M_S2 * self.displaced_volume_m3 * f,
            added_mass_kg: self.added_mass_kg * f,
            drag_n: -0.5 * rho * self.drag_coefficient * self.plan_area_m2 * f * v_r.abs() * v_r,
            slamming_n: if entering {
                0.5 * rho * self.slamming_coefficient * self.plan_area_m2 * v_r * v_r
            } else {
                0.0
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 30 t steel module: 3 × 4 × 2.5 m, C_s 5, added mass about that of a flat plate.
    fn module() -> SplashBody {
        SplashBody {
            height_m: 2.5,
            plan_area_m2: 12.0,
            displaced_volume_m3: 30e3 / 7850.0,
            added_mass_kg: 25e3,
            drag_coefficient: 2.5,
            slamming_coefficient: 5.0,
            water_density_kg_m3: 1025.0,
        }
    }

    #[test]
    fn buoyancy_and_added_mass_ramp_across_the_height() {
        let b = module();
        let full = 1025.0 * GRAVITY_M_S2 * b.displaced_volume_m3;
        for (z_b, f) in [(1.0, 0.0), (0.0, 0.0), (-0.625, 0.25), (-1.25, 0.5), (-2.5, 1.0), (-40.0, 1.0)] {
            let s = b.forces(z_b, 0.0, 0.0, 0.0);
            assert!((s.submerged_fraction - f).abs() < 1e-15, "{z_b}: {}", s.submerged_fraction);
            assert!((s.buoyancy_n - f * full).abs() < 1e-9 * full);
            assert!((s.added_mass_kg - f * 25e3).abs() < 1e-9);
            assert_eq!((s.drag_n, s.slamming_n), (0.0, 0.0));
        }
        // a wave crest submerges a load that still water would not
        assert!((b.forces(0.0, 0.0, 1.25, 0.0).submerged_fraction - 0.5).abs() < 1e-15);
    }

    #[test]
    fn a_slow_water_entry_in_calm_sea_gives_the_hand_computed_slamming_impulse() {
        let b = module();
        // h_s = 2·25 t/(1025·5·12) = 0.8130 m; at 0.5 m/s the force ½ρC_sA_p v² = 7687.5 N acts
        // for h_s/v = 1.626 s: impulse m_a v = 12 500 N·s
        let v = 0.5;
        let hs = 2.0 * 25e3 / (1025.0 * 5.0 * 12.0);
        assert!((b.slamming_depth_m() - hs).abs() < 1e-12);
        let (dt, mut impulse, mut t) = (1e-5, 0.0, 0.0);
        while t < 10.0 {
            // the bottom from 1 m above the surface, down at v (midpoint rule)
            let z = 1.0 - v * (t + 0.5 * dt);
            impulse += b.forces(z, -v, 0.0, 0.0).slamming_n * dt;
            t += dt;
        }
        let hand = 25e3 * v;
        // measured 2.3e-6 (the step's share of the entry time)
        assert!((impulse - hand).abs() < 1e-5 * hand, "{impulse} against {hand}");
        assert!((0.5 * 1025.0 * 5.0 * 12.0 * v * v - 7687.5).abs() < 1e-9);
        // no slamming leaving the water, above it, or deeper than h_s
        assert_eq!(b.forces(-0.1, 0.5, 0.0, 0.0).slamming_n, 0.0);
        assert_eq!(b.forces(0.5, -0.5, 0.0, 0.0).slamming_n, 0.0);
        assert_eq!(b.forces(-1.0, -0.5, 0.0, 0.0).slamming_n, 0.0);
        // a rising wave slams a load at rest: the relative speed counts
        assert!(b.forces(-0.1, 0.0, 0.0, 0.5).slamming_n > 0.0);
    }

    #[test]
    fn drag_opposes_the_motion_relative_to_the_water_and_grows_with_submergence() {
        let b = module();
        let half = b.forces(-1.25, -1.0, 0.0, 0.0).drag_n;
        let full = b.forces(-5.0, -1.0, 0.0, 0.0).drag_n;
        assert!(half > 0.0 && (full - 2.0 * half).abs() < 1e-9 * full);
        assert!((full - 0.5 * 1025.0 * 2.5 * 12.0).abs() < 1e-9);
        assert!(b.forces(-5.0, 1.0, 0.0, 0.0).drag_n < 0.0);
        // moving with the water: no drag
        assert_eq!(b.forces(-5.0, 0.3, 0.0, 0.3).drag_n, 0.0);
    }
}
