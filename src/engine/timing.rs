//! Where the time of a step goes: wall-clock seconds accumulated per phase of
//! [`crate::engine::integrate::Simulation`]'s step (reported by `bench` and in
//! `summary.json`). Measuring costs two clock reads per phase and step (about 1e-7 s).

use serde::{Deserialize, Serialize};
use std::time::Instant;

/// Seconds spent in each phase of the step since the start of the run.
#[derive(Debug, Clone, Copy, Default, Serialize, Deserialize, PartialEq)]
pub struct PhaseTimes {
    /// Equations of state and the burn model.
    pub eos_s: f64,
    /// Ghost (mirror) particles: built and refreshed.
    pub ghosts_s: f64,
    /// The cell grid (counting sort).
    pub grid_s: f64,
    /// The smoothing-length correction (neighbour counts, section 4.4).
    pub smoothing_s: f64,
    /// The interacting-pair lists.
    pub neighbours_s: f64,
    /// Kernel-sum densities and the density floor.
    pub density_s: f64,
    /// The scheme's pair rates (the force loop).
    pub rates_s: f64,
    /// Wall repulsion and the unburnt-explosive hold.
    pub walls_s: f64,
    /// Step size, kicks, drift, crossings and the state checks.
    pub step_s: f64,
}

impl PhaseTimes {
    /// Total of the phases, s.
    pub fn total(&self) -> f64 {
        self.rows().iter().map(|r| r.1).sum()
    }

    /// `(phase, seconds)` in step order.
    pub fn rows(&self) -> [(&'static str, f64); 9] {
        [
            ("eos", self.eos_s),
            ("ghosts", self.ghosts_s),
            ("grid", self.grid_s),
            ("smoothing", self.smoothing_s),
            ("neighbours", self.neighbours_s),
            ("density", self.density_s),
            ("rates", self.rates_s),
            ("walls", self.walls_s),
            ("step", self.step_s),
        ]
    }

    /// The time spent since `earlier` (an earlier reading of the same run).
    pub fn minus(&self, earlier: &PhaseTimes) -> PhaseTimes {
        let a = self.rows();
        let b = earlier.rows();
        let d = |k: usize| a[k].1 - b[k].1;
        PhaseTimes {
            eos_s: d(0),
            ghosts_s: d(1),
            grid_s: d(2),
            smoothing_s: d(3),
            neighbours_s: d(4),
            density_s: d(5),
            rates_s: d(6),
            walls_s: d(7),
            step_s: d(8),
        }
    }

    /// One line of shares: `rates 41 %, neighbours 22 %, ...`, largest first.
    pub fn shares(&self) -> String {
        let total = self.total().max(f64::MIN_POSITIVE);
        let mut rows = self.rows().to_vec();
        rows.sort_by(|a, b| b.1.total_cmp(&a.1));
        rows.iter()
            .filter(|r| r.1 > 0.0)
            .map(|(name, s)| format!("{name} {:.0} %", 100.0 * s / total))
            .collect::<Vec<_>>()
            .join(", ")
    }
}

/// A running clock: `lap()` returns the seconds since the last lap (or the start).
pub struct Lap(Instant);

impl Lap {
    pub fn start() -> Self {
        Lap(Instant::now())
    }

    /// Seconds since the previous lap; restarts the clock.
    #[inline]
    pub fn lap(&mut self) -> f64 {
        let now = Instant::now();
        let s = now.duration_since(self.0).as_secs_f64();
        self.0 = now;
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn total_is_the_sum_of_the_phases_and_shares_are_largest_first() {
        let t = PhaseTimes {
            rates_s: 3.0,
            grid_s: 1.0,
            ..Default::default()
        };
        assert_eq!(t.total(), 4.0);
        assert_eq!(t.shares(), "rates 75 %, grid 25 %");
    }
}
