//! Study-file table of the as-built plant's tolerances (`[uncertainty]`).

use crate::params;
use crate::study::params::Check::*;
use serde::{Deserialize, Serialize};

/// How a tolerance is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Distribution {
    /// Uniform within ± the tolerance.
    Uniform,
    /// Normal with the tolerance as its standard deviation, cut at ±3σ.
    Normal,
}

/// A figure over the uncertainty samples.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Statistic {
    Mean,
    /// The value a tenth of the samples do worse than.
    P90,
    /// The worst sample.
    Worst,
}

params! {
    /// Tolerances of the as-built plant around the study's nominal values. Each of `samples`
    /// draws one value of every tolerance (seeded, the same draws for every design: common random
    /// numbers), builds that plant and runs it under the nominal design's controller, which keeps
    /// believing the nominal plant. Percentages are relative (a factor 1 + p/100·z on the
    /// nominal value); the MRU's bias and latency are absolute. z is uniform on [−1, 1], or
    /// normal cut at ±3 (`distribution`).
    pub struct UncertaintySpec / RawUncertainty ("uncertainty") {
        /// Number of as-built plants drawn.
        samples: u64 ["-"] = 8u64, check Range(1.0, 10000.0);
        /// Seed of the draws.
        seed: u64 ["-"] = 1u64;
        /// `uniform` (± the tolerance) or `normal` (the tolerance is σ, cut at 3σ).
        distribution: Distribution ["-"] = Distribution::Uniform;
        /// The figure `compare` ranks on and the robust optimiser uses: `mean`, `p90` or `worst`.
        statistic: Statistic ["-"] = Statistic::P90;
        /// Valve flow gain (its rating or its area gradient).
        valve_flow_gain_percent: f64 ["%"] = 0.0, check Range(0.0, 99.0);
        /// Spool natural frequency (the valve's bandwidth).
        spool_bandwidth_percent: f64 ["%"] = 0.0, check Range(0.0, 99.0);
        /// Every leakage coefficient of the valve and the actuator.
        leakage_percent: f64 ["%"] = 0.0, check Range(0.0, 99.0);
        /// Viscous and Coulomb friction of the actuator.
        friction_percent: f64 ["%"] = 0.0, check Range(0.0, 99.0);
        /// Oil bulk modulus (entrained air, hoses).
        bulk_modulus_percent: f64 ["%"] = 0.0, check Range(0.0, 99.0);
        /// Load dry mass.
        load_mass_percent: f64 ["%"] = 0.0, check Range(0.0, 99.0);
        /// Hydrodynamic added mass (when the case gives one).
        added_mass_percent: f64 ["%"] = 0.0, check Range(0.0, 99.0);
        /// Drag coefficient of the load.
        drag_coefficient_percent: f64 ["%"] = 0.0, check Range(0.0, 99.0);
        /// Cable axial stiffness EA.
        cable_stiffness_percent: f64 ["%"] = 0.0, check Range(0.0, 99.0);
        /// MRU accelerometer bias, ± around the sensors' value.
        mru_bias_ug: f64 ["µg"] = 0.0, check Range(0.0, 1e5);
        /// MRU latency, ± around the sensors' value (it must stay ≥ 0).
        mru_latency_s: f64 ["s"] = 0.0, check Range(0.0, 1.0);
    }
}

impl UncertaintySpec {
    /// The largest |z| a draw takes.
    pub fn z_max(&self) -> f64 {
        match self.distribution {
            Distribution::Uniform => 1.0,
            Distribution::Normal => 3.0,
        }
    }

    /// The relative tolerances with their keys, in draw order.
    pub fn relative(&self) -> [(&'static str, f64); 9] {
        [
            ("valve_flow_gain_percent", self.valve_flow_gain_percent),
            ("spool_bandwidth_percent", self.spool_bandwidth_percent),
            ("leakage_percent", self.leakage_percent),
            ("friction_percent", self.friction_percent),
            ("bulk_modulus_percent", self.bulk_modulus_percent),
            ("load_mass_percent", self.load_mass_percent),
            ("added_mass_percent", self.added_mass_percent),
            ("drag_coefficient_percent", self.drag_coefficient_percent),
            ("cable_stiffness_percent", self.cable_stiffness_percent),
        ]
    }
}
