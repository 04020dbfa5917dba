//! The kinds and choices a study file names (`kind = "translational"`, `tasks = [...]`, ...).

use serde::{Deserialize, Serialize};

/// Actuation of a design.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum DesignKind {
    /// Cylinder with sheaves (section 3.1).
    Translational,
    /// Motor on the drum (section 3.4).
    Rotational,
}

/// Source of vessel motion.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum SeaKind {
    Jonswap,
    PiersonMoskowitz,
    /// One sine of `amplitude_m` and `period_s` (for checks).
    Regular,
    /// Measured MRU record (`file`).
    MruFile,
    /// No motion.
    Calm,
}

/// Where the upper half of the cable mass sits (section 2.1: "half of this mass is placed at the
/// bottom of the cable, attached to the load. The other half is placed at the top of the cable in
/// the crane tip").
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum TopHalfMass {
    /// At the crane tip, moving with the vessel; the actuator carries only the tension of the
    /// lower half and the load (the report's model: F_l = 624 kN in table 6).
    CraneTip,
    /// Moving with the cable at the tip sheave (v_tip + i·q̇): the actuator also carries the
    /// upper half's weight and inertia. This overstates the inertia the hydraulic mode sees: at
    /// tens of rad/s only the top few hundred metres of cable move with the actuator (axial wave
    /// speed √(EA/μ) ≈ 3.6 km/s).
    MovesWithCable,
}

/// Heat exchange of the accumulator gas (4.10–4.22).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Thermal {
    /// Heat exchange with the time constant `thermal_time_constant_s` (4.22).
    TimeConstant,
    /// No heat exchange (τ → ∞, isentropic).
    Adiabatic,
    /// Gas held at ambient temperature (τ → 0).
    Isothermal,
}

impl Thermal {
    /// Heat-transfer conductance h·A (W/K) of `mass_kg` of gas with c_v `cv` at the state the
    /// time constant `tau_s` is given at: τ = m c_v/(hA) (4.22); 0 adiabatic, ∞ isothermal.
    pub fn conductance_w_per_k(&self, mass_kg: f64, cv: f64, tau_s: f64) -> f64 {
        match self {
            Thermal::Adiabatic => 0.0,
            Thermal::Isothermal => f64::INFINITY,
            Thermal::TimeConstant => mass_kg * cv / tau_s, // (4.22)
        }
    }
}

/// Rig actuator.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum RigKind {
    Cylinder,
    Motor,
}

/// Rig drive.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum RigMode {
    OpenLoop,
    Position,
    Speed,
}

/// Test-signal shape.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum SignalKind {
    Constant,
    Step,
    Sine,
    Chirp,
}

/// Time-integration method.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum IntegratorKind {
    /// Fixed-step classic Runge–Kutta at `step_s`.
    Rk4,
    /// Adaptive Dormand–Prince 5(4) at `relative_tolerance`, steps up to `max_step_s`.
    DormandPrince,
}

/// File format of each run's time series.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize, clap::ValueEnum)]
#[serde(rename_all = "kebab-case")]
pub enum TimeseriesFormat {
    /// `timeseries.csv`: text, for Excel and any reader.
    Csv,
    /// `timeseries.parquet`: Apache Parquet (columns of f64, Snappy), for pandas, polars and
    /// Arrow; the CSV's values to the bit, units in the file's metadata.
    Parquet,
}

impl TimeseriesFormat {
    /// The file name of a run's time series in this format.
    pub fn file_name(self) -> &'static str {
        match self {
            TimeseriesFormat::Csv => "timeseries.csv",
            TimeseriesFormat::Parquet => "timeseries.parquet",
        }
    }
}

/// A study task.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Task {
    Simulate,
    Inspect,
    /// Static and convex sizing of every design with a `[design.sizing]` table.
    Size,
    /// The design optimiser of `[optimise]`.
    Optimise,
    /// The frequency sweep of `[bode]` on every rig.
    Bode,
    /// The one-key sweeps of `[[sweep]]`.
    Sweep,
    /// Operability over the scatter table of `[operability]`.
    Operability,
    /// Each design's controller fitted by the optimiser (`[tune]`); later tasks run the tuned
    /// designs.
    Tune,
}

impl Task {
    /// The task's name in a study file.
    pub fn name(self) -> &'static str {
        match self {
            Task::Simulate => "simulate",
            Task::Inspect => "inspect",
            Task::Size => "size",
            Task::Optimise => "optimise",
            Task::Bode => "bode",
            Task::Sweep => "sweep",
            Task::Operability => "operability",
            Task::Tune => "tune",
        }
    }
}
