//! `inspect`: static figures of every design × load case, before any simulation.

use crate::hydraulics::Actuator;
use crate::hydraulics::actuator::hydraulic_stiffness;
use crate::study::build::{self, AnySystem, OperatingPoint};
use crate::study::{Case, Design, Study};
use crate::system::HeaveSystem;
use crate::system::Plant;
use crate::system::heave::idx;
use serde_json::{Value, json};

/// Linearised hydraulic mode of an actuator at its operating point (3.19, 3.29).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HydraulicMode {
    /// Oil-column stiffness k_h = β(A₁²/V₁ + A₂²/V₂), N/m or N·m/rad.
    pub stiffness: f64,
    /// Moving inertia, kg or kg·m².
    pub inertia: f64,
    /// ω_h = √(k_h/m), rad/s. For a symmetric actuator this is (3.19) with V_t the volume of one
    /// chamber over two, V_t = A²/(A₁²/V₁ + A₂²/V₂).
    pub omega_rad_s: f64,
    /// ζ_h from 2ζ_hω_h = B/m + Σᵢ (kᵢ/k_h) β Gᵢ/Vᵢ, Gᵢ the chamber's flow–pressure
    /// conductance (valve K_c at centre, leakage).
    pub damping_ratio: f64,
}

/// The hydraulic mode of `sys` at its initial state (valve centred, cable and load excluded:
/// they form a much softer spring).
pub fn hydraulic_mode<A: Actuator>(sys: &HeaveSystem<A>) -> HydraulicMode {
    let y = sys.initial_state();
    let (q, p1, p2) = (y[idx::Q], y[idx::P1], y[idx::P2]);
    let a = &sys.actuator;
    mode(
        a,
        &sys.power.fluid,
        &sys.power.valve,
        sys.power.supply_pa,
        sys.power.tank_pa,
        q,
        p1,
        p2,
        sys.effective_inertia(),
        a.friction(1.0) - a.friction(0.0),
    )
}

/// Hydraulic mode of actuator `a` at (q, p1, p2) with inertia `inertia` and viscous damping `b`.
#[allow(clippy::too_many_arguments)]
pub fn mode<A: Actuator + ?Sized>(
    a: &A,
    fluid: &crate::hydraulics::Fluid,
    valve: &crate::hydraulics::Valve,
    ps: f64,
    pt: f64,
    q: f64,
    p1: f64,
    p2: f64,
    inertia: f64,
    b: f64,
) -> HydraulicMode {
    let kh = hydraulic_stiffness(a, fluid, q, p1, p2);
    let (v1, v2) = a.volumes_m3(q);
    let k1 = fluid.bulk_modulus_at(p1) * a.displacement_1().powi(2) / v1;
    let k2 = fluid.bulk_modulus_at(p2) * a.displacement_2().powi(2) / v2;
    let dp = 1.0;
    let kc1 = -(valve.flows(0.0, ps, pt, p1 + dp, p2).q_a - valve.flows(0.0, ps, pt, p1 - dp, p2).q_a) / (2.0 * dp);
    let kc2 = -(valve.flows(0.0, ps, pt, p1, p2 + dp).q_b - valve.flows(0.0, ps, pt, p1, p2 - dp).q_b) / (2.0 * dp);
    let g1 = kc1 + a.external_leakage() + 2.0 * a.internal_leakage();
    let g2 = kc2 + a.external_leakage() + 2.0 * a.internal_leakage();
    let omega = (kh / inertia).sqrt();
    let two_zeta_omega =
        b / inertia + k1 / kh * fluid.bulk_modulus_at(p1) * g1 / v1 + k2 / kh * fluid.bulk_modulus_at(p2) * g2 / v2;
    HydraulicMode { stiffness: kh, inertia, omega_rad_s: omega, damping_ratio: two_zeta_omega / (2.0 * omega) }
}

fn entry<A: Actuator>(d: &Design, c: &Case, op: &OperatingPoint, sys: &HeaveSystem<A>) -> Value {
    let m = hydraulic_mode(sys);
    let mass_tot = op.load_end_mass_kg;
    let wc = op.span.natural_frequency_rad_s(mass_tot);
    let wc_full = op.span.natural_frequency_rad_s(op.load.mass_kg + op.load.added_mass_kg + op.span.mass_kg);
    let vpo = sys.inverse.velocity_per_opening();
    let k_v = sys.controller.loop_gain_per_s(vpo, sys.ratio);
    let mut v = json!({
        "design": d.head.name,
        "case": c.spec.name,
        "kind": d.head.kind,
        "depth_m": c.spec.depth_m,
        "ratio_i": op.ratio,
        "cable_stiffness_n_per_m": op.span.stiffness_n_per_m,
        "cable_mass_kg": op.span.mass_kg,
        "cable_damping_n_s_per_m": op.span.damping_n_s_per_m,
        "load_end_mass_kg": mass_tot,
        "cable_natural_frequency_hz": wc / std::f64::consts::TAU,
        "cable_natural_frequency_full_cable_mass_hz": wc_full / std::f64::consts::TAU,
        "static_tension_kn": op.static_tension_n * 1e-3,
        "static_load_pressure_bar": op.static_load_pressure_pa * 1e-5,
        "hydraulic_stiffness": m.stiffness,
        "hydraulic_natural_frequency_rad_s": m.omega_rad_s,
        "hydraulic_damping_ratio": m.damping_ratio,
        "stability_limit_per_s": 2.0 * m.damping_ratio * m.omega_rad_s,
        "loop_gain_per_s": k_v,
        "valve_flow_coefficient_m3_s_sqrt_pa": sys.power.valve.flow_coefficient,
        "max_cable_speed_full_opening_m_s": sys.ratio / sys.inverse.opening_per_velocity_pos.max(sys.inverse.opening_per_velocity_neg),
    });
    let o = v.as_object_mut().unwrap();
    if let Some(p) = &sys.passive {
        o.insert("passive_force_kn".into(), json!(op.passive_force_n * 1e-3));
        o.insert("gas_pressure_mid_bar".into(), json!(p.initial_pressure_pa * 1e-5));
        o.insert("gas_mass_kg".into(), json!(p.unit.gas_mass_kg));
        o.insert("gas_volume_mid_l".into(), json!(p.initial_gas_volume_m3 * 1e3));
    }
    if let Some(dm) = op.motor_displacement_m3_per_rad {
        o.insert("motor_displacement_l_per_rad".into(), json!(dm * 1e3));
    }
    match d.head.kind {
        crate::study::schema::DesignKind::Translational => {
            o.insert("moving_mass_kg".into(), json!(m.inertia));
        }
        crate::study::schema::DesignKind::Rotational => {
            o.insert("moving_inertia_kg_m2".into(), json!(m.inertia));
            if let Some(s) = op.drum {
                o.insert("drum_layers".into(), json!(s.layers));
                o.insert("drum_effective_diameter_m".into(), json!(s.effective_diameter_m));
                o.insert("drum_wound_length_m".into(), json!(s.wound_length_m));
                o.insert("drum_inertia_kg_m2".into(), json!(s.inertia_kg_m2));
            }
        }
    }
    v
}

/// One JSON object per design × case.
pub fn inspect(study: &Study) -> Result<Value, String> {
    let tip = build::tip_table(study, 1.0);
    let mut out = Vec::new();
    for d in &study.designs {
        for c in &study.cases {
            let op = build::operating_point(d, c)?;
            let v = match build::system(d, c, tip.clone())? {
                AnySystem::Translational(s) => entry(d, c, &op, &s),
                AnySystem::Rotational(s) => entry(d, c, &op, &s),
            };
            out.push(v);
        }
    }
    Ok(Value::Array(out))
}
