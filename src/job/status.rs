//! The progress of the runs of a sweep (also of a convergence study, an optimisation and the
//! paper's reproduction), reported as one line at a fixed interval: the runs of a sweep
//! have no progress bar of their own, and without it a 15-minute chamber run said nothing
//! between its start and its end.

use crate::job::observer::{ProgressEvent, RunObserver};
use std::collections::BTreeMap;
use std::sync::Mutex;
use std::time::{Duration, Instant};

/// Seconds between two status lines of a sweep.
pub const EVERY_S: f64 = 60.0;

/// Where the runs of a sweep stand: how many have ended and how far each running one is.
pub struct SweepStatus {
    total: usize,
    every: Duration,
    started: Instant,
    inner: Mutex<Inner>,
}

struct Inner {
    last: Instant,
    done: usize,
    /// The running runs by their place in the sweep.
    running: BTreeMap<usize, Running>,
}

struct Running {
    label: String,
    step: u64,
    /// Time reached and end time of the run, s.
    t: f64,
    t_end: f64,
}

impl SweepStatus {
    /// The status of a sweep of `total` runs that reports at most once per `every`.
    pub fn new(total: usize, every: Duration) -> Self {
        let now = Instant::now();
        SweepStatus {
            total,
            every,
            started: now,
            inner: Mutex::new(Inner {
                last: now,
                done: 0,
                running: BTreeMap::new(),
            }),
        }
    }

    /// Run `k` of the sweep, labelled `label`, starts.
    pub fn start(&self, k: usize, label: &str) {
        let mut s = self.inner.lock().unwrap_or_else(|e| e.into_inner());
        s.running.insert(
            k,
            Running {
                label: label.to_string(),
                step: 0,
                t: 0.0,
                t_end: f64::NAN,
            },
        );
    }

    /// Run `k` has ended (completed, stopped or failed).
    pub fn finish(&self, k: usize) {
        let mut s = self.inner.lock().unwrap_or_else(|e| e.into_inner());
        if s.running.remove(&k).is_some() {
            s.done += 1;
        }
    }

    /// Run `k` took a step; returns the status line when one is due.
    pub fn progress(&self, k: usize, e: &ProgressEvent) -> Option<String> {
        let mut s = self.inner.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(r) = s.running.get_mut(&k) {
            (r.step, r.t, r.t_end) = (e.step, e.t, e.t_end);
        }
        if s.last.elapsed() < self.every {
            return None;
        }
        s.last = Instant::now();
        Some(self.line(&s))
    }

    fn line(&self, s: &Inner) -> String {
        let runs: Vec<String> = s
            .running
            .values()
            .map(|r| {
                if r.t_end.is_nan() {
                    return format!("{} starting", r.label); // no step yet
                }
                let pc = 100.0 * (r.t / r.t_end).clamp(0.0, 1.0);
                format!(
                    "{} step {}, t = {:.3e} of {:.3e} s ({pc:.0} %)",
                    r.label, r.step, r.t, r.t_end
                )
            })
            .collect();
        format!(
            "  [{} of {} done, {:.1} min] running: {}",
            s.done,
            self.total,
            self.started.elapsed().as_secs_f64() / 60.0,
            if runs.is_empty() {
                "none".to_string()
            } else {
                runs.join("; ")
            }
        )
    }
}

/// The observer of run `k` of a sweep: its steps go to the sweep's status, whose line
/// (when due) and the run's messages go to the sweep's observer.
pub struct RunInSweep<'a> {
    pub k: usize,
    pub status: &'a SweepStatus,
    pub outer: &'a dyn RunObserver,
}

impl RunObserver for RunInSweep<'_> {
    fn progress(&self, e: &ProgressEvent) {
        if let Some(line) = self.status.progress(self.k, e) {
            self.outer.message(&line);
        }
    }

    fn message(&self, text: &str) {
        self.outer.message(text);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Collects the messages.
    struct Lines(Mutex<Vec<String>>);

    impl RunObserver for Lines {
        fn message(&self, text: &str) {
            self.0.lock().unwrap().push(text.to_string());
        }
    }

    fn step(step: u64, t: f64) -> ProgressEvent {
        ProgressEvent {
            step,
            t,
            t_end: 5e-3,
            dt: 1e-7,
            limiter: "CFL",
            limiting_particle: 0,
            particles: 10,
        }
    }

    /// The line names every running run with its step and its share of the end time, and
    /// counts the ended ones; nothing is said before the interval has passed.
    #[test]
    fn the_status_line_shows_every_running_run() {
        let lines = Lines(Mutex::new(Vec::new()));
        let status = SweepStatus::new(3, Duration::ZERO);
        let (a, b) = (
            RunInSweep {
                k: 0,
                status: &status,
                outer: &lines,
            },
            RunInSweep {
                k: 2,
                status: &status,
                outer: &lines,
            },
        );
        status.start(0, "air");
        status.start(1, "water=1");
        status.finish(1);
        status.start(2, "gap");
        b.progress(&step(7, 1e-3));
        assert!(lines.0.lock().unwrap()[0].contains("air starting"));
        a.progress(&step(40, 2.5e-3));
        let got = lines.0.lock().unwrap().clone();
        assert_eq!(got.len(), 2);
        let last = &got[1];
        assert!(last.contains("[1 of 3 done"), "{last}");
        assert!(
            last.contains("air step 40, t = 2.500e-3 of 5.000e-3 s (50 %)"),
            "{last}"
        );
        assert!(
            last.contains("gap step 7, t = 1.000e-3 of 5.000e-3 s (20 %)"),
            "{last}"
        );
        assert!(!last.contains("water=1"), "{last}");
        a.message("a warning");
        assert_eq!(lines.0.lock().unwrap().last().unwrap(), "a warning");

        let quiet = SweepStatus::new(1, Duration::from_secs(3600));
        quiet.start(0, "air");
        assert!(quiet.progress(0, &step(1, 1e-6)).is_none());
    }
}
