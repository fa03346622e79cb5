//! Pressure gauges: sampling the pressure at fixed points every step, the peak and the
//! shock's arrival of each record, and the gauges' part of the summary.

use crate::engine::integrate::Simulation;
use crate::measure::summary::{finite, ChamberGauge, GaugeSummary};
use crate::vector::Vector;

/// Pressure history of one gauge.
#[derive(Debug, Clone)]
pub struct GaugeTrace {
    pub name: String,
    pub position: Vec<f64>,
    /// Pressure, Pa, at each sample time (NaN where no particle covers the point).
    pub p: Vec<f64>,
}

impl GaugeTrace {
    /// Largest pressure, Pa.
    pub fn peak(&self) -> f64 {
        self.p
            .iter()
            .cloned()
            .filter(|x| x.is_finite())
            .fold(f64::NEG_INFINITY, f64::max)
    }

    /// Shock arrival time, s: the first time the pressure has risen half-way from its
    /// initial value to its peak (the middle of the smeared shock front). `None` when the
    /// pressure never rises.
    pub fn arrival(&self, t: &[f64]) -> Option<f64> {
        let p0 = *self.p.iter().find(|x| x.is_finite())?;
        let peak = self.peak();
        if !(peak > p0 + 1e-9 * p0.abs().max(1e-30)) {
            return None;
        }
        let half = p0 + 0.5 * (peak - p0);
        let k = self.p.iter().position(|&x| x >= half)?;
        if k == 0 {
            return Some(t[0]);
        }
        // linear interpolation between the samples around the crossing
        let (pa, pb) = (self.p[k - 1], self.p[k]);
        let f = if pb > pa {
            (half - pa) / (pb - pa)
        } else {
            1.0
        };
        Some(t[k - 1] + f * (t[k] - t[k - 1]))
    }

    /// Positive-phase impulse, Pa s: the integral of the overpressure `p - p0` (`p0` the
    /// record's first value) from the arrival ([`GaugeTrace::arrival`]) to the first sample
    /// after it where the overpressure is no longer positive (trapezoidal rule; the end of
    /// the record if it never falls back). `None` without an arrival.
    pub fn positive_impulse(&self, t: &[f64]) -> Option<f64> {
        let p0 = *self.p.iter().find(|x| x.is_finite())?;
        let ta = self.arrival(t)?;
        let k0 = t.iter().position(|&x| x >= ta)?;
        // from the start of the rise: back to the last sample at ambient before the arrival
        let start = (0..k0).rev().find(|&k| !(self.p[k] > p0)).unwrap_or(0);
        let mut sum = 0.0;
        for k in start..self.p.len() - 1 {
            let (a, b) = (self.p[k] - p0, self.p[k + 1] - p0);
            if !(a.is_finite() && b.is_finite()) {
                continue;
            }
            if k >= k0 && b <= 0.0 {
                // the positive phase ends between k and k + 1
                if a > 0.0 {
                    sum += 0.5 * a * (t[k + 1] - t[k]) * a / (a - b);
                }
                break;
            }
            sum += 0.5 * (a.max(0.0) + b.max(0.0)) * (t[k + 1] - t[k]);
        }
        Some(sum)
    }

    /// The incident shock (chamber gauges): its arrival time, s, the first time the
    /// pressure reaches twice its initial value (linearly interpolated between samples),
    /// and its peak, Pa, the largest pressure within `window` s after the arrival.
    /// `None` when the pressure never doubles.
    pub fn incident(&self, t: &[f64], window: f64) -> Option<(f64, f64)> {
        let p0 = *self.p.iter().find(|x| x.is_finite())?;
        let level = 2.0 * p0;
        let k = self.p.iter().position(|&x| x >= level)?;
        let ta = if k == 0 {
            t[0]
        } else {
            let (pa, pb) = (self.p[k - 1], self.p[k]);
            let f = if pb > pa && pa.is_finite() {
                (level - pa) / (pb - pa)
            } else {
                1.0
            };
            t[k - 1] + f * (t[k] - t[k - 1])
        };
        let peak = self.p[k..]
            .iter()
            .zip(&t[k..])
            .take_while(|(_, &tt)| tt <= ta + window)
            .map(|(&x, _)| x)
            .filter(|x| x.is_finite())
            .fold(f64::NEG_INFINITY, f64::max);
        Some((ta, peak))
    }
}

/// The gauges of a run and their records.
pub struct Gauges<const D: usize> {
    /// Name, position and, when restricted, the mask over the materials the gauge sees.
    pub points: Vec<(String, Vector<D>, Option<Vec<bool>>)>,
    /// Sample times, s.
    pub times: Vec<f64>,
    pub traces: Vec<GaugeTrace>,
}

impl<const D: usize> Gauges<D> {
    /// The gauges at `points`, with their first sample of the current state.
    pub fn new(points: Vec<(String, Vector<D>, Option<Vec<bool>>)>, sim: &Simulation<D>) -> Self {
        let traces = points
            .iter()
            .map(|(n, x, mask)| GaugeTrace {
                name: n.clone(),
                position: x.to_vec(),
                p: vec![sample(sim, x, mask.as_deref())],
            })
            .collect();
        Gauges {
            points,
            times: vec![0.0],
            traces,
        }
    }

    /// Samples every gauge at the current state.
    pub fn sample(&mut self, sim: &Simulation<D>) {
        self.times.push(sim.t);
        for (tr, (_, x, mask)) in self.traces.iter_mut().zip(&self.points) {
            tr.p.push(sample(sim, x, mask.as_deref()));
        }
    }

    /// The gauges' part of the summary; `peak_window` is the chamber's incident-shock window
    /// (`None` for other cases).
    pub fn summaries(&self, peak_window: Option<f64>) -> Vec<GaugeSummary> {
        self.traces
            .iter()
            .map(|g| g.summary(&self.times, peak_window))
            .collect()
    }
}

/// Pressure at `x`, Pa, interpolated over the materials in `only` (all when `None`); NaN
/// where no particle covers the point.
pub fn sample<const D: usize>(sim: &Simulation<D>, x: &Vector<D>, only: Option<&[bool]>) -> f64 {
    sim.interpolate_pressure(x, only).unwrap_or(f64::NAN)
}

impl GaugeTrace {
    /// One gauge in the summary. Chamber gauges (`peak_window` given): the incident shock's
    /// arrival and peak ([`GaugeTrace::incident`] with the chamber's `peak_window`), beside
    /// the largest pressure of the whole record (`max_p`); other cases: the record's peak
    /// and the half-rise arrival ([`GaugeTrace::arrival`]).
    pub fn summary(&self, times: &[f64], peak_window: Option<f64>) -> GaugeSummary {
        match peak_window {
            Some(window) => {
                let inc = self.incident(times, window);
                GaugeSummary {
                    name: self.name.clone(),
                    position: self.position.clone(),
                    peak_p: inc.and_then(|(_, p)| finite(p)),
                    arrival_t: inc.and_then(|(t, _)| finite(t)),
                    impulse: None,
                    chamber: Some(ChamberGauge {
                        max_p: self.peak(),
                        definition: "arrival: first time the gauge pressure reaches twice its \
                            initial value; peak: largest pressure within chamber.peak_window \
                            after it"
                            .into(),
                    }),
                }
            }
            None => GaugeSummary {
                name: self.name.clone(),
                position: self.position.clone(),
                peak_p: finite(self.peak()),
                arrival_t: self.arrival(times).and_then(finite),
                impulse: self.positive_impulse(times).and_then(finite),
                chamber: None,
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::GaugeTrace;

    /// A synthetic record: ambient 1 bar, a triangular blast pulse arriving at 10 us
    /// (linear rise to 50 bar at 12 us, decay to 2 bar at 40 us), then a larger late spike
    /// (products passing the gauge) at 300 us.
    fn record() -> (Vec<f64>, GaugeTrace) {
        let t: Vec<f64> = (0..500).map(|k| k as f64 * 1e-6).collect();
        let p = t
            .iter()
            .map(|&t| {
                let us = t * 1e6;
                let bar = if us < 10.0 {
                    1.0
                } else if us < 12.0 {
                    1.0 + 24.5 * (us - 10.0)
                } else if us < 40.0 {
                    50.0 - 48.0 * (us - 12.0) / 28.0
                } else if (299.0..=301.0).contains(&us) {
                    400.0
                } else {
                    2.0
                };
                bar * 1e5
            })
            .collect();
        let g = GaugeTrace {
            name: "g".into(),
            position: vec![0.0, 0.1],
            p,
        };
        (t, g)
    }

    #[test]
    fn incident_shock_ignores_the_late_spike() {
        let (t, g) = record();
        let (ta, peak) = g.incident(&t, 1e-4).unwrap();
        // 2 bar is reached at 10 + 1/24.5 us on the linear rise
        assert!((ta - (10.0 + 1.0 / 24.5) * 1e-6).abs() < 1e-12, "{ta}");
        assert!((peak - 50e5).abs() < 1e-6, "{peak}");
        // the whole-record peak is the spike; a window reaching it takes it
        assert!((g.peak() - 400e5).abs() < 1e-6);
        assert!((g.incident(&t, 3e-4).unwrap().1 - 400e5).abs() < 1e-6);
    }

    /// A Friedlander pulse `p0 + P (1 - s/T) e^(-s/T)` arriving at `ta` (a jump, then the
    /// decay through a negative phase): the positive impulse is `P T / e` exactly.
    #[test]
    fn positive_impulse_of_a_friedlander_pulse() {
        let (p0, pk, tp, ta) = (1e5, 3e5, 2e-4, 1e-4);
        let t: Vec<f64> = (0..4000).map(|k| k as f64 * 2e-7).collect();
        let p = t
            .iter()
            .map(|&t| {
                if t < ta {
                    p0
                } else {
                    let s = (t - ta) / tp;
                    p0 + pk * (1.0 - s) * (-s).exp()
                }
            })
            .collect();
        let g = GaugeTrace {
            name: "g".into(),
            position: vec![1.0],
            p,
        };
        let exact = pk * tp / std::f64::consts::E;
        let i = g.positive_impulse(&t).unwrap();
        assert!((i - exact).abs() < 5e-3 * exact, "{i} vs {exact}");
    }

    #[test]
    fn a_gauge_that_never_doubles_has_no_incident_shock() {
        let t = vec![0.0, 1e-6, 2e-6];
        let g = GaugeTrace {
            name: "g".into(),
            position: vec![0.0],
            p: vec![1e5, 1.5e5, 1.9e5],
        };
        assert!(g.incident(&t, 1e-4).is_none());
    }
}
