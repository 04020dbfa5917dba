//! Gas temperature in a closed volume (4.10–4.22): first law with heat exchange to ambient,
//! dT/dt = (T_a − T)/τ − (T/c_v)(∂p/∂T)_v dv/dt  (4.21), τ = m c_v/(hA)  (4.22).
//!
//! hA is fixed from the time constant at the precharge state, so the real-gas c_v enters the
//! rate as it changes. τ → ∞ is the adiabatic (isentropic) limit, τ → 0 the isothermal one.

use super::model::{GasError, GasModel};

/// A fixed mass of gas exchanging heat with ambient.
#[derive(Clone, Copy)]
pub struct GasCharge<'a> {
    pub model: &'a dyn GasModel,
    /// Gas mass m in kg.
    pub mass_kg: f64,
    /// Ambient temperature T_a in K.
    pub ambient_k: f64,
    /// Heat-transfer conductance h·A in W/K; `f64::INFINITY` for isothermal.
    pub conductance_w_per_k: f64,
}

/// Heat exchange of a gas charge.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum HeatExchange {
    /// No heat exchange (τ → ∞).
    Adiabatic,
    /// Thermal time constant τ in s at the precharge state (4.22).
    TimeConstant(f64),
    /// Temperature held at ambient (τ → 0).
    Isothermal,
}

impl<'a> GasCharge<'a> {
    /// A charge of `volume_m3` at `pressure_pa` and `temperature_k`.
    pub fn precharged(
        model: &'a dyn GasModel,
        volume_m3: f64,
        pressure_pa: f64,
        temperature_k: f64,
        ambient_k: f64,
        heat: HeatExchange,
    ) -> Result<Self, GasError> {
        let rho = model.density(temperature_k, pressure_pa)?;
        let mass = rho * volume_m3;
        let conductance = match heat {
            HeatExchange::Adiabatic => 0.0,
            HeatExchange::Isothermal => f64::INFINITY,
            HeatExchange::TimeConstant(tau) => mass * model.cv(temperature_k, rho) / tau, // (4.22)
        };
        Ok(GasCharge { model, mass_kg: mass, ambient_k, conductance_w_per_k: conductance })
    }

    /// Pressure in Pa at temperature `t_k` and volume `v_m3`.
    #[inline]
    pub fn pressure_pa(&self, t_k: f64, v_m3: f64) -> f64 {
        self.model.pressure_pa(t_k, self.mass_kg / v_m3)
    }

    /// Temperature rate in K/s at (T, V) while the volume changes at `dv_dt` m³/s (4.21);
    /// zero when isothermal.
    #[inline]
    pub fn temperature_rate(&self, t_k: f64, v_m3: f64, dv_dt: f64) -> f64 {
        if self.conductance_w_per_k.is_infinite() {
            return 0.0;
        }
        let rho = self.mass_kg / v_m3;
        let cv = self.model.cv(t_k, rho);
        let specific_volume_rate = dv_dt / self.mass_kg;
        self.conductance_w_per_k * (self.ambient_k - t_k) / (self.mass_kg * cv)
            - t_k / cv * self.model.dpdt_v(t_k, rho) * specific_volume_rate
    }

    /// Heat flow into the gas in W at (T, V, dV/dt): hA(T_a − T) (4.11), or, isothermal, what
    /// keeps T constant, m T (∂p/∂T)_v dv/dt.
    #[inline]
    pub fn heat_flow_w(&self, t_k: f64, v_m3: f64, dv_dt: f64) -> f64 {
        if self.conductance_w_per_k.is_infinite() {
            t_k * self.model.dpdt_v(t_k, self.mass_kg / v_m3) * dv_dt
        } else {
            self.conductance_w_per_k * (self.ambient_k - t_k)
        }
    }

    /// Internal energy U = m·u in J (on the model's reference).
    pub fn internal_energy_j(&self, t_k: f64, v_m3: f64) -> f64 {
        self.mass_kg * self.model.internal_energy(t_k, self.mass_kg / v_m3)
    }
}
