//! `blastsph` command-line program.

use anyhow::{bail, Context};
use blastsph::job::run::{self, RunOptions};
use blastsph::setup::builtin::BUILTIN;
use blastsph::setup::case::CaseSource;
use clap::{Parser, Subcommand};
use std::path::{Path, PathBuf};

#[derive(Parser)]
#[command(
    name = "blastsph",
    version,
    about = "SPH for explosions and water mitigation (Liu, Liu & Lam 2002)"
)]
struct Cli {
    /// Number of worker threads (default: all cores).
    #[arg(long, global = true)]
    threads: Option<usize>,
    #[command(subcommand)]
    cmd: Cmd,
}

#[derive(Subcommand)]
enum Cmd {
    /// Run a built-in case by name or a case file.
    Run {
        /// Built-in case name (see `blastsph cases`) or path to a TOML case file.
        case: String,
        /// Override a case value, e.g. `--set particles.n=1600` (repeatable).
        #[arg(long = "set", value_name = "KEY=VALUE")]
        set: Vec<String>,
        /// Output folder (default runs/CASE).
        #[arg(long)]
        out: Option<PathBuf>,
        /// No progress output.
        #[arg(long)]
        quiet: bool,
        /// Do not write ParaView snapshots.
        #[arg(long)]
        no_snapshots: bool,
        /// Do not draw the PNG figures.
        #[arg(long)]
        no_plots: bool,
    },
    /// Draw the PNG figures of a finished run from its output folder.
    Plot { dir: PathBuf },
    /// List the built-in cases.
    Cases,
    /// Print a built-in case file (to copy and edit).
    Show { case: String },
    /// Check a case file without running it.
    Check {
        case: String,
        #[arg(long = "set", value_name = "KEY=VALUE")]
        set: Vec<String>,
    },
    /// Run a case over a list or range of values of one key (in parallel) and tabulate
    /// every measured quantity, normalised to a reference run.
    ///
    /// Example: `blastsph sweep chamber-contact --param chamber.water=0.4,0.8,1.0,1.4,1.8
    /// --reference chamber.water=0`
    Sweep {
        /// Built-in case name or case file.
        case: String,
        /// `KEY=v1,v2,...` or `KEY=start:stop:step` (inclusive).
        #[arg(long)]
        param: String,
        /// Overrides of the reference run every value is normalised to (e.g.
        /// `chamber.water=0`); repeatable. Without it nothing is normalised.
        #[arg(long = "reference", value_name = "KEY=VALUE")]
        reference: Vec<String>,
        /// Overrides applied to every run, e.g. `--set chamber.cells=50` (repeatable).
        #[arg(long = "set", value_name = "KEY=VALUE")]
        set: Vec<String>,
        /// Runs at a time (default: one per core).
        #[arg(long)]
        jobs: Option<usize>,
        /// Output folder (default runs/sweep-CASE).
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Reproduce the paper's studies (sections 5 and 7) and write a report folder with
    /// report.md and the figures.
    Paper {
        /// Output folder (default runs/paper).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Overrides of every chamber run, e.g. `--set chamber.cells=50` (repeatable).
        #[arg(long = "set", value_name = "KEY=VALUE")]
        set: Vec<String>,
        /// Quick look: 50 x 50 chamber particles instead of the paper's 100 x 100.
        #[arg(long)]
        quick: bool,
        /// Only the chamber studies (section 7).
        #[arg(long)]
        chamber_only: bool,
        /// Runs at a time (default: one per core).
        #[arg(long)]
        jobs: Option<usize>,
    },
    /// Measure throughput on 2D lattices (particle-steps/s, pair interactions/s).
    Bench {
        /// Particle counts to measure.
        #[arg(long, value_delimiter = ',', default_values_t = vec![10_000usize, 100_000])]
        n: Vec<usize>,
        /// Steps per measurement.
        #[arg(long, default_value_t = 20)]
        steps: usize,
    },
}

fn main() {
    let cli = Cli::parse();
    if let Some(t) = cli.threads {
        if let Err(e) = rayon::ThreadPoolBuilder::new()
            .num_threads(t)
            .build_global()
        {
            eprintln!("error: cannot set {t} threads: {e}");
            std::process::exit(2);
        }
    }
    if let Err(e) = dispatch(cli.cmd) {
        eprintln!("error: {e:#}");
        std::process::exit(1);
    }
}

fn dispatch(cmd: Cmd) -> anyhow::Result<()> {
    match cmd {
        Cmd::Cases => {
            for (name, text) in BUILTIN {
                let desc = toml::from_str::<toml::Table>(text)
                    .ok()
                    .and_then(|t| {
                        t.get("description")
                            .and_then(|d| d.as_str().map(String::from))
                    })
                    .unwrap_or_default();
                println!("{name:<16} {desc}");
            }
            Ok(())
        }
        Cmd::Show { case } => {
            let Some((_, text)) = BUILTIN.iter().find(|(n, _)| *n == case) else {
                bail!("no built-in case `{case}` (see `blastsph cases`)");
            };
            print!("{text}");
            Ok(())
        }
        Cmd::Check { case, set } => {
            let src = CaseSource::resolve(&case)?;
            let c = src.parse(&set)?;
            let n = match c.dimension {
                1 => src.build::<1>(&c)?.sim.particles.n_real,
                2 => src.build::<2>(&c)?.sim.particles.n_real,
                _ => src.build::<3>(&c)?.sim.particles.n_real,
            };
            println!("{}: ok ({}D, {n} particles)", src.file, c.dimension);
            Ok(())
        }
        Cmd::Plot { dir } => {
            if !dir.is_dir() {
                bail!(
                    "{}: not a folder (expected a run's output folder)",
                    dir.display()
                );
            }
            let files = blastsph::output::figures::plot_run_dir(&dir)
                .with_context(|| format!("plotting {}", dir.display()))?;
            if files.is_empty() {
                bail!(
                    "{}: no gauges.csv, profile_*.csv or history.csv to plot",
                    dir.display()
                );
            }
            for f in files {
                println!("{}", f.display());
            }
            Ok(())
        }
        Cmd::Run {
            case,
            set,
            out,
            quiet,
            no_snapshots,
            no_plots,
        } => {
            let src = CaseSource::resolve(&case)?;
            let c = src.parse(&set)?;
            let opts = RunOptions {
                out: out.unwrap_or_else(|| run::default_out(&c.name)),
                quiet,
                snapshots: !no_snapshots,
                plots: !no_plots,
            };
            let summary = match c.dimension {
                1 => finish(run::run(src.build::<1>(&c)?, &opts)?)?,
                2 => finish(run::run(src.build::<2>(&c)?, &opts)?)?,
                _ => finish(run::run(src.build::<3>(&c)?, &opts)?)?,
            };
            print_summary(&summary, &opts.out);
            Ok(())
        }
        Cmd::Bench { n, steps } => blastsph::job::bench::print_lattice_bench(&n, steps),
        Cmd::Paper {
            out,
            set,
            quick,
            chamber_only,
            jobs,
        } => {
            let mut chamber_set = Vec::new();
            if quick {
                chamber_set.push("chamber.cells=50".to_string());
            }
            chamber_set.extend(set);
            let cores = rayon::current_num_threads();
            let jobs = jobs.unwrap_or(cores).max(1);
            let opts = blastsph::job::paper::PaperOptions {
                out: out.unwrap_or_else(|| PathBuf::from("runs/paper")),
                chamber_set,
                jobs,
                threads: (cores / jobs).max(1),
                chamber_only,
            };
            let report = blastsph::job::paper::reproduce(&opts)?;
            println!("report: {}", report.display());
            Ok(())
        }
        Cmd::Sweep {
            case,
            param,
            reference,
            set,
            jobs,
            out,
        } => {
            let src = CaseSource::resolve(&case)?;
            let c = src.parse(&set)?;
            let (key, values) =
                blastsph::job::sweep::parse_values(&param).map_err(anyhow::Error::msg)?;
            let mut points = Vec::new();
            if !reference.is_empty() {
                let mut o = set.clone();
                o.extend(reference.iter().cloned());
                points.push(blastsph::job::sweep::Point {
                    label: format!("reference {}", reference.join(" ")),
                    overrides: o,
                });
            }
            for v in &values {
                let mut o = set.clone();
                o.push(format!("{key}={v}"));
                points.push(blastsph::job::sweep::Point {
                    label: format!("{key}={v}"),
                    overrides: o,
                });
            }
            let cores = rayon::current_num_threads();
            let jobs = jobs.unwrap_or(cores).clamp(1, points.len());
            let threads = (cores / jobs).max(1);
            let out = out.unwrap_or_else(|| blastsph::job::sweep::default_out(&c.name));
            eprintln!(
                "sweep of {}: {} runs, {jobs} at a time with {threads} thread(s) each, into {}",
                c.name,
                points.len(),
                out.display()
            );
            let sums = blastsph::job::sweep::run_all(&src, &points, &out, jobs, threads)?;
            let (refs, rest) = if reference.is_empty() {
                (None, &sums[..])
            } else {
                (Some(&sums[0]), &sums[1..])
            };
            let pts = &points[points.len() - rest.len()..];
            let mut table = blastsph::job::sweep::table(pts, rest, refs);
            if let Some(r) = refs {
                // the reference itself as the first row (ratios 1)
                let t0 = blastsph::job::sweep::table(&points[..1], &sums[..1], Some(r));
                table.rows.insert(0, t0.rows[0].clone());
            }
            let md = table.write(&out, "sweep")?;
            println!("{md}");
            if let Some(r) = refs {
                println!("relative to the reference ({}):", reference.join(" "));
                for line in blastsph::job::sweep::ratio_summary(pts, rest, r) {
                    println!("  {line}");
                }
            }
            println!(
                "tables: {} and {}",
                out.join("sweep.csv").display(),
                out.join("sweep.md").display()
            );
            Ok(())
        }
    }
}

fn finish<const D: usize>(r: run::RunReport<D>) -> anyhow::Result<serde_json::Value> {
    if let Some(e) = r.error {
        print_summary(
            &r.summary,
            Path::new(r.summary["output_folder"].as_str().unwrap_or("")),
        );
        return Err(e).context("the simulation stopped; what it had is in the output folder (failed_state.csv, gauges.csv, summary.json)");
    }
    Ok(r.summary)
}

fn print_summary(s: &serde_json::Value, out: &Path) {
    println!(
        "{}: {} particles, {} steps to t = {:.4e} s in {:.2} s ({:.3e} particle-steps/s, {} threads)",
        s["case"].as_str().unwrap_or(""),
        s["particles"],
        s["steps"],
        s["t_end"].as_f64().unwrap_or(0.0),
        s["wall_s"].as_f64().unwrap_or(0.0),
        s["particle_steps_per_s"].as_f64().unwrap_or(0.0),
        s["threads"],
    );
    println!(
        "  energy drift {:+.3e}, mass drift {:+.3e}",
        s["energy_drift"].as_f64().unwrap_or(f64::NAN),
        s["mass_drift"].as_f64().unwrap_or(f64::NAN)
    );
    if let Some(v) = s.get("verification").and_then(|v| v.as_object()) {
        for (k, val) in v {
            println!("  {k}: {val}");
        }
    }
    for g in s["gauges"].as_array().into_iter().flatten() {
        println!(
            "  gauge {:<10} peak {:.4e} Pa, arrival {}",
            g["name"].as_str().unwrap_or(""),
            g["peak_p"].as_f64().unwrap_or(f64::NAN),
            g["arrival_t"]
                .as_f64()
                .map(|t| format!("{t:.4e} s"))
                .unwrap_or_else(|| "-".into())
        );
    }
    println!("  outputs in {}", out.display());
}
