//! Hydraulic oil: bulk modulus and density.

/// Oil properties. Pressures are absolute.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Fluid {
    /// Effective bulk modulus β in Pa (3.10–3.11).
    pub bulk_modulus_pa: f64,
    /// Density ρ in kg/m³ (3.2).
    pub density_kg_m3: f64,
    /// Absolute pressure in Pa below which released air softens the oil: β falls linearly to
    /// zero at 0 Pa, so a chamber cannot be driven to a negative absolute pressure.
    pub air_release_pressure_pa: f64,
}

impl Fluid {
    /// Effective bulk modulus at absolute pressure `p_pa`, in Pa.
    #[inline]
    pub fn bulk_modulus_at(&self, p_pa: f64) -> f64 {
        if p_pa >= self.air_release_pressure_pa {
            self.bulk_modulus_pa
        } else {
            self.bulk_modulus_pa * (p_pa / self.air_release_pressure_pa).max(0.0)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bulk_modulus_softens_only_below_the_air_release_pressure() {
        let f = Fluid { bulk_modulus_pa: 1.4e9, density_kg_m3: 870.0, air_release_pressure_pa: 5e5 };
        assert_eq!(f.bulk_modulus_at(2e7), 1.4e9);
        assert!((f.bulk_modulus_at(2.5e5) - 0.7e9).abs() < 1.0);
        assert_eq!(f.bulk_modulus_at(-1.0), 0.0);
    }
}
