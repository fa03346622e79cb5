//! The job: runs a built case to its end time with gauges, snapshots, progress reports and
//! the summary, and keeps what it had when the simulation goes unphysical.
//!
//! Three stages: the set-up ([`Running::new`]: output folder, gauges, equilibrium watch),
//! the time loop ([`time_loop`]: stepping, gauge sampling, progress events, snapshots) and
//! the outputs ([`crate::job::outputs`]: the CSV files and the summary).

use crate::engine::integrate::{Simulation, Unphysical};
use crate::job::checkpoint;
use crate::job::observer::{NoObserver, ProgressEvent, RunObserver};
use crate::job::outputs;
use crate::measure::equilibrium::Watch;
use crate::measure::gauges::Gauges;
use crate::measure::mixing::{self, ResolutionSummary, StraySample};
use crate::measure::summary::Summary;
use crate::measure::wall_loads::WallLoads;
use crate::output::csv::{self, HistoryRow};
use crate::output::files;
use crate::output::folder::OutputFolder;
use crate::setup::build::Built;
use crate::setup::schema::Case;
use std::path::{Path, PathBuf};
use std::time::Instant;

use crate::measure::gauges::GaugeTrace;

/// How to run.
#[derive(Debug, Clone)]
pub struct RunOptions {
    /// Output folder (created).
    pub out: PathBuf,
    /// No progress reports (`started`, `progress` and `finished` of the observer; its
    /// messages still come).
    pub quiet: bool,
    /// Write `.vtu`/`.pvd` snapshots.
    pub snapshots: bool,
    /// Draw the PNG figures at the end.
    pub plots: bool,
    /// Replace the files of an earlier run in `out` (only those its manifest names,
    /// [`crate::output::folder`]); without it a used folder is refused.
    pub overwrite: bool,
    /// Write a checkpoint ([`crate::job::checkpoint`]) after the first step that ends
    /// this many seconds of wall time after the last one (`None`: only when a signal
    /// stops the run).
    pub checkpoint_every: Option<f64>,
}

/// What a finished (or failed) run leaves for the caller.
pub struct RunReport<const D: usize> {
    pub sim: Simulation<D>,
    pub times: Vec<f64>,
    pub gauges: Vec<GaugeTrace>,
    pub summary: Summary,
    pub error: Option<Unphysical>,
    /// The signal that stopped the run (then `error` says so too), if one did.
    pub interrupted: Option<i32>,
}

/// Runs `built` to its end time, writing outputs into `opts.out`; reports nowhere.
pub fn run<const D: usize>(built: Built<D>, opts: &RunOptions) -> anyhow::Result<RunReport<D>> {
    run_with(built, opts, &NoObserver)
}

/// Runs `built` to its end time, writing outputs into `opts.out` and reporting to `obs`.
pub fn run_with<const D: usize>(
    built: Built<D>,
    opts: &RunOptions,
    obs: &dyn RunObserver,
) -> anyhow::Result<RunReport<D>> {
    run_inner(
        built,
        opts,
        obs,
        None::<fn(&mut Running<D>) -> Result<usize, String>>,
    )
}

/// A resumed run ([`crate::job::checkpoint`]): `built` from the checkpoint's case, its
/// state put back by `restore` (which returns the index of the next output time), then
/// on to the end in the same folder.
pub(crate) fn run_from<const D: usize>(
    built: Built<D>,
    opts: &RunOptions,
    obs: &dyn RunObserver,
    restore: impl FnOnce(&mut Running<D>) -> Result<usize, String>,
) -> anyhow::Result<RunReport<D>> {
    run_inner(built, opts, obs, Some(restore))
}

fn run_inner<const D: usize, F: FnOnce(&mut Running<D>) -> Result<usize, String>>(
    built: Built<D>,
    opts: &RunOptions,
    obs: &dyn RunObserver,
    restore: Option<F>,
) -> anyhow::Result<RunReport<D>> {
    let Built {
        sim,
        case,
        gauges,
        output_times,
        domain_min,
        domain_max,
    } = built;
    // the folder is claimed (and found writable) before the first step; a resumed run
    // goes on in its own
    let mut fixed: Vec<String> = outputs::FILES.iter().map(|s| s.to_string()).collect();
    fixed.push(format!("{}.pvd", case.name));
    let folder = match restore {
        None => OutputFolder::claim(&opts.out, opts.overwrite, fixed)?,
        Some(_) => {
            // the interrupted run's state is superseded by the resumed run's outputs
            let _ = std::fs::remove_file(opts.out.join("interrupted_state.csv"));
            OutputFolder::reopen(&opts.out)?
        }
    };
    if !opts.quiet {
        obs.started(&case.name, case.time.end);
    }
    let started = Instant::now();
    let mut r = Running::new(sim, &case, gauges, (domain_min, domain_max), folder);
    let start = match restore {
        Some(f) => f(&mut r).map_err(anyhow::Error::msg)?,
        None => 0,
    };
    let error = time_loop(&mut r, &case, &output_times, opts, obs, start)?;
    if !opts.quiet {
        obs.finished();
    }
    let wall = started.elapsed().as_secs_f64();
    let summary = outputs::write(&r, &case, opts, wall, error.as_ref())?;
    if opts.plots {
        if let Err(e) = crate::output::figures::plot_run_dir(&opts.out) {
            obs.message(&format!("warning: figures not written: {e}"));
        }
    }
    r.folder
        .finish()
        .map_err(|e| anyhow::anyhow!("{}: {e}", opts.out.display()))?;
    Ok(RunReport {
        sim: r.sim,
        times: r.gauges.times,
        gauges: r.gauges.traces,
        summary,
        error,
        interrupted: r.interrupted,
    })
}

/// A run in progress: the simulation and what is recorded along the way.
pub(crate) struct Running<const D: usize> {
    pub sim: Simulation<D>,
    /// Material names.
    pub names: Vec<String>,
    /// Total mass and energy at the start.
    pub mass0: f64,
    pub energy0: f64,
    pub gauges: Gauges<D>,
    /// The pressure on the walls' segments ([`crate::measure::wall_loads`]).
    pub walls: WallLoads<D>,
    /// Closed chambers and cases with `[equilibrium]`: the settling test.
    pub watch: Option<Watch<D>>,
    pub history: Vec<HistoryRow>,
    /// `.vtu` snapshots written: (time, file).
    pub pvd: Vec<(f64, String)>,
    /// Particle snapshots written (2D): (index, time).
    pub snapshot_times: Vec<(usize, f64)>,
    /// Sums over the steps of the real particles and of the pair interactions.
    pub particle_steps: u64,
    pub pair_count: u64,
    /// Particle counts, neighbour mass ratios and stray gas ([`mixing`]).
    pub resolution: ResolutionSummary,
    /// Whether the run holds gas and water, so that stray gas is counted.
    stray: bool,
    /// The output folder and its manifest.
    pub folder: OutputFolder,
    /// The signal that stopped the run ([`crate::job::interrupt`]), if one did.
    pub interrupted: Option<i32>,
}

impl<const D: usize> Running<D> {
    /// Evaluates the initial state and takes the first samples.
    fn new(
        mut sim: Simulation<D>,
        case: &Case,
        gauge_pts: Vec<(String, crate::vector::Vector<D>, Option<Vec<bool>>)>,
        (min, max): (crate::vector::Vector<D>, crate::vector::Vector<D>),
        folder: OutputFolder,
    ) -> Self {
        let names: Vec<String> = sim.materials.iter().map(|m| m.name.clone()).collect();
        sim.evaluate();
        let mass0 = sim.total_mass();
        let energy0 = sim.total_energy();
        // closed chambers: watch the gas pressure settle (crate::measure::equilibrium)
        let settling = case
            .equilibrium
            .or_else(|| case.chamber.as_ref().map(|_| Default::default()));
        let mut watch = settling.map(|s| Watch::new(s, &gauge_pts, sim.gas_materials()));
        let gauges = Gauges::new(gauge_pts, &sim);
        let walls = WallLoads::new(&sim, &min, &max, case.wall_loads.segment);
        let history = vec![history_row(&sim, &names)];
        let mut resolution = ResolutionSummary {
            particles_initial: mixing::particles_by_material(&sim, &names),
            ..Default::default()
        };
        let stray = mixing::can_stray(&sim);
        resolution.sample(&sim, &names, stray);
        if let Some(w) = &mut watch {
            // the first sample cannot settle the chamber (it is before the first window)
            let _ = w.push(&sim);
        }
        Running {
            sim,
            names,
            mass0,
            energy0,
            gauges,
            walls,
            watch,
            history,
            pvd: Vec::new(),
            snapshot_times: Vec::new(),
            particle_steps: 0,
            pair_count: 0,
            resolution,
            stray,
            folder,
            interrupted: None,
        }
    }

    /// Records the step just taken: history, counts, gauges, progress, the settling test.
    /// Returns true when the chamber has settled and the run stops here.
    fn record(&mut self, obs: &dyn RunObserver, opts: &RunOptions, t_end: f64) -> bool {
        let sim = &self.sim;
        self.history.push(history_row(sim, &self.names));
        self.particle_steps += sim.updates;
        self.pair_count += sim.pairs;
        self.gauges.sample(sim);
        self.walls.sample(sim);
        if sim.step.is_multiple_of(mixing::RATIO_EVERY) {
            self.resolution.sample(sim, &self.names, self.stray);
        }
        if !opts.quiet {
            let (who, why) = sim.dt_limiter;
            obs.progress(&ProgressEvent {
                step: sim.step,
                t: sim.t,
                t_end,
                dt: sim.dt,
                limiter: why,
                limiting_particle: sim.particles.id.get(who).copied().unwrap_or(0),
                particles: sim.particles.n_real,
            });
        }
        self.watch.as_mut().is_some_and(|w| w.push(sim))
    }

    /// Writes snapshot `k` of the current state: the 1D profile, the 2D particles and the
    /// ParaView file.
    fn snapshot(&mut self, k: usize, case: &Case, opts: &RunOptions) -> std::io::Result<()> {
        let (sim, out) = (&self.sim, &opts.out);
        let count = self.resolution.sample(sim, &self.names, self.stray);
        if self.stray {
            self.resolution
                .stray_particles
                .push(StraySample { t: sim.t, count });
        }
        if let Some(s) = mixing::shield_sample(sim) {
            self.resolution.shield.push(s);
        }
        // the snapshot's files go into the manifest before they are written
        let mut names = Vec::new();
        match D {
            1 => names.push(format!("profile_{k:04}.csv")),
            2 => names.push(format!("particles_{k:04}.csv")),
            _ => {}
        }
        if opts.snapshots {
            names.push(format!("snap_{k:04}.vtu"));
        }
        self.folder.add(names)?;
        if D == 1 {
            let exact = case.reference.as_ref().and_then(|r| r.exact_1d(sim.t));
            csv::write_profile(
                &out.join(format!("profile_{k:04}.csv")),
                &sim.particles,
                sim.t,
                exact.as_deref(),
            )?;
        }
        if D == 2 {
            // particle snapshots for the scatter figures (paper Figs. 7, 11-16)
            files::write_particles_csv(
                &out.join(format!("particles_{k:04}.csv")),
                &sim.particles,
                &self.names,
            )?;
            self.snapshot_times.push((k, sim.t));
            csv::write_snapshot_index(&out.join("snapshots.csv"), &self.snapshot_times)?;
        }
        if opts.snapshots {
            let file = format!("snap_{k:04}.vtu");
            files::write_vtu(&out.join(&file), &sim.particles, sim.t)?;
            self.pvd.push((sim.t, file));
            files::write_pvd(&out.join(format!("{}.pvd", case.name)), &self.pvd)?;
        }
        Ok(())
    }
}

/// Steps to every output time in turn, writing a snapshot at each; stops early when the
/// chamber settles. Returns why the run stopped before its end, if it did.
fn time_loop<const D: usize>(
    r: &mut Running<D>,
    case: &Case,
    output_times: &[f64],
    opts: &RunOptions,
    obs: &dyn RunObserver,
    start: usize,
) -> std::io::Result<Option<Unphysical>> {
    let mut next_out = start;
    let mut last_checkpoint = Instant::now();
    // individual time steps keep state between steps that a checkpoint does not hold
    let can_checkpoint = r.sim.stepping.levels == 0;
    while next_out < output_times.len() {
        let target = output_times[next_out];
        if let Some(sig) = crate::job::interrupt::requested() {
            // after a whole step: the records so far are written as an interrupted run,
            // with a checkpoint to resume from
            r.interrupted = Some(sig);
            if can_checkpoint {
                checkpoint::write(r, case, opts, next_out)?;
            }
            return Ok(Some(Unphysical {
                step: r.sim.step,
                t: r.sim.t,
                id: 0,
                position: vec![],
                what: format!(
                    "interrupted by {} before t = {target:e} s",
                    crate::job::interrupt::name(sig)
                ),
            }));
        }
        let sim = &mut r.sim;
        if sim.step >= case.time.max_steps {
            return Ok(Some(Unphysical {
                step: sim.step,
                t: sim.t,
                id: 0,
                position: vec![],
                what: format!(
                    "time.max_steps = {} reached before t = {target:e} s",
                    case.time.max_steps
                ),
            }));
        }
        let remaining = target - sim.t;
        // avoid a sliver step just before an output time
        let limit = if remaining < 1.5 * sim.dt.max(0.0) && sim.dt > 0.0 {
            remaining.min(sim.dt.max(remaining * 0.5))
        } else {
            remaining
        };
        if let Err(e) = sim.advance(limit) {
            return Ok(Some(e));
        }
        let settled_now = r.record(obs, opts, case.time.end);
        if settled_now || r.sim.t >= target * (1.0 - 1e-12) - 1e-300 {
            r.snapshot(next_out, case, opts)?;
            next_out += 1;
        }
        if settled_now {
            break;
        }
        if let Some(every) = opts.checkpoint_every {
            if can_checkpoint && last_checkpoint.elapsed().as_secs_f64() >= every {
                checkpoint::write(r, case, opts, next_out)?;
                last_checkpoint = Instant::now();
            }
        }
    }
    Ok(None)
}

/// One row of history.csv: time, energies, burnt fraction and what limited the step.
fn history_row<const D: usize>(sim: &Simulation<D>, names: &[String]) -> HistoryRow {
    let (k, i) = sim.energies();
    let b = crate::physics::detonation::burnt_fraction(&sim.particles, sim.t).unwrap_or(f64::NAN);
    let (who, why) = sim.dt_limiter;
    let mat = sim
        .particles
        .mat
        .get(who)
        .and_then(|&m| names.get(m as usize))
        .cloned()
        .unwrap_or_default();
    HistoryRow {
        values: [sim.t, sim.dt, k, i, k + i, b],
        limiter: (why, mat),
    }
}

/// Default output folder for a case: `runs/NAME`.
pub fn default_out(case: &str) -> PathBuf {
    Path::new("runs").join(case)
}
