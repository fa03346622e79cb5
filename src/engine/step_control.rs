//! Step control: the stable time step of the leapfrog, eq. (19) as corrected in
//! docs/pitfalls.md, and the other criteria that bound it, with the parameters of
//! the case's `[time]` stepping ([`StepParams`]).

use crate::engine::particles::Particles;
use crate::physics::detonation;
use crate::physics::eos::EquationOfState;
use crate::physics::material::Material;
use crate::physics::scheme::{Rates, SchemeKind, SchemeParams};
use crate::vector::norm2;
use serde::{Deserialize, Serialize};

/// Time-stepping parameters.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct StepParams {
    /// Courant number xi of eq. (19).
    pub courant: f64,
    /// Largest step, s (0 = none).
    pub dt_max: f64,
    /// Floor on the squared sound speed, m^2/s^2 (docs/eos.md).
    pub c2_floor: f64,
    /// The run stops when the stable step falls below this fraction of the first step.
    pub dt_collapse: f64,
    /// Largest relative density change of a particle in one step (0 = the Courant
    /// number). The explicit pressure work `p/rho^2 Drho` is exact only if p changes
    /// little within the step: water slamming into a wall at 2 km/s doubled its density
    /// within a few steps of 30 % and the chamber gained 10 % of its energy.
    pub density_change: f64,
    /// Individual time steps: levels of power-of-two bins below the longest step
    /// ([`crate::engine::timebins`]; 0 = one global step for every particle).
    pub levels: u32,
}

impl Default for StepParams {
    fn default() -> Self {
        StepParams {
            courant: 0.3,
            dt_max: 0.0,
            c2_floor: 1e-12,
            dt_collapse: 1e-7,
            density_change: 0.0,
            levels: 0,
        }
    }
}

/// The stable step of the real particles with the particle and the criterion that set it:
/// eq. (19) corrected (docs/pitfalls.md),
/// `dt = min_i xi h_i / (h_i |div v_i| + c_i + 1.2 (alpha c_i + beta max(h_i |div v_i|, mu_i)))`
/// with `mu_i` the largest pair `mu_ij` of the viscosity, eq. (15); `dt <= xi sqrt(h_i/|a_i|)`,
/// `dt <= xi h_i / max_j |v_ij|` (no neighbour moves more than a fraction of `h` in one
/// step, so that `h` can follow an expansion) and `dt <= f rho_i / |Drho_i/Dt|` (`f` the
/// [`StepParams::density_change`], else `xi`); an explosive particle not yet burnt also
/// limits the step so that the front crosses at most `xi h` per step. `wall` is the step
/// limit of the wall repulsion and the particle that set it
/// ([`crate::engine::boundary::WallRepulsion::step_limit`]); `dt_max` caps the result.
pub fn stable_dt_limiter<const D: usize>(
    p: &Particles<D>,
    rates: &[Rates<D>],
    materials: &[Material],
    scheme: &SchemeParams,
    stepping: &StepParams,
    t: f64,
    wall: (f64, usize),
) -> (f64, usize, &'static str) {
    let mut best = (f64::INFINITY, 0usize, "none");
    for i in 0..p.n_real {
        let (dt, why) = particle_dt(p, rates, materials, scheme, stepping, t, i);
        if dt < best.0 {
            best = (dt, i, why);
        }
    }
    if wall.0 < best.0 {
        best = (wall.0, wall.1, "wall repulsion");
    }
    if stepping.dt_max > 0.0 && stepping.dt_max < best.0 {
        best = (stepping.dt_max, 0, "dt_max");
    }
    best
}

/// The largest relative density change per step of a particle of a liquid or solid (a
/// material whose EOS is not a gas), whatever the Courant number. The explicit pressure
/// work `p/rho^2 Drho` is exact only while `p` changes little within a step, and a stiff
/// EOS turns a small density change into a large one in `p` (water: 1 % is about 20
/// MPa). Measured on the 50 x 50 chamber with a contact shield of 0.8 to 0.6 ms (Riemann
/// scheme, Courant 0.3): energy drift +2.6 % with the Courant number's 30 % for every
/// material, +0.05 % with 2 % for the water (docs/equations.md section 7). Applied with the
/// Riemann scheme only, where it was measured: on the paper's scheme it changed the
/// trajectory of the marginal `undex-sphere` case, whose water at the bubble wall then ran
/// away at 4.49 ms.
pub const LIQUID_DENSITY_CHANGE: f64 = 0.02;

/// The stable step of real particle `i` by the criteria of [`stable_dt_limiter`] other
/// than the wall's and `dt_max`, with the criterion that set it (infinite, "none", for a
/// particle that nothing limits).
pub fn particle_dt<const D: usize>(
    p: &Particles<D>,
    rates: &[Rates<D>],
    materials: &[Material],
    scheme: &SchemeParams,
    stepping: &StepParams,
    t: f64,
    i: usize,
) -> (f64, &'static str) {
    let xi = stepping.courant;
    let (a, b) = scheme.signal_coefficients();
    let mut best = (f64::INFINITY, "none");
    let mut take = |dt: f64, why: &'static str| {
        if dt < best.0 {
            best = (dt, why);
        }
    };
    let r = &rates[i];
    let h = p.h[i];
    let c = p.c[i];
    let hdiv = h * r.divv.abs();
    // the viscous term uses the larger of h|div v| and the largest pair mu_ij
    let denom = hdiv + c + 1.2 * (a * c + b * hdiv.max(r.mu_max));
    if denom > 0.0 {
        take(xi * h / denom, "CFL (19)");
    }
    if r.v_rel_max > 0.0 {
        take(xi * h / r.v_rel_max, "relative speed of a neighbour");
    }
    // the density may change by at most a fraction xi per step (the paper's
    // continuity form can differ from rho div v near large density contrasts)
    if r.drho != 0.0 {
        let mut f = if stepping.density_change > 0.0 {
            stepping.density_change
        } else {
            xi
        };
        if scheme.kind == SchemeKind::Riemann && !materials[p.mat[i] as usize].eos.is_gas() {
            f = f.min(LIQUID_DENSITY_CHANGE);
        }
        take(f * p.rho[i] / r.drho.abs(), "density change");
    }
    let acc = norm2(&r.dv).sqrt();
    if acc > 0.0 {
        take(xi * (h / acc).sqrt(), "acceleration");
    }
    if detonation::unburnt(p, i, t) {
        let mat = &materials[p.mat[i] as usize];
        if let Some(ex) = mat.explosive {
            take(xi * h / ex.velocity, "detonation front");
        }
    }
    best
}
