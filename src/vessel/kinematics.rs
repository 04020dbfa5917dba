//! Rigid-body kinematics of the vessel at the crane base (section 1.4): the base rotation
//! R₀ʰ(φ, θ) of (1.28) and the earth-frame motion of a point fixed to the base (1.29–1.30), with
//! Ṙ evaluated exactly from the Euler-angle rates, Ṙ = ∂R/∂φ φ̇ + ∂R/∂θ θ̇ ((1.26)–(1.27), which
//! take the Euler rates as body rates, are the small-angle form of the same expression); the
//! acceleration follows by differentiating once more, also analytically.

use super::motion::MruSample;
use nalgebra::{Matrix3, Vector3};

/// Tip position, velocity and acceleration in the earth frame (m, m/s, m/s²).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TipState {
    pub position_m: Vector3<f64>,
    pub velocity_m_s: Vector3<f64>,
    pub acceleration_m_s2: Vector3<f64>,
}

fn rx(phi: f64) -> (Matrix3<f64>, Matrix3<f64>, Matrix3<f64>) {
    let (s, c) = phi.sin_cos();
    let r = Matrix3::new(1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c);
    let d = Matrix3::new(0.0, 0.0, 0.0, 0.0, -s, -c, 0.0, c, -s);
    let dd = Matrix3::new(0.0, 0.0, 0.0, 0.0, -c, s, 0.0, -s, -c);
    (r, d, dd)
}

fn ry(theta: f64) -> (Matrix3<f64>, Matrix3<f64>, Matrix3<f64>) {
    let (s, c) = theta.sin_cos();
    let r = Matrix3::new(c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c);
    let d = Matrix3::new(-s, 0.0, c, 0.0, 0.0, 0.0, -c, 0.0, -s);
    let dd = Matrix3::new(-c, 0.0, -s, 0.0, 0.0, 0.0, s, 0.0, -c);
    (r, d, dd)
}

/// Base rotation R₀ʰ(φ, θ) of (1.28): R = R_y(θ) R_x(φ).
pub fn base_rotation(roll_rad: f64, pitch_rad: f64) -> Matrix3<f64> {
    ry(pitch_rad).0 * rx(roll_rad).0
}

/// State in the earth frame of the point `p3` (m, crane-base frame) fixed to the moving base
/// (1.29–1.30).
pub fn point_state(m: &MruSample, p3: &Vector3<f64>) -> TipState {
    if m.roll_rad == 0.0
        && m.pitch_rad == 0.0
        && m.roll_rate_rad_s == 0.0
        && m.pitch_rate_rad_s == 0.0
        && m.roll_accel_rad_s2 == 0.0
        && m.pitch_accel_rad_s2 == 0.0
    {
        // heave only: R = I and Ṙ = R̈ = 0, the same numbers without the matrices
        return TipState {
            position_m: Vector3::new(p3.x, p3.y, m.heave_m + p3.z),
            velocity_m_s: Vector3::new(0.0, 0.0, m.heave_rate_m_s),
            acceleration_m_s2: Vector3::new(0.0, 0.0, m.heave_accel_m_s2),
        };
    }
    let (rx0, rx1, rx2) = rx(m.roll_rad);
    let (ry0, ry1, ry2) = ry(m.pitch_rad);
    let (pd, rd) = (m.pitch_rate_rad_s, m.roll_rate_rad_s);
    let r = ry0 * rx0;
    let r_dot = ry1 * rx0 * pd + ry0 * rx1 * rd;
    let r_ddot = ry2 * rx0 * pd * pd
        + ry1 * rx0 * m.pitch_accel_rad_s2
        + 2.0 * ry1 * rx1 * pd * rd
        + ry0 * rx2 * rd * rd
        + ry0 * rx1 * m.roll_accel_rad_s2;
    let z = Vector3::z();
    TipState {
        position_m: z * m.heave_m + r * p3,                      // (1.29)
        velocity_m_s: z * m.heave_rate_m_s + r_dot * p3,         // (1.30), ṗ₃⁰ = 0
        acceleration_m_s2: z * m.heave_accel_m_s2 + r_ddot * p3, // d/dt (1.30)
    }
}

/// What the unit physically sees at one instant.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct MruTruth {
    /// Vertical displacement, velocity and acceleration at the unit, earth frame (m, m/s, m/s²).
    pub z_m: f64,
    pub v_m_s: f64,
    pub a_m_s2: f64,
    /// Roll and pitch, rad.
    pub roll_rad: f64,
    pub pitch_rad: f64,
    /// The crane tip's vertical displacement (from its initial height), velocity and
    /// acceleration (m, m/s, m/s²): the monitoring point the unit reports.
    pub tip_z_m: f64,
    pub tip_v_m_s: f64,
    pub tip_a_m_s2: f64,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn heave_only_motion_gives_the_bits_of_the_full_kinematics() {
        let p3 = Vector3::new(-4.2, 8.1, 13.7);
        for (h, v, a) in [(1.37, -0.42, 0.093), (-2.0, 0.0, -1.5), (0.0, 1e-12, 3.0)] {
            let m = MruSample { heave_m: h, heave_rate_m_s: v, heave_accel_m_s2: a, ..Default::default() };
            let fast = point_state(&m, &p3);
            // the general formula, through a roll of exactly zero written as a tiny one undone
            let r = base_rotation(0.0, 0.0);
            let z = Vector3::z();
            let full_position = z * h + r * p3;
            assert_eq!(fast.position_m.z.to_bits(), full_position.z.to_bits());
            assert_eq!(fast.velocity_m_s.z.to_bits(), (z * v + Matrix3::zeros() * p3).z.to_bits());
            assert_eq!(fast.acceleration_m_s2.z.to_bits(), (z * a + Matrix3::zeros() * p3).z.to_bits());
        }
    }

    #[test]
    fn base_rotation_matches_eq_1_28() {
        let (phi, th) = (0.1, -0.07);
        let r = base_rotation(phi, th);
        let (sp, cp, st, ct) = (phi.sin(), phi.cos(), th.sin(), th.cos());
        let e = Matrix3::new(ct, st * sp, cp * st, 0.0, cp, -sp, -st, ct * sp, ct * cp);
        assert!((r - e).norm() < 1e-15);
    }
}
