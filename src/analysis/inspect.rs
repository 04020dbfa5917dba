//! `inspect`: the static and linear figures of every design × load case, before any
//! simulation.

use super::error::AnalysisError;
use super::hydraulic::hydraulic_mode;
use super::modes::{LoopModes, heave_modes};
use super::sampled_modes::sampled_heave_modes;
use crate::hydraulics::Actuator;
use crate::study::assemble::AnySystem;
use crate::study::build;
use crate::study::schema::DesignKind;
use crate::study::statics::OperatingPoint;
use crate::study::{Case, Design, Study};
use crate::study::{assemble, statics};
use crate::system::HeaveSystem;
use serde::Serialize;

/// The figures of one design on one load case (units in the names).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct InspectFigures {
    pub design: String,
    pub case: String,
    pub kind: DesignKind,
    pub depth_m: f64,
    /// Cable metres per actuator unit (5.5).
    pub ratio_i: f64,
    /// k_c = EA/L (2.1).
    pub cable_stiffness_n_per_m: f64,
    /// m_c (2.3).
    pub cable_mass_kg: f64,
    /// b_c (2.2).
    pub cable_damping_n_s_per_m: f64,
    /// M_tot (2.7).
    pub load_end_mass_kg: f64,
    /// (2.5) with M_tot.
    pub cable_natural_frequency_hz: f64,
    /// (2.5) with the load and the whole cable mass.
    pub cable_natural_frequency_full_cable_mass_hz: f64,
    pub static_tension_kn: f64,
    pub static_load_pressure_bar: f64,
    /// k_h = β(A₁²/V₁ + A₂²/V₂), N/m or N·m/rad.
    pub hydraulic_stiffness: f64,
    /// ω_h (3.19, 3.29).
    pub hydraulic_natural_frequency_rad_s: f64,
    /// ζ_h (3.19, 3.29).
    pub hydraulic_damping_ratio: f64,
    /// 2ζ_hω_h, the limit of (5.4).
    pub stability_limit_per_s: f64,
    /// K_v of the PD's proportional path (5.3).
    pub loop_gain_per_s: f64,
    pub valve_flow_coefficient_m3_s_sqrt_pa: f64,
    pub max_cable_speed_full_opening_m_s: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub passive_force_kn: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub gas_pressure_mid_bar: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub gas_mass_kg: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub gas_volume_mid_l: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub motor_displacement_l_per_rad: Option<f64>,
    /// Moving mass of a translational actuator, kg.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub moving_mass_kg: Option<f64>,
    /// Moving inertia of a rotational actuator with its drum, kg·m².
    #[serde(skip_serializing_if = "Option::is_none")]
    pub moving_inertia_kg_m2: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub drum_layers: Option<usize>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub drum_effective_diameter_m: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub drum_wound_length_m: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub drum_inertia_kg_m2: Option<f64>,
    /// The modes of the whole closed loop (controller, valve, actuator, cable, load,
    /// accumulator) linearised at the static operating point, least damped first; with a
    /// digital controller the sampled loop's (sampling, hold, filters, notch, delay).
    pub loop_modes: LoopModes,
    /// With a digital controller, the modes of its continuous law on exact signals (what the
    /// loop would be without the sampling, the hold and the filters).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub continuous_loop_modes: Option<LoopModes>,
}

impl InspectFigures {
    /// Damping ratio of the least-damped closed-loop mode (infinite without modes).
    pub fn loop_damping_ratio(&self) -> f64 {
        self.loop_modes.least_damping_ratio()
    }

    /// The (5.4) margin 2ζ_hω_h/K_v (infinite without feedback).
    pub fn stability_margin(&self) -> f64 {
        if self.loop_gain_per_s > 0.0 { self.stability_limit_per_s / self.loop_gain_per_s } else { f64::INFINITY }
    }
}

fn figures<A: Actuator + Clone>(
    d: &Design,
    c: &Case,
    op: &OperatingPoint,
    sys: &HeaveSystem<A>,
) -> Result<InspectFigures, AnalysisError> {
    let m = hydraulic_mode(sys);
    let sp = &op.suspension;
    let mass_tot = sp.load_end_mass_kg;
    let wc = sp.span.natural_frequency_rad_s(mass_tot);
    let wc_full = sp.span.natural_frequency_rad_s(sp.load.mass_kg + sp.load.added_mass_kg + sp.span.mass_kg);
    let vpo = sys.inverse.velocity_per_opening();
    let rot = d.head.kind == DesignKind::Rotational;
    let drum = if rot { op.drum } else { None };
    let at = |e: AnalysisError| AnalysisError::At {
        design: d.head.name.clone(),
        case: c.spec.name.clone(),
        source: Box::new(e),
    };
    let continuous = heave_modes(sys).map_err(at)?;
    let (loop_modes, continuous_loop_modes) = match sampled_heave_modes(sys).map_err(at)? {
        Some(m) => (m, Some(continuous)),
        None => (continuous, None),
    };
    Ok(InspectFigures {
        design: d.head.name.clone(),
        case: c.spec.name.clone(),
        kind: d.head.kind,
        depth_m: c.spec.depth_m,
        ratio_i: op.ratio,
        cable_stiffness_n_per_m: sp.span.stiffness_n_per_m,
        cable_mass_kg: sp.span.mass_kg,
        cable_damping_n_s_per_m: sp.span.damping_n_s_per_m,
        load_end_mass_kg: mass_tot,
        cable_natural_frequency_hz: wc / std::f64::consts::TAU,
        cable_natural_frequency_full_cable_mass_hz: wc_full / std::f64::consts::TAU,
        static_tension_kn: sp.static_tension_n * 1e-3,
        static_load_pressure_bar: op.static_load_pressure_pa * 1e-5,
        hydraulic_stiffness: m.stiffness,
        hydraulic_natural_frequency_rad_s: m.omega_rad_s,
        hydraulic_damping_ratio: m.damping_ratio,
        stability_limit_per_s: 2.0 * m.damping_ratio * m.omega_rad_s,
        loop_gain_per_s: sys.controller.loop_gain_per_s(vpo, sys.ratio),
        valve_flow_coefficient_m3_s_sqrt_pa: sys.power.valve.flow_coefficient,
        max_cable_speed_full_opening_m_s: sys.ratio
            / sys.inverse.opening_per_velocity_pos.max(sys.inverse.opening_per_velocity_neg),
        passive_force_kn: sys.passive.map(|_| op.passive_force_n * 1e-3),
        gas_pressure_mid_bar: sys.passive.map(|p| p.initial_pressure_pa * 1e-5),
        gas_mass_kg: sys.passive.map(|p| p.unit.gas_mass_kg),
        gas_volume_mid_l: sys.passive.map(|p| p.initial_gas_volume_m3 * 1e3),
        motor_displacement_l_per_rad: op.motor_displacement_m3_per_rad.map(|dm| dm * 1e3),
        moving_mass_kg: (!rot).then_some(m.inertia),
        moving_inertia_kg_m2: rot.then_some(m.inertia),
        drum_layers: drum.map(|s| s.layers),
        drum_effective_diameter_m: drum.map(|s| s.effective_diameter_m),
        drum_wound_length_m: drum.map(|s| s.wound_length_m),
        drum_inertia_kg_m2: drum.map(|s| s.inertia_kg_m2),
        loop_modes,
        continuous_loop_modes,
    })
}

/// The figures of every design × case.
pub fn inspect(study: &Study) -> Result<Vec<InspectFigures>, AnalysisError> {
    let tip = build::tip_table(study, 1.0);
    let mut out = Vec::new();
    for d in &study.designs {
        for c in &study.cases {
            let op = statics::operating_point(d, c)?;
            out.push(match assemble::system(study, d, c, tip.clone())? {
                AnySystem::Translational(s) => figures(d, c, &op, &s)?,
                AnySystem::Rotational(s) => figures(d, c, &op, &s)?,
            });
        }
    }
    Ok(out)
}

/// The figures as a table for people: one block per design × case.
pub fn text(figures: &[InspectFigures]) -> String {
    use std::fmt::Write as _;
    let mut s = String::new();
    for e in figures {
        let _ = writeln!(s, "== design `{}` on case `{}` ({} m) ==", e.design, e.case, e.depth_m);
        let row = |s: &mut String, what: &str, value: String| {
            let _ = writeln!(s, "  {what:<52} {value}");
        };
        row(&mut s, "ratio i (5.5)", format!("{:.4}", e.ratio_i));
        row(&mut s, "static tension", format!("{:.1} kN", e.static_tension_kn));
        row(&mut s, "static load pressure", format!("{:.1} bar", e.static_load_pressure_bar));
        row(&mut s, "cable stiffness k_c (2.1)", format!("{:.0} N/m", e.cable_stiffness_n_per_m));
        row(&mut s, "cable–load natural frequency (2.5)", format!("{:.4} Hz", e.cable_natural_frequency_hz));
        row(
            &mut s,
            "hydraulic mode ω_h, ζ_h (3.19, 3.29)",
            format!("{:.2} rad/s, {:.4}", e.hydraulic_natural_frequency_rad_s, e.hydraulic_damping_ratio),
        );
        row(
            &mut s,
            "(5.4): 2ζ_hω_h against the loop gain K_v",
            format!("{:.3} 1/s against {:.3} 1/s", e.stability_limit_per_s, e.loop_gain_per_s),
        );
        let loop_state = if e.loop_modes.stable { "linearly stable" } else { "LINEARLY UNSTABLE" };
        row(
            &mut s,
            if e.continuous_loop_modes.is_some() {
                "whole closed loop at rest (digital controller)"
            } else {
                "whole closed loop at rest"
            },
            format!("{loop_state}, {} neutral mode(s)", e.loop_modes.neutral_modes),
        );
        for m in e.loop_modes.modes.iter().take(3) {
            let states: Vec<String> =
                m.dominant_states.iter().map(|p| format!("{} {:.0} %", p.state, 100.0 * p.share)).collect();
            row(
                &mut s,
                &format!("  mode {:.3} Hz", m.frequency_hz),
                format!("damping ratio {:.4}: {}", m.damping_ratio, states.join(", ")),
            );
        }
        if let Some(c) = e.continuous_loop_modes.as_ref().and_then(|c| c.least_damped()) {
            row(
                &mut s,
                "  its continuous law's least-damped mode",
                format!("{:.3} Hz, damping ratio {:.4}", c.frequency_hz, c.damping_ratio),
            );
        }
        s.push('\n');
    }
    s
}
