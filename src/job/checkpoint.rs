//! Checkpoints: the complete state of a run written atomically into its folder
//! (`checkpoint.bin`), and the resumed run that continues from it and ends with the same
//! `final.csv`, `gauges.csv` and `history.csv` as the run that was not interrupted.
//!
//! A checkpoint holds the validated case (the simulation is rebuilt from it), the
//! simulation's dynamic state ([`crate::engine::integrate::state`]), every record of the
//! run (history, gauge traces, the equilibrium monitor, the snapshots written, the
//! counters) and the index of the next output time, in `bincode` (every number as its
//! exact bits, NaN and infinities included).

use crate::engine::integrate::state::SimState;
use crate::job::observer::RunObserver;
use crate::job::run::{RunOptions, RunReport, Running};
use crate::measure::equilibrium::Monitor;
use crate::measure::mixing::ResolutionSummary;
use crate::output::csv::HistoryRow;
use crate::output::files;
use crate::setup::case::CaseSource;
use crate::setup::schema::Case;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// The checkpoint's file name in the output folder.
pub const FILE: &str = "checkpoint.bin";

/// Seconds of wall time between checkpoints unless told otherwise (`blastsph run`, and
/// every run of a sweep or of the paper's reproduction): only runs longer than this write
/// one before they end.
pub const DEFAULT_EVERY_S: f64 = 600.0;

/// Format version of [`Checkpoint`] (4: the counters of the volume-adaptive gas).
const VERSION: u32 = 4;

/// Everything a resumed run needs.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Checkpoint<const D: usize> {
    pub version: u32,
    /// `D` (read first, through [`Header`]).
    pub dimension: usize,
    /// The validated case, as TOML (its tagged tables do not pass through `bincode`).
    pub case: String,
    /// Write `.vtu`/`.pvd` snapshots and figures, as the interrupted run did.
    pub snapshots: bool,
    pub plots: bool,
    pub checkpoint_every: Option<f64>,
    /// Index of the next output time.
    pub next_out: usize,
    pub sim: SimState<D>,
    pub run: RunState,
}

/// The first fields of every [`Checkpoint`], whatever its dimension.
#[derive(Debug, Clone, Copy, Serialize, Deserialize)]
struct Header {
    version: u32,
    dimension: usize,
}

/// The records of a [`Running`].
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct RunState {
    /// `(values, limiter, material)` of each history row.
    pub history: Vec<([f64; 6], String, String)>,
    pub gauge_times: Vec<f64>,
    pub gauge_p: Vec<Vec<f64>>,
    pub gauge_material: Vec<Vec<u16>>,
    /// The wall segments' sample times and records.
    pub wall_times: Vec<f64>,
    pub wall_p: Vec<Vec<f64>>,
    pub monitor: Option<Monitor>,
    pub gas_avg: Option<Vec<(f64, f64)>>,
    pub pvd: Vec<(f64, String)>,
    pub snapshot_times: Vec<(usize, f64)>,
    pub particle_steps: u64,
    pub pair_count: u64,
    pub mass0: f64,
    pub energy0: f64,
    pub resolution: ResolutionSummary,
}

/// Writes the checkpoint of `r` (about to step towards output `next_out`) into its folder.
pub(crate) fn write<const D: usize>(
    r: &Running<D>,
    case: &Case,
    opts: &RunOptions,
    next_out: usize,
) -> std::io::Result<()> {
    let cp = Checkpoint {
        version: VERSION,
        dimension: D,
        case: toml::to_string(case).map_err(std::io::Error::other)?,
        snapshots: opts.snapshots,
        plots: opts.plots,
        checkpoint_every: opts.checkpoint_every,
        next_out,
        sim: r.sim.state(),
        run: RunState {
            history: r
                .history
                .iter()
                .map(|h| (h.values, h.limiter.0.to_string(), h.limiter.1.clone()))
                .collect(),
            gauge_times: r.gauges.times.clone(),
            gauge_p: r.gauges.traces.iter().map(|t| t.p.clone()).collect(),
            gauge_material: r.gauges.traces.iter().map(|t| t.material.clone()).collect(),
            wall_times: r.walls.times.clone(),
            wall_p: r.walls.traces.iter().map(|t| t.p.clone()).collect(),
            monitor: r.watch.as_ref().map(|w| w.monitor.clone()),
            gas_avg: r.watch.as_ref().map(|w| w.gas_avg.clone()),
            pvd: r.pvd.clone(),
            snapshot_times: r.snapshot_times.clone(),
            particle_steps: r.particle_steps,
            pair_count: r.pair_count,
            mass0: r.mass0,
            energy0: r.energy0,
            resolution: r.resolution.clone(),
        },
    };
    let path = opts.out.join(FILE);
    files::write_atomic(&path, |w| {
        bincode::serialize_into(&mut *w, &cp).map_err(std::io::Error::other)
    })
}

/// The step limiter's name as the `'static` string the history rows hold (the names are
/// the few of `engine::step_control`; each distinct one is kept once).
fn static_name(s: String, known: &mut Vec<&'static str>) -> &'static str {
    if let Some(k) = known.iter().find(|k| **k == s) {
        return k;
    }
    let k: &'static str = Box::leak(s.into_boxed_str());
    known.push(k);
    k
}

/// Puts the records of `st` into `r` (built from the same case).
fn restore_run<const D: usize>(r: &mut Running<D>, st: RunState) -> Result<(), String> {
    let mut known = Vec::new();
    r.history = st
        .history
        .into_iter()
        .map(|(values, lim, mat)| HistoryRow {
            values,
            limiter: (static_name(lim, &mut known), mat),
        })
        .collect();
    if st.gauge_p.len() != r.gauges.traces.len() {
        return Err("the saved gauges do not match the case's".into());
    }
    r.gauges.times = st.gauge_times;
    if st.gauge_material.len() != r.gauges.traces.len() {
        return Err("the saved gauges do not match the case's".into());
    }
    for ((t, p), m) in r
        .gauges
        .traces
        .iter_mut()
        .zip(st.gauge_p)
        .zip(st.gauge_material)
    {
        t.p = p;
        t.material = m;
    }
    if st.wall_p.len() != r.walls.traces.len() {
        return Err("the saved wall segments do not match the case's".into());
    }
    r.walls.times = st.wall_times;
    for (t, p) in r.walls.traces.iter_mut().zip(st.wall_p) {
        t.p = p;
    }
    match (&mut r.watch, st.monitor, st.gas_avg) {
        (Some(w), Some(m), Some(g)) => {
            w.monitor = m;
            w.gas_avg = g;
        }
        (None, None, None) => {}
        _ => return Err("the saved equilibrium monitor does not match the case".into()),
    }
    r.pvd = st.pvd;
    r.snapshot_times = st.snapshot_times;
    r.particle_steps = st.particle_steps;
    r.pair_count = st.pair_count;
    r.mass0 = st.mass0;
    r.energy0 = st.energy0;
    r.resolution = st.resolution;
    Ok(())
}

/// Resumes the run whose folder is `dir` from its checkpoint, writing into the same
/// folder, and returns its summary and error as [`crate::job::run::run_with`] does.
/// `quiet` silences the progress reports.
pub fn resume(dir: &Path, quiet: bool, obs: &dyn RunObserver) -> anyhow::Result<Resumed> {
    let path = dir.join(FILE);
    let bytes =
        std::fs::read(&path).map_err(|e| anyhow::anyhow!("cannot read {}: {e}", path.display()))?;
    let bad =
        |e: bincode::Error| anyhow::anyhow!("{}: not a blastsph checkpoint ({e})", path.display());
    let head: Header = bincode::deserialize(&bytes).map_err(bad)?;
    if head.version != VERSION {
        anyhow::bail!(
            "{}: checkpoint version {}, this program reads {VERSION}",
            path.display(),
            head.version
        );
    }
    let src = CaseSource {
        file: path.display().to_string(),
        text: String::new(),
    };
    Ok(match head.dimension {
        1 => Resumed::D1(resume_d::<1>(&src, &bytes, dir, quiet, obs)?),
        2 => Resumed::D2(resume_d::<2>(&src, &bytes, dir, quiet, obs)?),
        3 => Resumed::D3(resume_d::<3>(&src, &bytes, dir, quiet, obs)?),
        d => anyhow::bail!("{}: dimension {d}", path.display()),
    })
}

/// A resumed run's report, by dimension.
pub enum Resumed {
    D1(RunReport<1>),
    D2(RunReport<2>),
    D3(RunReport<3>),
}

fn resume_d<const D: usize>(
    src: &CaseSource,
    bytes: &[u8],
    dir: &Path,
    quiet: bool,
    obs: &dyn RunObserver,
) -> anyhow::Result<RunReport<D>> {
    let cp: Checkpoint<D> = bincode::deserialize(bytes)
        .map_err(|e| anyhow::anyhow!("{}: not a blastsph checkpoint ({e})", src.file))?;
    let opts = RunOptions {
        out: dir.to_path_buf(),
        quiet,
        snapshots: cp.snapshots,
        plots: cp.plots,
        overwrite: false,
        checkpoint_every: cp.checkpoint_every,
    };
    let case: Case = toml::from_str(&cp.case)
        .map_err(|e| anyhow::anyhow!("{}: the saved case does not read back: {e}", src.file))?;
    let built = src.build::<D>(&case)?;
    let (sim, run, next_out) = (cp.sim, cp.run, cp.next_out);
    crate::job::run::run_from(built, &opts, obs, |r| {
        r.sim.restore(sim)?;
        restore_run(r, run)?;
        Ok(next_out)
    })
}
