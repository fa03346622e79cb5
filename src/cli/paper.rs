//! `blastsph paper`: the reproduction of the paper's studies.

use super::progress::Terminal;
use blastsph::job::paper::{self, PaperOptions};
use std::path::PathBuf;

/// Runs the reproduction and prints where its report is.
pub fn paper(
    out: Option<PathBuf>,
    set: Vec<String>,
    quick: bool,
    chamber_only: bool,
    jobs: Option<usize>,
    overwrite: bool,
) -> anyhow::Result<()> {
    let mut chamber_set = Vec::new();
    if quick {
        chamber_set.push("chamber.cells=50".to_string());
    }
    chamber_set.extend(set);
    let cores = rayon::current_num_threads();
    let jobs = jobs.unwrap_or(cores).max(1);
    let opts = PaperOptions {
        out: out.unwrap_or_else(|| PathBuf::from("runs/paper")),
        chamber_set,
        jobs,
        threads: (cores / jobs).max(1),
        chamber_only,
        overwrite,
    };
    let report = paper::reproduce(&opts, &Terminal::new())?;
    println!("report: {}", report.display());
    Ok(())
}
