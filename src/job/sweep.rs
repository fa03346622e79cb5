//! Parametric studies: one case run over a list of values of any case key, in parallel
//! across the runs, with one table (CSV and Markdown) of every measured quantity normalised
//! to a reference run (for the chamber: the run without water).

use crate::job::observer::RunObserver;
use crate::job::run::{self, RunOptions};
use crate::job::status::{self, RunInSweep, SweepStatus};
use crate::measure::summary::{finite, Summary};
use crate::output::files;
use crate::setup::case::CaseSource;
use std::path::{Path, PathBuf};
use std::time::Duration;

/// One run of a study.
#[derive(Debug, Clone)]
pub struct Point {
    /// Label in tables and the folder name.
    pub label: String,
    /// `--set` overrides of this run.
    pub overrides: Vec<String>,
}

/// Parses the values of `--param KEY=LIST`: `a,b,c` or `start:stop:step` (inclusive).
pub fn parse_values(spec: &str) -> Result<(String, Vec<String>), String> {
    let (key, vals) = spec
        .split_once('=')
        .ok_or_else(|| format!("--param {spec}: expected KEY=v1,v2,... or KEY=start:stop:step"))?;
    let key = key.trim().to_string();
    let parts: Vec<&str> = vals.split(':').collect();
    let values: Vec<String> = if parts.len() == 3 {
        let num = |s: &str| {
            s.trim()
                .parse::<f64>()
                .map_err(|_| format!("--param {spec}: `{s}` is not a number"))
        };
        let (a, b, s) = (num(parts[0])?, num(parts[1])?, num(parts[2])?);
        if !(s > 0.0) || !(b >= a) {
            return Err(format!(
                "--param {spec}: expected start <= stop and a positive step"
            ));
        }
        let n = ((b - a) / s + 1e-9).floor() as usize;
        if n > 10_000 {
            return Err(format!("--param {spec}: more than 10000 values"));
        }
        (0..=n)
            .map(|k| format!("{}", round_sig(a + k as f64 * s)))
            .collect()
    } else {
        vals.split(',')
            .map(|v| v.trim().to_string())
            .filter(|v| !v.is_empty())
            .collect()
    };
    if values.is_empty() {
        return Err(format!("--param {spec}: no values"));
    }
    // a repeated value would run twice into one folder (`1` and `1.0` are one value)
    for (k, v) in values.iter().enumerate() {
        let same = |w: &String| match (v.parse::<f64>(), w.parse::<f64>()) {
            (Ok(a), Ok(b)) => a == b,
            _ => v == w,
        };
        if let Some(w) = values[..k].iter().find(|w| same(w)) {
            return Err(format!(
                "--param {spec}: the value `{v}` repeats `{w}`; give each value once"
            ));
        }
    }
    Ok((key, values))
}

/// Rounds away the binary noise of a range (0.1 + 0.2 -> 0.3).
fn round_sig(x: f64) -> f64 {
    if x == 0.0 {
        return 0.0;
    }
    let p = 10f64.powi(12 - x.abs().log10().ceil() as i32);
    (x * p).round() / p
}

/// Runs one case with overrides into `out`; returns its summary (also for a run that went
/// unphysical: its `status` is then `failed`). Case errors are returned as errors.
pub fn run_point(
    src: &CaseSource,
    overrides: &[String],
    out: &Path,
    quiet: bool,
    plots: bool,
    overwrite: bool,
    obs: &dyn RunObserver,
) -> anyhow::Result<Summary> {
    let c = src.parse(overrides)?;
    let opts = RunOptions {
        out: out.to_path_buf(),
        quiet,
        snapshots: true,
        plots,
        overwrite,
        checkpoint_every: Some(crate::job::checkpoint::DEFAULT_EVERY_S),
    };
    Ok(match c.dimension {
        1 => run::run_with(src.build::<1>(&c)?, &opts, obs)?.summary,
        2 => run::run_with(src.build::<2>(&c)?, &opts, obs)?.summary,
        _ => run::run_with(src.build::<3>(&c)?, &opts, obs)?.summary,
    })
}

/// Runs `points` (and the reference, when given, first in the list) `jobs` at a time,
/// each with `threads` worker threads, reporting each run's start and end to `obs`; with
/// `overwrite` a run replaces an earlier run's files in its folder
/// ([`crate::output::folder`]). Returns the summaries in order.
pub fn run_all(
    src: &CaseSource,
    points: &[Point],
    out: &Path,
    jobs: usize,
    threads: usize,
    overwrite: bool,
    obs: &dyn RunObserver,
) -> anyhow::Result<Vec<Summary>> {
    let runs: Vec<(&CaseSource, Point)> = points.iter().map(|p| (src, p.clone())).collect();
    run_many(&runs, out, jobs, threads, overwrite, obs)
}

/// [`run_all`] for runs of different cases: one pool, the runs taken in the given order.
pub fn run_many(
    runs: &[(&CaseSource, Point)],
    out: &Path,
    jobs: usize,
    threads: usize,
    overwrite: bool,
    obs: &dyn RunObserver,
) -> anyhow::Result<Vec<Summary>> {
    // check every point's case first: a typo must not cost the runs before it
    for (src, p) in runs {
        src.parse(&p.overrides)?;
        // and every run's folder: a used one must not be found after the runs before it
        crate::output::folder::OutputFolder::check(&out.join(folder_name(&p.label)), overwrite)?;
    }
    std::fs::create_dir_all(out)?;
    let jobs = jobs.max(1);
    let next = std::sync::atomic::AtomicUsize::new(0);
    let results: Vec<std::sync::Mutex<Option<anyhow::Result<Summary>>>> =
        runs.iter().map(|_| std::sync::Mutex::new(None)).collect();
    // the runs' steps go to one status, which prints a line on those running every minute
    // (a run of a sweep has no progress bar of its own)
    let status = SweepStatus::new(runs.len(), Duration::from_secs_f64(status::EVERY_S));
    std::thread::scope(|s| {
        for _ in 0..jobs.min(runs.len()) {
            s.spawn(|| {
                let pool = rayon::ThreadPoolBuilder::new()
                    .num_threads(threads.max(1))
                    .build();
                loop {
                    if crate::job::interrupt::requested().is_some() {
                        break; // a stop request: no further run starts
                    }
                    let k = next.fetch_add(1, std::sync::atomic::Ordering::SeqCst);
                    let Some((src, p)) = runs.get(k) else {
                        break;
                    };
                    let dir = out.join(folder_name(&p.label));
                    obs.message(&format!(
                        "  [{}/{}] {} -> {}",
                        k + 1,
                        runs.len(),
                        p.label,
                        dir.display()
                    ));
                    status.start(k, &p.label);
                    let run_obs = RunInSweep {
                        k,
                        status: &status,
                        outer: obs,
                    };
                    let r = match &pool {
                        Ok(pool) => pool.install(|| {
                            run_point(src, &p.overrides, &dir, false, true, overwrite, &run_obs)
                        }),
                        Err(e) => Err(anyhow::anyhow!("cannot start worker threads: {e}")),
                    };
                    status.finish(k);
                    if let Ok(v) = &r {
                        obs.message(&format!(
                            "  [{}/{}] {} {} in {:.0} s",
                            k + 1,
                            runs.len(),
                            p.label,
                            v.status,
                            v.wall_s
                        ));
                    }
                    *results[k].lock().unwrap() = Some(r);
                }
            });
        }
    });
    results
        .into_iter()
        .map(|m| {
            m.into_inner().unwrap().unwrap_or_else(|| {
                Err(match crate::job::interrupt::requested() {
                    Some(sig) => anyhow::anyhow!(
                        "not run: interrupted by {}",
                        crate::job::interrupt::name(sig)
                    ),
                    None => anyhow::anyhow!("not run"),
                })
            })
        })
        .collect()
}

/// A folder name from a label (`chamber.water=1.4` -> `chamber.water=1.4`, spaces and
/// slashes replaced).
pub fn folder_name(label: &str) -> String {
    label
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || "=.-_+".contains(c) {
                c
            } else {
                '_'
            }
        })
        .collect()
}

/// The measured quantities of one summary: `(name, value)` in table order
/// ([`Summary::measures`]).
pub fn measures(s: &Summary) -> Vec<(String, Option<f64>)> {
    s.measures()
}

/// The ratio of measure `name` of `s` (value `v`) to the reference's (`r`): `None` where
/// either is missing or the reference is zero, and for a gauge's positive impulse where
/// its positive phase ended in one run and not in the other. The two impulses then
/// integrate over different spans (measured: in the closed chamber the reference's phase
/// at gauge D ends at 0.28 ms, when the pressure dips below its first value behind the
/// shock, while behind a shield it outlasts the record, and the ratio came out 29).
fn ratio(
    name: &str,
    v: Option<f64>,
    r: Option<f64>,
    s: &Summary,
    reference: &Summary,
) -> Option<f64> {
    let (v, r) = (v?, r?);
    let ended = |x: &Summary| {
        x.gauges
            .iter()
            .find(|g| name.strip_prefix("impulse ") == Some(g.name.as_str()))
            .map(|g| g.positive_duration.is_some())
    };
    match (ended(s), ended(reference)) {
        (Some(a), Some(b)) if a != b => None,
        _ => (r != 0.0).then(|| v / r),
    }
}

/// A few lines that say what each run did relative to the reference: every measure as a
/// ratio (equilibrium pressure and peaks: below 1 = mitigated; arrivals: above 1 = delayed).
pub fn ratio_summary(points: &[Point], summaries: &[Summary], reference: &Summary) -> Vec<String> {
    let refm = measures(reference);
    points
        .iter()
        .zip(summaries)
        .map(|(p, s)| {
            // a measure that neither run has (a chamber's phase duration) is left out
            let parts: Vec<String> = measures(s)
                .into_iter()
                .zip(&refm)
                .filter_map(|((n, v), (_, r))| match (v, r) {
                    (None, None) => None,
                    _ => Some(match ratio(&n, v, *r, s, reference) {
                        Some(x) => format!("{n} x{x:.2}"),
                        None => format!("{n} -"),
                    }),
                })
                .collect();
            format!("{}: {}", p.label, parts.join(", "))
        })
        .collect()
}

/// The table of a study: one row per point with every measure, its ratio to the reference
/// (when given), the energy drift, the escaped particles and the status.
pub struct Table {
    pub header: Vec<String>,
    pub rows: Vec<Vec<String>>,
}

/// Builds the table; `reference` is the summary every measure is normalised to.
pub fn table(points: &[Point], summaries: &[Summary], reference: Option<&Summary>) -> Table {
    let names: Vec<String> = summaries
        .first()
        .map(|s| measures(s).into_iter().map(|(n, _)| n).collect())
        .unwrap_or_default();
    let refm = reference.map(|r| (r, measures(r)));
    let mut header = vec!["run".to_string()];
    for n in &names {
        header.push(n.clone());
        if refm.is_some() {
            header.push(format!("{n} / ref"));
        }
    }
    header.extend(
        [
            "settled",
            "energy_drift",
            "escaped_particles",
            "particles",
            "wall_s",
            "status",
        ]
        .map(String::from),
    );
    let fmt = |x: Option<f64>| x.map(|v| format!("{v:.4e}")).unwrap_or_else(|| "-".into());
    let rows = points
        .iter()
        .zip(summaries)
        .map(|(p, s)| {
            let mut row = vec![p.label.clone()];
            let m = measures(s);
            for (k, n) in names.iter().enumerate() {
                let v = m.iter().find(|(a, _)| a == n).and_then(|(_, v)| *v);
                row.push(fmt(v));
                if let Some((rs, r)) = &refm {
                    let rv = r.get(k).and_then(|(_, v)| *v);
                    row.push(
                        ratio(n, v, rv, s, rs)
                            .map(|x| format!("{x:.4}"))
                            .unwrap_or_else(|| "-".into()),
                    );
                }
            }
            row.push(
                s.equilibrium()
                    .map(|e| e.settled.to_string())
                    .unwrap_or_else(|| "-".into()),
            );
            row.push(fmt(finite(s.energy_drift)));
            row.push(s.escaped_particles.to_string());
            row.push(s.particles.to_string());
            row.push(format!("{:.0}", s.wall_s));
            row.push(s.status.to_string());
            row
        })
        .collect();
    Table { header, rows }
}

impl Table {
    /// Writes `NAME.csv` and `NAME.md` into `dir`; returns the Markdown text.
    pub fn write(&self, dir: &Path, name: &str) -> std::io::Result<String> {
        self.write_csv(dir, name)?;
        let md = self.markdown();
        files::write_atomic(&dir.join(format!("{name}.md")), |w| {
            std::io::Write::write_all(w, md.as_bytes())
        })?;
        Ok(md)
    }

    /// Writes `NAME.csv` into `dir` (for studies whose Markdown page holds more than the
    /// table).
    pub fn write_csv(&self, dir: &Path, name: &str) -> std::io::Result<()> {
        use std::io::Write;
        files::write_atomic(&dir.join(format!("{name}.csv")), |w| {
            writeln!(w, "{}", self.header.join(","))?;
            for r in &self.rows {
                writeln!(w, "{}", r.join(","))?;
            }
            Ok(())
        })
    }

    /// The table in Markdown.
    pub fn markdown(&self) -> String {
        let mut s = format!("| {} |\n", self.header.join(" | "));
        s += &format!("|{}\n", "---|".repeat(self.header.len()));
        for r in &self.rows {
            s += &format!("| {} |\n", r.join(" | "));
        }
        s
    }
}

/// Output folder of a sweep of `case` by default.
pub fn default_out(case: &str) -> PathBuf {
    Path::new("runs").join(format!("sweep-{case}"))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::measure::summary::{GaugeSummary, SettlingSummary, Status};

    #[test]
    fn lists_and_ranges() {
        let (k, v) = parse_values("chamber.water=0.4, 0.8,1.0").unwrap();
        assert_eq!(k, "chamber.water");
        assert_eq!(v, vec!["0.4", "0.8", "1.0"]);
        let (_, v) = parse_values("chamber.gap=0:0.3:0.1").unwrap();
        assert_eq!(v, vec!["0", "0.1", "0.2", "0.3"]);
        assert!(parse_values("chamber.gap").is_err());
        assert!(parse_values("chamber.gap=1:0:0.1").is_err());
        assert!(parse_values("chamber.gap=0:1:x").is_err());
    }

    #[test]
    fn table_normalises_by_the_reference() {
        let s = |p: f64, peak: f64| Summary {
            settling: Some(SettlingSummary {
                equilibrium_p: Some(p),
                ..Default::default()
            }),
            gauges: vec![GaugeSummary {
                name: "A".into(),
                position: vec![],
                peak_p: Some(peak),
                arrival_t: Some(1e-4),
                peak_overpressure: None,
                impulse: None,
                positive_duration: None,
                decay_time: None,
                peak_material: None,
                covered_by: Default::default(),
                chamber: None,
            }],
            status: Status::Completed,
            ..Default::default()
        };
        let pts = vec![Point {
            label: "w=1".into(),
            overrides: vec![],
        }];
        let t = table(&pts, &[s(2.0e6, 3.0e6)], Some(&s(4.0e6, 6.0e6)));
        let col = |n: &str| t.header.iter().position(|h| h == n).unwrap();
        assert_eq!(t.rows[0][col("equilibrium_p / ref")], "0.5000");
        assert_eq!(t.rows[0][col("peak A / ref")], "0.5000");
        assert_eq!(t.rows[0][col("arrival A / ref")], "1.0000");
        let lines = ratio_summary(&pts, &[s(1.0e6, 4.5e6)], &s(4.0e6, 6.0e6));
        assert_eq!(
            lines,
            vec!["w=1: equilibrium_p x0.25, peak A x0.75, arrival A x1.00".to_string()]
        );
        // impulses: compared where both positive phases ended or neither did, not where
        // one ended and the other outlasted the record
        let with = |imp: f64, dur: Option<f64>| {
            let mut x = s(2.0e6, 3.0e6);
            x.gauges[0].impulse = Some(imp);
            x.gauges[0].positive_duration = dur;
            x
        };
        let ended = with(100.0, Some(1e-4));
        for (run, expect) in [(with(50.0, Some(2e-4)), "0.5000"), (with(50.0, None), "-")] {
            let t = table(&pts, &[run], Some(&ended));
            assert_eq!(t.rows[0][col("impulse A / ref")], expect);
        }
        let t = table(&pts, &[with(50.0, None)], Some(&with(100.0, None)));
        assert_eq!(t.rows[0][col("impulse A / ref")], "0.5000");
    }
}
