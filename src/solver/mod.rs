//! Time integration, independent of any physics.
//!
//! A model implements [`OdeSystem`]: a fixed-size state and its derivative function. The
//! integrator only sees numbers; the model may fill a `Probe` with the intermediate signals it
//! computed at the start of a step (flows, forces, commands), so outputs cost no extra
//! evaluation.

/// A first-order ODE `dy/dt = f(t, y)` with a fixed-size, stack-allocated state.
pub trait OdeSystem {
    /// The state vector, e.g. `[f64; 20]`.
    type State: Copy + AsRef<[f64]> + AsMut<[f64]>;
    /// Intermediate signals recorded at an evaluation point.
    type Probe: Default + Clone;
    /// Writes `dy = f(t, y)`; when `probe` is given, also records the signals at `(t, y)`.
    fn derivatives(
        &self,
        t: f64,
        y: &Self::State,
        dy: &mut Self::State,
        probe: Option<&mut Self::Probe>,
    );
}

/// Classic fixed-step fourth-order Runge–Kutta (Butcher 2016, eq. 235a).
#[derive(Debug, Clone, Copy)]
pub struct Rk4 {
    /// Step size in s.
    pub step_s: f64,
}

impl Rk4 {
    /// Advances `y` from `t` to `t + step_s`. The probe receives the signals at `(t, y)`.
    #[inline]
    pub fn step<S: OdeSystem>(&self, sys: &S, t: f64, y: &mut S::State, probe: &mut S::Probe) {
        let h = self.step_s;
        let mut k1 = *y;
        let mut k2 = *y;
        let mut k3 = *y;
        let mut k4 = *y;
        let mut tmp = *y;
        sys.derivatives(t, y, &mut k1, Some(probe));
        axpy(tmp.as_mut(), y.as_ref(), 0.5 * h, k1.as_ref());
        sys.derivatives(t + 0.5 * h, &tmp, &mut k2, None);
        axpy(tmp.as_mut(), y.as_ref(), 0.5 * h, k2.as_ref());
        sys.derivatives(t + 0.5 * h, &tmp, &mut k3, None);
        axpy(tmp.as_mut(), y.as_ref(), h, k3.as_ref());
        sys.derivatives(t + h, &tmp, &mut k4, None);
        let (k1, k2, k3, k4) = (k1.as_ref(), k2.as_ref(), k3.as_ref(), k4.as_ref());
        for (i, yi) in y.as_mut().iter_mut().enumerate() {
            *yi += h / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
        }
    }
}

/// `out = y + a * k`.
#[inline]
fn axpy(out: &mut [f64], y: &[f64], a: f64, k: &[f64]) {
    for ((o, yi), ki) in out.iter_mut().zip(y).zip(k) {
        *o = yi + a * ki;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Undamped oscillator x'' = -w^2 x.
    struct Oscillator {
        omega: f64,
    }
    impl OdeSystem for Oscillator {
        type State = [f64; 2];
        type Probe = ();
        fn derivatives(&self, _t: f64, y: &[f64; 2], dy: &mut [f64; 2], _p: Option<&mut ()>) {
            dy[0] = y[1];
            dy[1] = -self.omega * self.omega * y[0];
        }
    }

    fn error_after(step: f64) -> f64 {
        let sys = Oscillator { omega: 2.0 };
        let rk = Rk4 { step_s: step };
        let mut y = [1.0, 0.0];
        let n = (10.0 / step).round() as usize;
        for i in 0..n {
            rk.step(&sys, i as f64 * step, &mut y, &mut ());
        }
        (y[0] - (2.0f64 * 10.0).cos()).abs()
    }

    #[test]
    fn rk4_is_fourth_order_on_an_oscillator() {
        let e1 = error_after(0.02);
        let e2 = error_after(0.01);
        let order = (e1 / e2).log2();
        assert!((order - 4.0).abs() < 0.2, "observed order {order}");
        assert!(e2 < 1e-6);
    }
}
