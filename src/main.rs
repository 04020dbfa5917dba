//! `heavecomp`: the command line to the library. Study files in, outputs out.

use clap::{Parser, Subcommand, ValueEnum};
use heavecomp::gas::GasModel;
use heavecomp::runs;
use heavecomp::sea::Spectrum;
use heavecomp::tasks::{self, simulate};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

#[derive(Parser)]
#[command(name = "heavecomp", version, about = "Design, sizing and simulation of hydraulic heave compensation")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run every task of one or more studies (default output: reports/<study file stem>/).
    Run {
        #[arg(required = true)]
        studies: Vec<PathBuf>,
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Simulate design × load case (and rigs): timeseries.csv and summary.json per run.
    Simulate {
        study: PathBuf,
        #[arg(long)]
        design: Option<String>,
        #[arg(long)]
        case: Option<String>,
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Static figures of every design × load case.
    Inspect {
        study: PathBuf,
        /// Print JSON (the only format so far).
        #[arg(long)]
        json: bool,
    },
    /// Size every design with a [design.sizing] table: a table per design, sizing.json and
    /// sized_study.toml (default output: reports/<study file stem>/).
    Size {
        study: PathBuf,
        /// Print sizing.json to stdout instead of the tables.
        #[arg(long)]
        json: bool,
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Optimise a design over its load cases and seas ([optimise], [[variable]]): writes
    /// evaluations.csv, pareto.csv, convergence.csv, optimise.json and best.toml.
    Optimise {
        study: PathBuf,
        #[arg(long)]
        out: Option<PathBuf>,
        /// Worker threads (default: all cores). The results do not depend on it.
        #[arg(long)]
        threads: Option<usize>,
        /// Go on from the checkpoint of an interrupted run in the output folder.
        #[arg(long)]
        resume: bool,
        /// Stop after this many new evaluations, as Ctrl-C would (for checking resume).
        #[arg(long)]
        stop_after: Option<usize>,
    },
    /// Run every design on every load case and write a side-by-side comparison: compare.md,
    /// compare.csv (runs.csv) and the grouped bar chart compare.png/svg.
    Compare {
        study: PathBuf,
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Print a wave spectrum as CSV: omega_rad_s,s_m2s_per_rad.
    Spectrum {
        #[arg(long, value_enum)]
        kind: SpectrumKind,
        #[arg(long = "hs-m")]
        hs_m: f64,
        #[arg(long = "tp-s")]
        tp_s: f64,
        #[arg(long, default_value_t = 3.3)]
        gamma: f64,
        /// Frequencies in rad/s, comma separated (default 0.1 … 3.0 step 0.01).
        #[arg(long = "omega-rad-s", value_delimiter = ',')]
        omega_rad_s: Vec<f64>,
    },
    /// Nitrogen properties from a gas model, as one JSON object.
    #[command(group(clap::ArgGroup::new("state").required(true).args(["pressure_bar", "density_kg_m3"])))]
    Gas {
        /// `bender-refit` (default, fitted to Span et al. 2000), `bender-report` (table 4 as
        /// printed) or `ideal`.
        #[arg(long, value_enum, default_value_t = heavecomp::gas::GasModelKind::BenderRefit)]
        model: heavecomp::gas::GasModelKind,
        #[arg(long = "temperature-k")]
        temperature_k: f64,
        #[arg(long = "pressure-bar")]
        pressure_bar: Option<f64>,
        #[arg(long = "density-kg-m3")]
        density_kg_m3: Option<f64>,
        /// Print JSON (the only format).
        #[arg(long)]
        json: bool,
    },
    /// Print the study-file reference (Markdown) generated from the parameter declarations.
    Reference,
}

#[derive(Clone, Copy, ValueEnum)]
enum SpectrumKind {
    Jonswap,
    Pm,
}

fn default_out(study: &Path, stem: &str) -> PathBuf {
    let _ = study;
    PathBuf::from("reports").join(stem)
}

fn main() -> ExitCode {
    match real_main() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}

fn real_main() -> Result<(), String> {
    let cli = Cli::parse();
    match cli.command {
        Command::Run { studies, out } => {
            if out.is_some() && studies.len() > 1 {
                return Err("--out takes one study; without it each study writes reports/<stem>/".into());
            }
            // every study is checked before any work
            let loaded: Vec<_> = studies
                .iter()
                .map(|p| heavecomp::study::load(p).map_err(|e| e.to_string()))
                .collect::<Result<_, _>>()?;
            for (study, s) in studies.iter().zip(&loaded) {
                let out = out.clone().unwrap_or_else(|| default_out(study, &s.stem));
                let t0 = std::time::Instant::now();
                for line in tasks::run_all(s, &out, true)? {
                    println!("{line}");
                }
                eprintln!("done in {:.1} s; outputs in {}", t0.elapsed().as_secs_f64(), out.display());
            }
        }
        Command::Simulate { study, design, case, out } => {
            let s = heavecomp::study::load(&study).map_err(|e| e.to_string())?;
            let out = out.unwrap_or_else(|| default_out(&study, &s.stem));
            let runs = runs::simulate(&s, &runs::Selection { design, case }, true)?;
            simulate::write(&out, &runs).map_err(|e| format!("{}: {e}", out.display()))?;
            for f in &runs {
                println!("{}", tasks::describe(f));
            }
        }
        Command::Inspect { study, json: _ } => {
            let s = heavecomp::study::load(&study).map_err(|e| e.to_string())?;
            let v = heavecomp::analysis::inspect(&s)?;
            println!("{}", serde_json::to_string_pretty(&v).map_err(|e| e.to_string())?);
        }
        Command::Size { study, json, out } => {
            let s = heavecomp::study::load(&study).map_err(|e| e.to_string())?;
            let out = out.unwrap_or_else(|| default_out(&study, &s.stem));
            let sized = heavecomp::sizing::size_study(&s)?;
            let lines = tasks::size::write(&out, &s, &sized)?;
            if json {
                print!("{}", String::from_utf8_lossy(&heavecomp::output::json_bytes(&tasks::size::to_json(&sized))));
            } else {
                print!("{}", tasks::size::report_text(&sized));
                for l in lines {
                    eprintln!("{l}");
                }
            }
        }
        Command::Optimise { study, out, threads, resume, stop_after } => {
            let s = heavecomp::study::load(&study).map_err(|e| e.to_string())?;
            let out = out.unwrap_or_else(|| default_out(&study, &s.stem));
            let stop = Arc::new(AtomicBool::new(false));
            let flag = stop.clone();
            // Ctrl-C stops between evaluations; the checkpoint keeps every finished one
            ctrlc::set_handler(move || flag.store(true, Ordering::SeqCst)).map_err(|e| e.to_string())?;
            let opts = heavecomp::optimise::RunOptions {
                resume,
                stop_after,
                stop: Some(stop),
                progress: true,
                ..Default::default()
            };
            let pool =
                rayon::ThreadPoolBuilder::new().num_threads(threads.unwrap_or(0)).build().map_err(|e| e.to_string())?;
            let t0 = std::time::Instant::now();
            let (o, lines) = pool.install(|| tasks::optimise::optimise_study(&s, &out, &opts))?;
            let dt = t0.elapsed().as_secs_f64();
            for l in lines {
                println!("{l}");
            }
            eprintln!(
                "{} evaluations ({} new, {} runs each) in {dt:.1} s on {} threads: {:.2} new evaluations/s",
                o.rows.len(),
                o.fresh_evaluations,
                o.runs_per_evaluation,
                pool.current_num_threads(),
                o.fresh_evaluations as f64 / dt
            );
            if o.interrupted {
                return Err("interrupted".into());
            }
        }
        Command::Compare { study, out } => {
            let s = heavecomp::study::load(&study).map_err(|e| e.to_string())?;
            let out = out.unwrap_or_else(|| default_out(&study, &s.stem));
            let runs = runs::simulate(&s, &runs::Selection::default(), true)?;
            simulate::write(&out, &runs).map_err(|e| format!("{}: {e}", out.display()))?;
            let text = heavecomp::report::compare_text(&runs);
            heavecomp::output::write_atomic(&out.join("compare.md"), text.as_bytes())
                .map_err(|e| format!("{}: {e}", out.display()))?;
            heavecomp::report::figures::compare_figure(&out, &runs)?;
            print!("{text}");
            eprintln!("comparison: {}", out.join("compare.md").display());
        }
        Command::Spectrum { kind, hs_m, tp_s, gamma, omega_rad_s } => {
            if !(hs_m > 0.0 && tp_s > 0.0 && hs_m.is_finite() && tp_s.is_finite()) {
                return Err("--hs-m and --tp-s must be positive".into());
            }
            if !(1.0..=10.0).contains(&gamma) {
                return Err(format!("--gamma {gamma} is outside 1 … 10"));
            }
            if let Some(w) = omega_rad_s.iter().find(|w| !(w.is_finite() && **w > 0.0)) {
                return Err(format!("--omega-rad-s: {w} is not a positive frequency"));
            }
            let s = match kind {
                SpectrumKind::Jonswap => Spectrum::Jonswap { hs_m, tp_s, gamma },
                SpectrumKind::Pm => Spectrum::PiersonMoskowitz { hs_m, tp_s },
            };
            let grid: Vec<f64> =
                if omega_rad_s.is_empty() { (10..=300).map(|i| i as f64 * 0.01).collect() } else { omega_rad_s };
            println!("omega_rad_s,s_m2s_per_rad");
            for w in grid {
                println!("{w},{:e}", s.density(w));
            }
        }
        Command::Gas { model, temperature_k, pressure_bar, density_kg_m3, json: _ } => {
            let g = model.model();
            let t = temperature_k;
            if !(t.is_finite() && t > 0.0) {
                return Err(format!("--temperature-k {t} must be a positive temperature"));
            }
            let rho = match (pressure_bar, density_kg_m3) {
                (Some(p), None) => {
                    if !(p.is_finite() && p > 0.0) {
                        return Err(format!("--pressure-bar {p} must be positive"));
                    }
                    g.density(t, p * 1e5)?
                }
                (None, Some(r)) if r.is_finite() && r > 0.0 => r,
                (None, Some(r)) => return Err(format!("--density-kg-m3 {r} must be positive")),
                _ => return Err("give one of --pressure-bar and --density-kg-m3".into()),
            };
            g.check_range(t, rho)?;
            let v = serde_json::json!({
                "model": g.name(),
                "temperature_k": t,
                "pressure_bar": g.pressure_pa(t, rho) * 1e-5,
                "density_kg_m3": rho,
                "dpdt_v_pa_per_k": g.dpdt_v(t, rho),
                "cv_j_per_kg_k": g.cv(t, rho),
            });
            println!("{v}");
        }
        Command::Reference => {
            print!("{}", heavecomp::study::reference_document());
        }
    }
    Ok(())
}
