//! The interface every equation of state of the accumulator gas implements, nitrogen's constants
//! (table 3) and its ideal-gas heat capacity and internal energy.

/// Universal gas constant R_u in J/(mol·K), as in table 3.
pub const R_UNIVERSAL: f64 = 8.314;
/// Molar mass of nitrogen M in kg/mol (table 3).
pub const MOLAR_MASS_N2: f64 = 0.028013;
/// Specific gas constant of nitrogen R = R_u/M in J/(kg·K) (4.3).
pub const R_N2: f64 = R_UNIVERSAL / MOLAR_MASS_N2;

/// Why a gas model has no answer.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GasError {
    /// Temperature or density not positive.
    #[error("T = {t_k} K, ρ = {rho_kg_m3} kg/m³ must be positive")]
    NotPositive { t_k: f64, rho_kg_m3: f64 },
    /// A temperature outside the model's fitted range.
    #[error("{model}: T = {t_k:.2} K is outside its range {low_k} … {high_k} K")]
    TemperatureOutOfRange { model: &'static str, t_k: f64, low_k: f64, high_k: f64 },
    /// A pressure outside the model's fitted range.
    #[error("{model}: p = {:.1} bar at {t_k:.2} K is outside its range up to {:.0} bar", p_pa * 1e-5, high_pa * 1e-5)]
    PressureOutOfRange { model: &'static str, p_pa: f64, t_k: f64, high_pa: f64 },
    /// Density asked at a non-positive temperature or pressure.
    #[error("temperature {t_k} K and pressure {p_pa} Pa must be positive")]
    StateNotPositive { t_k: f64, p_pa: f64 },
    /// Newton and bisection did not converge.
    #[error("no density found for {t_k} K, {p_pa} Pa")]
    NoDensity { t_k: f64, p_pa: f64 },
}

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
    fn check_range(&self, t_k: f64, rho: f64) -> Result<(), GasError>;

    /// (p, (∂p/∂T)_v, c_v) together; models override this to share the work.
    #[inline]
    fn state(&self, t_k: f64, rho: f64) -> (f64, f64, f64) {
        (self.pressure_pa(t_k, rho), self.dpdt_v(t_k, rho), self.cv(t_k, rho))
    }

    /// Density in kg/m³ at temperature `t_k` and pressure `p_pa` (Newton on p(T, ρ) from the
    /// ideal-gas guess, with bisection safeguards).
    fn density(&self, t_k: f64, p_pa: f64) -> Result<f64, GasError> {
        if !(t_k > 0.0 && p_pa > 0.0 && t_k.is_finite() && p_pa.is_finite()) {
            return Err(GasError::StateNotPositive { t_k, p_pa });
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
        Err(GasError::NoDensity { t_k, p_pa })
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
