use heavecomp::hydraulics::*;
use heavecomp::system::rig::*;
use heavecomp::system::*;
fn main() {
    let motor = Motor { displacement_m3_per_rad: 5e-5, volume_a_m3: 5e-3, volume_b_m3: 5e-3, internal_leakage: 1e-12, external_leakage: 0.0, viscous_friction_n_m_s: 0.0, coulomb_friction_n_m: 0.0, coulomb_speed_rad_s: 0.1, inertia_kg_m2: 0.0 };
    let k = 0.67 * std::f64::consts::PI * 0.01 * 0.01 * (2.0f64 / 890.0).sqrt();
    let valve = Valve { flow_coefficient: k, overlap_fraction: 0.0, leakage_m3_s_per_pa: 0.0, spool_omega_rad_s: 200.0, spool_damping: 1.0, transition_pa: 1e4, supply_check_valve: false };
    let rig = Rig { actuator: motor, valve, fluid: Fluid { bulk_modulus_pa: 1e9, density_kg_m3: 890.0, air_release_pressure_pa: 1e4 }, supply_pa: 2e7, tank_pa: 1e5, pump_efficiency: 1.0,
        relief: Relief { set_pressure_pa: 1e9, gradient_m3_s_per_pa: 0.0 }, load_inertia: 1.0, load_damping: 0.5, load_stiffness: 0.0, load_force: 0.0,
        control: RigControl::OpenLoop(Signal::Step { time_s: 0.1, initial: 0.0, final_value: 3.0 }), initial_pressures_pa: (1.005e7, 1.005e7), position_names: ("shaft_angle_rad", "shaft_speed_rad_s") };
    let s = RunSettings { duration_s: 2.0, step_s: 1e-5, output_interval_s: 1e-3, checks: StepCheck { max_pressure_pa: 1e9, max_load_error_m: 1e9, max_cable_speed_m_s: 1e9 } };
    let r = run(&rig, &s);
    let w = r.column("shaft_speed_rad_s"); let pa = r.column("p1_bar");
    let mut rdr = csv::Reader::from_path("tests/data/hopsan_valve_motor_rig.csv").unwrap();
    let mut maxd: f64 = 0.0; let mut maxp: f64 = 0.0; let mut i = 0;
    for rec in rdr.records() { let rec = rec.unwrap(); let hw: f64 = rec[3].parse().unwrap(); let hp: f64 = rec[5].parse().unwrap();
        if i < w.len() { maxd = maxd.max((hw - w[i]).abs()); maxp = maxp.max((hp*1e-5 - pa[i]).abs()); } i += 1; }
    println!("rows {} hopsan {} final w {} maxdiff w {} maxdiff pA {} bar; peak pA {}", w.len(), i, w[w.len()-1], maxd, maxp, pa.iter().cloned().fold(0./0., f64::max));
    println!("{}", serde_json::to_string_pretty(&r.summary).unwrap());
}
