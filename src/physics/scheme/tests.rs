//! Unit tests of the paper's scheme and the density plans: equilibrium of a uniform
//! lattice, the continuity rate as the time derivative of the summation density,
//! conservation pair by pair (the Riemann scheme's own tests are in `riemann.rs`).

use super::*;
use crate::engine::neighbors::Grid;
use crate::engine::neighbors::NeighbourList;
use crate::engine::particles::Particles;
use crate::engine::particles::Seed;
use crate::physics::kernel;
use crate::vector::dot;

/// On a uniform 2D lattice at rest with uniform pressure, the momentum rate of an interior
/// particle vanishes by symmetry and the summation density equals the lattice density.
#[test]
fn uniform_lattice_is_in_equilibrium_and_sums_to_its_density() {
    let dx = 0.01;
    let rho0 = 2.0;
    let mut seeds = Vec::new();
    for i in 0..20 {
        for j in 0..20 {
            seeds.push(Seed::<2> {
                x: [i as f64 * dx, j as f64 * dx],
                v: [0.0; 2],
                m: rho0 * dx * dx,
                rho: rho0,
                e: 1.0,
                h: 1.3 * dx,
                mat: 0,
                t_burn: f64::INFINITY,
            });
        }
    }
    let mut p = Particles::from_seeds(&seeds, &[]);
    p.p.iter_mut().for_each(|x| *x = 7.0);
    p.c.iter_mut().for_each(|x| *x = 3.0);
    let grid = Grid::build(&p.x, 2.0 * 1.3 * dx);
    let mut nl = NeighbourList::default();
    nl.rebuild(&grid, &p.x, &p.h, p.n_real);
    let mut out = Vec::new();
    let mut scratch = Vec::new();
    compute_rates(
        &p,
        &nl,
        &SchemeParams::default(),
        None,
        &mut scratch,
        &mut out,
    );
    let centre = 10 * 20 + 10;
    assert!(out[centre]
        .dv
        .iter()
        .all(|a| a.abs() < 1e-9 * 7.0 / (rho0 * dx)));
    assert_eq!(out[centre].drho, 0.0);
    summation_density(&mut p, &nl);
    assert!(
        (p.rho[centre] - rho0).abs() < 0.01 * rho0,
        "{}",
        p.rho[centre]
    );
}

/// Pairwise antisymmetry: total momentum rate sum_i m_i a_i vanishes for random states
/// of two materials (Newton's third law of the discrete equations, eq. 17b), in 3D, and so
/// does the total energy rate (eq. 17c with 17b).
#[test]
fn momentum_rate_sums_to_zero() {
    let mut seeds = Vec::new();
    let mut rnd = uniform(12345);
    for _ in 0..300 {
        seeds.push(Seed::<3> {
            x: [rnd(), rnd(), rnd()],
            v: [rnd() - 0.5, rnd() - 0.5, rnd() - 0.5],
            m: 0.5 + rnd(),
            rho: 1.0 + rnd(),
            e: 1.0 + rnd(),
            h: 0.1 + 0.1 * rnd(),
            mat: (rnd() < 0.3) as u16,
            t_burn: f64::INFINITY,
        });
    }
    let mut p = Particles::from_seeds(&seeds, &[]);
    for i in 0..p.len() {
        p.p[i] = 1.0 + rnd();
        p.c[i] = 1.0 + rnd();
    }
    let hmax = p.h.iter().cloned().fold(0.0, f64::max);
    let grid = Grid::build(&p.x, 2.0 * hmax);
    let mut nl = NeighbourList::default();
    nl.rebuild(&grid, &p.x, &p.h, p.n_real);
    let prm = SchemeParams {
        kind: SchemeKind::Paper,
        ..Default::default()
    };
    let mut out = Vec::new();
    compute_rates(&p, &nl, &prm, None, &mut Vec::new(), &mut out);
    let mut tot = [0.0; 3];
    let mut scale = 0.0;
    let mut power = 0.0; // d/dt of total energy: sum m (v.a + de)
    for i in 0..p.n_real {
        for k in 0..3 {
            tot[k] += p.m[i] * out[i].dv[k];
            scale += (p.m[i] * out[i].dv[k]).abs();
        }
        power += p.m[i] * (dot(&p.v[i], &out[i].dv) + out[i].de);
    }
    assert!(tot.iter().all(|t| t.abs() < 1e-12 * scale), "{tot:?}");
    assert!(power.abs() < 1e-12 * scale, "energy rate {power}");
}

/// With fixed smoothing lengths, the continuity rate of eq. (17a) is the time derivative
/// of the summation density of eq. (9) (one material): checked on a jittered 2D lattice
/// at random velocities against a centred finite difference of the brute-force kernel
/// sum `sum_j m_j W_ij` at positions moved by `+-v dt`.
#[test]
fn continuity_rate_is_the_derivative_of_the_summation_density() {
    let dx = 0.01;
    let mut rnd = uniform(99);
    let mut seeds = Vec::new();
    for i in 0..12 {
        for j in 0..12 {
            seeds.push(Seed::<2> {
                x: [(i as f64 + 0.2 * rnd()) * dx, (j as f64 + 0.2 * rnd()) * dx],
                v: [rnd() - 0.5, rnd() - 0.5],
                m: (1.0 + rnd()) * dx * dx,
                rho: 1.0 + rnd(),
                e: 1.0,
                h: 1.3 * dx * (1.0 + 0.2 * rnd()),
                mat: 0,
                t_burn: f64::INFINITY,
            });
        }
    }
    let p = Particles::from_seeds(&seeds, &[]);
    let grid = Grid::build(&p.x, 2.0 * 1.3 * 1.2 * dx);
    let mut nl = NeighbourList::default();
    nl.rebuild(&grid, &p.x, &p.h, p.n_real);
    let prm = SchemeParams {
        kind: SchemeKind::Paper,
        ..Default::default()
    };
    let mut out = Vec::new();
    compute_rates(&p, &nl, &prm, None, &mut Vec::new(), &mut out);
    let dt = 1.0e-7;
    let sum_at = |i: usize, s: f64| -> f64 {
        let xi: [f64; 2] = std::array::from_fn(|k| p.x[i][k] + s * dt * p.v[i][k]);
        (0..p.len())
            .map(|j| {
                let xj: [f64; 2] = std::array::from_fn(|k| p.x[j][k] + s * dt * p.v[j][k]);
                let r = ((xi[0] - xj[0]).powi(2) + (xi[1] - xj[1]).powi(2)).sqrt();
                p.m[j] * 0.5 * (kernel::w::<2>(r, p.h[i]) + kernel::w::<2>(r, p.h[j]))
            })
            .sum()
    };
    for i in 0..p.n_real {
        let fd = (sum_at(i, 1.0) - sum_at(i, -1.0)) / (2.0 * dt);
        assert!(
            (out[i].drho - fd).abs() < 1e-5 * (out[i].drho.abs() + 1.0),
            "{i}: {} vs {fd}",
            out[i].drho
        );
    }
}

/// The density plan: a kernel sum is never integrated, the Riemann scheme's floor is
/// integrated and bounded after the kick, the continuity density is integrated only.
#[test]
fn density_plan_follows_the_options() {
    let plan = |kind, density| {
        SchemeParams {
            kind,
            density,
            ..Default::default()
        }
        .density_plan()
    };
    let p = plan(SchemeKind::Paper, Some(DensityMode::Summation));
    assert_eq!(p, DensityPlan::Sum);
    assert!(!p.integrated() && p.is_sum() && !p.bounds_after_kick());
    for density in [None, Some(DensityMode::Continuity)] {
        let p = plan(SchemeKind::Paper, density);
        assert_eq!(p, DensityPlan::Continuity);
        assert!(p.integrated() && !p.is_sum() && !p.bounds_after_kick());
    }
    for (density, gas_number) in [
        (None, true),
        (Some(DensityMode::GasNumber), true),
        (Some(DensityMode::Continuity), false),
    ] {
        let p = plan(SchemeKind::Riemann, density);
        assert_eq!(p, DensityPlan::Floor { gas_number });
        assert!(p.integrated() && !p.is_sum() && p.bounds_after_kick());
    }
}

/// A reproducible stream of uniform numbers in [0, 1) (a 64-bit linear congruential
/// generator) for the random states of the scheme tests.
pub(super) fn uniform(seed: u64) -> impl FnMut() -> f64 {
    let mut s = seed;
    move || {
        s = s
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (s >> 11) as f64 / (1u64 << 53) as f64
    }
}
