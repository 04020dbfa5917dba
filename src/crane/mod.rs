//! Rigid knuckle-boom crane on a moving vessel (sections 1.1, 1.4).
//!
//! The Denavit–Hartenberg chain of table 1 gives the tip in the base frame, p₃⁰ (1.1–1.4,
//! 1.10). The motion reference unit sits at the base; the vessel's heave z, roll φ and pitch θ
//! move the base (1.28, ψ = x = y = 0), and the tip in the earth frame is p = p₀ + R p₃⁰ (1.29).
//! Its velocity is (1.30) with Ṙ evaluated exactly from the Euler-angle rates,
//! Ṙ = ∂R/∂φ φ̇ + ∂R/∂θ θ̇; (1.26)–(1.27), which takes the Euler rates as body rates, is the
//! small-angle form of the same expression. The acceleration follows by differentiating once
//! more, also analytically.

pub mod tip_table;

use crate::vessel::kinematics::{TipState, point_state};
use crate::vessel::motion::MruSample;
use nalgebra::{Matrix4, Vector3};

/// Crane geometry: the DH parameters of table 1 (lengths in m, angles in rad).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Crane {
    /// Pedestal height d₁ in m.
    pub d1_m: f64,
    /// Boom length a₂ in m.
    pub a2_m: f64,
    /// Jib length a₃ in m.
    pub a3_m: f64,
    /// Slew angle q₁ in rad (0: along the vessel's x axis).
    pub q1_rad: f64,
    /// Boom luffing angle q₂ in rad.
    pub q2_rad: f64,
    /// Jib angle q₃ relative to the boom in rad.
    pub q3_rad: f64,
}

/// DH link transform (1.1).
pub fn dh(a: f64, d: f64, alpha: f64, q: f64) -> Matrix4<f64> {
    let (sq, cq) = q.sin_cos();
    let (sa, ca) = alpha.sin_cos();
    Matrix4::new(
        cq,
        -sq * ca,
        sq * sa,
        a * cq, //
        sq,
        cq * ca,
        -cq * sa,
        a * sq, //
        0.0,
        sa,
        ca,
        d, //
        0.0,
        0.0,
        0.0,
        1.0,
    )
}

impl Crane {
    /// End-effector transform T₃⁰ = A₁⁰ A₂¹ A₃² (1.3) with table 1.
    pub fn forward(&self) -> Matrix4<f64> {
        dh(0.0, self.d1_m, std::f64::consts::FRAC_PI_2, self.q1_rad)
            * dh(self.a2_m, 0.0, 0.0, self.q2_rad)
            * dh(self.a3_m, 0.0, 0.0, self.q3_rad)
    }

    /// Tip position in the base frame, p₃⁰ (1.10).
    pub fn tip_in_base_m(&self) -> Vector3<f64> {
        self.forward().fixed_view::<3, 1>(0, 3).into_owned()
    }

    /// Geometric Jacobian (1.13) in the base frame, for a crane whose joints move.
    pub fn jacobian(&self) -> nalgebra::Matrix6x3<f64> {
        let a1 = dh(0.0, self.d1_m, std::f64::consts::FRAC_PI_2, self.q1_rad);
        let a2 = a1 * dh(self.a2_m, 0.0, 0.0, self.q2_rad);
        let p = self.tip_in_base_m();
        let frames = [Matrix4::identity(), a1, a2];
        let mut j = nalgebra::Matrix6x3::zeros();
        for (i, f) in frames.iter().enumerate() {
            let z: Vector3<f64> = f.fixed_view::<3, 1>(0, 2).into_owned();
            let pi: Vector3<f64> = f.fixed_view::<3, 1>(0, 3).into_owned();
            let jp = z.cross(&(p - pi)); // (1.9)
            j.fixed_view_mut::<3, 1>(0, i).copy_from(&jp);
            j.fixed_view_mut::<3, 1>(3, i).copy_from(&z);
        }
        j
    }

    /// Tip state in the earth frame for a rigid, static crane on a moving base (1.29–1.30).
    pub fn tip_state(&self, m: &MruSample) -> TipState {
        point_state(m, &self.tip_in_base_m())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::vessel::kinematics::base_rotation;
    use nalgebra::Matrix3;

    fn crane() -> Crane {
        Crane { d1_m: 3.0, a2_m: 15.0, a3_m: 12.0, q1_rad: 1.2, q2_rad: 0.8, q3_rad: -1.0 }
    }

    #[test]
    fn forward_kinematics_matches_eq_1_10() {
        let c = crane();
        let p = c.tip_in_base_m();
        let (c1, s1) = (c.q1_rad.cos(), c.q1_rad.sin());
        let (c2, s2) = (c.q2_rad.cos(), c.q2_rad.sin());
        let (c3, s3) = (c.q3_rad.cos(), c.q3_rad.sin());
        let reach = c.a3_m * (c2 * c3 - s2 * s3) + c.a2_m * c2;
        let expect = Vector3::new(c1 * reach, s1 * reach, c.a3_m * (s2 * c3 + c2 * s3) + c.a2_m * s2 + c.d1_m);
        assert!((p - expect).norm() < 1e-12);
    }

    #[test]
    fn jacobian_matches_a_perturbed_forward_chain() {
        let c = crane();
        let j = c.jacobian();
        let d = 1e-6;
        for i in 0..3 {
            let mut cp = c;
            match i {
                0 => cp.q1_rad += d,
                1 => cp.q2_rad += d,
                _ => cp.q3_rad += d,
            }
            let dp = (cp.tip_in_base_m() - c.tip_in_base_m()) / d;
            for k in 0..3 {
                assert!((dp[k] - j[(k, i)]).abs() < 1e-4, "J[{k},{i}]");
            }
        }
    }

    #[test]
    fn tip_velocity_and_acceleration_are_the_time_derivatives() {
        let c = crane();
        let motion = |t: f64| MruSample {
            heave_m: 1.5 * (0.7 * t).sin(),
            heave_rate_m_s: 1.05 * (0.7 * t).cos(),
            heave_accel_m_s2: -0.735 * (0.7 * t).sin(),
            roll_rad: 0.05 * (0.5 * t).cos(),
            roll_rate_rad_s: -0.025 * (0.5 * t).sin(),
            roll_accel_rad_s2: -0.0125 * (0.5 * t).cos(),
            pitch_rad: 0.03 * (0.9 * t).sin(),
            pitch_rate_rad_s: 0.027 * (0.9 * t).cos(),
            pitch_accel_rad_s2: -0.0243 * (0.9 * t).sin(),
        };
        let (t, d) = (3.7, 1e-5);
        let s = c.tip_state(&motion(t));
        let (a, b) = (c.tip_state(&motion(t + d)), c.tip_state(&motion(t - d)));
        let v_fd = (a.position_m - b.position_m) / (2.0 * d);
        let a_fd = (a.velocity_m_s - b.velocity_m_s) / (2.0 * d);
        assert!((v_fd - s.velocity_m_s).norm() < 1e-7);
        assert!((a_fd - s.acceleration_m_s2).norm() < 1e-7);
        // (1.30) with S from (1.27) agrees at small angles to first order
        let m = motion(t);
        let sk = Matrix3::new(
            0.0,
            0.0,
            m.pitch_rate_rad_s,
            0.0,
            0.0,
            -m.roll_rate_rad_s,
            -m.pitch_rate_rad_s,
            m.roll_rate_rad_s,
            0.0,
        );
        let v_report =
            Vector3::z() * m.heave_rate_m_s + sk * base_rotation(m.roll_rad, m.pitch_rad) * c.tip_in_base_m();
        assert!((v_report - s.velocity_m_s).norm() < 0.05 * s.velocity_m_s.norm());
    }
}
