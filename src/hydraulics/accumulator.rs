//! Passive heave compensation (chapter 4, figure 15): a passive cylinder on the same sheave
//! block as the active one, fed through a line from a nitrogen accumulator.
//!
//! The accumulator is a piston accumulator with a massless, frictionless piston, so its oil
//! side is at the gas pressure. The line carries q_l from the accumulator to the passive
//! cylinder; its oil has inertance L = ρ l/A_line and a laminar–turbulent loss, so
//! L q̇_l = p_g − p_D − R_l q_l − R_t q_l|q_l| (a lumped hydraulic line). The passive chamber
//! obeys (4.1): (V_D/β) ṗ_D = q_l − A_s q̇; the gas volume grows with the oil that leaves,
//! V̇_g = q_l, and its temperature follows (4.21). The rod side of the passive cylinder is
//! vented to tank, so the force on the block is A_s (p_D − p_t).
//!
//! The inertance matters numerically as well as physically: without it the chamber compliance
//! behind the line resistance is a sub-millisecond time constant that an explicit integrator
//! must resolve; with it the line is the accumulator's ordinary line resonance (tens of rad/s).

use super::Fluid;
use crate::gas::{AnyGas, GasModel};

crate::state_block! {
    /// The state the passive unit owns: its chamber, its gas charge and its line.
    pub struct PassiveState {
        /// Passive chamber pressure p_D (absolute).
        chamber_pa ["Pa", 1e2],
        /// Gas volume V_g.
        gas_volume_m3 ["m³", 1e-9],
        /// Gas temperature T_g.
        gas_temperature_k ["K", 1e-4],
        /// Heat the gas gave to ambient.
        heat_loss_j ["J", f64::INFINITY],
        /// Energy lost in the line.
        line_loss_j ["J", f64::INFINITY],
        /// Line flow q_l towards the cylinder.
        line_flow_m3_s ["m³/s", 1e-7],
        /// Energy into oil compression in the passive chamber.
        compression_j ["J", f64::INFINITY],
    }
}

impl PassiveState {
    /// Adds the losses between `from` and `self` to the energy account (the gas's stored
    /// energy is a function of the state, see [`PassiveUnit::stored_energy_j`]).
    pub fn account(&self, from: &PassiveState, acc: &mut crate::energy::EnergyAccount) {
        acc.gas_heat_loss_j += self.heat_loss_j - from.heat_loss_j;
        acc.line_loss_j += self.line_loss_j - from.line_loss_j;
        acc.oil_compression_j += self.compression_j - from.compression_j;
    }
}

/// A passive cylinder with its accumulator.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PassiveUnit {
    pub gas: AnyGas,
    /// Gas mass in kg.
    pub gas_mass_kg: f64,
    /// Ambient temperature in K.
    pub ambient_k: f64,
    /// Heat-transfer conductance h·A in W/K (0: adiabatic; ∞: isothermal).
    pub conductance_w_per_k: f64,
    /// Passive cylinder piston area A_s in m².
    pub area_m2: f64,
    /// Oil volume of the passive chamber at q = 0, line included, m³.
    pub dead_volume_m3: f64,
    /// Laminar line resistance R_l in Pa·s/m³.
    pub line_laminar: f64,
    /// Turbulent line resistance R_t in Pa·s²/m⁶.
    pub line_turbulent: f64,
    /// Line inertance L = ρ l/A in Pa·s²/m³.
    pub line_inertance: f64,
    /// Passive piston and rod mass in kg.
    pub moving_mass_kg: f64,
}

/// Rates of the passive unit at one state, with the force and gas pressure behind them.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct PassiveRates {
    /// Force on the sheave block, N (positive extends).
    pub force_n: f64,
    /// Gas pressure in Pa.
    pub gas_pressure_pa: f64,
    /// Rates of the block: ṗ_D (4.1), V̇_g, Ṫ_g (4.21), the heat lost to ambient, the line
    /// loss, q̇_l, and the power into oil compression (p_D − p_t)(V_D/β)ṗ_D.
    pub rates: PassiveState,
}

impl PassiveUnit {
    /// Pressure loss of the line at flow `q` (towards the cylinder), Pa.
    #[inline]
    pub fn line_loss(&self, q: f64) -> f64 {
        self.line_laminar * q + self.line_turbulent * q * q.abs()
    }

    /// Rates at block position q (m) and speed q̇ (m/s) of the unit in state `s`, with tank
    /// pressure p_t (Pa).
    #[inline]
    pub fn rates(&self, fluid: &Fluid, q: f64, qdot: f64, s: &PassiveState, p_t: f64) -> PassiveRates {
        let (p_d, v_g, t_g, ql) = (s.chamber_pa, s.gas_volume_m3, s.gas_temperature_k, s.line_flow_m3_s);
        let (p_g, heat_in, dt) =
            gas_charge_rates(&self.gas, self.gas_mass_kg, self.ambient_k, self.conductance_w_per_k, t_g, v_g, ql);
        let loss = self.line_loss(ql);
        let dql = (p_g - p_d - loss) / self.line_inertance;
        let v_d = (self.dead_volume_m3 + self.area_m2 * q).max(0.1 * self.dead_volume_m3);
        let net = ql - self.area_m2 * qdot; // (4.1)
        PassiveRates {
            force_n: self.area_m2 * (p_d - p_t),
            gas_pressure_pa: p_g,
            rates: PassiveState {
                chamber_pa: fluid.bulk_modulus_at(p_d) / v_d * net,
                gas_volume_m3: ql,
                gas_temperature_k: dt,
                heat_loss_j: -heat_in,
                line_loss_j: ql * loss,
                line_flow_m3_s: dql,
                compression_j: (p_d - p_t) * net,
            },
        }
    }

    /// Gas internal energy, the work against the tank pressure p_t on the vented side and the
    /// kinetic energy of the line oil, m·u + p_t V_g + ½ L q_l², J.
    pub fn stored_energy_j(&self, v_g: f64, t_g: f64, ql: f64, p_t: f64) -> f64 {
        self.gas_mass_kg * self.gas.internal_energy(t_g, self.gas_mass_kg / v_g)
            + p_t * v_g
            + 0.5 * self.line_inertance * ql * ql
    }

    /// Passive force at position q with the gas following a quasi-static process from the
    /// mid-stroke state (q_mid, V_mid, T): isothermal when `isothermal`, else isentropic.
    pub fn static_force_curve(&self, q: f64, q_mid: f64, v_mid: f64, t_k: f64, p_t: f64, isothermal: bool) -> f64 {
        let v = v_mid + self.area_m2 * (q - q_mid);
        let t = if isothermal { t_k } else { isentropic_temperature(&self.gas, self.gas_mass_kg, v_mid, t_k, v) };
        self.area_m2 * (self.gas.pressure_pa(t, self.gas_mass_kg / v) - p_t)
    }
}

/// A gas charge of `mass` kg at (T_g, V_g) whose volume grows at `dv_dt` m³/s, exchanging heat
/// with ambient at `ambient_k` through `conductance_w_per_k` (∞: isothermal): its pressure (Pa),
/// the heat flow into it (W; 4.11, or what holds T when isothermal) and Ṫ_g (4.21), from one
/// evaluation of the gas model.
#[inline]
pub fn gas_charge_rates(
    gas: &AnyGas,
    mass: f64,
    ambient_k: f64,
    conductance_w_per_k: f64,
    t_g: f64,
    v_g: f64,
    dv_dt: f64,
) -> (f64, f64, f64) {
    let (p_g, dpdt, cv) = gas.state(t_g, mass / v_g);
    if conductance_w_per_k.is_infinite() {
        (p_g, t_g * dpdt * dv_dt, 0.0)
    } else {
        let h = conductance_w_per_k * (ambient_k - t_g); // (4.11)
        (p_g, h, h / (mass * cv) - t_g / cv * dpdt * dv_dt / mass) // (4.21)
    }
}

/// Temperature after an isentropic change of a gas charge of `mass` from (V₀, T₀) to V₁
/// (4.21 with τ → ∞, integrated by RK4 in the volume).
pub fn isentropic_temperature(gas: &AnyGas, mass: f64, v0: f64, t0: f64, v1: f64) -> f64 {
    let n = 200;
    let h = (v1 - v0) / n as f64;
    // dT/dV = −(T/c_v)(∂p/∂T)_v / m
    let f = |v: f64, t: f64| {
        let (_, dpdt, cv) = gas.state(t, mass / v);
        -t / cv * dpdt / mass
    };
    let (mut v, mut t) = (v0, t0);
    for _ in 0..n {
        let k1 = f(v, t);
        let k2 = f(v + h / 2.0, t + h / 2.0 * k1);
        let k3 = f(v + h / 2.0, t + h / 2.0 * k2);
        let k4 = f(v + h, t + h * k3);
        t += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
        v += h;
    }
    t
}

/// Why no gas volume gives a pressure ratio.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum AccumulatorSizingError {
    #[error("a pressure ratio {ratio} > 1 and a swept volume {swept_m3} m³ > 0 are needed")]
    Inputs { ratio: f64, swept_m3: f64 },
    #[error("pressure ratio {ratio} needs more than {largest_m3} m³ of gas")]
    TooLarge { ratio: f64, largest_m3: f64 },
    #[error(transparent)]
    Gas(#[from] crate::gas::GasError),
}

/// Sizing: the gas volume at mid-stroke for which the gas pressure varies by the factor
/// `ratio` = p_max/p_min over the swept volume `swept_m3`, starting from (p_mid, T) at mid
/// stroke, isothermal or isentropic. Bisection on the real-gas model.
pub fn gas_volume_for_pressure_ratio(
    gas: &AnyGas,
    swept_m3: f64,
    ratio: f64,
    p_mid_pa: f64,
    t_k: f64,
    isothermal: bool,
) -> Result<f64, AccumulatorSizingError> {
    if !(ratio > 1.0 && swept_m3 > 0.0) {
        return Err(AccumulatorSizingError::Inputs { ratio, swept_m3 });
    }
    let rho_mid = gas.density(t_k, p_mid_pa)?;
    let ratio_at = |v_mid: f64| {
        let m = rho_mid * v_mid;
        let (vmin, vmax) = (v_mid - 0.5 * swept_m3, v_mid + 0.5 * swept_m3);
        let (tmin, tmax) = if isothermal {
            (t_k, t_k)
        } else {
            (isentropic_temperature(gas, m, v_mid, t_k, vmin), isentropic_temperature(gas, m, v_mid, t_k, vmax))
        };
        gas.pressure_pa(tmin, m / vmin) / gas.pressure_pa(tmax, m / vmax)
    };
    let (mut lo, mut hi) = (0.5 * swept_m3 * 1.0001, 1e4 * swept_m3);
    if ratio_at(hi) > ratio {
        return Err(AccumulatorSizingError::TooLarge { ratio, largest_m3: hi });
    }
    while hi - lo > 1e-12 * hi {
        let mid = 0.5 * (lo + hi);
        if ratio_at(mid) > ratio { lo = mid } else { hi = mid }
    }
    Ok(0.5 * (lo + hi))
}

/// Sizing: the gas pressure at mid-stroke that makes the passive cylinder carry `force_n` on
/// area `area_m2` against the tank pressure p_t (Pa).
pub fn balancing_pressure_pa(force_n: f64, area_m2: f64, p_t: f64) -> f64 {
    p_t + force_n / area_m2
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gas::{Bender, Ideal};

    fn unit(gas: AnyGas) -> PassiveUnit {
        let rho = gas.density(293.15, 200e5).unwrap();
        PassiveUnit {
            gas,
            gas_mass_kg: rho * 0.2,
            ambient_k: 293.15,
            conductance_w_per_k: 0.0,
            area_m2: 0.0133,
            dead_volume_m3: 0.005,
            line_laminar: 1e8,
            line_turbulent: 1e9,
            line_inertance: 4.4e6,
            moving_mass_kg: 300.0,
        }
    }

    /// The unit at chamber pressure `p_d` with 0.2 m³ of gas at 293.15 K and line flow `q`.
    fn st(p_d: f64, q: f64) -> PassiveState {
        PassiveState {
            chamber_pa: p_d,
            gas_volume_m3: 0.2,
            gas_temperature_k: 293.15,
            line_flow_m3_s: q,
            ..Default::default()
        }
    }

    #[test]
    fn line_flow_accelerates_with_the_pressure_difference_less_the_loss() {
        let u = unit(AnyGas::Ideal(Ideal::nitrogen()));
        let f = Fluid { bulk_modulus_pa: 1.4e9, density_kg_m3: 870.0, air_release_pressure_pa: 3e5 };
        let p_g = u.gas.pressure_pa(293.15, u.gas_mass_kg / 0.2);
        let r = u.rates(&f, 1.5, 0.0, &st(p_g - 1e5, 0.0), 1e5);
        assert!((r.rates.line_flow_m3_s - 1e5 / 4.4e6).abs() < 1e-9);
        let q = 0.01;
        let r = u.rates(&f, 1.5, 0.0, &st(p_g, q), 1e5);
        assert!((r.rates.line_flow_m3_s + (1e8 * q + 1e9 * q * q) / 4.4e6).abs() < 1e-9);
        assert!((r.rates.line_loss_j - q * (1e8 * q + 1e9 * q * q)).abs() < 1e-6);
    }

    #[test]
    fn at_rest_and_balanced_nothing_moves() {
        let u = unit(AnyGas::Bender(Bender::refit()));
        let f = Fluid { bulk_modulus_pa: 1.4e9, density_kg_m3: 870.0, air_release_pressure_pa: 3e5 };
        let r = u.rates(&f, 1.5, 0.0, &st(200e5, 0.0), 1e5);
        assert!(
            r.rates.line_flow_m3_s.abs() < 1e-6
                && r.rates.chamber_pa.abs() < 1e-3
                && r.rates.gas_temperature_k.abs() < 1e-9
        );
        assert!((r.force_n - 0.0133 * (200e5 - 1e5)).abs() < 1e-6);
        // extending draws oil from the accumulator: the chamber pressure falls first
        let r = u.rates(&f, 1.5, 0.1, &st(200e5, 0.0), 1e5);
        assert!(r.rates.chamber_pa < 0.0);
    }

    #[test]
    fn sizing_helpers_invert_each_other() {
        let g = AnyGas::Bender(Bender::refit());
        // figure 17: 3 m stroke, V_c ≈ 0.04 m³; V_N2 = 5 V_c gives a mild pressure ratio
        let swept = 0.04;
        let v = gas_volume_for_pressure_ratio(&g, swept, 1.3, 150e5, 293.15, false).unwrap();
        let m = g.density(293.15, 150e5).unwrap() * v;
        let t_min = isentropic_temperature(&g, m, v, 293.15, v - swept / 2.0);
        let t_max = isentropic_temperature(&g, m, v, 293.15, v + swept / 2.0);
        let r = g.pressure_pa(t_min, m / (v - swept / 2.0)) / g.pressure_pa(t_max, m / (v + swept / 2.0));
        assert!((r - 1.3).abs() < 1e-6);
        // isothermal ideal gas: (V + ΔV/2)/(V − ΔV/2) = r  →  V = ΔV (r + 1)/(2 (r − 1))
        let vi =
            gas_volume_for_pressure_ratio(&AnyGas::Ideal(Ideal::nitrogen()), swept, 1.3, 150e5, 293.15, true).unwrap();
        assert!((vi - swept * 2.3 / 0.6).abs() < 1e-6);
        assert!((balancing_pressure_pa(6.08e5, 0.0304, 1e5) - (1e5 + 6.08e5 / 0.0304)).abs() < 1e-6);
    }

    #[test]
    fn isentropic_ideal_gas_follows_pv_kappa() {
        let g = AnyGas::Ideal(Ideal::nitrogen());
        let t = isentropic_temperature(&g, 10.0, 0.1, 293.15, 0.08);
        assert!((t - 293.15 * (0.1f64 / 0.08).powf(0.4)).abs() < 1e-6);
    }
}
