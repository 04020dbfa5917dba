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
    pub fn finite(&self, t: f64, y: &[f64], names: &dyn Fn() -> Vec<String>) -> Result<(), String> {
        match y.iter().position(|v| !v.is_finite()) {
            None => Ok(()),
            Some(k) => {
                let name = names().get(k).cloned().unwrap_or_else(|| format!("state {k}"));
                Err(format!("{name} became non-finite at t = {t:.4} s (numerical divergence)"))
            }
        }
    }

    /// Err when a chamber pressure is negative or beyond the limit.
    pub fn pressures(&self, t: f64, pressures: [(&str, f64); 2]) -> Result<(), String> {
        for (name, p) in pressures {
            if p > self.max_pressure_pa {
                return Err(format!(
                    "runaway pressure: {name} = {:.1} bar at t = {t:.4} s exceeds {:.0} bar",
                    p * 1e-5,
                    self.max_pressure_pa * 1e-5
                ));
            }
            if p < 0.0 {
                return Err(format!("negative absolute pressure: {name} = {:.3} bar at t = {t:.4} s", p * 1e-5));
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
    /// it holds until the next instant (the valve command) into `y`.
    fn sample(&self, _t_s: f64, _y: &mut Self::State, _d: &mut Self::Discrete) {}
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
    fn check(&self, t: f64, y: &Self::State, limits: &StepCheck) -> Result<(), String>;
    /// Energy account between two states.
    fn energy(&self, t0: f64, y0: &Self::State, t1: f64, y1: &Self::State) -> EnergyAccount;
    /// The actuator coordinate (m or rad).
    fn actuator_position(&self, y: &Self::State) -> f64;
    /// Names of the states, `component.state`, in vector order.
    fn state_names(&self) -> Vec<String>;
}
