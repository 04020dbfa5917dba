//! Energy bookkeeping: where the pump's energy went.
//!
//! Every dissipation is integrated as an extra state, in the block of the component that
//! dissipates it, by the same integrator; each component adds its entries to the account.
//! Stored energies are evaluated as functions of the state. The balance
//! pump + vessel work (+ make-up) = losses + oil compression + Δ(kinetic + elastic + potential)
//! then closes to the integrator's accuracy, which checks that the equations of motion conserve
//! energy (a missing or wrong-signed force shows up as a residual).

use serde::{Deserialize, Serialize};

/// Stored mechanical energy, J.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Stored {
    pub kinetic_j: f64,
    pub elastic_j: f64,
    pub potential_j: f64,
    /// Gas internal energy plus p_t·V_g of an accumulator, J.
    pub gas_j: f64,
    /// Stored energy of the power unit's accumulator bank, J.
    pub bank_j: f64,
}

/// Energy over a run, J.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct EnergyAccount {
    /// Hydraulic energy (p_s − p_t)∫q_P dt delivered by the pump.
    pub pump_hydraulic_j: f64,
    /// Pump shaft energy, hydraulic energy over the pump efficiency.
    pub pump_shaft_j: f64,
    /// Work done on the system by the moving crane tip.
    pub vessel_work_j: f64,
    pub valve_throttling_j: f64,
    pub leakage_j: f64,
    pub relief_j: f64,
    pub friction_j: f64,
    pub end_stop_j: f64,
    pub cable_damping_j: f64,
    pub load_drag_j: f64,
    /// Energy put into oil compression, ∫(p − p_t)(V/β)ṗ dt over the chambers.
    pub oil_compression_j: f64,
    pub kinetic_change_j: f64,
    pub elastic_change_j: f64,
    pub potential_change_j: f64,
    /// Work of the cable tension on the load, ∫F_c ẋ_l dt: a transfer inside the balance (it
    /// reappears in the load's kinetic and potential energy and its drag), reported for insight.
    pub work_on_load_j: f64,
    /// Heat the accumulator gas gave to ambient.
    pub gas_heat_loss_j: f64,
    /// Loss in the line between accumulator and passive cylinder.
    pub line_loss_j: f64,
    /// Change of the gas's internal energy (plus p_t·V_g).
    pub gas_stored_change_j: f64,
    /// The power unit's own entries (a pumped supply; `None` for the ideal source).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub power_unit: Option<PowerUnitEnergy>,
    /// A lowering or hoisting operation's entries (`None` at a fixed depth).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub operation: Option<OperationEnergy>,
    /// The make-up check valves' entries (`None` without them).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub makeup: Option<MakeUpEnergy>,
}

/// Energy through the anti-cavitation make-up check valves, J.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct MakeUpEnergy {
    /// Hydraulic energy the boost line delivered, (p_b − p_t)∫q_mk dt: an input.
    pub delivered_j: f64,
    /// Lost across the check valves, ∫(p_b − p) q_mk dt.
    pub check_valve_j: f64,
}

/// Energy into the system through a lowering or hoisting operation, J.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct OperationEnergy {
    /// Work of the winch on the cable, −∫F_c L̇ dt (negative lowering: the winch brakes).
    pub winch_work_j: f64,
    /// Work of the water on the load: buoyancy, slamming and the added-mass force.
    pub water_work_j: f64,
    /// Energy the changing masses, weights, stiffness and drum inertia put into the stored
    /// energies at a fixed state, ∫(½Ṁv² + Ẇz + ½k̇δ² + ½J̇q̇²) dt.
    pub parametric_j: f64,
}

/// Energy through a hydraulic power unit, J. Its hydraulic output is the account's
/// `pump_hydraulic_j` (what the pumps deliver into the pressure line).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct PowerUnitEnergy {
    /// Electric energy of the motors, shaft energy over the motor efficiency.
    pub electric_j: f64,
    /// Pump shaft energy.
    pub shaft_j: f64,
    /// Slip and torque losses of the pumps (shaft less delivered hydraulic).
    pub pump_loss_j: f64,
    /// Compensator control flow to drain.
    pub standby_j: f64,
    /// Supply relief valve (fixed-displacement pumps).
    pub relief_j: f64,
    /// Compression of the pressure line's oil.
    pub line_compression_j: f64,
    /// Heat the bank's gas gave to ambient.
    pub bank_heat_loss_j: f64,
    /// Loss in the bank's line.
    pub bank_line_loss_j: f64,
    /// Change of the bank's stored energy (gas, stop and line oil).
    pub bank_stored_change_j: f64,
}

impl PowerUnitEnergy {
    /// What the power unit's hydraulic output went into before reaching the valve, J.
    pub fn hydraulic_sinks_j(&self) -> f64 {
        self.standby_j
            + self.relief_j
            + self.line_compression_j
            + self.bank_heat_loss_j
            + self.bank_line_loss_j
            + self.bank_stored_change_j
    }
}

impl EnergyAccount {
    /// Records the change of the stored energies from `s0` to `s1`.
    pub fn add_stored_change(&mut self, s0: &Stored, s1: &Stored) {
        self.kinetic_change_j += s1.kinetic_j - s0.kinetic_j;
        self.elastic_change_j += s1.elastic_j - s0.elastic_j;
        self.potential_change_j += s1.potential_j - s0.potential_j;
        self.gas_stored_change_j += s1.gas_j - s0.gas_j;
        if let Some(e) = &mut self.power_unit {
            e.bank_stored_change_j += s1.bank_j - s0.bank_j;
        }
    }

    /// Inputs minus everything accounted for, J.
    pub fn residual_j(&self) -> f64 {
        self.pump_hydraulic_j
            + self.vessel_work_j
            + self.operation.map_or(0.0, |o| o.winch_work_j + o.water_work_j + o.parametric_j)
            + self.makeup.map_or(0.0, |m| m.delivered_j)
            - (self.valve_throttling_j
                + self.leakage_j
                + self.relief_j
                + self.friction_j
                + self.end_stop_j
                + self.cable_damping_j
                + self.load_drag_j
                + self.oil_compression_j
                + self.kinetic_change_j
                + self.elastic_change_j
                + self.potential_change_j
                + self.gas_heat_loss_j
                + self.line_loss_j
                + self.gas_stored_change_j
                + self.makeup.map_or(0.0, |m| m.check_valve_j)
                + self.power_unit.map_or(0.0, |e| e.hydraulic_sinks_j()))
    }

    /// Residual relative to the gross energy flow (pump energy plus the magnitude of the vessel
    /// work and all losses), dimensionless.
    pub fn closure_error_fraction(&self) -> f64 {
        let gross = self.pump_hydraulic_j.abs()
            + self.vessel_work_j.abs()
            + self.valve_throttling_j.abs()
            + self.leakage_j.abs()
            + self.friction_j.abs()
            + self.cable_damping_j.abs()
            + self.power_unit.map_or(0.0, |e| e.shaft_j.abs())
            + self.makeup.map_or(0.0, |m| m.delivered_j.abs())
            + self.operation.map_or(0.0, |o| o.winch_work_j.abs() + o.water_work_j.abs() + o.parametric_j.abs());
        if gross > 0.0 { self.residual_j().abs() / gross } else { 0.0 }
    }
}
