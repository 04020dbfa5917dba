//! Nitrogen in the accumulator (chapter 4): equations of state behind one interface, and the
//! gas temperature model (4.10–4.22).
//!
//! Models: [`Ideal`] (4.2–4.4, κ = 1.4), [`Bender::report`] (4.6–4.8 with table 4 exactly as
//! printed, so the report can be reproduced) and [`Bender::refit`] (the same form with
//! coefficients fitted to the reference equation of state of Span et al. 2000; the default).
//! Against the reference, the printed table 4 reads +4.99 % high at 350 bar and 250 K (+4.07 %
//! at 273 K, +3.45 % at 293 K, +6.6 % at 500 bar and 250 K; `tests/gas_models.rs`); the refit
//! is within 0.0023 % in pressure and 0.031 % in (∂p/∂T)_v, and c_v within 0.53 %.

pub mod bender;
pub mod ideal;
pub mod thermal;

pub use bender::Bender;
pub use ideal::Ideal;

/// Universal gas constant R_u in J/(mol·K), as in table 3.
pub const R_UNIVERSAL: f64 = 8.314;
/// Molar mass of nitrogen M in kg/mol (table 3).
pub const MOLAR_MASS_N2: f64 = 0.028013;
/// Specific gas constant of nitrogen R = R_u/M in J/(kg·K) (4.3).
pub const R_N2: f64 = R_UNIVERSAL / MOLAR_MASS_N2;

/// A thermodynamic model of a pure gas, in temperature T (K) and density ρ (kg/m³).
pub trait GasModel: Send + Sync {
    /// Name used in study files and `heavecomp gas --model`.
    fn name(&self) -> &'static str;
    /// Pressure p in Pa.
    fn pressure_pa(&self, t_k: f64, rho: f64) -> f64;
    /// (∂p/∂T) at constant specific volume, Pa/K.
    fn dpdt_v(&self, t_k: f64, rho: f64) -> f64;
    /// (∂p/∂ρ) at constant temperature, Pa·m³/kg.
    fn dpdrho_t(&self, t_k: f64, rho: f64) -> f64;
    /// Isochoric heat capacity c_v in J/(kg·K).
    fn cv(&self, t_k: f64, rho: f64) -> f64;
    /// Specific internal energy u in J/kg, on the model's own reference (use differences only).
    fn internal_energy(&self, t_k: f64, rho: f64) -> f64;
    /// Err when (T, ρ) is outside the range the model is valid for.
    fn check_range(&self, t_k: f64, rho: f64) -> Result<(), String>;

    /// (p, (∂p/∂T)_v, c_v) together; models override this to share the work.
    #[inline]
    fn state(&self, t_k: f64, rho: f64) -> (f64, f64, f64) {
        (self.pressure_pa(t_k, rho), self.dpdt_v(t_k, rho), self.cv(t_k, rho))
    }

    /// Density in kg/m³ at temperature `t_k` and pressure `p_pa` (Newton on p(T, ρ) from the
    /// ideal-gas guess, with bisection safeguards).
    fn density(&self, t_k: f64, p_pa: f64) -> Result<f64, String> {
        if !(t_k > 0.0 && p_pa > 0.0 && t_k.is_finite() && p_pa.is_finite()) {
            return Err(format!("temperature {t_k} K and pressure {p_pa} Pa must be positive"));
        }
        let (mut lo, mut hi) = (0.0, 5.0 * p_pa / (R_N2 * t_k) + 1000.0);
        let mut rho = p_pa / (R_N2 * t_k);
        for _ in 0..100 {
            let f = self.pressure_pa(t_k, rho) - p_pa;
            if f.abs() <= 1e-12 * p_pa {
                return Ok(rho);
            }
            if f > 0.0 {
                hi = rho;
            } else {
                lo = rho;
            }
            let d = self.dpdrho_t(t_k, rho);
            let next = rho - f / d;
            rho = if d > 0.0 && next > lo && next < hi { next } else { 0.5 * (lo + hi) };
        }
        Err(format!("no density found for {t_k} K, {p_pa} Pa"))
    }
}

/// One of the gas models, dispatched without a virtual call in the simulator's inner loop.
/// Held by value (no box): it is read at every step.
#[derive(Debug, Clone, Copy, PartialEq)]
#[allow(clippy::large_enum_variant)]
pub enum AnyGas {
    Ideal(Ideal),
    Bender(Bender),
}

/// The gas models a study or `heavecomp gas --model` can name.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Deserialize, serde::Serialize, clap::ValueEnum)]
#[serde(rename_all = "kebab-case")]
pub enum GasModelKind {
    /// The Bender form refitted to Span et al. 2000 (the default).
    #[default]
    BenderRefit,
    /// Table 4 as printed (reads 4–5 % high at 350 bar).
    BenderReport,
    /// Ideal gas, κ = 1.4 (4.2–4.4).
    Ideal,
}

impl GasModelKind {
    /// The model.
    pub fn model(self) -> AnyGas {
        match self {
            GasModelKind::Ideal => AnyGas::Ideal(Ideal::nitrogen()),
            GasModelKind::BenderReport => AnyGas::Bender(Bender::report()),
            GasModelKind::BenderRefit => AnyGas::Bender(Bender::refit()),
        }
    }
}

macro_rules! dispatch {
    ($self:ident, $g:ident => $e:expr) => {
        match $self {
            AnyGas::Ideal($g) => $e,
            AnyGas::Bender($g) => $e,
        }
    };
}

impl GasModel for AnyGas {
    fn name(&self) -> &'static str {
        dispatch!(self, g => g.name())
    }
    #[inline]
    fn pressure_pa(&self, t: f64, rho: f64) -> f64 {
        dispatch!(self, g => g.pressure_pa(t, rho))
    }
    #[inline]
    fn dpdt_v(&self, t: f64, rho: f64) -> f64 {
        dispatch!(self, g => g.dpdt_v(t, rho))
    }
    #[inline]
    fn dpdrho_t(&self, t: f64, rho: f64) -> f64 {
        dispatch!(self, g => g.dpdrho_t(t, rho))
    }
    #[inline]
    fn cv(&self, t: f64, rho: f64) -> f64 {
        dispatch!(self, g => g.cv(t, rho))
    }
    fn internal_energy(&self, t: f64, rho: f64) -> f64 {
        dispatch!(self, g => g.internal_energy(t, rho))
    }
    fn check_range(&self, t: f64, rho: f64) -> Result<(), String> {
        dispatch!(self, g => g.check_range(t, rho))
    }
    #[inline]
    fn state(&self, t: f64, rho: f64) -> (f64, f64, f64) {
        dispatch!(self, g => g.state(t, rho))
    }
}

/// Ideal-gas isobaric heat capacity of nitrogen c_p⁰ in J/(kg·K): NIST Chemistry WebBook Shomate
/// equation for N₂(g), 100–500 K (A = 28.98641, B = 1.853978, C = −9.647459, D = 16.63537,
/// E = 0.000117, in J/(mol·K) with t = T/1000).
pub fn cp0_n2(t_k: f64) -> f64 {
    let t = t_k / 1000.0;
    (28.98641 + 1.853978 * t - 9.647459 * t * t + 16.63537 * t * t * t + 0.000117 / (t * t)) / MOLAR_MASS_N2
}

/// Ideal-gas internal energy of nitrogen u⁰(T) = ∫(c_p⁰ − R)dT in J/kg from 0 K (Shomate form).
pub fn u0_n2(t_k: f64) -> f64 {
    let t = t_k / 1000.0;
    // ∫ c_p dT with T = 1000 t: 1000 ∫ cp(t) dt
    let h = 1000.0
        * (28.98641 * t + 1.853978 * t * t / 2.0 - 9.647459 * t.powi(3) / 3.0 + 16.63537 * t.powi(4) / 4.0
            - 0.000117 / t)
        / MOLAR_MASS_N2;
    h - R_N2 * t_k
}
