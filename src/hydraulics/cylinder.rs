//! Asymmetric double-acting cylinder (3.10–3.12) with leakage, viscous friction, dead volumes
//! and end stops. q is the piston position in m, 0 fully retracted, `stroke_m` fully extended.

use super::actuator::{Actuator, EndStop};

/// Cylinder parameters (SI).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cylinder {
    /// Piston-side area A₁ in m².
    pub area_piston_m2: f64,
    /// Rod-side (annulus) area A₂ in m².
    pub area_rod_side_m2: f64,
    /// Stroke in m.
    pub stroke_m: f64,
    /// Dead volume of chamber 1 at q = 0, V₁₀, including lines, in m³.
    pub dead_volume_1_m3: f64,
    /// Dead volume of chamber 2 at q = stroke, V₂₀, including lines, in m³.
    pub dead_volume_2_m3: f64,
    /// Internal leakage C_im in m³/(s·Pa).
    pub internal_leakage: f64,
    /// External leakage C_em in m³/(s·Pa).
    pub external_leakage: f64,
    /// Viscous friction B_p in N·s/m.
    pub viscous_friction_n_s_per_m: f64,
    /// Coulomb friction in N (smoothed over `coulomb_speed_m_s`).
    pub coulomb_friction_n: f64,
    /// Speed over which Coulomb friction builds up (tanh), m/s.
    pub coulomb_speed_m_s: f64,
    /// Piston, rod and sheave mass m_t in kg.
    pub moving_mass_kg: f64,
    /// End-stop contact stiffness in N/m.
    pub end_stop_stiffness_n_per_m: f64,
    /// End-stop contact damping in N·s/m (acts only while penetrating).
    pub end_stop_damping_n_s_per_m: f64,
}

impl Actuator for Cylinder {
    fn displacement_1(&self) -> f64 {
        self.area_piston_m2
    }
    fn displacement_2(&self) -> f64 {
        self.area_rod_side_m2
    }
    #[inline]
    fn volumes_m3(&self, q: f64) -> (f64, f64) {
        // (3.10)–(3.11); never below a tenth of the dead volume, even deep in an end stop
        let v1 = (self.dead_volume_1_m3 + self.area_piston_m2 * q).max(0.1 * self.dead_volume_1_m3);
        let v2 = (self.dead_volume_2_m3 + self.area_rod_side_m2 * (self.stroke_m - q)).max(0.1 * self.dead_volume_2_m3);
        (v1, v2)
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
            self.viscous_friction_n_s_per_m,
            self.coulomb_friction_n,
            self.coulomb_speed_m_s,
            qdot,
        )
    }
    #[inline]
    fn end_stop(&self, q: f64, qdot: f64) -> EndStop {
        let pen = if q < 0.0 {
            q
        } else if q > self.stroke_m {
            q - self.stroke_m
        } else {
            return EndStop::default();
        };
        let (k, c) = (self.end_stop_stiffness_n_per_m, self.end_stop_damping_n_s_per_m);
        EndStop {
            force: -k * pen - c * qdot,
            energy_j: 0.5 * k * pen * pen,
            damping_power_w: c * qdot * qdot,
            contact: true,
        }
    }
    fn inertia(&self) -> f64 {
        self.moving_mass_kg
    }
    fn initial_position(&self) -> f64 {
        0.5 * self.stroke_m
    }
    fn stroke(&self) -> Option<f64> {
        Some(self.stroke_m)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hydraulics::{Fluid, actuator::*};

    fn cyl() -> Cylinder {
        Cylinder {
            area_piston_m2: 0.02835,
            area_rod_side_m2: 0.015,
            stroke_m: 3.0,
            dead_volume_1_m3: 0.01,
            dead_volume_2_m3: 0.01,
            internal_leakage: 0.0,
            external_leakage: 0.0,
            viscous_friction_n_s_per_m: 1e4,
            coulomb_friction_n: 0.0,
            coulomb_speed_m_s: 0.01,
            moving_mass_kg: 1000.0,
            end_stop_stiffness_n_per_m: 1e8,
            end_stop_damping_n_s_per_m: 1e5,
        }
    }

    #[test]
    fn closed_chambers_give_the_hydraulic_spring() {
        // Blocked ports: a small displacement dq changes the force by −k_h dq with
        // k_h = β (A₁²/V₁ + A₂²/V₂).
        let c = cyl();
        let f = Fluid { bulk_modulus_pa: 1.4e9, density_kg_m3: 870.0, air_release_pressure_pa: 5e5 };
        let (q, v, p1, p2) = (1.5, 1e-3, 2e7, 5e6);
        let r = chamber_rates(&c, &f, q, v, p1, p2, 1e5, 0.0, 0.0);
        let df_dt = c.area_piston_m2 * r.dp1_pa_s - c.area_rod_side_m2 * r.dp2_pa_s;
        let kh = hydraulic_stiffness(&c, &f, q, p1, p2);
        assert!((df_dt / v + kh).abs() / kh < 1e-12);
        // analytic: V1 = 0.01 + 0.02835*1.5, V2 = 0.01 + 0.015*1.5
        let expect = 1.4e9 * (0.02835f64.powi(2) / (0.01 + 0.02835 * 1.5) + 0.015f64.powi(2) / (0.01 + 0.015 * 1.5));
        assert!((kh - expect).abs() / expect < 1e-12);
    }

    #[test]
    fn leakage_power_is_positive_and_end_stop_pushes_back() {
        let mut c = cyl();
        c.internal_leakage = 1e-12;
        c.external_leakage = 1e-13;
        let f = Fluid { bulk_modulus_pa: 1.4e9, density_kg_m3: 870.0, air_release_pressure_pa: 5e5 };
        let r = chamber_rates(&c, &f, 1.0, 0.0, 2e7, 5e6, 1e5, 0.0, 0.0);
        assert!(r.dp1_pa_s < 0.0 && r.dp2_pa_s > 0.0);
        let e = 1e-12 * 1.5e7f64.powi(2) + 1e-13 * (1.99e7f64.powi(2) + 4.9e6f64.powi(2));
        assert!((r.leakage_power_w - e).abs() / e < 1e-12);
        let s = c.end_stop(3.01, 0.2);
        assert!(s.contact && s.force < 0.0);
        assert!(c.end_stop(1.0, 5.0).force == 0.0);
        assert!(c.end_stop(-0.01, -0.1).force > 0.0);
    }
}
