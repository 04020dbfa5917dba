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
pub mod model;
pub mod thermal;

pub use bender::Bender;
pub use ideal::Ideal;
pub use model::{GasError, GasModel, MOLAR_MASS_N2, R_N2, R_UNIVERSAL, cp0_n2, u0_n2};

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
    fn check_range(&self, t: f64, rho: f64) -> Result<(), GasError> {
        dispatch!(self, g => g.check_range(t, rho))
    }
    #[inline]
    fn state(&self, t: f64, rho: f64) -> (f64, f64, f64) {
        dispatch!(self, g => g.state(t, rho))
    }
}
