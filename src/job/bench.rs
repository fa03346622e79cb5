//! Throughput measurement on 2D and 3D lattices, shared by `blastsph bench` and
//! `cargo bench`.

use crate::engine::boundary::{FaceKind, Plane};
use crate::engine::integrate::Simulation;
use crate::engine::neighbors::Grid;
use crate::engine::particles::{Particles, Seed};
use crate::engine::step_control::StepParams;
use crate::engine::timing::PhaseTimes;
use crate::physics::material;
use std::time::Instant;

/// A cubic lattice in `D` dimensions of about `n` air particles at rest (the nearest
/// `side^D`) with a small hot spot at the centre, in the unit box with symmetry planes on
/// all faces (so that the work per particle is that of the bulk), at the default
/// neighbour count.
pub fn lattice<const D: usize>(n: usize) -> Simulation<D> {
    let side = ((n as f64).powf(1.0 / D as f64).round() as usize).max(2);
    let dx = 1.0 / side as f64;
    let rho = 1.0;
    let m = rho * dx.powi(D as i32);
    let h =
        crate::physics::kernel::initial_h(D, crate::physics::kernel::default_neighbours(D), m, rho);
    let air = material::BUILTIN
        .iter()
        .position(|&n| n == "air")
        .expect("air is built in") as u16;
    let total = side.pow(D as u32);
    let mut seeds = Vec::with_capacity(total);
    for k in 0..total {
        let mut rest = k;
        let x: [f64; D] = std::array::from_fn(|_| {
            let i = rest % side;
            rest /= side;
            (i as f64 + 0.5) * dx
        });
        let r2: f64 = x.iter().map(|c| (c - 0.5).powi(2)).sum();
        let e = if r2 < 0.01 { 2.5e6 } else { 2.5e5 };
        seeds.push(Seed {
            x,
            v: [0.0; D],
            m,
            rho,
            e,
            h,
            mat: air,
            t_burn: f64::INFINITY,
        });
    }
    let mats: Vec<_> = material::BUILTIN
        .iter()
        .map(|n| material::builtin(n).unwrap())
        .collect();
    let planes = (0..D)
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
    /// The lattice's dimension.
    pub dimension: usize,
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

/// Measures full SPH steps and the neighbour-grid build on a `D`-dimensional lattice of
/// about `n` particles ([`lattice`]).
pub fn measure<const D: usize>(n: usize, steps: usize) -> Throughput {
    let mut sim = lattice::<D>(n);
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
    let mut g = Grid::<D>::default();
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
        dimension: D,
        particles: np,
        particle_steps_per_s: (np * steps) as f64 / el,
        pairs_per_s: pairs as f64 / el,
        neighbour_builds_per_s: reps as f64 / el1,
        pairs_per_particle: pairs as f64 / (np * steps) as f64,
        phases,
        heap_bytes: sim.heap_bytes(),
    }
}

/// The lattice benchmark: one measurement per dimension and particle count, with the
/// machine's threads and cores. Its `Display` is the table the command line prints.
#[derive(Debug, Clone)]
pub struct LatticeBench {
    /// Worker threads used.
    pub threads: usize,
    /// Cores of the machine.
    pub cores: usize,
    pub rows: Vec<Throughput>,
}

/// Measures the 2D lattices of about `ns` particles and the 3D ones of about `ns3`,
/// `steps` steps each.
pub fn lattice_bench(ns: &[usize], ns3: &[usize], steps: usize) -> LatticeBench {
    let mut rows: Vec<Throughput> = ns.iter().map(|&n| measure::<2>(n, steps)).collect();
    rows.extend(ns3.iter().map(|&n| measure::<3>(n, steps)));
    LatticeBench {
        threads: rayon::current_num_threads(),
        cores: std::thread::available_parallelism()
            .map(|n| n.get())
            .unwrap_or(1),
        rows,
    }
}

impl std::fmt::Display for LatticeBench {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        writeln!(
            f,
            "lattice benchmark, {} threads, {} cores",
            self.threads, self.cores
        )?;
        writeln!(
            f,
            "{:>2} {:>10} {:>17} {:>12} {:>12} {:>12} {:>13} {:>13}",
            "D",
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
                "{:>2} {:>10} {:>17.3e} {:>12.3} {:>12.3e} {:>12.1} {:>13.2} {:>13.0}",
                t.dimension,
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
                "{:>2} {:>10} time by phase: {}",
                t.dimension,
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

#[cfg(test)]
mod tests {
    use super::*;

    /// A lattice fills the unit box with `side^D` particles of the density 1 (its mass is
    /// the box's volume), and with the symmetry planes every particle sees the bulk's
    /// neighbour count, the default less itself, within 10 %.
    #[test]
    fn lattices_fill_the_unit_box_at_the_default_neighbour_count() {
        fn check<const D: usize>(n: usize, side: usize) {
            let sim = lattice::<D>(n);
            assert_eq!(sim.particles.n_real, side.pow(D as u32));
            let mass: f64 = sim.particles.m[..sim.particles.n_real].iter().sum();
            assert!((mass - 1.0).abs() < 1e-12, "{D}D mass {mass}");
            let t = measure::<D>(n, 1);
            let n0 = (crate::physics::kernel::default_neighbours(D) - 1) as f64;
            assert!(
                (t.pairs_per_particle - n0).abs() < 0.1 * n0,
                "{D}D: {} pairs a particle against {n0}",
                t.pairs_per_particle
            );
            assert_eq!(t.dimension, D);
        }
        check::<2>(400, 20);
        check::<3>(1000, 10);
    }
}
