//! Ideal gas pv = RT (4.2–4.4) with a constant heat capacity c_v = R/(κ − 1).

use super::model::{GasError, GasModel, R_N2};

/// Ideal gas.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ideal {
    /// Specific gas constant R in J/(kg·K).
    pub r: f64,
    /// Ratio of heat capacities κ.
    pub kappa: f64,
}

impl Ideal {
    /// Nitrogen: R = 8.314/0.028013 (table 3), κ = 1.4.
    pub fn nitrogen() -> Self {
        Ideal { r: R_N2, kappa: 1.4 }
    }
}

impl GasModel for Ideal {
    fn name(&self) -> &'static str {
        "ideal"
    }
    fn pressure_pa(&self, t: f64, rho: f64) -> f64 {
        rho * self.r * t // (4.2)
    }
    fn dpdt_v(&self, _t: f64, rho: f64) -> f64 {
        rho * self.r
    }
    fn dpdrho_t(&self, t: f64, _rho: f64) -> f64 {
        self.r * t
    }
    fn cv(&self, _t: f64, _rho: f64) -> f64 {
        self.r / (self.kappa - 1.0)
    }
    fn internal_energy(&self, t: f64, _rho: f64) -> f64 {
        self.cv(t, 0.0) * t
    }
    fn check_range(&self, t: f64, rho: f64) -> Result<(), GasError> {
        if t > 0.0 && rho > 0.0 { Ok(()) } else { Err(GasError::NotPositive { t_k: t, rho_kg_m3: rho }) }
    }
}
