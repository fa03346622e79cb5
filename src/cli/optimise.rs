//! `blastsph optimise`: the values of one or two keys within bounds that minimise a
//! measured quantity of a case (Brent's method, Nelder-Mead), with the path and the optimum.

use super::progress::Terminal;
use blastsph::job::observer::RunObserver;
use blastsph::job::optimise::{self, CaseEvaluator, Objective};
use blastsph::measure::summary::Summary;
use blastsph::setup::case::CaseSource;
use std::path::PathBuf;

/// The arguments of `blastsph optimise`.
#[derive(clap::Args)]
pub struct OptimiseArgs {
    /// Built-in case name or case file.
    pub case: String,
    /// A key and its bounds, `KEY=lo:hi` (once: Brent's method; twice: Nelder-Mead).
    #[arg(long, required = true)]
    pub param: Vec<String>,
    /// The measure to minimise, a column of the sweep tables: `equilibrium_p`,
    /// `peak GAUGE`, `arrival GAUGE`, `overpressure GAUGE`, `impulse GAUGE`,
    /// `duration GAUGE` (e.g. `--minimise "peak A y=0.1"`).
    #[arg(long)]
    pub minimise: String,
    /// Divide the measure by `mass.MATERIAL` (its mass in the run) or by one of the
    /// optimised keys (e.g. `--per mass.water`).
    #[arg(long)]
    pub per: Option<String>,
    #[command(flatten)]
    pub study: super::sweep::StudyArgs,
    /// Tolerance: Brent's bracket as a fraction of the range; Nelder-Mead's spread of the
    /// simplex's objectives relative to their scale.
    #[arg(long, default_value_t = 0.01)]
    pub tolerance: f64,
    /// Most runs the search may start.
    #[arg(long, default_value_t = 30)]
    pub max_runs: usize,
}

/// Runs the search, writes its table and figure and prints the optimum.
pub fn optimise(args: &OptimiseArgs) -> anyhow::Result<()> {
    let src = CaseSource::resolve(&args.case)?;
    let c = src.parse(&args.study.set)?;
    let bounds = args
        .param
        .iter()
        .map(|p| optimise::parse_bound(p))
        .collect::<Result<Vec<_>, _>>()
        .map_err(anyhow::Error::msg)?;
    if bounds.len() > 2 {
        anyhow::bail!(
            "--param: one key (Brent's method) or two (Nelder-Mead), got {}",
            bounds.len()
        );
    }
    // the keys and the measure are checked before any run
    for b in &bounds {
        let mut set = args.study.set.clone();
        set.push(format!("{}={}", b.key, b.lo));
        set.push(format!("{}={}", b.key, b.hi));
        src.parse(&set)?;
    }
    let names = Summary::measure_names(c.gauges.iter().map(|g| g.name.as_str()));
    if !names.contains(&args.minimise) {
        anyhow::bail!(
            "--minimise {}: not a measure of {}; expected one of: {}",
            args.minimise,
            c.name,
            names.join(", ")
        );
    }
    if let Some(per) = &args.per {
        let ok = bounds.iter().any(|b| &b.key == per)
            || per
                .strip_prefix("mass.")
                .is_some_and(|m| c.regions.iter().any(|r| r.material == m));
        if !ok {
            anyhow::bail!(
                "--per {per}: expected mass.MATERIAL of a material in the case's regions or \
                 one of the optimised keys"
            );
        }
    }
    if !(args.tolerance > 0.0 && args.tolerance < 1.0) {
        anyhow::bail!(
            "--tolerance {}: expected a number in (0, 1)",
            args.tolerance
        );
    }
    let objective = Objective {
        measure: args.minimise.clone(),
        per: args.per.clone(),
    };
    let cores = rayon::current_num_threads();
    // a first simplex of n + 1 points runs in parallel; Brent's method one at a time
    let jobs = args
        .study
        .jobs
        .unwrap_or(if bounds.len() == 1 { 1 } else { cores.min(3) })
        .max(1);
    let threads = (cores / jobs).max(1);
    let out = args
        .study
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("runs").join(format!("optimise-{}", c.name)));
    let term = Terminal::new();
    term.message(&format!(
        "minimising {} of {} over {} (at most {} runs, {jobs} at a time with {threads} \
         thread(s) each) into {}",
        args.minimise,
        c.name,
        args.param.join(", "),
        args.max_runs,
        out.display()
    ));
    let ev = CaseEvaluator {
        src: &src,
        bounds: &bounds,
        objective: &objective,
        set: &args.study.set,
        out: &out,
        jobs,
        threads,
        overwrite: args.study.overwrite,
        obs: &term,
    };
    let o = optimise::optimise(&bounds, &objective, &ev, args.tolerance, args.max_runs)?;
    std::fs::create_dir_all(&out)?;
    let md = o.write(&out)?;
    println!("{md}");
    println!(
        "table: {}, {}; figure: {}",
        out.join("optimise.md").display(),
        out.join("optimise.csv").display(),
        out.join("optimise.png").display()
    );
    if o.best.is_none() {
        anyhow::bail!("{}", o.optimum_line());
    }
    Ok(())
}
