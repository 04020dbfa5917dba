//! A vessel that responds to the sea: the crane tip's heave from the vessel's RAOs, in the time
//! domain against the frequency domain; the default vessel's table against its own limits and
//! against the closed-form hull; and bad `[vessel]` input refused with its key.

mod common;
use common::Edit;
use heavecomp::study::build;
use heavecomp::vessel::rao::{Dof, Raos};
use heavecomp::vessel::response::vertical_rao;
use std::f64::consts::TAU;

const BASE: &str = include_str!("../studies/compare_table6.toml");

/// The TMS study on the default vessel at `heading`, the crane base aft on the starboard side
/// at deck level, with `components` wave components over `duration_s`.
fn on_vessel(heading: f64, components: u32, duration_s: f64) -> String {
    BASE.edit("components = 38", &format!("components = {components}"))
        .edit("duration_s = 300.0", &format!("duration_s = {duration_s}"))
        .edit(
            "[cable]",
            &format!(
                "[vessel]\nkind = \"rao-table\"\nfile = \"data/vessel/box100_rao.csv\"\nwave_heading_deg = {heading}\ncrane_base_m = [-30.0, -8.0, 6.0]\n\n[cable]"
            ),
        )
}

fn study(text: &str) -> heavecomp::study::Study {
    heavecomp::study::parse(&common::root().join("studies/vessel_test.toml"), text).unwrap_or_else(|e| panic!("{e}"))
}

/// The time-domain variance of the tip's heave (a 3 h realisation of 400 components) against
/// the frequency domain: the same components' Σ aᵢ²/2 |H_tip(ωᵢ)|² and the spectrum's
/// ∫ S(ω) |H_tip(ω)|² dω, H_tip = H₃ + y H₄ − x H₅ at the tip.
#[test]
fn the_tips_heave_variance_is_the_spectrum_through_the_tips_rao() {
    for heading in [180.0, 135.0, 90.0] {
        let s = study(&on_vessel(heading, 400, 10_800.0));
        let duration = s.simulation.duration_s;
        let tip = build::tip_table(&s, duration);
        let dt = 0.1;
        let n = (duration / dt) as usize;
        let z: Vec<f64> = (0..n).map(|k| tip.at(k as f64 * dt).z_m).collect();
        let mean = z.iter().sum::<f64>() / n as f64;
        let var_time = z.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n as f64;
        let v = s.vessel.as_ref().unwrap();
        let crane = build::crane(&s.crane);
        let r_tip = crane.tip_in_base_m();
        let base = v.crane_base_m();
        let r = [base[0] + r_tip.x, base[1] + r_tip.y, base[2] + r_tip.z];
        let h = |w: f64| vertical_rao(&v.raos, w, heading, r).norm_sqr();
        let (spectrum, lo, hi) = build::sea_spectrum(s.sea.as_ref().unwrap()).unwrap();
        let wave = heavecomp::sea::Harmonics::from_spectrum(&spectrum, 400, lo, hi, 1.0, s.simulation.seed);
        let var_components: f64 = (0..400).map(|i| 0.5 * wave.amplitude[i].powi(2) * h(wave.omega_rad_s[i])).sum();
        let m = 20_000;
        let dw = (hi - lo) / m as f64;
        let var_spectrum: f64 =
            (0..m).map(|i| lo + (i as f64 + 0.5) * dw).map(|w| spectrum.density(w) * h(w) * dw).sum();
        let var_wave = wave.variance();
        eprintln!(
            "heading {heading}°: tip heave variance {var_time:.5} m² (time, 3 h), {var_components:.5} (components), {var_spectrum:.5} (spectrum); wave {var_wave:.5} m²"
        );
        assert!((var_time / var_components - 1.0).abs() < 0.03, "{heading}: {var_time} against {var_components}");
        assert!(
            (var_components / var_spectrum - 1.0).abs() < 0.02,
            "{heading}: {var_components} against {var_spectrum}"
        );
    }
}

/// Limits every RAO must meet, on the default vessel's table: long waves lift it with the
/// surface and tilt it with the slope; its points read back exactly.
#[test]
fn the_default_vessels_table_meets_the_long_wave_limits_and_reads_back_its_points() {
    let s = study(&on_vessel(180.0, 38, 300.0));
    let raos = &s.vessel.as_ref().unwrap().raos;
    let w = TAU / 40.0;
    let k = w * w / 9.81;
    for (heading, dof, want) in
        [(180.0, Dof::Heave, 1.0), (90.0, Dof::Heave, 1.0), (180.0, Dof::Pitch, k), (90.0, Dof::Roll, k)]
    {
        let got = raos.rao(dof, w, heading).norm();
        eprintln!("40 s, {heading}°, {}: {got:.5} against the long-wave {want:.5}", dof.name());
        assert!((got / want - 1.0).abs() < 0.05, "{}: {got} against {want}", dof.name());
    }
    // every point of the file, read back
    let text = std::fs::read_to_string(common::root().join("studies/data/vessel/box100_rao.csv")).unwrap();
    let mut checked = 0;
    for l in text.lines().filter(|l| !l.starts_with('#')).skip(1) {
        let f: Vec<&str> = l.split(',').collect();
        let (t, h, dof, a, p): (f64, f64, Dof, f64, f64) = (
            f[0].parse().unwrap(),
            f[1].parse().unwrap(),
            Dof::parse(f[2]).unwrap(),
            f[3].parse().unwrap(),
            f[4].parse().unwrap(),
        );
        let z = raos.rao(dof, TAU / t, h);
        let scale = if dof.is_rotation() { 180.0 / std::f64::consts::PI } else { 1.0 };
        let want = nalgebra::Complex::from_polar(a, p.to_radians());
        assert!((z * scale - want).norm() <= 1e-12 * (1.0 + a), "{l}: {}", z * scale);
        checked += 1;
    }
    assert_eq!(checked, 40 * 24 * 6);
}

/// A vessel table or hull that cannot be right is refused with its key (and the file's line),
/// exit 2, nothing written.
#[test]
fn bad_vessel_input_is_refused_with_its_key_or_line() {
    let dir = tempfile::tempdir().unwrap();
    let table = std::fs::read_to_string(common::root().join("studies/data/vessel/box100_rao.csv")).unwrap();
    let with_table = |name: &str, edit: &dyn Fn(&str) -> String| {
        let p = dir.path().join(format!("{name}.csv"));
        std::fs::write(&p, edit(&table)).unwrap();
        on_vessel(180.0, 38, 300.0)
            .edit("file = \"data/vessel/box100_rao.csv\"", &format!("file = {:?}", p.to_str().unwrap()))
    };
    let no_pitch = |t: &str| t.lines().filter(|l| !l.contains(",pitch,")).collect::<Vec<_>>().join("\n");
    common::refused("no_pitch", &with_table("no_pitch", &no_pitch), &["vessel.file", "no pitch"]);
    let swapped =
        |t: &str| t.replacen("3.0,0.0,surge,", "3.7,0.0,surge,", 1).replacen("3.5,0.0,surge,", "3.0,0.0,surge,", 1);
    common::refused(
        "periods_not_increasing",
        &with_table("swapped", &swapped),
        &["vessel.file", "swapped.csv:", "the periods must increase"],
    );
    // the row of 8 s, head seas, heave, with its amplitude or phase replaced
    let row = |t: &str, field: usize, value: &str| {
        t.lines()
            .map(|l| {
                if l.starts_with("8.0,180.0,heave,") {
                    let mut f: Vec<&str> = l.split(',').collect();
                    f[field] = value;
                    f.join(",")
                } else {
                    l.to_string()
                }
            })
            .collect::<Vec<_>>()
            .join("\n")
    };
    let negative = |t: &str| row(t, 3, "-0.12");
    common::refused(
        "negative_amplitude",
        &with_table("negative", &negative),
        &["vessel.file", "an amplitude is 0 or more"],
    );
    let phase = |t: &str| row(t, 4, "465.0");
    common::refused("phase_outside", &with_table("phase", &phase), &["vessel.file", "within ±360°"]);
    let half = |t: &str| {
        t.lines()
            .filter(|l| !l.split(',').nth(1).is_some_and(|h| h.parse::<f64>().is_ok_and(|h| h > 180.0)))
            .collect::<Vec<_>>()
            .join("\n")
    };
    common::refused(
        "heading_outside",
        &with_table("half", &half).edit("wave_heading_deg = 180", "wave_heading_deg = 270"),
        &["vessel.wave_heading_deg", "outside the table's headings, 0° … 180°"],
    );
    let hull = |edit: (&str, &str)| {
        BASE.edit(
            "[cable]",
            "[vessel]\nkind = \"hull\"\nlength_m = 100.0\nbeam_m = 20.0\ndraft_m = 6.0\ndepth_m = 12.0\nblock_coefficient = 0.8\ngm_m = 2.0\nroll_period_s = 11.0\nroll_damping_ratio = 0.08\n\n[cable]",
        )
        .edit(edit.0, edit.1)
    };
    heavecomp::study::parse(std::path::Path::new("studies/x.toml"), &hull(("", ""))).unwrap();
    // a crane base off the hull (80 m forward of midships on a 100 m hull; below its keel)
    for (base, name) in [("[80.0, 0.0, 6.0]", "base_forward"), ("[0.0, 0.0, -10.0]", "base_below_keel")] {
        common::refused(
            name,
            &hull(("roll_damping_ratio = 0.08", &format!("roll_damping_ratio = 0.08\ncrane_base_m = {base}"))),
            &["vessel.crane_base_m", "lies off the 100 × 20 m hull", "x ±55.0 m, y ±11.0 m", "z -6 … 36 m"],
        );
    }
    common::refused("gm_zero", &hull(("gm_m = 2.0", "gm_m = 0.0")), &["vessel.gm_m", "0 is not allowed"]);
    common::refused("gm_negative", &hull(("gm_m = 2.0", "gm_m = -0.5")), &["vessel.gm_m", "-0.5 is not allowed"]);
    common::refused(
        "draft_over_depth",
        &hull(("draft_m = 6.0", "draft_m = 13.0")),
        &["vessel.draft_m", "not less than the depth of the hull"],
    );
    common::refused(
        "cb_zero",
        &hull(("block_coefficient = 0.8", "block_coefficient = 0.0")),
        &["vessel.block_coefficient", "allowed: > 0 and ≤ 1"],
    );
    common::refused(
        "cb_over_one",
        &hull(("block_coefficient = 0.8", "block_coefficient = 1.2")),
        &["vessel.block_coefficient"],
    );
    common::refused(
        "damping_one",
        &hull(("roll_damping_ratio = 0.08", "roll_damping_ratio = 1.0")),
        &["vessel.roll_damping_ratio", "1 is not allowed"],
    );
    common::refused(
        "hull_key_on_table",
        &on_vessel(180.0, 38, 300.0).edit("wave_heading_deg", "gm_m = 2.0\nwave_heading_deg"),
        &["vessel.gm_m", "acts only when `kind` is `hull`, and `kind` is `rao-table`"],
    );
    common::refused(
        "invented_roll",
        &on_vessel(180.0, 38, 300.0).edit("components = 38", "components = 38\nroll_significant_amplitude_deg = 2.0"),
        &["sea.roll_significant_amplitude_deg", "the vessel's RAOs give its roll"],
    );
}

/// `kind = "wave-following"` is the vessel of a study without `[vessel]`: the same tip, bit for bit.
#[test]
fn a_wave_following_vessel_is_no_vessel() {
    let plain = study(BASE);
    let following = study(&BASE.edit("[cable]", "[vessel]\nkind = \"wave-following\"\n\n[cable]"));
    assert!(following.vessel.is_none());
    let (a, b) = (build::tip_table(&plain, 60.0), build::tip_table(&following, 60.0));
    for k in 0..600 {
        let t = k as f64 * 0.1;
        assert_eq!(a.at(t).z_m.to_bits(), b.at(t).z_m.to_bits());
    }
}

/// The design heave of the sizing comes from the crane tip on the vessel: its heave spectrum
/// S(ω)|H_tip(ω)|² gives the most probable maxima, so the sizing changes with the vessel.
#[test]
fn the_sizing_takes_its_design_heave_from_the_tip_on_the_vessel() {
    let plain = include_str!("../studies/sizing_table6.toml");
    // the sea's own values: without table 6's 1.575 m/s
    let free: String =
        plain.lines().filter(|l| !l.starts_with("design_heave_velocity_m_s")).collect::<Vec<_>>().join("\n");
    let on = |heading: f64| {
        free.replacen(
            "[cable]",
            &format!("[vessel]\nkind = \"rao-table\"\nfile = \"data/vessel/box100_rao.csv\"\nwave_heading_deg = {heading}\ncrane_base_m = [-30.0, -8.0, 6.0]\n\n[cable]"),
            1,
        )
    };
    let heave = |text: &str| heavecomp::sizing::requirements::design_heave(&study(text));
    let (wf, head, beam) = (heave(&free), heave(&on(180.0)), heave(&on(90.0)));
    eprintln!(
        "design heave velocity: wave-following {:.3} m/s, head seas {:.3}, beam seas {:.3}; amplitude {:.3} / {:.3} / {:.3} m",
        wf.velocity_m_s, head.velocity_m_s, beam.velocity_m_s, wf.amplitude_m, head.amplitude_m, beam.amplitude_m
    );
    assert!(head.source.contains("at the crane tip of the vessel") && !wf.source.contains("vessel"));
    // head seas: the tip moves at 0.37 of the wave-following speed; beam seas at 0.95
    assert!((head.velocity_m_s / wf.velocity_m_s - 0.372).abs() < 0.01, "{}", head.velocity_m_s / wf.velocity_m_s);
    assert!((beam.velocity_m_s / wf.velocity_m_s - 0.949).abs() < 0.01, "{}", beam.velocity_m_s / wf.velocity_m_s);
}

/// A short-crested sea (cos-2s, s = 5) rolls the vessel a little in head seas, where a
/// long-crested one does not roll it at all; its heave stays near the long-crested one's.
#[test]
fn a_spread_sea_rolls_the_vessel_a_little_in_head_seas() {
    let roll_and_heave = |text: &str| {
        let s = study(text);
        let m = build::vessel_motion(&s);
        let (mut r, mut z) = (0.0, 0.0);
        for k in 0..36_000 {
            let x = m.sample(k as f64 * 0.1);
            r += x.roll_rad * x.roll_rad;
            z += x.heave_m * x.heave_m;
        }
        ((r / 36_000.0).sqrt().to_degrees(), (z / 36_000.0).sqrt())
    };
    let long = on_vessel(180.0, 200, 3600.0);
    let short = long.replace("wave_heading_deg = 180", "wave_heading_deg = 180\nspreading_s = 5.0");
    let beam = on_vessel(90.0, 200, 3600.0);
    let ((r_long, z_long), (r_short, z_short), (r_beam, _)) =
        (roll_and_heave(&long), roll_and_heave(&short), roll_and_heave(&beam));
    eprintln!(
        "roll σ: head seas {r_long:.4}°, spread head seas {r_short:.4}°, beam seas {r_beam:.4}°; base heave σ {z_long:.3} / {z_short:.3} m"
    );
    assert!(r_long < 1e-6, "{r_long}");
    assert!(r_short > 0.05 * r_beam && r_short < 0.6 * r_beam, "{r_short} against {r_beam}");
    // the spread sea's base heave is its components' own: each at its drawn direction (head seas
    // on the 100 m hull heave least, so the oblique components raise it)
    let st = study(&short);
    let v = st.vessel.as_ref().unwrap();
    let (spectrum, lo, hi) = build::sea_spectrum(st.sea.as_ref().unwrap()).unwrap();
    let wave = heavecomp::sea::Harmonics::from_spectrum(&spectrum, 200, lo, hi, 1.0, st.simulation.seed);
    let offsets = heavecomp::sea::spreading::cos2s_offsets_deg(200, 5.0, st.simulation.seed ^ 0x5EED_D1EC);
    let var: f64 = (0..200)
        .map(|i| {
            0.5 * wave.amplitude[i].powi(2)
                * vertical_rao(&v.raos, wave.omega_rad_s[i], 180.0 + offsets[i], v.crane_base_m()).norm_sqr()
        })
        .sum();
    eprintln!("spread base heave σ: time {z_short:.4} m, components {:.4} m", var.sqrt());
    assert!((z_short / var.sqrt() - 1.0).abs() < 0.02, "{z_short} against {}", var.sqrt());
    // a table that does not go round the circle cannot take a spread sea
    let dir = tempfile::tempdir().unwrap();
    let table = std::fs::read_to_string(common::root().join("studies/data/vessel/box100_rao.csv")).unwrap();
    let half: String = table
        .lines()
        .filter(|l| !l.split(',').nth(1).is_some_and(|h| h.parse::<f64>().is_ok_and(|h| h > 180.0)))
        .collect::<Vec<_>>()
        .join("\n");
    let p = dir.path().join("half.csv");
    std::fs::write(&p, half).unwrap();
    let text = short.replace("file = \"data/vessel/box100_rao.csv\"", &format!("file = {:?}", p.to_str().unwrap()));
    common::refused("spread_half_table", &text, &["vessel.spreading_s", "must go round the whole circle"]);
}

/// The closed-form hull warns where its sea lies below its validity band (waves shorter than
/// 1.5 × the hull: T_p under 9.8 s for 100 m) and not above it.
#[test]
fn the_closed_form_hull_warns_outside_its_validity_band() {
    let hull = BASE.edit(
        "[cable]",
        "[vessel]\nkind = \"hull\"\nlength_m = 100.0\nbeam_m = 20.0\ndraft_m = 6.0\ndepth_m = 12.0\nblock_coefficient = 1.0\ngm_m = 2.06\nroll_radius_of_gyration_m = 7.0\nroll_damping_ratio = 0.08\n\n[cable]",
    );
    let warned =
        |text: &str| study(text).warning_lines().iter().any(|w| w.starts_with("vessel:") && w.contains("below 9.8 s"));
    assert!(warned(&hull), "{:?}", study(&hull).warning_lines());
    assert!(!warned(&hull.edit("tp_s = 8.0", "tp_s = 12.0")));
    // the roll period from the radius of gyration: 2π r/√(g GM)
    let s = study(&hull);
    let heavecomp::vessel::response::VesselRaos::Hull(h) = &s.vessel.as_ref().unwrap().raos else { panic!("a hull") };
    assert!((h.roll_period_s - TAU * 7.0 / (9.80665f64 * 2.06).sqrt()).abs() < 1e-12, "{}", h.roll_period_s);
}

/// The MSS supply vessel's strip-theory RAOs (tests/data/mss_supply_veres_re1_excerpt.txt, VERES
/// via the MSS toolbox): per VERES heading (0 head seas, 90 beam seas) and degree of freedom
/// (3 heave, 4 roll, 5 pitch), (ω rad/s, |H| in m/m or rad/m) in increasing ω.
fn mss_supply() -> std::collections::BTreeMap<(u32, u32), Vec<(f64, f64)>> {
    let text = std::fs::read_to_string(common::root().join("tests/data/mss_supply_veres_re1_excerpt.txt")).unwrap();
    let mut out: std::collections::BTreeMap<(u32, u32), Vec<(f64, f64)>> = Default::default();
    let (mut heading, mut w) = (0, 0.0);
    for l in text.lines().filter(|l| !l.starts_with('#')) {
        let f: Vec<f64> = l.split_whitespace().map(|x| x.parse().unwrap()).collect();
        match f[..] {
            [h] if l.trim().ends_with(".00") => heading = h as u32,
            [x] => w = x,
            [dof, re, im] => out.entry((heading, dof as u32)).or_default().push((w, re.hypot(im))),
            _ => panic!("{l}"),
        }
    }
    out
}

/// |H| of a (ω, |H|) list at `w`, linear between its points.
fn at(points: &[(f64, f64)], w: f64) -> f64 {
    let i = points.windows(2).position(|p| p[0].0 <= w && w <= p[1].0).expect("inside the list");
    let ((w0, a0), (w1, a1)) = (points[i], points[i + 1]);
    a0 + (a1 - a0) * (w - w0) / (w1 - w0)
}

/// The default vessel (a 100 × 20 × 6 m box, Capytaine) beside a published ship of the same
/// beam and draft: the MSS toolbox's supply vessel (Lpp 82.8 m, B 19.2 m, T 6.0 m) computed with
/// the strip-theory code VERES, at the same wavelength over length (Froude scaling; T ∝ √L).
/// Heave and pitch agree in shape and in where they turn (head seas: the cancellation near
/// λ = L; beam seas: the heave resonance at λ/L ≈ 0.9); the box heaves more at resonance and
/// less where the ship's finer ends leave more heave in head seas; roll is not alike (it is the
/// GM and the roll damping, which the two loadings choose differently). docs/vessel.md gives
/// the table.
#[test]
fn the_default_vessel_beside_a_published_supply_vessel() {
    let s = study(&on_vessel(180.0, 38, 300.0));
    let raos = &s.vessel.as_ref().unwrap().raos;
    let sup = mss_supply();
    let (g, l_box, l_sup) = (9.81, 100.0, 82.8);
    // ω at wavelength λ = r L (deep water)
    let omega = |r: f64, l: f64| (g * TAU / (r * l)).sqrt();
    let k = |r: f64, l: f64| TAU / (r * l);
    // (box, supply) at r: heave head, pitch/(ka) head, heave beam, roll/(ka) beam
    let both = |r: f64| {
        let (wb, ws) = (omega(r, l_box), omega(r, l_sup));
        [
            (raos.rao(Dof::Heave, wb, 180.0).norm(), at(&sup[&(0, 3)], ws)),
            (raos.rao(Dof::Pitch, wb, 180.0).norm() / k(r, l_box), at(&sup[&(0, 5)], ws) / k(r, l_sup)),
            (raos.rao(Dof::Heave, wb, 90.0).norm(), at(&sup[&(90, 3)], ws)),
            (raos.rao(Dof::Roll, wb, 90.0).norm() / k(r, l_box), at(&sup[&(90, 4)], ws) / k(r, l_sup)),
        ]
    };
    eprintln!("λ/L   T_box  T_sup | head heave box/sup | head pitch/(ka) | beam heave | beam roll/(ka)");
    for r in [0.5, 0.7, 0.8, 0.9, 1.0, 1.2, 1.5, 2.0, 2.5, 3.0, 4.0, 5.0] {
        let v = both(r);
        eprintln!(
            "{r:4.2} {:6.2} {:6.2} | {:.3} {:.3} | {:.3} {:.3} | {:.3} {:.3} | {:.2} {:.2}",
            TAU / omega(r, l_box),
            TAU / omega(r, l_sup),
            v[0].0,
            v[0].1,
            v[1].0,
            v[1].1,
            v[2].0,
            v[2].1,
            v[3].0,
            v[3].1
        );
    }
    let grid: Vec<f64> = (0..=450).map(|i| 0.5 + 0.01 * f64::from(i)).collect();
    let argmax = |f: &dyn Fn(f64) -> f64, lo: f64, hi: f64| {
        grid.iter().copied().filter(|&r| r >= lo && r <= hi).fold((0.0, f64::NEG_INFINITY), |b, r| {
            let v = f(r);
            if v > b.1 { (r, v) } else { b }
        })
    };
    // beam seas: the heave resonance at the same λ/L, the box's peak higher
    let (rb, pb) = argmax(&|r| both(r)[2].0, 0.5, 2.0);
    let (rs, ps) = argmax(&|r| both(r)[2].1, 0.5, 2.0);
    eprintln!("beam heave peak: box {pb:.3} at λ/L {rb:.2}, supply {ps:.3} at λ/L {rs:.2}");
    assert!((rb - rs).abs() <= 0.06, "the beam-sea heave resonances at λ/L {rb} and {rs}");
    assert!((1.27..=1.33).contains(&(pb / ps)), "box over supply at the beam-sea heave peak: {}", pb / ps);
    // head seas: the heave cancellation near λ = L in both
    let (rb, mb) = argmax(&|r| -both(r)[0].0, 0.8, 1.3);
    let (rs, ms) = argmax(&|r| -both(r)[0].1, 0.8, 1.3);
    eprintln!("head heave minimum: box {:.3} at λ/L {rb:.2}, supply {:.3} at λ/L {rs:.2}", -mb, -ms);
    assert!((0.9..=1.1).contains(&rb) && (0.85..=1.05).contains(&rs), "head-sea heave minima at λ/L {rb} and {rs}");
    // longer waves: heave within 0.12 m/m, pitch the box's 80–90 % of the ship's
    for &r in grid.iter().filter(|&&r| r >= 1.5) {
        let v = both(r);
        assert!((v[0].0 - v[0].1).abs() <= 0.12, "head heave at λ/L {r}: {:?}", v[0]);
        assert!((v[1].0 / v[1].1 - 0.87).abs() <= 0.07, "head pitch at λ/L {r}: {:?}", v[1]);
        assert!((v[2].0 - v[2].1).abs() <= 0.07, "beam heave at λ/L {r}: {:?}", v[2]);
    }
}

/// `format = "wamit-4"`, as the docs spell it, reads a WAMIT `.4` file (and `wamit4`, the
/// spelling that was once the only one, still does).
#[test]
fn a_wamit_file_is_read_under_the_docs_spelling() {
    let dir = tempfile::tempdir().unwrap();
    let raos = dir.path().join("barge.4");
    // PER BETA I MOD PHA RE IM: heave, roll and pitch in head and beam seas, two periods
    std::fs::write(
        &raos,
        "10.0 180.0 3 0.6 10.0 0 0\n10.0 180.0 4 0.0 0.0 0 0\n10.0 180.0 5 0.4 -95.0 0 0\n\
         20.0 180.0 3 0.95 0.0 0 0\n20.0 180.0 4 0.0 0.0 0 0\n20.0 180.0 5 0.2 -90.0 0 0\n\
         10.0 90.0 3 0.7 5.0 0 0\n10.0 90.0 4 1.0 80.0 0 0\n10.0 90.0 5 0.0 0.0 0 0\n\
         20.0 90.0 3 0.97 0.0 0 0\n20.0 90.0 4 0.6 85.0 0 0\n20.0 90.0 5 0.0 0.0 0 0\n",
    )
    .unwrap();
    let text = std::fs::read_to_string(common::root().join("studies/vessel_tms.toml")).unwrap();
    for spelling in ["wamit-4", "wamit4"] {
        let t = text.edit(
            "file = \"data/vessel/box100_rao.csv\"",
            &format!("file = {:?}\nformat = \"{spelling}\"\nwamit_length_m = 20.0", raos.to_str().unwrap()),
        );
        let s = heavecomp::study::parse(&common::root().join("studies/_wamit.toml"), &t);
        assert!(s.is_ok(), "{spelling}: {}", s.err().map(|e| e.to_string()).unwrap_or_default());
    }
}

/// The default table written as other programs and other units would write it: periods as
/// frequencies, heave in cm, rotations in rad, a WAMIT file read without its length; each is
/// refused with the figures and the likely slip. The same table as a spreadsheet writes it
/// (BOM, CRLF, quotes, `;` and decimal commas) and as WAMIT writes it (periods decreasing, D
/// exponents) reads as the original.
#[test]
fn tables_in_other_units_are_refused_and_tables_as_other_programs_write_them_are_read() {
    let dir = tempfile::tempdir().unwrap();
    let table = std::fs::read_to_string(common::root().join("studies/data/vessel/box100_rao.csv")).unwrap();
    let rows: Vec<Vec<String>> = table
        .lines()
        .filter(|l| !l.starts_with('#') && !l.starts_with("period_s"))
        .map(|l| l.split(',').map(String::from).collect())
        .collect();
    let header = "period_s,heading_deg,dof,amplitude,phase_deg";
    let write = |name: &str, text: String| {
        let p = dir.path().join(name);
        std::fs::write(&p, text).unwrap();
        p
    };
    let csv = |name: &str, f: &dyn Fn(&[String]) -> Vec<String>| {
        let body: Vec<String> = rows.iter().map(|r| f(r).join(",")).collect();
        write(name, format!("{header}\n{}\n", body.join("\n")))
    };
    let vessel_on = |file: &std::path::Path, extra: &str| {
        on_vessel(180.0, 38, 300.0)
            .edit("file = \"data/vessel/box100_rao.csv\"", &format!("file = {:?}{extra}", file.to_str().unwrap()))
    };
    let num = |s: &String| s.parse::<f64>().unwrap();
    // periods written as frequencies, rad/s
    let omega = csv("omega.csv", &|r| {
        let mut r = r.to_vec();
        r[0] = format!("{}", TAU / num(&r[0]));
        r
    });
    common::refused(
        "periods_as_omega",
        &vessel_on(&omega, ""),
        &["vessel.file", "the table's periods run from 0.15", "are they frequencies?", "as Hz"],
    );
    // heave in cm per metre of wave
    let cm = csv("cm.csv", &|r| {
        let mut r = r.to_vec();
        if r[2] == "heave" {
            r[3] = format!("{}", 100.0 * num(&r[3]));
        }
        r
    });
    common::refused(
        "heave_in_cm",
        &vessel_on(&cm, ""),
        &["vessel.file", "heave at the table's longest period, 40 s", "heave looks like cm per metre of wave"],
    );
    // rotations in rad/m where the CSV wants deg/m
    let rad = csv("rad.csv", &|r| {
        let mut r = r.to_vec();
        if ["roll", "pitch", "yaw"].contains(&r[2].as_str()) {
            r[3] = format!("{}", num(&r[3]).to_radians());
        }
        r
    });
    common::refused("rotations_in_rad", &vessel_on(&rad, ""), &["vessel.file", "the rotations look like rad/m"]);
    // headings in radians
    let rad_headings = csv("rad_headings.csv", &|r| {
        let mut r = r.to_vec();
        r[1] = format!("{}", num(&r[1]).to_radians());
        r
    });
    common::refused(
        "headings_in_rad",
        &vessel_on(&rad_headings, ""),
        &["vessel.wave_heading_deg", "are the table's headings in radians?"],
    );
    // WAMIT's .4 of the same table, rotations non-dimensional by a ULEN of 100 m, periods
    // decreasing as WAMIT often lists them, Fortran D exponents
    let dofs = ["surge", "sway", "heave", "roll", "pitch", "yaw"];
    let mut wamit_rows: Vec<(f64, f64, usize, f64, f64)> = rows
        .iter()
        .map(|r| {
            let i = dofs.iter().position(|d| *d == r[2]).unwrap() + 1;
            let a = if i >= 4 { num(&r[3]).to_radians() * 100.0 } else { num(&r[3]) };
            (num(&r[0]), num(&r[1]), i, a, num(&r[4]))
        })
        .collect();
    wamit_rows.sort_by(|a, b| b.0.total_cmp(&a.0));
    let wamit_text: Vec<String> = wamit_rows
        .iter()
        .map(|(t, h, i, a, p)| {
            format!("{} {h:.1} {i} {a:.8E} {p:.3} 0.0D+00 0.0D+00", format!("{t:.6E}").replace('E', "D"))
        })
        .collect();
    let wamit = write("box100.4", format!("{}\n", wamit_text.join("\n")));
    common::refused(
        "wamit_without_length",
        &vessel_on(&wamit, "\nformat = \"wamit-4\""),
        &["vessel.file", "`wamit_length_m` = 1 m", "they fit a ULEN of about 99 m"],
    );
    let as_wamit = study(&vessel_on(&wamit, "\nformat = \"wamit-4\"\nwamit_length_m = 100.0"));
    // as a spreadsheet in a decimal-comma locale writes it
    let sheet: Vec<String> = rows
        .iter()
        .map(|r| r.iter().map(|c| format!("\"{}\"", c.replace('.', ","))).collect::<Vec<_>>().join(";"))
        .collect();
    let sheet = write("sheet.csv", format!("\u{feff}{}\r\n{}\r\n", header.replace(',', ";"), sheet.join("\r\n")));
    let as_sheet = study(&vessel_on(&sheet, ""));
    let original = study(&on_vessel(180.0, 38, 300.0));
    let rao = |s: &heavecomp::study::Study, dof: Dof, w: f64| s.vessel.as_ref().unwrap().raos.rao(dof, w, 180.0);
    for w in [0.2, 0.5, 0.8, 1.2, 2.0] {
        for dof in [Dof::Heave, Dof::Pitch] {
            let (a, b, c) = (rao(&original, dof, w), rao(&as_sheet, dof, w), rao(&as_wamit, dof, w));
            assert!((a - b).norm() <= 1e-12 * a.norm().max(1e-9), "{dof:?} at {w}: sheet {b} against {a}");
            assert!((a - c).norm() <= 1e-6 * a.norm().max(1e-9), "{dof:?} at {w}: WAMIT {c} against {a}");
        }
    }
    // a table that ends at 10 s leaves a Tp 12 s sea's long waves out: the share is said
    let short = csv("short.csv", &|r| r.to_vec());
    let cut: String = std::fs::read_to_string(&short)
        .unwrap()
        .lines()
        .filter(|l| {
            l.starts_with("period_s")
                || l.split(',').next().and_then(|t| t.parse::<f64>().ok()).is_some_and(|t| t <= 10.0)
        })
        .map(|l| format!("{l}\n"))
        .collect();
    std::fs::write(&short, cut).unwrap();
    let s = study(&vessel_on(&short, "").edit("tp_s = 8.0", "tp_s = 12.0"));
    let w = s.warning_lines().join("\n");
    assert!(w.contains("of the sea's wave variance lies at periods longer than the table's longest, 10 s"), "{w}");
}
