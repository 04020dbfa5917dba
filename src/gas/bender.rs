//! Bender equation of state (4.6–4.8): p = ρRT [1 + Σ Bᵢ Yᵢ(ω, τ)], ω = ρ/ρ_cr, τ = T_cr/T
//! (4.7), with the 19 terms Yᵢ = ω^nᵢ τ^mᵢ (e^{αω²} for i ≥ 14) of table 4.
//!
//! The caloric properties follow from the same form through the residual Helmholtz energy
//! α_r = ∫₀^ω (Z − 1)/ω dω = Σ Bᵢ τ^mᵢ Iᵢ(ω) (Iᵢ = ω^nᵢ/nᵢ, or the closed forms of
//! ∫ ω^{n−1} e^{αω²} dω): u = u⁰(T) + RT Σ mᵢ Bᵢ τ^mᵢ Iᵢ and c_v = c_v⁰(T) − R Σ mᵢ(mᵢ − 1) Bᵢ τ^mᵢ Iᵢ,
//! with the ideal part from the NIST Shomate equation ([`super::cp0_n2`]).

use super::model::{GasError, GasModel, R_N2, cp0_n2, u0_n2};

/// Exponents (n, m) of ω and τ in Yᵢ and whether Yᵢ carries e^{αω²} (table 4).
const TERMS: [(i32, i32, bool); 19] = [
    (1, 0, false),
    (1, 1, false),
    (1, 2, false),
    (1, 3, false),
    (1, 4, false),
    (2, 0, false),
    (2, 1, false),
    (2, 2, false),
    (3, 0, false),
    (3, 1, false),
    (4, 0, false),
    (4, 1, false),
    (5, 1, false),
    (2, 3, true),
    (2, 4, true),
    (2, 5, true),
    (4, 3, true),
    (4, 4, true),
    (4, 5, true),
];

/// Table 4 of the specification, exactly as printed.
pub const TABLE_4: [f64; 19] = [
    5.1564398e-1,
    -1.2350862e0,
    -3.3660701e-2,
    -4.3693391e-1,
    6.1598645e-2,
    5.2599330e-2,
    2.0756488e-1,
    2.0273530e-1,
    2.3974975e-1,
    -4.7905077e-1,
    -2.7239453e-2,
    1.2113829e-1,
    1.2924526e-2,
    -3.2495834e-1,
    5.3924336e-1,
    -2.0692385e-1,
    -1.5625825e-1,
    5.2222667e-1,
    -3.8027769e-2,
];

/// The same 19 terms refitted to CoolProp 8.0.0's nitrogen (Span et al. 2000) at
/// T = 240 … 420 K, p = 1 … 550 bar (shared reference data `bender_refit_span2000.csv`, copied
/// to `tests/data/`): pressure to 0.0023 % and (∂p/∂T)_v to 0.03 % on the reference grid.
pub const REFIT_SPAN2000: [f64; 19] = [
    4.2038480606e-01,
    -5.1593607495e-01,
    -2.0845228949e+00,
    1.9677947834e+00,
    -9.7669069314e-01,
    1.0269894038e-01,
    2.4315243978e-01,
    -1.8666897004e-01,
    4.1739021687e-02,
    -2.0392258316e-02,
    1.2068044877e-02,
    -2.4824306065e-02,
    3.0034427042e-02,
    -1.6445849598e+00,
    5.5530541971e+00,
    -4.3508345351e+00,
    1.8396226698e-01,
    -1.3890520577e+00,
    2.1099635233e+00,
];

/// A Bender equation of state for nitrogen.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bender {
    name: &'static str,
    /// Coefficients Bᵢ.
    pub b: [f64; 19],
    /// Critical temperature T_cr in K (table 3).
    pub t_cr: f64,
    /// Critical density ρ_cr in kg/m³ (table 3).
    pub rho_cr: f64,
    /// Exponent α = −n₂₀ (table 4).
    pub alpha: f64,
    /// Temperature range of validity, K.
    pub t_range: (f64, f64),
    /// Pressure range of validity, Pa.
    pub p_range: (f64, f64),
}

impl Bender {
    /// Table 4 as printed (T_cr = 126.2 K, ρ_cr = 311.6 kg/m³, α = −0.9641). The report claims
    /// validity to 1000 bar and 2000 K; against the reference it is 4–5 % high at 350 bar.
    pub fn report() -> Self {
        Bender {
            name: "bender-report",
            b: TABLE_4,
            t_cr: 126.2,
            rho_cr: 311.6,
            alpha: -0.9641,
            t_range: (126.2, 2000.0),
            p_range: (0.0, 1000e5),
        }
    }

    /// The refit to Span et al. (2000), valid where it was fitted: 240–420 K, up to 550 bar.
    pub fn refit() -> Self {
        Bender {
            name: "bender-refit",
            b: REFIT_SPAN2000,
            t_cr: 126.2,
            rho_cr: 311.6,
            alpha: -0.9641,
            t_range: (240.0, 420.0),
            p_range: (0.0, 550e5),
        }
    }

    /// Σ Bᵢ Yᵢ weighted per term by `w(n, m, exp)`, with ω = ρ/ρ_cr, τ = T_cr/T.
    #[inline]
    fn sum(&self, t: f64, rho: f64, w: impl Fn(i32, i32, bool, f64) -> f64) -> f64 {
        let om = rho / self.rho_cr;
        let tau = self.t_cr / t;
        let e = (self.alpha * om * om).exp();
        let mut s = 0.0;
        for (k, &(n, m, ex)) in TERMS.iter().enumerate() {
            let y = om.powi(n) * tau.powi(m) * if ex { e } else { 1.0 };
            s += self.b[k] * y * w(n, m, ex, om);
        }
        s
    }

    /// Σ Bᵢ τ^mᵢ Iᵢ(ω) · w(m): the residual Helmholtz sums.
    fn helmholtz_sum(&self, t: f64, rho: f64, w: impl Fn(i32) -> f64) -> f64 {
        let om = rho / self.rho_cr;
        let tau = self.t_cr / t;
        let a = self.alpha;
        let x = a * om * om;
        let e = x.exp();
        let mut s = 0.0;
        for (k, &(n, m, ex)) in TERMS.iter().enumerate() {
            let integral = if !ex {
                om.powi(n) / n as f64
            } else if n == 2 {
                (e - 1.0) / (2.0 * a) // ∫₀^ω ω e^{αω²} dω
            } else {
                (e * (x - 1.0) + 1.0) / (2.0 * a * a) // ∫₀^ω ω³ e^{αω²} dω
            };
            s += self.b[k] * tau.powi(m) * integral * w(m);
        }
        s
    }
}

impl GasModel for Bender {
    fn name(&self) -> &'static str {
        self.name
    }

    fn pressure_pa(&self, t: f64, rho: f64) -> f64 {
        rho * R_N2 * t * (1.0 + self.sum(t, rho, |_, _, _, _| 1.0)) // (4.8)
    }

    fn dpdt_v(&self, t: f64, rho: f64) -> f64 {
        // ∂(T τ^m)/∂T = (1 − m) τ^m (equivalent to 4.9)
        rho * R_N2 * (1.0 + self.sum(t, rho, |_, m, _, _| 1.0 - m as f64))
    }

    fn dpdrho_t(&self, t: f64, rho: f64) -> f64 {
        let a = self.alpha;
        R_N2 * t * (1.0 + self.sum(t, rho, |n, _, ex, om| n as f64 + 1.0 + if ex { 2.0 * a * om * om } else { 0.0 }))
    }

    fn cv(&self, t: f64, rho: f64) -> f64 {
        cp0_n2(t) - R_N2 - R_N2 * self.helmholtz_sum(t, rho, |m| (m * (m - 1)) as f64)
    }

    #[inline]
    fn state(&self, t: f64, rho: f64) -> (f64, f64, f64) {
        // the simulator's inner-loop call: p (4.8), (∂p/∂T)_v and c_v in one straight pass over
        // the 19 terms of table 4 (exponents written out; see `TERMS`)
        let b = &self.b;
        let w1 = rho / self.rho_cr;
        let t1 = self.t_cr / t;
        let (w2, t2) = (w1 * w1, t1 * t1);
        let (w3, t3) = (w2 * w1, t2 * t1);
        let (w4, t4) = (w3 * w1, t3 * t1);
        let (w5, t5) = (w4 * w1, t4 * t1);
        let x = self.alpha * w2;
        let e = x.exp();
        // polynomial terms 1–13 grouped by the exponent m of τ
        let m0 = b[0] * w1 + b[5] * w2 + b[8] * w3 + b[10] * w4;
        let m1 = (b[1] * w1 + b[6] * w2 + b[9] * w3 + b[11] * w4 + b[12] * w5) * t1;
        let m2 = (b[2] * w1 + b[7] * w2) * t2;
        let m3 = b[3] * w1 * t3;
        let m4 = b[4] * w1 * t4;
        // exponential terms 14–19: ω² and ω⁴ parts for m = 3, 4, 5
        let (e3, e4, e5) = (
            (b[13] * w2 + b[16] * w4) * t3 * e,
            (b[14] * w2 + b[17] * w4) * t4 * e,
            (b[15] * w2 + b[18] * w4) * t5 * e,
        );
        let sp = m0 + m1 + m2 + m3 + m4 + e3 + e4 + e5;
        // (1 − m) weights for (∂p/∂T)_v
        let sd = m0 - m2 - 2.0 * m3 - 3.0 * m4 - 2.0 * e3 - 3.0 * e4 - 4.0 * e5;
        // m(m − 1) Bᵢ τ^m Iᵢ(ω) for c_v; I = ωⁿ/n, or the integrals of ω e^{αω²} and ω³ e^{αω²}
        let i2 = (e - 1.0) / (2.0 * self.alpha);
        let i4 = (e * (x - 1.0) + 1.0) / (2.0 * self.alpha * self.alpha);
        let sc = 2.0 * (b[2] * w1 + b[7] * 0.5 * w2) * t2
            + 6.0 * b[3] * w1 * t3
            + 12.0 * b[4] * w1 * t4
            + (6.0 * b[13] * t3 + 12.0 * b[14] * t4 + 20.0 * b[15] * t5) * i2
            + (6.0 * b[16] * t3 + 12.0 * b[17] * t4 + 20.0 * b[18] * t5) * i4;
        (rho * R_N2 * t * (1.0 + sp), rho * R_N2 * (1.0 + sd), cp0_n2(t) - R_N2 - R_N2 * sc)
    }

    fn internal_energy(&self, t: f64, rho: f64) -> f64 {
        u0_n2(t) + R_N2 * t * self.helmholtz_sum(t, rho, |m| m as f64)
    }

    fn check_range(&self, t: f64, rho: f64) -> Result<(), GasError> {
        let p = self.pressure_pa(t, rho);
        let (tl, th) = self.t_range;
        let (pl, ph) = self.p_range;
        if !(t >= tl && t <= th) {
            return Err(GasError::TemperatureOutOfRange { model: self.name, t_k: t, low_k: tl, high_k: th });
        }
        if !(p >= pl && p <= ph && rho > 0.0) {
            return Err(GasError::PressureOutOfRange { model: self.name, p_pa: p, t_k: t, high_pa: ph });
        }
        Ok(())
    }
}
