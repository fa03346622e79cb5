//! Smoothing-length evolution, paper section 4.4.
//!
//! Each step: prediction by eq. (21), `dh_i/dt = -(h_i/(rho_i d)) Drho_i/Dt`, then the
//! correction step: the number `N_i` of particles within `2 h_i` (self included) is counted
//! and, while it differs from the target `N0` by more than the tolerance (paper: 5 %),
//! `h_i` is rescaled by the relaxation factor `theta = (N0/N_i)^(1/d)` (bounded number of
//! iterations). The change of `h` in one step is bounded to `[shrink, grow]` times its
//! value at the start of the step and to `[h_min, h_max]`; every time a bound bites it is
//! counted (docs/pitfalls.md).

use crate::engine::neighbors::{Candidates, Grid};
use crate::engine::particles::Particles;
use crate::vector::Vector;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// Fixed or adaptive smoothing length.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SmoothingMode {
    /// `h` never changes.
    Fixed,
    /// Eq. (21) plus the neighbour-count correction (default).
    Adaptive,
    /// Eq. (20) applied every step with the current density:
    /// `h_i = c_d (N0 m_i / rho_i)^(1/d)` (the relation eq. (21) integrates to in the
    /// continuum), with the same per-step bounds. With summation density the two are
    /// iterated to consistency (Springel & Hernquist 2002 style).
    Density,
}

/// Parameters of the smoothing-length update.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SmoothingParams {
    pub mode: SmoothingMode,
    /// Target neighbour count `N0` (self included); not given: 5, 21, 81
    /// ([`crate::physics::kernel::default_neighbours`]).
    pub neighbours: Option<usize>,
    /// Relative tolerance on the neighbour count (paper: 0.05).
    pub tolerance: f64,
    /// Most correction iterations per particle and step.
    pub max_iterations: usize,
    /// Smallest factor `h_new / h_old` in one step.
    pub shrink: f64,
    /// Largest factor `h_new / h_old` in one step.
    pub grow: f64,
    /// Floor on `h`, m (0 = none).
    pub h_min: f64,
    /// Ceiling on `h`, m (0 = none).
    pub h_max: f64,
}

impl Default for SmoothingParams {
    fn default() -> Self {
        SmoothingParams {
            mode: SmoothingMode::Adaptive,
            neighbours: None,
            tolerance: 0.05,
            max_iterations: 4,
            shrink: 0.8,
            grow: 1.2,
            h_min: 0.0,
            h_max: 0.0,
        }
    }
}

impl SmoothingParams {
    /// Target count for dimension `d`.
    pub fn target(&self, d: usize) -> usize {
        self.neighbours
            .unwrap_or_else(|| crate::physics::kernel::default_neighbours(d))
    }

    /// Clamps a proposed `h` to the per-step and absolute bounds; returns (h, bound hit).
    #[inline]
    fn clamp(&self, h: f64, h_old: f64) -> (f64, bool) {
        let mut lo = self.shrink * h_old;
        let mut hi = self.grow * h_old;
        if self.h_min > 0.0 {
            lo = lo.max(self.h_min);
        }
        if self.h_max > 0.0 {
            hi = hi.min(self.h_max).max(lo);
        }
        if h < lo {
            (lo, true)
        } else if h > hi {
            (hi, true)
        } else {
            (h, false)
        }
    }
}

/// Eq. (21) prediction: `h += dt * (-(h/d) (1/rho) Drho/Dt)` for the real particles, given
/// `dln_rho(i) = (1/rho) Drho/Dt` of the density the kernel sees.
pub fn predict<const D: usize>(p: &mut Particles<D>, dln_rho: impl Fn(usize) -> f64, dt: f64) {
    for i in 0..p.n_real {
        let dh = -p.h[i] / D as f64 * dln_rho(i);
        p.h[i] += dt * dh;
    }
}

/// Eq. (20) with the current density for every real particle, bounded as in [`correct`].
/// Returns the number of particles for which a bound was applied.
pub fn from_density<const D: usize>(
    p: &mut Particles<D>,
    h_old: &[f64],
    prm: &SmoothingParams,
) -> usize {
    let n0 = prm.target(D);
    let mut hits = 0;
    for i in 0..p.n_real {
        let target = crate::physics::kernel::initial_h(D, n0, p.m[i], p.rho[i]);
        let (h, hit) = prm.clamp(target, h_old[i]);
        p.h[i] = h;
        hits += hit as usize;
    }
    hits
}

/// The largest `h` that [`correct`] can give a particle whose `h` was `h_old` at the start
/// of the step, m: the radius of the candidates it needs is twice this.
pub fn h_upper(prm: &SmoothingParams, h_old: f64) -> f64 {
    prm.clamp(f64::INFINITY, h_old).0
}

/// Gathers the candidates that [`correct`] counts within and that the pair lists of the
/// step are filtered from: every particle within `2 max(h_i, h_upper(h_old_i))` of each
/// real particle `i` (`h` the current, predicted smoothing lengths), which covers every
/// `h_i` the step can use.
///
/// With `active` (individual time steps) only the particles marked in it gather; the
/// others keep their `h` and get no candidates. With a fixed `h` (`SmoothingMode::Fixed`)
/// the radius is `2 h_i`.
pub fn gather_candidates<const D: usize>(
    cands: &mut Candidates,
    grid: &Grid<D>,
    x: &[Vector<D>],
    h: &[f64],
    h_old: &[f64],
    prm: &SmoothingParams,
    active: Option<&[bool]>,
) {
    let fixed = prm.mode == SmoothingMode::Fixed;
    cands.gather(grid, x, h_old.len(), |i| {
        if active.is_some_and(|a| !a[i]) {
            0.0
        } else if fixed {
            2.0 * h[i] * (1.0 + 1e-12)
        } else {
            2.0 * h[i].max(h_upper(prm, h_old[i])) * (1.0 + 1e-12)
        }
    });
}

/// Correction step of section 4.4 for all real particles. `h_old` is `h` at the start of
/// the step; `cands` are the candidates of [`gather_candidates`] at the current positions.
/// Returns the number of particles for which a bound was applied.
pub fn correct<const D: usize>(
    p: &mut Particles<D>,
    cands: &Candidates,
    h_old: &[f64],
    prm: &SmoothingParams,
) -> usize {
    let n0 = prm.target(D) as f64;
    let tol = (prm.tolerance * n0).max(0.5);
    let hs: Vec<(f64, bool)> = (0..p.n_real)
        .into_par_iter()
        .with_min_len(256)
        .map(|i| {
            if !cands.active(i) {
                // not evaluated in this step (individual time steps): h as predicted
                return (p.h[i], false);
            }
            let (mut h, mut hit) = prm.clamp(p.h[i], h_old[i]);
            for _ in 0..prm.max_iterations {
                let r2max = 4.0 * h * h;
                let n = cands.of(i).iter().filter(|c| c.1 < r2max).count() as f64;
                if (n - n0).abs() <= tol {
                    break;
                }
                let theta = if n > 0.0 {
                    crate::physics::kernel::root_d(n0 / n, D)
                } else {
                    prm.grow
                };
                let (hn, b) = prm.clamp(h * theta, h_old[i]);
                hit = b;
                if hn == h {
                    break;
                }
                h = hn;
            }
            (h, hit)
        })
        .collect();
    let mut hits = 0;
    for (i, (h, hit)) in hs.into_iter().enumerate() {
        p.h[i] = h;
        hits += hit as usize;
    }
    hits
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::engine::particles::Seed;

    /// On a jittered 2D lattice, from smoothing lengths 0.9 and 1.15 times the lattice
    /// value, the correction step brings every interior particle's neighbour count
    /// (counted by brute force over all particles within `2 h`, itself included, as the
    /// candidates of section 4.4 are) within the tolerance of the
    /// target, 21 in 2D, unless a per-step bound stopped it (and then `h` sits on that
    /// bound).
    #[test]
    fn correction_reaches_the_target_neighbour_count() {
        let (n, dx) = (30usize, 0.01);
        let mut u = 0x9e37_79b9_7f4a_7c15u64;
        let mut jitter = move || {
            u ^= u << 13;
            u ^= u >> 7;
            u ^= u << 17;
            (u >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        let prm = SmoothingParams {
            max_iterations: 20,
            ..Default::default()
        };
        let h0 = crate::physics::kernel::initial_h(2, prm.target(2), dx * dx, 1.0);
        for start in [0.9, 1.15] {
            let mut seeds = Vec::new();
            for i in 0..n {
                for j in 0..n {
                    seeds.push(Seed::<2> {
                        x: [
                            (i as f64 + 0.3 * jitter()) * dx,
                            (j as f64 + 0.3 * jitter()) * dx,
                        ],
                        v: [0.0; 2],
                        m: dx * dx,
                        rho: 1.0,
                        e: 1.0,
                        h: start * h0,
                        mat: 0,
                        t_burn: f64::INFINITY,
                    });
                }
            }
            let mut p = Particles::from_seeds(&seeds, &[]);
            // cells no smaller than the largest candidate radius, 2 h_upper
            let grid = Grid::build(&p.x, 2.0 * prm.grow * start * h0 * (1.0 + 1e-9));
            let h_old = p.h.clone();
            let mut cands = Candidates::default();
            gather_candidates(&mut cands, &grid, &p.x, &p.h, &h_old, &prm, None);
            correct(&mut p, &cands, &h_old, &prm);
            let n0 = prm.target(2) as f64;
            let tol = (prm.tolerance * n0).max(0.5);
            let mut checked = 0;
            for i in 0..p.n_real {
                let x = p.x[i];
                let inner = |c: f64| c > 4.0 * dx && c < (n as f64 - 5.0) * dx;
                if !(inner(x[0]) && inner(x[1])) {
                    continue;
                }
                let count = (0..p.n_real)
                    .filter(|&j| {
                        crate::vector::norm2(&crate::vector::sub(&x, &p.x[j]))
                            < 4.0 * p.h[i] * p.h[i]
                    })
                    .count() as f64;
                let on_bound = (p.h[i] - prm.shrink * h_old[i]).abs() < 1e-15
                    || (p.h[i] - prm.grow * h_old[i]).abs() < 1e-15;
                assert!(
                    (count - n0).abs() <= tol || on_bound,
                    "start {start}: particle {i} has {count} neighbours (target {n0})"
                );
                checked += 1;
            }
            assert!(checked > 300, "{checked}");
        }
    }
}
