//! `blastsph converge`: one case at three or more resolutions, with the observed order,
//! the Richardson-extrapolated value and the GCI of every measured quantity.

use super::progress::Terminal;
use blastsph::job::converge;
use blastsph::job::observer::RunObserver;
use blastsph::job::sweep;
use blastsph::setup::case::CaseSource;
use std::path::PathBuf;

/// The arguments of `blastsph converge`.
#[derive(clap::Args)]
pub struct ConvergeArgs {
    /// Built-in case name or case file.
    pub case: String,
    /// The resolution key and at least three values, `KEY=v1,v2,v3` (e.g.
    /// `chamber.cells=25,50,100` or `particles.spacing=0.02,0.01,0.005`), in any order.
    #[arg(long)]
    pub param: String,
    #[command(flatten)]
    pub study: super::sweep::StudyArgs,
}

/// Runs the study, writes its table and figure and prints the table.
pub fn converge(args: &ConvergeArgs) -> anyhow::Result<()> {
    let src = CaseSource::resolve(&args.case)?;
    let c = src.parse(&args.study.set)?;
    let (key, values) = sweep::parse_values(&args.param).map_err(anyhow::Error::msg)?;
    if values.len() < 3 {
        anyhow::bail!(
            "--param {}: a convergence study needs at least three values, got {}",
            args.param,
            values.len()
        );
    }
    let cores = rayon::current_num_threads();
    let jobs = args.study.jobs.unwrap_or(cores).clamp(1, values.len());
    let threads = (cores / jobs).max(1);
    let out = args
        .study
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("runs").join(format!("converge-{}", c.name)));
    let term = Terminal::new();
    term.message(&format!(
        "convergence study of {} over {key}: {} runs, {jobs} at a time with {threads} \
         thread(s) each, into {}",
        c.name,
        values.len(),
        out.display()
    ));
    let study = converge::run(
        &src,
        &key,
        &values,
        &args.study.set,
        &out,
        jobs,
        threads,
        args.study.overwrite,
        &term,
    )?;
    let md = study.write(&out)?;
    println!("{md}");
    println!(
        "table: {}, {}; figure: {}",
        out.join("converge.md").display(),
        out.join("converge.csv").display(),
        out.join("converge.png").display()
    );
    Ok(())
}
