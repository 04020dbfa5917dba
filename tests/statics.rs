//! Static figures that follow from the study's physical constants.

mod common;
use common::Edit;

/// `[sea] water_density_kg_m3` sets the buoyancy of the load and the cable (2.6): lighter water
/// carries less, and the static tension rises by Δρ·g times the displaced volume of the load and
/// the lower cable half.
#[test]
fn the_water_density_sets_the_buoyancy_in_the_static_tension() {
    let text = std::fs::read_to_string(common::root().join("studies/tms_rotational.toml")).unwrap();
    let tension = |rho: f64| {
        let t = text.edit("[sea]\n", &format!("[sea]\nwater_density_kg_m3 = {rho:.1}\n"));
        let s = common::study("water.toml", &t);
        heavecomp::analysis::inspect(&s).unwrap()[0].static_tension_kn * 1e3
    };
    let (sea, fresh) = (tension(1025.0), tension(1000.0));
    // 30 t of steel at 7850 kg/m³ and half of 3000 m × 4 kg/m of steel cable
    let volume = 30e3 / 7850.0 + 0.5 * 3000.0 * 4.0 / 7850.0;
    let expect = 25.0 * heavecomp::constants::GRAVITY_M_S2 * volume;
    eprintln!(
        "static tension {sea:.1} N in sea water, {fresh:.1} N in fresh water: +{:.2} N, expected +{expect:.2} N",
        fresh - sea
    );
    assert!(((fresh - sea) - expect).abs() < 1e-9 * sea, "{} vs {expect}", fresh - sea);
    // the default is sea water
    let s = common::study("default.toml", &text);
    assert_eq!(s.cases[0].water_density_kg_m3, 1025.0);
    assert!((heavecomp::analysis::inspect(&s).unwrap()[0].static_tension_kn * 1e3 - sea).abs() < 1e-9 * sea);
}
