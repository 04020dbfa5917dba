//! The hydraulic mode of a valve-controlled actuator, linearised at its operating point
//! (3.19, 3.29): the oil columns' stiffness against the moving inertia, damped by the valve's
//! flow–pressure conductance and the leakage.

use super::Actuator;
use super::actuator::hydraulic_stiffness;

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

/// Hydraulic mode of actuator `a` at (q, p1, p2) with inertia `inertia` and viscous damping `b`.
#[allow(clippy::too_many_arguments)]
pub fn mode<A: Actuator + ?Sized>(
    a: &A,
    fluid: &super::Fluid,
    valve: &super::Valve,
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
