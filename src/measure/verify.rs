//! Comparison of a run with the reference named in the case's `[reference]` table: the
//! exact Riemann solution (shock tubes), the Sedov-Taylor similarity solution, the Taylor
//! wave behind a planar CJ detonation (TNT slab) or Cole's empirical law for the peak
//! pressure of an underwater explosion (docs/verification.md).

use crate::engine::particles::Particles;
use crate::exact::riemann::{Primitive, RiemannProblem, StiffGas};
use crate::exact::sedov::Sedov;
use crate::exact::taylor::{EndCondition, TaylorWave};
use crate::measure::summary::{
    nan_null, ColeCheck, ColePeak, FreeAirCheck, FreeAirPeak, RiemannCheck, SedovCheck,
    TaylorCheck, Verification,
};
use serde::{Deserialize, Serialize};

/// A state of a Riemann problem (SI or consistent dimensionless units), with the side's
/// own stiffened gas where the two sides differ (`gamma`, default the reference's;
/// `p_inf` in Pa, default 0: an ideal gas).
#[derive(Debug, Clone, Copy, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct State {
    pub rho: f64,
    #[serde(default)]
    pub u: f64,
    pub p: f64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gamma: Option<f64>,
    #[serde(default)]
    pub p_inf: f64,
}

impl State {
    /// The side's material: its own `gamma` or the reference's `gamma`.
    fn material(&self, gamma: Option<f64>) -> Result<StiffGas, String> {
        match self.gamma.or(gamma) {
            Some(g) => Ok(StiffGas::new(g, self.p_inf)),
            None => Err("the Riemann reference needs gamma (for both sides or per side)".into()),
        }
    }
}

/// The exact solution a case is compared with.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum Reference {
    /// 1D Riemann problem, diaphragm at `x0`; errors measured over `range`. One ideal gas
    /// (`gamma`), or a stiffened gas per side (the states' `gamma` and `p_inf`).
    Riemann {
        #[serde(default, skip_serializing_if = "Option::is_none")]
        gamma: Option<f64>,
        x0: f64,
        left: State,
        right: State,
        range: [f64; 2],
    },
    /// Sedov-Taylor blast of total energy `energy` (whole space, mirror images included)
    /// at the origin in ambient density `rho0`.
    Sedov { gamma: f64, energy: f64, rho0: f64 },
    /// Planar CJ detonation initiated at x = 0 followed by the Taylor wave (docs/detonation.md)
    /// for products as a polytropic gas. Defaults: TNT of Table 1 (rho0 1630,
    /// D 6930) and the gamma that gives Table 1's p_CJ = 21 GPa (gamma = rho0 D^2/p_CJ - 1
    /// = 2.73), because the JWL products of the simulation reach that CJ state; `gamma = 3`
    /// gives the textbook curve with p_CJ = 19.57 GPa.
    /// Underwater explosion: peak pressures at the gauges against Cole's (1948) law
    /// `P_m = 52.4 MPa (W^(1/3)/R)^1.13` (W in kg TNT, R in m; valid for R/a > 10).
    Cole {
        charge_mass: f64,
        charge_radius: f64,
    },
    /// A TNT charge in free air: peak overpressures at the gauges against Kinney & Graham's
    /// (1985) empirical law ([`kinney_graham`]; W in kg TNT, ambient pressure `p0`, Pa).
    KinneyGraham {
        charge_mass: f64,
        #[serde(default = "atmosphere")]
        p0: f64,
    },
    Taylor {
        end: TaylorEnd,
        #[serde(default = "tnt_rho0")]
        rho0: f64,
        #[serde(default = "tnt_d")]
        d: f64,
        #[serde(default)]
        gamma: Option<f64>,
    },
}

/// End condition at the initiation plane of a slab.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TaylorEnd {
    Wall,
    Free,
}

fn atmosphere() -> f64 {
    101325.0
}

fn tnt_rho0() -> f64 {
    1630.0
}
fn tnt_d() -> f64 {
    6930.0
}

impl From<State> for Primitive {
    fn from(s: State) -> Self {
        Primitive {
            rho: s.rho,
            u: s.u,
            p: s.p,
        }
    }
}

/// The exact problem of a Riemann reference: one ideal gas or a stiffened gas per side.
pub fn riemann_problem(
    gamma: Option<f64>,
    left: &State,
    right: &State,
) -> Result<RiemannProblem, String> {
    Ok(RiemannProblem::two_materials(
        (*left).into(),
        left.material(gamma)?,
        (*right).into(),
        right.material(gamma)?,
    ))
}

/// An exact 1D profile at a fixed time: `x -> (rho, u, p)`.
pub type Profile = Box<dyn Fn(f64) -> (f64, f64, f64)>;

impl Reference {
    /// The exact 1D solution at time `t` (Riemann or Taylor references; solved once).
    pub fn exact_1d(&self, t: f64) -> Option<Profile> {
        match self {
            Reference::Riemann {
                gamma,
                x0,
                left,
                right,
                ..
            } => {
                let sol = riemann_problem(*gamma, left, right).ok()?.solve().ok()?;
                let x0 = *x0;
                Some(Box::new(move |x| {
                    let s = sol.sample((x - x0) / t.max(1e-300));
                    (s.rho, s.u, s.p)
                }))
            }
            Reference::Taylor { .. } => {
                let tw = self.taylor_wave()?;
                Some(Box::new(move |x| tw.state(x, t)))
            }
            _ => None,
        }
    }

    /// The Taylor-wave solution of a `taylor` reference.
    pub fn taylor_wave(&self) -> Option<TaylorWave> {
        match self {
            Reference::Taylor {
                end,
                rho0,
                d,
                gamma,
            } => Some(TaylorWave::new(
                *rho0,
                *d,
                gamma.unwrap_or_else(|| TaylorWave::gamma_for_p_cj(*rho0, *d, 21e9)),
                match end {
                    TaylorEnd::Wall => EndCondition::RigidWall,
                    TaylorEnd::Free => EndCondition::FreeEnd,
                },
            )),
            _ => None,
        }
    }
}

/// Measures of a detonating slab against the Taylor wave at time `t` (docs/detonation.md).
#[derive(Debug, Clone, Copy, Serialize, Deserialize)]
pub struct SlabMetrics {
    /// Largest SPH pressure (the front peak), Pa.
    #[serde(deserialize_with = "nan_null")]
    pub peak_p: f64,
    /// Position of that peak, m (the front).
    #[serde(deserialize_with = "nan_null")]
    pub front_x: f64,
    /// Exact front position D t, m.
    #[serde(deserialize_with = "nan_null")]
    pub front_exact: f64,
    /// Mean SPH pressure over 0 < x < 0.4 D t (the wall plateau), Pa.
    #[serde(deserialize_with = "nan_null")]
    pub plateau_p: f64,
    /// Exact plateau pressure (wall) or p(0) (free end), Pa.
    #[serde(deserialize_with = "nan_null")]
    pub plateau_exact: f64,
    /// CJ pressure of the reference, Pa.
    #[serde(deserialize_with = "nan_null")]
    pub p_cj: f64,
    /// Relative L1 error of the pressure over 0.2 D t < x < 0.9 D t:
    /// `sum |p_i - p(x_i)| V_i / sum |p(x_i)| V_i`.
    #[serde(deserialize_with = "nan_null")]
    pub l1_rel: f64,
}

/// Slab measures of a 1D run at time `t` (positions in `x[..][0]`).
pub fn slab_metrics<const D: usize>(p: &Particles<D>, tw: &TaylorWave, t: f64) -> SlabMetrics {
    let dt = tw.d * t;
    let (mut peak, mut front) = (f64::NEG_INFINITY, 0.0);
    let (mut pl, mut pln) = (0.0, 0.0);
    let (mut num, mut den) = (0.0, 0.0);
    for i in 0..p.n_real {
        let x = p.x[i][0];
        if p.p[i] > peak {
            peak = p.p[i];
            front = x;
        }
        let v = p.m[i] / p.rho[i];
        if x > 0.0 && x < 0.4 * dt {
            pl += p.p[i] * v;
            pln += v;
        }
        if x > 0.2 * dt && x < 0.9 * dt {
            let ex = tw.state(x, t).2;
            num += (p.p[i] - ex).abs() * v;
            den += ex.abs() * v;
        }
    }
    let plateau_exact = match tw.end {
        EndCondition::RigidWall => tw.wall_state().1,
        EndCondition::FreeEnd => tw.state(0.0, t).2,
    };
    SlabMetrics {
        peak_p: peak,
        front_x: front,
        front_exact: dt,
        plateau_p: if pln > 0.0 { pl / pln } else { f64::NAN },
        plateau_exact,
        p_cj: tw.p_cj(),
        l1_rel: if den > 0.0 { num / den } else { f64::NAN },
    }
}

/// L1 errors against the exact Riemann solution at time `t` over `[a, b]`:
/// `L1(f) = sum_i |f_i - f_exact(x_i)| V_i / sum_i V_i` with `V_i = m_i/rho_i`
/// (the spatial mean of the absolute error). Returns (rho, u, p) errors.
pub fn riemann_l1(
    p: &Particles<1>,
    prob: &RiemannProblem,
    x0: f64,
    t: f64,
    range: [f64; 2],
) -> Result<(f64, f64, f64), String> {
    let sol = prob.solve()?;
    let (mut er, mut eu, mut ep, mut vol) = (0.0, 0.0, 0.0, 0.0);
    for i in 0..p.n_real {
        let x = p.x[i][0];
        if x < range[0] || x > range[1] {
            continue;
        }
        let ex = sol.sample((x - x0) / t);
        let v = p.m[i] / p.rho[i];
        er += (p.rho[i] - ex.rho).abs() * v;
        eu += (p.v[i][0] - ex.u).abs() * v;
        ep += (p.p[i] - ex.p).abs() * v;
        vol += v;
    }
    if vol == 0.0 {
        return Err("no particle in the error range".into());
    }
    Ok((er / vol, eu / vol, ep / vol))
}

/// Shock radius and density peak of a radial blast measured from the particles:
/// particles are binned by distance from the origin (bins of width `dr`); the shock radius
/// is where the binned density, outside its peak, falls half-way from the peak to the
/// ambient density `rho0` (the middle of the smeared front). Returns
/// `(r_shock, r_peak, rho_peak)`.
pub fn blast_front<const D: usize>(
    p: &Particles<D>,
    rho0: f64,
    dr: f64,
) -> Option<(f64, f64, f64)> {
    let rmax = (0..p.n_real)
        .map(|i| crate::vector::norm2(&p.x[i]).sqrt())
        .fold(0.0, f64::max);
    let nb = (rmax / dr).ceil() as usize + 1;
    let mut sum = vec![0.0; nb];
    let mut cnt = vec![0usize; nb];
    for i in 0..p.n_real {
        let r = crate::vector::norm2(&p.x[i]).sqrt();
        let b = (r / dr) as usize;
        sum[b] += p.rho[i];
        cnt[b] += 1;
    }
    let prof: Vec<f64> = sum
        .iter()
        .zip(&cnt)
        .map(|(s, &c)| if c > 0 { s / c as f64 } else { f64::NAN })
        .collect();
    let (kpk, &rho_pk) = prof
        .iter()
        .enumerate()
        .filter(|(_, v)| v.is_finite())
        .max_by(|a, b| a.1.partial_cmp(b.1).unwrap())?;
    let half = 0.5 * (rho_pk + rho0);
    for k in kpk..nb - 1 {
        let (a, b) = (prof[k], prof[k + 1]);
        if a.is_finite() && b.is_finite() && a >= half && b < half {
            let f = (a - half) / (a - b);
            let r = (k as f64 + 0.5 + f) * dr;
            return Some((r, (kpk as f64 + 0.5) * dr, rho_pk));
        }
    }
    None
}

/// Cole's peak pressure of a TNT underwater explosion, Pa: `52.4 MPa (W^(1/3)/R)^1.13`.
pub fn cole_peak(charge_mass_kg: f64, r_m: f64) -> f64 {
    52.4e6 * (charge_mass_kg.cbrt() / r_m).powf(1.13)
}

/// Cole's decay constant of the TNT underwater shock, s: `theta = 0.084 ms W^(1/3)
/// (W^(1/3)/R)^(-0.23)`, the time in which the pressure of the exponential pulse falls to
/// `1/e` of its peak.
pub fn cole_decay(charge_mass_kg: f64, r_m: f64) -> f64 {
    let w3 = charge_mass_kg.cbrt();
    0.084e-3 * w3 * (w3 / r_m).powf(-0.23)
}

/// Peak incident overpressure, Pa, of a TNT charge of `charge_mass_kg` in free air at
/// distance `r_m` (m) and ambient pressure `p0` (Pa), Kinney & Graham (1985), "Explosive
/// Shocks in Air", eq. for the scaled distance `Z = R / W^(1/3)` (m/kg^(1/3)):
/// `ps/p0 = 808 (1 + (Z/4.5)^2) / sqrt((1 + (Z/0.048)^2)(1 + (Z/0.32)^2)(1 + (Z/1.35)^2))`.
pub fn kinney_graham(charge_mass_kg: f64, r_m: f64, p0: f64) -> f64 {
    let z = r_m / charge_mass_kg.cbrt();
    let sq = |a: f64| 1.0 + (z / a) * (z / a);
    p0 * 808.0 * sq(4.5) / (sq(0.048) * sq(0.32) * sq(1.35)).sqrt()
}

/// A gauge's measured peak, for comparisons: (name, distance from the origin in m, peak Pa).
pub type GaugePeak = (String, f64, f64);

/// A gauge's arrival time (s), positive impulse (Pa s) and decay time of the peak (s), by
/// name, where measured.
pub type GaugeTiming = (String, Option<f64>, Option<f64>, Option<f64>);

/// Compares the final state (and the gauge peaks) with the reference: the summary's
/// `verification` block.
pub fn compare<const D: usize>(
    r: &Reference,
    p: &Particles<D>,
    t: f64,
    gauges: &[GaugePeak],
    timings: &[GaugeTiming],
) -> Verification {
    match r {
        Reference::Cole {
            charge_mass,
            charge_radius,
        } => cole_check(*charge_mass, *charge_radius, gauges, timings),
        Reference::KinneyGraham { charge_mass, p0 } => {
            free_air_check(*charge_mass, *p0, gauges, timings)
        }
        Reference::Taylor { .. } => {
            let tw = r.taylor_wave().unwrap();
            let m = slab_metrics(p, &tw, t);
            Verification::Taylor(TaylorCheck {
                reference: "CJ detonation + Taylor wave".into(),
                gamma: tw.gamma,
                metrics: m,
            })
        }
        Reference::Riemann {
            gamma,
            x0,
            left,
            right,
            range,
        } => match riemann_problem(*gamma, left, right) {
            Ok(prob) => riemann_check(p, &prob, *x0, t, *range),
            Err(e) => error(e),
        },
        Reference::Sedov {
            gamma,
            energy,
            rho0,
        } => sedov_check(p, *gamma, *energy, *rho0, t),
    }
}

fn error(e: String) -> Verification {
    Verification::Error { error: e }
}

/// Gauge peak overpressures against Kinney & Graham's law.
fn free_air_check(
    charge_mass: f64,
    p0: f64,
    gauges: &[GaugePeak],
    timings: &[GaugeTiming],
) -> Verification {
    let peaks = gauges
        .iter()
        .map(|(name, dist, peak)| {
            let law = kinney_graham(charge_mass, *dist, p0);
            let timing = timings.iter().find(|t| &t.0 == name);
            // a gauge the shock has not reached by the end has no peak to compare
            let reached = timing.is_some_and(|t| t.1.is_some());
            let over = if reached { peak - p0 } else { f64::NAN };
            FreeAirPeak {
                gauge: name.clone(),
                r: *dist,
                z: dist / charge_mass.cbrt(),
                overpressure_sph: over,
                overpressure_law: law,
                ratio: over / law,
                arrival_sph: timing.and_then(|t| t.1),
                impulse_sph: timing.and_then(|t| t.2),
            }
        })
        .collect();
    Verification::FreeAir(FreeAirCheck {
        reference: "Kinney & Graham (1985) free-air peak overpressure".into(),
        charge_mass,
        peaks,
    })
}

/// Gauge peaks against Cole's law.
fn cole_check(
    charge_mass: f64,
    charge_radius: f64,
    gauges: &[GaugePeak],
    timings: &[GaugeTiming],
) -> Verification {
    let peaks = gauges
        .iter()
        .map(|(name, dist, peak)| {
            let cole = cole_peak(charge_mass, *dist);
            let theta = cole_decay(charge_mass, *dist);
            let decay = timings
                .iter()
                .find(|t| &t.0 == name)
                .and_then(|t| t.3)
                .unwrap_or(f64::NAN);
            ColePeak {
                gauge: name.clone(),
                r_over_a: dist / charge_radius,
                r: *dist,
                peak_sph: *peak,
                peak_cole: cole,
                ratio: peak / cole,
                decay_sph: decay,
                decay_cole: theta,
                decay_ratio: decay / theta,
            }
        })
        .collect();
    Verification::Cole(ColeCheck {
        reference: "Cole (1948) empirical peak pressure".into(),
        charge_mass,
        peaks,
    })
}

/// L1 errors against the exact Riemann solution (1D cases only).
fn riemann_check<const D: usize>(
    p: &Particles<D>,
    prob: &RiemannProblem,
    x0: f64,
    t: f64,
    range: [f64; 2],
) -> Verification {
    if D != 1 {
        return error("a Riemann reference needs a 1D case".into());
    }
    // D == 1 here; re-pack the 1D arrays without unsafe casts.
    let q = Particles::<1> {
        n_real: p.n_real,
        x: p.x.iter().map(|x| [x[0]]).collect(),
        v: p.v.iter().map(|v| [v[0]]).collect(),
        m: p.m.clone(),
        rho: p.rho.clone(),
        p: p.p.clone(),
        mat: p.mat.clone(),
        ..Default::default()
    };
    let two = prob.left_material != prob.right_material;
    let sides = match (two, prob.solve()) {
        (true, Ok(sol)) => {
            let xc = x0 + sol.u_star() * t;
            let left_mat = (0..q.n_real)
                .min_by(|&a, &b| q.x[a][0].total_cmp(&q.x[b][0]))
                .map(|i| q.mat[i]);
            let side = |left: bool| {
                material_l1(&q, &sol, x0, t, range, |m| (Some(m) == left_mat) == left)
                    .map(|(r, u, p)| [r, u, p])
                    .filter(|v| v.iter().all(|x| x.is_finite()))
            };
            Some((
                side(true),
                side(false),
                contact_states(&q, xc).filter(|v| v.iter().all(|x| x.is_finite())),
            ))
        }
        _ => None,
    };
    match riemann_l1(&q, prob, x0, t, range) {
        Ok((er, eu, ep)) => Verification::Riemann(RiemannCheck {
            reference: if two {
                "exact two-material Riemann solution".into()
            } else {
                "exact Riemann solution".into()
            },
            l1_rho: er,
            l1_u: eu,
            l1_p: ep,
            range,
            l1_left: sides.as_ref().and_then(|s| s.0),
            l1_right: sides.as_ref().and_then(|s| s.1),
            contact: sides.and_then(|s| s.2),
        }),
        Err(e) => error(e),
    }
}

/// L1 errors `(rho, u, p)` as [`riemann_l1`] over the particles of the materials that
/// `side` selects, each compared with the exact state of its own side of the contact: a
/// particle found beyond the exact contact takes its side's star state (a particle a
/// fraction of a spacing off the contact is not counted as a density error of 1000:1).
pub fn material_l1(
    p: &Particles<1>,
    sol: &crate::exact::riemann::RiemannSolution,
    x0: f64,
    t: f64,
    range: [f64; 2],
    side: impl Fn(u16) -> bool,
) -> Option<(f64, f64, f64)> {
    let left = side(p.mat[(0..p.n_real).min_by(|&a, &b| p.x[a][0].total_cmp(&p.x[b][0]))?]);
    let us = sol.u_star();
    let (mut er, mut eu, mut ep, mut vol) = (0.0, 0.0, 0.0, 0.0);
    for i in 0..p.n_real {
        let x = p.x[i][0];
        if x < range[0] || x > range[1] || !side(p.mat[i]) {
            continue;
        }
        let xi = (x - x0) / t;
        let xi = if left {
            xi.min(us)
        } else {
            xi.max(us + 1e-9 * us.abs().max(1.0))
        };
        let ex = sol.sample(xi);
        let v = p.m[i] / p.rho[i];
        er += (p.rho[i] - ex.rho).abs() * v;
        eu += (p.v[i][0] - ex.u).abs() * v;
        ep += (p.p[i] - ex.p).abs() * v;
        vol += v;
    }
    (vol > 0.0).then(|| (er / vol, eu / vol, ep / vol))
}

/// The states on both sides of a material contact near `xc`: the pressure and velocity of
/// the particle of each material nearest the contact (the left material is that of the
/// leftmost particle), `[p_left, p_right, u_left, u_right]`, to show that both are
/// continuous there.
pub fn contact_states(p: &Particles<1>, xc: f64) -> Option<[f64; 4]> {
    let left_mat = (0..p.n_real)
        .min_by(|&a, &b| p.x[a][0].total_cmp(&p.x[b][0]))
        .map(|i| p.mat[i])?;
    let nearest = |left: bool| {
        (0..p.n_real)
            .filter(|&i| (p.mat[i] == left_mat) == left)
            .min_by(|&a, &b| (p.x[a][0] - xc).abs().total_cmp(&(p.x[b][0] - xc).abs()))
    };
    let (l, r) = (nearest(true)?, nearest(false)?);
    Some([p.p[l], p.p[r], p.v[l][0], p.v[r][0]])
}

/// The blast front against the Sedov-Taylor solution of energy `energy` in density `rho0`.
fn sedov_check<const D: usize>(
    p: &Particles<D>,
    gamma: f64,
    energy: f64,
    rho0: f64,
    t: f64,
) -> Verification {
    let sed = match Sedov::new(gamma, D) {
        Ok(s) => s,
        Err(e) => return error(e),
    };
    let r_exact = sed.shock_radius(energy, rho0, t);
    let hmed = {
        let mut h: Vec<f64> = p.h[..p.n_real].to_vec();
        h.sort_by(|a, b| a.partial_cmp(b).unwrap());
        h[h.len() / 2]
    };
    let dr = 0.5 * hmed;
    match blast_front(p, rho0, dr) {
        Some((rs, rpk, rho_pk)) => Verification::Sedov(SedovCheck {
            reference: "Sedov-Taylor similarity solution".into(),
            xi0: sed.xi0(),
            r_shock_exact: r_exact,
            r_shock_sph: rs,
            r_shock_rel_error: (rs - r_exact) / r_exact,
            r_peak_sph: rpk,
            rho_peak_sph: rho_pk,
            rho_peak_exact: rho0 * (gamma + 1.0) / (gamma - 1.0),
        }),
        None => error("no blast front found".into()),
    }
}

#[cfg(test)]
mod tests {
    use super::kinney_graham;

    /// Kinney & Graham's law falls monotonically with distance, tends to the acoustic
    /// `1/R` decay far away (`ps(2R)/ps(R) -> 1/2`) and scales with the ambient pressure;
    /// at the same scaled distance a charge 8 times heavier gives the same overpressure at
    /// twice the distance (Hopkinson-Cranz scaling).
    #[test]
    fn kinney_graham_law_decays_and_scales() {
        let mut last = f64::INFINITY;
        for k in 1..200 {
            let p = kinney_graham(1.0, 0.05 * k as f64, 101325.0);
            assert!(p < last && p > 0.0);
            last = p;
        }
        let far = kinney_graham(1.0, 2000.0, 1e5) / kinney_graham(1.0, 1000.0, 1e5);
        assert!((far - 0.5).abs() < 1e-3, "{far}");
        let a = kinney_graham(1.0, 1.0, 101325.0);
        assert!((kinney_graham(8.0, 2.0, 101325.0) - a).abs() < 1e-9 * a);
        assert!((kinney_graham(1.0, 1.0, 2.0 * 101325.0) - 2.0 * a).abs() < 1e-9 * a);
    }
}
