//! Programmed burn of high explosives (docs/detonation.md).
//!
//! Each explosive particle gets a burn time `t_b = |x - x_init| / D` once, at set-up: the
//! detonation front leaves the initiation point (a point in 2D/3D, a plane `x = x_init` in
//! 1D) at t = 0 with the detonation velocity `D`. Until `t >= t_b` the particle is
//! unreacted explosive; from then on it is detonation products following its material's
//! EOS (JWL for TNT) from `(rho0, E0)`, so that the sequence of burns builds the front up
//! to the CJ state. `instantaneous` burns everything at t = 0.
//!
//! How unreacted explosive behaves is the scheme option [`UnburntModel`] (`unburnt` in
//! the case's `[scheme]` table); its state is [`burn_state`], which the engine's EOS update
//! calls for every particle. The default is [`UnburntModel::Ramp`], the programmed burn
//! with a burn fraction, under which the explosive moves freely; [`UnburntModel::Hold`]
//! is the paper's model (inert, p = 0, c = 0, and held at rest with its density and energy
//! unchanged, [`hold_unburnt`], so that its pressure jumps to 8.38 GPa when the front
//! arrives), [`UnburntModel::Compressible`] lets the front precompress it.

use crate::engine::particles::Particles;
use crate::physics::eos::EquationOfState;
use crate::physics::material::Material;
use crate::physics::scheme::Rates;
use serde::{Deserialize, Serialize};

/// How unreacted explosive behaves before the front reaches it (see [`crate::physics::detonation`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum UnburntModel {
    /// Inert (p = 0) and held at rest, state unchanged (docs/detonation.md).
    Hold,
    /// Free to move; no pressure under expansion, and under compression the pressure of
    /// its EOS above the reference state, `max(0, p(rho, e) - p(rho0, E0))`, so that the
    /// front can precompress it (a crude ZND spike) instead of piling particles up.
    Compressible,
    /// Programmed burn with a burn fraction (Wilkins' lighting time plus beta burn): the EOS
    /// pressure is scaled by `F = max(F_t, F_beta)`, `F_t = clamp((t - t_b) D/(2h) + 1/2)`
    /// spreading the burn over the kernel width centred on the front, and the compression
    /// fraction [`crate::physics::detonation::beta_fraction`]; the explosive moves freely.
    Ramp,
}

/// Pressure and sound speed `(p, c)` that the burn model `model` gives particle `i` of
/// material `mat` at time `t` (`c2_floor` as in [`crate::physics::eos::Eos::state`]), or
/// `None` where the particle follows its EOS (burnt, or not an explosive):
/// - [`UnburntModel::Ramp`], every explosive particle: the EOS pressure times the burn
///   fraction `F = max(F_t, F_beta)` ([`burn_fraction`], [`beta_fraction`]; `F = 1`
///   without explosive data or reference density), `c = 0` while `F = 0`;
/// - the other models, unburnt particles: inert (p = 0, c = 0), or with
///   [`UnburntModel::Compressible`] and compressed above `rho0` the EOS pressure above the
///   reference state, `max(0, p(rho, e) - p(rho0, E0))`.
///
/// With `solid_c` an unburnt particle keeps the sound speed of its EOS instead of 0 (the
/// Riemann scheme needs its acoustic impedance `rho c`: an explosive is a stiff solid
/// before it burns, not a vacuum that its neighbours would fall into).
#[inline]
pub fn burn_state<const D: usize>(
    model: UnburntModel,
    mat: &Material,
    p: &Particles<D>,
    i: usize,
    t: f64,
    c2_floor: f64,
    solid_c: bool,
) -> Option<(f64, f64)> {
    if model == UnburntModel::Ramp && p.t_burn[i].is_finite() {
        let f = match (mat.explosive, mat.rho0) {
            (Some(ex), Some(r0)) => burn_fraction(t, p.t_burn[i], ex.velocity, p.h[i])
                .max(beta_fraction(p.rho[i], r0, ex.velocity, ex.p_cj)),
            _ => 1.0,
        };
        let (pe, c, _) = mat.eos.state(p.rho[i], p.e[i], c2_floor);
        return Some((f * pe, if f > 0.0 || solid_c { c } else { 0.0 }));
    }
    if unburnt(p, i, t) {
        return Some(match (model, mat.rho0, mat.explosive) {
            (UnburntModel::Compressible, Some(r0), Some(ex)) if p.rho[i] > r0 => {
                let pref = mat.eos.pressure(r0, ex.e0);
                let (pe, c, _) = mat.eos.state(p.rho[i], p.e[i], c2_floor);
                ((pe - pref).max(0.0), c)
            }
            _ if solid_c => (0.0, mat.eos.state(p.rho[i], p.e[i], c2_floor).1),
            _ => (0.0, 0.0),
        });
    }
    None
}

/// [`UnburntModel::Hold`]: unreacted explosive is held at rest with its state unchanged,
/// i.e. the rates of the real particles not yet burnt at time `t` are zero (no-op for the
/// other models).
pub fn hold_unburnt<const D: usize>(
    model: UnburntModel,
    p: &Particles<D>,
    t: f64,
    rates: &mut [Rates<D>],
    active: impl Fn(usize) -> bool,
) {
    if model == UnburntModel::Hold {
        for (i, r) in rates.iter_mut().enumerate().take(p.n_real) {
            if active(i) && unburnt(p, i, t) {
                *r = Rates::default();
            }
        }
    }
}

/// How an explosive region is initiated.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "mode", rename_all = "snake_case", deny_unknown_fields)]
pub enum Detonation {
    /// Front from `point` (m) at `velocity` (m/s; default: the material's D).
    Programmed {
        point: Vec<f64>,
        #[serde(default)]
        velocity: Option<f64>,
    },
    /// All of the region burns at t = 0.
    Instantaneous,
}

/// Burn time of a particle at `x`, s: distance to the initiation point over `d` (m/s).
pub fn burn_time(x: &[f64], point: &[f64], d: f64) -> f64 {
    let r = x
        .iter()
        .zip(point)
        .map(|(a, b)| (a - b) * (a - b))
        .sum::<f64>()
        .sqrt();
    r / d
}

/// True while particle `i` is unreacted explosive at time `t` (never for a particle that
/// is not explosive: its burn time is infinite).
#[inline(always)]
pub fn unburnt<const D: usize>(p: &Particles<D>, i: usize, t: f64) -> bool {
    t < p.t_burn[i] && p.t_burn[i].is_finite()
}

/// Burn fraction of the ramped programmed burn: `clamp((t - t_b) D / (2h) + 1/2, 0, 1)`.
#[inline]
pub fn burn_fraction(t: f64, t_b: f64, d: f64, h: f64) -> f64 {
    ((t - t_b) * d / (2.0 * h) + 0.5).clamp(0.0, 1.0)
}

/// Compression ("beta") burn fraction (Wilkins): `(1 - rho0/rho) / (1 - V_CJ/V0)` with
/// `1 - V_CJ/V0 = p_CJ / (rho0 D^2)` from the Rayleigh line, clamped to [0, 1]: material
/// compressed towards the CJ density burns as it is compressed.
#[inline]
pub fn beta_fraction(rho: f64, rho0: f64, d: f64, p_cj: f64) -> f64 {
    ((1.0 - rho0 / rho) / (p_cj / (rho0 * d * d))).clamp(0.0, 1.0)
}

/// Mass fraction of the explosive (particles with a finite burn time) burnt at time `t`;
/// `None` when the case has no explosive.
pub fn burnt_fraction<const D: usize>(p: &Particles<D>, t: f64) -> Option<f64> {
    let (mut tot, mut burnt) = (0.0, 0.0);
    for i in 0..p.n_real {
        if p.t_burn[i].is_finite() {
            tot += p.m[i];
            if t >= p.t_burn[i] {
                burnt += p.m[i];
            }
        }
    }
    (tot > 0.0).then(|| burnt / tot)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn front_reaches_a_point_at_distance_over_velocity() {
        assert!((burn_time(&[3.0, 4.0], &[0.0, 0.0], 5.0) - 1.0).abs() < 1e-15);
        assert_eq!(burn_time(&[0.2], &[0.2], 6930.0), 0.0);
    }
}
