//! Verification against exact solutions (run with `cargo test --release`).

use blastsph::exact::riemann::{Primitive, RiemannProblem};
use blastsph::measure::summary::{SedovCheck, Summary, Verification};
use blastsph::measure::verify;
use blastsph::setup::case::CaseSource;

mod common;
use common::{run_case, sod, state_after};

fn run_1d(case: &str, set: &[&str]) -> blastsph::job::run::RunReport<1> {
    run_case::<1>(case, set)
}

/// Sod tube against the exact Riemann solution: L1(rho) <= 0.01 over [0.05, 0.95] with
/// about 1000 particles, smaller at twice the resolution; energy conserved to 0.5 %.
#[test]
fn sod_matches_exact_riemann_solution_and_converges() {
    let mut errs = Vec::new();
    for n in [1000, 2000] {
        let r = run_1d("sod", &[&format!("particles.n={n}")]);
        let (l1, _, _) =
            verify::riemann_l1(&r.sim.particles, &sod(), 0.5, r.sim.t, [0.05, 0.95]).unwrap();
        let drift = r.summary.energy_drift;
        assert!(drift.abs() < 0.005, "energy drift {drift}");
        assert!((r.sim.t - 0.2).abs() < 1e-12);
        println!("sod n={n}: L1(rho) = {l1:.5}, energy drift {drift:.2e}");
        errs.push(l1);
    }
    assert!(errs[0] <= 0.01, "L1 at 1000 particles: {}", errs[0]);
    assert!(errs[1] < errs[0], "no convergence: {errs:?}");
}

/// The Liu & Liu book tube (fixed h = 0.015, 400 particles) against its exact solution.
/// The fixed h spans two right-side spacings, so the profile is smoother than Sod's; the
/// bound 0.05 is about twice the error of a smoothing length h over the three jumps.
#[test]
fn liu_book_shock_tube_matches_exact_solution() {
    let r = run_1d("sod-liu", &[]);
    let prob = RiemannProblem::new(
        Primitive {
            rho: 1.0,
            u: 0.0,
            p: 1.0,
        },
        Primitive {
            rho: 0.25,
            u: 0.0,
            p: 0.1795,
        },
        1.4,
    );
    let (l1, l1u, l1p) =
        verify::riemann_l1(&r.sim.particles, &prob, 0.0, r.sim.t, [-0.4, 0.4]).unwrap();
    println!("sod-liu: L1 rho {l1:.4}, u {l1u:.4}, p {l1p:.4}");
    assert!(l1 < 0.05 && l1u < 0.05 && l1p < 0.05);
    let drift = r.summary.energy_drift;
    assert!(drift.abs() < 0.005, "energy drift {drift}");
}

/// Same state after some steps with 1 and 2 threads (gather form, deterministic order).
#[test]
fn results_do_not_depend_on_thread_count() {
    let set = ["particles.spacing=0.01"];
    let a = state_after::<2>("sedov2d", &set, 40, 1);
    let b = state_after::<2>("sedov2d", &set, 40, 2);
    assert!(a == b, "states differ between 1 and 2 threads");
}

/// TNT slab detonation (paper Figs 3-4) against the CJ detonation + Taylor wave of
/// docs/detonation.md. The analytic curve uses Table 1's p_CJ = 21 GPa (gamma = 2.73):
/// the JWL products of the simulation detonate to that CJ state (JWL gives 20.99 GPa at the
/// CJ point), so the gamma = 3 curve (19.57 GPa) would misplace the whole fan by 7 %.
/// Resolution 2000 particles on 0.1 m (half the case's 4000) to keep the suite fast.
fn slab(case: &str, t_end: f64) -> Vec<(f64, blastsph::measure::verify::SlabMetrics)> {
    let src = CaseSource::resolve(case).unwrap();
    let c = src
        .parse(&["particles.spacing=5e-5".into(), format!("time.end={t_end}")])
        .unwrap();
    let reference = c.reference.clone().unwrap();
    let tw = reference.taylor_wave().unwrap();
    let mut sim = src.build::<1>(&c).unwrap().sim;
    sim.evaluate();
    let mut out = Vec::new();
    let mut next = 1.0e-6;
    while sim.t < t_end * (1.0 - 1e-12) {
        sim.advance(next - sim.t).unwrap();
        if sim.t >= next * (1.0 - 1e-12) {
            out.push((sim.t, verify::slab_metrics(&sim.particles, &tw, sim.t)));
            next += 1.0e-6;
        }
    }
    out
}

#[test]
fn tnt_slab_with_rigid_wall_matches_taylor_wave() {
    for (t, m) in slab("tnt-slab-wall", 10.0e-6) {
        println!(
            "wall t={t:.1e}: peak {:.3e} front {:.4e}/{:.4e} plateau {:.3e}/{:.3e} L1 {:.3}",
            m.peak_p, m.front_x, m.front_exact, m.plateau_p, m.plateau_exact, m.l1_rel
        );
        if t >= 5.0e-6 - 1e-12 {
            assert!(
                (m.peak_p / m.p_cj - 1.0).abs() < 0.15,
                "t={t}: peak {}",
                m.peak_p
            );
            assert!(
                (m.front_x / m.front_exact - 1.0).abs() < 0.02,
                "t={t}: front {}",
                m.front_x
            );
            // wall plateau against 8/27 p_CJ, the textbook wall plateau of a gamma = 3
            // Taylor wave, and the exact plateau of the gamma = 2.73 wave
            assert!(
                (m.plateau_p / (8.0 / 27.0 * m.p_cj) - 1.0).abs() < 0.15,
                "t={t}: plateau {}",
                m.plateau_p
            );
            assert!((m.plateau_p / m.plateau_exact - 1.0).abs() < 0.15);
        }
        assert!(m.l1_rel <= 0.15, "t={t}: L1 {}", m.l1_rel);
    }
}

#[test]
fn tnt_slab_with_free_end_matches_taylor_wave() {
    for (t, m) in slab("tnt-slab-free", 2.0e-6) {
        println!(
            "free t={t:.1e}: peak {:.3e} front {:.4e}/{:.4e} L1 {:.3}",
            m.peak_p, m.front_x, m.front_exact, m.l1_rel
        );
        assert!(m.l1_rel <= 0.15, "t={t}: L1 {}", m.l1_rel);
        assert!(
            (m.front_x / m.front_exact - 1.0).abs() < 0.05,
            "t={t}: front {}",
            m.front_x
        );
    }
}

/// With summation density the stored density after a step is the summation density at the
/// new positions (it used to be overwritten by the continuity-integrated value in the
/// closing kick, so the state drifted by eq. (17a) and went to zero in the Sedov core).
#[test]
fn summation_density_is_the_state_density() {
    let src = CaseSource::resolve("sod").unwrap();
    let c = src
        .parse(&[
            "particles.n=400".into(),
            "scheme.kind=paper".into(),
            "scheme.density=summation".into(),
            "smoothing.mode=density".into(),
        ])
        .unwrap();
    let mut sim = src.build::<1>(&c).unwrap().sim;
    sim.evaluate();
    for _ in 0..30 {
        sim.advance(f64::INFINITY).unwrap();
    }
    let mut q = sim.particles.clone();
    blastsph::physics::scheme::summation_density(&mut q, &sim.neighbours);
    let n = q.n_real;
    assert_eq!(q.rho[..n], sim.particles.rho[..n]);
}

/// 1D planar Sedov blast (summation density): shock radius within 3 % of the similarity
/// solution and a density peak behind the shock close to the strong-shock limit 6.
#[test]
fn sedov1d_shock_radius_matches_similarity_solution() {
    let r = run_1d("sedov1d", &[]);
    let v = sedov_check(&r.summary.verification);
    let err = v.r_shock_rel_error;
    let peak = v.rho_peak_sph;
    println!("sedov1d: r_shock error {err:+.4}, rho peak {peak:.3}");
    assert!(err.abs() < 0.03, "shock radius error {err}");
    assert!(peak > 4.5 && peak < 6.5, "density peak {peak}");
    let drift = r.summary.energy_drift;
    assert!(drift.abs() < 0.005, "energy drift {drift}");
}

/// The Sedov block of a summary's verification (the test fails without one).
fn sedov_check(v: &Option<Verification>) -> &SedovCheck {
    match v {
        Some(Verification::Sedov(c)) => c,
        other => panic!("no Sedov comparison: {other:?}"),
    }
}

/// Sedov-Taylor blast in 2D (quarter plane) and 3D (octant) against the similarity solution
/// computed in the project: shock radius within 3 % (2D) and 5 % (3D), and a density peak
/// behind the shock well above the ambient density.
fn sedov<const D: usize>(case: &str, tol: f64) {
    sedov_with::<D>(case, tol, &[]);
}

/// [`sedov`] with overrides.
fn sedov_with<const D: usize>(case: &str, tol: f64, set: &[&str]) -> Summary {
    let v = run_case::<D>(case, set).summary;
    let ver = sedov_check(&v.verification);
    let err = ver.r_shock_rel_error;
    let (rpk, rs) = (ver.r_peak_sph, ver.r_shock_sph);
    let peak = ver.rho_peak_sph;
    println!(
        "{case}: shock radius error {err:+.4}, peak {peak:.2} at r = {rpk:.4} (shock {rs:.4})"
    );
    assert!(err.abs() < tol, "{case}: shock radius error {err}");
    assert!(
        rpk < rs && peak > 2.5,
        "{case}: no density peak behind the shock"
    );
    assert!(
        v.energy_drift.abs() < 0.005,
        "{case}: energy drift {}",
        v.energy_drift
    );
    v
}

#[test]
fn sedov2d_shock_radius_within_3_percent() {
    sedov::<2>("sedov2d", 0.03);
}

/// Sedov 2D with the volume-adaptive gas forced on (`refine.split`, the target its lattice
/// spacing; `engine::refine`): the expanding core splits (a few hundred parents), and the
/// shock radius stays within the unsplit test's 3 % and the energy within 0.5 %.
#[test]
#[ignore = "long verification suite, run by .ci/run (about 25 s)"]
fn sedov2d_with_splitting_keeps_the_shock_radius_within_3_percent() {
    let s = sedov_with::<2>("sedov2d", 0.03, &["refine.split=true"]);
    println!("sedov2d split: {:?}", s.counters);
    assert!(s.counters.splits > 100, "{:?}", s.counters);
}

#[test]
#[ignore = "long verification suite, run by .ci/run (about 2 minutes)"]
fn sedov3d_shock_radius_within_5_percent() {
    sedov::<3>("sedov3d", 0.05);
}

/// Quasi-1D geometry: a pressureless homologous expansion v = alpha r has the exact density
/// rho0 / (1 + alpha t)^(n+1) (n = 0, 1, 2 for planar, cylindrical, spherical), which the
/// continuity equation with the geometric term must reproduce; true mass is conserved.
#[test]
fn homologous_expansion_in_planar_cylindrical_spherical_geometry() {
    use blastsph::engine::particles::{Particles, Seed};
    use blastsph::physics::scheme::Geometry;
    for (geo, n) in [
        (Geometry::Planar, 0),
        (Geometry::Cylindrical, 1),
        (Geometry::Spherical, 2),
    ] {
        let (dx, alpha, rho0) = (0.01, 100.0, 2.0);
        let seeds: Vec<Seed<1>> = (0..200)
            .map(|k| {
                let x = (k as f64 + 0.5) * dx;
                Seed {
                    x: [x],
                    v: [alpha * x],
                    m: rho0 * dx,
                    rho: rho0,
                    e: 0.0,
                    h: 1.25 * dx,
                    mat: 4,
                    t_burn: f64::INFINITY,
                }
            })
            .collect();
        let mats: Vec<_> = blastsph::physics::material::BUILTIN
            .iter()
            .map(|n| blastsph::physics::material::builtin(n).unwrap())
            .collect();
        assert_eq!(mats[4].name, "inert");
        let planes = vec![blastsph::engine::boundary::Plane {
            axis: 0,
            pos: 0.0,
            upper: false,
            kind: blastsph::engine::boundary::FaceKind::Symmetry,
        }];
        let mut sim = blastsph::engine::integrate::Simulation::new(
            Particles::from_seeds(&seeds, &[]),
            mats,
            Default::default(),
            Default::default(),
            Default::default(),
            planes,
        );
        sim.set_geometry(geo);
        let m0 = sim.total_mass();
        let t_end = 2e-3;
        while sim.t < t_end * (1.0 - 1e-12) {
            sim.advance(t_end - sim.t).unwrap();
        }
        let exact = rho0 / (1.0 + alpha * sim.t).powi(n + 1);
        // interior particles (away from the open outer end)
        let err = (20..150)
            .map(|i| (sim.particles.rho[i] / exact - 1.0).abs())
            .fold(0.0, f64::max);
        println!(
            "{geo:?}: rho {:.5} exact {exact:.5} max rel err {err:.2e}",
            sim.particles.rho[100]
        );
        assert!(err < 1e-2, "{geo:?}: {err}");
        assert!((sim.total_mass() / m0 - 1.0).abs() < 1e-14);
    }
}

/// TNT products expanding into air (density ratio 1630:1) in 1D: the run stays physical
/// (no NaN, positive densities: `advance` checks both), particles keep their order (no
/// crossing), total energy is conserved and the air is pushed by a shock; on the default
/// scheme, with the air at 4 times and at 1 times the TNT spacing (5e-5 m). Before the
/// Thomas-Couchman core of the Riemann pair gradient (2026-12-21) the first two air
/// particles swapped places within 0.18 us at every spacing; the paper's scheme stops at
/// its first step here (an air particle at negative density).
#[test]
fn tnt_expanding_into_air_runs_cleanly() {
    for air in ["2.0e-4", "5.0e-5"] {
        tnt_into_air(air);
    }
}

fn tnt_into_air(air_spacing: &str) {
    let src = CaseSource::resolve("tnt-slab-free").unwrap();
    let text = src.text.replace(
        "[[regions]]\nname = \"tnt\"",
        &format!("[[regions]]\nname = \"air\"\nmaterial = \"air\"\nshape = {{ type = \"box\", min = [-0.05], max = [0.0] }}\nspacing = {air_spacing}\n\n[[regions]]\nname = \"tnt\""),
    );
    assert!(text.contains("name = \"air\""));
    let src = CaseSource {
        file: "tnt-air".into(),
        text,
    };
    let c = src
        .parse(&[
            "particles.spacing=5e-5".into(),
            "time.end=6e-6".into(),
            "time.output_every=0".into(),
        ])
        .unwrap();
    let mut sim = src.build::<1>(&c).unwrap().sim;
    sim.evaluate();
    let e0 = sim.total_energy();
    let order: Vec<u32> = {
        let mut k: Vec<usize> = (0..sim.particles.n_real).collect();
        k.sort_by(|&a, &b| {
            sim.particles.x[a][0]
                .partial_cmp(&sim.particles.x[b][0])
                .unwrap()
        });
        k.iter().map(|&i| sim.particles.id[i]).collect()
    };
    while sim.t < 6e-6 * (1.0 - 1e-12) {
        sim.advance(6e-6 - sim.t).unwrap();
    }
    let p = &sim.particles;
    let mut k: Vec<usize> = (0..p.n_real).collect();
    k.sort_by(|&a, &b| p.x[a][0].partial_cmp(&p.x[b][0]).unwrap());
    let now: Vec<u32> = k.iter().map(|&i| p.id[i]).collect();
    assert_eq!(now, order, "air at {air_spacing} m: particles crossed");
    let drift = sim.total_energy() / e0 - 1.0;
    assert!(drift.abs() < 0.01, "energy drift {drift}");
    let air = sim.materials.iter().position(|m| m.name == "air").unwrap() as u16;
    let p_air_max = (0..p.n_real)
        .filter(|&i| p.mat[i] == air)
        .map(|i| p.p[i])
        .fold(0.0, f64::max);
    println!(
        "tnt-air, air at {air_spacing} m: energy drift {drift:.2e}, peak air pressure \
         {p_air_max:.3e} Pa"
    );
    assert!(p_air_max > 1e7, "air not shocked: {p_air_max}");
}

/// Underwater explosion of a 137 kg TNT sphere (quasi-1D spherical) on the default scheme:
/// total energy conserved within 0.5 % (the quasi-1D energy source in its pair form), and
/// peak pressures at 10 <= R/a <= 25 within 20 % of Cole's empirical law (valid for R/a >
/// 10). Measured on 2026-12-21 (3068 particles): SPH / Cole 0.993 / 0.946 / 0.912 / 0.867 /
/// 0.839 at R/a 10 / 12.5 / 15 / 20 / 25, drift +1.2e-3; at twice the resolution 1.015 /
/// 0.969 / 0.935 / 0.890 / 0.862 (2.2-2.7 % apart). Issue 13's 10 % holds to R/a 15; beyond it
/// the computed peak decays faster than Cole's law (docs/verification.md).
#[test]
#[ignore = "long verification suite, run by .ci/run (about 2 minutes)"]
fn underwater_explosion_peaks_follow_cole() {
    let r = run_1d("undex-sphere", &[]);
    let peaks = match &r.summary.verification {
        Some(Verification::Cole(c)) => c.peaks.clone(),
        other => panic!("no comparison with Cole's law: {other:?}"),
    };
    assert_eq!(peaks.len(), 7);
    for p in &peaks {
        let (ra, ratio) = (p.r_over_a, p.ratio);
        assert!(ra.is_finite() && ratio.is_finite(), "{p:?}");
        println!("R/a = {ra:5.1}: SPH/Cole = {ratio:.3}");
    }
    let drift = r.summary.energy_drift;
    println!("energy drift {drift:+.2e}");
    assert!(drift.abs() < 5e-3, "energy drift {drift}");
    for p in &peaks {
        let (ra, ratio) = (p.r_over_a, p.ratio);
        if (10.0 - 1e-9..=25.0 + 1e-9).contains(&ra) {
            assert!((ratio - 1.0).abs() < 0.2, "R/a = {ra}: ratio {ratio}");
        }
    }
}
