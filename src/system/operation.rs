//! What a lowering or hoisting operation ([`Lowering`]) adds to a heave system: its state block,
//! its rates and signals at one instant, the phases it goes through, and the slack and snap
//! figures of each phase (DNV-RP-H103 §4.7.2).

use super::stats::MinMax;
use crate::crane::tip_table::TipVertical;
use crate::hydraulics::actuator::ActuatorState;
use crate::mechanics::SuspensionState;
use crate::operations::lowering::{Instant, LoadForces, Lowering, QuasiStatic};
use serde::{Deserialize, Serialize};

crate::state_block! {
    /// What an operation adds to the state: the cable the actuator has hauled in (the drum's
    /// ratio changes with its layer, so it is no longer i·(q − q₀)) and the energy that enters
    /// through the pay-out.
    pub struct OperationState {
        /// Cable hauled in by the actuator, ∫i q̇ dt.
        hauled_m ["m", 1e-6],
        /// Work of the winch on the cable, −∫F_c L̇ dt.
        winch_work_j ["J", f64::INFINITY],
        /// Work of buoyancy, slamming and the added-mass force on the load.
        water_work_j ["J", f64::INFINITY],
        /// Parametric energy of the changing masses, weights, stiffness and drum inertia.
        parametric_j ["J", f64::INFINITY],
    }
}

/// The actuator's kinematics at one instant: fixed, or following the drum's outer layer.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Geometry {
    /// Cable metres per actuator unit i (5.5).
    pub ratio: f64,
    /// Inertia on the actuator coordinate without the reflected top cable mass, kg or kg·m².
    pub inertia: f64,
    /// Its rate (the drum's wound cable), kg·m²/s.
    pub inertia_rate: f64,
}

/// An operation's signals at one evaluation point.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct OperationProbe {
    pub paid_out_m: f64,
    pub payout_speed_m_s: f64,
    /// Height of the load's top above the mean water level, m.
    pub load_top_z_m: f64,
    pub surface_m: f64,
    pub submerged_fraction: f64,
    pub slamming_n: f64,
    /// Tension of the load following the commanded pay-out in still water, N.
    pub quasi_static_tension_n: f64,
    /// Static submerged weight at the load end, N (the slack criterion's reference).
    pub static_weight_n: f64,
    /// The drum's outer layer (0 without a drum).
    pub drum_layer: usize,
    pub ratio: f64,
}

/// Where an operation is at one instant; each has its own slack and snap figures.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Phase {
    /// Nothing of the load in the water.
    InAir,
    /// Partly submerged against the local surface.
    SplashZone,
    /// Fully submerged, the winch paying out or in.
    SubmergedMoving,
    /// Fully submerged, the winch still (holds, before the start, at the target).
    SubmergedStill,
}

pub const PHASES: [Phase; 4] = [Phase::InAir, Phase::SplashZone, Phase::SubmergedMoving, Phase::SubmergedStill];

impl Phase {
    /// The phase's name as the outputs write it.
    pub fn name(self) -> &'static str {
        match self {
            Phase::InAir => "in-air",
            Phase::SplashZone => "splash-zone",
            Phase::SubmergedMoving => "submerged-moving",
            Phase::SubmergedStill => "submerged-still",
        }
    }

    /// The phase of a probe point.
    pub fn of(p: &OperationProbe) -> Phase {
        if p.submerged_fraction <= 0.0 {
            Phase::InAir
        } else if p.submerged_fraction < 1.0 {
            Phase::SplashZone
        } else if p.payout_speed_m_s != 0.0 {
            Phase::SubmergedMoving
        } else {
            Phase::SubmergedStill
        }
    }
}

/// Step statistics of one phase.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PhaseStats {
    duration_s: f64,
    tension_n: MinMax,
    /// Least and largest tension over the static submerged weight.
    fraction: MinMax,
    below_slack_s: f64,
    slamming_impulse_n_s: f64,
    peak_slamming_n: f64,
    first_s: f64,
}

impl Default for PhaseStats {
    fn default() -> Self {
        let empty = MinMax { min: f64::INFINITY, max: f64::NEG_INFINITY };
        PhaseStats {
            duration_s: 0.0,
            tension_n: empty,
            fraction: empty,
            below_slack_s: 0.0,
            slamming_impulse_n_s: 0.0,
            peak_slamming_n: 0.0,
            first_s: f64::NAN,
        }
    }
}

/// Step statistics of an operation.
#[derive(Debug, Clone, Default)]
pub struct OperationStats {
    phases: [PhaseStats; 4],
    layers: MinMax,
    paid_out: MinMax,
    started: bool,
}

/// Figures of one phase (DNV-RP-H103 §4.7.2: the cable goes slack when the least tension falls
/// below the slack limit × the static submerged weight; snap loads follow).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PhaseFigures {
    pub phase: Phase,
    pub duration_s: f64,
    /// When the run first entered the phase, s.
    pub entered_s: f64,
    pub tension_kn: MinMax,
    /// Least tension over the static submerged weight (the slack criterion's figure).
    pub min_tension_fraction: f64,
    /// Largest tension over the static submerged weight (the snap-load factor).
    pub max_tension_fraction: f64,
    /// The least tension fell below the slack limit × the static submerged weight.
    pub slack: bool,
    /// Time below the slack limit, s.
    pub below_slack_s: f64,
    /// ∫F_s dt of the slamming force, N·s.
    pub slamming_impulse_n_s: f64,
    pub peak_slamming_kn: f64,
}

/// Figures of an operation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct OperationFigures {
    /// Paid-out length range over the run, m.
    pub paid_out_m: MinMax,
    /// When the profile reaches its target, s.
    pub target_reached_s: f64,
    /// The drum's outer layers passed (rotational systems).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub drum_layers: Option<MinMax>,
    pub slack_limit: f64,
    /// The phases the run went through, in the order of [`PHASES`].
    pub phases: Vec<PhaseFigures>,
}

impl OperationStats {
    /// Adds a probe point to the operation's statistics.
    #[inline]
    pub fn observe(&mut self, op: &Lowering, t: f64, dt: f64, p: &OperationProbe, tension_n: f64) {
        let k = PHASES.iter().position(|ph| *ph == Phase::of(p)).unwrap_or(0);
        let ph = &mut self.phases[k];
        if ph.first_s.is_nan() {
            ph.first_s = t;
        }
        ph.duration_s += dt;
        ph.tension_n.min = ph.tension_n.min.min(tension_n);
        ph.tension_n.max = ph.tension_n.max.max(tension_n);
        let frac = tension_n / p.static_weight_n;
        ph.fraction.min = ph.fraction.min.min(frac);
        ph.fraction.max = ph.fraction.max.max(frac);
        if frac < op.slack_limit {
            ph.below_slack_s += dt;
        }
        ph.slamming_impulse_n_s += p.slamming_n * dt;
        ph.peak_slamming_n = ph.peak_slamming_n.max(p.slamming_n);
        let layer = p.drum_layer as f64;
        if !self.started {
            self.layers = MinMax { min: layer, max: layer };
            self.paid_out = MinMax { min: p.paid_out_m, max: p.paid_out_m };
            self.started = true;
        }
        self.layers = MinMax { min: self.layers.min.min(layer), max: self.layers.max.max(layer) };
        self.paid_out = MinMax { min: self.paid_out.min.min(p.paid_out_m), max: self.paid_out.max.max(p.paid_out_m) };
    }

    /// The operation's figures from its statistics.
    pub fn figures(&self, op: &Lowering, warnings: &mut Vec<String>) -> OperationFigures {
        let phases: Vec<PhaseFigures> = PHASES
            .iter()
            .zip(&self.phases)
            .filter(|(_, s)| s.duration_s > 0.0)
            .map(|(&phase, s)| PhaseFigures {
                phase,
                duration_s: s.duration_s,
                entered_s: s.first_s,
                tension_kn: MinMax { min: s.tension_n.min * 1e-3, max: s.tension_n.max * 1e-3 },
                min_tension_fraction: s.fraction.min,
                max_tension_fraction: s.fraction.max,
                slack: s.fraction.min < op.slack_limit,
                below_slack_s: s.below_slack_s,
                slamming_impulse_n_s: s.slamming_impulse_n_s,
                peak_slamming_kn: s.peak_slamming_n * 1e-3,
            })
            .collect();
        for ph in phases.iter().filter(|p| p.slack) {
            warnings.push(format!(
                "slack cable in the {} phase (DNV-RP-H103 §4.7.2): the least tension {:.1} kN is {:.2} of the static submerged weight, below the limit {} ({:.2} s below it)",
                ph.phase.name(),
                ph.tension_kn.min,
                ph.min_tension_fraction,
                op.slack_limit,
                ph.below_slack_s
            ));
        }
        OperationFigures {
            paid_out_m: self.paid_out,
            target_reached_s: op.profile.end_s,
            drum_layers: op.drum.map(|_| self.layers),
            slack_limit: op.slack_limit,
            phases,
        }
    }
}

/// The suspended load's and the operation's rates, and the probe, at the instant `c` with
/// the geometry `g`, the forces `f` and the quasi-static load `q`, with the load `l` and the
/// actuator `a` under the tip
/// `tip`.
#[inline]
#[allow(clippy::too_many_arguments)]
pub fn rates(
    op: &Lowering,
    c: &Instant,
    g: &Geometry,
    f: &LoadForces,
    q: &QuasiStatic,
    l: &SuspensionState,
    a: &ActuatorState,
    tip: &TipVertical,
) -> (SuspensionState, OperationState, OperationProbe) {
    let suspension = SuspensionState {
        z_m: l.v_m_s,
        v_m_s: f.acceleration_m_s2,
        // (F_c − k_c δ) δ̇: b_c δ̇², or −k_c δ δ̇ while the damping would push
        cable_damping_j: if f.stretch_m > 0.0 {
            (f.tension_n - c.stiffness_n_per_m * f.stretch_m) * f.stretch_rate_m_s
        } else {
            0.0
        },
        drag_j: f.drag_power_w,
        work_on_load_j: f.tension_n * l.v_m_s,
        // the tip carries the tension and the upper half's weight and inertia
        vessel_work_j: tip.v_m_s * (f.tension_n + c.top_weight_n + c.top_mass_kg * tip.a_m_s2),
    };
    let operation = OperationState {
        hauled_m: g.ratio * a.q_dot,
        winch_work_j: -f.tension_n * c.payout.speed_m_s,
        water_work_j: f.water_power_w,
        parametric_j: op.parametric_power_w(c, f, l.z_m, l.v_m_s, tip.z_m, tip.v_m_s)
            + 0.5 * g.inertia_rate * a.q_dot * a.q_dot,
    };
    let probe = OperationProbe {
        paid_out_m: c.payout.length_m,
        payout_speed_m_s: c.payout.speed_m_s,
        load_top_z_m: f.top_z_m,
        surface_m: f.surface_m,
        submerged_fraction: f.water.submerged_fraction,
        slamming_n: f.water.slamming_n,
        quasi_static_tension_n: q.tension_n,
        static_weight_n: q.static_weight_n,
        drum_layer: c.drum.map_or(0, |d| d.layer),
        ratio: g.ratio,
    };
    (suspension, operation, probe)
}

/// The output columns an operation adds.
pub fn columns(op: &Lowering, c: &mut Vec<&'static str>) {
    c.extend_from_slice(&[
        "paid_out_m",
        "payout_speed_m_s",
        "load_top_height_m",
        "surface_at_load_m",
        "submerged_fraction",
        "slamming_kn",
        "quasi_static_tension_kn",
        "static_submerged_weight_kn",
    ]);
    if op.drum.is_some() {
        c.extend_from_slice(&["drum_layer", "drum_ratio_m"]);
    }
}

/// The values of [`columns`] at the probe `o`.
pub fn row(op: &Lowering, o: &OperationProbe, out: &mut Vec<f64>) {
    out.extend_from_slice(&[
        o.paid_out_m,
        o.payout_speed_m_s,
        o.load_top_z_m,
        o.surface_m,
        o.submerged_fraction,
        o.slamming_n * 1e-3,
        o.quasi_static_tension_n * 1e-3,
        o.static_weight_n * 1e-3,
    ]);
    if op.drum.is_some() {
        out.extend_from_slice(&[o.drum_layer as f64, o.ratio]);
    }
}
