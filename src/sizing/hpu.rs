//! Sizing the hydraulic power unit two ways: pumps for the peak flow (the report's "pump =
//! peak flow", table 6), or pumps for the mean (or a percentile) of the flow over the design sea
//! with an accumulator bank for the flow they cannot deliver.
//!
//! The bank is sized for the larger of two deficits: the design heave cycle's (the demand
//! Q̂|sin ωt| above the pump flow Q_p over one half-cycle, with Q̂ the peak-flow sizing's flow)
//! and the sea's (the sequent-peak storage of the actuator flow k|v_tip(t)| over the operation:
//! the largest volume the demand ever runs ahead of the pumps, Thomas and Burden 1963, the
//! reservoir-sizing method). The gas works isentropically from the set pressure down to the
//! allowed minimum (real gas, [`isentropic_temperature`]), precharged below that minimum.
//!
//! Why not in the convex sizing: the half-cycle deficit Q̂(2cos θ₀)/ω − Q_p(π − 2θ₀)/ω with
//! θ₀ = asin(Q_p/Q̂) is a difference of terms (a signomial), and the sequent-peak storage is not
//! a closed form at all; neither is a posynomial in (Q_p, V₀), so the geometric program would
//! lose its guarantee of a global optimum. The trade is one-dimensional in Q_p and is shown here
//! directly instead.

use super::classical::Classical;
use super::error::SizingError;
use super::requirements::DesignHeave;
use crate::crane::tip_table::TipTable;
use crate::gas::{AnyGas, GasModel};
use crate::hydraulics::accumulator::isentropic_temperature;
use crate::study::build::{self, power as build_power};
use crate::study::schema::{PumpSpec, RawPump, SizingSpec};
use crate::study::{Design, Study};
use std::f64::consts::PI;

/// One route's power unit.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct HpuRoute {
    /// Pump flow the route is sized for, L/min.
    pub pump_flow_lpm: f64,
    /// Pumps of `[design.pump]`'s size that deliver it (whole pumps).
    pub pump_count: f64,
    /// Shaft power of those pumps delivering the route's flow at the set pressure, kW.
    pub installed_shaft_kw: f64,
    /// Installed electric power, kW.
    pub installed_electric_kw: f64,
    /// Accumulator bank gas volume (empty), L; 0 for the peak-flow route.
    pub bank_volume_l: f64,
    /// Accumulators of `hpu_accumulator_size_l` in the bank.
    pub bank_count: f64,
    /// Precharge, bar.
    pub precharge_bar: f64,
}

/// The two routes side by side.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct HpuSizing {
    pub peak_flow: HpuRoute,
    pub pump_and_accumulator: HpuRoute,
    /// Mean actuator flow over the design sea, L/min.
    pub sea_mean_flow_lpm: f64,
    /// How the pump flow was chosen: `mean`, `P90`, or `given`.
    pub pump_basis: String,
    /// Flow deficit of the design heave cycle (one half-cycle), L.
    pub cycle_deficit_l: f64,
    /// Sequent-peak storage of the sea's flow over the operation, L.
    pub sea_deficit_l: f64,
    /// Oil the bank must deliver (the larger), L.
    pub deficit_l: f64,
    /// Supply pressure band the bank works in, bar [min, max].
    pub pressure_band_bar: [f64; 2],
    pub notes: Vec<String>,
}

/// Oil a bank of unit empty volume delivers going isentropically from `p_max` (charged at
/// ambient `t_k`) to `p_min`, with precharge `p0` at `t_k`: (V₂ − V₁)/V₀.
pub fn deliverable_fraction(gas: &AnyGas, p0: f64, p_max: f64, p_min: f64, t_k: f64) -> Result<f64, SizingError> {
    let rho0 = gas.density(t_k, p0)?;
    let m = rho0; // gas in 1 m³ of empty bank
    let v1 = m / gas.density(t_k, p_max)?;
    // isentropic expansion from (v1, T) until the pressure is p_min
    let p_at = |v: f64| gas.pressure_pa(isentropic_temperature(gas, m, v1, t_k, v), m / v);
    let (mut lo, mut hi) = (v1, 1.0);
    if p_at(hi) > p_min {
        return Err(SizingError::PrechargeAboveLowest { precharge_pa: p0, lowest_pa: p_min });
    }
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if p_at(mid) > p_min { lo = mid } else { hi = mid }
    }
    Ok(0.5 * (lo + hi) - v1)
}

/// Largest oil deficit of the demand `k|sin ωt|·` of peak `q_peak` over one half-cycle of the
/// design heave at period `period_s`, against pumps of flow `q_p` (m³/s): m³.
pub fn cycle_deficit_m3(q_peak: f64, q_p: f64, period_s: f64) -> f64 {
    if q_p >= q_peak {
        return 0.0;
    }
    let w = 2.0 * PI / period_s;
    let th = (q_p / q_peak).asin();
    // ∫ from θ₀ to π − θ₀ of (Q̂ sin θ − Q_p) dθ/ω
    (2.0 * q_peak * th.cos() - q_p * (PI - 2.0 * th)) / w
}

/// Sequent-peak storage of demand samples `q` (m³/s, every `dt_s`) against supply `q_p`: m³.
pub fn sequent_peak_m3(q: &[f64], q_p: f64, dt_s: f64) -> f64 {
    let (mut s, mut worst) = (0.0f64, 0.0f64);
    for &qi in q {
        s = (s + (qi - q_p) * dt_s).max(0.0);
        worst = worst.max(s);
    }
    worst
}

/// Actuator flow (m³/s, before η_v) per m/s of cable speed at the tip for the design's own
/// actuator: A_p/i for a cylinder, D_m/r at the smallest drum radius of the cases for a motor.
fn flow_per_tip_speed(d: &Design, cl: &Classical) -> Option<f64> {
    let ratio = cl.cases.iter().map(|c| c.ratio).fold(f64::INFINITY, f64::min);
    if !ratio.is_finite() {
        return None;
    }
    if let Some(c) = &d.cylinder {
        let area =
            PI / 4.0 * (c.bore_mm * 1e-3).powi(2) - c.second_rod_mm.map_or(0.0, |r| PI / 4.0 * (r * 1e-3).powi(2));
        return Some(area / ratio);
    }
    d.motor.as_ref().map(|m| m.displacement_l_per_rad * 1e-3 / ratio)
}

/// The pump table of `d`, or the defaults of `[design.pump]`.
fn pump_of(d: &Design) -> PumpSpec {
    d.pump.clone().unwrap_or_else(|| RawPump::default().resolve("design.pump").expect("defaults resolve"))
}

/// A route with pump flow `q` (m³/s) for design `d` at set pressure `p_s`: whole pumps of
/// `[design.pump]`'s size, their motors rated for the shaft power of that flow (a power
/// limiter holds them there).
fn route(d: &Design, q: f64, p_s: f64, bank: (f64, f64, f64)) -> HpuRoute {
    let p = pump_of(d);
    let dp = p_s - d.supply.tank_pressure_bar * 1e5;
    let one = build_power::pump_set(&PumpSpec { count: 1.0, ..p.clone() }).at(1.0, dp);
    let count = (q / one.delivered_m3_s).ceil().max(1.0);
    let set = build_power::pump_set(&PumpSpec { count, ..p.clone() });
    // the displacement at which the set delivers q: ε n D ω − n k_s Δp = q
    let eps = ((q + count * set.slip_m3_s_per_pa * dp) / set.full_flow_m3_s()).min(1.0);
    let shaft = set.at(eps, dp).shaft_w;
    HpuRoute {
        pump_flow_lpm: q * 6e4,
        pump_count: count,
        installed_shaft_kw: shaft * 1e-3,
        installed_electric_kw: shaft / p.motor_efficiency * 1e-3,
        bank_volume_l: bank.0 * 1e3,
        bank_count: bank.1,
        precharge_bar: bank.2 * 1e-5,
    }
}

/// Sizes the power unit of `d` both ways, when its sizing asks for it.
pub fn size(
    study: &Study,
    d: &Design,
    spec: &SizingSpec,
    cl: &Classical,
    heave: &DesignHeave,
) -> Option<Result<HpuSizing, SizingError>> {
    let dp_allow = spec.hpu_allowed_pressure_drop_bar? * 1e5;
    Some(size_with(study, d, spec, cl, heave, dp_allow))
}

fn size_with(
    study: &Study,
    d: &Design,
    spec: &SizingSpec,
    cl: &Classical,
    heave: &DesignHeave,
    dp_allow: f64,
) -> Result<HpuSizing, SizingError> {
    let p_s = cl.supply_pressure_pa;
    let mut notes = Vec::new();
    // actuator flow per metre per second of crane-tip heave: the design's own actuator (the
    // power unit feeds it) at the case of the largest actuator speed, over η_v
    let k = flow_per_tip_speed(d, cl).unwrap_or(cl.flow_m3_s / heave.velocity_m_s) / spec.volumetric_efficiency;
    let q_peak = k * heave.velocity_m_s;
    let duration = study.requirements.operation_duration_h * 3600.0;
    let dt = study.simulation.tip_table_step_s.max(0.02);
    let tip = TipTable::new(&build::crane(&study.crane), build::vessel_motion(study).into(), duration, dt);
    let n = (duration / dt).floor() as usize;
    let q: Vec<f64> = (0..=n).map(|i| k * tip.at(i as f64 * dt).v_m_s.abs()).collect();
    let mean = q.iter().sum::<f64>() / q.len() as f64;
    let q_pump = match (spec.hpu_pump_flow_lpm, spec.hpu_pump_percentile) {
        (Some(given), _) => given / 6e4,
        (None, None) => mean,
        (None, Some(pc)) => {
            let mut s = q.clone();
            s.sort_by(f64::total_cmp);
            s[((pc / 100.0) * (s.len() - 1) as f64).round() as usize]
        }
    };
    let period = 2.0 * PI * heave.amplitude_m / heave.velocity_m_s;
    let cycle = cycle_deficit_m3(q_peak, q_pump, period);
    let sea = sequent_peak_m3(&q, q_pump, dt);
    if q_pump <= mean * 1.0001 {
        notes.push(format!(
            "pumps at the sea's mean flow ({:.0} L/min) recharge the bank only on average: its storage is a random walk that grows with the operation ({:.1} h here); a percentile above the median (hpu_pump_percentile) bounds it",
            mean * 6e4,
            study.requirements.operation_duration_h
        ));
    }
    let deficit = cycle.max(sea);
    let (p_max, p_min) = (p_s, p_s - dp_allow);
    let p0 = spec.hpu_precharge_fraction * p_min;
    let gas = crate::gas::GasModelKind::BenderRefit.model();
    let t = 293.15;
    let per_m3 = deliverable_fraction(&gas, p0, p_max, p_min, t)?;
    let v0 = deficit / per_m3;
    let size = spec.hpu_accumulator_size_l * 1e-3;
    let count = (v0 / size).ceil().max(1.0);
    notes.push(format!(
        "bank: {:.1} % of its gas volume is oil delivered from {:.0} to {:.0} bar (isentropic, Bender refit), precharge {:.0} bar",
        100.0 * per_m3,
        p_max * 1e-5,
        p_min * 1e-5,
        p0 * 1e-5
    ));
    Ok(HpuSizing {
        peak_flow: route(d, q_peak, p_s, (0.0, 0.0, 0.0)),
        pump_and_accumulator: route(d, q_pump, p_s, (count * size, count, p0)),
        sea_mean_flow_lpm: mean * 6e4,
        pump_basis: match (spec.hpu_pump_flow_lpm, spec.hpu_pump_percentile) {
            (Some(_), _) => "given".to_string(),
            (None, None) => "mean".to_string(),
            (None, Some(p)) => format!("P{p}"),
        },
        cycle_deficit_l: cycle * 1e3,
        sea_deficit_l: sea * 1e3,
        deficit_l: deficit * 1e3,
        pressure_band_bar: [p_min * 1e-5, p_max * 1e-5],
        notes,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cycle_deficit_matches_a_numerical_integral() {
        let (q_peak, q_p, t) = (0.03, 0.012, 8.0);
        let w = 2.0 * PI / t;
        let n = 200_000;
        let dt = 0.5 * t / n as f64;
        let num: f64 = (0..n).map(|i| (q_peak * (w * (i as f64 + 0.5) * dt).sin() - q_p).max(0.0) * dt).sum();
        assert!((cycle_deficit_m3(q_peak, q_p, t) - num).abs() < 1e-9 * num.max(1e-12) + 1e-12);
        assert_eq!(cycle_deficit_m3(q_peak, 0.04, t), 0.0);
        // the sequent peak of one half-cycle is the same deficit
        let q: Vec<f64> = (0..n).map(|i| q_peak * (w * (i as f64 + 0.5) * dt).sin()).collect();
        assert!((sequent_peak_m3(&q, q_p, dt) - num).abs() < 1e-9);
    }

    #[test]
    fn ideal_gas_isotherm_limit_gives_boyle() {
        // an ideal gas: isentropic p V^κ; V₁ = p0/p_max, V₂ = V₁ (p_max/p_min)^(1/κ)
        let g = AnyGas::Ideal(crate::gas::Ideal::nitrogen());
        let f = deliverable_fraction(&g, 200e5, 320e5, 280e5, 293.15).unwrap();
        let v1 = 200.0 / 320.0;
        let kappa = 1.4;
        let expect = v1 * ((320.0f64 / 280.0).powf(1.0 / kappa) - 1.0);
        assert!((f - expect).abs() < 2e-4 * expect, "{f} {expect}");
        assert!(deliverable_fraction(&g, 300e5, 320e5, 280e5, 293.15).is_err());
    }
}
