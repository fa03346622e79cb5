//! What the integration tests share: running a case quietly into a temporary folder.

use blastsph::exact::riemann::{Primitive, RiemannProblem};
use blastsph::job::run::{run, RunOptions, RunReport};
use blastsph::setup::case::CaseSource;

/// Runs `src` of dimension `D` with the `--set` overrides `set`, quietly, into a temporary
/// folder; the run must complete.
pub fn run_source<const D: usize>(src: &CaseSource, set: &[&str]) -> RunReport<D> {
    let sets: Vec<String> = set.iter().map(|s| s.to_string()).collect();
    let c = src.parse(&sets).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let opts = RunOptions {
        out: dir.path().to_path_buf(),
        quiet: true,
        snapshots: false,
        plots: false,
        overwrite: false,
        checkpoint_every: None,
    };
    let r = run(src.build::<D>(&c).unwrap(), &opts).unwrap();
    assert!(r.error.is_none(), "{}: {:?}", src.file, r.error);
    r
}

/// Runs a built-in case (or a case file) by name; see [`run_source`].
#[allow(dead_code)]
pub fn run_case<const D: usize>(case: &str, set: &[&str]) -> RunReport<D> {
    run_source::<D>(&CaseSource::resolve(case).unwrap(), set)
}

/// The exact Riemann problem of the built-in `sod` case (Sod 1978: gamma 1.4, left
/// rho = 1, p = 1, right rho = 0.125, p = 0.1, at rest).
#[allow(dead_code)]
pub fn sod() -> RiemannProblem {
    RiemannProblem::new(
        Primitive {
            rho: 1.0,
            u: 0.0,
            p: 1.0,
        },
        Primitive {
            rho: 0.125,
            u: 0.0,
            p: 0.1,
        },
        1.4,
    )
}

/// Positions, velocities, densities, energies and smoothing lengths of a simulation.
pub type State<const D: usize> = (Vec<[f64; D]>, Vec<[f64; D]>, Vec<f64>, Vec<f64>, Vec<f64>);

/// The state of built-in case `case` with the overrides `set` after `steps` steps
/// (unlimited step size), computed on a pool of `threads` threads.
#[allow(dead_code)]
pub fn state_after<const D: usize>(
    case: &str,
    set: &[&str],
    steps: usize,
    threads: usize,
) -> State<D> {
    let src = CaseSource::resolve(case).unwrap();
    let sets: Vec<String> = set.iter().map(|s| s.to_string()).collect();
    let c = src.parse(&sets).unwrap();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| {
        let mut sim = src.build::<D>(&c).unwrap().sim;
        sim.evaluate();
        for _ in 0..steps {
            sim.advance(f64::INFINITY).unwrap();
        }
        let p = &sim.particles;
        (
            p.x.clone(),
            p.v.clone(),
            p.rho.clone(),
            p.e.clone(),
            p.h.clone(),
        )
    })
}
