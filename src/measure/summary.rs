//! The typed summary of a run (`summary.json`): written by the run with this struct and read
//! back by the same struct (sweeps, the paper report, tests).
//!
//! Non-finite numbers are written as `null` (as serde_json does for every `f64`) and read
//! back as NaN ([`nan_null`]); a quantity that may be missing is an `Option`.

use crate::engine::integrate::Counters;
use crate::engine::timing::PhaseTimes;
use crate::measure::equilibrium::Reads;
pub use crate::measure::mixing::ResolutionSummary;
use crate::measure::verify::SlabMetrics;
use serde::{Deserialize, Deserializer, Serialize};
use std::collections::BTreeMap;
use std::path::Path;

/// Reads a number written as `null` (NaN or infinite when written) back as NaN.
pub fn nan_null<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::NAN))
}

/// `Some(x)` for a finite `x`: what a number written as `null` when non-finite reads back as.
pub fn finite(x: f64) -> Option<f64> {
    x.is_finite().then_some(x)
}

/// Whether the run reached its end time.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    #[default]
    Completed,
    /// Went unphysical or reached `time.max_steps` (the reason is in [`Summary::error`]).
    Failed,
    /// Stopped by a signal (SIGINT, SIGTERM) after a whole step, every record so far
    /// written ([`crate::job::interrupt`]).
    Interrupted,
}

impl Status {
    /// `completed` or `failed`, as in the file.
    pub fn as_str(self) -> &'static str {
        match self {
            Status::Completed => "completed",
            Status::Failed => "failed",
            Status::Interrupted => "interrupted",
        }
    }
}

impl std::fmt::Display for Status {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// `summary.json`: what a finished (or failed) run measured. (`Default`: an empty summary,
/// for tests.)
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct Summary {
    pub case: String,
    pub status: Status,
    /// Why the run stopped early (`null` when it completed).
    pub error: Option<String>,
    pub dimension: usize,
    /// Real particles at the end.
    pub particles: usize,
    /// Fixed (wall) particles.
    pub fixed_particles: usize,
    pub steps: u64,
    /// Time reached, s.
    #[serde(deserialize_with = "nan_null")]
    pub t_end: f64,
    /// Wall-clock time of the run, s.
    #[serde(deserialize_with = "nan_null")]
    pub wall_s: f64,
    /// Worker threads of the run.
    pub threads: usize,
    #[serde(deserialize_with = "nan_null")]
    pub particle_steps_per_s: f64,
    #[serde(deserialize_with = "nan_null")]
    pub pair_interactions_per_s: f64,
    /// `(M_end - M_0) / M_0`.
    #[serde(deserialize_with = "nan_null")]
    pub mass_drift: f64,
    /// Total energy at the start and the end, J/m^(3-d).
    #[serde(deserialize_with = "nan_null")]
    pub energy_initial: f64,
    #[serde(deserialize_with = "nan_null")]
    pub energy_final: f64,
    /// `(E_end - E_0) / |E_0|`.
    #[serde(deserialize_with = "nan_null")]
    pub energy_drift: f64,
    /// Mass of every material present, by name.
    pub mass_by_material: BTreeMap<String, f64>,
    pub counters: Counters,
    pub gauges: Vec<GaugeSummary>,
    /// The pressure on each wall segment ([`crate::measure::wall_loads`]): its peak (the
    /// reflected pressure), arrival, impulse and positive phase as for a gauge, and its
    /// last value (empty without walls).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub wall_loads: Vec<WallLoadSummary>,
    /// Real particles outside the domain box at the end.
    pub escaped_particles: usize,
    /// Work of the wall repulsion forces, J/m^(3-d).
    #[serde(deserialize_with = "nan_null")]
    pub wall_repulsion_work: f64,
    /// Particles per material, the largest neighbour mass ratio and the stray gas
    /// particles at each snapshot ([`crate::measure::mixing`]).
    #[serde(default)]
    pub resolution: ResolutionSummary,
    /// Wall-clock seconds by phase of the step ([`crate::engine::timing`]).
    #[serde(default)]
    pub timing: PhaseTimes,
    /// Per step criterion (`cfl`, `wall`, ...): the steps it set and their mean size.
    #[serde(default)]
    pub step_limiters: BTreeMap<String, LimiterShare>,
    pub output_folder: String,
    /// Closed chambers and cases with an `[equilibrium]` table: the settling test.
    #[serde(flatten)]
    pub settling: Option<SettlingSummary>,
    /// Cases with a `[reference]`: the comparison with it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub verification: Option<Verification>,
}

/// The steps one step criterion set.
#[derive(Debug, Clone, Copy, Default, Serialize, Deserialize, PartialEq)]
pub struct LimiterShare {
    /// Steps whose stable size it set.
    pub steps: u64,
    /// Their mean size, s.
    #[serde(deserialize_with = "nan_null")]
    pub mean_dt: f64,
}

impl LimiterShare {
    /// Counts the steps `(criterion, dt)` by criterion.
    pub fn tally<'a>(steps: impl Iterator<Item = (&'a str, f64)>) -> BTreeMap<String, Self> {
        let mut m: BTreeMap<String, LimiterShare> = BTreeMap::new();
        for (why, dt) in steps {
            let e = m.entry(why.to_string()).or_default();
            e.mean_dt += dt;
            e.steps += 1;
        }
        for e in m.values_mut() {
            e.mean_dt /= e.steps as f64;
        }
        m
    }
}

impl Summary {
    /// Reads a run folder's `summary.json`.
    pub fn read(path: &Path) -> anyhow::Result<Summary> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| anyhow::anyhow!("cannot read {}: {e}", path.display()))?;
        serde_json::from_str(&text).map_err(|e| anyhow::anyhow!("{}: {e}", path.display()))
    }

    /// The equilibrium gas pressure, Pa (`None` without a settling test or a result).
    pub fn equilibrium_p(&self) -> Option<f64> {
        self.settling.as_ref().and_then(|s| s.equilibrium_p)
    }

    /// The settling test's block.
    pub fn equilibrium(&self) -> Option<&EquilibriumSummary> {
        self.settling.as_ref().map(|s| &s.equilibrium)
    }

    /// The measured quantities of the sweep tables, `(name, value)` in table order
    /// ([`Summary::measure_names`]): the equilibrium pressure, each gauge's peak and
    /// arrival, then each gauge's peak overpressure, positive impulse and positive-phase
    /// duration, then the largest peak and impulse over the wall segments.
    pub fn measures(&self) -> Vec<(String, Option<f64>)> {
        let names = Summary::measure_names(self.gauges.iter().map(|g| g.name.as_str()));
        let mut values = vec![self.equilibrium_p()];
        values.extend(self.gauges.iter().flat_map(|g| [g.peak_p, g.arrival_t]));
        values.extend(
            self.gauges
                .iter()
                .flat_map(|g| [g.peak_overpressure, g.impulse, g.positive_duration]),
        );
        // the most loaded wall segment (no value without walls)
        let largest = |f: fn(&WallLoadSummary) -> Option<f64>| {
            self.wall_loads
                .iter()
                .filter_map(f)
                .fold(None, |m: Option<f64>, v| Some(m.map_or(v, |m| m.max(v))))
        };
        values.push(largest(|w| w.load.peak_p));
        values.push(largest(|w| w.load.impulse));
        names.into_iter().zip(values).collect()
    }

    /// The names of [`Summary::measures`] for gauges of these names (`wall peak` and
    /// `wall impulse`: the largest over the wall segments) (known before a run:
    /// `blastsph optimise` checks its measure against them).
    pub fn measure_names<'a>(gauges: impl Iterator<Item = &'a str> + Clone) -> Vec<String> {
        let mut m = vec!["equilibrium_p".to_string()];
        for g in gauges.clone() {
            m.push(format!("peak {g}"));
            m.push(format!("arrival {g}"));
        }
        for g in gauges {
            m.push(format!("overpressure {g}"));
            m.push(format!("impulse {g}"));
            m.push(format!("duration {g}"));
        }
        m.push("wall peak".into());
        m.push("wall impulse".into());
        m
    }

    /// The quantities of the `verification` block that have a reference value, `(name,
    /// value, reference)`: the Sedov shock radius (exact), the L1 errors against an exact
    /// Riemann solution (exact 0), the gauge peaks against Cole's law and the peak
    /// overpressures against Kinney & Graham's (empirical). For convergence studies.
    pub fn reference_measures(&self) -> Vec<(String, Option<f64>, f64)> {
        let mut m = Vec::new();
        match &self.verification {
            Some(Verification::Sedov(s)) => {
                m.push((
                    "shock radius".into(),
                    finite(s.r_shock_sph),
                    s.r_shock_exact,
                ));
            }
            Some(Verification::Riemann(r)) => {
                for (n, v) in [("L1 rho", r.l1_rho), ("L1 u", r.l1_u), ("L1 p", r.l1_p)] {
                    m.push((n.into(), finite(v), 0.0));
                }
            }
            Some(Verification::Cole(c)) => {
                for p in &c.peaks {
                    m.push((
                        format!("peak {} (Cole)", p.gauge),
                        finite(p.peak_sph),
                        p.peak_cole,
                    ));
                }
            }
            Some(Verification::FreeAir(c)) => {
                for p in &c.peaks {
                    m.push((
                        format!("overpressure {} (Kinney & Graham)", p.gauge),
                        finite(p.overpressure_sph),
                        p.overpressure_law,
                    ));
                }
            }
            _ => {}
        }
        m
    }

    /// Gauge `k`'s peak pressure, Pa (NaN when missing).
    pub fn gauge_peak(&self, k: usize) -> f64 {
        self.gauges
            .get(k)
            .and_then(|g| g.peak_p)
            .unwrap_or(f64::NAN)
    }

    /// Gauge `k`'s arrival time, s (NaN when missing).
    pub fn gauge_arrival(&self, k: usize) -> f64 {
        self.gauges
            .get(k)
            .and_then(|g| g.arrival_t)
            .unwrap_or(f64::NAN)
    }
}

/// One gauge: its peak and the shock's arrival ([`crate::measure::gauges`]).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct GaugeSummary {
    pub name: String,
    pub position: Vec<f64>,
    /// Peak pressure, Pa (chamber gauges: the incident shock's).
    pub peak_p: Option<f64>,
    /// Arrival time, s.
    pub arrival_t: Option<f64>,
    /// Peak overpressure, Pa: the peak above the record's first (ambient) value.
    #[serde(default)]
    pub peak_overpressure: Option<f64>,
    /// Positive-phase impulse, Pa s: the integral of `p - p0` over the positive phase
    /// ([`crate::measure::gauges::GaugeTrace::positive_phase`]; in a closed chamber to the
    /// end of the record).
    #[serde(default)]
    pub impulse: Option<f64>,
    /// Positive-phase duration, s (null when the record ends inside the phase).
    #[serde(default)]
    pub positive_duration: Option<f64>,
    /// Decay time of the peak, s: from the peak until the overpressure has fallen to 1/e
    /// of it ([`crate::measure::gauges::GaugeTrace::decay_time`]).
    #[serde(default)]
    pub decay_time: Option<f64>,
    /// The material that covered the gauge at the peak's sample (the one with the largest
    /// share of the interpolation's weight), and the fraction of the samples that each
    /// material covered (`none`: no particle did).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub peak_material: Option<String>,
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub covered_by: BTreeMap<String, f64>,
    /// Chamber gauges: the whole record's largest pressure and the definition used.
    #[serde(flatten)]
    pub chamber: Option<ChamberGauge>,
}

/// One wall segment in the summary: its measures as a gauge's, and its pressure at the
/// end of the run.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct WallLoadSummary {
    #[serde(flatten)]
    pub load: GaugeSummary,
    /// The segment's pressure at the last sample, Pa.
    pub final_p: Option<f64>,
}

/// What a chamber gauge adds to [`GaugeSummary`].
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct ChamberGauge {
    /// Largest pressure of the whole record, Pa.
    #[serde(deserialize_with = "nan_null")]
    pub max_p: f64,
    pub definition: String,
}

/// The settling test's results: `equilibrium_p` and the `equilibrium` block.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct SettlingSummary {
    /// The equilibrium pressure, Pa (the same as `equilibrium.p`).
    pub equilibrium_p: Option<f64>,
    pub equilibrium: EquilibriumSummary,
}

/// The `equilibrium` block ([`crate::measure::equilibrium`]).
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct EquilibriumSummary {
    /// Equilibrium pressure, Pa: the window mean of the volume-averaged gas pressure
    /// (`crate::measure::equilibrium`).
    pub p: Option<f64>,
    /// When the chamber settled (or the end time), s.
    pub t: Option<f64>,
    pub settled: bool,
    /// Relative spread of the gauges' window means.
    pub spread: Option<f64>,
    #[serde(deserialize_with = "nan_null")]
    pub window: f64,
    #[serde(deserialize_with = "nan_null")]
    pub tolerance: f64,
    pub reads: Reads,
    pub definition: String,
    /// The gauges' level: the window mean of the mean gauge pressure, Pa.
    #[serde(default)]
    pub gauges_p: Option<f64>,
    /// Volume-averaged gas pressure at the end, Pa.
    pub gas_volume_average_p: Option<f64>,
    /// Kinetic over total energy at the end.
    pub kinetic_fraction: Option<f64>,
    /// Chambers holding gas only: the energy bracket 0.3 E/A <= p_eq <= 0.4 E/A.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub energy_bracket: Option<EnergyBracket>,
}

/// The energy bracket of a gas-only chamber, Pa.
#[derive(Debug, Clone, Copy, Serialize, Deserialize)]
pub struct EnergyBracket {
    #[serde(deserialize_with = "nan_null")]
    pub low: f64,
    #[serde(deserialize_with = "nan_null")]
    pub high: f64,
    /// The equilibrium pressure lies within it.
    pub within: bool,
    /// The volume-averaged gas pressure lies within it.
    pub gas_volume_average_within: bool,
}

/// The comparison with the case's reference, one form per reference kind.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(untagged)]
pub enum Verification {
    Cole(ColeCheck),
    FreeAir(FreeAirCheck),
    Taylor(TaylorCheck),
    Riemann(RiemannCheck),
    Sedov(SedovCheck),
    /// The comparison could not be made.
    Error {
        error: String,
    },
}

/// Gauge peaks against Cole's law.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct ColeCheck {
    pub reference: String,
    #[serde(deserialize_with = "nan_null")]
    pub charge_mass: f64,
    pub peaks: Vec<ColePeak>,
}

/// One gauge against Cole's law.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct ColePeak {
    pub gauge: String,
    #[serde(deserialize_with = "nan_null")]
    pub r_over_a: f64,
    #[serde(deserialize_with = "nan_null")]
    pub r: f64,
    #[serde(deserialize_with = "nan_null")]
    pub peak_sph: f64,
    #[serde(deserialize_with = "nan_null")]
    pub peak_cole: f64,
    #[serde(deserialize_with = "nan_null")]
    pub ratio: f64,
    /// Decay time of the computed peak to 1/e, s ([`crate::measure::gauges::GaugeTrace::decay_time`]).
    #[serde(default = "nan", deserialize_with = "nan_null")]
    pub decay_sph: f64,
    /// Cole's decay constant theta, s ([`crate::measure::verify::cole_decay`]).
    #[serde(default = "nan", deserialize_with = "nan_null")]
    pub decay_cole: f64,
    #[serde(default = "nan", deserialize_with = "nan_null")]
    pub decay_ratio: f64,
}

fn nan() -> f64 {
    f64::NAN
}

/// Gauge peaks of a charge in free air against Kinney & Graham's (1985) empirical law.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct FreeAirCheck {
    pub reference: String,
    #[serde(deserialize_with = "nan_null")]
    pub charge_mass: f64,
    pub peaks: Vec<FreeAirPeak>,
}

/// One gauge of a free-air blast: peak overpressure against the empirical law, with the
/// measured arrival time and positive impulse.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct FreeAirPeak {
    pub gauge: String,
    /// Distance from the charge centre, m.
    #[serde(deserialize_with = "nan_null")]
    pub r: f64,
    /// Scaled distance `R / W^(1/3)`, m/kg^(1/3).
    #[serde(deserialize_with = "nan_null")]
    pub z: f64,
    /// Peak overpressure, Pa: SPH, and the empirical law's.
    #[serde(deserialize_with = "nan_null")]
    pub overpressure_sph: f64,
    #[serde(deserialize_with = "nan_null")]
    pub overpressure_law: f64,
    #[serde(deserialize_with = "nan_null")]
    pub ratio: f64,
    /// Arrival time, s, and positive-phase impulse, Pa s (SPH; `None` if not measured).
    pub arrival_sph: Option<f64>,
    pub impulse_sph: Option<f64>,
}

/// A detonating slab against the Taylor wave.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct TaylorCheck {
    pub reference: String,
    #[serde(deserialize_with = "nan_null")]
    pub gamma: f64,
    pub metrics: SlabMetrics,
}

/// L1 errors against the exact Riemann solution.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct RiemannCheck {
    pub reference: String,
    #[serde(deserialize_with = "nan_null")]
    pub l1_rho: f64,
    #[serde(deserialize_with = "nan_null")]
    pub l1_u: f64,
    #[serde(deserialize_with = "nan_null")]
    pub l1_p: f64,
    pub range: [f64; 2],
    /// Two materials: L1 of (rho, u, p) left and right of the exact contact.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub l1_left: Option<[f64; 3]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub l1_right: Option<[f64; 3]>,
    /// Two materials: `[p_left, p_right, u_left, u_right]` of the particles of each
    /// material nearest the contact.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub contact: Option<[f64; 4]>,
}

/// A blast front against the Sedov-Taylor solution.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct SedovCheck {
    pub reference: String,
    #[serde(deserialize_with = "nan_null")]
    pub xi0: f64,
    #[serde(deserialize_with = "nan_null")]
    pub r_shock_exact: f64,
    #[serde(deserialize_with = "nan_null")]
    pub r_shock_sph: f64,
    #[serde(deserialize_with = "nan_null")]
    pub r_shock_rel_error: f64,
    #[serde(deserialize_with = "nan_null")]
    pub r_peak_sph: f64,
    #[serde(deserialize_with = "nan_null")]
    pub rho_peak_sph: f64,
    #[serde(deserialize_with = "nan_null")]
    pub rho_peak_exact: f64,
}

#[cfg(test)]
mod tests {
    use super::*;

    fn gauge(chamber: bool) -> GaugeSummary {
        GaugeSummary {
            name: "A".into(),
            position: vec![0.0, 0.1],
            peak_p: Some(2e6),
            arrival_t: None,
            peak_overpressure: Some(1.9e6),
            impulse: (!chamber).then_some(3.5),
            positive_duration: None,
            decay_time: Some(2e-5),
            peak_material: None,
            covered_by: Default::default(),
            chamber: chamber.then(|| ChamberGauge {
                max_p: f64::NAN,
                definition: "d".into(),
            }),
        }
    }

    /// Gauges and verification blocks come back as they were written; NaN as null.
    #[test]
    fn parts_read_back_what_was_written() {
        for chamber in [false, true] {
            let v = serde_json::to_value(gauge(chamber)).unwrap();
            assert_eq!(v.get("max_p").is_some(), chamber);
            if chamber {
                assert!(v["max_p"].is_null());
            }
            let g: GaugeSummary = serde_json::from_value(v).unwrap();
            assert_eq!(g.chamber.is_some(), chamber);
            assert_eq!(g.peak_p, Some(2e6));
        }
        let checks = [
            Verification::Riemann(RiemannCheck {
                reference: "r".into(),
                l1_rho: 0.1,
                l1_u: f64::NAN,
                l1_p: 0.3,
                range: [0.0, 1.0],
                l1_left: Some([1.0, 2.0, 3.0]),
                l1_right: None,
                contact: Some([1.0, 2.0, 3.0, 4.0]),
            }),
            Verification::Error { error: "e".into() },
            Verification::Cole(ColeCheck {
                reference: "c".into(),
                charge_mass: 1.0,
                peaks: vec![],
            }),
        ];
        for c in checks {
            let v = serde_json::to_value(&c).unwrap();
            let back: Verification = serde_json::from_value(v.clone()).unwrap();
            assert_eq!(
                std::mem::discriminant(&back),
                std::mem::discriminant(&c),
                "{v}"
            );
        }
    }
}
