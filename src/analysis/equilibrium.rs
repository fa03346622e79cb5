//! Equilibrium (quasi-static) gas pressure of a closed chamber (paper section 7: "the
//! mixture of the gas and air gradually reaches a thermodynamic equilibrium with a constant
//! gas pressure").
//!
//! Definition used here (as the paper read its 48 bar off the gauge histories): at every
//! step the pressure gauges give their mean `p_bar` and their relative spread `s = (max -
//! min) / p_bar`. The chamber has *settled* at time `t` when, over the trailing window
//! `[t - W, t]`, every sample has `s <= tolerance` and `p_bar` varies by at most
//! `tolerance` relative to its window mean. The equilibrium pressure is the window mean of
//! `p_bar` at the first time the test passes. Without settling, the run reports the mean
//! over the last window and says that it had not settled.
//!
//! The volume-averaged gas pressure `sum V_i p_i / sum V_i` over the gas particles (`V_i =
//! m_i / rho_i`; ideal gas and products, water excluded) is recorded beside it
//! ([`volume_average`]): for ideal gases at rest it is exactly `sum (gamma - 1) m e / A`, the
//! quantity the energy bracket below bounds, so the two together show whether energy is
//! held by a few compressed particles that the gauges do not see.
//!
//! Energy bracket (REFERENCE.md section 4, no water): with the kinetic energy gone, `p A =
//! (gamma - 1) x internal energy` for each gas, 0.3 for the products (JWL at low density)
//! and 0.4 for air, so `0.3 E / A <= p_eq <= 0.4 E / A` with `E` the total energy and `A`
//! the chamber area.

use serde::{Deserialize, Serialize};

/// Settling-detection parameters (case table `[equilibrium]`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Settling {
    /// Length `W` of the trailing window, s.
    pub window: f64,
    /// Largest relative spread `s` and relative variation of `p_bar` in the window.
    pub tolerance: f64,
    /// Stop the run as soon as the chamber has settled (`time.end` stays the limit).
    pub stop: bool,
}

impl Default for Settling {
    fn default() -> Self {
        Settling {
            window: 5.0e-4,
            tolerance: 0.2,
            stop: true,
        }
    }
}

impl Settling {
    /// Checks the parameters; `Err((key, message))`.
    pub fn check(&self) -> Result<(), (&'static str, String)> {
        if !(self.window > 0.0 && self.window.is_finite()) {
            return Err((
                "equilibrium.window",
                format!("expected a positive duration in s, got {}", self.window),
            ));
        }
        if !(self.tolerance > 0.0 && self.tolerance < 1.0) {
            return Err((
                "equilibrium.tolerance",
                format!(
                    "expected a relative tolerance in (0, 1), got {}",
                    self.tolerance
                ),
            ));
        }
        Ok(())
    }
}

/// Volume-averaged pressure and relative spread `(p_bar, s)` of the samples `(V_i, p_i)`.
pub fn volume_average(samples: impl Iterator<Item = (f64, f64)>) -> (f64, f64) {
    let (mut v, mut vp, mut vpp) = (0.0, 0.0, 0.0);
    for (vi, pi) in samples {
        v += vi;
        vp += vi * pi;
        vpp += vi * pi * pi;
    }
    if !(v > 0.0) {
        return (f64::NAN, f64::NAN);
    }
    let mean = vp / v;
    let var = (vpp / v - mean * mean).max(0.0);
    (mean, var.sqrt() / mean.abs().max(f64::MIN_POSITIVE))
}

/// Result of the settling test.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Equilibrium {
    /// Equilibrium gas pressure, Pa (mean of `p_bar` over the window).
    pub p: f64,
    /// Time at which the chamber settled, s (or the end time when it did not).
    pub t: f64,
    /// Whether the settling test passed.
    pub settled: bool,
    /// Largest spread `s` in the window.
    pub spread: f64,
}

/// Collects `(t, p_bar, s)` samples and applies the settling test.
#[derive(Debug, Clone)]
pub struct Monitor {
    pub params: Settling,
    samples: Vec<(f64, f64, f64)>,
    settled: Option<Equilibrium>,
}

impl Monitor {
    pub fn new(params: Settling) -> Self {
        Monitor {
            params,
            samples: Vec::new(),
            settled: None,
        }
    }

    /// All samples `(t, p_bar, s)`.
    pub fn samples(&self) -> &[(f64, f64, f64)] {
        &self.samples
    }

    /// Adds a sample; returns true the first time the chamber counts as settled.
    pub fn push(&mut self, t: f64, p_bar: f64, spread: f64) -> bool {
        self.samples.push((t, p_bar, spread));
        if self.settled.is_some() || t < self.params.window {
            return false;
        }
        let w = self.window_stats(t);
        if w.settled {
            self.settled = Some(w);
            return true;
        }
        false
    }

    /// Window statistics at time `t` (the test applied to `[t - W, t]`).
    fn window_stats(&self, t: f64) -> Equilibrium {
        let t0 = t - self.params.window;
        let start = self.samples.partition_point(|s| s.0 < t0);
        let win = &self.samples[start..];
        if win.is_empty() {
            return Equilibrium {
                p: f64::NAN,
                t,
                settled: false,
                spread: f64::NAN,
            };
        }
        // time-weighted mean of p_bar (steps are not uniform)
        let (mut acc, mut dur) = (0.0, 0.0);
        for w in win.windows(2) {
            let dt = w[1].0 - w[0].0;
            acc += 0.5 * (w[0].1 + w[1].1) * dt;
            dur += dt;
        }
        let mean = if dur > 0.0 { acc / dur } else { win[0].1 };
        let (lo, hi) = win
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), s| {
                (a.min(s.1), b.max(s.1))
            });
        let spread = win.iter().map(|s| s.2).fold(0.0, f64::max);
        let tol = self.params.tolerance;
        let settled = t - win[0].0 >= 0.99 * self.params.window
            && spread <= tol
            && (hi - mean).abs() <= tol * mean
            && (mean - lo).abs() <= tol * mean;
        Equilibrium {
            p: mean,
            t,
            settled,
            spread,
        }
    }

    /// The equilibrium: the settled state if the test passed, else the last window's mean
    /// flagged as not settled.
    pub fn result(&self) -> Option<Equilibrium> {
        if let Some(s) = self.settled {
            return Some(s);
        }
        let t = self.samples.last()?.0;
        Some(self.window_stats(t))
    }
}

/// The energy bracket of REFERENCE.md section 4 for a chamber of area `area` (m^2 per m of
/// depth in 2D) holding total energy `energy` (J/m): `(0.3 E/A, 0.4 E/A)`, Pa.
pub fn energy_bracket(energy: f64, area: f64) -> (f64, f64) {
    (0.3 * energy / area, 0.4 * energy / area)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn volume_average_of_two_cells() {
        // 1 m^3 at 1 bar and 3 m^3 at 2 bar: mean 1.75 bar, rms deviation sqrt(3)/4 bar
        let (m, s) = volume_average([(1.0, 1.0e5), (3.0, 2.0e5)].into_iter());
        assert!((m - 1.75e5).abs() < 1e-6);
        assert!((s - 3f64.sqrt() / 4.0 / 1.75).abs() < 1e-12);
    }

    #[test]
    fn decaying_oscillation_settles_at_its_mean() {
        // p_bar = 50 bar (1 + 0.5 exp(-t/tau) sin(w t)), spread decaying the same way
        let prm = Settling {
            window: 1.0e-3,
            tolerance: 0.05,
            stop: true,
        };
        let mut m = Monitor::new(prm);
        let tau = 1.0e-3;
        let mut first = None;
        for k in 0..20_000 {
            let t = k as f64 * 1.0e-6;
            let a = 0.5 * (-t / tau).exp();
            if m.push(t, 5.0e6 * (1.0 + a * (2.0e4 * t).sin()), a) && first.is_none() {
                first = Some(t);
            }
        }
        let eq = m.result().unwrap();
        assert!(eq.settled);
        // settled once the envelope a = 0.5 exp(-t/tau) is below 0.05 over a full window
        let t_env = tau * (0.5f64 / 0.05).ln();
        assert!(first.unwrap() >= t_env && first.unwrap() < t_env + 1.5e-3);
        assert!((eq.p - 5.0e6).abs() < 0.02 * 5.0e6, "{}", eq.p);
    }

    #[test]
    fn growing_pressure_never_settles() {
        let mut m = Monitor::new(Settling::default());
        for k in 0..10_000 {
            let t = k as f64 * 1.0e-6;
            // grows by e^0.5 = 1.65 over every default window of 0.5 ms
            m.push(t, 1.0e6 * (t / 1.0e-3).exp(), 0.0);
        }
        assert!(!m.result().unwrap().settled);
    }

    #[test]
    fn bracket_for_the_default_chamber() {
        // 4.370 MJ/m of TNT plus 62.5 kJ/m of air at 1 bar (p V / 0.4) in the 0.5 m x 0.5 m
        // quarter: REFERENCE.md's 53.2 to 70.9 bar
        let e = 4.370e6 + 1.0e5 * 0.25 / 0.4;
        let (lo, hi) = energy_bracket(e, 0.25);
        assert!((lo - 53.2e5).abs() < 0.05e5 && (hi - 70.9e5).abs() < 0.05e5);
    }
}
