//! Unit tests of the scheme: equilibrium of a uniform lattice, thermodynamic consistency of
//! the forms, conservation pair by pair, the pair kernels and the conductivity.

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
    summation_density(&mut p, &nl, PairKernel::Mean);
    assert!(
        (p.rho[centre] - rho0).abs() < 0.01 * rho0,
        "{}",
        p.rho[centre]
    );
}

/// Thermodynamic consistency (the undex-sphere blow-up): only the volume continuity form
/// with the symmetric momentum form and the own-pressure energy form gives every particle
/// exactly `De_i/Dt = p_i/rho_i^2 Drho_i/Dt` (no artificial viscosity), i.e. the pressure
/// work is exactly `p dV` of its own integrated density, also with the quasi-1D geometric
/// source terms. The other forms give a particle next to a density jump pressure work
/// that its density does not see (a spurious entropy change), which a stiff EOS with a
/// large `dp/de` (the water EOS: `(b0 + b1 mu) rho0` ~ 5e8 Pa per MJ/kg) turns into a
/// pressure it cannot hold.
#[test]
fn own_pressure_symmetric_is_isentropic_with_volume_continuity() {
    let mut seeds = Vec::new();
    let mut s = 777u64;
    let mut rnd = || {
        s = s
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (s >> 11) as f64 / (1u64 << 53) as f64
    };
    // gas (coarse, light) next to water (fine, dense): 20:1 in h, ~10:1 in density
    let mut x = 0.1;
    for i in 0..80 {
        let gas = i < 30;
        let dx = if gas { 2e-3 } else { 1e-4 };
        let rho = if gas { 100.0 } else { 1000.0 } * (1.0 + 0.2 * rnd());
        seeds.push(Seed::<1> {
            x: [x],
            v: [100.0 * rnd()],
            m: rho * dx,
            rho,
            e: 1e5,
            h: 1.3 * dx,
            mat: (!gas) as u16,
            t_burn: f64::INFINITY,
        });
        x += dx;
    }
    let mut p = Particles::from_seeds(&seeds, &[]);
    for i in 0..p.len() {
        p.p[i] = 1e7 * (1.0 + rnd());
        p.c[i] = 1e3;
    }
    let g: Vec<f64> = (0..p.len()).map(|_| 1.0 + 3.0 * rnd()).collect();
    let grid = Grid::build(&p.x, 2.0 * 1.3 * 2e-3);
    let mut nl = NeighbourList::default();
    nl.rebuild(&grid, &p.x, &p.h, p.n_real);
    let worst = |momentum, energy, geo: Option<&GeoFactors>| {
        let prm = SchemeParams {
            alpha: 0.0,
            beta: 0.0,
            continuity: ContinuityForm::Volume,
            momentum,
            energy,
            ..Default::default()
        };
        let mut out = Vec::new();
        compute_rates(&p, &nl, &prm, geo, &mut Vec::new(), &mut out);
        (0..p.n_real)
            .map(|i| {
                let pdv = p.p[i] / (p.rho[i] * p.rho[i]) * out[i].drho;
                (out[i].de - pdv).abs() / (out[i].de.abs() + pdv.abs() + 1e-300)
            })
            .fold(0.0, f64::max)
    };
    let geo = GeoFactors { n: 2.0, g: &g };
    for geo in [None, Some(&geo)] {
        let ok = worst(MomentumForm::Symmetric, EnergyForm::OwnPressure, geo);
        assert!(ok < 1e-12, "own pressure + symmetric: {ok}");
        for (momentum, energy) in [
            (MomentumForm::Paper, EnergyForm::Paper),
            (MomentumForm::Paper, EnergyForm::OwnPressure),
            (MomentumForm::Symmetric, EnergyForm::Paper),
        ] {
            let bad = worst(momentum, energy, geo);
            assert!(bad > 0.1, "{momentum:?} {energy:?}: {bad}");
        }
    }
}

/// Pairwise antisymmetry: total momentum rate sum_i m_i a_i vanishes for random states
/// of two materials (Newton's third law of the discrete equations), in 3D, and so does
/// the total energy rate, also with the larger-h pair kernel and the thermal
/// conductivity.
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
    let mean = PairKernel::Mean;
    let hmax = p.h.iter().cloned().fold(0.0, f64::max);
    let grid = Grid::build(&p.x, 2.0 * hmax);
    let mut nl = NeighbourList::default();
    nl.rebuild(&grid, &p.x, &p.h, p.n_real);
    for (momentum, energy, pair_kernel, conductivity) in [
        (MomentumForm::Paper, EnergyForm::Paper, mean, 0.0),
        (MomentumForm::Paper, EnergyForm::OwnPressure, mean, 0.0),
        (MomentumForm::Symmetric, EnergyForm::Paper, mean, 0.0),
        (MomentumForm::Symmetric, EnergyForm::OwnPressure, mean, 0.0),
        // the chamber scheme: mixed forms, larger-h kernel, thermal conductivity
        (
            MomentumForm::Mixed,
            EnergyForm::OwnPressure,
            PairKernel::MaxH,
            1.0,
        ),
        (MomentumForm::Paper, EnergyForm::Paper, mean, 1.0),
    ] {
        for density in [DensityMode::Continuity, DensityMode::GasNumber] {
            if density == DensityMode::GasNumber && momentum != MomentumForm::Mixed {
                continue;
            }
            let prm = SchemeParams {
                momentum,
                energy,
                pair_kernel,
                conductivity,
                density: Some(density),
                gas_mask: 0b01,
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
    }
}

/// [`DensityMode::GasNumber`] on a 2D lattice of a gas beside a liquid whose particles
/// are 1000 times heavier, at random pressures and velocities: every particle's
/// pressure work is exactly `p_i/rho_i^2 Drho_i/Dt` of its own density rate, the gas
/// rate is the time derivative of its number density `m_i sum_j W_ij` (checked by
/// moving the particles a small step and summing again) and the liquid rate is the
/// mixed continuity form.
#[test]
fn gas_number_forms_are_thermodynamically_consistent() {
    let dx = 0.01;
    let mut s = 777u64;
    let mut rnd = || {
        s = s
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (s >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut seeds = Vec::new();
    for i in 0..12 {
        for j in 0..12 {
            let liquid = i < 6;
            let rho = if liquid { 1000.0 } else { 1.0 };
            seeds.push(Seed::<2> {
                x: [
                    i as f64 * dx + 0.1 * dx * rnd(),
                    j as f64 * dx + 0.1 * dx * rnd(),
                ],
                v: [rnd() - 0.5, rnd() - 0.5],
                m: rho * dx * dx,
                rho: rho * (0.9 + 0.2 * rnd()),
                e: 1.0e5,
                h: 1.3 * dx * (1.0 + 0.2 * rnd()),
                mat: liquid as u16,
                t_burn: f64::INFINITY,
            });
        }
    }
    let mut p = Particles::from_seeds(&seeds, &[]);
    for i in 0..p.len() {
        p.p[i] = 1.0e5 * (1.0 + rnd());
        p.c[i] = 300.0;
    }
    let grid = Grid::build(&p.x, 2.0 * 1.3 * 1.2 * dx);
    let mut nl = NeighbourList::default();
    nl.rebuild(&grid, &p.x, &p.h, p.n_real);
    let prm = SchemeParams {
        alpha: 0.0,
        beta: 0.0,
        density: Some(DensityMode::GasNumber),
        continuity: ContinuityForm::Mixed,
        momentum: MomentumForm::Mixed,
        energy: EnergyForm::OwnPressure,
        pair_kernel: PairKernel::MaxH,
        gas_mask: 0b01,
        ..Default::default()
    };
    let mut out = Vec::new();
    compute_rates(&p, &nl, &prm, None, &mut Vec::new(), &mut out);
    let dt = 1.0e-9;
    let mut moved = p.clone();
    for i in 0..moved.len() {
        for k in 0..2 {
            moved.x[i][k] += dt * p.v[i][k];
        }
    }
    let (mut plus, mut minus) = (moved.clone(), moved);
    for i in 0..p.len() {
        for k in 0..2 {
            minus.x[i][k] -= 2.0 * dt * p.v[i][k];
        }
    }
    number_density(&mut plus, &nl, PairKernel::MaxH);
    number_density(&mut minus, &nl, PairKernel::MaxH);
    for i in 0..p.n_real {
        let pdv = p.p[i] / (p.rho[i] * p.rho[i]) * out[i].drho;
        assert!(
            (out[i].de - pdv).abs() <= 1e-12 * pdv.abs().max(1e-300),
            "{i}: {} {pdv}",
            out[i].de
        );
        if p.mat[i] == 0 {
            let fd = (plus.rho[i] - minus.rho[i]) / (2.0 * dt);
            assert!(
                (out[i].drho - fd).abs() < 1e-6 * out[i].drho.abs() + 1e-3,
                "{i}: {} {fd}",
                out[i].drho
            );
        }
    }
}

/// A particle of 16 lattice volumes (h four times the lattice's) beside a lattice
/// particle: with the larger-h pair kernel its volume weight `V_j W_ij` is at most
/// `V_j W(0, h_j)` (analytic: 16 x 0.4547 / (4 x 1.3)^2 = 0.27), with the mean kernel
/// it exceeds one (the light particle would count the big one as more than its whole
/// neighbourhood).
#[test]
fn larger_h_pair_kernel_bounds_the_volume_weight_of_a_big_neighbour() {
    let dx = 0.01;
    let (h_small, h_big, v_big) = (1.3 * dx, 4.0 * 1.3 * dx, 16.0 * dx * dx);
    let bound = v_big * kernel::w::<2>(0.0, h_big);
    assert!((bound - 16.0 * 10.0 / (7.0 * std::f64::consts::PI) / 27.04).abs() < 1e-12);
    let mut worst_max: f64 = 0.0;
    let mut worst_mean: f64 = 0.0;
    for k in 0..=40 {
        let r = k as f64 * 0.1 * dx;
        worst_max = worst_max.max(v_big * pair_w::<2>(r, h_small, h_big, PairKernel::MaxH));
        worst_mean = worst_mean.max(v_big * pair_w::<2>(r, h_small, h_big, PairKernel::Mean));
    }
    assert!(
        worst_max <= bound * (1.0 + 1e-12) && bound < 0.3,
        "{worst_max}"
    );
    assert!(worst_mean > 1.0, "{worst_mean}");
    // the gradient is that of the one kernel, symmetric in i and j
    for k in 1..40 {
        let r = k as f64 * 0.1 * dx;
        let g = pair_grad::<2>(r, 1.0 / h_small, h_small, h_big, PairKernel::MaxH);
        let g2 = pair_grad::<2>(r, 1.0 / h_big, h_big, h_small, PairKernel::MaxH);
        let fd = (kernel::w::<2>(r + 1e-7, h_big) - kernel::w::<2>(r - 1e-7, h_big)) / 2e-7 / r;
        assert!((g - g2).abs() <= 1e-12 * g.abs() && (g - fd).abs() < 1e-5 * g.abs().max(1.0));
    }
}

/// Thermal conductivity between two particles at rest of one material: the hotter one
/// loses exactly what the colder one gains, at the rate of Price (2008) eq. (28)
/// computed by hand; none between two materials, none when switched off.
#[test]
fn conductivity_moves_heat_from_hot_to_cold_and_conserves_it() {
    let seed = |x: f64, e: f64, mat: u16| Seed::<2> {
        x: [x, 0.0],
        v: [0.0; 2],
        m: 2.0e-4,
        rho: 2.0,
        e,
        h: 0.01,
        mat,
        t_burn: f64::INFINITY,
    };
    for (mat_b, alpha) in [(0u16, 1.0), (1, 1.0), (0, 0.0)] {
        let mut p = Particles::from_seeds(&[seed(0.0, 3.0e5, 0), seed(0.012, 1.0e5, mat_b)], &[]);
        p.p = vec![0.4 * 2.0 * 3.0e5, 0.4 * 2.0 * 1.0e5];
        p.c = vec![300.0, 200.0];
        let grid = Grid::build(&p.x, 0.02);
        let mut nl = NeighbourList::default();
        nl.rebuild(&grid, &p.x, &p.h, p.n_real);
        let prm = SchemeParams {
            conductivity: alpha,
            energy: EnergyForm::OwnPressure,
            ..Default::default()
        };
        let mut out = Vec::new();
        compute_rates(&p, &nl, &prm, None, &mut Vec::new(), &mut out);
        if mat_b == 0 && alpha > 0.0 {
            let r = 0.012;
            let vsig = ((p.p[0] - p.p[1]) / 2.0).sqrt();
            let expect = 2.0e-4 * vsig * 2.0e5 / 2.0 * r * kernel::grad_factor::<2>(r, 0.01);
            assert!(out[0].de < 0.0 && (out[0].de - expect).abs() < 1e-12 * expect.abs());
            assert!((out[0].de + out[1].de).abs() < 1e-12 * out[0].de.abs());
        } else {
            assert_eq!((out[0].de, out[1].de), (0.0, 0.0));
        }
    }
}

/// The density plan: a kernel sum is never integrated, the hybrid densities are integrated
/// and bounded after the kick, the continuity density is integrated only.
#[test]
fn density_plan_follows_the_options() {
    let plan = |density| {
        SchemeParams {
            kind: SchemeKind::Paper,
            density: Some(density),
            ..Default::default()
        }
        .density_plan()
    };
    for mode in [DensityMode::Summation, DensityMode::Number] {
        let p = plan(mode);
        assert_eq!(p, DensityPlan::Sum(mode));
        assert!(!p.integrated() && p.is_sum() && !p.bounds_after_kick());
    }
    for (mode, gas_number) in [(DensityMode::Hybrid, false), (DensityMode::GasNumber, true)] {
        let p = plan(mode);
        assert_eq!(p, DensityPlan::Hybrid { gas_number });
        assert!(p.integrated() && !p.is_sum() && p.bounds_after_kick());
    }
    let p = plan(DensityMode::Continuity);
    assert_eq!(p, DensityPlan::Continuity);
    assert!(p.integrated() && !p.is_sum() && !p.bounds_after_kick());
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
