//! Tests of whole cases across the setup files, and the helpers the test modules share.

mod chamber_case;

use crate::setup::case::CaseSource;

/// A case from `text`, as if read from `test.toml`.
pub(crate) fn src(text: &str) -> CaseSource {
    CaseSource {
        file: "test.toml".into(),
        text: text.into(),
    }
}

/// `[particles] perturbation`: every coordinate moves by at most the relative amplitude,
/// the same seed gives the same positions, another seed others.
#[test]
fn perturbation_is_bounded_and_reproducible() {
    let s = CaseSource::resolve("sedov2d").unwrap();
    let build = |set: &[&str]| {
        let sets: Vec<String> = set.iter().map(|x| x.to_string()).collect();
        let case = s.parse(&sets).unwrap();
        s.build::<2>(&case).unwrap().sim.particles
    };
    let a = 1e-6;
    let base = build(&[]);
    let p1 = build(&["particles.perturbation=1e-6", "particles.seed=1"]);
    let p1b = build(&["particles.perturbation=1e-6", "particles.seed=1"]);
    let p2 = build(&["particles.perturbation=1e-6", "particles.seed=2"]);
    assert_eq!(p1.x, p1b.x);
    assert_ne!(p1.x, p2.x);
    let mut largest = 0.0f64;
    for i in 0..base.n_real {
        for k in 0..2 {
            let rel = (p1.x[i][k] / base.x[i][k] - 1.0).abs();
            assert!(rel <= a * (1.0 + 1e-9), "{i} {k}: {rel}");
            largest = largest.max(rel);
        }
    }
    // the shifts fill the range (10^4 particles: the largest within 1 % of a)
    assert!(largest > 0.99 * a, "{largest}");
}
