//! Checkpoints and resumed runs: a run stopped after step N (by the stop request a signal
//! makes, `job::interrupt`) and resumed from its checkpoint ends with the same
//! `final.csv`, `gauges.csv` and `history.csv`, byte for byte, as the run that went
//! through, for a 1D, a 2D and a chamber case, resumed with one and with two threads.
//!
//! One test function: the stop request is process-wide, so the cases run one after the
//! other.

use blastsph::job::checkpoint::{self, Resumed};
use blastsph::job::interrupt;
use blastsph::job::observer::{NoObserver, ProgressEvent, RunObserver};
use blastsph::job::run::{run_with, RunOptions};
use blastsph::setup::case::CaseSource;
use std::path::Path;

/// Requests a stop (as SIGINT does) when the run reports step `at`.
struct StopAt(u64);

impl RunObserver for StopAt {
    fn progress(&self, e: &ProgressEvent) {
        if e.step == self.0 {
            interrupt::request(2);
        }
    }
}

fn run_into<const D: usize>(case: &str, set: &[&str], out: &Path, obs: &dyn RunObserver) {
    let src = CaseSource::resolve(case).unwrap();
    let sets: Vec<String> = set.iter().map(|s| s.to_string()).collect();
    let c = src.parse(&sets).unwrap();
    let opts = RunOptions {
        out: out.to_path_buf(),
        quiet: false,
        snapshots: true,
        plots: false,
        overwrite: false,
        checkpoint_every: None,
    };
    run_with(src.build::<D>(&c).unwrap(), &opts, obs).unwrap();
}

fn check<const D: usize>(case: &str, set: &[&str], stop_at: u64) {
    let dir = tempfile::tempdir().unwrap();
    let whole = dir.path().join("whole");
    run_into::<D>(case, set, &whole, &NoObserver);
    for threads in [1, 2] {
        let part = dir.path().join(format!("part{threads}"));
        run_into::<D>(case, set, &part, &StopAt(stop_at));
        assert_eq!(
            interrupt::requested(),
            Some(2),
            "{case}: the run ended before step {stop_at}"
        );
        interrupt::clear();
        let summary = std::fs::read_to_string(part.join("summary.json")).unwrap();
        assert!(summary.contains("\"interrupted\""), "{case}");
        assert!(!part.join("final.csv").exists());
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        let resumed = pool
            .install(|| checkpoint::resume(&part, true, &NoObserver))
            .unwrap();
        let error = match resumed {
            Resumed::D1(r) => r.error,
            Resumed::D2(r) => r.error,
            Resumed::D3(r) => r.error,
        };
        assert!(error.is_none(), "{case}: {error:?}");
        for f in ["final.csv", "gauges.csv", "history.csv"] {
            let a = std::fs::read(whole.join(f)).unwrap();
            let b = std::fs::read(part.join(f)).unwrap();
            assert!(
                a == b,
                "{case}, resumed with {threads} threads: {f} differs"
            );
        }
        assert!(!part.join("interrupted_state.csv").exists());
    }
}

#[test]
fn a_resumed_run_ends_byte_identical_to_the_run_that_went_through() {
    // 1D shock tube, stopped half-way
    check::<1>("sod", &[], 600);
    // 2D Sedov blast (symmetry planes), stopped after a third
    check::<2>("sedov2d", &["particles.spacing=0.01", "time.end=0.05"], 60);
    // a chamber (walls, products, water, the equilibrium watch) to its settled state
    check::<2>(
        "chamber-contact",
        &["chamber.cells=16", "time.end=3e-3"],
        900,
    );
}
