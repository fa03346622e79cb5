//! The outputs at the end of a run: `gauges.csv`, `history.csv`, `final.csv` (or
//! `failed_state.csv`), `equilibrium.csv`, `peaks.csv` and the typed summary written as
//! `summary.json`.

use crate::engine::integrate::{Simulation, Unphysical};
use crate::job::run::{RunOptions, Running};
use crate::measure::equilibrium::Watch;
use crate::measure::mixing;
use crate::measure::summary::{LimiterShare, Status, Summary, Verification};
use crate::measure::verify::{self, GaugePeak};
use crate::output::{csv, files};
use crate::setup::schema::Case;

/// The files of [`write`] whose names do not depend on the run (besides `NAME.pvd`):
/// claimed in the output folder's manifest before the first step.
pub(crate) const FILES: [&str; 12] = [
    crate::job::checkpoint::FILE,
    "gauges.csv",
    "history.csv",
    "final.csv",
    "failed_state.csv",
    "interrupted_state.csv",
    "summary.json",
    "equilibrium.csv",
    "peaks.csv",
    "snapshots.csv",
    "wall_loads.csv",
    "wall_loads_mean.csv",
];

/// Writes the run's files and returns its summary (also written as `summary.json`).
pub(crate) fn write<const D: usize>(
    r: &Running<D>,
    case: &Case,
    opts: &RunOptions,
    wall: f64,
    error: Option<&Unphysical>,
) -> anyhow::Result<Summary> {
    let out = &opts.out;
    let g = &r.gauges;
    let gnames: Vec<String> = g.traces.iter().map(|t| t.name.clone()).collect();
    let gp: Vec<Vec<f64>> = g.traces.iter().map(|t| t.p.clone()).collect();
    files::write_gauges_csv(&out.join("gauges.csv"), &gnames, &g.times, &gp)?;
    csv::write_history(&out.join("history.csv"), &r.history)?;
    if !r.walls.is_empty() {
        let w = &r.walls;
        let names: Vec<String> = w.traces.iter().map(|t| t.name.clone()).collect();
        let p: Vec<Vec<f64>> = w.traces.iter().map(|t| t.p.clone()).collect();
        files::write_gauges_csv(&out.join("wall_loads.csv"), &names, &w.times, &p)?;
        let avg = case.wall_loads.average;
        if avg > 0.0 {
            // the records the summary's measures are taken from (and the figure draws)
            let mean: Vec<Vec<f64>> = p
                .iter()
                .map(|q| crate::measure::wall_loads::running_mean(&w.times, q, avg))
                .collect();
            files::write_gauges_csv(&out.join("wall_loads_mean.csv"), &names, &w.times, &mean)?;
        }
    }
    // the folder held none of an earlier run's files (crate::output::folder)
    let state_file = match status(r, error) {
        Status::Completed => "final.csv",
        Status::Failed => "failed_state.csv",
        Status::Interrupted => "interrupted_state.csv",
    };
    files::write_particles_csv(&out.join(state_file), &r.sim.particles, &r.names)?;
    let mut summary = summary(r, case, opts, wall, error);
    if let Some(w) = &r.watch {
        summary.settling = Some(w.summary(energy_bracket_input(r, case)));
        write_equilibrium_csv(&out.join("equilibrium.csv"), w, &gnames)?;
    }
    if let Some(reference) = &case.reference {
        let peaks: Vec<GaugePeak> = g
            .traces
            .iter()
            .map(|t| {
                (
                    t.name.clone(),
                    t.position.iter().map(|x| x * x).sum::<f64>().sqrt(),
                    t.peak(),
                )
            })
            .collect();
        let timings: Vec<verify::GaugeTiming> = g
            .traces
            .iter()
            .map(|t| {
                let s = t.summary(&r.gauges.times, None);
                (t.name.clone(), s.arrival_t, s.impulse, s.decay_time)
            })
            .collect();
        let v = verify::compare(reference, &r.sim.particles, r.sim.t, &peaks, &timings);
        if let Verification::Cole(c) = &v {
            let rows: Vec<(&str, [f64; 5])> = c
                .peaks
                .iter()
                .map(|p| {
                    let v = [p.r_over_a, p.r, p.peak_sph, p.peak_cole, p.ratio];
                    (p.gauge.as_str(), v)
                })
                .collect();
            csv::write_peaks(&out.join("peaks.csv"), &rows)?;
        }
        summary.verification = Some(v);
    }
    // the summary returned is what summary.json reads back as (non-finite numbers as NaN
    // or `None`), so that callers see the same values whether they read the file or not
    let json = serde_json::to_value(&summary)?;
    files::write_json(&out.join("summary.json"), &json)?;
    Ok(serde_json::from_value(json)?)
}

/// How the run ended: stopped by a signal, went unphysical (or reached `max_steps`), or
/// completed.
fn status<const D: usize>(r: &Running<D>, error: Option<&Unphysical>) -> Status {
    match (r.interrupted, error) {
        (Some(_), _) => Status::Interrupted,
        (None, Some(_)) => Status::Failed,
        (None, None) => Status::Completed,
    }
}

/// The summary's run-wide part (without the settling test and the verification).
fn summary<const D: usize>(
    r: &Running<D>,
    case: &Case,
    opts: &RunOptions,
    wall: f64,
    error: Option<&Unphysical>,
) -> Summary {
    let sim = &r.sim;
    let (mass1, energy1) = (sim.total_mass(), sim.total_energy());
    let (mass0, energy0) = (r.mass0, r.energy0);
    Summary {
        case: case.name.clone(),
        status: status(r, error),
        error: error.map(|e| e.to_string()),
        dimension: D,
        particles: sim.particles.n_real,
        fixed_particles: sim.particles.n_fixed_end - sim.particles.n_real,
        steps: sim.step,
        t_end: sim.t,
        wall_s: wall,
        threads: rayon::current_num_threads(),
        particle_steps_per_s: r.particle_steps as f64 / wall.max(1e-9),
        pair_interactions_per_s: r.pair_count as f64 / wall.max(1e-9),
        mass_drift: (mass1 - mass0) / mass0,
        energy_initial: energy0,
        energy_final: energy1,
        energy_drift: (energy1 - energy0) / energy0.abs().max(1e-300),
        mass_by_material: r
            .names
            .iter()
            .zip(sim.mass_by_material())
            .filter(|(_, m)| *m > 0.0)
            .map(|(n, m)| (n.clone(), m))
            .collect(),
        counters: sim.counters,
        gauges: r
            .gauges
            .summaries(case.chamber.as_ref().map(|c| c.peak_window), &r.names),
        wall_loads: r.walls.summaries(
            case.chamber.as_ref().map(|c| c.peak_window),
            case.wall_loads.average,
        ),
        escaped_particles: escaped_particles(sim, &case.domain),
        wall_repulsion_work: sim.wall_work,
        resolution: {
            let mut res = r.resolution.clone();
            res.particles_final = mixing::particles_by_material(sim, &r.names);
            res
        },
        timing: sim.timing,
        // the first row is the initial state, before any step
        step_limiters: LimiterShare::tally(
            r.history.iter().skip(1).map(|h| (h.limiter.0, h.values[1])),
        ),
        output_folder: opts.out.display().to_string(),
        settling: None,
        verification: None,
    }
}

/// The initial energy and the chamber area for the energy bracket, when the run holds gas
/// only (docs/chamber.md: without water, 0.3 E/A <= p_eq <= 0.4 E/A).
fn energy_bracket_input<const D: usize>(r: &Running<D>, case: &Case) -> Option<(f64, f64)> {
    let gas = r.sim.gas_materials();
    let only_gas = r
        .names
        .iter()
        .zip(r.sim.mass_by_material())
        .zip(&gas)
        .all(|((_, m), &g)| g || m == 0.0);
    only_gas.then(|| {
        let area: f64 = (0..D)
            .map(|k| case.domain.max[k] - case.domain.min[k])
            .product();
        (r.energy0, area)
    })
}

/// `equilibrium.csv` of the settling watch.
fn write_equilibrium_csv<const D: usize>(
    path: &std::path::Path,
    w: &Watch<D>,
    gauges: &[String],
) -> std::io::Result<()> {
    let m = &w.monitor;
    csv::write_equilibrium(path, gauges, m.samples(), &w.gas_avg, |k| m.readings(k))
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
