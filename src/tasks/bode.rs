//! `bode`: the frequency sweep of every rig as `bode.csv`.

use crate::analysis::frequency::{BodePoint, db, phase_deg};

/// `bode.csv` of a sweep.
pub fn csv(sweeps: &[(String, Vec<BodePoint>)]) -> Vec<u8> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record([
        "rig",
        "omega_rad_s",
        "measured_db",
        "measured_phase_deg",
        "transfer_function_db",
        "transfer_function_phase_deg",
        "omega_h_rad_s",
        "zeta_h",
    ])
    .expect("in-memory");
    for (name, pts) in sweeps {
        for p in pts {
            let f = crate::output::format_number;
            w.write_record([
                name.clone(),
                f(p.omega_rad_s),
                f(db(p.measured)),
                f(phase_deg(p.measured)),
                f(db(p.analytic)),
                f(phase_deg(p.analytic)),
                f(p.omega_h_rad_s),
                f(p.zeta_h),
            ])
            .expect("in-memory");
        }
    }
    w.into_inner().expect("in-memory")
}
