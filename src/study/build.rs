//! From resolved study tables (study units) to components and systems (SI).

use super::model::{Case, Design, RigDef, Study};
use super::schema::*;
use crate::crane::{Crane, tip_table::TipTable};
use crate::gas::GasModel;
use crate::hydraulics::accumulator::balancing_pressure_pa;
use crate::hydraulics::{Cylinder, Fluid, Motor, PowerUnit, Relief, Valve};
use crate::constants::GRAVITY_M_S2;
use crate::mechanics::{Cable, CableSpan, Drum, DrumState, Load, Suspension};
use crate::sea::{Harmonics, Spectrum};
use crate::vessel::{Calm, SpectralSea, VesselMotion};
use crate::system::rig::{Rig, RigControl, Signal};
use crate::system::{Integrator, RunSettings, StepCheck};
use std::f64::consts::PI;
use std::sync::Arc;

pub use super::assemble::{
    AnySystem, believed, controller, mru_location, passive_unit, sampled_loop, sampled_loop_with, system,
    system_as_built,
};

const LPM_PER_BAR: f64 = 1e-3 / 60.0 / 1e5; // (L/min)/bar in m³/(s·Pa)

/// Oil.
pub fn fluid(f: &FluidSpec) -> Fluid {
    Fluid {
        bulk_modulus_pa: f.bulk_modulus_mpa * 1e6,
        density_kg_m3: f.density_kg_m3,
        air_release_pressure_pa: f.air_release_pressure_bar * 1e5,
    }
}

/// Valve; the edge coefficient comes from the rating or from the geometry (3.2, 3.9).
pub fn valve(v: &ValveSpec, fluid: &Fluid) -> Valve {
    let k = match (v.rated_flow_lpm, v.rated_pressure_drop_bar) {
        (Some(q), Some(dp)) => q / 6e4 / (dp * 1e5).sqrt(),
        _ => {
            v.discharge_coefficient.unwrap_or(0.0)
                * v.area_gradient_mm.unwrap_or(0.0)
                * 1e-3
                * v.spool_stroke_mm.unwrap_or(0.0)
                * 1e-3
                * (2.0 / fluid.density_kg_m3).sqrt()
        }
    };
    Valve {
        flow_coefficient: k,
        overlap_fraction: v.overlap_percent / 100.0,
        leakage_m3_s_per_pa: v.leakage_lpm_per_bar * LPM_PER_BAR,
        spool_omega_rad_s: 2.0 * PI * v.spool_natural_frequency_hz,
        spool_damping: v.spool_damping_ratio,
        transition_pa: v.laminar_transition_bar * 1e5,
        supply_check_valve: v.supply_check_valve,
    }
}

/// The power unit: supply and tank pressure, pump efficiency, oil, valve, relief valves.
pub fn power_unit(supply: &SupplySpec, f: &FluidSpec, v: &ValveSpec) -> PowerUnit {
    let fl = fluid(f);
    PowerUnit {
        valve: valve(v, &fl),
        fluid: fl,
        supply_pa: supply.supply_pressure_bar * 1e5,
        tank_pa: supply.tank_pressure_bar * 1e5,
        pump_efficiency: supply.pump_efficiency,
        relief: relief(supply),
        source: crate::hydraulics::supply::Supply::Ideal,
    }
}

/// Cylinder (3.10–3.12).
pub fn cylinder(c: &CylinderSpec, extra_mass_kg: f64) -> Cylinder {
    let area = |d_mm: f64| PI / 4.0 * (d_mm * 1e-3).powi(2);
    let mass = c.moving_mass_kg + extra_mass_kg;
    let k = c.end_stop_stiffness_mn_per_m * 1e6;
    Cylinder {
        area_piston_m2: area(c.bore_mm) - c.second_rod_mm.map_or(0.0, area),
        area_rod_side_m2: area(c.bore_mm) - area(c.rod_mm),
        stroke_m: c.stroke_m,
        dead_volume_1_m3: c.dead_volume_piston_l * 1e-3,
        dead_volume_2_m3: c.dead_volume_rod_l * 1e-3,
        internal_leakage: c.internal_leakage_lpm_per_bar * LPM_PER_BAR,
        external_leakage: c.external_leakage_lpm_per_bar * LPM_PER_BAR,
        viscous_friction_n_s_per_m: c.viscous_friction_kn_s_per_m * 1e3,
        coulomb_friction_n: c.coulomb_friction_kn * 1e3,
        coulomb_speed_m_s: 0.005,
        moving_mass_kg: mass,
        end_stop_stiffness_n_per_m: k,
        end_stop_damping_n_s_per_m: 2.0 * c.end_stop_damping_ratio * (k * mass).sqrt(),
    }
}

/// Motor (3.25–3.27).
pub fn motor(m: &MotorSpec, extra_inertia: f64) -> Motor {
    Motor {
        displacement_m3_per_rad: m.displacement_l_per_rad * 1e-3,
        volume_a_m3: m.volume_a_l * 1e-3,
        volume_b_m3: m.volume_b_l * 1e-3,
        internal_leakage: m.internal_leakage_lpm_per_bar * LPM_PER_BAR,
        external_leakage: m.external_leakage_lpm_per_bar * LPM_PER_BAR,
        viscous_friction_n_m_s: m.viscous_friction_knm_s_per_rad * 1e3,
        coulomb_friction_n_m: m.coulomb_friction_knm * 1e3,
        coulomb_speed_rad_s: 0.005,
        inertia_kg_m2: m.inertia_kg_m2 + extra_inertia,
    }
}

/// Relief valves: cracking at the set pressure ([`SupplySpec::relief_set_bar`]), rated flow at
/// 10 % override.
pub fn relief(s: &SupplySpec) -> Relief {
    let set = s.relief_set_bar() * 1e5;
    Relief { set_pressure_pa: set, gradient_m3_s_per_pa: s.relief_rated_flow_lpm / 6e4 / (0.1 * set) }
}

/// Cable.
pub fn cable(c: &CableSpec) -> Cable {
    Cable {
        diameter_m: c.diameter_mm * 1e-3,
        axial_stiffness_n: c.axial_stiffness_mn * 1e6,
        linear_mass_kg_per_m: c.linear_mass_kg_per_m,
        material_density_kg_m3: c.material_density_kg_m3,
        damping_ratio: c.damping_ratio,
    }
}

/// Drum.
pub fn drum(d: &DrumSpec) -> Drum {
    Drum {
        core_diameter_m: d.core_diameter_m,
        width_m: d.width_m,
        empty_inertia_kg_m2: d.empty_inertia_kg_m2,
        cable_capacity_m: d.cable_capacity_m,
    }
}

/// Crane geometry.
pub fn crane(c: &CraneSpec) -> Crane {
    Crane {
        d1_m: c.pedestal_height_m,
        a2_m: c.boom_length_m,
        a3_m: c.jib_length_m,
        q1_rad: c.slew_deg.to_radians(),
        q2_rad: c.boom_angle_deg.to_radians(),
        q3_rad: c.jib_angle_deg.to_radians(),
    }
}

/// Static quantities of one design on one load case.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OperatingPoint {
    /// Cable metres per actuator unit i (5.5): the sheave ratio, or D_dr/2.
    pub ratio: f64,
    /// The cable and load as the system carries them.
    pub suspension: Suspension,
    pub drum: Option<DrumState>,
    /// Static force (N) or torque (N·m) on the active actuator (the load less the passive share).
    pub static_force: f64,
    /// Static force on the active actuator over the chamber displacement it loads (negative
    /// when the active cylinder must pull), Pa.
    pub static_load_pressure_pa: f64,
    /// Displacement of the motor on this case (variable motors), m³/rad.
    pub motor_displacement_m3_per_rad: Option<f64>,
    /// Static force the passive cylinder carries, N.
    pub passive_force_n: f64,
}

/// What a load case hangs on the crane tip, independent of the design.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CaseStatics {
    pub cable: Cable,
    pub span: CableSpan,
    pub load: Load,
    /// Half the paid-out cable mass (2.7, n = 2), kg.
    pub half_cable_kg: f64,
    /// Gravity less buoyancy on the cable material, m/s².
    pub cable_gravity_m_s2: f64,
    /// Static tension at the tip: submerged load plus the lower cable half, N.
    pub static_tension_n: f64,
}

/// The case's cable span, load and static tension (2.6–2.7), in the study's sea water.
pub fn case_statics(c: &Case) -> CaseStatics {
    let cab = cable(&c.cable);
    let span = cab.span(c.spec.depth_m);
    let water = c.water_density_kg_m3;
    let l = &c.load;
    let load = Load {
        mass_kg: l.mass_t * 1e3,
        displaced_volume_m3: l.mass_t * 1e3 / l.density_kg_m3,
        added_mass_kg: l.added_mass_t * 1e3,
        drag_coefficient: l.drag_coefficient,
        projected_area_m2: l.projected_area_m2,
        water_density_kg_m3: water,
    };
    let cable_gravity = GRAVITY_M_S2 * (1.0 - water / cab.material_density_kg_m3);
    let half = 0.5 * span.mass_kg; // (2.7), n = 2
    // an operation starts with the load hanging still at its start length, perhaps in the air
    // or in the splash zone: its buoyancy and added mass those of its submerged fraction, the
    // cable's weight that of its wet and dry parts
    let (load, cable_gravity) = match super::build_operation::lowering(c) {
        Some(Ok(lw)) => {
            let f = lw.start.submerged_fraction;
            let scaled = Load {
                displaced_volume_m3: load.displaced_volume_m3 * f,
                added_mass_kg: load.added_mass_kg * f,
                ..load
            };
            (scaled, lw.instant(0.0).top_weight_n / half)
        }
        _ => (load, cable_gravity),
    };
    CaseStatics {
        cable: cab,
        span,
        load,
        half_cable_kg: half,
        cable_gravity_m_s2: cable_gravity,
        static_tension_n: load.submerged_weight_n() + half * cable_gravity,
    }
}

impl CaseStatics {
    /// The suspension the actuator carries: the lower cable half at the load (2.7), the upper
    /// half at the tip or moving with the cable.
    pub fn suspension(&self, top_moves_with_cable: bool) -> Suspension {
        let weight = self.load.submerged_weight_n() + self.half_cable_kg * self.cable_gravity_m_s2;
        Suspension {
            span: self.span,
            load: self.load,
            load_end_mass_kg: self.load.mass_kg + self.load.added_mass_kg + self.half_cable_kg,
            load_weight_n: weight,
            top_mass_kg: self.half_cable_kg,
            top_moves_with_cable,
            cable_gravity_m_s2: self.cable_gravity_m_s2,
            static_tension_n: weight,
            static_stretch_m: weight / self.span.stiffness_n_per_m,
        }
    }
}

/// The operating point; Err when the case does not fit the design (depth beyond the cable on
/// the drum, too many layers, a gas outside its model's range).
pub fn operating_point(d: &Design, c: &Case) -> Result<OperatingPoint, String> {
    let statics = case_statics(c);
    let suspension = statics.suspension(c.cable.top_half_mass == TopHalfMass::MovesWithCable);
    let depth = c.spec.depth_m;
    let block_force = |ratio: f64| {
        ratio * (suspension.static_tension_n + suspension.top_mass_on_actuator() * suspension.cable_gravity_m_s2)
    };
    let p_t = d.supply.tank_pressure_bar * 1e5;
    let (ratio, drum_state, displacements, motor_displacement, passive) = match d.head.kind {
        DesignKind::Translational => {
            let spec = d.cylinder.as_ref().ok_or("no cylinder")?;
            let cy = cylinder(spec, 0.0);
            let passive = match &d.accumulator {
                None => None,
                Some(a) => {
                    let gas = a.gas_model.model();
                    let area = PI / 4.0 * (a.passive_bore_mm * 1e-3).powi(2);
                    let f = block_force(spec.sheave_ratio);
                    let p_mid = a.gas_pressure_mid_bar.map_or(balancing_pressure_pa(f, area, p_t), |b| b * 1e5);
                    let rho = gas.density(a.ambient_temperature_k, p_mid)?;
                    gas.check_range(a.ambient_temperature_k, rho)
                        .map_err(|e| format!("accumulator at mid-stroke: {e}"))?;
                    Some((area, p_mid))
                }
            };
            (spec.sheave_ratio, None, (cy.area_piston_m2, cy.area_rod_side_m2), None, passive)
        }
        DesignKind::Rotational => {
            let ds = d.drum.as_ref().ok_or("no drum")?;
            let dr = drum(ds);
            if depth > ds.cable_capacity_m {
                return Err(format!(
                    "depth {depth} m is longer than the {} m of cable on the drum",
                    ds.cable_capacity_m
                ));
            }
            let full = dr.state(&statics.cable, ds.cable_capacity_m);
            if full.layers as u64 > ds.max_layers {
                return Err(format!(
                    "{} m of {} mm cable needs {} layers, more than max_layers = {}",
                    ds.cable_capacity_m, c.cable.diameter_mm, full.layers, ds.max_layers
                ));
            }
            let st = dr.state(&statics.cable, ds.cable_capacity_m - depth);
            let ratio = 0.5 * st.effective_diameter_m;
            let m = d.motor.as_ref().ok_or("no motor")?;
            let d_max = m.displacement_l_per_rad * 1e-3;
            // variable displacement (section 7.3): the case's own value, or the static torque at
            // the target load pressure, within the motor's range
            let d_eff = match c.spec.motor_displacement_l_per_rad {
                Some(v) => v * 1e-3,
                None if m.variable_displacement => {
                    let d_min = m.min_displacement_l_per_rad.map_or(0.25 * d_max, |v| v * 1e-3);
                    let target = m.target_load_pressure_fraction
                        * (d.supply.supply_pressure_bar - d.supply.tank_pressure_bar)
                        * 1e5;
                    (block_force(ratio) / target).clamp(d_min, d_max)
                }
                None => d_max,
            };
            if d_eff > d_max * (1.0 + 1e-12) {
                return Err(format!(
                    "case displacement {} L/rad exceeds the motor's {} L/rad",
                    d_eff * 1e3,
                    m.displacement_l_per_rad
                ));
            }
            (ratio, Some(st), (d_eff, d_eff), Some(d_eff), None)
        }
    };
    let load_force = block_force(ratio);
    let passive_force = passive.map_or(0.0, |(area, p_mid)| area * (p_mid - p_t));
    let static_force = load_force - passive_force;
    Ok(OperatingPoint {
        ratio,
        suspension,
        drum: drum_state,
        static_force,
        static_load_pressure_pa: if static_force >= 0.0 {
            static_force / displacements.0
        } else {
            static_force / displacements.1
        },
        motor_displacement_m3_per_rad: motor_displacement,
        passive_force_n: passive_force,
    })
}

/// The spectrum of a spectral sea and its realisation band [lo, hi] in rad/s; `None` for the
/// other kinds.
pub fn sea_spectrum(sea: &Sea) -> Option<(Spectrum, f64, f64)> {
    let (hs, tp) = (sea.hs_m.unwrap_or(1.0), sea.tp_s.unwrap_or(8.0));
    let s = match sea.kind {
        SeaKind::PiersonMoskowitz => Spectrum::PiersonMoskowitz { hs_m: hs, tp_s: tp },
        SeaKind::Jonswap => Spectrum::Jonswap { hs_m: hs, tp_s: tp, gamma: sea.gamma },
        _ => return None,
    };
    let (lo0, hi0) = s.default_band_rad_s();
    Some((s, sea.omega_min_rad_s.unwrap_or(lo0), sea.omega_max_rad_s.unwrap_or(hi0)))
}

/// Vessel motion of the study.
pub fn vessel_motion(study: &Study) -> Box<dyn VesselMotion> {
    let Some(sea) = &study.sea else {
        return Box::new(Calm);
    };
    let seed = study.simulation.seed;
    let spectral = |kind: SeaKind, hs: f64, tp: f64| match kind {
        SeaKind::PiersonMoskowitz => Spectrum::PiersonMoskowitz { hs_m: hs, tp_s: tp },
        _ => Spectrum::Jonswap { hs_m: hs, tp_s: tp, gamma: sea.gamma },
    };
    match sea.kind {
        SeaKind::Calm => Box::new(Calm),
        SeaKind::MruFile => Box::new(study.mru.clone().expect("checked at load")),
        SeaKind::Regular => {
            let w = 2.0 * PI / sea.period_s.unwrap_or(1.0);
            let h = Harmonics {
                amplitude: vec![sea.amplitude_m.unwrap_or(0.0)],
                omega_rad_s: vec![w],
                phase_rad: vec![-0.5 * PI],
            };
            Box::new(SpectralSea { heave: h, roll: Harmonics::none(), pitch: Harmonics::none() })
        }
        SeaKind::Jonswap | SeaKind::PiersonMoskowitz => {
            let (hs, tp) = (sea.hs_m.unwrap_or(1.0), sea.tp_s.unwrap_or(8.0));
            let n = sea.components as usize;
            let (s, lo, hi) = sea_spectrum(sea).expect("a spectral sea");
            let heave = Harmonics::from_spectrum(&s, n, lo, hi, 1.0, seed);
            // roll and pitch: the wave spectrum shape at their own T_p, scaled so that twice the
            // standard deviation is the significant amplitude, independent phases
            let angular = |amp_deg: f64, tp_own: Option<f64>, salt: u64| {
                if amp_deg <= 0.0 {
                    return Harmonics::none();
                }
                let sp = spectral(sea.kind, hs, tp_own.unwrap_or(tp));
                let (lo, hi) = sp.default_band_rad_s();
                let unit = Harmonics::from_spectrum(&sp, n, lo, hi, 1.0, seed.wrapping_add(salt));
                let scale = amp_deg.to_radians() / (2.0 * unit.variance().sqrt());
                Harmonics::from_spectrum(&sp, n, lo, hi, scale, seed.wrapping_add(salt))
            };
            let roll = angular(sea.roll_significant_amplitude_deg, sea.roll_tp_s, 0x5EED_0001);
            let pitch = angular(sea.pitch_significant_amplitude_deg, sea.pitch_tp_s, 0x5EED_0002);
            Box::new(SpectralSea { heave, roll, pitch })
        }
    }
}

/// Crane-tip motion table of the study.
pub fn tip_table(study: &Study, duration_s: f64) -> TipTable {
    let motion: Arc<dyn VesselMotion> = Arc::from(vessel_motion(study));
    TipTable::with_mru(&crane(&study.crane), motion, duration_s, study.simulation.tip_table_step_s, mru_location(study))
}

/// Run settings of the study.
pub fn run_settings(study: &Study, duration_s: f64) -> RunSettings {
    let s = &study.simulation;
    RunSettings {
        duration_s,
        step_s: s.step_s,
        output_interval_s: s.output_interval_s,
        rows_in_memory_values: crate::system::rows::MEMORY_LIMIT_VALUES,
        checks: StepCheck {
            max_pressure_pa: s.max_pressure_bar * 1e5,
            max_load_error_m: s.max_load_error_m,
            max_cable_speed_m_s: s.max_cable_speed_m_s,
        },
        integrator: match s.integrator {
            IntegratorKind::Rk4 => Integrator::Rk4,
            IntegratorKind::DormandPrince => {
                Integrator::DormandPrince { rtol: s.relative_tolerance, max_step_s: s.max_step_s }
            }
        },
    }
}

/// An assembled rig of either kind.
#[derive(Clone)]
pub enum AnyRig {
    Cylinder(Rig<Cylinder>),
    Motor(Rig<Motor>),
}

fn signal(c: &RigControlSpec) -> Signal {
    match c.signal {
        SignalKind::Constant => Signal::Constant(c.initial),
        SignalKind::Step => Signal::Step { time_s: c.start_s, initial: c.initial, final_value: c.final_value },
        SignalKind::Sine => {
            Signal::Sine { offset: c.initial, amplitude: c.amplitude, frequency_hz: c.frequency_hz, start_s: c.start_s }
        }
        SignalKind::Chirp => Signal::Chirp {
            offset: c.initial,
            amplitude: c.amplitude,
            f0_hz: c.frequency_hz,
            f1_hz: c.end_frequency_hz,
            duration_s: c.sweep_s,
        },
    }
}

/// The rig `r`.
pub fn rig(r: &RigDef) -> AnyRig {
    let power = power_unit(&r.supply, &r.fluid, &r.valve);
    let (ps, pt) = (power.supply_pa, power.tank_pa);
    let s = signal(&r.control);
    let control = match r.control.mode {
        RigMode::OpenLoop => RigControl::OpenLoop(s),
        RigMode::Position => RigControl::Position { kp: r.control.kp, kd: r.control.kd, reference: s },
        RigMode::Speed => RigControl::Speed { kp: r.control.kp, reference: s },
    };
    let l = &r.load;
    macro_rules! make {
        ($act:expr, $inertia:expr, $damp:expr, $stiff:expr, $force:expr, $names:expr) => {{
            let act = $act;
            let p0 = match &r.head.initial_pressure_bar {
                Some(v) => (v[0] * 1e5, v[1] * 1e5),
                None => Rig::centred_pressures(&act, ps, pt, $force),
            };
            Rig {
                actuator: act,
                power,
                load_inertia: $inertia,
                load_damping: $damp,
                load_stiffness: $stiff,
                load_force: $force,
                control,
                initial_pressures_pa: p0,
                position_names: $names,
            }
        }};
    }
    match r.head.kind {
        RigKind::Cylinder => AnyRig::Cylinder(make!(
            cylinder(r.cylinder.as_ref().unwrap(), 0.0),
            l.mass_kg,
            l.damping_n_s_per_m,
            l.stiffness_n_per_m,
            l.force_n,
            ("piston_position_m", "piston_velocity_m_s")
        )),
        RigKind::Motor => AnyRig::Motor(make!(
            motor(r.motor.as_ref().unwrap(), 0.0),
            l.inertia_kg_m2,
            l.damping_n_m_s_per_rad,
            l.stiffness_n_m_per_rad,
            l.torque_n_m,
            ("shaft_angle_rad", "shaft_speed_rad_s")
        )),
    }
}
