//! Pressure-relief valve from a chamber to tank with a linear override characteristic.

/// Relief valve parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Relief {
    /// Cracking pressure (absolute) in Pa.
    pub set_pressure_pa: f64,
    /// Flow gradient above cracking in m³/(s·Pa).
    pub gradient_m3_s_per_pa: f64,
}

impl Relief {
    /// Flow to tank in m³/s at chamber pressure `p_pa`.
    #[inline]
    pub fn flow(&self, p_pa: f64) -> f64 {
        self.gradient_m3_s_per_pa * (p_pa - self.set_pressure_pa).max(0.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn closed_below_set_pressure() {
        let r = Relief { set_pressure_pa: 3.8e7, gradient_m3_s_per_pa: 1e-8 };
        assert_eq!(r.flow(3.7e7), 0.0);
        assert!((r.flow(3.9e7) - 1e-2).abs() < 1e-12);
    }
}
