//! Active heave compensation: a valve-controlled actuator paying cable out and in, the cable
//! and the submerged load (chapters 2, 3 and 5). The translational system (cylinder, sheave
//! ratio i = 2) and the rotational system (motor on the drum, i = D_dr/2) are this one model
//! with a different [`Actuator`] and ratio.
//!
//! Vertical coordinates, up positive, earth frame. With q the actuator coordinate (hauling in
//! for q̇ > 0) the cable paid out changes by −i·(q − q₀). The cable stretch is
//! δ = δ₀ + z_tip − z_l + i(q − q₀), the tension F_c = k_c δ + b_c δ̇ (2.1–2.4). Half the cable
//! mass hangs at the load (2.7). The other half, m_top, sits at the crane tip as in the report
//! (the vessel carries it; J q̈ = F_hyd − F_fric + F_stop − i F_c, 3.12/3.26 with the cable as
//! load force), or, when it moves with the cable at velocity v_tip + i q̇, the actuator also
//! feels its weight, inertia and the tip's acceleration:
//! (J + i² m_top) q̈ = F_hyd − F_fric + F_stop − i[F_c + m_top(g' + a_tip)].
//! The load: M_tot ẍ_l = F_c − (F_g − F_b) − b_l(ẋ_l)ẋ_l  (2.6).

use super::energy::{EnergyBreakdown, Stored};
use super::stats::{Extremes, MinMaxRms};
use super::{Plant, StepCheck};
use crate::control::{Controller, InverseValve, Measurements};
use crate::crane::tip_table::TipTable;
use crate::gas::GasModel;
use crate::hydraulics::accumulator::{PassiveRates, PassiveUnit};
use crate::hydraulics::{Actuator, PowerUnit};
use crate::mechanics::{CableSpan, Load};
use crate::solver::OdeSystem;
use serde_json::{Map, Value, json};
use std::sync::Arc;

/// State layout.
pub mod idx {
    pub const Q: usize = 0;
    pub const QD: usize = 1;
    pub const P1: usize = 2;
    pub const P2: usize = 3;
    pub const ZL: usize = 4;
    pub const VL: usize = 5;
    pub const XS: usize = 6;
    pub const XSD: usize = 7;
    pub const W: usize = 8;
    pub const E_PUMP: usize = 9;
    pub const E_THROTTLE: usize = 10;
    pub const E_LEAK: usize = 11;
    pub const E_RELIEF: usize = 12;
    pub const E_COMPRESS: usize = 13;
    pub const E_FRICTION: usize = 14;
    pub const E_STOP: usize = 15;
    pub const E_CABLE: usize = 16;
    pub const E_DRAG: usize = 17;
    pub const E_VESSEL: usize = 18;
    pub const E_LOAD: usize = 19;
    /// Passive unit: chamber pressure, gas volume, gas temperature, heat lost, line loss.
    pub const PD: usize = 20;
    pub const VG: usize = 21;
    pub const TG: usize = 22;
    pub const E_HEAT: usize = 23;
    pub const E_LINE: usize = 24;
    /// Line flow from the accumulator to the passive cylinder.
    pub const QL: usize = 25;
    pub const N: usize = 26;
}

/// Which physical system this is (names the outputs).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SystemKind {
    Translational,
    Rotational,
}

/// An assembled heave-compensation system.
#[derive(Clone)]
pub struct HeaveSystem<A: Actuator> {
    pub kind: SystemKind,
    pub actuator: A,
    /// Supply, oil, valve and relief valves.
    pub power: PowerUnit,
    pub controller: Controller,
    pub inverse: InverseValve,
    /// Cable metres per actuator unit, i (5.5).
    pub ratio: f64,
    /// Extra inertia turning with the actuator (drum and wound cable), kg·m² (0 for a cylinder).
    pub extra_inertia: f64,
    pub span: CableSpan,
    pub load: Load,
    /// Mass at the load end M_tot (2.7), kg.
    pub load_end_mass_kg: f64,
    /// Submerged weight of load and lower half cable, N.
    pub load_weight_n: f64,
    /// Upper half of the cable mass, kg.
    pub top_mass_kg: f64,
    /// The upper half moves with the cable at the tip (else it sits at the crane tip).
    pub top_moves_with_cable: bool,
    /// Submerged gravity of cable material g(1 − ρ_w/ρ_c), m/s².
    pub cable_gravity_m_s2: f64,
    /// Static tension at the tip, N.
    pub static_tension_n: f64,
    /// Static cable stretch δ₀, m.
    pub static_stretch_m: f64,
    /// Initial actuator position q₀.
    pub q0: f64,
    pub tip: Arc<TipTable>,
    /// Passive cylinder with accumulator on the same sheave block (translational, section 7.3).
    pub passive: Option<Passive>,
}

/// A passive unit and its initial state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Passive {
    pub unit: PassiveUnit,
    /// Gas pressure (= chamber pressure) at the start, Pa.
    pub initial_pressure_pa: f64,
    /// Gas volume at the start (mid-stroke), m³.
    pub initial_gas_volume_m3: f64,
}

/// Signals at one evaluation point.
#[derive(Debug, Clone, Copy, Default)]
pub struct HeaveProbe {
    pub heave_m: f64,
    pub tip_z_m: f64,
    pub tip_error_m: f64,
    pub load_error_m: f64,
    pub tension_n: f64,
    pub q1_m3_s: f64,
    pub q2_m3_s: f64,
    pub pump_flow_m3_s: f64,
    pub valve_v: f64,
    pub end_stop_contact: bool,
    pub slack: bool,
    pub gas_pressure_pa: f64,
    pub passive_force_n: f64,
}

impl<A: Actuator> HeaveSystem<A> {
    /// Actuator inertia J (without the reflected cable), used by the tension loop (5.9).
    pub fn actuator_inertia(&self) -> f64 {
        self.actuator.inertia() + self.extra_inertia
    }

    /// Upper cable mass moving with the actuator, kg.
    fn top_mass_on_actuator(&self) -> f64 {
        if self.top_moves_with_cable { self.top_mass_kg } else { 0.0 }
    }

    /// Inertia on the actuator coordinate including any reflected top cable mass.
    pub fn effective_inertia(&self) -> f64 {
        self.actuator_inertia() + self.ratio * self.ratio * self.top_mass_on_actuator()
    }

    /// Static force (N or N·m) on the sheave block or drum.
    pub fn static_load_force(&self) -> f64 {
        self.ratio * (self.static_tension_n + self.top_mass_on_actuator() * self.cable_gravity_m_s2)
    }

    /// Static force of the passive unit at the start, N.
    pub fn static_passive_force(&self) -> f64 {
        self.passive.map_or(0.0, |p| p.unit.area_m2 * (p.initial_pressure_pa - self.power.tank_pa))
    }

    /// Static force (N or N·m) the active actuator holds: the load less the passive unit's share.
    pub fn static_actuator_force(&self) -> f64 {
        self.static_load_force() - self.static_passive_force()
    }

    /// Stored energies at (t, y).
    pub fn stored(&self, t: f64, y: &[f64; idx::N]) -> Stored {
        let tip = self.tip.at(t);
        let i = self.ratio;
        let dq = y[idx::Q] - self.q0;
        let (v_top, z_top) = if self.top_moves_with_cable {
            (tip.v_m_s + i * y[idx::QD], tip.z_m + i * dq)
        } else {
            (tip.v_m_s, tip.z_m)
        };
        let stretch = self.static_stretch_m + tip.z_m - y[idx::ZL] + i * dq;
        Stored {
            kinetic_j: 0.5 * self.actuator_inertia() * y[idx::QD].powi(2)
                + 0.5 * self.top_mass_kg * v_top * v_top
                + 0.5 * self.load_end_mass_kg * y[idx::VL].powi(2),
            elastic_j: self.span.elastic_energy_j(stretch) + self.actuator.end_stop(y[idx::Q], 0.0).energy_j,
            potential_j: self.top_mass_kg * self.cable_gravity_m_s2 * z_top + self.load_weight_n * y[idx::ZL],
            gas_j: self
                .passive
                .map_or(0.0, |p| p.unit.stored_energy_j(y[idx::VG], y[idx::TG], y[idx::QL], self.power.tank_pa)),
        }
    }
}

impl<A: Actuator> OdeSystem for HeaveSystem<A> {
    type State = [f64; idx::N];
    type Probe = HeaveProbe;

    fn is_admissible(&self, y: &[f64; idx::N]) -> bool {
        y[idx::P1] >= 0.0 && y[idx::P2] >= 0.0 && y[idx::PD] >= 0.0 && y[idx::VG] >= 0.0
    }

    fn absolute_tolerances(&self) -> Option<[f64; idx::N]> {
        use idx::*;
        let mut a = [f64::INFINITY; N]; // energy quadratures take no part in the step control
        a[Q] = 1e-6; // m or rad
        a[QD] = 1e-6;
        a[P1] = 1e2; // Pa
        a[P2] = 1e2;
        a[PD] = 1e2; // Pa
        a[VG] = 1e-9; // m³
        a[TG] = 1e-4; // K
        a[QL] = 1e-7; // m³/s
        a[ZL] = 1e-6; // m
        a[VL] = 1e-6;
        a[XS] = 1e-6; // normalised spool
        a[XSD] = 1e-4;
        a[W] = 1e-6;
        Some(a)
    }

    #[inline]
    fn derivatives(&self, t: f64, y: &[f64; idx::N], dy: &mut [f64; idx::N], probe: Option<&mut HeaveProbe>) {
        use idx::*;
        let tip = self.tip.at(t);
        let (q, qd, p1, p2) = (y[Q], y[QD], y[P1], y[P2]);
        let (zl, vl) = (y[ZL], y[VL]);
        let i = self.ratio;
        let pt = self.power.tank_pa;
        let dq = q - self.q0;

        // cable and load (2.1–2.8)
        let stretch = self.static_stretch_m + tip.z_m - zl + i * dq;
        let stretch_rate = tip.v_m_s - vl + i * qd;
        let tension = self.span.tension_n(stretch, stretch_rate);
        let drag = self.load.drag_n(vl);
        let al = (tension - self.load_weight_n - drag) / self.load_end_mass_kg;

        // controller (5.1–5.9)
        // passive cylinder and accumulator (4.1, 4.21)
        let pr = match &self.passive {
            Some(p) => p.unit.rates(&self.power.fluid, q, qd, y[PD], y[VG], y[TG], y[QL], pt),
            None => PassiveRates::default(),
        };

        let dw = self.controller.tension_rate(y[W], tension - self.static_tension_n, i, self.actuator_inertia());
        let meas = Measurements {
            tip_error_m: tip.z_m + i * dq,
            tip_error_rate_m_s: tip.v_m_s + i * qd,
            tip_velocity_m_s: tip.v_m_s,
            tension_velocity: y[W],
            tip_acceleration_m_s2: tip.a_m_s2,
            tension_acceleration: dw,
            // the active cylinder carries what the passive one no longer does
            extra_force: if self.passive.is_some() { self.static_passive_force() - pr.force_n } else { 0.0 },
        };
        let cmd = self.controller.command(&meas, i, &self.inverse);

        // valve (3.2) and chambers (3.10–3.11, 3.25)
        let xsdd = self.power.valve.spool_acceleration(cmd.valve_v, y[XS], y[XSD]);
        let dr = self.power.drive(&self.actuator, y[XS], q, qd, p1, p2);
        let (f, ch) = (dr.flows, dr.chambers);

        // actuator (3.12, 3.26)
        let fh = dr.force;
        let fric = self.actuator.friction(qd);
        let stop = self.actuator.end_stop(q, qd);
        // the actuator carries the tension, and the upper half's weight and tip-driven inertia
        // when that half moves with the cable
        let on_actuator = if self.top_moves_with_cable {
            tension + self.top_mass_kg * (self.cable_gravity_m_s2 + tip.a_m_s2)
        } else {
            tension
        };
        let qdd = (fh + pr.force_n - fric + stop.force - i * on_actuator) / self.effective_inertia();

        dy[Q] = qd;
        dy[QD] = qdd;
        dy[P1] = ch.dp1_pa_s;
        dy[P2] = ch.dp2_pa_s;
        dy[ZL] = vl;
        dy[VL] = al;
        dy[XS] = y[XSD];
        dy[XSD] = xsdd;
        dy[W] = dw;
        dy[E_PUMP] = dr.pump_power_w;
        dy[E_THROTTLE] = f.throttle_power_w;
        dy[E_LEAK] = ch.leakage_power_w;
        dy[E_RELIEF] = dr.relief_power_w;
        dy[E_COMPRESS] = ch.compression_power_w + pr.compression_power_w;
        dy[PD] = pr.dp_chamber_pa_s;
        dy[VG] = pr.dv_gas_m3_s;
        dy[TG] = pr.dt_gas_k_s;
        dy[E_HEAT] = pr.heat_loss_w;
        dy[E_LINE] = pr.line_power_w;
        dy[QL] = pr.dq_line_m3_s2;
        dy[E_FRICTION] = fric * qd;
        dy[E_STOP] = stop.damping_power_w;
        dy[E_CABLE] = self.span.damping_power_w(stretch, stretch_rate);
        dy[E_DRAG] = drag * vl;
        dy[E_LOAD] = tension * vl;
        // the tip sheave pushes on the cable with the tension plus the upper half's weight and
        // inertia; when that half moves with the cable its acceleration is a_tip + i q̈
        let a_top = if self.top_moves_with_cable { tip.a_m_s2 + i * qdd } else { tip.a_m_s2 };
        dy[E_VESSEL] = tip.v_m_s * (tension + self.top_mass_kg * (self.cable_gravity_m_s2 + a_top));

        if let Some(p) = probe {
            *p = HeaveProbe {
                heave_m: tip.heave_m,
                tip_z_m: tip.z_m,
                tip_error_m: meas.tip_error_m,
                load_error_m: zl,
                tension_n: tension,
                q1_m3_s: f.q_a,
                q2_m3_s: f.q_b,
                pump_flow_m3_s: f.q_p,
                valve_v: cmd.valve_v,
                end_stop_contact: stop.contact,
                slack: stretch <= 0.0,
                gas_pressure_pa: pr.gas_pressure_pa,
                passive_force_n: pr.force_n,
            };
        }
    }
}

/// Step statistics of a heave-compensation run.
#[derive(Debug, Clone, Default)]
pub struct HeaveStats {
    tip: MinMaxRms,
    load: MinMaxRms,
    tension: MinMaxRms,
    pressure: MinMaxRms,
    position: MinMaxRms,
    pump_flow_max: f64,
    pump_power_max: f64,
    relief_s: f64,
    duration_s: f64,
    q1_max: f64,
    q2_max: f64,
    saturated_s: f64,
    end_stop_s: f64,
    end_stop_hits: u64,
    in_contact: bool,
    slack_s: f64,
    gas_pressure: MinMaxRms,
    gas_temperature: MinMaxRms,
    gas_out_of_range_s: f64,
    gas_range_message: Option<String>,
}

impl<A: Actuator> Plant for HeaveSystem<A> {
    type Stats = HeaveStats;

    #[inline]
    fn observe(&self, st: &mut HeaveStats, _t: f64, dt: f64, y: &[f64; idx::N], p: &HeaveProbe) {
        st.tip.add(p.tip_error_m, dt);
        st.load.add(p.load_error_m, dt);
        st.tension.add(p.tension_n, dt);
        st.pressure.add(y[idx::P1].max(y[idx::P2]), dt);
        st.pressure.add(y[idx::P1].min(y[idx::P2]), 0.0);
        st.position.add(y[idx::Q], dt);
        st.pump_flow_max = st.pump_flow_max.max(p.pump_flow_m3_s);
        st.pump_power_max = st.pump_power_max.max(self.power.shaft_power_w(p.pump_flow_m3_s));
        st.q1_max = st.q1_max.max(p.q1_m3_s.abs());
        st.q2_max = st.q2_max.max(p.q2_m3_s.abs());
        if p.valve_v.abs() >= 10.0 {
            st.saturated_s += dt;
        }
        if p.end_stop_contact {
            st.end_stop_s += dt;
            if !st.in_contact {
                st.end_stop_hits += 1;
            }
        }
        st.in_contact = p.end_stop_contact;
        if p.slack {
            st.slack_s += dt;
        }
        if let Some(pa) = &self.passive {
            st.gas_pressure.add(p.gas_pressure_pa, dt);
            st.gas_temperature.add(y[idx::TG], dt);
            if let Err(e) = pa.unit.gas.check_range(y[idx::TG], pa.unit.gas_mass_kg / y[idx::VG]) {
                st.gas_out_of_range_s += dt;
                st.gas_range_message.get_or_insert(e);
            }
        }
        if y[idx::P1].max(y[idx::P2]) > self.power.relief.set_pressure_pa {
            st.relief_s += dt;
        }
        st.duration_s += dt;
    }

    fn summarize(&self, st: &HeaveStats) -> Map<String, Value> {
        let mut m = Map::new();
        let kn = |e: Extremes| Extremes { min: e.min * 1e-3, max: e.max * 1e-3, rms: e.rms * 1e-3 };
        let p = st.pressure.finish();
        m.insert(
            "system".into(),
            json!(match self.kind {
                SystemKind::Translational => "translational",
                SystemKind::Rotational => "rotational",
            }),
        );
        m.insert("tip_error_m".into(), json!(st.tip.finish()));
        m.insert("load_error_m".into(), json!(st.load.finish()));
        m.insert("cable_tension_kn".into(), json!(kn(st.tension.finish())));
        m.insert("peak_pressure_bar".into(), json!(p.max * 1e-5));
        m.insert("min_pressure_bar".into(), json!(p.min * 1e-5));
        m.insert("peak_flow_lpm".into(), json!(st.pump_flow_max * 6e4));
        m.insert("peak_q1_lpm".into(), json!(st.q1_max * 6e4));
        m.insert("peak_q2_lpm".into(), json!(st.q2_max * 6e4));
        m.insert("peak_pump_power_kw".into(), json!(st.pump_power_max * 1e-3));
        let pos = st.position.finish();
        match self.kind {
            SystemKind::Translational => {
                m.insert("stroke_used_m".into(), json!(pos.max - pos.min));
                m.insert("piston_position_m".into(), json!({"min": pos.min, "max": pos.max}));
            }
            SystemKind::Rotational => {
                m.insert("drum_angle_range_rad".into(), json!(pos.max - pos.min));
            }
        }
        m.insert("valve_saturated_s".into(), json!(st.saturated_s));
        m.insert("end_stop".into(), json!({"hits": st.end_stop_hits, "contact_s": st.end_stop_s}));
        m.insert("slack_cable_s".into(), json!(st.slack_s));
        m.insert("relief_open_s".into(), json!(st.relief_s));
        let mut warnings = Vec::new();
        let frac = |x: f64| {
            if st.duration_s > 0.0 { 100.0 * x / st.duration_s } else { 0.0 }
        };
        if frac(st.saturated_s) > 5.0 {
            warnings.push(format!(
                "valve command saturated {:.0} % of the time: undersized valve or a limit cycle",
                frac(st.saturated_s)
            ));
        }
        if st.relief_s > 0.0 {
            warnings.push(format!("relief valve open {:.2} s", st.relief_s));
        }
        if st.end_stop_hits > 0 {
            warnings.push(format!(
                "cylinder hit its end stops {} times ({:.2} s in contact)",
                st.end_stop_hits, st.end_stop_s
            ));
        }
        if st.slack_s > 0.0 {
            warnings.push(format!("cable slack for {:.2} s", st.slack_s));
        }
        if let Some(msg) = &st.gas_range_message {
            warnings.push(format!("gas model outside its range for {:.2} s: {msg}", st.gas_out_of_range_s));
        }
        if self.passive.is_some() {
            let (gp, gt) = (st.gas_pressure.finish(), st.gas_temperature.finish());
            m.insert("gas_pressure_bar".into(), json!({"min": gp.min * 1e-5, "max": gp.max * 1e-5}));
            m.insert("gas_temperature_k".into(), json!({"min": gt.min, "max": gt.max}));
        }
        m.insert("warnings".into(), json!(warnings));
        m
    }

    fn initial_state(&self) -> [f64; idx::N] {
        let mut y = [0.0; idx::N];
        let (a1, a2) = (self.actuator.displacement_1(), self.actuator.displacement_2());
        let (p1, p2) = InverseValve::centred_pressures(
            a1,
            a2,
            self.power.supply_pa,
            self.power.tank_pa,
            self.static_actuator_force(),
        );
        y[idx::Q] = self.q0;
        y[idx::P1] = p1;
        y[idx::P2] = p2;
        if let Some(p) = &self.passive {
            y[idx::PD] = p.initial_pressure_pa;
            y[idx::VG] = p.initial_gas_volume_m3;
            y[idx::TG] = p.unit.ambient_k;
        }
        y
    }

    fn columns(&self) -> Vec<&'static str> {
        let (pos, vel) = match self.kind {
            SystemKind::Translational => ("piston_position_m", "piston_velocity_m_s"),
            SystemKind::Rotational => ("drum_angle_rad", "drum_speed_rad_s"),
        };
        let mut c = vec![
            "time_s",
            "heave_m",
            "tip_position_m",
            "tip_error_m",
            "load_position_m",
            "load_error_m",
            "cable_tension_kn",
            pos,
            vel,
            "p1_bar",
            "p2_bar",
            "q1_lpm",
            "q2_lpm",
            "valve_command_v",
            "pump_power_kw",
        ];
        if self.passive.is_some() {
            c.extend_from_slice(&["gas_pressure_bar", "gas_temperature_k", "passive_force_kn"]);
        }
        c
    }

    fn row(&self, t: f64, y: &[f64; idx::N], p: &HeaveProbe, out: &mut Vec<f64>) {
        let load_z = self.tip.z0_m - self.span.length_m - self.static_stretch_m + y[idx::ZL];
        out.extend_from_slice(&[
            t,
            p.heave_m,
            self.tip.z0_m + p.tip_z_m,
            p.tip_error_m,
            load_z,
            p.load_error_m,
            p.tension_n * 1e-3,
            y[idx::Q],
            y[idx::QD],
            y[idx::P1] * 1e-5,
            y[idx::P2] * 1e-5,
            p.q1_m3_s * 6e4,
            p.q2_m3_s * 6e4,
            p.valve_v,
            self.power.shaft_power_w(p.pump_flow_m3_s) * 1e-3,
        ]);
        if self.passive.is_some() {
            out.extend_from_slice(&[p.gas_pressure_pa * 1e-5, y[idx::TG], p.passive_force_n * 1e-3]);
        }
    }

    fn check(&self, t: f64, y: &[f64; idx::N], limits: &StepCheck) -> Result<(), String> {
        limits.state_and_pressures(t, y, [("p1", y[idx::P1]), ("p2", y[idx::P2])])?;
        if self.passive.is_some() {
            limits.state_and_pressures(t, &[], [("passive chamber", y[idx::PD]), ("passive chamber", y[idx::PD])])?;
        }
        if y[idx::ZL].abs() > limits.max_load_error_m {
            return Err(format!(
                "load excursion {:.2} m at t = {t:.4} s exceeds {} m (growing oscillation)",
                y[idx::ZL],
                limits.max_load_error_m
            ));
        }
        let v_top = self.ratio * y[idx::QD];
        if v_top.abs() > limits.max_cable_speed_m_s {
            return Err(format!(
                "cable speed {v_top:.1} m/s at t = {t:.4} s exceeds {} m/s (runaway actuator)",
                limits.max_cable_speed_m_s
            ));
        }
        Ok(())
    }

    fn energy(&self, t0: f64, y0: &[f64; idx::N], t1: f64, y1: &[f64; idx::N]) -> EnergyBreakdown {
        use idx::*;
        let d = |k: usize| y1[k] - y0[k];
        let (s0, s1) = (self.stored(t0, y0), self.stored(t1, y1));
        EnergyBreakdown {
            pump_hydraulic_j: d(E_PUMP),
            pump_shaft_j: d(E_PUMP) / self.power.pump_efficiency,
            vessel_work_j: d(E_VESSEL),
            valve_throttling_j: d(E_THROTTLE),
            leakage_j: d(E_LEAK),
            relief_j: d(E_RELIEF),
            friction_j: d(E_FRICTION),
            end_stop_j: d(E_STOP),
            cable_damping_j: d(E_CABLE),
            load_drag_j: d(E_DRAG),
            oil_compression_j: d(E_COMPRESS),
            work_on_load_j: d(E_LOAD),
            kinetic_change_j: s1.kinetic_j - s0.kinetic_j,
            elastic_change_j: s1.elastic_j - s0.elastic_j,
            potential_change_j: s1.potential_j - s0.potential_j,
            gas_heat_loss_j: d(E_HEAT),
            line_loss_j: d(E_LINE),
            gas_stored_change_j: s1.gas_j - s0.gas_j,
        }
    }

    fn actuator_position(&self, y: &[f64; idx::N]) -> f64 {
        y[idx::Q]
    }
}
