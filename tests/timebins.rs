//! Individual time steps (`time.levels`, src/engine/timebins.rs; the paper's scheme only,
//! `scheme.kind = "paper"`: the default Riemann scheme takes none) against independent
//! expectations: with every particle in one bin they are the global leapfrog, bit for bit;
//! with a spread of steps the Sod tube still matches the exact Riemann solution and
//! conserves energy, particles do sleep, and the results do not depend on the thread
//! count.

use blastsph::measure::verify;
use blastsph::setup::case::CaseSource;

mod common;
use common::{run_case, sod, state_after};

/// With `dt_max` below every particle's stable step all particles share one bin: each
/// cycle is one kick-drift-kick step of `dt_max`, the global leapfrog's, to the last bit.
#[test]
fn one_bin_is_the_global_leapfrog() {
    let global = run_case::<1>(
        "sod",
        &["scheme.kind=paper", "time.dt_max=5e-5", "time.end=0.05"],
    );
    let binned = run_case::<1>(
        "sod",
        &[
            "scheme.kind=paper",
            "time.dt_max=5e-5",
            "time.end=0.05",
            "time.levels=6",
        ],
    );
    let (a, b) = (&global.sim.particles, &binned.sim.particles);
    assert_eq!(global.sim.step, binned.sim.step);
    assert!(a.x == b.x && a.v == b.v && a.rho == b.rho && a.e == b.e && a.h == b.h);
}

/// The Sod tube with individual steps: the dense side steps up to 9 times shorter than
/// the light side. The profile matches the exact solution as closely as with one global
/// step (L1(rho) <= 0.01 at 1000 particles), energy is conserved within 5e-4 (one global
/// step: 1e-6; the pair terms of neighbours on different steps are no longer evaluated at
/// the same instants), and particles do sleep: fewer particle updates than particles times
/// substeps.
#[test]
fn sod_with_individual_steps_matches_exact_solution() {
    let r = run_case::<1>("sod", &["scheme.kind=paper", "time.levels=6"]);
    let (l1, l1u, l1p) =
        verify::riemann_l1(&r.sim.particles, &sod(), 0.5, r.sim.t, [0.05, 0.95]).unwrap();
    let drift = r.summary.energy_drift;
    let n = r.sim.particles.n_real as f64;
    let updates = r.summary.particle_steps_per_s * r.summary.wall_s;
    let share = updates / (n * r.sim.step as f64);
    println!(
        "sod, levels 6: L1 rho {l1:.5} u {l1u:.5} p {l1p:.5}, energy drift {drift:.2e}, \
         {} substeps, updates per particle and substep {share:.3}",
        r.sim.step
    );
    assert!((r.sim.t - 0.2).abs() < 1e-12);
    assert!(
        l1 <= 0.01 && l1u <= 0.02 && l1p <= 0.015,
        "{l1} {l1u} {l1p}"
    );
    assert!(drift.abs() < 5e-4, "energy drift {drift}");
    assert!(share < 0.9, "no particle sleeps: {share}");
}

/// The 2D Sedov blast (50 x 50, symmetry planes at x = 0 and y = 0, rigid walls at the
/// far faces) on the paper's scheme with individual steps: the same state after a number
/// of substeps with 1 and 2 threads (150: the paper's continuity density, which this test
/// does not judge, reaches a negative density in the blast's core at substep 244).
#[test]
fn individual_steps_do_not_depend_on_thread_count() {
    let set = [
        "particles.spacing=0.01",
        "domain.faces.x_max=wall",
        "domain.faces.y_max=wall",
        "time.levels=8",
        "scheme.kind=paper",
    ];
    let a = state_after::<2>("sedov2d", &set, 150, 1);
    let b = state_after::<2>("sedov2d", &set, 150, 2);
    assert!(a == b, "states differ between 1 and 2 threads");
}

/// Case files that ask for individual steps where the scheme cannot take them are refused
/// with the key named.
#[test]
fn individual_steps_refused_where_unsupported() {
    for (case, set) in [
        ("sod", "time.levels=2"),
        ("sod", "time.levels=31"),
        ("water-air-tube", "time.levels=6"),
        ("sedov2d", "time.levels=6"),
    ] {
        let src = CaseSource::resolve(case).unwrap();
        let err = src.parse(&[set.into()]).err();
        let msg = err.map(|e| e.to_string()).unwrap_or_default();
        assert!(msg.contains("time.levels"), "{case} {set}: {msg}");
    }
}
