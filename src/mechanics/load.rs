//! Submerged load (section 2.2): gravity, buoyancy, added mass and quadratic drag (2.6–2.8).

use crate::constants::GRAVITY_M_S2;

/// Load properties.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Load {
    /// Dry mass M_l in kg.
    pub mass_kg: f64,
    /// Displaced volume in m³ (buoyancy F_b).
    pub displaced_volume_m3: f64,
    /// Hydrodynamic added mass m_a in kg (2.7).
    pub added_mass_kg: f64,
    /// Drag coefficient C_d of (2.8).
    pub drag_coefficient: f64,
    /// Projected area A_f in m² of (2.8).
    pub projected_area_m2: f64,
    /// Sea-water density ρ in kg/m³.
    pub water_density_kg_m3: f64,
}

impl Load {
    /// Drag force ½ ρ C_d A_f |v| v in N, opposing `velocity_m_s` (2.8).
    #[inline]
    pub fn drag_n(&self, velocity_m_s: f64) -> f64 {
        0.5 * self.water_density_kg_m3
            * self.drag_coefficient
            * self.projected_area_m2
            * velocity_m_s.abs()
            * velocity_m_s
    }

    /// Submerged weight F_g − F_b of the load alone in N (2.6).
    pub fn submerged_weight_n(&self) -> f64 {
        (self.mass_kg - self.water_density_kg_m3 * self.displaced_volume_m3) * GRAVITY_M_S2
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn steel_load_loses_an_eighth_of_its_weight() {
        let l = Load {
            mass_kg: 30e3,
            displaced_volume_m3: 30e3 / 7850.0,
            added_mass_kg: 0.0,
            drag_coefficient: 1.0,
            projected_area_m2: 4.0,
            water_density_kg_m3: 1025.0,
        };
        let w = l.submerged_weight_n() / GRAVITY_M_S2;
        assert!((w - 30e3 * (1.0 - 1025.0 / 7850.0)).abs() < 1e-6);
        assert!((l.drag_n(-2.0) + 0.5 * 1025.0 * 4.0 * 4.0).abs() < 1e-9);
    }
}
