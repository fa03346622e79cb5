//! The job: runs a built case to its end time with gauges, snapshots, progress reports and
//! the summary, and keeps what it had when the simulation goes unphysical.

use crate::engine::integrate::{Simulation, Unphysical};
use crate::measure::equilibrium;
use crate::output::files;
use crate::setup::build::Built;
use crate::vector::Vector;
use serde_json::json;
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// How to run.
#[derive(Debug, Clone)]
pub struct RunOptions {
    /// Output folder (created).
    pub out: PathBuf,
    /// No progress output.
    pub quiet: bool,
    /// Write `.vtu`/`.pvd` snapshots.
    pub snapshots: bool,
    /// Draw the PNG figures at the end.
    pub plots: bool,
}

/// Pressure history of one gauge.
#[derive(Debug, Clone)]
pub struct GaugeTrace {
    pub name: String,
    pub position: Vec<f64>,
    /// Pressure, Pa, at each sample time (NaN where no particle covers the point).
    pub p: Vec<f64>,
}

impl GaugeTrace {
    /// Largest pressure, Pa.
    pub fn peak(&self) -> f64 {
        self.p
            .iter()
            .cloned()
            .filter(|x| x.is_finite())
            .fold(f64::NEG_INFINITY, f64::max)
    }

    /// Shock arrival time, s: the first time the pressure has risen half-way from its
    /// initial value to its peak (the middle of the smeared shock front). `None` when the
    /// pressure never rises.
    pub fn arrival(&self, t: &[f64]) -> Option<f64> {
        let p0 = *self.p.iter().find(|x| x.is_finite())?;
        let peak = self.peak();
        if !(peak > p0 + 1e-9 * p0.abs().max(1e-30)) {
            return None;
        }
        let half = p0 + 0.5 * (peak - p0);
        let k = self.p.iter().position(|&x| x >= half)?;
        if k == 0 {
            return Some(t[0]);
        }
        // linear interpolation between the samples around the crossing
        let (pa, pb) = (self.p[k - 1], self.p[k]);
        let f = if pb > pa {
            (half - pa) / (pb - pa)
        } else {
            1.0
        };
        Some(t[k - 1] + f * (t[k] - t[k - 1]))
    }

    /// The incident shock (chamber gauges): its arrival time, s, the first time the
    /// pressure reaches twice its initial value (linearly interpolated between samples),
    /// and its peak, Pa, the largest pressure within `window` s after the arrival.
    /// `None` when the pressure never doubles.
    pub fn incident(&self, t: &[f64], window: f64) -> Option<(f64, f64)> {
        let p0 = *self.p.iter().find(|x| x.is_finite())?;
        let level = 2.0 * p0;
        let k = self.p.iter().position(|&x| x >= level)?;
        let ta = if k == 0 {
            t[0]
        } else {
            let (pa, pb) = (self.p[k - 1], self.p[k]);
            let f = if pb > pa && pa.is_finite() {
                (level - pa) / (pb - pa)
            } else {
                1.0
            };
            t[k - 1] + f * (t[k] - t[k - 1])
        };
        let peak = self.p[k..]
            .iter()
            .zip(&t[k..])
            .take_while(|(_, &tt)| tt <= ta + window)
            .map(|(&x, _)| x)
            .filter(|x| x.is_finite())
            .fold(f64::NEG_INFINITY, f64::max);
        Some((ta, peak))
    }
}

/// What a finished (or failed) run leaves for the caller.
pub struct RunReport<const D: usize> {
    pub sim: Simulation<D>,
    pub times: Vec<f64>,
    pub gauges: Vec<GaugeTrace>,
    pub summary: serde_json::Value,
    pub error: Option<Unphysical>,
}

/// A progress reporter: a bar on a terminal, a plain line every 10 s otherwise.
struct Progress {
    bar: Option<indicatif::ProgressBar>,
    quiet: bool,
    last: Instant,
    t_end: f64,
    started: Instant,
}

impl Progress {
    fn new(quiet: bool, t_end: f64, name: &str) -> Self {
        let bar = (!quiet && std::io::stderr().is_terminal()).then(|| {
            let b = indicatif::ProgressBar::new(1000);
            b.set_style(
                indicatif::ProgressStyle::with_template("{prefix} [{bar:40}] {msg} ETA {eta}")
                    .unwrap()
                    .progress_chars("=> "),
            );
            b.set_prefix(name.to_string());
            b
        });
        Progress {
            bar,
            quiet,
            last: Instant::now(),
            t_end,
            started: Instant::now(),
        }
    }

    /// Reports progress; `detail` (the step and what limits it) is called only when a line
    /// is printed.
    fn update(&mut self, step: u64, t: f64, detail: impl FnOnce() -> String) {
        let frac = (t / self.t_end).clamp(0.0, 1.0);
        if let Some(b) = &self.bar {
            if step.is_multiple_of(16) {
                b.set_position((frac * 1000.0) as u64);
                b.set_message(format!("step {step} t = {t:.4e} s"));
            }
        } else if !self.quiet && self.last.elapsed().as_secs_f64() >= 10.0 {
            self.last = Instant::now();
            let el = self.started.elapsed().as_secs_f64();
            let eta = if frac > 0.0 {
                el * (1.0 - frac) / frac
            } else {
                f64::NAN
            };
            eprintln!(
                "  step {step}  t = {t:.4e} s  ({:.1} %)  elapsed {el:.0} s  ETA {eta:.0} s  {}",
                100.0 * frac,
                detail()
            );
        }
    }

    fn finish(&self) {
        if let Some(b) = &self.bar {
            b.finish_and_clear();
        }
    }
}

/// Runs `built` to its end time, writing outputs into `opts.out`.
pub fn run<const D: usize>(built: Built<D>, opts: &RunOptions) -> anyhow::Result<RunReport<D>> {
    let Built {
        mut sim,
        case,
        gauges: gauge_pts,
        output_times,
        ..
    } = built;
    std::fs::create_dir_all(&opts.out)
        .map_err(|e| anyhow::anyhow!("cannot create output folder {}: {e}", opts.out.display()))?;
    let names: Vec<String> = sim.materials.iter().map(|m| m.name.clone()).collect();
    let mut progress = Progress::new(opts.quiet, case.time.end, &case.name);
    let started = Instant::now();
    sim.evaluate();
    let mass0 = sim.total_mass();
    let energy0 = sim.total_energy();
    let mut times = vec![0.0];
    let gas = sim.gas_materials();
    let mut traces: Vec<GaugeTrace> = gauge_pts
        .iter()
        .map(|(n, x, mask)| GaugeTrace {
            name: n.clone(),
            position: x.to_vec(),
            p: vec![sample(&sim, x, mask.as_deref())],
        })
        .collect();
    let mut pvd: Vec<(f64, String)> = Vec::new();
    let mut snapshot_times: Vec<(usize, f64)> = Vec::new();
    let mut history = vec![history_row(&sim, &names)];
    let mut next_out = 0usize;
    let mut particle_steps: u64 = 0;
    let mut pair_count: u64 = 0;
    let mut error = None;
    // closed chambers: watch the gas pressure settle (crate::measure::equilibrium)
    let settling = case
        .equilibrium
        .or_else(|| case.chamber.as_ref().map(|_| Default::default()));
    let mut monitor = settling.map(|s| equilibrium::Monitor::new(s, gauge_pts.len()));
    // what each gauge reads for the settling test (equilibrium.reads)
    let eq_masks: Vec<Option<&[bool]>> = gauge_pts
        .iter()
        .map(|(_, _, mask)| match settling.map(|s| s.reads) {
            Some(equilibrium::Reads::Gas) => Some(gas.as_slice()),
            _ => mask.as_deref(),
        })
        .collect();
    let eq_readings = |sim: &Simulation<D>| -> Vec<f64> {
        gauge_pts
            .iter()
            .zip(&eq_masks)
            .map(|((_, x, _), mask)| sample(sim, x, *mask))
            .collect()
    };
    let mut gas_avg: Vec<(f64, f64)> = Vec::new();
    if let Some(m) = &mut monitor {
        m.push(sim.t, &eq_readings(&sim));
        gas_avg.push((gas_pressure(&sim, &gas).0, kinetic_fraction(&sim)));
    }
    while next_out < output_times.len() {
        let target = output_times[next_out];
        if sim.step >= case.time.max_steps {
            error = Some(Unphysical {
                step: sim.step,
                t: sim.t,
                id: 0,
                position: vec![],
                what: format!(
                    "time.max_steps = {} reached before t = {target:e} s",
                    case.time.max_steps
                ),
            });
            break;
        }
        let remaining = target - sim.t;
        // avoid a sliver step just before an output time
        let limit = if remaining < 1.5 * sim.dt.max(0.0) && sim.dt > 0.0 {
            remaining.min(sim.dt.max(remaining * 0.5))
        } else {
            remaining
        };
        match sim.advance(limit) {
            Ok(_) => {}
            Err(e) => {
                error = Some(e);
                break;
            }
        }
        history.push(history_row(&sim, &names));
        particle_steps += sim.particles.n_real as u64;
        pair_count += sim.pairs;
        times.push(sim.t);
        for (tr, (_, x, mask)) in traces.iter_mut().zip(&gauge_pts) {
            tr.p.push(sample(&sim, x, mask.as_deref()));
        }
        progress.update(sim.step, sim.t, || {
            let (who, why) = sim.dt_limiter;
            format!(
                "dt = {:.2e} s ({why}, particle {}), {} particles",
                sim.dt,
                sim.particles.id.get(who).copied().unwrap_or(0),
                sim.particles.n_real
            )
        });
        let mut settled_now = false;
        if let Some(m) = &mut monitor {
            settled_now = m.push(sim.t, &eq_readings(&sim)) && m.params.stop;
            gas_avg.push((gas_pressure(&sim, &gas).0, kinetic_fraction(&sim)));
        }
        if settled_now || sim.t >= target * (1.0 - 1e-12) - 1e-300 {
            if D == 1 {
                write_profile(
                    &opts.out.join(format!("profile_{next_out:04}.csv")),
                    &sim,
                    case.reference.as_ref(),
                )?;
            }
            if D == 2 {
                // particle snapshots for the scatter figures (paper Figs. 7, 11-16)
                files::write_particles_csv(
                    &opts.out.join(format!("particles_{next_out:04}.csv")),
                    &sim.particles,
                    &names,
                )?;
                snapshot_times.push((next_out, sim.t));
                write_snapshot_index(&opts.out.join("snapshots.csv"), &snapshot_times)?;
            }
            if opts.snapshots {
                let file = format!("snap_{next_out:04}.vtu");
                files::write_vtu(&opts.out.join(&file), &sim.particles, sim.t)?;
                pvd.push((sim.t, file));
                files::write_pvd(&opts.out.join(format!("{}.pvd", case.name)), &pvd)?;
            }
            next_out += 1;
        }
        if settled_now {
            break;
        }
    }
    progress.finish();
    let wall = started.elapsed().as_secs_f64();
    let gnames: Vec<String> = traces.iter().map(|g| g.name.clone()).collect();
    let gp: Vec<Vec<f64>> = traces.iter().map(|g| g.p.clone()).collect();
    files::write_gauges_csv(&opts.out.join("gauges.csv"), &gnames, &times, &gp)?;
    write_history(&opts.out.join("history.csv"), &history)?;
    let (state_file, stale) = if error.is_some() {
        ("failed_state.csv", "final.csv")
    } else {
        ("final.csv", "failed_state.csv")
    };
    // a file left by an earlier run into the same folder must not pass for this run's
    let _ = std::fs::remove_file(opts.out.join(stale));
    files::write_particles_csv(&opts.out.join(state_file), &sim.particles, &names)?;
    let mass1 = sim.total_mass();
    let energy1 = sim.total_energy();
    let threads = rayon::current_num_threads();
    let summary = json!({
        "case": case.name,
        "status": if error.is_some() { "failed" } else { "completed" },
        "error": error.as_ref().map(|e| e.to_string()),
        "dimension": D,
        "particles": sim.particles.n_real,
        "fixed_particles": sim.particles.n_fixed_end - sim.particles.n_real,
        "steps": sim.step,
        "t_end": sim.t,
        "wall_s": wall,
        "threads": threads,
        "particle_steps_per_s": particle_steps as f64 / wall.max(1e-9),
        "pair_interactions_per_s": pair_count as f64 / wall.max(1e-9),
        "mass_drift": (mass1 - mass0) / mass0,
        "energy_initial": energy0,
        "energy_final": energy1,
        "energy_drift": (energy1 - energy0) / energy0.abs().max(1e-300),
        "mass_by_material": names.iter().zip(sim.mass_by_material()).filter(|(_, m)| *m > 0.0)
            .map(|(n, m)| (n.clone(), json!(m))).collect::<serde_json::Map<_, _>>(),
        "counters": sim.counters,
        "gauges": traces.iter().map(|g| gauge_json(g, &times, case.chamber.as_ref()))
            .collect::<Vec<_>>(),
        "escaped_particles": escaped_particles(&sim, &case.domain),
        "wall_repulsion_work": sim.wall_work,
        "output_folder": opts.out.display().to_string(),
    });
    let mut summary = summary;
    if let Some(m) = &monitor {
        let eq = m.result();
        summary["equilibrium_p"] = json!(eq.map(|e| finite_or_null(e.p)));
        summary["equilibrium"] = json!({
            "p": eq.map(|e| finite_or_null(e.p)),
            "t": eq.map(|e| e.t),
            "settled": eq.is_some_and(|e| e.settled),
            "spread": eq.map(|e| finite_or_null(e.spread)),
            "window": m.params.window,
            "tolerance": m.params.tolerance,
            "reads": m.params.reads,
            "definition": "window mean of the mean gauge pressure once, over the trailing \
                window, the gauges' time means agree within the tolerance ((max - min)/mean) \
                and the mean gauge pressure stays within the tolerance of its window mean",
            "gas_volume_average_p": gas_avg.last().map(|g| finite_or_null(g.0)),
            "kinetic_fraction": gas_avg.last().map(|g| finite_or_null(g.1)),
        });
        // REFERENCE.md section 4: without water, 0.3 E/A <= p_eq <= 0.4 E/A
        let only_gas = names
            .iter()
            .zip(sim.mass_by_material())
            .zip(&gas)
            .all(|((_, m), &g)| g || m == 0.0);
        if only_gas {
            let area: f64 = (0..D)
                .map(|k| case.domain.max[k] - case.domain.min[k])
                .product();
            let (lo, hi) = equilibrium::energy_bracket(energy0, area);
            let p = eq.map_or(f64::NAN, |e| e.p);
            let pv = gas_avg.last().map_or(f64::NAN, |g| g.0);
            summary["equilibrium"]["energy_bracket"] = json!({
                "low": lo,
                "high": hi,
                "within": p >= lo && p <= hi,
                "gas_volume_average_within": pv >= lo && pv <= hi,
            });
        }
        write_equilibrium_csv(&opts.out.join("equilibrium.csv"), m, &traces, &gas_avg)?;
    }
    if let Some(r) = &case.reference {
        let peaks: Vec<crate::measure::verify::GaugePeak> = traces
            .iter()
            .map(|g| {
                (
                    g.name.clone(),
                    g.position.iter().map(|x| x * x).sum::<f64>().sqrt(),
                    g.peak(),
                )
            })
            .collect();
        summary["verification"] = crate::measure::verify::compare(r, &sim.particles, sim.t, &peaks);
        if let crate::measure::verify::Reference::Cole { .. } = r {
            write_cole_csv(
                &opts.out.join("peaks.csv"),
                &summary["verification"]["peaks"],
            )?;
        }
    }
    files::write_json(&opts.out.join("summary.json"), &summary)?;
    if opts.plots {
        if let Err(e) = crate::output::figures::plot_run_dir(&opts.out) {
            eprintln!("warning: figures not written: {e}");
        }
    }
    Ok(RunReport {
        sim,
        times,
        gauges: traces,
        summary,
        error,
    })
}

/// `peaks.csv`: gauge, R/a, R (m), SPH peak (Pa), Cole peak (Pa), ratio.
fn write_cole_csv(path: &Path, rows: &serde_json::Value) -> std::io::Result<()> {
    use std::io::Write;
    files::write_atomic(path, |w| {
        writeln!(w, "gauge,r_over_a,r,peak_sph,peak_cole,ratio")?;
        for r in rows.as_array().into_iter().flatten() {
            writeln!(
                w,
                "{},{},{},{},{},{}",
                r["gauge"].as_str().unwrap_or(""),
                r["r_over_a"],
                r["r"],
                r["peak_sph"],
                r["peak_cole"],
                r["ratio"]
            )?;
        }
        Ok(())
    })
}

/// Volume-averaged gas pressure and its relative spread over the gas particles (see
/// [`equilibrium`]); `gas[m]` says whether material `m` is a gas.
fn gas_pressure<const D: usize>(sim: &Simulation<D>, gas: &[bool]) -> (f64, f64) {
    let p = &sim.particles;
    equilibrium::volume_average(
        (0..p.n_real)
            .filter(|&i| gas[p.mat[i] as usize])
            .map(|i| (p.m[i] / p.rho[i], p.p[i])),
    )
}

/// Real particles outside the domain box (a wall crossing also stops the run).
fn escaped_particles<const D: usize>(
    sim: &Simulation<D>,
    domain: &crate::setup::schema::Domain,
) -> usize {
    let p = &sim.particles;
    (0..p.n_real)
        .filter(|&i| (0..D).any(|k| !(p.x[i][k] >= domain.min[k] && p.x[i][k] <= domain.max[k])))
        .count()
}

/// `snapshots.csv`: index and time (s) of every `particles_NNNN.csv`.
fn write_snapshot_index(path: &Path, s: &[(usize, f64)]) -> std::io::Result<()> {
    use std::io::Write;
    files::write_atomic(path, |w| {
        writeln!(w, "index,t")?;
        for (k, t) in s {
            writeln!(w, "{k},{t:e}")?;
        }
        Ok(())
    })
}

/// `equilibrium.csv`: t, mean gauge pressure, the gauges' instantaneous spread,
/// volume-averaged gas pressure, kinetic energy fraction, then each gauge's reading for the
/// settling test (Pa; `equilibrium.reads`).
fn write_equilibrium_csv(
    path: &Path,
    m: &equilibrium::Monitor,
    traces: &[GaugeTrace],
    gas: &[(f64, f64)],
) -> std::io::Result<()> {
    use std::io::Write;
    files::write_atomic(path, |w| {
        write!(
            w,
            "t,p_gauges,gauge_spread,p_gas_volume_average,kinetic_fraction"
        )?;
        for g in traces {
            write!(w, ",{}", g.name)?;
        }
        writeln!(w)?;
        for (k, (r, g)) in m.samples().iter().zip(gas).enumerate() {
            write!(w, "{:e},{:e},{:e},{:e},{:e}", r.0, r.1, r.2, g.0, g.1)?;
            for p in m.readings(k) {
                write!(w, ",{p:e}")?;
            }
            writeln!(w)?;
        }
        Ok(())
    })
}

/// One gauge in `summary.json`. Chamber gauges: the incident shock's arrival and peak
/// ([`GaugeTrace::incident`] with the chamber's `peak_window`), beside the largest pressure
/// of the whole record (`max_p`); other cases: the record's peak and the half-rise
/// arrival ([`GaugeTrace::arrival`]).
fn gauge_json(
    g: &GaugeTrace,
    times: &[f64],
    chamber: Option<&crate::setup::chamber::ChamberSpec>,
) -> serde_json::Value {
    match chamber {
        Some(c) => {
            let inc = g.incident(times, c.peak_window);
            json!({
                "name": g.name,
                "position": g.position,
                "peak_p": inc.map(|(_, p)| finite_or_null(p)),
                "arrival_t": inc.map(|(t, _)| t),
                "max_p": finite_or_null(g.peak()),
                "definition": "arrival: first time the gauge pressure reaches twice its initial \
                    value; peak: largest pressure within chamber.peak_window after it",
            })
        }
        None => json!({
            "name": g.name,
            "position": g.position,
            "peak_p": finite_or_null(g.peak()),
            "arrival_t": g.arrival(times),
        }),
    }
}

/// Kinetic energy over total energy.
fn kinetic_fraction<const D: usize>(sim: &Simulation<D>) -> f64 {
    let (k, i) = sim.energies();
    k / (k + i)
}

/// One row of history.csv: time, energies, burnt fraction and what limited the step.
struct HistoryRow {
    /// (t, dt, kinetic, internal, total energy, burnt fraction).
    values: [f64; 6],
    /// The criterion that set the stable step and the material of the particle it came from.
    limiter: (&'static str, String),
}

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

fn write_history(path: &Path, rows: &[HistoryRow]) -> std::io::Result<()> {
    use std::io::Write;
    files::write_atomic(path, |w| {
        writeln!(
            w,
            "t,dt,kinetic,internal,total,burnt_fraction,dt_limited_by,dt_limiting_material"
        )?;
        for r in rows {
            let v = &r.values;
            writeln!(
                w,
                "{:e},{:e},{:e},{:e},{:e},{:e},{},{}",
                v[0], v[1], v[2], v[3], v[4], v[5], r.limiter.0, r.limiter.1
            )?;
        }
        Ok(())
    })
}

/// 1D profile at the current time: `t,x,rho,u,p,e,h,material` and, with a Riemann or
/// Taylor reference, `rho_exact,u_exact,p_exact` at each particle.
fn write_profile<const D: usize>(
    path: &Path,
    sim: &Simulation<D>,
    reference: Option<&crate::measure::verify::Reference>,
) -> std::io::Result<()> {
    use std::io::Write;
    let p = &sim.particles;
    let exact = reference.and_then(|r| r.exact_1d(sim.t));
    let with_exact = exact.is_some();
    let mut order: Vec<usize> = (0..p.n_real).collect();
    order.sort_by(|&a, &b| {
        p.x[a][0]
            .partial_cmp(&p.x[b][0])
            .unwrap_or(std::cmp::Ordering::Equal)
    });
    files::write_atomic(path, |w| {
        write!(w, "t,x,rho,u,p,e,h,material")?;
        if with_exact {
            write!(w, ",rho_exact,u_exact,p_exact")?;
        }
        writeln!(w)?;
        for i in order {
            let x = p.x[i][0];
            write!(
                w,
                "{:e},{:e},{:e},{:e},{:e},{:e},{:e},{}",
                sim.t, x, p.rho[i], p.v[i][0], p.p[i], p.e[i], p.h[i], p.mat[i]
            )?;
            if let Some((r, u, pe)) = exact.as_ref().map(|f| f(x)) {
                write!(w, ",{r:e},{u:e},{pe:e}")?;
            }
            writeln!(w)?;
        }
        Ok(())
    })
}

fn finite_or_null(x: f64) -> serde_json::Value {
    if x.is_finite() {
        json!(x)
    } else {
        serde_json::Value::Null
    }
}

fn sample<const D: usize>(sim: &Simulation<D>, x: &Vector<D>, only: Option<&[bool]>) -> f64 {
    sim.interpolate_pressure(x, only).unwrap_or(f64::NAN)
}

/// Default output folder for a case: `runs/NAME`.
pub fn default_out(case: &str) -> PathBuf {
    Path::new("runs").join(case)
}

#[cfg(test)]
mod tests {
    use super::GaugeTrace;

    /// A synthetic record: ambient 1 bar, a triangular blast pulse arriving at 10 us
    /// (linear rise to 50 bar at 12 us, decay to 2 bar at 40 us), then a larger late spike
    /// (products passing the gauge) at 300 us.
    fn record() -> (Vec<f64>, GaugeTrace) {
        let t: Vec<f64> = (0..500).map(|k| k as f64 * 1e-6).collect();
        let p = t
            .iter()
            .map(|&t| {
                let us = t * 1e6;
                let bar = if us < 10.0 {
                    1.0
                } else if us < 12.0 {
                    1.0 + 24.5 * (us - 10.0)
                } else if us < 40.0 {
                    50.0 - 48.0 * (us - 12.0) / 28.0
                } else if (299.0..=301.0).contains(&us) {
                    400.0
                } else {
                    2.0
                };
                bar * 1e5
            })
            .collect();
        let g = GaugeTrace {
            name: "g".into(),
            position: vec![0.0, 0.1],
            p,
        };
        (t, g)
    }

    #[test]
    fn incident_shock_ignores_the_late_spike() {
        let (t, g) = record();
        let (ta, peak) = g.incident(&t, 1e-4).unwrap();
        // 2 bar is reached at 10 + 1/24.5 us on the linear rise
        assert!((ta - (10.0 + 1.0 / 24.5) * 1e-6).abs() < 1e-12, "{ta}");
        assert!((peak - 50e5).abs() < 1e-6, "{peak}");
        // the whole-record peak is the spike; a window reaching it takes it
        assert!((g.peak() - 400e5).abs() < 1e-6);
        assert!((g.incident(&t, 3e-4).unwrap().1 - 400e5).abs() < 1e-6);
    }

    #[test]
    fn a_gauge_that_never_doubles_has_no_incident_shock() {
        let t = vec![0.0, 1e-6, 2e-6];
        let g = GaugeTrace {
            name: "g".into(),
            position: vec![0.0],
            p: vec![1e5, 1.5e5, 1.9e5],
        };
        assert!(g.incident(&t, 1e-4).is_none());
    }
}
