//! Throughput measurement on 2D lattices, shared by `blastsph bench` and `cargo bench`.

use crate::engine::boundary::{FaceKind, Plane};
use crate::engine::integrate::Simulation;
use crate::engine::neighbors::Grid;
use crate::engine::particles::{Particles, Seed};
use crate::engine::step_control::StepParams;
use crate::engine::timing::PhaseTimes;
use crate::physics::material;
use std::time::Instant;

/// A square 2D lattice of about `n` air particles at rest with a small hot spot, in a box
/// with symmetry planes on all faces (so that the work per particle is that of the bulk).
pub fn lattice_2d(n: usize) -> Simulation<2> {
    let side = (n as f64).sqrt().round() as usize;
    let dx = 1.0 / side as f64;
    let air = material::builtin("air").unwrap();
    let rho = 1.0;
    let m = rho * dx * dx;
    let h = crate::physics::kernel::initial_h(2, 21, m, rho);
    let mut seeds = Vec::with_capacity(side * side);
    for j in 0..side {
        for i in 0..side {
            let x = [(i as f64 + 0.5) * dx, (j as f64 + 0.5) * dx];
            let r2 = (x[0] - 0.5).powi(2) + (x[1] - 0.5).powi(2);
            let e = if r2 < 0.01 { 2.5e6 } else { 2.5e5 };
            seeds.push(Seed {
                x,
                v: [0.0; 2],
                m,
                rho,
                e,
                h,
                mat: 3,
                t_burn: f64::INFINITY,
            });
        }
    }
    let _ = air;
    let mats: Vec<_> = material::BUILTIN
        .iter()
        .map(|n| material::builtin(n).unwrap())
        .collect();
    let planes = (0..2)
        .flat_map(|axis| {
            [false, true].map(|upper| Plane {
                axis,
                pos: if upper { 1.0 } else { 0.0 },
                upper,
                kind: FaceKind::Symmetry,
            })
        })
        .collect();
    Simulation::new(
        Particles::from_seeds(&seeds, &[]),
        mats,
        Default::default(),
        Default::default(),
        StepParams::default(),
        planes,
    )
}

/// Result of one throughput measurement.
#[derive(Debug, Clone, Copy)]
pub struct Throughput {
    pub particles: usize,
    pub particle_steps_per_s: f64,
    pub pairs_per_s: f64,
    pub neighbour_builds_per_s: f64,
    pub pairs_per_particle: f64,
    /// Seconds per phase over the measured steps.
    pub phases: PhaseTimes,
    /// Heap memory held by the simulation after the steps, bytes
    /// ([`Simulation::heap_bytes`]).
    pub heap_bytes: usize,
}

/// Measures full SPH steps and the neighbour-grid build on a 2D lattice.
pub fn measure(n: usize, steps: usize) -> Throughput {
    let mut sim = lattice_2d(n);
    sim.evaluate();
    sim.advance(f64::INFINITY).unwrap();
    let before = sim.timing;
    let t0 = Instant::now();
    let mut pairs = 0u64;
    for _ in 0..steps {
        sim.advance(f64::INFINITY).unwrap();
        pairs += sim.pairs;
    }
    let el = t0.elapsed().as_secs_f64();
    let phases = sim.timing.minus(&before);
    let np = sim.particles.n_real;
    let mut g = Grid::<2>::default();
    let t1 = Instant::now();
    let reps = 10;
    let cell = crate::engine::neighbors::cell_size(&sim.particles.h);
    let mut nl = crate::engine::neighbors::NeighbourList::default();
    for _ in 0..reps {
        g.rebuild(&sim.particles.x, cell);
        nl.rebuild(&g, &sim.particles.x, &sim.particles.h, np);
        std::hint::black_box(nl.pairs());
    }
    let el1 = t1.elapsed().as_secs_f64();
    Throughput {
        particles: np,
        particle_steps_per_s: (np * steps) as f64 / el,
        pairs_per_s: pairs as f64 / el,
        neighbour_builds_per_s: reps as f64 / el1,
        pairs_per_particle: pairs as f64 / (np * steps) as f64,
        phases,
        heap_bytes: sim.heap_bytes(),
    }
}

/// The lattice benchmark: one measurement per particle count, with the machine's threads
/// and cores. Its `Display` is the table the command line prints.
#[derive(Debug, Clone)]
pub struct LatticeBench {
    /// Worker threads used.
    pub threads: usize,
    /// Cores of the machine.
    pub cores: usize,
    pub rows: Vec<Throughput>,
}

/// Measures the lattices of about `ns` particles, `steps` steps each.
pub fn lattice_bench(ns: &[usize], steps: usize) -> LatticeBench {
    LatticeBench {
        threads: rayon::current_num_threads(),
        cores: std::thread::available_parallelism()
            .map(|n| n.get())
            .unwrap_or(1),
        rows: ns.iter().map(|&n| measure(n, steps)).collect(),
    }
}

impl std::fmt::Display for LatticeBench {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        writeln!(
            f,
            "2D lattice benchmark, {} threads, {} cores",
            self.threads, self.cores
        )?;
        writeln!(
            f,
            "{:>10} {:>17} {:>12} {:>12} {:>12} {:>13} {:>13}",
            "particles",
            "particle-steps/s",
            "us/p-step",
            "pairs/s",
            "pairs/part.",
            "grid+pairs/s",
            "memory B/p"
        )?;
        for t in &self.rows {
            writeln!(
                f,
                "{:>10} {:>17.3e} {:>12.3} {:>12.3e} {:>12.1} {:>13.2} {:>13.0}",
                t.particles,
                t.particle_steps_per_s,
                1e6 / t.particle_steps_per_s,
                t.pairs_per_s,
                t.pairs_per_particle,
                t.neighbour_builds_per_s,
                t.heap_bytes as f64 / t.particles as f64
            )?;
        }
        for t in &self.rows {
            writeln!(
                f,
                "{:>10} time by phase: {}",
                t.particles,
                t.phases.shares()
            )?;
        }
        Ok(())
    }
}

/// One built-in case timed for a few steps from its initial state.
#[derive(Debug, Clone)]
pub struct CaseThroughput {
    pub case: String,
    pub dimension: usize,
    /// Real particles.
    pub particles: usize,
    /// Steps timed (fewer than asked when the case stopped).
    pub steps: usize,
    pub particle_steps_per_s: f64,
    pub pairs_per_s: f64,
    pub pairs_per_particle: f64,
    pub phases: PhaseTimes,
    /// Why the timing stopped early, if it did.
    pub stopped: Option<String>,
}

/// Times `steps` steps of a built simulation after one untimed step.
pub fn time_steps<const D: usize>(
    case: &str,
    mut sim: Simulation<D>,
    steps: usize,
) -> CaseThroughput {
    sim.evaluate();
    let mut stopped = sim.advance(f64::INFINITY).err().map(|e| e.to_string());
    let before = sim.timing;
    let t0 = Instant::now();
    let (mut pairs, mut psteps, mut done) = (0u64, 0u64, 0usize);
    while done < steps && stopped.is_none() {
        match sim.advance(f64::INFINITY) {
            Ok(_) => {
                pairs += sim.pairs;
                psteps += sim.updates;
                done += 1;
            }
            Err(e) => stopped = Some(e.to_string()),
        }
    }
    let el = t0.elapsed().as_secs_f64().max(1e-12);
    CaseThroughput {
        case: case.to_string(),
        dimension: D,
        particles: sim.particles.n_real,
        steps: done,
        particle_steps_per_s: psteps as f64 / el,
        pairs_per_s: pairs as f64 / el,
        pairs_per_particle: pairs as f64 / psteps.max(1) as f64,
        phases: sim.timing.minus(&before),
        stopped,
    }
}

/// Times every built-in case for `steps` steps (at its built-in resolution).
pub fn case_bench(steps: usize) -> anyhow::Result<Vec<CaseThroughput>> {
    use crate::setup::case::CaseSource;
    let mut rows = Vec::new();
    for (name, _) in crate::setup::builtin::BUILTIN {
        let src = CaseSource::resolve(name)?;
        let c = src.parse(&[])?;
        rows.push(match c.dimension {
            1 => time_steps(name, src.build::<1>(&c)?.sim, steps),
            2 => time_steps(name, src.build::<2>(&c)?.sim, steps),
            _ => time_steps(name, src.build::<3>(&c)?.sim, steps),
        });
    }
    Ok(rows)
}

/// The case table as the command line prints it.
pub fn case_table(rows: &[CaseThroughput], threads: usize) -> String {
    let mut s = format!(
        "built-in cases, first steps from the initial state, {threads} threads\n{:<16} {:>3} {:>9} {:>6} {:>17} {:>12} {:>12}  time by phase\n",
        "case", "D", "particles", "steps", "particle-steps/s", "pairs/s", "pairs/part."
    );
    for r in rows {
        s.push_str(&format!(
            "{:<16} {:>3} {:>9} {:>6} {:>17.3e} {:>12.3e} {:>12.1}  {}{}\n",
            r.case,
            r.dimension,
            r.particles,
            r.steps,
            r.particle_steps_per_s,
            r.pairs_per_s,
            r.pairs_per_particle,
            r.phases.shares(),
            r.stopped
                .as_ref()
                .map(|e| format!(" (stopped: {e})"))
                .unwrap_or_default()
        ));
    }
    s
}
