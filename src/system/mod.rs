//! Systems assembled from components, and the loop that runs them.

pub mod heave;
mod heave_figures;
mod heave_plant;
pub mod operation;
pub mod rig;
pub mod rows;
pub mod run;
pub mod sampled;
pub mod stats;
pub mod summary;

pub use heave::HeaveSystem;
pub use rows::Rows;
pub use run::{Integrator, RunResult, RunSettings, run, run_from, run_observed};
pub use summary::{HeaveFigures, PlantFigures, RigFigures, RunSummary, SystemKind};

use crate::energy::EnergyAccount;
use crate::solver::OdeSystem;

/// Why a run stopped before its end: the state diverged, left what is physical, or the
/// integrator could not go on.
#[derive(Debug, Clone, PartialEq, thiserror::Error, serde::Serialize)]
pub enum Divergence {
    #[error("{state} became non-finite at t = {t_s:.4} s (numerical divergence)")]
    NonFinite { state: String, t_s: f64 },
    #[error("runaway pressure: {name} = {:.1} bar at t = {t_s:.4} s exceeds {:.0} bar", p_pa * 1e-5, limit_pa * 1e-5)]
    RunawayPressure { name: &'static str, p_pa: f64, t_s: f64, limit_pa: f64 },
    #[error("negative absolute pressure: {name} = {:.3} bar at t = {t_s:.4} s", p_pa * 1e-5)]
    NegativePressure { name: &'static str, p_pa: f64, t_s: f64 },
    #[error("load excursion {z_m:.2} m at t = {t_s:.4} s exceeds {limit_m} m (growing oscillation)")]
    LoadExcursion { z_m: f64, t_s: f64, limit_m: f64 },
    #[error("cable speed {v_m_s:.1} m/s at t = {t_s:.4} s exceeds {limit_m_s} m/s (runaway actuator)")]
    CableSpeed { v_m_s: f64, t_s: f64, limit_m_s: f64 },
    #[error(
        "step size fell to {h_s:.1e} s at t = {t_s:.4} s without meeting the tolerance (stiff or discontinuous dynamics; use rk4 with a small step)"
    )]
    StepCollapse { h_s: f64, t_s: f64 },
    #[error("the adaptive integrator took {steps} steps to reach t = {t_s:.4} s (mean step {:.1e} s against the largest {h_max_s:.1e} s): the dynamics are far faster than the design should have (check valve, volume and mass values), or use rk4 with a small step", t_s / *steps as f64)]
    StepLimit { steps: u64, t_s: f64, h_max_s: f64 },
    /// A stop was asked for ([`crate::interrupt`]): the run is unfinished, not unstable.
    #[error("interrupted (Ctrl-C) at t = {t_s:.4} s")]
    Interrupted { t_s: f64 },
}

/// [`Divergence`] as read back (from a shard's part): its names interned as the plants'.
#[derive(serde::Deserialize)]
enum DivergenceRead {
    NonFinite { state: String, t_s: f64 },
    RunawayPressure { name: String, p_pa: f64, t_s: f64, limit_pa: f64 },
    NegativePressure { name: String, p_pa: f64, t_s: f64 },
    LoadExcursion { z_m: f64, t_s: f64, limit_m: f64 },
    CableSpeed { v_m_s: f64, t_s: f64, limit_m_s: f64 },
    StepCollapse { h_s: f64, t_s: f64 },
    StepLimit { steps: u64, t_s: f64, h_max_s: f64 },
    Interrupted { t_s: f64 },
}

impl<'de> serde::Deserialize<'de> for Divergence {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        DivergenceRead::deserialize(d).map(Divergence::from)
    }
}

impl From<DivergenceRead> for Divergence {
    fn from(d: DivergenceRead) -> Self {
        use crate::numerics::intern::intern;
        match d {
            DivergenceRead::NonFinite { state, t_s } => Divergence::NonFinite { state, t_s },
            DivergenceRead::RunawayPressure { name, p_pa, t_s, limit_pa } => {
                Divergence::RunawayPressure { name: intern(&name), p_pa, t_s, limit_pa }
            }
            DivergenceRead::NegativePressure { name, p_pa, t_s } => {
                Divergence::NegativePressure { name: intern(&name), p_pa, t_s }
            }
            DivergenceRead::LoadExcursion { z_m, t_s, limit_m } => Divergence::LoadExcursion { z_m, t_s, limit_m },
            DivergenceRead::CableSpeed { v_m_s, t_s, limit_m_s } => Divergence::CableSpeed { v_m_s, t_s, limit_m_s },
            DivergenceRead::StepCollapse { h_s, t_s } => Divergence::StepCollapse { h_s, t_s },
            DivergenceRead::StepLimit { steps, t_s, h_max_s } => Divergence::StepLimit { steps, t_s, h_max_s },
            DivergenceRead::Interrupted { t_s } => Divergence::Interrupted { t_s },
        }
    }
}

/// Limits beyond which a run is declared unstable.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepCheck {
    /// Chamber pressure limit (absolute), Pa.
    pub max_pressure_pa: f64,
    /// Largest load excursion from its target, m.
    pub max_load_error_m: f64,
    /// Largest cable speed at the actuator, m/s.
    pub max_cable_speed_m_s: f64,
}

impl StepCheck {
    /// Err naming the first non-finite state (`names` gives the state names).
    pub fn finite(&self, t: f64, y: &[f64], names: &dyn Fn() -> Vec<String>) -> Result<(), Divergence> {
        // a NaN or an infinity anywhere makes the sum non-finite: one vector pass in the usual
        // case, the search only when the sum is not finite (or overflowed)
        if y.iter().sum::<f64>().is_finite() {
            return Ok(());
        }
        match y.iter().position(|v| !v.is_finite()) {
            None => Ok(()),
            Some(k) => {
                let state = names().get(k).cloned().unwrap_or_else(|| format!("state {k}"));
                Err(Divergence::NonFinite { state, t_s: t })
            }
        }
    }

    /// Err when a chamber pressure is negative or beyond the limit.
    pub fn pressures(&self, t: f64, pressures: [(&'static str, f64); 2]) -> Result<(), Divergence> {
        for (name, p) in pressures {
            if p > self.max_pressure_pa {
                return Err(Divergence::RunawayPressure { name, p_pa: p, t_s: t, limit_pa: self.max_pressure_pa });
            }
            if p < 0.0 {
                return Err(Divergence::NegativePressure { name, p_pa: p, t_s: t });
            }
        }
        Ok(())
    }
}

/// A simulated plant: a model with an initial state, outputs, divergence checks and an energy
/// account.
pub trait Plant: OdeSystem + Sync {
    /// Statistics gathered over every step.
    type Stats: Default;
    /// The discrete-time part (sampled sensors and a digital controller) and its memory,
    /// advanced only at sample instants; `()` for a continuous plant.
    type Discrete;
    /// The discrete part at t = 0.
    fn discrete_start(&self) -> Self::Discrete;
    /// The next sample instant not yet taken, s (`None`: nothing is sampled).
    fn next_sample_s(&self, _d: &Self::Discrete) -> Option<f64> {
        None
    }
    /// Takes the samples due at `t_s`: reads the continuous state, updates `d` and writes what
    /// it holds until the next instant (the valve command) into `y`. `at` holds the signals at
    /// (`t_s`, `y`) when the caller has them (the integrator's last stage), saving an evaluation.
    fn sample(&self, _t_s: f64, _y: &mut Self::State, _d: &mut Self::Discrete, _at: Option<&Self::Probe>) {}
    /// After [`Self::sample`] wrote into `y`: brings the rates `dy` and signals `p` evaluated at
    /// (t, y) before it up to date, and returns true; false when it cannot (they are then
    /// evaluated again).
    fn after_sample(&self, _y: &Self::State, _dy: &mut Self::State, _p: &mut Self::Probe) -> bool {
        false
    }
    /// Adds the step starting at (t, y), of length `dt`, with signals `p`.
    fn observe(&self, stats: &mut Self::Stats, t: f64, dt: f64, y: &Self::State, p: &Self::Probe);
    /// The plant's part of `summary.json`.
    fn summarize(&self, stats: &Self::Stats) -> PlantFigures;
    /// The state at t = 0.
    fn initial_state(&self) -> Self::State;
    /// Output column names (units in the names).
    fn columns(&self) -> Vec<&'static str>;
    /// Appends one output row at (t, y) with the signals `p` evaluated there.
    fn row(&self, t: f64, y: &Self::State, p: &Self::Probe, out: &mut Vec<f64>);
    /// Err with the reason when the state is diverging or unphysical.
    fn check(&self, t: f64, y: &Self::State, limits: &StepCheck) -> Result<(), Divergence>;
    /// Energy account between two states.
    fn energy(&self, t0: f64, y0: &Self::State, t1: f64, y1: &Self::State) -> EnergyAccount;
    /// The actuator coordinate (m or rad).
    fn actuator_position(&self, y: &Self::State) -> f64;
    /// Names of the states, `component.state`, in vector order.
    fn state_names(&self) -> Vec<String>;
}
