//! Study-file tables of the static sizing (sections 3.1 and 3.4, tables 6 and 7).

use crate::params;
use crate::study::params::Check::*;

params! {
    /// Design requirements from the sea (study level). Unset design values come from `[sea]`:
    /// the most probable maximum over `operation_duration_h` of a spectral sea, or the largest
    /// value of the realisation (regular sea, MRU record).
    pub struct Requirements / RawRequirements ("sizing") {
        /// Duration of the operation for the most probable maximum (DNV-RP-H103: 3 h sea state).
        operation_duration_h: f64 ["h"] = 3.0, check AboveUpTo(0.0, 1000.0);
        /// Design heave velocity at the crane tip; unset: from the sea.
        design_heave_velocity_m_s: Option<f64> ["m/s"] = None, check Range(0.01, 20.0);
        /// Design heave amplitude at the crane tip (half the excursion); unset: from the sea.
        design_heave_amplitude_m: Option<f64> ["m"] = None, check Range(0.01, 30.0);
        /// Design heave acceleration at the crane tip; unset: from the sea.
        design_heave_acceleration_m_s2: Option<f64> ["m/s²"] = None, check Range(0.01, 50.0);
        /// Fraction of the tip motion left on the load by the compensator; it sets the dynamic
        /// cable tension (M_tot + m_a)·r·a + drag(r·v).
        residual_motion_fraction: f64 ["-"] = 0.1, check Range(0.0, 1.0);
    }
}

params! {
    /// How one design is sized, its ratings and its catalogue. The sized values replace the
    /// design's bore, rod, stroke, valve rating, displacement and accumulator when a sized study
    /// is written.
    pub struct SizingSpec / RawSizing ("design.sizing") {
        /// Hydromechanical efficiency η_m of (3.5) and (3.23).
        mechanical_efficiency: f64 ["-"] = 0.95, check Range(0.3, 1.0);
        /// Volumetric efficiency η_v of (3.6) and (3.24).
        volumetric_efficiency: f64 ["-"] = 0.95, check Range(0.3, 1.0);
        /// Load pressure the actuator is sized at, p_L/p_s: 2/3 is the valve's maximum-power
        /// point (3.4). The convex sizing keeps p_L ≤ this fraction of p_s (valve authority).
        load_pressure_fraction: f64 ["-"] = 0.6666666666666666, check AboveUpTo(0.0, 1.0);
        /// Rod diameter over bore.
        rod_ratio: f64 ["-"] = 0.7, check Range(0.0, 0.95);
        /// Stroke added to the heave-derived one, as a fraction of it.
        stroke_margin: f64 ["-"] = 0.2, check Range(0.0, 5.0);
        /// Add the actuator's own inertia (moving mass, or drum and wound cable) at the design
        /// acceleration to the load.
        include_actuator_inertia: bool ["-"] = true;
        /// Discharge coefficient C_d of the valve, (3.7)–(3.8).
        discharge_coefficient: f64 ["-"] = 0.7, check AboveUpTo(0.0, 1.0);
        /// Spool stroke x_v for the area gradient b = A_v/x_v (3.9).
        spool_stroke_mm: f64 ["mm"] = 10.0, check Positive;
        /// Pressure drop per metering edge at which catalogue valve flows are rated.
        valve_rating_pressure_drop_bar: f64 ["bar"] = 35.0, check Positive;
        /// Accumulator (translational with `[design.accumulator]`): largest over smallest gas
        /// pressure over the stroke.
        gas_pressure_ratio: f64 ["-"] = 1.3, check AboveUpTo(1.0, 10.0);
        /// Accumulator: gas pressure at mid stroke (absolute); sets the passive bore.
        gas_pressure_mid_bar: f64 ["bar"] = 200.0, check AboveUpTo(1.0, 1000.0);
        /// Convex sizing: lowest supply pressure; unset: p_s is fixed at `supply_pressure_bar`.
        min_supply_pressure_bar: Option<f64> ["bar"] = None, check Positive;
        /// Convex sizing: highest supply pressure (pump and valve rating); unset: p_s is fixed.
        max_supply_pressure_bar: Option<f64> ["bar"] = None, check Positive;
        /// Pressure rating of the actuator: p_L ≤ this.
        actuator_pressure_rating_bar: Option<f64> ["bar"] = None, check Positive;
        /// Smallest and largest bore the catalogue offers (translational), [min, max].
        bore_range_mm: Option<Vec<f64>> ["mm"] = None, check Positive;
        /// Smallest and largest motor displacement the catalogue offers (rotational), [min, max].
        displacement_range_l_per_rad: Option<Vec<f64>> ["L/rad"] = None, check Positive;
        /// Largest valve: rated flow per edge at `valve_rating_pressure_drop_bar`.
        max_valve_flow_lpm: Option<f64> ["L/min"] = None, check Positive;
        /// Largest pump flow.
        max_pump_flow_lpm: Option<f64> ["L/min"] = None, check Positive;
        /// Space for the cylinder stroke.
        max_stroke_m: Option<f64> ["m"] = None, check Positive;
        /// Catalogue bores to snap to.
        catalogue_bores_mm: Option<Vec<f64>> ["mm"] = None, check Positive;
        /// Catalogue rods to snap to (the largest at or below `rod_ratio`·bore).
        catalogue_rods_mm: Option<Vec<f64>> ["mm"] = None, check Positive;
        /// Catalogue motor displacements to snap to.
        catalogue_displacements_l_per_rad: Option<Vec<f64>> ["L/rad"] = None, check Positive;
        /// Power unit: size it two ways, pumps for the peak flow and pumps for the flow over the
        /// sea with an accumulator bank working in this pressure band below the set pressure;
        /// unset: the peak-flow sizing only.
        hpu_allowed_pressure_drop_bar: Option<f64> ["bar"] = None, check Range(0.1, 500.0);
        /// Power unit: percentile of the actuator flow over the design sea the pumps deliver;
        /// unset: its mean.
        hpu_pump_percentile: Option<f64> ["%"] = None, check Range(1.0, 100.0);
        /// Power unit: the pumps' delivered flow, given (size only the bank for it); unset: from
        /// `hpu_pump_percentile`.
        hpu_pump_flow_lpm: Option<f64> ["L/min"] = None, check Range(1.0, 1e6);
        /// Power unit: bank precharge over the lowest working pressure (typically 0.7–0.9).
        hpu_precharge_fraction: f64 ["-"] = 0.9, check AboveUpTo(0.0, 1.0);
        /// Power unit: size of one accumulator of the bank (gas volume, empty).
        hpu_accumulator_size_l: f64 ["L"] = 50.0, check Range(0.1, 1e5);
        /// Catalogue valve sizes: rated flow per edge at `valve_rating_pressure_drop_bar`.
        catalogue_valve_flows_lpm: Option<Vec<f64>> ["L/min"] = None, check Positive;
    }
}
