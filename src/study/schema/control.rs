//! Study-file tables of what a controller knows: the sensors it reads (study level: the
//! vessel's motion reference unit and the load cell and encoder of every design compared) and
//! its own model of the plant (`[design.controller_model]`).
use crate::params;
pub use crate::sensors::Preset;
use crate::sensors::SensorValues;
use crate::study::params::Check::*;

params! {
    /// Sensors. `preset` gives every value; any key set here overrides the preset's. `ideal` is
    /// the report's perfect sensors. `typical` (sources in docs/sensors.md): MRU 100 Hz,
    /// 5 ms latency, 20 µg/√Hz, 100 µg bias, 3rd-order heave filter at 200 s, roll and pitch
    /// 0.03° RMS (10 s correlation) (Kongsberg Seatex MRU 5: heave "5 cm or 5 %, whichever is larger", 100 Hz);
    /// load cell 2 kN RMS at 100 Hz with a 20 ms filter; cylinder position 0.1 mm; drum encoder
    /// 16384 counts per revolution. Sensors other than `ideal` need a digital controller
    /// (`design.controller.cycle_time_s` > 0).
    pub struct SensorSpec / RawSensors ("sensors") {
        /// `ideal` or `typical`.
        preset: Preset ["-"] = Preset::Ideal;
        /// MRU output rate; unset: the preset's (ideal: every controller cycle).
        mru_sample_rate_hz: Option<f64> ["Hz"] = None, check Range(1.0, 10000.0);
        /// Delay from an MRU sample to its reading at the controller; unset: the preset's.
        mru_latency_s: Option<f64> ["s"] = None, check Range(0.0, 2.0);
        /// Accelerometer noise, one-sided amplitude spectral density; unset: the preset's.
        mru_accel_noise_ug_per_sqrt_hz: Option<f64> ["µg/√Hz"] = None, check Range(0.0, 1e5);
        /// Constant accelerometer bias; unset: the preset's.
        mru_accel_bias_ug: Option<f64> ["µg"] = None, check Range(-1e5, 1e5);
        /// Heave filter order: 2, 3 or 4 (Butterworth high-pass), 0 for none (exact heave and
        /// rate); unset: the preset's.
        mru_heave_filter_order: Option<u64> ["-"] = None, check Range(0.0, 4.0);
        /// Heave filter corner period (a real unit's "heave period"); unset: the preset's.
        mru_heave_filter_period_s: Option<f64> ["s"] = None, check Range(1.0, 1e4);
        /// Phase-corrected heave: all-pass sections after the heave filter that cancel its phase
        /// lead at the heave period, with the gain there restored (Godhavn, OCEANS '98); 0 for
        /// the raw filter; unset: the preset's (0).
        mru_heave_correction_sections: Option<u64> ["-"] = None, check Range(0.0, 3.0);
        /// Heave period the correction is tuned to; unset: the sea's peak period (a unit that
        /// tracks the measured heave period).
        mru_heave_correction_period_s: Option<f64> ["s"] = None, check Range(1.0, 100.0);
        /// RMS noise of each roll and pitch sample; unset: the preset's.
        mru_angle_noise_deg: Option<f64> ["deg"] = None, check Range(0.0, 10.0);
        /// Correlation time of the roll and pitch errors (first-order Gauss–Markov; 0: white);
        /// unset: the preset's.
        mru_angle_noise_correlation_s: Option<f64> ["s"] = None, check Range(0.0, 1e4);
        /// MRU position [x, y, z] in the crane-base frame (the report: at the base); unset: the
        /// preset's.
        mru_lever_arm_m: Option<Vec<f64>> ["m"] = None, check Range(-500.0, 500.0);
        /// Load-cell sample rate; unset: the preset's (ideal: every controller cycle).
        load_cell_sample_rate_hz: Option<f64> ["Hz"] = None, check Range(1.0, 10000.0);
        /// RMS noise of each load-cell sample; unset: the preset's.
        load_cell_noise_kn: Option<f64> ["kN"] = None, check Range(0.0, 1e4);
        /// Time constant of the load cell's first-order filter; unset: the preset's.
        load_cell_filter_time_s: Option<f64> ["s"] = None, check Range(0.0, 10.0);
        /// Cylinder position resolution (one count); unset: the preset's.
        encoder_resolution_mm: Option<f64> ["mm"] = None, check Range(0.0, 100.0);
        /// Drum encoder counts per revolution (0: exact); unset: the preset's.
        encoder_counts_per_rev: Option<f64> ["-"] = None, check Range(0.0, 1e9);
    }
}

impl SensorSpec {
    /// The preset's values with this table's overrides.
    pub fn values(&self) -> SensorValues {
        let mut v = self.preset.values();
        macro_rules! over {
            ($($k:ident),*) => { $( if let Some(x) = self.$k { v.$k = x; } )* };
        }
        over!(
            mru_latency_s,
            mru_accel_noise_ug_per_sqrt_hz,
            mru_accel_bias_ug,
            mru_heave_filter_order,
            mru_heave_filter_period_s,
            mru_heave_correction_sections,
            mru_angle_noise_deg,
            mru_angle_noise_correlation_s,
            load_cell_noise_kn,
            load_cell_filter_time_s,
            encoder_resolution_mm,
            encoder_counts_per_rev
        );
        if self.mru_sample_rate_hz.is_some() {
            v.mru_sample_rate_hz = self.mru_sample_rate_hz;
        }
        if self.mru_heave_correction_period_s.is_some() {
            v.mru_heave_correction_period_s = self.mru_heave_correction_period_s;
        }
        if self.load_cell_sample_rate_hz.is_some() {
            v.load_cell_sample_rate_hz = self.load_cell_sample_rate_hz;
        }
        if let Some(a) = &self.mru_lever_arm_m
            && a.len() == 3
        {
            v.mru_lever_arm_m = [a[0], a[1], a[2]];
        }
        v
    }
}

impl Default for SensorSpec {
    fn default() -> Self {
        RawSensors::default().resolve("sensors").expect("the defaults are valid")
    }
}

params! {
    /// The controller's own model of the plant: what the inverse valve (5.6–5.7) and the tension
    /// feedback (5.8–5.9) are computed from. Every unset key is the plant's nominal value, so an
    /// absent table is a controller that knows its plant exactly.
    pub struct ControllerModelSpec / RawControllerModel ("design.controller_model") {
        /// Valve rating the controller assumes (with `valve_rated_pressure_drop_bar`); unset:
        /// the valve's.
        valve_rated_flow_lpm: Option<f64> ["L/min"] = None, check Range(0.1, 1e5);
        /// Pressure drop of that rating per metering edge; unset: the valve's.
        valve_rated_pressure_drop_bar: Option<f64> ["bar"] = None, check Range(1.0, 500.0);
        /// Multiplier on the valve flow gain the controller assumes (1.05: it believes the valve
        /// 5 % stronger than it is; the feedforward then under-opens by 5 %).
        flow_gain_factor: f64 ["-"] = 1.0, check Range(0.1, 10.0);
        /// A fixed pressure drop per metering edge for (5.7), as the report's inverse valve;
        /// unset: the load-dependent drop of the actuator's steady state.
        pressure_drop_bar: Option<f64> ["bar"] = None, check Range(1.0, 500.0);
        /// Cylinder bore the controller assumes; unset: the cylinder's.
        bore_mm: Option<f64> ["mm"] = None, check Range(10.0, 2000.0);
        /// Cylinder rod the controller assumes; unset: the cylinder's.
        rod_mm: Option<f64> ["mm"] = None, check Range(0.0, 2000.0);
        /// Motor displacement the controller assumes; unset: the motor's (or the case's).
        displacement_l_per_rad: Option<f64> ["L/rad"] = None, check Range(1e-3, 1000.0);
        /// Multiplier on the actuator's viscous friction in the dynamic inverse.
        friction_factor: f64 ["-"] = 1.0, check Range(0.0, 100.0);
        /// Multiplier on the actuator's leakage in the leakage compensation.
        leakage_factor: f64 ["-"] = 1.0, check Range(0.0, 100.0);
        /// Multiplier on the actuator inertia of the dynamic inverse and of (5.9).
        inertia_factor: f64 ["-"] = 1.0, check Range(0.1, 10.0);
        /// The drum radius the controller's layer model gives over the true one: the real
        /// layers pack tighter or looser than (2.9)'s 0.8·d_c pitch, and the rope flattens under
        /// load (rotational designs; 1.01: it believes the drum 1 % larger, so it under-turns
        /// by 1 %).
        drum_radius_factor: f64 ["-"] = 1.0, check Range(0.8, 1.2);
    }
}

impl ControllerModelSpec {
    /// Whether the controller knows its plant exactly.
    pub fn is_exact(&self) -> bool {
        *self == Self::default()
    }
}

impl Default for ControllerModelSpec {
    fn default() -> Self {
        RawControllerModel::default().resolve("design.controller_model").expect("the defaults are valid")
    }
}
