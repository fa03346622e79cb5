//! Programmed burn of high explosives (REFERENCE.md section 2).
//!
//! Each explosive particle gets a burn time `t_b = |x - x_init| / D` once, at set-up: the
//! detonation front leaves the initiation point (a point in 2D/3D, a plane `x = x_init` in
//! 1D) at t = 0 with the detonation velocity `D`. Until `t >= t_b` the particle is
//! unreacted explosive: inert (p = 0, c = 0) and held at rest with its density and energy
//! unchanged; from then on it is detonation products following its material's EOS (JWL for
//! TNT) from `(rho0, E0)`, i.e. its pressure jumps to 8.38 GPa and the sequence of burns
//! builds the front up to the CJ state. `instantaneous` burns everything at t = 0.

use crate::engine::particles::Particles;
use serde::{Deserialize, Serialize};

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
