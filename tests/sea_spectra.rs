//! The wave spectra against independent reference values (tests/data/README.md).

mod common;
use heavecomp::sea::Spectrum;

#[test]
#[allow(clippy::needless_range_loop)]
fn jonswap_and_pm_match_the_reference_within_a_tenth_of_a_percent() {
    let (h, cols) = common::read_csv(&common::root().join("tests/data/spectra_hs2.5_tp8_gamma3.3.csv"));
    assert_eq!(h, ["w_rad_s", "S_jonswap_m2s_rad", "S_pm_m2s_rad"]);
    let j = Spectrum::Jonswap { hs_m: 2.5, tp_s: 8.0, gamma: 3.3 };
    let p = Spectrum::PiersonMoskowitz { hs_m: 2.5, tp_s: 8.0 };
    let peak_j = cols[1].iter().cloned().fold(0.0, f64::max);
    let mut checked = 0;
    for i in 0..cols[0].len() {
        let w = cols[0][i];
        for (s, reference) in [(&j, cols[1][i]), (&p, cols[2][i])] {
            let got = s.density(w);
            if reference > 1e-6 * peak_j {
                assert!((got - reference).abs() / reference < 1e-3, "ω = {w}: {got} vs {reference}");
                checked += 1;
            } else {
                assert!((got - reference).abs() < 1e-6 * peak_j);
            }
        }
    }
    assert!(checked > 400, "only {checked} points compared");
}

#[test]
fn spectrum_command_prints_the_same_numbers() {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_heavecomp"))
        .args(["spectrum", "--kind", "pm", "--hs-m", "2.5", "--tp-s", "8", "--omega-rad-s", "0.6,1.2"])
        .output()
        .unwrap();
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines[0], "omega_rad_s,s_m2s_per_rad");
    let p = Spectrum::PiersonMoskowitz { hs_m: 2.5, tp_s: 8.0 };
    for (line, w) in lines[1..].iter().zip([0.6, 1.2]) {
        let v: f64 = line.split(',').nth(1).unwrap().parse().unwrap();
        assert!((v - p.density(w)).abs() / p.density(w) < 1e-12);
    }
    // the program's own range check, not the argument parser: `--hs-m=-1` reaches it
    for bad in ["--hs-m=-1", "--hs-m=0", "--hs-m=NaN", "--hs-m=inf"] {
        let o = std::process::Command::new(env!("CARGO_BIN_EXE_heavecomp"))
            .args(["spectrum", "--kind", "jonswap", bad, "--tp-s", "8"])
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{bad}: {err}");
        assert!(err.contains("--hs-m") && err.contains("must be a positive wave height"), "{bad}: {err}");
        assert!(o.stdout.is_empty(), "{bad}: printed a spectrum");
    }
    // and the parser's own refusal of a flag-like value is a usage error, also 2
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_heavecomp"))
        .args(["spectrum", "--kind", "jonswap", "--hs-m", "-1", "--tp-s", "8"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("Usage"));
}
