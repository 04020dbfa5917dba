//! The hydraulic power unit of a design from `[design.supply] kind`, `[design.pump]` and
//! `[design.hpu_accumulator]`.

use crate::gas::GasError;
use crate::gas::GasModel;
use crate::hydraulics::Relief;
use crate::hydraulics::supply::SupplyError;
use crate::hydraulics::supply::{
    AccumulatorBank, Compensator, PumpControl, PumpSet, PumpedSupply, RatedPoint, Supply, SwashDynamics,
};
use crate::study::model::Design;
use crate::study::schema::*;
use std::f64::consts::PI;

/// rpm to rad/s.
const RPM: f64 = PI / 30.0;

/// The pump set of `p`.
pub fn pump_set(p: &PumpSpec) -> PumpSet {
    let rated = RatedPoint {
        pressure_pa: p.rated_pressure_bar * 1e5,
        speed_rad_s: p.rated_speed_rpm * RPM,
        volumetric_efficiency: p.rated_volumetric_efficiency,
        hydromechanical_efficiency: p.rated_hydromechanical_efficiency,
        viscous_share: p.viscous_share,
    };
    PumpSet::from_rated(p.count, p.displacement_cc * 1e-6 / (2.0 * PI), p.speed_rpm * RPM, &rated, p.motor_efficiency)
}

/// The accumulator bank of `a` on oil of density `rho_oil` (kg/m³).
pub fn bank(a: &HpuAccumulatorSpec, rho_oil: f64) -> Result<AccumulatorBank, GasError> {
    let gas = a.gas_model.model();
    let n = a.count;
    let t0 = a.precharge_temperature_k.unwrap_or(a.ambient_temperature_k);
    let rho0 = gas.density(t0, a.precharge_bar * 1e5)?;
    let (v0, mass) = (n * a.volume_l * 1e-3, n * rho0 * a.volume_l * 1e-3);
    let conductance = a.thermal.conductance_w_per_k(mass, gas.cv(t0, rho0), a.thermal_time_constant_s);
    let (dp, q) = (a.line_pressure_drop_bar * 1e5, a.line_rated_flow_lpm / 6e4);
    let area = PI / 4.0 * (a.line_diameter_mm * 1e-3).powi(2);
    // n equal branches in parallel carry q/n each: R_l/n, R_t/n², L/n
    Ok(AccumulatorBank {
        gas,
        gas_mass_kg: mass,
        volume_m3: v0,
        ambient_k: a.ambient_temperature_k,
        conductance_w_per_k: conductance,
        line_laminar: 0.5 * dp / q / n,
        line_turbulent: 0.5 * dp / (q * q) / (n * n),
        line_inertance: rho_oil * a.line_length_m / area / n,
        // 1 % of the size past empty takes the whole precharge off the port
        stop_stiffness_pa_per_m3: a.precharge_bar * 1e5 / (0.01 * v0),
    })
}

/// The supply of design `d`: the ideal source, or its power unit at rest with the valve drawing
/// `q_valve_m3_s`. Err when the pumps cannot hold the set pressure or the bank cannot work.
pub fn supply(d: &Design, q_valve_m3_s: f64) -> Result<Supply, SupplyError> {
    let s = &d.supply;
    let Some(p) = &d.pump else { return Ok(Supply::Ideal) };
    let set = s.supply_pressure_bar * 1e5;
    let pumps = pump_set(p);
    let control = match s.kind {
        SupplyKind::Ideal => return Ok(Supply::Ideal),
        SupplyKind::PressureCompensated => PumpControl::Compensated(Compensator {
            set_pa: set,
            droop_pa: p.droop_bar * 1e5,
            swash: match p.swash_order {
                SwashOrder::FirstOrder => SwashDynamics::FirstOrder { time_constant_s: p.swash_time_constant_s },
                SwashOrder::SecondOrder => {
                    SwashDynamics::SecondOrder { time_constant_s: p.swash_time_constant_s, damping: p.swash_damping }
                }
            },
            standby_m3_s: p.count * p.standby_flow_lpm / 6e4,
            power_limit_w: p.power_limit_kw.map_or(f64::INFINITY, |kw| kw * 1e3),
            full_flow_m3_s: pumps.full_flow_m3_s(),
        }),
        SupplyKind::FixedDisplacement => PumpControl::Fixed {
            relief: Relief {
                set_pressure_pa: set,
                gradient_m3_s_per_pa: pumps.full_flow_m3_s() / (p.relief_override_bar * 1e5),
            },
        },
    };
    let bank = d.hpu_accumulator.as_ref().map(|a| bank(a, d.fluid.density_kg_m3)).transpose()?;
    let mut unit = PumpedSupply {
        pumps,
        control,
        line_volume_m3: p.line_volume_l * 1e-3,
        bank,
        tank_pa: s.tank_pressure_bar * 1e5,
        initial: Default::default(),
    };
    unit.initial = unit.steady_state(q_valve_m3_s)?;
    Ok(Supply::Pumped(unit))
}
