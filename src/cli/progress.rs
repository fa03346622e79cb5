//! The command line's [`RunObserver`]: a progress bar on a terminal, a plain line every
//! 10 s otherwise; messages go to stderr.

use blastsph::job::observer::{ProgressEvent, RunObserver};
use std::io::IsTerminal;
use std::sync::Mutex;
use std::time::Instant;

/// Reports to stderr.
pub struct Terminal {
    state: Mutex<State>,
}

struct State {
    bar: Option<indicatif::ProgressBar>,
    /// When the last progress line was printed.
    last: Instant,
    started: Instant,
}

impl Terminal {
    pub fn new() -> Self {
        Terminal {
            state: Mutex::new(State {
                bar: None,
                last: Instant::now(),
                started: Instant::now(),
            }),
        }
    }
}

impl RunObserver for Terminal {
    fn started(&self, case: &str, _t_end: f64) {
        let bar = std::io::stderr().is_terminal().then(|| {
            let b = indicatif::ProgressBar::new(1000);
            b.set_style(
                indicatif::ProgressStyle::with_template("{prefix} [{bar:40}] {msg} ETA {eta}")
                    .unwrap()
                    .progress_chars("=> "),
            );
            b.set_prefix(case.to_string());
            b
        });
        let mut s = self.state.lock().unwrap();
        *s = State {
            bar,
            last: Instant::now(),
            started: Instant::now(),
        };
    }

    fn progress(&self, e: &ProgressEvent) {
        let mut s = self.state.lock().unwrap();
        let frac = (e.t / e.t_end).clamp(0.0, 1.0);
        if let Some(b) = &s.bar {
            if e.step.is_multiple_of(16) {
                b.set_position((frac * 1000.0) as u64);
                b.set_message(format!("step {} t = {:.4e} s", e.step, e.t));
            }
        } else if s.last.elapsed().as_secs_f64() >= 10.0 {
            s.last = Instant::now();
            let el = s.started.elapsed().as_secs_f64();
            let eta = if frac > 0.0 {
                el * (1.0 - frac) / frac
            } else {
                f64::NAN
            };
            eprintln!(
                "  step {}  t = {:.4e} s  ({:.1} %)  elapsed {el:.0} s  ETA {eta:.0} s  \
                 dt = {:.2e} s ({}, particle {}), {} particles",
                e.step,
                e.t,
                100.0 * frac,
                e.dt,
                e.limiter,
                e.limiting_particle,
                e.particles
            );
        }
    }

    fn message(&self, text: &str) {
        eprintln!("{text}");
    }

    fn finished(&self) {
        if let Some(b) = self.state.lock().unwrap().bar.take() {
            b.finish_and_clear();
        }
    }
}
