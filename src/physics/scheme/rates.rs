//! The pair loop of the standard scheme: eq. (17) with Monaghan's artificial viscosity,
//! eqs. (14)-(16), gathered per particle (each particle sums over its own neighbours, so
//! the result is the same whatever the number of threads). The continuity rate (17a), the
//! pressure terms of the momentum and energy equations (17b, 17c) and the quasi-1D
//! geometric source terms are all computed here, pair by pair.

use super::{GeoFactors, SchemeParams};
use crate::engine::neighbors::NeighbourList;
use crate::engine::particles::Particles;
use crate::vector::{dot, Vector};
use rayon::prelude::*;

/// Time derivatives and diagnostics of one real particle.
#[derive(Debug, Clone, Copy)]
pub struct Rates<const D: usize> {
    /// `Drho/Dt`, kg/m^3/s.
    pub drho: f64,
    /// `Dv/Dt`, m/s^2.
    pub dv: Vector<D>,
    /// `De/Dt`, W/kg.
    pub de: f64,
    /// SPH estimate of `div v`, 1/s: `-sum_j (m_j/rho_j) v_ij . grad_i W_ij`.
    pub divv: f64,
    /// Largest `h_ij |v_ij . x_ij| / (r^2 + varphi^2)` (the viscous `mu`), m/s, for the step.
    pub mu_max: f64,
    /// Largest relative speed `|v_ij|` to a neighbour, m/s (limits the step so that no
    /// neighbour moves more than a fraction of `h` per step, approaching or receding).
    pub v_rel_max: f64,
    /// `D ln(rho*)/Dt` of the planar density that the kernel sees (= `Drho/Dt / rho` in
    /// planar geometry), 1/s; drives eq. (21).
    pub dln_rho_planar: f64,
    /// Number of interacting neighbours (self excluded).
    pub pairs: u32,
    /// The part of `dv` that the mirror particles (ghosts) exert, m/s^2, by the face it
    /// comes through: `mirror_dv[side][k]` is the component along axis `k` of the pushes of
    /// the ghosts mirrored across the lower (`side` 0) or upper (1) face normal to `k` (a
    /// corner ghost gives each of its faces its own component). The reaction on the face is
    /// the wall load of [`crate::measure::wall_loads`].
    pub mirror_dv: [Vector<D>; 2],
}

impl<const D: usize> Default for Rates<D> {
    fn default() -> Self {
        Rates {
            drho: 0.0,
            dv: [0.0; D],
            de: 0.0,
            divv: 0.0,
            mu_max: 0.0,
            v_rel_max: 0.0,
            dln_rho_planar: 0.0,
            pairs: 0,
            mirror_dv: [[0.0; D]; 2],
        }
    }
}

/// Monaghan artificial viscosity `Pi_ij`, eqs. (14)-(16). `vr = v_ij . x_ij`, `r2 = |x_ij|^2`.
/// Returns `(Pi_ij, |phi_ij|)`.
#[inline(always)]
pub fn artificial_viscosity(
    vr: f64,
    r2: f64,
    h_ij: f64,
    c_ij: f64,
    rho_ij: f64,
    prm: &SchemeParams,
) -> (f64, f64) {
    // zero for receding pairs (vr >= 0), written without a branch: the sign of vr is
    // close to random among the pairs of a particle, and a mispredicted branch per pair
    // cost more than the division
    let vphi = prm.eta * h_ij;
    let phi = h_ij * vr.min(0.0) / (r2 + vphi * vphi);
    (
        (-prm.alpha * c_ij * phi + prm.beta * phi * phi) / rho_ij,
        -phi,
    )
}

/// Per-particle quantity reused by every pair: `p_i / rho_i^2` of eq. (17b), with the
/// planar density `g rho` in quasi-1D geometry.
#[inline(always)]
fn pressure_term<const D: usize>(p: &Particles<D>, geo: Option<&GeoFactors>, i: usize) -> f64 {
    let r = p.rho[i] * geo.map_or(1.0, |g| g.g[i]);
    p.p[i] / (r * r)
}

/// Fields of one particle's record in the packed array that the pair loop reads (one
/// contiguous record per particle instead of eight arrays: a neighbour costs one or two
/// cache lines): `x (D), v (D)`, then these offsets after `2 D`.
const H: usize = 0;
const IH: usize = 1;
const RHO: usize = 2;
const M: usize = 3;
const C: usize = 4;
const PT: usize = 5;
const VOL: usize = 6;
/// Length of a record, f64s.
const fn stride(d: usize) -> usize {
    2 * d + 7
}

/// One side's `(1/r) dW/dr` of eq. (12) for the pair loops, from `r`, `1/r`, `h` and `1/h`,
/// without branches on `r/h` (the pieces are all evaluated and one is selected, which is
/// cheaper than a mispredicted branch). With `CORE`, inside `r < 2h/3` the radial
/// derivative is held at its extreme value (the Thomas-Couchman core of
/// [`grad_pair_core`]).
#[inline(always)]
fn radial<const D: usize, const CORE: bool>(r: f64, inv_r: f64, h: f64, ih: f64) -> f64 {
    let s = r * ih;
    let t = (2.0 - s).max(0.0);
    let outer = -0.5 * t * t * (inv_r * h);
    let inner = if CORE && s < 2.0 / 3.0 {
        -(2.0 / 3.0) * (inv_r * h)
    } else {
        -2.0 + 1.5 * s
    };
    let g = if s < 1.0 { inner } else { outer };
    let ih2 = ih * ih;
    let ihd = match D {
        1 => ih,
        2 => ih2,
        _ => ih2 * ih,
    };
    crate::physics::kernel::sigma(D) * ihd * ih2 * g
}

/// The pair kernel's `(1/r) dW_ij/dr` from `r`, `1/r` and both smoothing lengths with
/// their inverses; equal to [`super::pair_grad`].
#[inline(always)]
pub(super) fn grad_pair<const D: usize>(
    r: f64,
    inv_r: f64,
    (hi, ihi): (f64, f64),
    (hj, ihj): (f64, f64),
) -> f64 {
    0.5 * (radial::<D, false>(r, inv_r, hi, ihi) + radial::<D, false>(r, inv_r, hj, ihj))
}

/// [`grad_pair`] with the Thomas & Couchman (1992, MNRAS 257) core: inside `r < 2h/3`
/// the kernel's radial derivative is held at its extreme value, `dW/dr = dW/dr(2h/3)`,
/// instead of falling to zero at `r = 0`, so that two particles of a pair pressed closer
/// than `2h/3` still push each other apart (the pressure force of a pair never vanishes);
/// 0 at `r = 0`.
#[inline(always)]
pub(super) fn grad_pair_core<const D: usize>(
    r: f64,
    inv_r: f64,
    (hi, ihi): (f64, f64),
    (hj, ihj): (f64, f64),
) -> f64 {
    if !(r > 0.0) {
        return 0.0;
    }
    0.5 * (radial::<D, true>(r, inv_r, hi, ihi) + radial::<D, true>(r, inv_r, hj, ihj))
}

/// Packs every particle's record into `out` (see [`stride`]): `rho` is the planar density
/// (times `g` in quasi-1D geometry), `pt` the [`pressure_term`].
fn pack<const D: usize>(p: &Particles<D>, geo: Option<&GeoFactors>, out: &mut Vec<f64>) {
    let s = stride(D);
    out.clear();
    out.resize(p.len() * s, 0.0);
    out.par_chunks_mut(s)
        .with_min_len(1024)
        .enumerate()
        .for_each(|(i, r)| {
            r[..D].copy_from_slice(&p.x[i]);
            r[D..2 * D].copy_from_slice(&p.v[i]);
            let f = &mut r[2 * D..];
            f[H] = p.h[i];
            f[IH] = 1.0 / p.h[i];
            f[RHO] = p.rho[i] * geo.map_or(1.0, |g| g.g[i]);
            f[M] = p.m[i];
            f[C] = p.c[i];
            f[PT] = pressure_term(p, geo, i);
            f[VOL] = p.m[i] / f[RHO];
        });
}

/// Computes the rates of eq. (17) for every real particle over its neighbour list (those
/// with a list, [`NeighbourList::listed`]).
pub fn compute_rates<const D: usize>(
    p: &Particles<D>,
    nl: &NeighbourList,
    prm: &SchemeParams,
    geo: Option<&GeoFactors>,
    scratch: &mut Vec<f64>,
    out: &mut Vec<Rates<D>>,
) {
    pack(p, geo, scratch);
    let pd: &[f64] = scratch;
    out.resize(p.n_real, Rates::default());
    out.par_iter_mut()
        .with_min_len(128)
        .enumerate()
        .for_each(|(i, r)| {
            // a particle without a list is not evaluated in this step (individual time
            // steps): its rates are those of its last evaluation
            if nl.listed(i) {
                *r = rates_of(i, p, nl, prm, geo, pd);
            }
        });
}

/// Adds the push `push(k)` (m/s^2 along axis `k`) of ghost `j` on a real particle to
/// `mirror` ([`Rates::mirror_dv`]): each component along an axis across which the ghost
/// is mirrored (its coordinate differs from its source's), to the face on the ghost's side.
#[inline]
pub fn add_mirror_push<const D: usize>(
    p: &Particles<D>,
    j: usize,
    push: impl Fn(usize) -> f64,
    mirror: &mut [Vector<D>; 2],
) {
    let s = p.src[j] as usize;
    for k in 0..D {
        let (xj, xs) = (p.x[j][k], p.x[s][k]);
        if xj != xs {
            mirror[(xj > xs) as usize][k] += push(k);
        }
    }
}

#[inline(always)]
fn rates_of<const D: usize>(
    i: usize,
    p: &Particles<D>,
    nl: &NeighbourList,
    prm: &SchemeParams,
    geo: Option<&GeoFactors>,
    pd: &[f64],
) -> Rates<D> {
    let s = stride(D);
    let ri = &pd[i * s..][..s];
    let xi: [f64; D] = std::array::from_fn(|k| ri[k]);
    let vi: [f64; D] = std::array::from_fn(|k| ri[D + k]);
    let fi = &ri[2 * D..];
    let hi = fi[H];
    let ihi = fi[IH];
    let rhoi = fi[RHO]; // planar density (= rho unless quasi-1D geometry)
    let ci = fi[C];
    let pti = fi[PT];
    let mut acc = Rates::<D>::default();
    let mut sum_vol = 0.0; // sum_j (m_j/rho_j) v_ij . grad W
    let mut sum_mass = 0.0; // sum_j m_j v_ij . grad W
    let mut de = 0.0;
    let mut vrel2: f64 = 0.0;
    for &j in nl.of(i) {
        let j = j as usize;
        let rj = &pd[j * s..][..s];
        let mut dx = [0.0; D];
        let mut r2 = 0.0;
        for k in 0..D {
            dx[k] = xi[k] - rj[k];
            r2 += dx[k] * dx[k];
        }
        let fj = &rj[2 * D..];
        let hj = fj[H];
        let h_ij = 0.5 * (hi + hj);
        let r = r2.sqrt();
        // symmetrised kernel gradient: grad_i W_ij = dx * g (see crate::engine::neighbors)
        let g = grad_pair::<D>(r, 1.0 / r, (hi, ihi), (hj, fj[IH]));
        let mut vij = [0.0; D];
        for k in 0..D {
            vij[k] = vi[k] - rj[D + k];
        }
        let vr = dot(&vij, &dx);
        let rhoj = fj[RHO];
        let mj = fj[M];
        // in 1D the receding pairs are contiguous along the line: the early exit is
        // predictable and cheaper than the branch-free form
        let (pi_ij, mu) = if D == 1 && vr >= 0.0 {
            (0.0, 0.0)
        } else {
            artificial_viscosity(vr, r2, h_ij, 0.5 * (ci + fj[C]), 0.5 * (rhoi + rhoj), prm)
        };
        // eq. (17b): m_j (p_i/rho_i^2 + p_j/rho_j^2 + Pi_ij) grad_i W_ij
        let f = mj * (pti + fj[PT] + pi_ij) * g;
        for k in 0..D {
            acc.dv[k] -= f * dx[k];
        }
        if j >= p.n_fixed_end {
            add_mirror_push(p, j, |k| -f * dx[k], &mut acc.mirror_dv);
        }
        // eq. (17c): the symmetric half-sum
        de += 0.5 * f * vr;
        let vgw = vr * g; // v_ij . grad_i W_ij
        sum_mass += mj * vgw;
        sum_vol += fj[VOL] * vgw;
        acc.mu_max = acc.mu_max.max(mu);
        vrel2 = vrel2.max(dot(&vij, &vij));
        acc.pairs += 1;
    }
    acc.de = de;
    acc.v_rel_max = vrel2.sqrt();
    acc.divv = -sum_vol;
    // eq. (17a)
    acc.drho = sum_mass;
    // relative rate of the planar density, for the smoothing length (eq. 21)
    acc.dln_rho_planar = acc.drho / rhoi;
    if let Some(g) = geo {
        // geometric source terms (docs/equations.md)
        g.add_sources(i, p, &mut acc, None);
    }
    acc
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Eqs. (14)-(16) by hand: for an approaching pair `phi = h vr / (r^2 + (eta h)^2)`,
    /// `Pi = (-alpha c phi + beta phi^2) / rho`; a receding pair feels none.
    #[test]
    fn viscosity_is_eq_14_for_approaching_pairs_and_zero_for_receding_ones() {
        let prm = SchemeParams::default();
        let (h, c, rho, r2) = (0.01, 340.0, 1.2, 1.0e-4);
        for vr in [-3.0, -0.5, -1e-6] {
            let phi = h * vr / (r2 + (prm.eta * h) * (prm.eta * h));
            let want = (-prm.alpha * c * phi + prm.beta * phi * phi) / rho;
            let (pi, mu) = artificial_viscosity(vr, r2, h, c, rho, &prm);
            assert!((pi - want).abs() <= 1e-14 * want.abs(), "{pi} {want}");
            assert!(pi > 0.0 && (mu + phi).abs() <= 1e-14 * phi.abs());
        }
        for vr in [0.0, 1e-6, 2.0] {
            assert_eq!(artificial_viscosity(vr, r2, h, c, rho, &prm), (0.0, 0.0));
        }
    }

    /// The Thomas-Couchman gradient: the kernel's `(1/r) dW/dr` at and beyond `r = 2h/3`
    /// (eq. (12)), and inside it `dW/dr` held at its value at `2h/3`, `-(2/3) sigma/h^(d+1)`
    /// (so `(1/r) dW/dr = -(2/3) sigma/(h^(d+1) r)`); 0 at `r = 0`.
    #[test]
    fn core_gradient_holds_the_extreme_slope_inside_two_thirds_h() {
        let h: f64 = 0.01;
        for k in 1..250 {
            let r = k as f64 * 1e-4;
            let a = grad_pair_core::<2>(r, 1.0 / r, (h, 1.0 / h), (h, 1.0 / h));
            let want = if r < 2.0 * h / 3.0 {
                -(2.0 / 3.0) * crate::physics::kernel::sigma(2) / (h.powi(3) * r)
            } else {
                crate::physics::kernel::grad_factor::<2>(r, h)
            };
            assert!(
                (a - want).abs() <= 1e-12 * want.abs().max(1e-300),
                "r = {r}: {a} vs {want}"
            );
        }
        assert_eq!(
            grad_pair_core::<3>(0.0, f64::INFINITY, (h, 1.0 / h), (h, 1.0 / h)),
            0.0
        );
    }

    /// The branch-free gradient of the pair loop equals the reference [`super::super::pair_grad`]
    /// (eq. (12) with the branches) over both pieces of the kernel and beyond its support.
    #[test]
    fn branch_free_gradient_equals_the_kernel_gradient() {
        for (hi, hj) in [(0.01, 0.01), (0.01, 0.017), (0.03, 0.012)] {
            for k in 1..200 {
                let r = k as f64 * 3e-4;
                let a = grad_pair::<2>(r, 1.0 / r, (hi, 1.0 / hi), (hj, 1.0 / hj));
                let b = super::super::pair_grad::<2>(r, 1.0 / hi, hj);
                assert!(
                    (a - b).abs() <= 1e-12 * b.abs().max(1e-300),
                    "r = {r}: {a} vs {b}"
                );
            }
        }
    }
}
