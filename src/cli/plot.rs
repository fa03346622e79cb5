//! `blastsph plot`: the figures of a finished run.

use anyhow::{bail, Context};
use std::path::Path;

/// Draws the figures of the run folder `dir` and prints the files written.
pub fn plot(dir: &Path) -> anyhow::Result<()> {
    if !dir.is_dir() {
        bail!(
            "{}: not a folder (expected a run's output folder)",
            dir.display()
        );
    }
    let files = blastsph::output::figures::plot_run_dir(dir)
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
