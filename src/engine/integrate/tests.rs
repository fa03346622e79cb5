//! Unit tests of the time loop against independent expectations: a uniform gas at rest
//! stays at rest, a free particle pair conserves momentum exactly and total energy to the
//! leapfrog's second order, a uniform translation moves every particle by `v t`, and the
//! stable step of a uniform lattice is eq. (19) evaluated by hand.

use super::*;
use crate::engine::boundary::FaceKind;
use crate::engine::particles::Seed;
use crate::physics::material;
use crate::physics::scheme::SchemeKind;

/// Air at rest: 1 kg/m^3 and 2.5e5 J/kg, i.e. p = 1 bar (ideal gas, eq. (3)).
fn air_seed<const D: usize>(x: Vector<D>, v: Vector<D>, dx: f64) -> Seed<D> {
    Seed {
        x,
        v,
        m: dx.powi(D as i32),
        rho: 1.0,
        e: 2.5e5,
        h: 1.3 * dx,
        mat: 0,
        t_burn: f64::INFINITY,
    }
}

/// A simulation of air particles with the default scheme and stepping.
fn air_sim<const D: usize>(
    seeds: &[Seed<D>],
    smoothing: SmoothingMode,
    planes: Vec<Plane>,
) -> Simulation<D> {
    air_sim_with(seeds, smoothing, planes, SchemeParams::default())
}

/// A simulation of air particles with the given scheme and the default stepping.
fn air_sim_with<const D: usize>(
    seeds: &[Seed<D>],
    smoothing: SmoothingMode,
    planes: Vec<Plane>,
    scheme: SchemeParams,
) -> Simulation<D> {
    Simulation::new(
        Particles::from_seeds(seeds, &[]),
        vec![material::builtin("air").unwrap()],
        scheme,
        SmoothingParams {
            mode: smoothing,
            ..Default::default()
        },
        StepParams::default(),
        planes,
    )
}

/// An `n x n` lattice of spacing `dx` filling the box `[0, n dx]^2`, all with velocity `v`.
fn lattice_2d(n: usize, dx: f64, v: [f64; 2]) -> Vec<Seed<2>> {
    let mut seeds = Vec::new();
    for j in 0..n {
        for i in 0..n {
            let x = [(i as f64 + 0.5) * dx, (j as f64 + 0.5) * dx];
            seeds.push(air_seed(x, v, dx));
        }
    }
    seeds
}

/// Symmetry planes on the four faces of the box `[0, side]^2`.
fn box_planes(side: f64) -> Vec<Plane> {
    (0..2)
        .flat_map(|axis| {
            [false, true].map(|upper| Plane {
                axis,
                pos: if upper { side } else { 0.0 },
                upper,
                kind: FaceKind::Symmetry,
            })
        })
        .collect()
}

/// A uniform gas at rest in a box of symmetry planes (the mirrors complete every kernel,
/// so every particle sees the same infinite lattice): after 20 steps the velocities are
/// round-off and the density and energy unchanged to round-off, on both schemes. On the
/// Riemann scheme the gas takes its number density (a kernel sum over the lattice, within
/// 1e-4 of the nominal 1 kg/m^3 for this kernel), the same for every particle.
#[test]
fn uniform_gas_at_rest_stays_at_rest() {
    let (n, dx) = (10, 0.01);
    for kind in [SchemeKind::Paper, SchemeKind::Riemann] {
        let mut sim = air_sim_with(
            &lattice_2d(n, dx, [0.0; 2]),
            SmoothingMode::Fixed,
            box_planes(n as f64 * dx),
            SchemeParams {
                kind,
                ..Default::default()
            },
        );
        for _ in 0..20 {
            sim.advance(f64::INFINITY).unwrap();
        }
        assert!(sim.t > 0.0 && sim.step == 20);
        let p = &sim.particles;
        let rho0 = p.rho[0];
        let tol = if kind == SchemeKind::Paper {
            1e-12
        } else {
            1e-4
        };
        assert!((rho0 - 1.0).abs() < tol, "{kind:?}: rho {rho0}");
        for i in 0..p.n_real {
            assert!(
                p.v[i].iter().all(|v| v.abs() < 1e-9),
                "{kind:?} {i}: {:?}",
                p.v[i]
            );
            assert!(
                (p.rho[i] - rho0).abs() < 1e-12,
                "{kind:?} {i}: rho {}",
                p.rho[i]
            );
            assert!(
                (p.e[i] - 2.5e5).abs() < 1e-12 * 2.5e5,
                "{kind:?} {i}: e {}",
                p.e[i]
            );
            let want = 0.4 * rho0 * 2.5e5;
            assert!(
                (p.p[i] - want).abs() < 1e-9 * want,
                "{kind:?} {i}: p {}",
                p.p[i]
            );
        }
    }
}

/// Two air particles colliding head on in 1D, far from any boundary, through pressure and
/// artificial viscosity: the total momentum is conserved to round-off (the pair force is
/// antisymmetric and the leapfrog kicks both with the same step), the total energy to the
/// leapfrog's second order in the step on the paper's scheme (halving the Courant number
/// cuts the drift by about four; the rates themselves conserve it exactly, see the
/// scheme's tests), and a smaller drift at the smaller step on the Riemann scheme.
#[test]
fn free_pair_conserves_momentum_and_energy() {
    let run = |courant: f64, kind: SchemeKind| {
        let dx = 0.01;
        let seeds = [
            air_seed([-0.006], [100.0], dx),
            Seed {
                m: 2.0 * dx,
                ..air_seed([0.006], [-30.0], dx)
            },
        ];
        let scheme = SchemeParams {
            kind,
            ..Default::default()
        };
        let mut sim = air_sim_with(&seeds, SmoothingMode::Fixed, Vec::new(), scheme);
        sim.stepping.courant = courant;
        let momentum = |s: &Simulation<1>| -> (f64, f64) {
            let p = &s.particles;
            (0..p.n_real)
                .map(|i| (p.m[i] * p.v[i][0], (p.m[i] * p.v[i][0]).abs()))
                .fold((0.0, 0.0), |a, b| (a.0 + b.0, a.1 + b.1))
        };
        let (m0, scale) = momentum(&sim);
        let e0 = sim.total_energy();
        while sim.t < 1e-4 {
            sim.advance(1e-4 - sim.t).unwrap();
            let (m, _) = momentum(&sim);
            assert!((m - m0).abs() < 1e-14 * scale, "momentum {m} vs {m0}");
        }
        assert!((sim.t - 1e-4).abs() < 1e-18);
        // they did interact: the faster one was slowed down
        assert!(sim.particles.v[0][0] < 99.0, "{:?}", sim.particles.v);
        (sim.total_energy() - e0).abs() / e0
    };
    let paper = SchemeKind::Paper;
    let (coarse, fine) = (run(0.3, paper), run(0.15, paper));
    // measured: 8.9e-4 and 2.5e-4 (ratio 3.6)
    assert!(coarse < 2e-3, "energy drift {coarse}");
    assert!(fine < 0.35 * coarse, "second order: {fine} vs {coarse}");
    // the Riemann scheme: its shock impedance `rho (c + s max(0, du))` has a kink where the
    // pair starts to approach, so the order is lower (measured: 1.6e-3 and 7.4e-4)
    let riemann = SchemeKind::Riemann;
    let (coarse, fine) = (run(0.3, riemann), run(0.15, riemann));
    println!("Riemann: energy drift {coarse:.3e} (Courant 0.3), {fine:.3e} (0.15)");
    assert!(coarse < 3e-3, "Riemann: energy drift {coarse}");
    assert!(fine < 0.6 * coarse, "Riemann: {fine} vs {coarse}");
}

/// A pressureless gas (e = 0, so p = 0) moving uniformly: no pair has a relative
/// velocity, so no force acts, and after any number of steps every particle has moved by
/// exactly `v t` (to the round-off of the summed steps) with its velocity unchanged.
#[test]
fn uniform_translation_moves_every_particle_by_v_t() {
    let v = [3.0, -1.5];
    let mut seeds = lattice_2d(6, 0.01, v);
    seeds.iter_mut().for_each(|s| s.e = 0.0);
    let x0: Vec<[f64; 2]> = seeds.iter().map(|s| s.x).collect();
    let mut sim = air_sim(&seeds, SmoothingMode::Adaptive, Vec::new());
    for k in 0..15 {
        sim.advance(1e-4 * (1.0 + 0.1 * k as f64)).unwrap();
    }
    let t = sim.t;
    assert!((t - 1e-4 * (15.0 + 0.1 * 105.0)).abs() < 1e-15);
    let p = &sim.particles;
    for i in 0..p.n_real {
        let k = p.id[i] as usize;
        assert_eq!(p.v[i], v);
        for a in 0..2 {
            let want = x0[k][a] + v[a] * t;
            assert!((p.x[i][a] - want).abs() < 1e-15, "{i}: {:?}", p.x[i]);
        }
    }
}

/// The stable step of a uniform 1D lattice of air at rest between two symmetry planes is
/// the CFL limit of eq. (19) with `div v = 0`, no viscous `mu`: `xi h / (c + 1.2 alpha
/// c)`, with `c = sqrt(gamma (gamma - 1) e)` computed here by hand, for the paper's scheme
/// (`alpha = 1`) and the Riemann scheme (no linear term, `alpha = 0`).
#[test]
fn cfl_step_of_a_uniform_lattice_is_eq_19_by_hand() {
    let (n, dx) = (40, 0.01);
    let seeds: Vec<Seed<1>> = (0..n)
        .map(|i| air_seed([(i as f64 + 0.5) * dx], [0.0], dx))
        .collect();
    let planes = [false, true]
        .map(|upper| Plane {
            axis: 0,
            pos: if upper { n as f64 * dx } else { 0.0 },
            upper,
            kind: FaceKind::Symmetry,
        })
        .to_vec();
    for (kind, alpha) in [(SchemeKind::Paper, 1.0), (SchemeKind::Riemann, 0.0)] {
        let scheme = SchemeParams {
            kind,
            ..Default::default()
        };
        let mut sim = air_sim_with(&seeds, SmoothingMode::Fixed, planes.clone(), scheme);
        sim.evaluate();
        // the Riemann scheme's number density: the kernel sum of the lattice, not 1
        let rho = sim.particles.rho[n / 2];
        let c = (1.4f64 * 0.4 * 2.5e5).sqrt();
        let want = 0.3 * 1.3 * dx / (c + 1.2 * alpha * c);
        let (dt, _, why) = sim.stable_dt_limiter();
        assert_eq!(why, "CFL (19)");
        assert!(
            (dt - want).abs() < 1e-12 * want,
            "{kind:?}: {dt} vs {want} (rho {rho})"
        );
        // and the first step takes it
        assert_eq!(sim.advance(f64::INFINITY).unwrap(), dt);
    }
}
