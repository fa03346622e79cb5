//! Convergence studies (`blastsph converge`): one case run at three or more resolutions
//! (values of one key, e.g. `chamber.cells=25,50,100` or `particles.spacing=0.02,0.01,0.005`),
//! and for every measured quantity its values, the observed order of convergence, the
//! Richardson-extrapolated value and the grid convergence index of the finest three
//! ([`crate::measure::convergence`]), as `converge.md`, `converge.csv` and a figure.
//!
//! The resolution of a run is its particle count: the spacing `h ~ N^(-1/d)` (relative to
//! the finest run), so that any key that refines the particles can be studied and the
//! refinement ratios are those of the particles actually built.

use crate::job::observer::RunObserver;
use crate::job::sweep::{self, Point};
use crate::measure::convergence::{self, Behaviour, Estimate};
use crate::measure::summary::{Status, Summary};
use crate::output::files;
use crate::output::plot::{Plot, Series};
use crate::setup::case::CaseSource;
use std::path::Path;

/// One measured quantity over the resolutions of a study.
#[derive(Debug, Clone)]
pub struct Quantity {
    pub name: String,
    /// Its value at each resolution, finest first.
    pub values: Vec<Option<f64>>,
    /// The reference value where one is known (an exact solution or an empirical law).
    pub reference: Option<f64>,
    /// From the finest three.
    pub estimate: Estimate,
}

/// A convergence study: the runs ordered finest first and every quantity.
#[derive(Debug, Clone)]
pub struct Study {
    pub key: String,
    /// The values of `key`, finest first.
    pub values: Vec<String>,
    pub particles: Vec<usize>,
    /// Spacing relative to the finest run, `(N_1/N_k)^(1/d)`.
    pub spacing: Vec<f64>,
    pub quantities: Vec<Quantity>,
}

/// The study from the summaries of the runs at `values` of `key` (any order, at least
/// three, all completed).
pub fn analyse(key: &str, values: &[String], summaries: &[Summary]) -> anyhow::Result<Study> {
    if summaries.len() < 3 {
        anyhow::bail!("a convergence study needs at least three resolutions");
    }
    for (v, s) in values.iter().zip(summaries) {
        if s.status != Status::Completed {
            anyhow::bail!(
                "the run at {key}={v} did not complete ({}): {}",
                s.status,
                s.error.as_deref().unwrap_or("no reason recorded")
            );
        }
    }
    let mut order: Vec<usize> = (0..summaries.len()).collect();
    order.sort_by(|&a, &b| summaries[b].particles.cmp(&summaries[a].particles));
    let d = summaries[0].dimension.max(1) as f64;
    let n1 = summaries[order[0]].particles as f64;
    let spacing: Vec<f64> = order
        .iter()
        .map(|&k| (n1 / summaries[k].particles as f64).powf(1.0 / d))
        .collect();
    for w in spacing.windows(2) {
        if !(w[1] > w[0] * (1.0 + 1e-9)) {
            anyhow::bail!(
                "--param {key}: two runs have the same particle count; give values that \
                 refine the particles"
            );
        }
    }
    // every quantity of the finest run, then its reference measures
    let finest = &summaries[order[0]];
    let mut quantities = Vec::new();
    let mut names: Vec<(String, Option<f64>)> = finest
        .measures()
        .into_iter()
        .map(|(n, _)| (n, None))
        .collect();
    names.extend(
        finest
            .reference_measures()
            .into_iter()
            .map(|(n, _, r)| (n, Some(r))),
    );
    // every run's quantities by name, finest first
    let by_run: Vec<std::collections::HashMap<String, Option<f64>>> = order
        .iter()
        .map(|&k| {
            let s = &summaries[k];
            let mut m: std::collections::HashMap<_, _> = s.measures().into_iter().collect();
            m.extend(s.reference_measures().into_iter().map(|(n, v, _)| (n, v)));
            m
        })
        .collect();
    for (name, reference) in names {
        let values: Vec<Option<f64>> = by_run
            .iter()
            .map(|m| m.get(&name).copied().flatten())
            .collect();
        if values.iter().all(|v| v.is_none()) {
            continue; // a measure no run has (a chamber gauge's phase duration)
        }
        let f = [0, 1, 2].map(|k| values[k].unwrap_or(f64::NAN));
        let h = [spacing[0], spacing[1], spacing[2]];
        quantities.push(Quantity {
            name,
            values,
            reference,
            estimate: convergence::estimate(f, h),
        });
    }
    Ok(Study {
        key: key.to_string(),
        values: order.iter().map(|&k| values[k].clone()).collect(),
        particles: order.iter().map(|&k| summaries[k].particles).collect(),
        spacing,
        quantities,
    })
}

/// Runs `src` at every value of `key` (with the overrides `set`) into `out`, `jobs` at a
/// time with `threads` each, and returns the study (the runs' folders under `out`).
#[allow(clippy::too_many_arguments)]
pub fn run(
    src: &CaseSource,
    key: &str,
    values: &[String],
    set: &[String],
    out: &Path,
    jobs: usize,
    threads: usize,
    overwrite: bool,
    obs: &dyn RunObserver,
) -> anyhow::Result<Study> {
    if values.len() < 3 {
        anyhow::bail!(
            "--param {key}: a convergence study needs at least three values, got {}",
            values.len()
        );
    }
    let points: Vec<Point> = values
        .iter()
        .map(|v| {
            let mut o = set.to_vec();
            o.push(format!("{key}={v}"));
            Point {
                label: format!("{key}={v}"),
                overrides: o,
            }
        })
        .collect();
    let summaries = sweep::run_all(src, &points, out, jobs, threads, overwrite, obs)?;
    analyse(key, values, &summaries)
}

fn fmt(x: Option<f64>) -> String {
    x.map(|v| format!("{v:.5e}")).unwrap_or_else(|| "-".into())
}

impl Study {
    /// The table: one row per quantity with its values (finest first), the behaviour,
    /// order, extrapolated value, GCI, and, where known, the reference value with the
    /// errors of the finest run and of the extrapolation.
    pub fn table(&self) -> sweep::Table {
        let mut header = vec!["quantity".to_string()];
        header.extend(self.values.iter().map(|v| format!("{}={v}", self.key)));
        header.extend(
            [
                "behaviour",
                "order",
                "extrapolated",
                "GCI fine",
                "reference",
                "error finest",
                "error extrapolated",
            ]
            .map(String::from),
        );
        let rows = self
            .quantities
            .iter()
            .map(|q| {
                let mut row = vec![q.name.clone()];
                row.extend(q.values.iter().map(|v| fmt(*v)));
                let e = &q.estimate;
                row.push(e.behaviour.to_string());
                row.push(e.order.map(|p| format!("{p:.2}")).unwrap_or("-".into()));
                row.push(fmt(e.extrapolated));
                row.push(
                    e.gci
                        .map(|g| format!("{:.2} %", 100.0 * g))
                        .unwrap_or("-".into()),
                );
                row.push(fmt(q.reference));
                let err = |v: Option<f64>| match (v, q.reference) {
                    (Some(v), Some(r)) => fmt(Some((v - r).abs())),
                    _ => "-".into(),
                };
                row.push(err(q.values[0]));
                row.push(err(e.extrapolated));
                row
            })
            .collect();
        sweep::Table { header, rows }
    }

    /// Writes `converge.csv`, `converge.md` (the table, with the runs' particle counts and
    /// spacings) and `converge.png` into `dir`; returns the Markdown text.
    pub fn write(&self, dir: &Path) -> anyhow::Result<String> {
        let table = self.table();
        table.write_csv(dir, "converge")?;
        let mut md = format!("Convergence study over `{}`\n\n| run |", self.key);
        for v in &self.values {
            md += &format!(" {}={v} |", self.key);
        }
        md += &format!("\n|---|{}\n| particles |", "---|".repeat(self.values.len()));
        for n in &self.particles {
            md += &format!(" {n} |");
        }
        md += "\n| spacing / finest |";
        for h in &self.spacing {
            md += &format!(" {h:.4} |");
        }
        md += "\n\n";
        md += &table.markdown();
        md += &format!(
            "\nOrder, extrapolation and GCI (safety factor {}) from the finest three runs \
             (Roache 1998; Celik et al. 2008); oscillatory or divergent quantities are \
             reported as such.\n",
            convergence::SAFETY_FACTOR
        );
        files::write_atomic(&dir.join("converge.md"), |w| {
            std::io::Write::write_all(w, md.as_bytes())
        })?;
        self.figure(&dir.join("converge.png"))?;
        Ok(md)
    }

    /// The relative distance of every monotone quantity from its extrapolated value
    /// against the spacing, log-log (a straight line of slope `p`; at most 12 quantities,
    /// those with a reference first).
    fn figure(&self, path: &Path) -> std::io::Result<()> {
        let mut plot = Plot::new(
            format!("convergence over {}", self.key),
            "spacing / finest",
            "|f - f_extrapolated| / |f_extrapolated|",
        )
        .log_x()
        .log_y();
        let mut shown: Vec<&Quantity> = self
            .quantities
            .iter()
            .filter(|q| q.estimate.behaviour == Behaviour::Monotone)
            .collect();
        shown.sort_by_key(|q| q.reference.is_none());
        for q in shown.into_iter().take(12) {
            let Some(ext) = q.estimate.extrapolated else {
                continue;
            };
            let pts: Vec<(f64, f64)> = q
                .values
                .iter()
                .zip(&self.spacing)
                .filter_map(|(v, &h)| {
                    let d = ((*v)? - ext).abs() / ext.abs().max(1e-300);
                    (d > 0.0).then_some((h, d))
                })
                .collect();
            if !pts.is_empty() {
                plot = plot.series(Series::line_markers(q.name.clone(), pts));
            }
        }
        plot.write_png(path)
    }
}
