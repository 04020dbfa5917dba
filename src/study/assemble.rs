//! Assembly of a heave-compensation system from a design and a load case: the plant from the
//! design's components, the controller's inverse valve and tension loop from what the
//! controller believes about that plant (`[design.controller_model]`), and its sensors.

use super::build::*;
use super::model::{Case, Design, Study};
use super::schema::*;
use super::statics::{OperatingPoint, operating_point};
use crate::control::filters::{Biquad, ControllerFilters};
use crate::control::prediction::PredictionSpec;
use crate::control::sampled::SampledLoop;
use crate::control::sampled::Timing;
use crate::control::{Controller, InverseValve, TensionFeedback};
use crate::crane::tip_table::TipTable;
use crate::gas::GasModel;
use crate::hydraulics::accumulator::PassiveUnit;
use crate::hydraulics::{Actuator, Cylinder, Motor, PowerUnit};
use crate::system::heave::Passive;
use crate::system::{HeaveSystem, SystemKind};
use std::f64::consts::PI;
use std::sync::Arc;

/// Controller.
pub fn controller(c: &ControllerSpec) -> Controller {
    Controller {
        kp_v_per_m: c.kp_v_per_m,
        kd_v_s_per_m: c.kd_v_s_per_m,
        feedforward: c.feedforward,
        tension: if c.tension_feedback {
            Some(TensionFeedback { gain: c.tension_gain, leak_time_s: c.tension_leak_time_s })
        } else {
            None
        },
    }
}

/// An assembled heave system of either kind.
#[derive(Clone)]
pub enum AnySystem {
    Translational(HeaveSystem<Cylinder>),
    Rotational(HeaveSystem<Motor>),
}

/// What the controller believes design `d` to be: the design with the values of its
/// `[design.controller_model]` (the factors on friction, leakage, inertia and flow gain apply
/// where the controller's view is formed, [`controller_view`]).
pub fn believed(d: &Design) -> Design {
    let m = &d.controller_model;
    let mut b = d.clone();
    if let Some(q) = m.valve_rated_flow_lpm {
        b.valve.rated_flow_lpm = Some(q);
    }
    if let Some(dp) = m.valve_rated_pressure_drop_bar {
        b.valve.rated_pressure_drop_bar = Some(dp);
    }
    if let Some(c) = &mut b.cylinder {
        c.bore_mm = m.bore_mm.unwrap_or(c.bore_mm);
        c.rod_mm = m.rod_mm.unwrap_or(c.rod_mm);
    }
    if let (Some(mo), Some(disp)) = (&mut b.motor, m.displacement_l_per_rad) {
        mo.displacement_l_per_rad = disp;
    }
    b
}

/// The controller's view of its plant: the inverse valve (5.6–5.7) and the actuator inertia J
/// of (5.9), from the believed design `dm` on its operating point `opm`, with the believed
/// actuator `model` and the inertia `extra_inertia` turning with it.
fn controller_view<A: Actuator>(
    dm: &Design,
    opm: &OperatingPoint,
    model: &A,
    extra_inertia: f64,
) -> (InverseValve, f64) {
    let cm = &dm.controller_model;
    let power = power_unit(&dm.supply, &dm.fluid, &dm.valve);
    let (ps, pt) = (power.supply_pa, power.tank_pa);
    let (a1, a2) = (model.displacement_1(), model.displacement_2());
    let inertia = (model.inertia() + extra_inertia) * cm.inertia_factor;
    let k = power.valve.flow_coefficient * cm.flow_gain_factor;
    let mut inverse = InverseValve::new(k, a1, a2, ps, pt, opm.static_force, dm.controller.volumetric_efficiency);
    if let Some(dp) = cm.pressure_drop_bar {
        inverse = inverse.with_fixed_pressure_drop(dp * 1e5);
    }
    if dm.controller.leakage_compensation {
        // static leakage out of chamber 1 at the initial pressures (3.10)
        let (p1, p2) = InverseValve::centred_pressures(a1, a2, ps, pt, opm.static_force);
        let q_leak = model.internal_leakage() * (p1 - p2) + model.external_leakage() * (p1 - pt);
        inverse = inverse.with_leakage(q_leak * cm.leakage_factor, a1);
    }
    if dm.controller.dynamic_feedforward {
        let j = inertia + opm.ratio.powi(2) * opm.suspension.top_mass_on_actuator();
        inverse = inverse.with_dynamics(j, (model.friction(1.0) - model.friction(0.0)) * cm.friction_factor);
    }
    (inverse, inertia)
}

/// The plant of design `d` on operating point `op` with actuator `actuator` and the inertia
/// `extra_inertia` turning with it; the controller's inverse and inertia are `view`.
fn assemble<A: Actuator>(
    kind: SystemKind,
    actuator: A,
    d: &Design,
    op: &OperatingPoint,
    tip: TipTable,
    extra_inertia: f64,
    view: (InverseValve, f64),
) -> HeaveSystem<A> {
    let q0 = actuator.initial_position();
    HeaveSystem {
        kind,
        actuator,
        power: PowerUnit {
            makeup: d.makeup.as_ref().map(super::build::makeup),
            ..power_unit(&d.supply, &d.fluid, &d.valve)
        },
        controller: controller(&d.controller),
        inverse: view.0,
        model_inertia: view.1,
        ratio: op.ratio,
        extra_inertia,
        suspension: op.suspension,
        q0,
        tip,
        passive: None,
        sampled: None,
        operation: None,
        ratio_belief: 1.0,
    }
}

/// The passive cylinder and accumulator of a translational design on one case.
pub fn passive_unit(d: &Design, a: &AccumulatorSpec, op: &OperatingPoint) -> Result<Passive, BuildError> {
    let gas = a.gas_model.model();
    let p_t = d.supply.tank_pressure_bar * 1e5;
    let area = PI / 4.0 * (a.passive_bore_mm * 1e-3).powi(2);
    let p_mid = p_t + op.passive_force_n / area;
    let t = a.ambient_temperature_k;
    let rho = gas.density(t, p_mid)?;
    let (v, mass) = match (a.gas_volume_l, a.precharge_bar, a.accumulator_volume_l) {
        (Some(v), _, _) => (v * 1e-3, rho * v * 1e-3),
        (None, Some(p0), Some(v0)) => {
            // the gas mass of the precharge; at mid-stroke it sits at p_mid and ambient temperature
            let t0 = a.precharge_temperature_k.unwrap_or(t);
            let mass = gas.density(t0, p0 * 1e5)? * v0 * 1e-3;
            let v_mid = mass / rho;
            if v_mid > v0 * 1e-3 {
                return Err(BuildError::PrechargeAboveWorking {
                    precharge_bar: p0,
                    precharge_k: t0,
                    mid_pa: p_mid,
                    ambient_k: t,
                });
            }
            (v_mid, mass)
        }
        _ => {
            return Err(BuildError::AccumulatorSize);
        }
    };
    let conductance = a.thermal.conductance_w_per_k(mass, gas.cv(t, rho), a.thermal_time_constant_s);
    let (dp, q) = (a.line_pressure_drop_bar * 1e5, a.line_rated_flow_lpm / 6e4);
    let unit = PassiveUnit {
        gas,
        gas_mass_kg: mass,
        ambient_k: t,
        conductance_w_per_k: conductance,
        area_m2: area,
        dead_volume_m3: a.passive_dead_volume_l * 1e-3,
        line_laminar: 0.5 * dp / q,
        line_turbulent: 0.5 * dp / (q * q),
        line_inertance: d.fluid.density_kg_m3 * a.line_length_m / (PI / 4.0 * (a.line_diameter_mm * 1e-3).powi(2)),
        moving_mass_kg: a.passive_moving_mass_kg,
    };
    Ok(Passive { unit, initial_pressure_pa: p_mid, initial_gas_volume_m3: v })
}

/// The filters of a digital controller `c`.
pub fn controller_filters(c: &ControllerSpec) -> ControllerFilters {
    let t = c.cycle_time_s;
    ControllerFilters {
        force_low_pass: c.force_low_pass_hz.map(|f| Biquad::low_pass(f, t)),
        acceleration_low_pass: c.acceleration_low_pass_hz.map(|f| Biquad::low_pass(f, t)),
        command_notch: c.notch_hz.map(|f| Biquad::notch(f, c.notch_width_hz, t)),
    }
}

/// What both kinds of system take last: the digital controller `sampled`, the operation, the
/// supply of `d` settled on the start, and the notch at the plant's hydraulic mode when the
/// controller `c` asks for it (it needs the settled plant).
fn complete<A: Actuator>(
    sys: &mut HeaveSystem<A>,
    d: &Design,
    c: &ControllerSpec,
    sampled: Option<SampledLoop>,
    operation: Option<Arc<crate::operations::Lowering>>,
) -> Result<(), BuildError> {
    sys.sampled = sampled;
    sys.operation = operation;
    sys.power.source = super::build::power::supply(d, 0.0)?;
    sys.settle_supply()?;
    if c.notch_at_hydraulic_mode {
        sys.notch_at_hydraulic_mode(c.notch_width_hz);
    }
    Ok(())
}

/// The digital controller of design `d` with the study's sensors, on case `c` of `study` (its
/// seed sets the sensor noise, the same for every design); `None` for a continuous controller.
pub fn sampled_loop(study: &Study, d: &Design, c: &Case) -> Option<SampledLoop> {
    sampled_loop_with(study, &study.sensors, d, c)
}

/// As [`sampled_loop`] with the sensors `sensors` instead of the study's (an as-built set).
pub fn sampled_loop_with(study: &Study, sensors: &SensorSpec, d: &Design, c: &Case) -> Option<SampledLoop> {
    let ct = d.controller.cycle_time_s;
    if ct <= 0.0 {
        return None;
    }
    let rotational = d.head.kind == DesignKind::Rotational;
    // the case's name salts the seed: cases meet different noise, designs the same
    let salt = c.spec.name.bytes().fold(0xcbf2_9ce4_8422_2325u64, |h, b| (h ^ b as u64).wrapping_mul(0x100_0000_01b3));
    Some(SampledLoop {
        timing: Timing {
            cycle_s: ct,
            computation_delay: d.controller.computation_delay,
            derivative_filter_s: d.controller.derivative_filter_time_s,
            filters: controller_filters(&d.controller),
        },
        sensors: sensors.values().sensors_on(ct, rotational, study.sea.as_ref().and_then(|s| s.tp_s)),
        noise_seed: study.simulation.seed ^ salt,
        tip_in_base_m: crane(&study.crane).tip_in_base_m(),
        prediction: d.heave_predictor.as_ref().map(|p| PredictionSpec {
            horizon_s: p.horizon_s,
            order: p.order as usize,
            spacing_s: p.sample_spacing_s,
            memory_s: p.memory_s,
        }),
    })
}

/// The system of design `d` on case `c` of `study` (on the sea of `tip`), its controller
/// believing what `[design.controller_model]` says.
pub fn system(study: &Study, d: &Design, c: &Case, tip: TipTable) -> Result<AnySystem, BuildError> {
    system_as_built(study, (d, c, &study.sensors), (d, c), tip)
}

/// The as-built plant of `built` (a design, a case and the sensors, e.g. drawn around their
/// nominal values) under the controller of `nominal`, which believes the nominal design as its
/// `[design.controller_model]` says; the sensor noise is seeded by `study` and the nominal case.
pub fn system_as_built(
    study: &Study,
    built: (&Design, &Case, &SensorSpec),
    nominal: (&Design, &Case),
    tip: TipTable,
) -> Result<AnySystem, BuildError> {
    let (d, c, sensors) = built;
    let op = operating_point(d, c)?;
    let operation = super::build::operation::lowering_in_study(study, d, c).transpose()?.map(Arc::new);
    let dm = believed(nominal.0);
    let opm = operating_point(&dm, nominal.1)?;
    let sampled = sampled_loop_with(study, sensors, nominal.0, nominal.1);
    Ok(match d.head.kind {
        DesignKind::Translational => {
            let passive = d.accumulator.as_ref().map(|a| passive_unit(d, a, &op)).transpose()?;
            let extra = passive.map_or(0.0, |p| p.unit.moving_mass_kg);
            let extra_m = dm.accumulator.as_ref().map_or(0.0, |a| a.passive_moving_mass_kg);
            let view = controller_view(&dm, &opm, &cylinder(dm.cylinder.as_ref().unwrap(), 0.0), extra_m);
            let act = cylinder(d.cylinder.as_ref().unwrap(), 0.0);
            let mut sys = assemble(SystemKind::Translational, act, d, &op, tip, extra, view);
            sys.passive = passive;
            complete(&mut sys, d, &nominal.0.controller, sampled, operation)?;
            AnySystem::Translational(sys)
        }
        DesignKind::Rotational => {
            let motor_on = |d: &Design, op: &OperatingPoint| {
                let mut m = motor(d.motor.as_ref().unwrap(), 0.0);
                m.displacement_m3_per_rad = op.motor_displacement_m3_per_rad.unwrap_or(m.displacement_m3_per_rad);
                m
            };
            let mut mm = motor_on(&dm, &opm);
            if let Some(disp) = dm.controller_model.displacement_l_per_rad {
                mm.displacement_m3_per_rad = disp * 1e-3;
            }
            let view = controller_view(&dm, &opm, &mm, opm.drum.map_or(0.0, |s| s.inertia_kg_m2));
            let drum_inertia = op.drum.map_or(0.0, |s| s.inertia_kg_m2);
            let mut sys = assemble(SystemKind::Rotational, motor_on(d, &op), d, &op, tip, drum_inertia, view);
            sys.ratio_belief = nominal.0.controller_model.drum_radius_factor;
            complete(&mut sys, d, &nominal.0.controller, sampled, operation)?;
            AnySystem::Rotational(sys)
        }
    })
}
