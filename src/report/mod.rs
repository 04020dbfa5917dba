//! Reports: figures ([`plot`], [`figures`]) and the document each `run` writes,
//! `report.md` (tables, the PNG figures, every parameter of every design with its source, the
//! study file, the version and the seed) and a self-contained `report.html` (the SVG figures
//! inlined).

mod decision;
pub mod error;
pub mod figures;
mod legend;
mod numbers;
pub mod operability;
pub mod operation;
pub mod plot;
mod plot_heatmap;
pub mod power_unit;
pub mod site_design;
pub mod spectral;
pub mod tune;
pub mod uncertainty;
pub mod vessel;

use crate::optimise::Outcome;
use crate::output::write_atomic;
use crate::runs::Finished;
use crate::sizing::SizedDesign;
use crate::study::schema::ReferenceSource;
use crate::study::{Study, params};

use base64::Engine as _;
use error::ReportError;
use figures::Figure;
use numbers::{num, sig};
use std::fmt::Write as _;
use std::path::Path;

/// What the tasks of a run produced.
#[derive(Default)]
pub struct Parts<'a> {
    pub runs: Option<&'a [Finished]>,
    pub sized: Option<&'a [SizedDesign]>,
    pub sizing_text: Option<String>,
    /// The optimisation: one design's, or each of several designs'.
    pub optimised: Option<&'a [Outcome]>,
    /// The `inspect` figures, with the closed-loop modes.
    pub inspected: Option<&'a [crate::analysis::InspectFigures]>,
    /// The `sweep` task's sweeps.
    pub sweeps: Option<&'a [crate::runs::sweep::Sweep]>,
    /// The `operability` task's section.
    pub operability: Option<String>,
    /// The `operability` task's outcome (for the answer of a study with both kinds of design).
    pub operability_outcome: Option<&'a crate::operability::assess::Outcome>,
    /// The `tune` task's designs, with the study as given.
    pub tuned: Option<(&'a Study, &'a [crate::optimise::tune::TunedDesign])>,
    pub figures: Vec<Figure>,
}

/// The figures of the specification beside heavecomp's.
fn references(study: &Study, p: &Parts) -> String {
    if study.references.is_empty() {
        return String::new();
    }
    let mut s = String::from(
        "## Against the specification\n\n| quantity | design | case | specification | heavecomp | note |\n| --- | --- | --- | --- | --- | --- |\n",
    );
    for r in &study.references {
        let ours = match r.source {
            // the metric is a key path the study names: read it from the summary as written
            ReferenceSource::Run => p.runs.and_then(|runs| {
                runs.iter()
                    .find(|f| f.design == r.design && f.case == r.case)
                    .and_then(|f| crate::system::summary::json_path(&f.summary_json(), &r.metric))
            }),
            ReferenceSource::Sizing => p.sized.and_then(|sz| {
                let d = sz.iter().find(|d| d.design == r.design)?;
                let v = serde_json::to_value(crate::sizing::summary::SizingRecord::of(d)).ok()?;
                crate::system::summary::json_path(&v, &r.metric)
            }),
        };
        let ours = ours.map_or("not run".to_string(), |v| format!("{} {}", sig(v * r.scale, 4), r.unit));
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {} |",
            r.quantity,
            r.design,
            r.case.clone().unwrap_or_default(),
            r.report,
            ours.trim(),
            r.note
        );
    }
    s.push('\n');
    s
}

fn sweeps_section(sweeps: &[crate::runs::sweep::Sweep]) -> String {
    let mut s = String::from(
        "## Sweeps\n\nOne key set to each value in turn, everything else as the study says (`sweeps.csv`).\n\n",
    );
    for sw in sweeps {
        let _ = writeln!(
            s,
            "**{}**: design `{}` on case `{}`, `{}` against `{}`.\n\n| {} | {} |\n| --- | --- |",
            sw.name, sw.design, sw.case, sw.spec.metric_label, sw.key, sw.key, sw.spec.metric_label
        );
        for p in &sw.points {
            let m = match (p.metric, &p.reason) {
                (Some(m), _) => sig(m * sw.spec.metric_scale, 4),
                (None, r) => format!("**no result**: {}", r.clone().unwrap_or_default()),
            };
            let _ = writeln!(s, "| {} | {m} |", num(p.value));
        }
        s.push('\n');
    }
    s
}

fn runs_table(runs: &[Finished]) -> String {
    let mut s = String::from(
        "## Runs\n\nCompensation is 1 − σ(load motion)/σ(crane-tip heave), the figure suppliers quote (90–98 % for active heave compensation in service).\n\n| design | case | stable | load error min / max / RMS (mm) | tip error min / max / RMS (mm) | compensation, load / tip (%) | pump energy (kWh) | mean pump power (kW) | peak pressure (bar) | peak pump flow (L/min) |\n| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n",
    );
    for f in runs {
        let r = &f.result;
        let sm = &r.summary;
        let three = |e: Option<crate::system::stats::Extremes>| match e {
            // millimetres to three significant digits, one format for the whole column
            Some(e) => format!("{} / {} / {}", sig(e.min * 1e3, 3), sig(e.max * 1e3, 3), sig(e.rms * 1e3, 3)),
            None => "– / – / –".into(),
        };
        let h = sm.heave();
        let comp = h.map_or("– / –".into(), |h| {
            format!("{:.1} / {:.1}", h.compensation.load_percent, h.compensation.tip_percent)
        });
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
            f.design,
            match (&f.case, &f.sea) {
                (Some(c), Some(sea)) => format!("{c} ({sea})"),
                (c, _) => c.clone().unwrap_or_default(),
            },
            if r.stable {
                "yes".to_string()
            } else {
                format!("**no**: {}", r.reason.as_ref().map(ToString::to_string).unwrap_or_default())
            },
            three(h.map(|h| h.load_error_m)),
            three(h.map(|h| h.tip_error_m)),
            comp,
            sig(sm.pump_energy_kwh, 4),
            sig(sm.mean_pump_power_kw, 4),
            sig(sm.peak_pressure_bar(), 4),
            sig(sm.peak_flow_lpm(), 4),
        );
    }
    s.push('\n');
    s
}

fn optimise_section(o: &Outcome) -> String {
    let mut s = String::from("## Optimisation\n\n");
    let on_site = o.rows.iter().any(|r| r.eval.metrics.is_some_and(|m| m.site.is_some()));
    let each = if on_site {
        "each judged on the site's record in the frequency domain".to_string()
    } else {
        format!("{} runs each", o.runs_per_evaluation)
    };
    let _ = writeln!(
        s,
        "{} candidates, {each}; Pareto front of {} candidates (`pareto.csv`); every candidate in `evaluations.csv`.\n",
        o.rows.len(),
        o.pareto.len()
    );
    if on_site {
        s.push_str("| | least operability | feasible | pump energy per operating hour (kWh/h) | site operability (screening) | installed power (kW) | peak pressure (bar) | (5.4) margin | least closed-loop damping ratio | variables |\n| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n");
    } else {
        s.push_str("| | load-error limit (m) | feasible | pump energy (kWh) | load error (m) | installed power (kW) | peak pressure (bar) | (5.4) margin | least closed-loop damping ratio | variables |\n| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n");
    }
    let line = |s: &mut String, what: String, lim: Option<f64>, feas: &str, i: usize| {
        let r = &o.rows[i];
        let vars: Vec<String> =
            o.variable_keys.iter().zip(&r.eval.x).map(|(k, v)| format!("{k} = {}", sig(*v, 4))).collect();
        if let Some(m) = r.eval.metrics {
            let _ = writeln!(
                s,
                "| {what} | {} | {feas} | {} | {} | {} | {} | {} | {} | {} |",
                lim.map_or("–".into(), |l| if on_site { format!("{:.1} %", 100.0 * l) } else { sig(l, 4) }),
                sig(m.pump_energy_kwh, 4),
                m.site.map_or_else(|| sig(m.load_error_m, 4), |x| format!("{:.1} %", 100.0 * x.operability)),
                sig(m.installed_power_kw, 4),
                sig(m.peak_pressure_bar, 4),
                sig(m.stability_margin, 3),
                sig(m.loop_damping_ratio, 3),
                vars.join(", ")
            );
        }
    };
    if !o.rows.is_empty() {
        line(&mut s, "start".into(), None, "", 0);
    }
    for l in &o.levels {
        if let Some(b) = l.best {
            line(
                &mut s,
                format!("level {}", l.level.index),
                l.level.limit_m.or(l.level.min_operability),
                if l.feasible { "yes" } else { "**no**" },
                b,
            );
        }
    }
    s.push('\n');
    if !o.site_verification.is_empty() {
        s.push_str(&site_section(o));
    }
    if let Some(v) = &o.validation {
        s.push_str(&uncertainty::validation_section(v, &o.variable_keys));
    }
    s
}

/// A site search's returned designs, verified by the `hybrid` method beside the screening.
fn site_section(o: &Outcome) -> String {
    let mut s = String::from(
        "### Verified on the site

Every candidate was judged on the site's record in the frequency domain (the screening), by the hours in cells it passes and can decide alone (a cell near a limit or outside the linearisation's validity counts as lost: \"of which sure\"); the start design, each level's best and points of the Pareto front of operability against energy were then judged by the `hybrid` method, the time domain deciding the cells the screening cannot (`site_verification.csv`). The verified operability is the figure to use; the energy per operating hour is the screening's (the operable cells' mean pump power weighted by their hours).\n\n| design | case | verified operability | screening | of which sure | energy per operating hour (kWh/h) | installed power (kW) | time-domain units | variables |\n| --- | --- | --- | --- | --- | --- | --- | --- | --- |\n",
    );
    for v in &o.site_verification {
        let r = &o.rows[v.evaluation];
        let vars: Vec<String> =
            o.variable_keys.iter().zip(&r.eval.x).map(|(k, x)| format!("{k} = {}", sig(*x, 4))).collect();
        for c in &v.verified.cases {
            let energy = r.eval.site_cases.iter().find(|k| k.case == c.case).map(|k| k.energy_per_operating_hour_kwh);
            let _ = writeln!(
                s,
                "| {} (evaluation {}) | {} | {:.1} % | {:.1} % | {:.1} % | {} | {} | {} of {} | {} |",
                v.label,
                v.evaluation,
                c.case,
                100.0 * c.operability,
                100.0 * c.screening_operability,
                100.0 * c.sure_operability,
                energy.map_or("–".into(), |e| sig(e, 4)),
                r.eval.metrics.map_or("–".into(), |m| sig(m.installed_power_kw, 4)),
                v.verified.time_domain_runs,
                v.verified.units,
                vars.join(", ")
            );
        }
    }
    s.push('\n');
    s
}

/// The closed-loop modes of every design × case: the least-damped mode and the (5.4) margin.
fn modes_section(inspected: &[crate::analysis::InspectFigures]) -> String {
    let digital = inspected.iter().any(|e| e.continuous_loop_modes.is_some());
    let mut s = String::from(
        "## Closed-loop modes\n\nThe whole loop (controller, valve, actuator, cable, load, accumulator) linearised at rest, against the valve–actuator criterion (5.4) alone; every mode is in `inspect.json`.",
    );
    if digital {
        s.push_str(" A digital controller's loop is the one-cycle map (the sampling, the hold, the filters, the notch and the computation delay; its modes s = ln μ / T), beside the modes of its law run continuously on exact signals.");
    }
    s.push_str("\n\n| design | case | least-damped mode (Hz) | damping ratio | dominant states | linearly stable | (5.4) margin 2ζ_hω_h/K_v |");
    s.push_str(if digital {
        " continuous law: least-damped mode (Hz), damping ratio |\n| --- | --- | --- | --- | --- | --- | --- | --- |\n"
    } else {
        "\n| --- | --- | --- | --- | --- | --- | --- |\n"
    });
    for e in inspected {
        let Some(m) = e.loop_modes.least_damped() else { continue };
        let states: Vec<String> =
            m.dominant_states.iter().map(|p| format!("{} ({:.0} %)", p.state, 100.0 * p.share)).collect();
        let _ = write!(
            s,
            "| {} | {} | {} | {} | {} | {} | {} |",
            e.design,
            e.case,
            sig(m.frequency_hz, 3),
            sig(m.damping_ratio, 3),
            states.join(", "),
            if e.loop_modes.stable { "yes" } else { "**no**" },
            sig(e.stability_margin(), 3)
        );
        if digital {
            match e.continuous_loop_modes.as_ref().and_then(|c| c.least_damped()) {
                Some(c) => {
                    let _ = write!(s, " {}, {} |", sig(c.frequency_hz, 3), sig(c.damping_ratio, 3));
                }
                None => s.push_str(" – |"),
            }
        }
        s.push('\n');
    }
    s.push('\n');
    s
}

/// Every parameter of every design: value, unit and whether the study file or the default set it.
fn parameters(study: &Study) -> String {
    let tables = crate::study::schema::all_tables();
    let mut s = String::from("## Designs: every parameter and its source\n\n");
    let designs = study.document.get("design").and_then(|a| a.as_array()).cloned().unwrap_or_default();
    for d in &designs {
        let name = d.get("name").and_then(|n| n.as_str()).unwrap_or("?");
        let _ = writeln!(s, "### `{name}`\n\n| table | key | value | unit | source |\n| --- | --- | --- | --- | --- |");
        for t in tables.iter().filter(|t| t.table.starts_with("design")) {
            let sub = t.table.strip_prefix("design.");
            let here = match sub {
                None => Some(d),
                Some(k) => d.get(k),
            };
            // a pumped supply's pumps are listed with their defaults when the file gives none
            let pumped =
                d.get("supply").and_then(|s| s.get("kind")).and_then(|k| k.as_str()).is_some_and(|k| k != "ideal");
            if sub.is_some() && here.is_none() && !(pumped && sub == Some("pump")) {
                continue;
            }
            for p in t.params {
                // the ideal supply is the report's: its `kind` shows only when the file gives it
                if sub == Some("supply") && p.key == "kind" && here.and_then(|h| h.get("kind")).is_none() {
                    continue;
                }
                let (val, src) = match here.and_then(|h| h.get(p.key)) {
                    Some(v) => (v.to_string(), "study file"),
                    None => match p.default {
                        None => ("–".to_string(), "required"),
                        Some("None") => ("unset".to_string(), "default"),
                        Some(x) => (params::pretty_default(x), "default"),
                    },
                };
                let _ =
                    writeln!(s, "| `{}` | `{}` | {} | {} | {} |", t.table, p.key, val.replace('|', "\\|"), p.unit, src);
            }
        }
        s.push('\n');
    }
    s
}

/// Writes `report.md` and `report.html` into `out`.
pub fn write(out: &Path, study: &Study, p: &Parts) -> Result<Vec<String>, ReportError> {
    let file = study.given_path();
    let mut md = format!("# {}\n\n{}\n\n", study.meta.name, study.meta.description);
    let _ = writeln!(
        md,
        "heavecomp {} · study file `{file}` · tasks {} · seed {} · regenerate with `heavecomp run {file}`\n",
        env!("CARGO_PKG_VERSION"),
        serde_json::to_string(&study.meta.tasks).unwrap_or_default(),
        study.simulation.seed
    );
    if !study.warnings.is_empty() {
        md.push_str("## Warnings\n\nThe study runs, but these values lie outside their typical range or combine in a way that is almost certainly not meant (docs/checks.md):\n\n");
        for w in &study.warnings {
            let _ = writeln!(md, "- `{}`: {}", w.key, w.message);
        }
        md.push('\n');
    }
    if let Some(answer) = p.operability_outcome.and_then(|o| decision::paragraph(study, o, p.runs)) {
        md.push_str(&answer);
    }
    md.push_str(&references(study, p));
    if let Some(runs) = p.runs {
        md.push_str(&runs_table(runs));
        md.push_str(&uncertainty::section(runs));
        md.push_str(&power_unit::section(runs));
        md.push_str(&operation::section(runs));
        let designs: std::collections::BTreeSet<&str> =
            runs.iter().filter(|f| f.case.is_some()).map(|f| f.design.as_str()).collect();
        if designs.len() > 1 || runs.iter().any(|f| f.sea.is_some()) {
            md.push_str(&compare_text(runs));
        }
    }
    if let Some(i) = p.inspected {
        md.push_str(&modes_section(i));
    }
    if let Some(t) = &p.sizing_text {
        md.push_str("## Sizing\n\nThe classical dimensioning with each quantity's equation, the convex sizing with its active constraints and sensitivities (`sizing.json`, `sized_study.toml`).\n\n```text\n");
        md.push_str(t);
        md.push_str("```\n\n");
    }
    if let Some((given, t)) = p.tuned {
        md.push_str(&tune::section(given, t));
    }
    match p.optimised {
        Some([o]) => md.push_str(&optimise_section(o)),
        Some(several) => md.push_str(&site_design::section(study, several)),
        None => {}
    }
    if let Some(sw) = p.sweeps {
        md.push_str(&sweeps_section(sw));
    }
    if let Some(o) = &p.operability {
        md.push_str(o);
    }
    if !p.figures.is_empty() {
        md.push_str("## Figures\n\n");
        for f in &p.figures {
            let png = f.stem.with_extension("png");
            let svg = f.stem.with_extension("svg");
            let _ = writeln!(md, "![{}]({})\n\n*{}* ([SVG]({}))\n", f.caption, png.display(), f.caption, svg.display());
        }
    }
    md.push_str(&parameters(study));
    // the study as it was read, up to 100 000 characters (the file itself holds the rest)
    const MAX_SOURCE: usize = 100_000;
    let source = study.source.trim_end();
    let shown = match source.char_indices().nth(MAX_SOURCE) {
        None => source.to_string(),
        Some((k, _)) => format!(
            "{}\n# … cut here: the study has {} characters; see {}",
            &source[..k],
            source.chars().count(),
            study.file_name()
        ),
    };
    let _ = write!(md, "## The study file\n\n```toml\n{shown}\n```\n");
    write_atomic(&out.join("report.md"), md.as_bytes())?;
    let html = html(out, &study.meta.name, &md)?;
    write_atomic(&out.join("report.html"), html.as_bytes())?;
    Ok(vec![format!("report: {}", out.join("report.md").display())])
}

/// The Markdown as one HTML file with the PNG figures inlined as data URIs.
fn html(out: &Path, title: &str, md: &str) -> Result<String, ReportError> {
    use pulldown_cmark::{Event, Options, Parser, Tag};
    let mut events = Vec::new();
    for ev in Parser::new_ext(md, Options::ENABLE_TABLES) {
        match ev {
            Event::Start(Tag::Image { link_type, dest_url, title, id }) => {
                // the page shows the SVG beside each PNG: sharper, and a third of the bytes
                let path = out.join(dest_url.as_ref()).with_extension("svg");
                let bytes = std::fs::read(&path).map_err(|e| ReportError::Read { file: path.clone(), source: e })?;
                let uri =
                    format!("data:image/svg+xml;base64,{}", base64::engine::general_purpose::STANDARD.encode(bytes));
                events.push(Event::Start(Tag::Image { link_type, dest_url: uri.into(), title, id }));
            }
            e => events.push(e),
        }
    }
    let mut body = String::new();
    pulldown_cmark::html::push_html(&mut body, events.into_iter());
    let esc = title.replace('&', "&amp;").replace('<', "&lt;");
    Ok(format!(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>{esc}</title>\n<style>\nbody {{ font-family: sans-serif; max-width: 1100px; margin: 2em auto; padding: 0 1em; line-height: 1.4; }}\ntable {{ border-collapse: collapse; margin: 1em 0; font-size: 0.9em; }}\nth, td {{ border: 1px solid #bbb; padding: 0.25em 0.5em; }}\nth {{ background: #eee; }}\nimg {{ max-width: 100%; }}\npre {{ background: #f6f6f6; padding: 0.8em; overflow-x: auto; font-size: 0.85em; }}\n</style>\n</head>\n<body>\n{body}</body>\n</html>\n"
    ))
}

/// Side-by-side table of every design on every case, with the relative differences the
/// specification quotes ("translational uses 14 % less energy than rotational on load case 1").
pub fn compare_text(runs: &[Finished]) -> String {
    let means = crate::runs::case_means(runs);
    let scattered = runs.iter().any(|f| f.sea.is_some());
    let mut s = String::from("## Comparison\n\n");
    if scattered {
        s.push_str(
            "Each figure is the mean over the seas of `[scatter]` (power, pressure and stroke: the largest).\n\n",
        );
    }
    s.push_str(&means_table(&means));
    s.push_str(&uncertainty::ranking_lines(runs));
    let rel = |a: f64, b: f64, more: &str, less: &str| relative(a, b, more, less);
    let mut cases: Vec<&str> = Vec::new();
    for m in &means {
        if !cases.contains(&m.case) {
            cases.push(m.case);
        }
    }
    for c in &cases {
        let on: Vec<&crate::runs::CaseMean> = means.iter().filter(|m| m.case == *c).collect();
        for (i, a) in on.iter().enumerate() {
            for b in &on[i + 1..] {
                let _ = writeln!(
                    s,
                    "- On `{c}`, `{}` uses {} pump energy than `{}`; its load-error RMS is {} and its installed pump power {}.",
                    a.design,
                    rel(a.pump_energy_kwh, b.pump_energy_kwh, "more", "less"),
                    b.design,
                    rel(a.load_error_rms_m, b.load_error_rms_m, "higher", "lower"),
                    rel(a.peak_pump_power_kw, b.peak_pump_power_kw, "higher", "lower"),
                );
            }
        }
    }
    s.push('\n');
    s
}

/// `a` against `b` in words: "12.5 % more", or from tenfold on "255× more" (not "25383.3 %").
fn relative(a: f64, b: f64, more: &str, less: &str) -> String {
    let r = a / b;
    if !r.is_finite() {
        return "not comparable".into();
    }
    if r >= 10.0 {
        format!("{}× {more}", sig(r, 3))
    } else if r <= 0.1 {
        format!("{}× {less}", sig(1.0 / r, 3))
    } else if r >= 1.0 {
        format!("{:.1} % {more}", (r - 1.0) * 100.0)
    } else {
        format!("{:.1} % {less}", (1.0 - r) * 100.0)
    }
}

/// The comparison table of `means`, case by case.
fn means_table(means: &[crate::runs::CaseMean]) -> String {
    let mut s = String::from(
        "| case | design | load error peak (mm) | load error RMS (mm) | tip error RMS (mm) | pump energy (kWh) | installed pump power (kW) | peak pressure (bar) | stroke used (m) |\n| --- | --- | --- | --- | --- | --- | --- | --- | --- |\n",
    );
    let mut cases: Vec<&str> = Vec::new();
    for m in means {
        if !cases.contains(&m.case) {
            cases.push(m.case);
        }
    }
    for c in &cases {
        for m in means.iter().filter(|m| m.case == *c) {
            let _ = writeln!(
                s,
                "| {c} | {} | {} | {} | {} | {} | {} | {} | {} |",
                m.design,
                sig(m.load_error_peak_m * 1e3, 3),
                sig(m.load_error_rms_m * 1e3, 3),
                sig(m.tip_error_rms_m * 1e3, 3),
                sig(m.pump_energy_kwh, 4),
                sig(m.peak_pump_power_kw, 4),
                sig(m.peak_pressure_bar, 4),
                m.stroke_used_m.map_or("–".into(), |x| sig(x, 3)),
            );
        }
    }
    s.push('\n');
    s
}

/// `compare.csv`: one row per design × case with the columns of the comparison table (units in
/// the names), for pandas or Excel.
pub fn compare_csv(runs: &[Finished]) -> Vec<u8> {
    let f = crate::output::format_number;
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record([
        "case",
        "design",
        "stable",
        "load_error_peak_mm",
        "load_error_rms_mm",
        "tip_error_rms_mm",
        "pump_energy_kwh",
        "installed_pump_power_kw",
        "peak_pressure_bar",
        "stroke_used_m",
    ])
    .expect("in-memory");
    for m in crate::runs::case_means(runs) {
        w.write_record([
            m.case.to_string(),
            m.design.to_string(),
            m.stable.to_string(),
            f(m.load_error_peak_m * 1e3),
            f(m.load_error_rms_m * 1e3),
            f(m.tip_error_rms_m * 1e3),
            f(m.pump_energy_kwh),
            f(m.peak_pump_power_kw),
            f(m.peak_pressure_bar),
            m.stroke_used_m.map(f).unwrap_or_default(),
        ])
        .expect("in-memory");
    }
    w.into_inner().expect("in-memory")
}
/// Checks every `[[reference]]` metric against what its source writes, before any work: the
/// figures of a run of its design, or the design's sizing record (the sizing is cheap).
pub fn check_references(study: &Study) -> Result<(), ReportError> {
    use crate::system::SystemKind;
    use crate::system::summary::{RunSummary, number_paths};
    let mut sized: Option<Vec<crate::sizing::SizedDesign>> = None;
    for (i, r) in study.references.iter().enumerate() {
        let Some(d) = study.design(&r.design) else { continue }; // named at load
        let paths = match r.source {
            ReferenceSource::Run => {
                let kind = match d.head.kind {
                    crate::study::schema::DesignKind::Translational => SystemKind::Translational,
                    crate::study::schema::DesignKind::Rotational => SystemKind::Rotational,
                };
                number_paths(&RunSummary::heave_template(kind, d.accumulator.is_some()).to_value())
            }
            ReferenceSource::Sizing => {
                if sized.is_none() {
                    sized = Some(crate::sizing::size_study(study)?);
                }
                let sd = sized.as_ref().unwrap().iter().find(|s| s.design == r.design);
                let v = sd.map(|sd| serde_json::to_value(crate::sizing::summary::SizingRecord::of(sd)).expect("plain"));
                v.map(|v| number_paths(&v)).unwrap_or_default()
            }
        };
        if !paths.contains(&r.metric) {
            let mut list = paths.clone();
            list.sort();
            return Err(ReportError::Reference {
                file: study.path.clone(),
                index: i,
                metric: r.metric.clone(),
                source_name: match r.source {
                    ReferenceSource::Run => "run's summary.json",
                    ReferenceSource::Sizing => "design's sizing.json record",
                },
                known: list.iter().map(|p| format!("`{p}`")).collect::<Vec<_>>().join(", "),
            });
        }
    }
    Ok(())
}
