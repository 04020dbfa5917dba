//! The figures of each output: time series of a run (figures 9/10, 13/14, 19/20, 23–27, 31–35
//! of the specification), the accumulator gas against stroke (figure 17), the wave spectrum with
//! the realisation's components, an optimisation's Pareto front and convergence, and the
//! comparison bars.

use super::plot::{Mark, Panel, Series, save};
use crate::analysis::frequency::{BodePoint, db, phase_deg, transfer_function};
use crate::crane::tip_table::TipTable;
use crate::optimise::Outcome;
use crate::optimise::evaluate::Status;
use crate::runs::Finished;
use crate::sea::Harmonics;
use crate::study::Study;
use crate::system::HeaveFigures;
use std::path::{Path, PathBuf};

/// A written figure: file stem relative to the report folder, and its caption.
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    pub stem: PathBuf,
    pub caption: String,
}

fn has(f: &Finished, c: &str) -> bool {
    f.result.columns.contains(&c)
}

/// The figures of one run, written next to its CSV.
pub fn run_figures(out: &Path, f: &Finished, tip: Option<&TipTable>) -> Result<Vec<Figure>, String> {
    let dir = f.folder();
    let t = f.result.column("time_s");
    let col = |c: &str| f.result.column(c);
    let name = match &f.case {
        Some(c) => format!("{} on {c}", f.design),
        None => f.design.clone(),
    };
    let mut figs = Vec::new();
    let mut put = |stem: &str, caption: String, panels: Vec<Panel>| -> Result<(), String> {
        let rel = dir.join(stem);
        save(&out.join(&rel), &panels)?;
        figs.push(Figure { stem: rel, caption });
        Ok(())
    };
    if has(f, "load_error_m") {
        let mut vel = Vec::new();
        if let Some(tip) = tip {
            vel.push(Series::line("crane tip", t.clone(), t.iter().map(|&s| tip.at(s).v_m_s).collect()));
        }
        let mut panels = vec![Panel::new(
            &format!("Heave motion, {name}"),
            "time (s)",
            "position (m)",
            vec![
                Series::line("MRU heave", t.clone(), col("heave_m")),
                Series::line("crane tip", t.clone(), col("tip_position_m")),
            ],
        )];
        if !vel.is_empty() {
            panels.push(Panel::new("Crane-tip heave velocity", "time (s)", "velocity (m/s)", vel));
        }
        put(
            "heave",
            format!("Heave at the MRU and the crane tip, and the tip velocity ({name}); figures 23 and 31"),
            panels,
        )?;
        put(
            "errors",
            format!("Crane-tip and load position errors ({name}); figures 19/20, 24, 27, 32–35"),
            vec![
                Panel::new(
                    "Crane-tip error",
                    "time (s)",
                    "error (m)",
                    vec![Series::line("tip error", t.clone(), col("tip_error_m"))],
                ),
                Panel::new(
                    "Load error",
                    "time (s)",
                    "error (m)",
                    vec![Series::line("load error", t.clone(), col("load_error_m"))],
                ),
            ],
        )?;
        let mut cum = Vec::with_capacity(t.len());
        let p = col("pump_power_kw");
        let mut e = 0.0;
        for k in 0..t.len() {
            if k > 0 {
                e += 0.5 * (p[k] + p[k - 1]) * (t[k] - t[k - 1]) / 3600.0; // kW·s → kWh
            }
            cum.push(e);
        }
        put(
            "power",
            format!("Pump shaft power and cumulative pump energy ({name})"),
            vec![
                Panel::new("Pump power", "time (s)", "power (kW)", vec![Series::line("pump", t.clone(), p)]),
                Panel::new(
                    "Cumulative pump energy",
                    "time (s)",
                    "energy (kWh)",
                    vec![Series::line("pump", t.clone(), cum)],
                ),
            ],
        )?;
    }
    if has(f, "p1_bar") {
        put(
            "hydraulics",
            format!("Chamber pressures and valve flows ({name}); figures 9/10, 13/14, 25/26"),
            vec![
                Panel::new(
                    "Chamber pressures (absolute)",
                    "time (s)",
                    "pressure (bar)",
                    vec![Series::line("p1", t.clone(), col("p1_bar")), Series::line("p2", t.clone(), col("p2_bar"))],
                ),
                Panel::new(
                    "Valve flows into the chambers",
                    "time (s)",
                    "flow (L/min)",
                    vec![Series::line("q1", t.clone(), col("q1_lpm")), Series::line("q2", t.clone(), col("q2_lpm"))],
                ),
            ],
        )?;
    }
    if has(f, "gas_pressure_bar") && has(f, "piston_position_m") {
        let x = col("piston_position_m");
        put(
            "accumulator",
            format!("Accumulator gas pressure and temperature against the piston position ({name}); figure 17"),
            vec![
                Panel::new(
                    "Gas pressure",
                    "piston position (m)",
                    "pressure (bar)",
                    vec![Series::line("N₂", x.clone(), col("gas_pressure_bar")).with(Mark::Points)],
                ),
                Panel::new(
                    "Gas temperature",
                    "piston position (m)",
                    "temperature (K)",
                    vec![Series::line("N₂", x, col("gas_temperature_k")).with(Mark::Points)],
                ),
            ],
        )?;
    }
    if has(f, "shaft_speed_rad_s") {
        put(
            "response",
            format!("Rig response ({name})"),
            vec![Panel::new(
                "Shaft speed",
                "time (s)",
                "speed (rad/s)",
                vec![Series::line("ω", t.clone(), col("shaft_speed_rad_s"))],
            )],
        )?;
    }
    Ok(figs)
}

/// The study's wave spectrum with the components of its realisation, as the density each
/// component stands for, a²/(2Δω) (1.31).
pub fn spectrum_figure(out: &Path, study: &Study) -> Result<Option<Figure>, String> {
    let Some(sea) = &study.sea else { return Ok(None) };
    let Some((s, lo, hi)) = crate::study::build::sea_spectrum(sea) else { return Ok(None) };
    let (hs, tp) = (sea.hs_m.unwrap_or(1.0), sea.tp_s.unwrap_or(8.0));
    let n = sea.components as usize;
    let h = Harmonics::from_spectrum(&s, n, lo, hi, 1.0, study.simulation.seed);
    let dw = (hi - lo) / n as f64;
    let w: Vec<f64> = (0..=400).map(|k| lo + (hi - lo) * k as f64 / 400.0).collect();
    let dens: Vec<f64> = w.iter().map(|&x| s.density(x)).collect();
    let comp: Vec<f64> = h.amplitude.iter().map(|a| a * a / (2.0 * dw)).collect();
    let stem = PathBuf::from("spectrum");
    save(
        &out.join(&stem),
        &[Panel::new(
            &format!("Wave spectrum, Hs {hs} m, Tp {tp} s ({n} components, seed {})", study.simulation.seed),
            "ω (rad/s)",
            "S(ω) (m²·s/rad)",
            vec![
                Series::line("spectrum", w, dens),
                Series::line("components a²/(2Δω)", h.omega_rad_s.clone(), comp).with(Mark::Points),
            ],
        )],
    )?;
    Ok(Some(Figure {
        stem,
        caption: format!("The {:?} spectrum and the {n} components of the realisation (1.31)", sea.kind),
    }))
}

/// Pareto front and convergence of an optimisation.
pub fn optimise_figures(out: &Path, o: &Outcome) -> Result<Vec<Figure>, String> {
    let front: Vec<_> = o.pareto.iter().filter_map(|&i| o.rows[i].eval.metrics).collect();
    let start = o.rows.first().and_then(|r| r.eval.metrics);
    // the window: twice the largest load error and 1.5 × the largest energy of the front and the
    // start; candidates beyond it stay in evaluations.csv
    let (mut ex, mut ey) = (0.0f64, 0.0f64);
    for m in front.iter().chain(start.iter()) {
        ex = ex.max(m.load_error_m);
        ey = ey.max(m.pump_energy_kwh);
    }
    let ok: Vec<_> = o
        .rows
        .iter()
        .filter(|r| r.eval.status == Status::Ok)
        .filter_map(|r| r.eval.metrics)
        .filter(|m| m.load_error_m <= 2.0 * ex && m.pump_energy_kwh <= 1.5 * ey)
        .collect();
    let all = Series::line(
        "feasible candidates",
        ok.iter().map(|m| m.load_error_m * 1e3).collect(),
        ok.iter().map(|m| m.pump_energy_kwh).collect(),
    )
    .with(Mark::Points);
    let fr = Series::line(
        "Pareto front",
        front.iter().map(|m| m.load_error_m * 1e3).collect(),
        front.iter().map(|m| m.pump_energy_kwh).collect(),
    )
    .with(Mark::LinePoints);
    let mut series = vec![all, fr];
    if let Some(m) = o.rows.first().and_then(|r| r.eval.metrics) {
        series
            .push(Series::line("start design", vec![m.load_error_m * 1e3], vec![m.pump_energy_kwh]).with(Mark::Points));
    }
    let bests: Vec<_> =
        o.levels.iter().filter_map(|l| l.best.filter(|_| l.feasible)).filter_map(|b| o.rows[b].eval.metrics).collect();
    series.push(
        Series::line(
            "best per level",
            bests.iter().map(|m| m.load_error_m * 1e3).collect(),
            bests.iter().map(|m| m.pump_energy_kwh).collect(),
        )
        .with(Mark::Points),
    );
    save(
        &out.join("pareto"),
        &[Panel::new("Load error against pump energy", "load error (mm)", "pump energy per run (kWh)", series)],
    )?;
    let mut conv = Vec::new();
    for l in &o.levels {
        let pts: Vec<_> = o.convergence.iter().filter(|p| p.level == l.level.index).collect();
        conv.push(
            Series::line(
                &format!("level {}", l.level.index),
                pts.iter().map(|p| p.evaluations as f64).collect(),
                pts.iter().map(|p| p.best_cost).collect(),
            )
            .with(Mark::LinePoints),
        );
    }
    save(
        &out.join("convergence"),
        &[Panel::new("Convergence: best penalised objective", "evaluations", "objective (start design = 1)", conv)],
    )?;
    Ok(vec![
        Figure {
            stem: "pareto".into(),
            caption: "The feasible candidates near the front (up to twice its load error and 1.5 × its energy; all are in evaluations.csv), the Pareto front, the start and the best of each level".into(),
        },
        Figure {
            stem: "convergence".into(),
            caption: "Best penalised objective against evaluations, per level (swarm, then Nelder–Mead)".into(),
        },
    ])
}

/// Grouped bars of the comparison: one group per case, one bar per design.
pub fn compare_figure(out: &Path, runs: &[Finished]) -> Result<Option<Figure>, String> {
    let mut designs: Vec<String> = Vec::new();
    let mut cases: Vec<String> = Vec::new();
    for r in runs.iter().filter(|r| r.case.is_some() && r.heave().is_some()) {
        if !designs.contains(&r.design) {
            designs.push(r.design.clone());
        }
        let c = r.case.clone().unwrap();
        if !cases.contains(&c) {
            cases.push(c);
        }
    }
    if designs.len() < 2 {
        return Ok(None);
    }
    let get = |d: &str, c: &str, value: fn(&HeaveFigures, &Finished) -> f64| {
        runs.iter()
            .find(|r| r.design == d && r.case.as_deref() == Some(c))
            .filter(|r| r.result.stable)
            .and_then(|r| r.heave().map(|h| value(h, r)))
            .unwrap_or(f64::NAN)
    };
    let groups = |value: fn(&HeaveFigures, &Finished) -> f64| {
        designs.iter().map(|d| (d.clone(), cases.iter().map(|c| get(d, c, value)).collect())).collect()
    };
    save(
        &out.join("compare"),
        &[
            Panel::bars(
                "Pump energy per run",
                "energy (kWh)",
                cases.clone(),
                groups(|_, r| r.result.summary.pump_energy_kwh),
            ),
            Panel::bars("Load-error RMS", "RMS (mm)", cases.clone(), groups(|h, _| h.load_error_m.rms * 1e3)),
            Panel::bars("Peak chamber pressure", "pressure (bar)", cases.clone(), groups(|h, _| h.peak_pressure_bar)),
        ],
    )?;
    Ok(Some(Figure {
        stem: "compare".into(),
        caption: "Every design on every load case: pump energy, load-error RMS, peak pressure".into(),
    }))
}

/// Bode magnitude and phase of each rig's measured response beside (3.18)/(3.28).
pub fn bode_figures(out: &Path, sweeps: &[(String, Vec<BodePoint>)]) -> Result<Vec<Figure>, String> {
    // x_p/x_v lags by 90–270°: phases in (−360°, 0°]
    let ph = |z: (f64, f64)| {
        let p = phase_deg(z);
        if p > 0.0 { p - 360.0 } else { p }
    };
    let mut figs = Vec::new();
    for (name, pts) in sweeps {
        if pts.is_empty() {
            continue;
        }
        // the transfer function on a fine grid, the model at the swept points
        let (lo, hi) = (pts[0].omega_rad_s, pts[pts.len() - 1].omega_rad_s);
        let (wh, zh) = (pts[0].omega_h_rad_s, pts[0].zeta_h);
        let grid: Vec<f64> = (0..=300).map(|i| lo * (hi / lo).powf(i as f64 / 300.0)).collect();
        let tf: Vec<(f64, f64)> = grid.iter().map(|&w| transfer_function(w, pts[0].gain_per_s, wh, zh)).collect();
        let w: Vec<f64> = pts.iter().map(|p| p.omega_rad_s).collect();
        let mut mag = Panel::new(
            &format!("Frequency response of `{name}`: x/x_v (ω_h {wh:.1} rad/s, ζ_h {zh:.3})"),
            "ω (rad/s)",
            "magnitude (dB)",
            vec![
                Series::line("transfer function (3.18)/(3.28)", grid.clone(), tf.iter().map(|&z| db(z)).collect()),
                Series::line("nonlinear model", w.clone(), pts.iter().map(|p| db(p.measured)).collect())
                    .with(Mark::Points),
            ],
        );
        mag.log_x = true;
        let mut phase = Panel::new(
            "Phase",
            "ω (rad/s)",
            "phase (°)",
            vec![
                Series::line("transfer function", grid, tf.iter().map(|&z| ph(z)).collect()),
                Series::line("nonlinear model", w, pts.iter().map(|p| ph(p.measured)).collect()).with(Mark::Points),
            ],
        );
        phase.log_x = true;
        let stem = PathBuf::from(format!("bode-{name}"));
        save(&out.join(&stem), &[mag, phase])?;
        figs.push(Figure {
            stem,
            caption: format!(
                "Bode plot of `{name}`: the nonlinear model against the transfer function; figures 8 and 12"
            ),
        });
    }
    Ok(figs)
}
