//! Convergence studies (`blastsph converge`, `blastsph::job::converge`) on cases with a known
//! answer: the Richardson-extrapolated value of a quantity with an exact reference is
//! closer to it than the finest run's value (issue 16), through the same code path as the
//! command, with its table and figure written.

use blastsph::job::converge::{self, Study};
use blastsph::job::observer::NoObserver;
use blastsph::measure::convergence::Behaviour;
use blastsph::setup::case::CaseSource;

fn study(case: &str, key: &str, values: &[&str]) -> Study {
    let out = std::env::temp_dir().join(format!("blastsph-converge-{case}-{}", std::process::id()));
    let src = CaseSource::resolve(case).unwrap();
    let values: Vec<String> = values.iter().map(|s| s.to_string()).collect();
    let s = converge::run(&src, key, &values, &[], &out, 2, 1, false, &NoObserver).unwrap();
    let md = s.write(&out).unwrap();
    for f in ["converge.md", "converge.csv", "converge.png"] {
        assert!(out.join(f).is_file(), "{f} missing");
    }
    println!("{md}");
    let _ = std::fs::remove_dir_all(&out);
    s
}

/// `name` of `s` converges monotonically and its extrapolation lies closer to the
/// reference than the finest run.
fn closer(s: &Study, name: &str) {
    let q = s.quantities.iter().find(|q| q.name == name).unwrap();
    let r = q.reference.unwrap();
    assert_eq!(q.estimate.behaviour, Behaviour::Monotone, "{name}: {q:?}");
    let (fine, ext) = (q.values[0].unwrap(), q.estimate.extrapolated.unwrap());
    println!(
        "{name}: finest {fine:e}, extrapolated {ext:e}, reference {r:e}, order {:?}",
        q.estimate.order
    );
    assert!(
        (ext - r).abs() < (fine - r).abs(),
        "{name}: extrapolated {ext} no closer to {r} than the finest {fine}"
    );
}

/// The Sod tube at 500, 1000 and 2000 particles: the L1 errors of density and pressure
/// against the exact solution (exact value 0) extrapolate below the finest run's. Measured
/// on 2026-12-21: L1(rho) 5.27e-3, 4.04e-3, 3.47e-3, order 1.09, extrapolated 2.95e-3;
/// L1(p) order 0.66, 2.54e-3 (L1(u): 1.24e-2, 1.05e-2, 8.48e-3, the differences not
/// shrinking: reported as divergent). The 1D Sedov blast at spacings 8, 4 and 2 mm: the
/// shock radius 0.1803, 0.2009, 0.2060 (exact 0.2102), order 2.0, extrapolated 0.2076.
#[test]
fn extrapolation_approaches_the_exact_answer_in_1d() {
    let s = study("sod", "particles.n", &["1000", "500", "2000"]);
    assert_eq!(s.particles, vec![2000, 1000, 500]);
    assert!((s.spacing[1] - 2.0).abs() < 1e-12 && (s.spacing[2] - 4.0).abs() < 1e-12);
    closer(&s, "L1 rho");
    closer(&s, "L1 p");
    let s = study("sedov1d", "particles.spacing", &["0.008", "0.004", "0.002"]);
    closer(&s, "shock radius");
}

/// The 2D Sedov blast at spacings 10, 7.5 and 5 mm (unequal refinement ratios, 2500 to
/// 10 000 particles): the shock radius extrapolates closer to the similarity solution.
/// Measured on 2026-12-21: 0.3043, 0.3102, 0.3146 (exact 0.3175), order 1.75, extrapolated
/// 0.3190. (With 20 mm as the coarsest, the blast's deposit of 4 cm spans two spacings and
/// the triple is not in the asymptotic range: order 0.54, extrapolated 0.337.)
#[test]
#[ignore = "long verification suite, run by .ci/run (about 30 s)"]
fn extrapolation_approaches_the_exact_answer_in_2d() {
    let s = study("sedov2d", "particles.spacing", &["0.01", "0.0075", "0.005"]);
    closer(&s, "shock radius");
}
