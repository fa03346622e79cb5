//! `blastsph run`: one case, with progress on stderr and the summary on stdout.

use super::progress::Terminal;
use anyhow::Context;
use blastsph::job::run::{self, RunOptions, RunReport};
use blastsph::measure::summary::Summary;
use blastsph::setup::case::CaseSource;
use std::path::{Path, PathBuf};

/// The switches of `blastsph run`.
pub struct Flags {
    pub quiet: bool,
    pub snapshots: bool,
    pub plots: bool,
    pub overwrite: bool,
    /// Seconds of wall time between checkpoints (0 or less: none).
    pub checkpoint_every: f64,
}

/// Runs `case` with overrides `set` and prints its summary.
pub fn run(case: &str, set: &[String], out: Option<PathBuf>, f: Flags) -> anyhow::Result<()> {
    let src = CaseSource::resolve(case)?;
    let c = src.parse(set)?;
    let opts = RunOptions {
        out: out.unwrap_or_else(|| run::default_out(&c.name)),
        quiet: f.quiet,
        snapshots: f.snapshots,
        plots: f.plots,
        overwrite: f.overwrite,
        checkpoint_every: (f.checkpoint_every > 0.0).then_some(f.checkpoint_every),
    };
    let term = Terminal::new();
    let summary = match c.dimension {
        1 => finish(run::run_with(src.build::<1>(&c)?, &opts, &term)?)?,
        2 => finish(run::run_with(src.build::<2>(&c)?, &opts, &term)?)?,
        _ => finish(run::run_with(src.build::<3>(&c)?, &opts, &term)?)?,
    };
    print_summary(&summary, &opts.out);
    Ok(())
}

/// Resumes the interrupted run in `dir` and prints its summary.
pub fn resume(dir: &Path, quiet: bool) -> anyhow::Result<()> {
    use blastsph::job::checkpoint::{self, Resumed};
    let term = Terminal::new();
    let summary = match checkpoint::resume(dir, quiet, &term)? {
        Resumed::D1(r) => finish(r)?,
        Resumed::D2(r) => finish(r)?,
        Resumed::D3(r) => finish(r)?,
    };
    print_summary(&summary, dir);
    Ok(())
}

/// The summary of a completed run; a failed run's summary is printed and its error
/// returned.
fn finish<const D: usize>(r: RunReport<D>) -> anyhow::Result<Summary> {
    if r.interrupted.is_some() {
        let dir = Path::new(&r.summary.output_folder);
        print_summary(&r.summary, dir);
        let e = r.error.expect("an interrupted run has its reason");
        let next = if dir.join(blastsph::job::checkpoint::FILE).exists() {
            format!("; continue it with `blastsph resume {}`", dir.display())
        } else {
            String::new()
        };
        return Err(e).context(format!(
            "the run was interrupted; what it had is in the output folder \
             (interrupted_state.csv, gauges.csv, history.csv, summary.json){next}"
        ));
    }
    if let Some(e) = r.error {
        print_summary(&r.summary, Path::new(&r.summary.output_folder));
        return Err(e).context("the simulation stopped; what it had is in the output folder (failed_state.csv, gauges.csv, summary.json)");
    }
    Ok(r.summary)
}

fn print_summary(s: &Summary, out: &Path) {
    println!(
        "{}: {} particles, {} steps to t = {:.4e} s in {:.2} s ({:.3e} particle-steps/s, {} threads)",
        s.case, s.particles, s.steps, s.t_end, s.wall_s, s.particle_steps_per_s, s.threads,
    );
    println!(
        "  energy drift {:+.3e}, mass drift {:+.3e}",
        s.energy_drift, s.mass_drift
    );
    let res = &s.resolution;
    let counts: Vec<String> = res
        .particles_final
        .iter()
        .map(|(m, n)| format!("{m} {n}"))
        .collect();
    let r = &res.max_neighbour_mass_ratio;
    print!(
        "  particles: {}; largest neighbour mass ratio {:.3e} ({} / {} at t = {:.3e} s)",
        counts.join(", "),
        r.ratio,
        r.heavy,
        r.light,
        r.t
    );
    match res.stray_max {
        Some(m) => println!(
            ", stray gas particles at most {} (t = {:.3e} s)",
            m.count, m.t
        ),
        None => println!(),
    }
    println!("  time by phase: {}", s.timing.shares());
    let limits: Vec<String> = s
        .step_limiters
        .iter()
        .map(|(k, l)| format!("{k} {} (mean {:.2e} s)", l.steps, l.mean_dt))
        .collect();
    println!("  steps set by: {}", limits.join(", "));
    // the verification block as it is in summary.json, one key a line
    if let Some(serde_json::Value::Object(v)) = s
        .verification
        .as_ref()
        .and_then(|v| serde_json::to_value(v).ok())
    {
        for (k, val) in v {
            println!("  {k}: {val}");
        }
    }
    for g in &s.gauges {
        println!(
            "  gauge {:<10} peak {}, arrival {}",
            g.name,
            // no peak before a shock has arrived (a chamber gauge reached too early)
            g.peak_p
                .map(|p| format!("{p:.4e} Pa"))
                .unwrap_or_else(|| "-".into()),
            g.arrival_t
                .map(|t| format!("{t:.4e} s"))
                .unwrap_or_else(|| "-".into())
        );
    }
    println!("  outputs in {}", out.display());
}
