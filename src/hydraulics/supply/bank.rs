//! The accumulator bank on the HPU pressure line: n identical gas-loaded (bladder or piston)
//! accumulators in parallel, lumped as one gas charge of n times the mass behind one line of
//! n parallel branches.
//!
//! The gas follows the same first law as the passive unit's (4.10–4.22, the same
//! [`gas_charge_rates`]); its oil side is at the
//! gas pressure. The bank's flow q_b into the supply line obeys L q̇_b = p_port − p_s − Δp_l(q_b)
//! with the line's inertance L and laminar–turbulent loss Δp_l, and V̇_g = q_b. An empty bank
//! (gas at its full volume V₀) closes: past V₀ the port pressure falls steeply, as the
//! bladder's poppet or the piston's end stop would, p_port = p_g − k (V_g − V₀).

use crate::gas::{AnyGas, GasModel};
use crate::hydraulics::accumulator::gas_charge_rates;

/// An accumulator bank.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AccumulatorBank {
    pub gas: AnyGas,
    /// Gas mass of the whole bank, kg.
    pub gas_mass_kg: f64,
    /// Gas volume of the empty bank (n × the accumulator size) V₀, m³.
    pub volume_m3: f64,
    /// Ambient temperature T_a, K.
    pub ambient_k: f64,
    /// Heat-transfer conductance of the whole bank h·A, W/K (0: adiabatic; ∞: isothermal).
    pub conductance_w_per_k: f64,
    /// Laminar line resistance of the bank R_l, Pa·s/m³.
    pub line_laminar: f64,
    /// Turbulent line resistance of the bank R_t, Pa·s²/m⁶.
    pub line_turbulent: f64,
    /// Line inertance of the bank L, Pa·s²/m³.
    pub line_inertance: f64,
    /// Stiffness of the empty stop k, Pa/m³.
    pub stop_stiffness_pa_per_m3: f64,
}

/// The bank at one state.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct BankRates {
    /// Gas pressure p_g, Pa.
    pub gas_pressure_pa: f64,
    /// V̇_g = q_b, m³/s.
    pub gas_volume_m3: f64,
    /// Ṫ_g (4.21), K/s.
    pub gas_temperature_k: f64,
    /// q̇_b, m³/s².
    pub line_flow_m3_s: f64,
    /// Heat from the gas to ambient, W.
    pub heat_loss_w: f64,
    /// Power lost in the line, W.
    pub line_loss_w: f64,
}

impl AccumulatorBank {
    /// Pressure loss of the line at flow `q` (out of the bank), Pa.
    #[inline]
    pub fn line_loss(&self, q: f64) -> f64 {
        self.line_laminar * q + self.line_turbulent * q * q.abs()
    }

    /// Pressure the empty stop takes off the gas pressure at gas volume `v_g`, Pa.
    #[inline]
    fn stop_pa(&self, v_g: f64) -> f64 {
        self.stop_stiffness_pa_per_m3 * (v_g - self.volume_m3).max(0.0)
    }

    /// Rates with gas volume `v_g` (m³), temperature `t_g` (K) and flow `q` (m³/s) out of the
    /// bank into a line at `p_line` (Pa).
    #[inline]
    pub fn rates(&self, v_g: f64, t_g: f64, q: f64, p_line: f64) -> BankRates {
        let (p_g, heat_in, dt) =
            gas_charge_rates(&self.gas, self.gas_mass_kg, self.ambient_k, self.conductance_w_per_k, t_g, v_g, q);
        let loss = self.line_loss(q);
        BankRates {
            gas_pressure_pa: p_g,
            gas_volume_m3: q,
            gas_temperature_k: dt,
            line_flow_m3_s: (p_g - self.stop_pa(v_g) - p_line - loss) / self.line_inertance,
            heat_loss_w: -heat_in,
            line_loss_w: q * loss,
        }
    }

    /// Gas internal energy, work against the tank pressure p_t, the empty stop's energy and
    /// the line oil's kinetic energy, m·u + p_t V_g + ½k(V_g − V₀)₊² + ½L q², J. The bank's
    /// hydraulic power into the line, (p_s − p_t) q_b, is minus its rate less the heat and line
    /// losses.
    pub fn stored_energy_j(&self, v_g: f64, t_g: f64, q: f64, p_t: f64) -> f64 {
        let over = (v_g - self.volume_m3).max(0.0);
        self.gas_mass_kg * self.gas.internal_energy(t_g, self.gas_mass_kg / v_g)
            + p_t * v_g
            + 0.5 * self.stop_stiffness_pa_per_m3 * over * over
            + 0.5 * self.line_inertance * q * q
    }

    /// Oil held in the bank at gas volume `v_g`, m³.
    pub fn oil_volume_m3(&self, v_g: f64) -> f64 {
        (self.volume_m3 - v_g).max(0.0)
    }

    /// Gas volume at pressure `p_pa` and temperature `t_k` (the bank at rest), m³.
    pub fn gas_volume_at(&self, p_pa: f64, t_k: f64) -> Result<f64, crate::gas::GasError> {
        Ok(self.gas_mass_kg / self.gas.density(t_k, p_pa)?)
    }
}
