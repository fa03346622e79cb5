//! Pressure gauges: sampling the pressure at fixed points every step, the peak and the
//! shock's arrival of each record, and the gauges' part of the summary.

use crate::engine::integrate::Simulation;
use crate::measure::summary::{finite, ChamberGauge, GaugeSummary};
use crate::vector::Vector;
use std::collections::BTreeMap;

/// Pressure history of one gauge.
#[derive(Debug, Clone)]
pub struct GaugeTrace {
    pub name: String,
    pub position: Vec<f64>,
    /// Pressure, Pa, at each sample time (NaN where no particle covers the point).
    pub p: Vec<f64>,
    /// The material covering the point at each sample (its index; `u16::MAX` where none
    /// does), as [`Simulation::pressure_and_cover`] finds it; empty for records that have
    /// none (wall segments).
    pub material: Vec<u16>,
}

/// How a chamber gauge finds its incident shock ([`GaugeTrace::incident`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Incident {
    /// The window after the arrival in which the peak is taken, s (`chamber.peak_window`).
    pub window: f64,
    /// The ambient pressure, Pa: the arrival is at twice the larger of this and the
    /// record's first value.
    pub ambient: f64,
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

    /// Positive-phase impulse, Pa s, of the record after its half-rise arrival
    /// ([`GaugeTrace::positive_phase`]). `None` without an arrival.
    pub fn positive_impulse(&self, t: &[f64]) -> Option<f64> {
        let ta = self.arrival(t)?;
        self.positive_phase(t, ta).map(|ph| ph.impulse)
    }

    /// The positive phase after the arrival time `ta` (s): from the last sample at or below
    /// the ambient pressure `p0` (the record's first value) before `ta` to the first
    /// crossing back to `p0` after it (linearly interpolated; `end = None` when the record
    /// ends inside the phase, as in a closed chamber), with the impulse, the integral of
    /// the overpressure `p - p0` over it (trapezoidal rule, up to the end of the record if
    /// the phase does not end). `None` when no sample lies at or after `ta`.
    pub fn positive_phase(&self, t: &[f64], ta: f64) -> Option<PositivePhase> {
        let p0 = *self.p.iter().find(|x| x.is_finite())?;
        let k0 = t.iter().position(|&x| x >= ta)?;
        // from the start of the rise: back to the last sample at ambient before the arrival
        let start = (0..k0).rev().find(|&k| !(self.p[k] > p0)).unwrap_or(0);
        let mut sum = 0.0;
        let mut end = None;
        for k in start..self.p.len() - 1 {
            let (a, b) = (self.p[k] - p0, self.p[k + 1] - p0);
            if !(a.is_finite() && b.is_finite()) {
                continue;
            }
            if k >= k0 && b <= 0.0 {
                // the positive phase ends between k and k + 1
                let f = if a > 0.0 { a / (a - b) } else { 0.0 };
                sum += 0.5 * a.max(0.0) * (t[k + 1] - t[k]) * f;
                end = Some(t[k] + f * (t[k + 1] - t[k]));
                break;
            }
            sum += 0.5 * (a.max(0.0) + b.max(0.0)) * (t[k + 1] - t[k]);
        }
        Some(PositivePhase {
            start: t[start],
            end,
            impulse: sum,
        })
    }

    /// The decay time of the peak at sample `k_peak`, s: from the peak to the first time
    /// after it that the overpressure has fallen to `1/e` of the peak overpressure
    /// (linearly interpolated; Cole's decay constant `theta` for an exponential pulse).
    /// `None` when it does not fall that far within the record.
    pub fn decay_time(&self, t: &[f64], k_peak: usize) -> Option<f64> {
        let p0 = *self.p.iter().find(|x| x.is_finite())?;
        let over = self.p[k_peak] - p0;
        if !(over > 0.0) {
            return None;
        }
        let level = over / std::f64::consts::E;
        for k in k_peak..self.p.len() - 1 {
            let (a, b) = (self.p[k] - p0, self.p[k + 1] - p0);
            if a.is_finite() && b.is_finite() && b <= level {
                let f = if a > b { (a - level) / (a - b) } else { 1.0 };
                return Some(t[k] + f * (t[k + 1] - t[k]) - t[k_peak]);
            }
        }
        None
    }

    /// The index of the largest finite sample in `[from, to)` (the peak's sample).
    fn argmax(&self, from: usize, to: usize) -> Option<usize> {
        (from..to.min(self.p.len()))
            .filter(|&k| self.p[k].is_finite())
            .max_by(|&a, &b| self.p[a].total_cmp(&self.p[b]))
    }

    /// The incident shock (chamber gauges): its arrival time, s, the first time the
    /// pressure reaches twice the larger of its initial value and `how.ambient` (linearly
    /// interpolated between samples), and its peak, Pa, the largest pressure within
    /// `how.window` s after the arrival. `None` when the pressure never reaches that level.
    ///
    /// The ambient matters for a gauge at or in a water shield: the water starts at 0 Pa
    /// (the paper's state, `e = 0` at the reference density), so a gauge on its surface
    /// starts at about half the air's pressure, and the rise to the ambient as water and
    /// air settle took the place of the shock (measured, chamber with gap 1 and water 2,
    /// gauge A at the water's outer surface: "arrival" at 9.8 us at 50 x 50 and 5.8 us at
    /// 100 x 100, when the pressure reached 1 bar, while it reached 2 bar at 12.4 and
    /// 17.9 us and 10 bar at 15.3 and 20.3 us).
    pub fn incident(&self, t: &[f64], how: Incident) -> Option<(f64, f64)> {
        let window = how.window;
        let p0 = *self.p.iter().find(|x| x.is_finite())?;
        let level = 2.0 * p0.max(how.ambient);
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
            .map(|(n, x, mask)| {
                let (p, m) = sample_cover(sim, x, mask.as_deref());
                GaugeTrace {
                    name: n.clone(),
                    position: x.to_vec(),
                    p: vec![p],
                    material: vec![m],
                }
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
            let (p, m) = sample_cover(sim, x, mask.as_deref());
            tr.p.push(p);
            tr.material.push(m);
        }
    }

    /// The gauges' part of the summary; `peak_window` is the chamber's incident-shock window
    /// (`None` for other cases); `names` are the materials' names, for what covered each
    /// gauge.
    ///
    /// The chamber's ambient pressure for the arrival ([`Incident::ambient`]) is the largest
    /// first reading among its gauges: a gauge in the air reads the ambient air, one at or
    /// in the shield less.
    pub fn summaries(&self, peak_window: Option<f64>, names: &[String]) -> Vec<GaugeSummary> {
        let ambient = self
            .traces
            .iter()
            .filter_map(|g| g.p.iter().copied().find(|x| x.is_finite()))
            .fold(0.0, f64::max);
        let how = peak_window.map(|window| Incident { window, ambient });
        self.traces
            .iter()
            .map(|g| {
                let mut s = g.summary(&self.times, how);
                g.add_cover(&mut s, &self.times, how, names);
                s
            })
            .collect()
    }
}

/// Pressure at `x`, Pa, interpolated over the materials in `only` (all when `None`), and
/// the material covering the point; NaN and `u16::MAX` where no particle covers it.
pub fn sample_cover<const D: usize>(
    sim: &Simulation<D>,
    x: &Vector<D>,
    only: Option<&[bool]>,
) -> (f64, u16) {
    sim.pressure_and_cover(x, only)
        .unwrap_or((f64::NAN, u16::MAX))
}

/// Pressure at `x`, Pa, interpolated over the materials in `only` (all when `None`); NaN
/// where no particle covers the point.
pub fn sample<const D: usize>(sim: &Simulation<D>, x: &Vector<D>, only: Option<&[bool]>) -> f64 {
    sim.interpolate_pressure(x, only).unwrap_or(f64::NAN)
}

impl GaugeTrace {
    /// Adds to the summary `s` of this record what covered the gauge: the material at the
    /// peak's sample and the fraction of the samples each material covered (`names`: the
    /// materials' names; nothing for a record without materials).
    pub fn add_cover(
        &self,
        s: &mut GaugeSummary,
        times: &[f64],
        incident: Option<Incident>,
        names: &[String],
    ) {
        if self.material.len() != self.p.len() || self.p.is_empty() {
            return;
        }
        let name = |m: u16| {
            names
                .get(m as usize)
                .cloned()
                .unwrap_or_else(|| "none".to_string())
        };
        let mut counts: BTreeMap<String, usize> = BTreeMap::new();
        for &m in &self.material {
            *counts.entry(name(m)).or_default() += 1;
        }
        let n = self.material.len() as f64;
        s.covered_by = counts.into_iter().map(|(k, c)| (k, c as f64 / n)).collect();
        s.peak_material = self
            .arrival_and_peak(times, incident)
            .1
            .map(|k| name(self.material[k]));
    }

    /// The summary's arrival and the sample of its peak ([`GaugeTrace::summary`]): with a
    /// chamber's `peak_window`, the incident shock's arrival and the largest sample within
    /// the window after it; else the half-rise arrival and the record's largest sample.
    fn arrival_and_peak(
        &self,
        times: &[f64],
        incident: Option<Incident>,
    ) -> (Option<f64>, Option<usize>) {
        match incident {
            Some(how) => match self.incident(times, how) {
                Some((ta, _)) => {
                    let k = times.iter().position(|&x| x >= ta).unwrap_or(times.len());
                    let e = times
                        .iter()
                        .position(|&x| x > ta + how.window)
                        .unwrap_or(times.len());
                    (Some(ta), self.argmax(k.saturating_sub(1), e))
                }
                None => (None, None),
            },
            None => (self.arrival(times), self.argmax(0, times.len())),
        }
    }

    /// One gauge in the summary. Chamber gauges (`incident` given): the incident shock's
    /// arrival and peak ([`GaugeTrace::incident`] with the chamber's `peak_window`), beside
    /// the largest pressure of the whole record (`max_p`); other cases: the record's peak
    /// and the half-rise arrival ([`GaugeTrace::arrival`]).
    pub fn summary(&self, times: &[f64], incident: Option<Incident>) -> GaugeSummary {
        let p0 = self.p.iter().copied().find(|x| x.is_finite());
        let (arrival, k_peak) = self.arrival_and_peak(times, incident);
        let peak = k_peak.map(|k| self.p[k]);
        let phase = arrival.and_then(|ta| self.positive_phase(times, ta));
        GaugeSummary {
            name: self.name.clone(),
            position: self.position.clone(),
            peak_p: peak.and_then(finite),
            arrival_t: arrival.and_then(finite),
            peak_overpressure: match (peak, p0, arrival) {
                (Some(pk), Some(p0), Some(_)) => finite(pk - p0),
                _ => None,
            },
            impulse: phase.as_ref().and_then(|ph| finite(ph.impulse)),
            positive_duration: phase
                .as_ref()
                .and_then(|ph| ph.end.map(|e| e - ph.start))
                .and_then(finite),
            decay_time: arrival
                .and(k_peak)
                .and_then(|k| self.decay_time(times, k))
                .and_then(finite),
            peak_material: None,
            covered_by: BTreeMap::new(),
            chamber: incident.map(|_| ChamberGauge {
                max_p: self.peak(),
                definition: "arrival: first time the gauge pressure reaches twice its \
                    initial value; peak: largest pressure within chamber.peak_window \
                    after it; impulse: integral of p - p0 from the start of the rise to \
                    the return to p0 (to the end of the record in a closed chamber, \
                    where the pressure stays above p0: positive_duration is then null)"
                    .into(),
            }),
        }
    }
}

/// The positive phase of a gauge record ([`GaugeTrace::positive_phase`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PositivePhase {
    /// Start of the rise (the last sample at ambient before the arrival), s.
    pub start: f64,
    /// Return to the ambient pressure, s; `None` when the record ends inside the phase.
    pub end: Option<f64>,
    /// Integral of the overpressure over the phase, Pa s.
    pub impulse: f64,
}

#[cfg(test)]
mod tests {
    use super::{GaugeTrace, Incident};

    fn window(window: f64) -> Incident {
        Incident {
            window,
            ambient: 0.0,
        }
    }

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
            material: Vec::new(),
        };
        (t, g)
    }

    #[test]
    fn incident_shock_ignores_the_late_spike() {
        let (t, g) = record();
        let (ta, peak) = g.incident(&t, window(1e-4)).unwrap();
        // 2 bar is reached at 10 + 1/24.5 us on the linear rise
        assert!((ta - (10.0 + 1.0 / 24.5) * 1e-6).abs() < 1e-12, "{ta}");
        assert!((peak - 50e5).abs() < 1e-6, "{peak}");
        // the whole-record peak is the spike; a window reaching it takes it
        assert!((g.peak() - 400e5).abs() < 1e-6);
        assert!((g.incident(&t, window(3e-4)).unwrap().1 - 400e5).abs() < 1e-6);
    }

    /// A Friedlander pulse `p0 + P (1 - s/T) e^(-s/T)` arriving at `ta` (a jump, then the
    /// decay through a negative phase): the positive impulse is `P T / e` exactly, the
    /// positive phase lasts `T`, and the overpressure falls to `P/e` at `s` with
    /// `(1 - s) e^(-s) = 1/e` (0.3178... T, by bisection here); the summary reports them
    /// with the peak overpressure `P`.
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
            material: Vec::new(),
        };
        let exact = pk * tp / std::f64::consts::E;
        let i = g.positive_impulse(&t).unwrap();
        assert!((i - exact).abs() < 5e-3 * exact, "{i} vs {exact}");
        let s = g.summary(&t, None);
        assert!((s.impulse.unwrap() - exact).abs() < 5e-3 * exact);
        let dur = s.positive_duration.unwrap();
        assert!((dur - tp).abs() < 2e-3 * tp, "duration {dur} vs {tp}");
        // the first sample after the jump lies one sample (1e-3 T) into the decay
        assert!((s.peak_overpressure.unwrap() - pk).abs() < 3e-3 * pk);
        // (1 - s) e^-s = 1/e by bisection
        let (mut lo, mut hi) = (0.0f64, 1.0f64);
        for _ in 0..60 {
            let m = 0.5 * (lo + hi);
            if (1.0 - m) * (-m).exp() > (-1.0f64).exp() {
                lo = m
            } else {
                hi = m
            }
        }
        let decay = s.decay_time.unwrap();
        assert!(
            (decay - lo * tp).abs() < 2e-3 * tp,
            "decay {decay} vs {}",
            lo * tp
        );
    }

    /// In a closed chamber the pressure stays above its initial value: the positive phase
    /// does not end, its duration is not reported, and the impulse is the integral of the
    /// overpressure to the end of the record (here the pulse of [`record`]: its triangle and
    /// the 1 bar that follows, by hand), and the chamber's peak is the incident one.
    #[test]
    fn a_phase_that_does_not_end_has_no_duration() {
        let (t, g) = record();
        let s = g.summary(&t, Some(window(1e-4)));
        assert!(s.positive_duration.is_none());
        assert!((s.peak_p.unwrap() - 50e5).abs() < 1e-6);
        assert!((s.peak_overpressure.unwrap() - 49e5).abs() < 1e-6);
        // rise 10-12 us to 49 bar over, decay to 1 bar over at 40 us, then 1 bar to
        // 499 us with the 2 us spike (399 bar over) at 299-301 us (trapezoids at its edges)
        let tri = 0.5 * 49e5 * 2e-6 + 0.5 * (49e5 + 1e5) * 28e-6;
        let flat = 1e5 * (499e-6 - 40e-6);
        let spike = 398e5 * 2e-6 + 398e5 * 1e-6;
        let want = tri + flat + spike;
        let got = s.impulse.unwrap();
        assert!((got - want).abs() < 2e-3 * want, "{got} vs {want}");
    }

    #[test]
    fn a_gauge_that_never_doubles_has_no_incident_shock() {
        let t = vec![0.0, 1e-6, 2e-6];
        let g = GaugeTrace {
            name: "g".into(),
            position: vec![0.0],
            p: vec![1e5, 1.5e5, 1.9e5],
            material: Vec::new(),
        };
        assert!(g.incident(&t, window(1e-4)).is_none());
    }

    /// A gauge on the surface of a water shield (the water at 0 Pa, the air at 1 bar)
    /// starts at 0.5 bar and rises to the ambient 1 bar within 5 us as the two settle;
    /// the shock arrives at 20 us (linear rise to 100 bar at 22 us). Among the chamber's
    /// gauges, one in the air reads the 1 bar ambient: the summaries time the arrival at
    /// the shock (2 bar, on its rise), where the record's own first value would time it at
    /// the settling (1 bar, at 5 us).
    #[test]
    fn a_gauge_on_the_shield_times_the_shock_not_the_settling() {
        use super::Gauges;
        let t: Vec<f64> = (0..200).map(|k| k as f64 * 0.5e-6).collect();
        let shield = t
            .iter()
            .map(|&t| {
                let us = t * 1e6;
                let bar = if us < 5.0 {
                    0.5 + 0.5 * us / 5.0
                } else if us < 20.0 {
                    1.0
                } else if us < 22.0 {
                    1.0 + 49.5 * (us - 20.0)
                } else {
                    100.0
                };
                bar * 1e5
            })
            .collect();
        let trace = |name: &str, p: Vec<f64>| GaugeTrace {
            name: name.into(),
            position: vec![0.0, 0.1],
            p,
            material: Vec::new(),
        };
        let own = trace("A", shield);
        let (ta_own, _) = own.incident(&t, window(1e-4)).unwrap();
        assert!((ta_own - 5e-6).abs() < 1e-12, "{ta_own}");
        let gauges = Gauges::<2> {
            points: vec![
                ("A".into(), [0.0, 0.1], None),
                ("B".into(), [0.0, 0.2], None),
            ],
            times: t.clone(),
            traces: vec![own, trace("B", vec![1e5; t.len()])],
        };
        let s = gauges.summaries(Some(1e-4), &[]);
        let ta = s[0].arrival_t.unwrap();
        // 2 bar on the rise from 1 bar at 20 us at 49.5 bar/us
        assert!((ta - (20.0 + 1.0 / 49.5) * 1e-6).abs() < 1e-12, "{ta}");
        assert!((s[0].peak_p.unwrap() - 100e5).abs() < 1e-6);
        assert!(s[1].arrival_t.is_none());
    }
}
