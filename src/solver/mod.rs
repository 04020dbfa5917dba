//! Time integration, independent of any physics.
//!
//! A model implements [`OdeSystem`]: a fixed-size state and its derivative function. The
//! integrator only sees numbers; the model may fill a `Probe` with the intermediate signals it
//! computed at the start of a step (flows, forces, commands), so outputs cost no extra
//! evaluation. [`block`] gives components named blocks of the state vector.

pub mod block;

/// A first-order ODE `dy/dt = f(t, y)` with a fixed-size, stack-allocated state.
pub trait OdeSystem {
    /// The state vector, e.g. `[f64; 20]`.
    type State: Copy + AsRef<[f64]> + AsMut<[f64]>;
    /// Intermediate signals recorded at an evaluation point.
    type Probe: Default + Clone;
    /// Writes `dy = f(t, y)`; when `probe` is given, also records the signals at `(t, y)`.
    fn derivatives(&self, t: f64, y: &Self::State, dy: &mut Self::State, probe: Option<&mut Self::Probe>);

    /// Absolute error tolerance of each state component for adaptive methods, in the
    /// component's unit; `f64::INFINITY` leaves a component (a pure quadrature) out of the error
    /// control. `None`: every component uses the method's default.
    fn absolute_tolerances(&self) -> Option<Self::State> {
        None
    }

    /// The components that change, as index ranges in order: a component left out keeps its
    /// value through every step (its rate is identically zero: a part the model does not have).
    /// The adaptive method does its arithmetic on these only, with the same bits. `None`: all.
    fn changing_states(&self) -> Option<Vec<std::ops::Range<usize>>> {
        None
    }

    /// False for a state the model cannot be in (a negative absolute pressure, say); an adaptive
    /// method then rejects the step and tries a shorter one.
    fn is_admissible(&self, _y: &Self::State) -> bool {
        true
    }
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

/// Dormand–Prince 5(4) with error control and first-same-as-last evaluation (Dormand & Prince
/// 1980; Hairer, Nørsett & Wanner, Solving ODEs I, §II.5 and §II.4 for the step-size control).
///
/// Written here rather than taken from a crate because the simulator must see every accepted
/// step (statistics, divergence checks) without storing the trajectory, and must land exactly on
/// output times; ode_solvers' Dopri5 reports steps only through its stored results.
#[derive(Debug, Clone)]
pub struct DormandPrince<S: OdeSystem> {
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerances per component.
    atol: S::State,
    /// Largest step, s.
    pub h_max: f64,
    /// Smallest step before the run is declared stiff beyond this method, s.
    pub h_min: f64,
    /// Step to try next, s.
    h: f64,
    /// The stage derivatives; `k[0]` is the derivative at the current point (FSAL), valid when
    /// `fsal` is true.
    k: [S::State; 7],
    fsal: bool,
    /// The components that change (`OdeSystem::changing_states`).
    changing: Vec<std::ops::Range<usize>>,
    /// The changing components under error control (finite absolute tolerance), ascending.
    controlled: Vec<usize>,
    probe_next: S::Probe,
    /// Accepted and rejected steps so far.
    pub accepted: u64,
    pub rejected: u64,
    /// Error norm of the last accepted step (≤ 1), and the factor [`growth`] gives it.
    pub last_error: f64,
    pub last_growth: f64,
}

/// Result of one adaptive step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Advance {
    /// The state moved by this step (s).
    Accepted(f64),
    /// The step could not meet the tolerance even at `h_min`.
    Failed(f64),
}

const C: [f64; 7] = [0.0, 0.2, 0.3, 0.8, 8.0 / 9.0, 1.0, 1.0];
const A: [[f64; 6]; 7] = [
    [0.0; 6],
    [0.2, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
    [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
    [19372.0 / 6561.0, -25360.0 / 2187.0, 64448.0 / 6561.0, -212.0 / 729.0, 0.0, 0.0],
    [9017.0 / 3168.0, -355.0 / 33.0, 46732.0 / 5247.0, 49.0 / 176.0, -5103.0 / 18656.0, 0.0],
    [35.0 / 384.0, 0.0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0, 11.0 / 84.0],
];
/// Fifth-order weights minus fourth-order weights.
const E: [f64; 7] =
    [71.0 / 57600.0, 0.0, -71.0 / 16695.0, 71.0 / 1920.0, -17253.0 / 339200.0, 22.0 / 525.0, -1.0 / 40.0];

impl<S: OdeSystem> DormandPrince<S> {
    /// A stepper for `sys` with relative tolerance `rtol`, default absolute tolerance
    /// `atol_default`, and step bounds.
    pub fn new(sys: &S, y: &S::State, rtol: f64, atol_default: f64, h_max: f64, h_min: f64) -> Self {
        let atol = sys.absolute_tolerances().unwrap_or_else(|| {
            let mut a = *y;
            a.as_mut().iter_mut().for_each(|v| *v = atol_default);
            a
        });
        let n = y.as_ref().len();
        #[allow(clippy::single_range_in_vec_init)] // one range: every component
        let changing = sys.changing_states().unwrap_or_else(|| vec![0..n]);
        let controlled = changing.iter().flat_map(|r| r.clone()).filter(|&i| atol.as_ref()[i].is_finite()).collect();
        DormandPrince {
            rtol,
            atol,
            h_max,
            h_min,
            h: (h_max * 1e-3).max(h_min),
            k: [*y; 7],
            fsal: false,
            changing,
            controlled,
            probe_next: S::Probe::default(),
            accepted: 0,
            rejected: 0,
            last_error: 0.0,
            last_growth: 1.0,
        }
    }

    /// Forgets the stored derivative (after the state was changed from outside).
    pub fn reset(&mut self) {
        self.fsal = false;
    }

    /// As [`Self::reset`] at a discontinuity of the inputs, trying `h_s` first: the step that
    /// passed after the previous such discontinuity. The step grown on the smooth stretch before
    /// would only be rejected against the transient the jump starts.
    pub fn restart_with_step(&mut self, h_s: f64) {
        self.fsal = false;
        self.h = h_s.clamp(self.h_min, self.h_max);
    }

    /// As [`Self::restart_with_step`], keeping the stored derivative and signals when `patch`
    /// can bring them up to date for what changed in the state (it returns false when it
    /// cannot; they are then evaluated again).
    pub fn restart_patched(&mut self, h_s: f64, patch: impl FnOnce(&mut S::State, &mut S::Probe) -> bool) {
        self.fsal = self.fsal && patch(&mut self.k[0], &mut self.probe_next);
        self.h = h_s.clamp(self.h_min, self.h_max);
    }

    /// The signals at the end of the last accepted step (the first stage of the next).
    pub fn probe_at_end(&self) -> &S::Probe {
        &self.probe_next
    }

    /// Advances `y` from `t` by one accepted step no longer than `limit` s. `probe` receives the
    /// signals at `(t, y)`, the start of the step.
    pub fn step(&mut self, sys: &S, t: f64, y: &mut S::State, limit: f64, probe: &mut S::Probe) -> Advance {
        if self.fsal {
            *probe = self.probe_next.clone();
        } else {
            sys.derivatives(t, y, &mut self.k[0], Some(probe));
            self.fsal = true;
        }
        let mut ytmp = *y;
        let mut last_failed = false;
        loop {
            let h = self.h.min(self.h_max).min(limit);
            #[allow(clippy::needless_range_loop)] // s names the stage in A, C and k alike
            for s in 1..7 {
                for r in &self.changing {
                    let (yt, y0) = (&mut ytmp.as_mut()[r.clone()], &y.as_ref()[r.clone()]);
                    match s {
                        1 => stage::<S::State, 1>(yt, y0, &self.k, h, r),
                        2 => stage::<S::State, 2>(yt, y0, &self.k, h, r),
                        3 => stage::<S::State, 3>(yt, y0, &self.k, h, r),
                        4 => stage::<S::State, 4>(yt, y0, &self.k, h, r),
                        5 => stage::<S::State, 5>(yt, y0, &self.k, h, r),
                        _ => stage::<S::State, 6>(yt, y0, &self.k, h, r),
                    }
                }
                // stage 6's state is the new point; its derivative is the next step's first (FSAL)
                let probe = if s == 6 { Some(&mut self.probe_next) } else { None };
                sys.derivatives(t + C[s] * h, &ytmp, &mut self.k[s], probe);
            }
            // error estimate (the 7th stage is the FSAL derivative at ytmp, the new point)
            let mut sum = 0.0;
            {
                let (y0, y1, at) = (y.as_ref(), ytmp.as_ref(), self.atol.as_ref());
                for &i in &self.controlled {
                    let mut e = 0.0;
                    for (j, kj) in self.k.iter().enumerate() {
                        e += E[j] * kj.as_ref()[i];
                    }
                    let sc = at[i] + self.rtol * y0[i].abs().max(y1[i].abs());
                    let r = h * e / sc;
                    sum += r * r;
                }
            }
            let n = self.controlled.len();
            let err = if n > 0 { (sum / n as f64).sqrt() } else { 0.0 };
            let err = if sys.is_admissible(&ytmp) { err } else { f64::INFINITY };
            if err <= 1.0 && err.is_finite() {
                let g = growth(err);
                let fac = if last_failed { g.min(1.0) } else { g };
                // keep the proposal from the full step, not from a step cut by `limit`
                self.h = (self.h.max(h) * fac).min(self.h_max);
                *y = ytmp;
                self.k[0] = self.k[6];
                self.accepted += 1;
                self.last_error = err;
                self.last_growth = g;
                return Advance::Accepted(h);
            }
            self.rejected += 1;
            last_failed = true;
            if h <= self.h_min {
                self.fsal = false;
                return Advance::Failed(h);
            }
            let fac = if err.is_finite() { (0.9 * err.powf(-0.2)).clamp(0.1, 0.9) } else { 0.25 };
            self.h = (h * fac).max(self.h_min);
        }
    }
}

/// Stage `S` of the changing states `r`: yt = y0 + h·Σⱼ A[S][j]·kⱼ, the sum taken in j for
/// each state (with `S` a constant the sum unrolls).
#[inline(always)]
fn stage<St: AsRef<[f64]>, const S: usize>(
    yt: &mut [f64],
    y0: &[f64],
    k: &[St; 7],
    h: f64,
    r: &std::ops::Range<usize>,
) {
    let ks: [&[f64]; S] = std::array::from_fn(|j| &k[j].as_ref()[r.clone()]);
    let n = yt.len();
    assert!(y0.len() == n && ks.iter().all(|kj| kj.len() == n));
    for i in 0..n {
        let mut acc = 0.0;
        for (j, kj) in ks.iter().enumerate() {
            acc += A[S][j] * kj[i];
        }
        yt[i] = y0[i] + h * acc;
    }
}

/// The factor by which a step that passed with error norm `err` may grow (Hairer, Nørsett &
/// Wanner II.4: 0.9·err^(−1/5), within 0.2 … 5).
#[inline]
pub fn growth(err: f64) -> f64 {
    if err == 0.0 { 5.0 } else { (0.9 * err.powf(-0.2)).clamp(0.2, 5.0) }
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
    fn dormand_prince_meets_its_tolerance_with_fewer_steps() {
        let sys = Oscillator { omega: 2.0 };
        for rtol in [1e-6, 1e-9] {
            let mut y = [1.0, 0.0];
            let mut dp = DormandPrince::new(&sys, &y, rtol, rtol, 0.5, 1e-12);
            let mut t = 0.0;
            while t < 10.0 - 1e-12 {
                match dp.step(&sys, t, &mut y, 10.0 - t, &mut ()) {
                    Advance::Accepted(h) => t += h,
                    Advance::Failed(_) => panic!("failed"),
                }
            }
            let err = (y[0] - 20f64.cos()).abs();
            assert!(err < 200.0 * rtol, "rtol {rtol}: error {err}");
            assert!(dp.accepted < if rtol > 1e-7 { 400 } else { 2500 }, "{} steps", dp.accepted);
            assert!((t - 10.0).abs() < 1e-12);
        }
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
