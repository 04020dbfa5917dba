//! The valve and motor components against an independent simulator (Hopsan 2.24), with the
//! shipped rig study `studies/rig_hopsan_motor.toml`.

mod common;

#[test]
fn valve_motor_rig_matches_hopsan() {
    let s = common::shipped("rig_hopsan_motor.toml");
    let r = common::run_rig(&s, "hopsan-motor");
    assert!(r.stable);
    let (h, cols) = common::read_csv(&common::root().join("tests/data/hopsan_valve_motor_rig.csv"));
    let col = |n: &str| &cols[h.iter().position(|x| x == n).unwrap()];
    let (t_ref, w_ref, pa_ref, pb_ref) = (col("time_s"), col("omega_rad_s"), col("p_A_Pa"), col("p_B_Pa"));
    let (t, w, pa, pb) = (r.column("time_s"), r.column("shaft_speed_rad_s"), r.column("p1_bar"), r.column("p2_bar"));
    assert_eq!(t.len(), t_ref.len());
    let mut max_dw: f64 = 0.0;
    let mut max_dp: f64 = 0.0;
    for i in 0..t.len() {
        assert!((t[i] - t_ref[i]).abs() < 1e-9);
        max_dw = max_dw.max((w[i] - w_ref[i]).abs());
        max_dp = max_dp.max((pa[i] * 1e5 - pa_ref[i]).abs()).max((pb[i] * 1e5 - pb_ref[i]).abs());
    }
    let w_end = *w.last().unwrap();
    // steady state: Hopsan 180.0636 rad/s, equal to the analytic balance to 7 digits
    assert!((w_end - 180.0636).abs() < 0.01, "steady speed {w_end}");
    // the whole transient within 0.5 % of the steady speed and 3 % of the supply pressure
    assert!(max_dw < 0.005 * 180.0, "max speed difference {max_dw} rad/s");
    assert!(max_dp < 0.03 * 2e7, "max pressure difference {max_dp} Pa");
    // peak p_A 19.95 MPa during acceleration
    let peak = pa.iter().cloned().fold(0.0, f64::max) * 1e5;
    assert!((peak - 19.95e6).abs() < 0.05e6, "peak p_A {peak}");
    // t90 = 0.275 s after the step
    let t90 = t.iter().zip(&w).find(|(_, w)| **w >= 0.9 * 180.0636).map(|(t, _)| t - 0.1).unwrap();
    assert!((t90 - 0.275).abs() < 0.005, "t90 {t90}");
    assert!(r.energy.closure_error_fraction() < 1e-6);
}
