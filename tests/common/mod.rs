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
    };
    let r = run(src.build::<D>(&c).unwrap(), &opts).unwrap();
    assert!(r.error.is_none(), "{}: {:?}", src.file, r.error);
    r
}

/// Runs a built-in case (or a case file) by name; see [`run_source`].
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
