//! Hoisting cable as a lumped spring–damper with half its mass at each end (section 2.1).

/// Cable properties.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cable {
    /// Nominal diameter d_c in m (drum layering, 2.9–2.10).
    pub diameter_m: f64,
    /// Axial stiffness E·A_c in N (2.1).
    pub axial_stiffness_n: f64,
    /// Linear mass ρ·A_c in kg/m (2.3).
    pub linear_mass_kg_per_m: f64,
    /// Density of the cable material in kg/m³ (buoyancy of the submerged cable).
    pub material_density_kg_m3: f64,
    /// Dimensionless damping ratio ζ of (2.2).
    pub damping_ratio: f64,
}

/// The cable paid out to a given length.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CableSpan {
    /// Unstretched hanging length L_c in m.
    pub length_m: f64,
    /// Stiffness k_c = EA/L_c in N/m (2.1).
    pub stiffness_n_per_m: f64,
    /// Mass m_c = ρ A_c L_c in kg (2.3).
    pub mass_kg: f64,
    /// Damping b_c = 2ζ√(k_c m_c) in N·s/m (2.2).
    pub damping_n_s_per_m: f64,
}

impl Cable {
    /// The span of cable hanging below the tip.
    pub fn span(&self, length_m: f64) -> CableSpan {
        let k = self.axial_stiffness_n / length_m; // (2.1)
        let m = self.linear_mass_kg_per_m * length_m; // (2.3)
        CableSpan {
            length_m,
            stiffness_n_per_m: k,
            mass_kg: m,
            damping_n_s_per_m: 2.0 * self.damping_ratio * (k * m).sqrt(),
        } // (2.2)
    }
}

impl CableSpan {
    /// Tension in N for elongation `stretch_m` and elongation rate `stretch_rate_m_s` (2.4 with
    /// the damping of 2.2). A slack cable (stretch ≤ 0) carries nothing.
    #[inline]
    pub fn tension_n(&self, stretch_m: f64, stretch_rate_m_s: f64) -> f64 {
        if stretch_m > 0.0 {
            self.stiffness_n_per_m * stretch_m + self.damping_n_s_per_m * stretch_rate_m_s
        } else {
            0.0
        }
    }

    /// Elastic energy ½ k δ² in J.
    pub fn elastic_energy_j(&self, stretch_m: f64) -> f64 {
        let d = stretch_m.max(0.0);
        0.5 * self.stiffness_n_per_m * d * d
    }

    /// Power dissipated by cable damping, b δ̇² in W (zero when slack).
    #[inline]
    pub fn damping_power_w(&self, stretch_m: f64, stretch_rate_m_s: f64) -> f64 {
        if stretch_m > 0.0 { self.damping_n_s_per_m * stretch_rate_m_s * stretch_rate_m_s } else { 0.0 }
    }

    /// Natural frequency (2.5) in rad/s for a load-end mass `mass_kg`.
    pub fn natural_frequency_rad_s(&self, mass_kg: f64) -> f64 {
        (self.stiffness_n_per_m / mass_kg).sqrt()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stiffness_mass_and_damping_follow_2_1_to_2_3() {
        let c = Cable {
            diameter_m: 0.034,
            axial_stiffness_n: 5.0e7,
            linear_mass_kg_per_m: 4.0,
            material_density_kg_m3: 7850.0,
            damping_ratio: 0.1,
        };
        let s = c.span(3000.0);
        assert!((s.stiffness_n_per_m - 5.0e7 / 3000.0).abs() < 1e-9);
        assert!((s.mass_kg - 12000.0).abs() < 1e-9);
        assert!((s.damping_n_s_per_m - 0.2 * (s.stiffness_n_per_m * 12000.0).sqrt()).abs() < 1e-9);
        // k ∝ 1/L, so the natural frequency with a fixed load falls as √(1/L)
        let f1 = c.span(500.0).natural_frequency_rad_s(30e3);
        let f2 = c.span(2000.0).natural_frequency_rad_s(30e3);
        assert!((f1 / f2 - 2.0).abs() < 1e-12);
        assert_eq!(s.tension_n(-0.1, 1.0), 0.0);
    }
}
