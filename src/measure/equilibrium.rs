//! Equilibrium (quasi-static) gas pressure of a closed chamber (paper section 7: "the
//! mixture of the gas and air gradually reaches a thermodynamic equilibrium with a constant
//! gas pressure").
//!
//! Definition used here (as the paper read its 48 bar off the gauge histories): at every
//! step each pressure gauge reads the gas at its position, by default the whole gas mixture
//! (chamber gas and detonation products, not the liquids: [`Reads::Gas`]), and the gauges
//! give their mean `p_bar`. The chamber has *settled* at time `t` when, over the trailing
//! window `[t - W, t]`,
//! - the gauges' time means agree: `(max - min) / mean <= tolerance` over the gauges'
//!   window means (the gas still sloshes about its mean; a time mean is what one reads off
//!   a gauge history as its "constant" level), and
//! - `p_bar` stays within `tolerance` of its window mean at every sample.
//!
//! The equilibrium pressure is the window mean, over that same window, of the
//! volume-averaged gas pressure `sum V_i p_i / sum V_i` over the gas particles (`V_i = m_i /
//! rho_i`; air and products, water excluded; [`volume_average`]). Without settling, the run
//! reports the mean over the last window and says that it had not settled. The gauges'
//! window mean of `p_bar` is reported beside it (`gauges_p`).
//!
//! Why the volume average and not the gauges (since 2026-12-21): the gauges test that the
//! pressure is uniform, but each reads the few particles within a kernel of its point, so
//! their level carries the particle noise. Measured on the default scheme: four 24 x 24
//! no-water chambers whose initial positions differ at the 1e-12 level gave gauge levels
//! within 3.7 % of each other and volume averages within 0.9 %; a change of the
//! second-law tolerance moved the 50 x 50 gauges' level by 2.3 % and the volume average by
//! 0.1 %. For ideal gases at rest the volume average is exactly `sum (gamma - 1) m e / A`,
//! the quantity the energy bracket below bounds.
//!
//! Energy bracket (docs/chamber.md, no water): with the kinetic energy gone, `p A =
//! (gamma - 1) x internal energy` for each gas, 0.3 for the products (JWL at low density)
//! and 0.4 for air, so `0.3 E / A <= p_eq <= 0.4 E / A` with `E` the total energy and `A`
//! the chamber area.

use crate::engine::integrate::Simulation;
use crate::measure::gauges::sample;
use crate::measure::summary::{finite, EnergyBracket, EquilibriumSummary, SettlingSummary};
use crate::vector::Vector;
use serde::{Deserialize, Serialize};

/// What the gauges read for the settling test (case key `equilibrium.reads`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Reads {
    /// The gas mixture at the gauge: every material whose EOS is a gas (air and the
    /// detonation products), whatever the gauge's own `materials` (default).
    #[default]
    Gas,
    /// The gauge's own `materials` (the chamber gauges: every material), as for the
    /// peaks; a gauge covered by other materials reads nothing and the others decide.
    Gauges,
}

/// Settling-detection parameters (case table `[equilibrium]`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Settling {
    /// Length `W` of the trailing window, s (default 1 ms: longer than the period, about
    /// 0.6 ms, at which the gas of the paper's chamber sloshes; with 0.5 ms a window that
    /// caught one high phase settled 15 % above the late level).
    pub window: f64,
    /// Largest relative spread of the gauges' window means, and largest relative
    /// deviation of `p_bar` from its window mean.
    pub tolerance: f64,
    /// Stop the run as soon as the chamber has settled (`time.end` stays the limit).
    pub stop: bool,
    /// What the gauges read.
    pub reads: Reads,
}

impl Default for Settling {
    fn default() -> Self {
        Settling {
            window: 1.0e-3,
            tolerance: 0.2,
            stop: true,
            reads: Reads::Gas,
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

/// Mean of the finite readings and their relative spread `(max - min) / mean`; NaN when
/// none is finite.
pub fn mean_and_spread(values: &[f64]) -> (f64, f64) {
    let fin = values.iter().copied().filter(|p| p.is_finite());
    let (mut n, mut sum, mut lo, mut hi) = (0usize, 0.0, f64::INFINITY, f64::NEG_INFINITY);
    for p in fin {
        n += 1;
        sum += p;
        lo = lo.min(p);
        hi = hi.max(p);
    }
    if n == 0 {
        return (f64::NAN, f64::NAN);
    }
    let mean = sum / n as f64;
    (mean, (hi - lo) / mean.abs().max(f64::MIN_POSITIVE))
}

/// Result of the settling test.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Equilibrium {
    /// Equilibrium gas pressure, Pa (mean of `p_bar` over the window).
    pub p: f64,
    /// Time at which the chamber settled, s (or the end time when it did not).
    pub t: f64,
    /// Whether the settling test passed.
    pub settled: bool,
    /// Relative spread of the gauges' window means.
    pub spread: f64,
}

/// Collects the gauges' readings step by step and applies the settling test.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Monitor {
    pub params: Settling,
    /// `(t, p_bar, instantaneous spread)` per sample.
    samples: Vec<(f64, f64, f64)>,
    /// The readings of every sample, `n_gauges` per sample.
    readings: Vec<f64>,
    n_gauges: usize,
    settled: Option<Equilibrium>,
}

impl Monitor {
    pub fn new(params: Settling, n_gauges: usize) -> Self {
        Monitor {
            params,
            samples: Vec::new(),
            readings: Vec::new(),
            n_gauges,
            settled: None,
        }
    }

    /// All samples `(t, p_bar, s)`, `s` the gauges' instantaneous relative spread.
    pub fn samples(&self) -> &[(f64, f64, f64)] {
        &self.samples
    }

    /// The gauges' readings at sample `k`, Pa.
    pub fn readings(&self, k: usize) -> &[f64] {
        &self.readings[k * self.n_gauges..(k + 1) * self.n_gauges]
    }

    /// Adds the gauges' readings at time `t` (NaN: the gauge reads nothing); returns true
    /// the first time the chamber counts as settled.
    pub fn push(&mut self, t: f64, readings: &[f64]) -> bool {
        assert_eq!(readings.len(), self.n_gauges, "one reading per gauge");
        let (p_bar, s) = mean_and_spread(readings);
        self.samples.push((t, p_bar, s));
        self.readings.extend_from_slice(readings);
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

    /// Time-weighted (trapezoid) mean over samples `start..end` of `value(k)`, skipping the
    /// intervals where it is not finite; NaN when none is.
    fn time_mean(&self, start: usize, end: usize, value: impl Fn(usize) -> f64) -> f64 {
        let (mut acc, mut dur) = (0.0, 0.0);
        for k in start + 1..end {
            let (a, b) = (value(k - 1), value(k));
            if a.is_finite() && b.is_finite() {
                let dt = self.samples[k].0 - self.samples[k - 1].0;
                acc += 0.5 * (a + b) * dt;
                dur += dt;
            }
        }
        if dur > 0.0 {
            acc / dur
        } else {
            let v = value(start);
            if v.is_finite() {
                v
            } else {
                f64::NAN
            }
        }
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
        let end = self.samples.len();
        let mean = self.time_mean(start, end, |k| self.samples[k].1);
        let gauge_means: Vec<f64> = (0..self.n_gauges)
            .map(|g| self.time_mean(start, end, |k| self.readings[k * self.n_gauges + g]))
            .collect();
        let (_, spread) = mean_and_spread(&gauge_means);
        let (lo, hi) = win
            .iter()
            .filter(|s| s.1.is_finite())
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), s| {
                (a.min(s.1), b.max(s.1))
            });
        let tol = self.params.tolerance;
        let settled = t - win[0].0 >= 0.99 * self.params.window
            && mean.is_finite()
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

    /// Time mean of `values` (one per sample) over the window `[t - W, t]`, Pa.
    pub fn window_mean(&self, t: f64, values: &[f64]) -> f64 {
        let start = self
            .samples
            .partition_point(|s| s.0 < t - self.params.window);
        let end = self.samples.partition_point(|s| s.0 <= t).min(values.len());
        if start >= end {
            return f64::NAN;
        }
        self.time_mean(start, end, |k| values[k])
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

/// The energy bracket of docs/chamber.md for a chamber of area `area` (m^2 per m of
/// depth in 2D) holding total energy `energy` (J/m): `(0.3 E/A, 0.4 E/A)`, Pa.
pub fn energy_bracket(energy: f64, area: f64) -> (f64, f64) {
    (0.3 * energy / area, 0.4 * energy / area)
}

/// The settling test wired to a run: what each gauge reads for it (`equilibrium.reads`),
/// the [`Monitor`], and the volume-averaged gas pressure and kinetic energy fraction at
/// every sample.
pub struct Watch<const D: usize> {
    pub monitor: Monitor,
    /// Gauge positions and the materials each reads for the test.
    points: Vec<(Vector<D>, Option<Vec<bool>>)>,
    /// `gas[m]`: material `m` is a gas.
    gas: Vec<bool>,
    /// `(volume-averaged gas pressure, kinetic fraction)` per sample.
    pub gas_avg: Vec<(f64, f64)>,
}

impl<const D: usize> Watch<D> {
    /// A watch over `gauges` (name, position, own material mask); `gas[m]` says whether
    /// material `m` is a gas.
    pub fn new(
        params: Settling,
        gauges: &[(String, Vector<D>, Option<Vec<bool>>)],
        gas: Vec<bool>,
    ) -> Self {
        let points = gauges
            .iter()
            .map(|(_, x, mask)| {
                let reads = match params.reads {
                    Reads::Gas => Some(gas.clone()),
                    Reads::Gauges => mask.clone(),
                };
                (*x, reads)
            })
            .collect();
        Watch {
            monitor: Monitor::new(params, gauges.len()),
            points,
            gas,
            gas_avg: Vec::new(),
        }
    }

    /// Samples the current state; true when the chamber settled now and the run is to stop
    /// there (`equilibrium.stop`).
    pub fn push(&mut self, sim: &Simulation<D>) -> bool {
        let readings: Vec<f64> = self
            .points
            .iter()
            .map(|(x, mask)| sample(sim, x, mask.as_deref()))
            .collect();
        let settled = self.monitor.push(sim.t, &readings) && self.monitor.params.stop;
        self.gas_avg
            .push((gas_pressure(sim, &self.gas).0, kinetic_fraction(sim)));
        settled
    }

    /// The summary's `equilibrium_p` and `equilibrium` block; `bracket` is the chamber's
    /// total energy (J/m) and area (m^2) when it holds gas only (the energy bracket applies).
    pub fn summary(&self, bracket: Option<(f64, f64)>) -> SettlingSummary {
        let eq = self.monitor.result();
        let last = self.gas_avg.last();
        let gauges_p = eq.and_then(|e| finite(e.p));
        let avg: Vec<f64> = self.gas_avg.iter().map(|g| g.0).collect();
        let p = eq
            .and_then(|e| finite(self.monitor.window_mean(e.t, &avg)))
            .or(gauges_p);
        let energy_bracket = bracket.map(|(energy, area)| {
            let (lo, hi) = energy_bracket(energy, area);
            let p = p.unwrap_or(f64::NAN);
            let pv = last.map_or(f64::NAN, |g| g.0);
            EnergyBracket {
                low: lo,
                high: hi,
                within: p >= lo && p <= hi,
                gas_volume_average_within: pv >= lo && pv <= hi,
            }
        });
        SettlingSummary {
            equilibrium_p: p,
            equilibrium: EquilibriumSummary {
                p,
                t: eq.and_then(|e| finite(e.t)),
                settled: eq.is_some_and(|e| e.settled),
                spread: eq.and_then(|e| finite(e.spread)),
                window: self.monitor.params.window,
                tolerance: self.monitor.params.tolerance,
                reads: self.monitor.params.reads,
                definition: "window mean of the volume-averaged gas pressure over the trailing \
                    window at which the chamber settled: the gauges' time means agree within the \
                    tolerance ((max - min)/mean) and the mean gauge pressure stays within the \
                    tolerance of its window mean"
                    .into(),
                gauges_p,
                gas_volume_average_p: last.and_then(|g| finite(g.0)),
                kinetic_fraction: last.and_then(|g| finite(g.1)),
                energy_bracket,
            },
        }
    }
}

/// Volume-averaged gas pressure and its relative spread over the gas particles
/// ([`volume_average`]); `gas[m]` says whether material `m` is a gas.
pub fn gas_pressure<const D: usize>(sim: &Simulation<D>, gas: &[bool]) -> (f64, f64) {
    let p = &sim.particles;
    volume_average(
        (0..p.n_real)
            .filter(|&i| gas[p.mat[i] as usize])
            .map(|i| (p.m[i] / p.rho[i], p.p[i])),
    )
}

/// Kinetic energy over total energy.
pub fn kinetic_fraction<const D: usize>(sim: &Simulation<D>) -> f64 {
    let (k, i) = sim.energies();
    k / (k + i)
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
        // two gauges 5 MPa (1 + a sin(w t) -+ a/2), a = 0.5 exp(-t/tau): p_bar = 5 MPa (1 +
        // a sin(w t)), the gauges' offset decaying the same way
        let prm = Settling {
            window: 1.0e-3,
            tolerance: 0.05,
            ..Default::default()
        };
        let mut m = Monitor::new(prm, 2);
        let tau = 1.0e-3;
        let mut first = None;
        for k in 0..20_000 {
            let t = k as f64 * 1.0e-6;
            let a = 0.5 * (-t / tau).exp();
            let p = 1.0 + a * (2.0e4 * t).sin();
            let r = [5.0e6 * (p - 0.5 * a), 5.0e6 * (p + 0.5 * a)];
            if m.push(t, &r) && first.is_none() {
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

    /// The equilibrium pressure's window mean: a volume average rising linearly while the
    /// gauges read a constant has, over the settling window, the mean of the line there
    /// (the trapezoid rule is exact for it), whatever the samples after that window.
    #[test]
    fn window_mean_of_a_line_is_its_midpoint() {
        let mut m = Monitor::new(Settling::default(), 1);
        let w = Settling::default().window;
        let mut avg = Vec::new();
        let mut settled = None;
        for k in 0..3000 {
            let t = k as f64 * 1.0e-6;
            if m.push(t, &[1.0e6]) && settled.is_none() {
                settled = Some(t);
            }
            avg.push(2.0e6 + 1.0e9 * t);
        }
        let t = m.result().unwrap().t;
        assert_eq!(Some(t), settled);
        let expect = 2.0e6 + 1.0e9 * (t - 0.5 * w);
        let got = m.window_mean(t, &avg);
        assert!((got / expect - 1.0).abs() < 1e-3, "{got} vs {expect}");
    }

    #[test]
    fn sloshing_about_a_common_level_settles() {
        // gauges in antiphase, +-30 % about 4 MPa for ever: each instant they differ by 60 %,
        // but p_bar is constant and their time means agree to the truncated period
        let mut m = Monitor::new(Settling::default(), 2);
        let w = 2.0 * std::f64::consts::PI / 1.0e-4;
        let mut first = None;
        for k in 0..2_000 {
            let t = k as f64 * 1.0e-6;
            let s = 0.3 * (w * t).sin();
            if m.push(t, &[4.0e6 * (1.0 + s), 4.0e6 * (1.0 - s)]) && first.is_none() {
                first = Some(t);
            }
        }
        let eq = m.result().unwrap();
        assert!(eq.settled);
        // as soon as the first full window is in
        let w = Settling::default().window;
        assert!((first.unwrap() - w).abs() < 2.0e-6, "{first:?}");
        assert!((eq.p - 4.0e6).abs() < 1e-9 * 4.0e6, "{}", eq.p);
        assert!(eq.spread < 0.05, "{}", eq.spread);
    }

    #[test]
    fn a_lasting_difference_between_gauges_never_settles() {
        // steady readings, but one gauge 30 % above the other: spread 0.26 > 0.2
        let mut m = Monitor::new(Settling::default(), 3);
        for k in 0..2_000 {
            let t = k as f64 * 1.0e-6;
            // the third gauge is covered (reads nothing): the other two decide
            m.push(t, &[4.0e6, 5.2e6, f64::NAN]);
        }
        let eq = m.result().unwrap();
        assert!(!eq.settled);
        assert!((eq.spread - 1.2 / 4.6).abs() < 1e-12, "{}", eq.spread);
        assert!((eq.p - 4.6e6).abs() < 1e-6, "{}", eq.p);
    }

    #[test]
    fn growing_pressure_never_settles() {
        let mut m = Monitor::new(Settling::default(), 1);
        for k in 0..10_000 {
            let t = k as f64 * 1.0e-6;
            // grows by e^0.5 = 1.65 every 0.5 ms
            m.push(t, &[1.0e6 * (t / 1.0e-3).exp()]);
        }
        assert!(!m.result().unwrap().settled);
    }

    #[test]
    fn bracket_for_the_default_chamber() {
        // 4.370 MJ/m of TNT plus 62.5 kJ/m of air at 1 bar (p V / 0.4) in the 0.5 m x 0.5 m
        // quarter: docs/chamber.md's 53.2 to 70.9 bar
        let e = 4.370e6 + 1.0e5 * 0.25 / 0.4;
        let (lo, hi) = energy_bracket(e, 0.25);
        assert!((lo - 53.2e5).abs() < 0.05e5 && (hi - 70.9e5).abs() < 0.05e5);
    }
}
