//! The winch's pay-out profile of a lowering or hoisting operation: the paid-out cable length
//! L(t) from a start length through holds to a target, each move a trapezoidal (or, when short,
//! triangular) speed profile under a speed and an acceleration limit. The profile is
//! prescribed kinematics, what the winch drive is told; the dynamics of cable and load follow
//! from it.

/// One piece of the profile: from `t0_s`, length `l0_m` and speed `v0_m_s`, a constant
/// acceleration `a_m_s2` until the next piece.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Piece {
    t0_s: f64,
    l0_m: f64,
    v0_m_s: f64,
    a_m_s2: f64,
}

/// The paid-out length, its speed and acceleration at one time.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct PayoutState {
    /// Paid-out (unstretched) cable length L, m.
    pub length_m: f64,
    /// dL/dt, m/s (positive paying out, lowering).
    pub speed_m_s: f64,
    /// d²L/dt², m/s².
    pub acceleration_m_s2: f64,
}

/// A lowering or hoisting profile.
#[derive(Debug, Clone, PartialEq)]
pub struct PayoutProfile {
    pieces: Vec<Piece>,
    /// Time the target is reached, s.
    pub end_s: f64,
    /// Final length, m.
    pub target_m: f64,
}

/// What a profile is built from.
#[derive(Debug, Clone, PartialEq)]
pub struct PayoutSpec {
    /// Paid-out length at the start, m.
    pub start_length_m: f64,
    /// Paid-out length at the end, m (above the start: lowering; below: hoisting).
    pub target_length_m: f64,
    /// Largest winch speed, m/s.
    pub max_speed_m_s: f64,
    /// Largest winch acceleration, m/s².
    pub max_acceleration_m_s2: f64,
    /// Time before the winch starts, s.
    pub start_s: f64,
    /// Stops on the way: (paid-out length, hold time), in the order they are passed, m and s.
    pub holds: Vec<(f64, f64)>,
}

/// Why a pay-out profile cannot be.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PayoutError {
    #[error("the largest speed {0} m/s must be > 0")]
    Speed(f64),
    #[error("the largest acceleration {0} m/s² must be > 0")]
    Acceleration(f64),
    #[error("the start time {0} s must be ≥ 0")]
    Start(f64),
    #[error("hold {k} at {at_m} m is not between the length before it ({before_m} m) and the target ({target_m} m)")]
    HoldOutside { k: usize, at_m: f64, before_m: f64, target_m: f64 },
    #[error("hold {k} lasts {hold_s} s: a hold time must be ≥ 0")]
    HoldTime { k: usize, hold_s: f64 },
}

impl PayoutProfile {
    /// The profile of `spec`; Err names what cannot be (limits not positive, a hold not between
    /// the start and the target or out of order, a negative hold time).
    pub fn new(spec: &PayoutSpec) -> Result<Self, PayoutError> {
        let (v, a) = (spec.max_speed_m_s, spec.max_acceleration_m_s2);
        if !(v.is_finite() && v > 0.0) {
            return Err(PayoutError::Speed(v));
        }
        if !(a.is_finite() && a > 0.0) {
            return Err(PayoutError::Acceleration(a));
        }
        if !(spec.start_s.is_finite() && spec.start_s >= 0.0) {
            return Err(PayoutError::Start(spec.start_s));
        }
        let dir = (spec.target_length_m - spec.start_length_m).signum();
        let mut stops = Vec::new();
        let mut last = spec.start_length_m;
        for (k, &(at, hold)) in spec.holds.iter().enumerate() {
            let between = (at - last) * dir > 0.0 && (spec.target_length_m - at) * dir >= 0.0;
            if !between {
                return Err(PayoutError::HoldOutside { k, at_m: at, before_m: last, target_m: spec.target_length_m });
            }
            if !(hold.is_finite() && hold >= 0.0) {
                return Err(PayoutError::HoldTime { k, hold_s: hold });
            }
            stops.push((at, hold));
            last = at;
        }
        stops.push((spec.target_length_m, 0.0));
        let mut pieces = vec![Piece { t0_s: 0.0, l0_m: spec.start_length_m, v0_m_s: 0.0, a_m_s2: 0.0 }];
        let (mut t, mut l) = (spec.start_s, spec.start_length_m);
        for (to, hold) in stops {
            let d = (to - l).abs();
            let s = (to - l).signum();
            if d > 0.0 {
                // trapezoid when the cruise speed is reached (d ≥ v²/a), else a triangle
                let (t_acc, v_top) = if d >= v * v / a { (v / a, v) } else { ((d / a).sqrt(), (a * d).sqrt()) };
                let t_cruise = (d - v_top * t_acc) / v_top;
                pieces.push(Piece { t0_s: t, l0_m: l, v0_m_s: 0.0, a_m_s2: s * a });
                let l1 = l + s * 0.5 * a * t_acc * t_acc;
                pieces.push(Piece { t0_s: t + t_acc, l0_m: l1, v0_m_s: s * v_top, a_m_s2: 0.0 });
                let l2 = l1 + s * v_top * t_cruise;
                pieces.push(Piece { t0_s: t + t_acc + t_cruise, l0_m: l2, v0_m_s: s * v_top, a_m_s2: -s * a });
                t += 2.0 * t_acc + t_cruise;
                l = to;
            }
            pieces.push(Piece { t0_s: t, l0_m: l, v0_m_s: 0.0, a_m_s2: 0.0 });
            t += hold;
        }
        // the holds' time is in `t`; the last hold (at the target) is 0
        Ok(PayoutProfile { pieces, end_s: t, target_m: spec.target_length_m })
    }

    /// The state at time `t_s` (before the start: the start length; after the end: the target).
    #[inline]
    pub fn at(&self, t_s: f64) -> PayoutState {
        // the last piece starting at or before t
        let k = self.pieces.partition_point(|p| p.t0_s <= t_s).max(1) - 1;
        let p = &self.pieces[k];
        let dt = (t_s - p.t0_s).max(0.0);
        PayoutState {
            length_m: p.l0_m + p.v0_m_s * dt + 0.5 * p.a_m_s2 * dt * dt,
            speed_m_s: p.v0_m_s + p.a_m_s2 * dt,
            acceleration_m_s2: p.a_m_s2,
        }
    }

    /// Times at which the acceleration jumps (the integrator should stop there), s.
    pub fn breakpoints_s(&self) -> impl Iterator<Item = f64> + '_ {
        self.pieces.iter().skip(1).map(|p| p.t0_s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lower(from: f64, to: f64, holds: Vec<(f64, f64)>) -> PayoutSpec {
        PayoutSpec {
            start_length_m: from,
            target_length_m: to,
            max_speed_m_s: 1.0,
            max_acceleration_m_s2: 0.2,
            start_s: 5.0,
            holds,
        }
    }

    #[test]
    fn a_long_move_is_a_trapezoid_and_a_short_one_a_triangle() {
        // 10 → 3000 m at 1 m/s, 0.2 m/s²: 5 s up, (2990 − 5)/1 s at speed, 5 s down
        let p = PayoutProfile::new(&lower(10.0, 3000.0, vec![])).unwrap();
        assert!((p.end_s - (5.0 + 5.0 + 2985.0 + 5.0)).abs() < 1e-9, "{}", p.end_s);
        assert_eq!(p.at(0.0).length_m, 10.0);
        assert_eq!(p.at(1e9).length_m, 3000.0);
        let mid = p.at(1000.0);
        assert!((mid.speed_m_s - 1.0).abs() < 1e-12 && mid.acceleration_m_s2 == 0.0);
        assert!((mid.length_m - (10.0 + 2.5 + 990.0)).abs() < 1e-9);
        // 1 m at 0.2 m/s²: a triangle of √5 s each way, top speed √0.2 m/s
        let q = PayoutProfile::new(&lower(100.0, 101.0, vec![])).unwrap();
        assert!((q.end_s - (5.0 + 2.0 * 5f64.sqrt())).abs() < 1e-12);
        assert!((q.at(5.0 + 5f64.sqrt()).speed_m_s - 0.2f64.sqrt()).abs() < 1e-12);
        assert!((q.at(q.end_s).length_m - 101.0).abs() < 1e-12);
    }

    #[test]
    fn length_and_speed_are_continuous_and_consistent_through_holds_and_hoisting() {
        for spec in [lower(10.0, 300.0, vec![(20.0, 30.0), (150.0, 0.0)]), lower(300.0, 10.0, vec![(100.0, 12.0)])] {
            let p = PayoutProfile::new(&spec).unwrap();
            let n = 200_000;
            let dt = (p.end_s + 10.0) / n as f64;
            let mut prev = p.at(0.0);
            for i in 1..=n {
                let s = p.at(i as f64 * dt);
                assert!((s.length_m - prev.length_m).abs() <= 1.0 * dt + 1e-12, "length jumps at {}", i as f64 * dt);
                assert!((s.speed_m_s - prev.speed_m_s).abs() <= 0.2 * dt + 1e-12, "speed jumps");
                // the trapezoidal rule on the speed reproduces the length (exact for linear v)
                let trapezoid = 0.5 * (s.speed_m_s + prev.speed_m_s) * dt;
                let kink = p.breakpoints_s().any(|b| b > (i - 1) as f64 * dt && b < i as f64 * dt);
                if !kink {
                    assert!((s.length_m - prev.length_m - trapezoid).abs() < 1e-9);
                }
                assert!(s.speed_m_s.abs() <= 1.0 + 1e-12);
                prev = s;
            }
            assert!((prev.length_m - spec.target_length_m).abs() < 1e-9);
        }
        // a hold: at 20 m for 30 s
        let p = PayoutProfile::new(&lower(10.0, 300.0, vec![(20.0, 30.0)])).unwrap();
        let arrive = 5.0 + 5.0 + (10.0 - 5.0) / 1.0 + 5.0;
        for t in [arrive + 0.1, arrive + 15.0, arrive + 29.9] {
            let s = p.at(t);
            assert!((s.length_m - 20.0).abs() < 1e-9 && s.speed_m_s == 0.0, "{t}: {s:?}");
        }
        assert!(p.at(arrive + 31.0).speed_m_s > 0.0);
    }

    #[test]
    fn impossible_profiles_are_refused() {
        let mut s = lower(10.0, 300.0, vec![]);
        s.max_speed_m_s = 0.0;
        assert_eq!(PayoutProfile::new(&s).unwrap_err(), PayoutError::Speed(0.0));
        let mut s = lower(10.0, 300.0, vec![]);
        s.max_acceleration_m_s2 = -1.0;
        assert_eq!(PayoutProfile::new(&s).unwrap_err(), PayoutError::Acceleration(-1.0));
        let e = PayoutProfile::new(&lower(10.0, 300.0, vec![(400.0, 5.0)])).unwrap_err();
        assert!(matches!(e, PayoutError::HoldOutside { k: 0, .. }), "{e}");
        assert!(e.to_string().contains("hold 0 at 400 m is not between"), "{e}");
        let e = PayoutProfile::new(&lower(10.0, 300.0, vec![(100.0, 5.0), (50.0, 5.0)])).unwrap_err();
        assert!(matches!(e, PayoutError::HoldOutside { k: 1, .. }), "{e}");
        let e = PayoutProfile::new(&lower(10.0, 300.0, vec![(100.0, -1.0)])).unwrap_err();
        assert_eq!(e, PayoutError::HoldTime { k: 0, hold_s: -1.0 });
        assert!(e.to_string().contains("≥ 0"));
    }
}
