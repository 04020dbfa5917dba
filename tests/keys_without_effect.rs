//! Keys without effect (issue 36): a key set where it cannot act is refused with the condition
//! it needs and what the study has, by the one mechanism of its `acts` declaration; inherited
//! through `based_on` it is a warning that says how to `drop` it; at its default it passes; the
//! study reference states every condition.

mod common;
use common::{Edit, refused};
use std::path::Path;

const VESSEL: &str = include_str!("../studies/vessel_tms.toml");

fn parse(text: &str) -> Result<heavecomp::study::Study, heavecomp::study::StudyError> {
    heavecomp::study::parse(&common::root().join("studies/x.toml"), text)
}

#[test]
fn a_key_where_it_cannot_act_is_refused_with_its_condition() {
    // spreading on a regular wave: the one wave would travel at a drawn heading
    let regular = VESSEL
        .edit(
            "kind = \"jonswap\"\nhs_m = 1.5\ntp_s = 8.0\ngamma = 3.3\ncomponents = 38",
            "kind = \"regular\"\namplitude_m = 1.0\nperiod_s = 8.0",
        )
        .edit("crane_base_m = [-30.0, -8.0, 6.0]", "crane_base_m = [-30.0, -8.0, 6.0]\nspreading_s = 8.0");
    refused(
        "spreading_regular",
        &regular,
        &[
            "`vessel.spreading_s`: has no effect",
            "acts only when `kind` is `rao-table` or `hull`, and `sea.kind` is `jonswap` or `pierson-moskowitz`",
            "`sea.kind` is `regular`",
        ],
    );
    // a notch width without a notch
    refused(
        "width_without_notch",
        &VESSEL.edit_once("tension_gain = 0.2", "tension_gain = 0.2\nnotch_width_hz = 1.0"),
        &[
            "`design[0](cylinder).controller.notch_width_hz`: has no effect",
            "`notch_hz` is set, or `notch_at_hydraulic_mode` is `true`",
            "`notch_hz` is unset, `notch_at_hydraulic_mode` is `false`",
        ],
    );
    // γ on a Pierson–Moskowitz sea (γ = 1 by definition)
    refused(
        "gamma_pm",
        &VESSEL.edit("kind = \"jonswap\"", "kind = \"pierson-moskowitz\"").edit("gamma = 3.3", "gamma = 2.0"),
        &["`sea.gamma`: has no effect", "`kind` is `jonswap`, and `kind` is `pierson-moskowitz`"],
    );
    // the tension loop's gain without the tension loop
    refused(
        "gain_without_tension",
        &VESSEL.edit_once("tension_feedback = true\n#", "tension_feedback = false\n#"),
        &["`design[0](cylinder).controller.tension_gain`", "`tension_feedback` is `true`"],
    );
    // a digital controller's setting on the continuous controller
    refused(
        "derivative_filter_continuous",
        &VESSEL.edit_once("kd_v_s_per_m = 0.3", "kd_v_s_per_m = 0.3\nderivative_filter_time_s = 0.05"),
        &["controller.derivative_filter_time_s", "`cycle_time_s` is above 0, and `cycle_time_s` is `0.0`"],
    );
}

#[test]
fn a_key_at_its_default_passes_and_an_inherited_one_warns_with_its_drop() {
    // the default says what holds anyway
    let s = parse(&VESSEL.edit_once("tension_gain = 0.2", "tension_gain = 0.2\nnotch_width_hz = 2.0")).unwrap();
    assert!(s.warnings.is_empty(), "{:?}", s.warning_lines());
    // a design based on the cylinder without the tension loop inherits its gain: a warning
    let twin =
        "\n[[design]]\nname = \"no-tension\"\nbased_on = \"cylinder\"\n[design.controller]\ntension_feedback = false\n";
    let text = VESSEL.replace("\n# The specification's figures", &format!("{twin}\n# The specification's figures"));
    let s = parse(&text).unwrap();
    let w = s.warning_lines().join("\n");
    assert!(
        w.contains("design[2](no-tension).controller.tension_gain")
            && w.contains("inherited through `based_on`")
            && w.contains("drop = [\"controller.tension_gain\"]"),
        "{w}"
    );
    // dropped as told: no warning
    let dropped =
        text.replace("based_on = \"cylinder\"\n", "based_on = \"cylinder\"\ndrop = [\"controller.tension_gain\"]\n");
    let s = parse(&dropped).unwrap();
    assert!(s.warnings.is_empty(), "{:?}", s.warning_lines());
    // set in the entry itself: refused
    let own = text.replace("tension_feedback = false\n", "tension_feedback = false\ntension_gain = 0.5\n");
    let e = parse(&own).unwrap_err().to_string();
    assert!(e.contains("design[2](no-tension).controller.tension_gain") && e.contains("has no effect"), "{e}");
}

#[test]
fn the_reference_states_every_condition() {
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_heavecomp")).arg("reference").output().unwrap();
    let r = String::from_utf8_lossy(&o.stdout);
    let tables = heavecomp::study::schema::all_tables();
    let declared: Vec<_> = tables.iter().flat_map(|t| t.params.iter().filter(|p| p.acts.is_some())).collect();
    assert!(declared.len() >= 40, "{} keys declare where they act", declared.len());
    for p in declared {
        let line = format!("*Acts only when {}.*", p.acts.unwrap());
        assert!(r.contains(&line), "{}: `{line}` not in the reference", p.key);
    }
    // the committed reference is the generated one
    let committed =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/study-reference.md")).unwrap();
    assert!(committed.contains("*Acts only when `tension_feedback` is `true`.*"));
}

/// A search variable whose key cannot act in the design it searches is refused at the
/// variable: the tension gain searched on a controller without the tension loop.
#[test]
fn a_variable_that_cannot_act_is_refused() {
    let text = std::fs::read_to_string(common::root().join("studies/optimise_quick.toml")).unwrap();
    let off = text.edit("tension_feedback = true", "tension_feedback = false").edit("tension_gain = 0.2\n", "");
    // as shipped, with the loop off, it loads
    parse(&off).unwrap_or_else(|e| panic!("{e}"));
    let searched = format!("{off}\n[[variable]]\nkey = \"controller.tension_gain\"\nmin = 0.1\nmax = 1.0\n");
    let e = parse(&searched).unwrap_err().to_string();
    assert!(
        e.contains("`variable[3].key`")
            && e.contains("`controller.tension_gain` in design `cylinder` has no effect")
            && e.contains("`tension_feedback` is `true`"),
        "{e}"
    );
    // with the loop on, the same variable loads
    let on = searched.replacen("tension_feedback = false", "tension_feedback = true", 1);
    parse(&on).unwrap_or_else(|e| panic!("{e}"));
}
