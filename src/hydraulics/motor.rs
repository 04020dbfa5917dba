//! Hydraulic motor on the drum (3.25–3.27): q is the drum angle in rad (positive hauls in).

use super::actuator::{Actuator, EndStop};

/// Motor parameters (SI).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Motor {
    /// Displacement D_m in m³/rad.
    pub displacement_m3_per_rad: f64,
    /// Oil volume on side A (motor half plus lines) in m³.
    pub volume_a_m3: f64,
    /// Oil volume on side B in m³.
    pub volume_b_m3: f64,
    /// Internal (cross-port) leakage in m³/(s·Pa).
    pub internal_leakage: f64,
    /// External (drain) leakage per side in m³/(s·Pa).
    pub external_leakage: f64,
    /// Viscous friction B_m in N·m·s/rad.
    pub viscous_friction_n_m_s: f64,
    /// Coulomb friction torque in N·m (smoothed over `coulomb_speed_rad_s`).
    pub coulomb_friction_n_m: f64,
    /// Speed over which Coulomb friction builds up (tanh), rad/s.
    pub coulomb_speed_rad_s: f64,
    /// Inertia of the motor rotors (and gearing) referred to the drum shaft, kg·m².
    pub inertia_kg_m2: f64,
}

impl Actuator for Motor {
    fn displacement_1(&self) -> f64 {
        self.displacement_m3_per_rad
    }
    fn displacement_2(&self) -> f64 {
        self.displacement_m3_per_rad
    }
    #[inline]
    fn volumes_m3(&self, _q: f64) -> (f64, f64) {
        (self.volume_a_m3, self.volume_b_m3)
    }
    fn internal_leakage(&self) -> f64 {
        self.internal_leakage
    }
    fn external_leakage(&self) -> f64 {
        self.external_leakage
    }
    #[inline]
    fn friction(&self, qdot: f64) -> f64 {
        super::actuator::friction(
            self.viscous_friction_n_m_s,
            self.coulomb_friction_n_m,
            self.coulomb_speed_rad_s,
            qdot,
        )
    }
    #[inline]
    fn end_stop(&self, _q: f64, _qdot: f64) -> EndStop {
        EndStop::default()
    }
    fn inertia(&self) -> f64 {
        self.inertia_kg_m2
    }
    fn initial_position(&self) -> f64 {
        0.0
    }
    fn stroke(&self) -> Option<f64> {
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hydraulics::{Fluid, actuator::*};

    #[test]
    fn steady_speed_needs_displacement_flow_plus_leakage() {
        let m = Motor {
            displacement_m3_per_rad: 5e-5,
            volume_a_m3: 5e-3,
            volume_b_m3: 5e-3,
            internal_leakage: 1e-12,
            external_leakage: 0.0,
            viscous_friction_n_m_s: 0.5,
            coulomb_friction_n_m: 0.0,
            coulomb_speed_rad_s: 0.1,
            inertia_kg_m2: 0.0,
        };
        let f = Fluid { bulk_modulus_pa: 1e9, density_kg_m3: 890.0, air_release_pressure_pa: 5e5 };
        let (w, pa, pb) = (180.0, 1.095e7, 0.915e7);
        let q = 5e-5 * w + 1e-12 * (pa - pb);
        let r = chamber_rates(&m, &f, 0.0, w, pa, pb, 1e5, q, -q);
        assert!(r.dp1_pa_s.abs() < 1e-6 && r.dp2_pa_s.abs() < 1e-6);
        assert!((hydraulic_force(&m, pa, pb, 1e5) - 5e-5 * 1.8e6).abs() < 1e-9);
    }
}
