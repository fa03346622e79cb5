//! `blastsph sweep`: one case over a list of values, tabulated against a reference run.

use super::progress::Terminal;
use blastsph::job::observer::RunObserver;
use blastsph::job::sweep::{self, Point};
use blastsph::setup::case::CaseSource;
use std::path::PathBuf;

/// The arguments of `blastsph sweep`.
#[derive(clap::Args)]
pub struct SweepArgs {
    /// Built-in case name or case file.
    pub case: String,
    /// `KEY=v1,v2,...` or `KEY=start:stop:step` (inclusive).
    #[arg(long)]
    pub param: String,
    /// Overrides of the reference run every value is normalised to (e.g.
    /// `chamber.water=0`); repeatable. Without it nothing is normalised.
    #[arg(long = "reference", value_name = "KEY=VALUE")]
    pub reference: Vec<String>,
    #[command(flatten)]
    pub study: StudyArgs,
    /// Most runs a sweep may start (the reference included).
    #[arg(long, default_value_t = 100)]
    pub max_runs: usize,
}

/// The options every study of several runs takes (`sweep`, `converge`, `optimise`).
#[derive(clap::Args)]
pub struct StudyArgs {
    /// Overrides applied to every run, e.g. `--set chamber.cells=50` (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
    /// Runs at a time (default: one per core; `optimise` with one key: one).
    #[arg(long)]
    pub jobs: Option<usize>,
    /// Output folder (default runs/COMMAND-CASE, e.g. runs/sweep-chamber-contact).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Replace an earlier run's files in the output folders (only those their manifests
    /// `blastsph-manifest.txt` name); without it a used folder is refused.
    #[arg(long)]
    pub overwrite: bool,
}

/// The points of a sweep: the reference first (when given), then one per value.
fn points(key: &str, values: &[String], reference: &[String], set: &[String]) -> Vec<Point> {
    let mut points = Vec::new();
    if !reference.is_empty() {
        let mut o = set.to_vec();
        o.extend(reference.iter().cloned());
        points.push(Point {
            label: format!("reference {}", reference.join(" ")),
            overrides: o,
        });
    }
    for v in values {
        let mut o = set.to_vec();
        o.push(format!("{key}={v}"));
        points.push(Point {
            label: format!("{key}={v}"),
            overrides: o,
        });
    }
    points
}

/// Runs the sweep, writes its tables and prints them.
pub fn sweep(args: &SweepArgs) -> anyhow::Result<()> {
    let SweepArgs {
        case,
        param,
        reference,
        study,
        max_runs,
    } = args;
    let StudyArgs {
        set,
        jobs,
        out,
        overwrite,
    } = study;
    let (jobs, out, max_runs, overwrite) = (*jobs, out.clone(), *max_runs, *overwrite);
    let src = CaseSource::resolve(case)?;
    let c = src.parse(set)?;
    let (key, values) = sweep::parse_values(param).map_err(anyhow::Error::msg)?;
    let points = points(&key, &values, reference, set);
    if points.len() > max_runs {
        anyhow::bail!(
            "--param {param}: {} runs, more than --max-runs {max_runs}; raise --max-runs to \
             run them all",
            points.len()
        );
    }
    let cores = rayon::current_num_threads();
    let jobs = jobs.unwrap_or(cores).clamp(1, points.len());
    let threads = (cores / jobs).max(1);
    let out = out.unwrap_or_else(|| sweep::default_out(&c.name));
    let term = Terminal::new();
    term.message(&format!(
        "sweep of {}: {} runs, {jobs} at a time with {threads} thread(s) each, into {}",
        c.name,
        points.len(),
        out.display()
    ));
    let sums = sweep::run_all(&src, &points, &out, jobs, threads, overwrite, &term)?;
    if !reference.is_empty() && sums[0].status != blastsph::measure::summary::Status::Completed {
        // no ratios against a run that did not finish: the table without them, then the error
        let table = sweep::table(&points[1..], &sums[1..], None);
        table.write(&out, "sweep")?;
        anyhow::bail!(
            "the reference run ({}) failed: {}; its output is in {}; the table in {} has no \
             ratios",
            reference.join(" "),
            sums[0].error.as_deref().unwrap_or("no reason recorded"),
            out.join(sweep::folder_name(&points[0].label)).display(),
            out.join("sweep.md").display()
        );
    }
    let (refs, rest) = if reference.is_empty() {
        (None, &sums[..])
    } else {
        (Some(&sums[0]), &sums[1..])
    };
    let pts = &points[points.len() - rest.len()..];
    let mut table = sweep::table(pts, rest, refs);
    if let Some(r) = refs {
        // the reference itself as the first row (ratios 1)
        let t0 = sweep::table(&points[..1], &sums[..1], Some(r));
        table.rows.insert(0, t0.rows[0].clone());
    }
    let md = table.write(&out, "sweep")?;
    println!("{md}");
    if let Some(r) = refs {
        println!("relative to the reference ({}):", reference.join(" "));
        for line in sweep::ratio_summary(pts, rest, r) {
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
