//! The heave system's discrete-time part: the MRU, the load cell and the encoder sampled at
//! their rates, and the digital controller at its cycle, which holds its valve command in the
//! continuous state until the next cycle. The run loop stops the integrator exactly at each
//! sample instant ([`super::Plant::sample`]).

use super::HeaveSystem;
use super::heave::{HeaveProbe, HeaveState};
use crate::control::sampled::{Memory, Readings, Timing};
use crate::crane::tip_table::TipTable;
use crate::hydraulics::Actuator;
use crate::sensors::{LoadCell, Mru, Sensors};
use crate::solver::OdeSystem;
use nalgebra::Vector3;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// A digital controller with its sensors.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SampledLoop {
    pub timing: Timing,
    pub sensors: Sensors,
    /// Seed of the sensor noise (the same for every design of a study, so that designs meet the
    /// same noise).
    pub noise_seed: u64,
    /// The crane tip in the crane-base frame (the MRU's lever), m.
    pub tip_in_base_m: Vector3<f64>,
}

/// The discrete part's memory during a run.
#[derive(Debug, Clone)]
pub struct LoopState {
    mru: Option<Mru>,
    load_cell: Option<LoadCell>,
    memory: Memory,
    rng: ChaCha8Rng,
    /// Index of the next instant of the controller, the MRU and the load cell.
    next: [u64; 3],
}

impl SampledLoop {
    /// Periods of the controller, the MRU and the load cell, s (∞: absent).
    fn periods(&self) -> [f64; 3] {
        let s = &self.sensors;
        [
            self.timing.cycle_s,
            s.mru.map_or(f64::INFINITY, |m| m.sample_period_s()),
            s.load_cell.map_or(f64::INFINITY, |l| 1.0 / l.sample_rate_hz),
        ]
    }

    /// The memory at t = 0; the MRU settled on the sea of `tip` when it is spectral.
    pub fn start(&self, tip: &TipTable) -> LoopState {
        LoopState {
            mru: self.sensors.mru.map(|m| {
                let mut u = Mru::new(m, self.tip_in_base_m);
                if let Some(h) = tip.mru_harmonics() {
                    u.settle_on(h);
                }
                u
            }),
            load_cell: self.sensors.load_cell.map(LoadCell::new),
            memory: Memory::default(),
            rng: ChaCha8Rng::seed_from_u64(self.noise_seed),
            next: [0; 3],
        }
    }

    /// Instant of task `k` (controller, MRU, load cell) not yet taken, s (∞: absent).
    fn instant(&self, st: &LoopState, k: usize) -> f64 {
        let p = self.periods()[k];
        if p.is_finite() { st.next[k] as f64 * p } else { f64::INFINITY }
    }

    /// The next instant not yet taken, s.
    pub fn next_instant(&self, st: &LoopState) -> f64 {
        (0..3).map(|k| self.instant(st, k)).fold(f64::INFINITY, f64::min)
    }
}

impl<A: Actuator> HeaveSystem<A> {
    /// Takes the samples due at `t`: sensors first, then the controller cycle, which writes its
    /// command into the held block of `y`.
    pub(super) fn take_samples(&self, lp: &SampledLoop, t: f64, y: &mut [f64; super::heave::N], st: &mut LoopState) {
        let eps = 1e-9 * lp.timing.cycle_s;
        let due = |k: usize, st: &LoopState| lp.instant(st, k) <= t + eps;
        // the true signals at (t, y)
        let mut dy = *y;
        let mut probe = HeaveProbe::default();
        self.derivatives(t, y, &mut dy, Some(&mut probe));
        if due(1, st) {
            let truth = self.tip.mru_at(t);
            if let Some(m) = &mut st.mru {
                m.measure(t, &truth, &mut st.rng);
            }
            st.next[1] += 1;
        }
        if due(2, st) {
            if let Some(c) = &mut st.load_cell {
                c.measure(probe.tension_n, &mut st.rng);
            }
            st.next[2] += 1;
        }
        if !due(0, st) {
            return;
        }
        st.next[0] += 1;
        let s = HeaveState::read(y);
        let c = self.operation.as_ref().map(|op| op.instant(t));
        let g = self.geometry(c.as_ref());
        let i = g.ratio * self.ratio_belief;
        let tip = self.tip.at(t);
        // the MRU's newest reading to arrive; before the first, the unit's start-up value
        let (z, v, a) = match &mut st.mru {
            Some(m) => match m.reading(t) {
                Some(r) => (r.tip_heave_m, r.tip_rate_m_s, r.tip_accel_m_s2),
                None => (0.0, 0.0, 0.0),
            },
            None => (tip.z_m, tip.v_m_s, tip.a_m_s2),
        };
        let tension = st.load_cell.as_ref().and_then(|c| c.reading_n()).unwrap_or(probe.tension_n);
        let q = lp.sensors.encoder.read(s.actuator.q);
        // the cable hauled in as the controller counts it: the encoder's angle through the ratio
        // (during an operation the outer layer's, which it knows from the paid-out length)
        let (hauled, static_tension) = match (&self.operation, &c) {
            (Some(op), Some(c)) => {
                (s.operation.hauled_m * self.ratio_belief + i * (q - s.actuator.q), op.quasi_static(c).tension_n)
            }
            _ => (i * (q - self.q0), self.suspension.static_tension_n),
        };
        let readings = Readings {
            tip_error_m: z + hauled,
            tip_velocity_m_s: v,
            tip_acceleration_m_s2: a,
            dynamic_force_n: tension - static_tension,
            extra_force: if self.passive.is_some() { self.static_passive_force() - probe.passive_force_n } else { 0.0 },
        };
        let u =
            self.controller.cycle(&lp.timing, &mut st.memory, &readings, i, self.model_inertia_at(&g), &self.inverse);
        let mut held = s.held;
        held.valve_v = u;
        held.tip_error_estimate_m = readings.tip_error_m;
        let mut all = s;
        all.held = held;
        all.write(y);
    }
}
