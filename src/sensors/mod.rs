//! The sensors a real heave-compensation controller reads: the motion reference unit
//! ([`mru`]), the cable load cell and the actuator position encoder ([`load_cell`]).
//!
//! Each is optional: an absent sensor gives the controller the exact value at its sample
//! instant. The `ideal` preset has none; the `typical` preset's values and their sources are in
//! [`Preset::values`].

pub mod heave_filter;
pub mod load_cell;
pub mod mru;
pub mod phase_correction;
pub mod predictor;

pub use heave_filter::HeaveFilter;
pub use load_cell::{Encoder, LoadCell, LoadCellSpec};
pub use mru::{Mru, MruReading, MruSpec};

use crate::constants::GRAVITY_M_S2;

/// The sensors of a design, SI.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Sensors {
    pub mru: Option<MruSpec>,
    pub load_cell: Option<LoadCellSpec>,
    pub encoder: Encoder,
}

impl Sensors {
    /// Every signal exact (the report's assumption).
    pub fn is_ideal(&self) -> bool {
        self.mru.is_none() && self.load_cell.is_none() && self.encoder.resolution == 0.0
    }
}

impl Default for Encoder {
    fn default() -> Self {
        Encoder { resolution: 0.0 }
    }
}

/// A named set of sensor values.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Deserialize, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Preset {
    /// Exact signals, no delay: today's (and the report's) perfect sensors.
    Ideal,
    /// Values of a commercial heave-compensation sensor set (see [`Preset::values`]).
    Typical,
}

/// Every sensor value in study units: what a preset gives and a study may override.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SensorValues {
    /// MRU output rate, Hz (`None`: at every controller cycle).
    pub mru_sample_rate_hz: Option<f64>,
    pub mru_latency_s: f64,
    pub mru_accel_noise_ug_per_sqrt_hz: f64,
    pub mru_accel_bias_ug: f64,
    /// 0: no heave filter (the exact heave).
    pub mru_heave_filter_order: u64,
    pub mru_heave_filter_period_s: f64,
    /// All-pass sections of the phase-corrected heave (0: the raw filter).
    pub mru_heave_correction_sections: u64,
    /// Heave period the correction is tuned to, s (`None`: the sea's peak period).
    pub mru_heave_correction_period_s: Option<f64>,
    pub mru_angle_noise_deg: f64,
    pub mru_angle_noise_correlation_s: f64,
    pub mru_lever_arm_m: [f64; 3],
    /// Load-cell rate, Hz (`None`: at every controller cycle).
    pub load_cell_sample_rate_hz: Option<f64>,
    pub load_cell_noise_kn: f64,
    pub load_cell_filter_time_s: f64,
    pub encoder_resolution_mm: f64,
    pub encoder_counts_per_rev: f64,
}

impl Preset {
    /// The preset's values.
    ///
    /// `typical`, with sources:
    /// - MRU output 100 Hz, heave accuracy "5 cm or 5 %, whichever is larger", roll and pitch
    ///   0.03° RMS: Kongsberg Seatex MRU 5 specification (as quoted in its integration manual).
    /// - Roll and pitch errors wander slowly, as an aided unit's do: first-order Gauss–Markov
    ///   with a 10 s correlation time (our assumption; white errors of 0.03° at 100 Hz would put
    ///   1 cm of sample-to-sample noise on a 20 m lever, which no crane sees).
    /// - MRU latency 5 ms: "a few ms" for the telegram (about 40 bytes at 115.2 kbaud is 3.5 ms)
    ///   and its processing.
    /// - Accelerometer noise 20 µg/√Hz and bias 100 µg: navigation-grade MEMS or quartz
    ///   accelerometers are specified at a few to a few tens of µg/√Hz (our choice inside that
    ///   range; the noise and bias model of accelerometer datasheets: total noise = density ×
    ///   √bandwidth, a constant zero-g offset).
    /// - Heave filter: 3rd-order Butterworth high-pass at 200 s. Its corner trades the phase
    ///   lead in the wave band (about 2·T/T_c: 8 % at 8 s) against double-integrated noise
    ///   (about 1 cm RMS here); chosen so that the unit meets its 5 cm on the shipped JONSWAP
    ///   sea (H_s 1.5 m, T_p 8 s; tests/sensors.rs), and order 3 so that a constant bias leaves
    ///   no heave offset.
    /// - Load cell: 2 kN RMS noise (0.1 % of a 2 MN load pin, a usual resolution), 100 Hz,
    ///   20 ms first-order filter.
    /// - Cylinder position 0.1 mm (magnetostrictive position sensor); drum encoder 2¹⁴ counts
    ///   per revolution (14-bit absolute encoder).
    pub fn values(self) -> SensorValues {
        match self {
            Preset::Ideal => SensorValues {
                mru_sample_rate_hz: None,
                mru_latency_s: 0.0,
                mru_accel_noise_ug_per_sqrt_hz: 0.0,
                mru_accel_bias_ug: 0.0,
                mru_heave_filter_order: 0,
                mru_heave_filter_period_s: 100.0,
                mru_heave_correction_sections: 0,
                mru_heave_correction_period_s: None,
                mru_angle_noise_deg: 0.0,
                mru_angle_noise_correlation_s: 0.0,
                mru_lever_arm_m: [0.0; 3],
                load_cell_sample_rate_hz: None,
                load_cell_noise_kn: 0.0,
                load_cell_filter_time_s: 0.0,
                encoder_resolution_mm: 0.0,
                encoder_counts_per_rev: 0.0,
            },
            Preset::Typical => SensorValues {
                mru_sample_rate_hz: Some(100.0),
                mru_latency_s: 0.005,
                mru_accel_noise_ug_per_sqrt_hz: 20.0,
                mru_accel_bias_ug: 100.0,
                mru_heave_filter_order: 3,
                mru_heave_filter_period_s: 200.0,
                mru_heave_correction_sections: 0,
                mru_heave_correction_period_s: None,
                mru_angle_noise_deg: 0.03,
                mru_angle_noise_correlation_s: 10.0,
                mru_lever_arm_m: [0.0; 3],
                load_cell_sample_rate_hz: Some(100.0),
                load_cell_noise_kn: 2.0,
                load_cell_filter_time_s: 0.02,
                encoder_resolution_mm: 0.1,
                encoder_counts_per_rev: 16384.0,
            },
        }
    }
}

impl SensorValues {
    /// The sensors in SI, for a controller of cycle `cycle_time_s` on a cylinder (`rotational`
    /// false) or a drum, the heave correction tuned to `sea_period_s` unless the values give
    /// its period. A sensor whose every value is exact is left out.
    pub fn sensors(&self, cycle_time_s: f64, rotational: bool) -> Sensors {
        self.sensors_on(cycle_time_s, rotational, None)
    }

    /// As [`Self::sensors`], on a sea of peak period `sea_period_s` (the heave correction's
    /// period when the values give none).
    pub fn sensors_on(&self, cycle_time_s: f64, rotational: bool, sea_period_s: Option<f64>) -> Sensors {
        let rate = |r: Option<f64>| r.unwrap_or(if cycle_time_s > 0.0 { 1.0 / cycle_time_s } else { 0.0 });
        let mru_exact = self.mru_latency_s == 0.0
            && self.mru_accel_noise_ug_per_sqrt_hz == 0.0
            && self.mru_accel_bias_ug == 0.0
            && self.mru_heave_filter_order == 0
            && self.mru_angle_noise_deg == 0.0
            && self.mru_sample_rate_hz.is_none();
        let mru = (!mru_exact).then(|| MruSpec {
            sample_rate_hz: rate(self.mru_sample_rate_hz),
            latency_s: self.mru_latency_s,
            accel_noise_density: self.mru_accel_noise_ug_per_sqrt_hz * 1e-6 * GRAVITY_M_S2,
            accel_bias_m_s2: self.mru_accel_bias_ug * 1e-6 * GRAVITY_M_S2,
            filter_order: self.mru_heave_filter_order as usize,
            filter_period_s: self.mru_heave_filter_period_s,
            correction_sections: self.mru_heave_correction_sections as usize,
            correction_period_s: self.mru_heave_correction_period_s.or(sea_period_s).unwrap_or(f64::NAN),
            angle_noise_rad: self.mru_angle_noise_deg.to_radians(),
            angle_noise_correlation_s: self.mru_angle_noise_correlation_s,
            lever_arm_m: self.mru_lever_arm_m,
        });
        let lc_exact = self.load_cell_noise_kn == 0.0
            && self.load_cell_filter_time_s == 0.0
            && self.load_cell_sample_rate_hz.is_none();
        let load_cell = (!lc_exact).then(|| LoadCellSpec {
            sample_rate_hz: rate(self.load_cell_sample_rate_hz),
            noise_n: self.load_cell_noise_kn * 1e3,
            filter_time_s: self.load_cell_filter_time_s,
        });
        let resolution = if rotational {
            if self.encoder_counts_per_rev > 0.0 { std::f64::consts::TAU / self.encoder_counts_per_rev } else { 0.0 }
        } else {
            self.encoder_resolution_mm * 1e-3
        };
        Sensors { mru, load_cell, encoder: Encoder { resolution } }
    }
}
