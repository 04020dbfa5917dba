//! Study-file tables of the hydraulic power unit: the kind of supply (`[design.supply] kind`),
//! its pumps (`[design.pump]`) and the accumulator bank on its pressure line
//! (`[design.hpu_accumulator]`).
use super::kinds::Thermal;
use crate::gas::GasModelKind;
use crate::params;
use crate::study::params::Acts;
use crate::study::params::Check::*;
use serde::{Deserialize, Serialize};

/// What holds the supply pressure.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum SupplyKind {
    /// Constant pressure and any flow (the report's supply).
    #[default]
    Ideal,
    /// Variable-displacement pumps under a pressure compensator set at `supply_pressure_bar`.
    PressureCompensated,
    /// Fixed-displacement pumps with a relief valve set at `supply_pressure_bar`.
    FixedDisplacement,
}

/// Order of the swash-plate response to the compensator.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum SwashOrder {
    /// τ ε̇ = ε* − ε.
    #[default]
    FirstOrder,
    /// ε̈ = (ε* − ε)/τ² − 2ζ ε̇/τ.
    SecondOrder,
}

params! {
    /// The pumps of a power unit (`[design.supply] kind` other than `ideal`): identical axial
    /// piston pumps, each on an electric motor. Defaults: a large industrial open-circuit pump
    /// (Bosch Rexroth A4VSO size 355, RE 92050: 355 cm³/rev, 350 bar nominal, 400 bar peak),
    /// at 1480 rpm (a 4-pole motor at 50 Hz); the efficiencies at the rated point set the
    /// coefficients of Wilson's loss model (`hydraulics::supply::pump`).
    pub struct PumpSpec / RawPump ("design.pump") {
        /// Number of pumps running (a whole number).
        count: f64 ["-"] = 1.0, check Range(1.0, 100.0);
        /// Full displacement of one pump.
        displacement_cc: f64 ["cm³/rev"] = 355.0, check Range(1.0, 10000.0);
        /// Shaft speed.
        speed_rpm: f64 ["rpm"] = 1480.0, check Range(100.0, 5000.0);
        /// Nominal (continuous) pressure rating of the pump (absolute); the set pressure may not
        /// exceed it.
        rated_pressure_bar: f64 ["bar"] = 350.0, check Range(10.0, 1000.0);
        /// Speed at which the rated efficiencies are given.
        rated_speed_rpm: f64 ["rpm"] = 1500.0, check Range(100.0, 5000.0);
        /// Volumetric efficiency at full displacement, rated pressure and rated speed. Typical
        /// of large axial piston pumps: 0.96–0.98.
        rated_volumetric_efficiency: f64 ["-"] = 0.975, check AboveUpTo(0.0, 1.0);
        /// Hydro-mechanical efficiency at the same point. Typical: 0.93–0.96.
        rated_hydromechanical_efficiency: f64 ["-"] = 0.95, check AboveUpTo(0.0, 1.0);
        /// Share of the rated torque loss that is viscous (∝ speed); the rest is Coulomb-like
        /// (∝ pressure).
        viscous_share: f64 ["-"] = 0.35, check Range(0.0, 1.0);
        /// Electric motor efficiency. Default: IEC 60034-30-1 class IE3 for 4-pole motors of
        /// 200 kW and above (95.8 %).
        motor_efficiency: f64 ["-"] = 0.958, check AboveUpTo(0.0, 1.0);
        /// Pressure-compensated: supply pressure fall from no flow to full displacement.
        droop_bar: f64 ["bar"] = 5.0, check Range(0.1, 100.0), acts Acts::Is("../supply.kind", &["pressure-compensated"]);
        /// Pressure-compensated: `first-order` or `second-order` swash-plate response.
        swash_order: SwashOrder ["-"] = SwashOrder::FirstOrder, acts Acts::Is("../supply.kind", &["pressure-compensated"]);
        /// Pressure-compensated: swash-plate time constant τ (second order: 1/ω). Typical
        /// stroking times of compensated pumps are 50–150 ms, about 3τ.
        swash_time_constant_s: f64 ["s"] = 0.03, check Range(1e-4, 10.0), acts Acts::Is("../supply.kind", &["pressure-compensated"]);
        /// Pressure-compensated, second order: damping ratio ζ.
        swash_damping: f64 ["-"] = 0.7, check Range(0.01, 10.0), acts Acts::All(&[Acts::Is("../supply.kind", &["pressure-compensated"]), Acts::Is("swash_order", &["second-order"])]);
        /// Pressure-compensated: power limiter on the whole set (hyperbolic power control, as
        /// Rexroth's LR): displacement held below P/(Δp n D ω); unset: none.
        power_limit_kw: Option<f64> ["kW"] = None, check Range(0.1, 1e5), acts Acts::Is("../supply.kind", &["pressure-compensated"]);
        /// Pressure-compensated: control flow of each compensator to drain.
        standby_flow_lpm: f64 ["L/min"] = 2.0, check Range(0.0, 1000.0);
        /// Fixed-displacement: pressure rise over the relief setting that passes the pumps'
        /// full flow.
        relief_override_bar: f64 ["bar"] = 10.0, check Range(0.1, 200.0), acts Acts::Is("../supply.kind", &["fixed-displacement"]);
        /// Oil volume of the pressure line from the pumps to the valve (20 m of DN 80 pipe is
        /// about 100 L).
        line_volume_l: f64 ["L"] = 100.0, check Range(0.01, 1e5);
    }
}

params! {
    /// The accumulator bank on the power unit's pressure line (only with a pumped supply):
    /// `count` identical gas-loaded accumulators, each of gas volume `volume_l` when empty,
    /// precharged to `precharge_bar`.
    pub struct HpuAccumulatorSpec / RawHpuAccumulator ("design.hpu_accumulator") {
        /// Number of accumulators (a whole number).
        count: f64 ["-"] = 1.0, check Range(1.0, 1000.0);
        /// Gas volume of one empty accumulator (its size).
        volume_l: f64 ["L"], check Range(0.1, 1e5);
        /// Precharge pressure (absolute) of the empty accumulator; it must stay below the lowest
        /// working pressure (typically 0.7–0.9 × it).
        precharge_bar: f64 ["bar"], check Range(1.0, 1000.0);
        /// Temperature at which the precharge was set; unset: `ambient_temperature_k`.
        precharge_temperature_k: Option<f64> ["K"] = None, check Range(200.0, 400.0);
        /// Ambient and initial gas temperature.
        ambient_temperature_k: f64 ["K"] = 293.15, check Range(200.0, 400.0);
        /// `bender-refit` (default), `bender-report` or `ideal`.
        gas_model: GasModelKind ["-"] = GasModelKind::BenderRefit;
        /// `time-constant`, `adiabatic` or `isothermal`.
        thermal: Thermal ["-"] = Thermal::TimeConstant;
        /// τ = m c_v/(hA) at the precharge state (4.22); bladder accumulators of tens of litres
        /// have τ of about 10–60 s (Pourmovahed and Otis, ASME J. Dyn. Syst. 112, 1990).
        thermal_time_constant_s: f64 ["s"] = 30.0, check Range(0.1, 1e5), acts Acts::Is("thermal", &["time-constant"]);
        /// Line loss of one accumulator at `line_rated_flow_lpm` (half laminar, half turbulent).
        line_pressure_drop_bar: f64 ["bar"] = 2.0, check Range(0.01, 500.0);
        /// Flow at which `line_pressure_drop_bar` is given.
        line_rated_flow_lpm: f64 ["L/min"] = 600.0, check Range(1.0, 1e5);
        /// Length of one accumulator's line.
        line_length_m: f64 ["m"] = 2.0, check Range(0.05, 1000.0);
        /// Inner diameter of one accumulator's line.
        line_diameter_mm: f64 ["mm"] = 50.0, check Range(1.0, 1000.0);
    }
}
