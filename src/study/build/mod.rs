//! From resolved study tables (study units) to components and systems (SI); the power unit
//! (`power`) and the lowering (`operation`) in their own files.

pub mod operation;
pub mod power;

use crate::crane::{Crane, tip_table::TipTable};
use crate::gas::GasError;
use crate::hydraulics::supply::SupplyError;
use crate::hydraulics::{Cylinder, Fluid, Motor, PowerUnit, Relief, Valve};
use crate::mechanics::{Cable, Drum};
use crate::operations::payout::PayoutError;
use crate::sea::{Harmonics, Spectrum};
use crate::study::model::{RigDef, Study};
use crate::study::schema::*;
use crate::system::rig::{Rig, RigControl, Signal};
use crate::system::{Integrator, RunSettings, StepCheck};
use crate::vessel::{Calm, SpectralSea, VesselMotion};
use std::f64::consts::PI;
use std::sync::Arc;

/// Why a design's components cannot be built on a case.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum BuildError {
    /// A table the design's kind needs (checked at load, so only a hand-made study lacks it).
    #[error("no {0}")]
    Missing(&'static str),
    #[error("depth {depth_m} m is longer than the {capacity_m} m of cable on the drum")]
    DepthBeyondDrum { depth_m: f64, capacity_m: f64 },
    #[error("{capacity_m} m of {diameter_mm} mm cable needs {layers} layers, more than max_layers = {max_layers}")]
    TooManyLayers { capacity_m: f64, diameter_mm: f64, layers: usize, max_layers: u64 },
    #[error("case displacement {} L/rad exceeds the motor's {} L/rad", case_m3_per_rad * 1e3, motor_m3_per_rad * 1e3)]
    Displacement { case_m3_per_rad: f64, motor_m3_per_rad: f64 },
    /// The accumulator's gas at mid-stroke is outside its model's range.
    #[error("accumulator at mid-stroke: {0}")]
    AccumulatorRange(GasError),
    #[error("the precharge of {precharge_bar} bar at {precharge_k} K is above the working pressure of {:.1} bar at mid-stroke (at {ambient_k} K): the accumulator would hold no oil; lower the precharge (typically 0.7–0.9 × the lowest working pressure)", mid_pa * 1e-5)]
    PrechargeAboveWorking { precharge_bar: f64, precharge_k: f64, mid_pa: f64, ambient_k: f64 },
    #[error("the accumulator needs `gas_volume_l` or both `precharge_bar` and `accumulator_volume_l`")]
    AccumulatorSize,
    #[error(transparent)]
    Gas(#[from] GasError),
    #[error(transparent)]
    Supply(#[from] SupplyError),
    #[error(transparent)]
    Payout(#[from] PayoutError),
}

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
        continued: None,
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
        makeup: None,
    }
}

/// The make-up check valves and their boost line.
pub fn makeup(m: &MakeUpSpec) -> crate::hydraulics::MakeUp {
    crate::hydraulics::MakeUp {
        boost_pa: m.boost_pressure_bar * 1e5,
        cracking_pa: m.cracking_pressure_bar * 1e5,
        gradient_m3_s_per_pa: m.rated_flow_lpm / 6e4 / (m.rated_pressure_drop_bar * 1e5),
        charge_flow_m3_s: m.charge_flow_lpm / 6e4,
        charge_pump_efficiency: m.charge_pump_efficiency,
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
    let motion = wave_following_motion(study);
    // a vessel with RAOs responds to the waves the wave-following one would have followed
    match (&study.vessel, motion.wave_elevation()) {
        (Some(v), Some(wave)) => {
            // short-crested: each component's own direction, seeded apart from the phases
            let offsets = v.spec.spreading_s.map(|s| {
                crate::sea::spreading::cos2s_offsets_deg(wave.amplitude.len(), s, study.simulation.seed ^ 0x5EED_D1EC)
            });
            Box::new(crate::vessel::response::respond(
                wave,
                &v.raos,
                v.spec.wave_heading_deg,
                v.crane_base_m(),
                offsets.as_deref(),
            ))
        }
        _ => motion,
    }
}

/// The vessel motion of the study's sea when the vessel follows the waves (section 1.5).
fn wave_following_motion(study: &Study) -> Box<dyn VesselMotion> {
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
            Box::new(SpectralSea { heave: h, roll: Harmonics::none(), pitch: Harmonics::none(), wave: None })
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
            Box::new(SpectralSea { heave, roll, pitch, wave: None })
        }
    }
}

/// The crane tip at rest from the vessel's RAO reference point, m (vessel axes): the crane base
/// plus the tip in the base frame.
pub fn tip_on_vessel_m(study: &Study, v: &crate::study::model::VesselDef) -> [f64; 3] {
    let tip = crane(&study.crane).tip_in_base_m();
    let base = v.crane_base_m();
    [base[0] + tip.x, base[1] + tip.y, base[2] + tip.z]
}

/// Where the study's MRU sits in the crane-base frame, when it is modelled (the crane-tip table
/// then also holds what it sees).
pub fn mru_location(study: &Study) -> Option<nalgebra::Vector3<f64>> {
    let v = study.sensors.values();
    v.sensors(1.0, false).mru.map(|m| nalgebra::Vector3::from(m.lever_arm_m))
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
        figures_from_s: 0.0,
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
