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
            "{:>10} {:>18} {:>18} {:>14} {:>18}",
            "particles", "particle-steps/s", "pairs/s", "pairs/part.", "grid+pairs/s"
        )?;
        for t in &self.rows {
            writeln!(
                f,
                "{:>10} {:>18.3e} {:>18.3e} {:>14.1} {:>18.2}",
                t.particles,
                t.particle_steps_per_s,
                t.pairs_per_s,
                t.pairs_per_particle,
                t.neighbour_builds_per_s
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
