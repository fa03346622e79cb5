//! The Riemann-solver pair interaction (`kind = "riemann"`), for strong shocks across
//! large density ratios with any equation of state (docs/multimaterial.md).
//!
//! Each pair `i, j` exchanges momentum and energy through an interface state `(p*, u*)`
//! on the pair's axis `e_ij = (x_j - x_i)/r`, from the acoustic (linearised) Riemann
//! solver (Parshikov & Medin 2002, J. Comput. Phys. 180) with shock impedances
//! ([`acoustic_star`]: Dukowicz 1985, J. Comput. Phys. 61, and a strong-shock floor):
//!
//! `p* = (Z_R p_L + Z_L p_R + Z_L Z_R (u_L - u_R)) / (Z_L + Z_R)`,
//! `u* = (Z_L u_L + Z_R u_R + p_L - p_R) / (Z_L + Z_R)`,
//!
//! where `(p, u)_L` and `(p, u)_R` are the pressure and axial velocity carried from `i` and
//! from `j` to the pair's midpoint (a MUSCL-type reconstruction along the pair, as in
//! Inutsuka 2002's second-order Godunov SPH): within a material with limited slopes of
//! corrected gradients ([`gradients`]), so that in smooth flow the two agree and the pair
//! exchanges no dissipation, while at a shock the limiter takes the slopes to zero and the
//! solver's upwind dissipation acts; across an interface the pressure first order and the
//! velocity from the stiffer side's own gradient. The impedances are the particles' own,
//! so at a 1000:1 contact `p*` and `u*` are those of the interface, not an average.
//!
//! The equations (after Parshikov & Medin 2002, eqs. 19-21), with `g_ij = |dW_ij/dr|` and a
//! pair weight `S_ij` that is the same for `i, j` and `j, i`:
//!
//! `Drho_i/Dt = rho_i^2 sum_j 2 m_j S_ij (u_i - u*_ij) g_ij`,
//! `Dv_i/Dt = -sum_j 2 m_j S_ij p*_ij grad_i W_ij`,
//! `De_i/Dt = sum_j 2 m_j S_ij p*_ij (u_i - u*_ij) g_ij`,
//!
//! (`u_i = v_i . e_ij`; only the axial component of the interface velocity enters, since
//! `grad_i W_ij = g_ij e_ij` lies on the axis). As `p*`, `u*` and `S_ij` are symmetric in
//! the pair, the sum of `m_i (v_i . Dv_i/Dt + De_i/Dt)` over all particles vanishes pair by
//! pair (total energy and momentum conserved exactly), and the energy change of each
//! particle is `p*/rho_i^2` times its own density change, pair by pair. `S_ij =
//! 1/(rho_i rho_j)` across a material interface (volume weights: a contact of 1000:1
//! density at one pressure is an equilibrium on a lattice of equal spacing; with `p* =
//! (p_i + p_j)/2`, `u* = (u_i + u_j)/2` these are the volume continuity and the symmetric
//! momentum forms), also within a material between two particles that both take their
//! number density (`density = "gas_number"`: their densities are kernel sums of the
//! positions and cannot drift from the spacing; measured on `sedov2d`, the shock radius
//! error went from -3.5 % to -1.8 %, the hot core no longer keeping 21 % of the energy),
//! and `S_ij = 1/rho_bar^2`, `rho_bar = (rho_i + rho_j)/2`, within a material otherwise
//! (bounded weights: with volume weights on integrated densities an expanding neighbour's
//! weight grows as its density falls, and pairs of products particles ran to zero
//! density). The integrated densities in `S_ij` are bounded below by the kernel's number
//! density (a volume at most [`VOLUME_BOUND`] times the kernel volume,
//! [`weight_densities`]). Where the
//! reconstructed state would take a particle's energy below its isentrope, the pair falls
//! back towards the first-order state ([`heats_both`]), so that every particle's energy
//! change is its own pressure's work plus a non-negative heating.
//!
//! This is the default scheme. With its default `density = "gas_number"` a gas particle
//! among gas particles of alike mass takes its number density
//! ([`super::density::MASS_MATCH`]); every other particle (and every particle with
//! `density = "continuity"`) integrates its density (continuity, with the floor of
//! [`super::DensityPlan::Floor`]), so that a material interface stays sharp (measured in
//! docs/multimaterial.md section 7).

use super::density::number_density_of;
use super::rates::grad_pair_core;
use super::{GeoFactors, Limiter, Rates, SchemeParams};
use crate::engine::neighbors::NeighbourList;
use crate::engine::particles::Particles;
use rayon::prelude::*;

/// The slope limiter of the reconstruction: `a` is the particle's own gradient projected
/// on the pair's separation, `b` the difference between the pair's values.
#[inline(always)]
pub fn limit(a: f64, b: f64, limiter: Limiter) -> f64 {
    match limiter {
        Limiter::None => 0.0,
        Limiter::Minmod => {
            if a * b <= 0.0 {
                0.0
            } else if a.abs() < b.abs() {
                a
            } else {
                b
            }
        }
        Limiter::VanLeer => {
            if a * b <= 0.0 {
                0.0
            } else {
                2.0 * a * b / (a + b)
            }
        }
    }
}

/// The acoustic interface state `(p*, u*)` of a left state `(p_l, u_l, z_l)` and a right
/// state `(p_r, u_r, z_r)`, with `z = rho c` the acoustic impedances (Pa s/m): the
/// linearised Riemann solution (Toro 2009, section 9.3; Parshikov & Medin 2002, eq. 12),
/// each impedance raised to the shock impedance `rho (c + s du)` in compression
/// (`du = u_l - u_r > 0`; Dukowicz 1985) and never below the strong-shock impedance of
/// the pressure jump, `sqrt(s rho |p_l - p_r|)` (the Rankine-Hugoniot mass flux of a
/// strong shock of that pressure into the side's state, `W^2 = rho (gamma + 1)/2 dp`,
/// Toro 2009 eq. 4.20, with `s` for `(gamma + 1)/2`): a side of vanishing sound speed
/// (expanded products, gas beside a charge) then takes a pressure jump as a shock, not as
/// an impedance near zero that would give it an interface velocity `dp / (rho c)` without
/// bound. Returns `(p*, u*)`.
#[inline(always)]
pub fn acoustic_star(
    p_l: f64,
    u_l: f64,
    rc_l: (f64, f64),
    p_r: f64,
    u_r: f64,
    rc_r: (f64, f64),
    slope: f64,
) -> (f64, f64) {
    let du = u_l - u_r;
    let w = slope * du.max(0.0);
    let sdp = slope * (p_l - p_r).abs();
    // max(rho (c + w), sqrt(sdp rho)), compared in squares: the root is taken only where
    // the strong-shock floor wins (a few pairs at a shock)
    #[inline(always)]
    fn impedance(rho: f64, cw: f64, sdp: f64) -> f64 {
        let z = rho * cw;
        let floor2 = sdp * rho;
        if z * z >= floor2 {
            z
        } else {
            floor2.sqrt()
        }
    }
    let z_l = impedance(rc_l.0, rc_l.1 + w, sdp);
    let z_r = impedance(rc_r.0, rc_r.1 + w, sdp);
    let zs = z_l + z_r;
    if !(zs > 0.0) {
        // two particles without sound speed (inert, unreacted): no interaction beyond the mean
        return (0.5 * (p_l + p_r), 0.5 * (u_l + u_r));
    }
    let izs = 1.0 / zs;
    let p = (z_r * p_l + z_l * p_r + z_l * z_r * du) * izs;
    let u = (z_l * u_l + z_r * u_r + p_l - p_r) * izs;
    (p, u)
}

/// How far a reconstructed pair state may cool a particle below its isentrope, relative to
/// the work of its own pressure on that pair ([`heats_both`]).
///
/// Measured (this machine, 2026-12-21) against the strict test (`0`): `undex-sphere` (3068
/// particles) SPH / Cole at R/a = 10 / 25 from 0.926 / 0.731 to 0.993 / 0.839 (no test at
/// all: 0.998 / 0.841; 0.5: 0.996 / 0.841); `sod` L1(rho) 0.00486 -> 0.00405; the chambers
/// at 50 x 50 run and settle as before (docs/multimaterial.md section 7).
pub const COOLING_TOLERANCE: f64 = 0.2;

/// Whether the interface state `(p*, u*)` gives both particles of a pair, `(p_i, u_i)` and
/// `(p_j, u_j)` (their own pressures and axial velocities), nearly the work of their own
/// pressure: `(p* - p_i)(u_i - u*) >= -kappa |p_i (u_i - u*)|` and the same for `j`, with
/// `kappa` = [`COOLING_TOLERANCE`]. In words: a particle that expands on this pair does
/// its work at a pressure `p*` of at most `(1 + kappa) p_i`, one that is compressed at
/// least `(1 - kappa) p_i`.
///
/// A particle's energy rate is `sum_j w_ij p* (u_i - u*)` and its density rate
/// `rho_i^2 sum_j w_ij (u_i - u*)`, so `De_i/Dt - (p_i/rho_i^2) Drho_i/Dt = sum_j w_ij (p* -
/// p_i)(u_i - u*)`: the heating beyond the isentrope, which the second law wants `>= 0`.
/// The first-order acoustic state has `p* - p_i = Z_i (u_i - u*)`, so each term is
/// `Z_i (u_i - u*)^2 >= 0`; a reconstructed state need not: at a steep expansion the
/// slope carries the neighbour's higher pressure to the midpoint, and the outer particle
/// expands doing work at a pressure far above its own, loses energy faster than on its
/// isentrope, and its pressure falls further (measured: products particles at a
/// products-air contact drained to `e = 0`, docs/multimaterial.md section 7). A pair whose
/// reconstructed state fails the test takes half the reconstruction's increments, and if
/// that fails too the first-order state, which keeps the pair's total energy exact (one
/// state for both sides) and each particle's heating non-negative; the floors applied
/// after it (`p* >= 0` between gases, `p* >= min(p_i, p_j, 0)`) only raise `p*` where it
/// lies below a particle's own pressure, which keeps the test passed.
///
/// The tolerance: in smooth flow the reconstructed `p*` is the midpoint pressure, which
/// differs from `p_i` by half the pair's difference, so about half of all pairs cool one
/// side by a term of second order (`(p* - p_i)(u_i - u*) ~ h^2`); the strict test (`kappa
/// = 0`) sent them to half or first order, and that dissipation lowered the underwater
/// peak at R/a = 25 from 0.84 to 0.73 of Cole's law. At a steep expansion `p*` is a
/// multiple of `p_i`, far outside the tolerance.
#[inline(always)]
pub fn heats_both(ps: f64, us: f64, (p_i, u_i): (f64, f64), (p_j, u_j): (f64, f64)) -> bool {
    let (di, dj) = (u_i - us, us - u_j);
    (ps - p_i) * di + COOLING_TOLERANCE * (p_i * di).abs() >= 0.0
        && (ps - p_j) * dj + COOLING_TOLERANCE * (p_j * dj).abs() >= 0.0
}

/// Fields of a particle's record in the packed array that the pair loop reads (one
/// contiguous record per particle instead of a dozen arrays, so that a neighbour costs
/// two or three cache lines): `x (D), v (D)`, then these offsets after `2 D`.
const H: usize = 0;
/// `1/h`, 1/m.
const IH: usize = 1;
/// Planar density (`rho g` in quasi-1D geometry), kg/m^3.
const RHO: usize = 2;
/// True density, kg/m^3 (for the impedance).
const RT: usize = 3;
/// Mass, kg.
const M: usize = 4;
/// Sound speed, m/s.
const C: usize = 5;
/// The pressure the particle brings to its pairs ([`pressure`]), Pa.
const P: usize = 6;
/// Material index.
const MAT: usize = 7;
/// 1 for a gas, else 0.
const GAS: usize = 8;
/// The weight density of [`weight_densities`] (planar), kg/m^3.
const RW: usize = 9;
/// 1 where the density is this step's number density, else 0.
const NUM: usize = 10;

/// `M / RHO`, the planar volume, m^d (once per particle rather than once per pair side).
const VOL: usize = 11;

/// Length of a record, f64s.
const fn stride(d: usize) -> usize {
    2 * d + 12
}

/// Length of a particle's gradients: `grad p` (D), then `dv_a/dx_k` (D x D, row `a`).
const fn grad_stride(d: usize) -> usize {
    d + d * d
}

/// Packs every particle's record ([`stride`]; the weight fields by [`weight_densities`])
/// into `buf`, and its gradients ([`gradients`]) after them, with the geometry of every
/// pair evaluated once ([`PairGeo`], per block of [`blocked_pairs`] in the order of its
/// pairs) in `geo_out`, and returns the records and the gradients.
fn prepare<'a, const D: usize>(
    p: &Particles<D>,
    nl: &NeighbourList,
    prm: &SchemeParams,
    geo: Option<&GeoFactors>,
    number: &[(f64, bool)],
    buf: &'a mut Vec<f64>,
    geo_out: &mut Vec<Vec<PairGeo>>,
) -> (&'a [f64], &'a [f64]) {
    let s = stride(D);
    let n = p.len();
    buf.clear();
    buf.resize(n * (s + grad_stride(D)), 0.0);
    let (rec, grads) = buf.split_at_mut(n * s);
    rec.par_chunks_mut(s)
        .with_min_len(1024)
        .enumerate()
        .for_each(|(k, r)| {
            r[..D].copy_from_slice(&p.x[k]);
            r[D..2 * D].copy_from_slice(&p.v[k]);
            let f = &mut r[2 * D..];
            f[H] = p.h[k];
            f[IH] = 1.0 / p.h[k];
            f[RHO] = p.rho[k] * geo.map_or(1.0, |g| g.g[k]);
            f[RT] = p.rho[k];
            f[M] = p.m[k];
            f[C] = p.c[k];
            f[P] = pressure(p, prm, k);
            f[MAT] = p.mat[k] as f64;
            f[GAS] = if prm.is_gas(p.mat[k]) { 1.0 } else { 0.0 };
            f[VOL] = f[M] / f[RHO];
        });
    weight_densities(p, nl, number, rec);
    gradients(p, nl, prm, rec, grads, geo_out);
    (rec, grads)
}

/// The geometry of a pair `i, j`: distance `r` (m), `1/r`, and the pair kernel's
/// `(1/r) dW_ij/dr` (`grad_i W_ij = (x_i - x_j) g`), the same from both sides, with the
/// Thomas-Couchman core ([`grad_pair_core`]): the pair force of two particles pressed
/// closer than `2h/3` does not fall to zero. Without it, in a 1D TNT slab detonating into
/// air at 4 times the TNT spacing, the first air particle, driven by the products at
/// 5 GPa, overtook the second within 0.18 us at every spacing tried (air at 2e-4, 1e-4 and
/// 5e-5 m; also at Courant 0.1): the two came within 3 um of each other (h = 140 um),
/// where the cubic spline's gradient vanishes, and passed. With it no particle crosses;
/// Sod, the water-air tube, Sedov and the chamber moved by at most a few per cent
/// (docs/multimaterial.md section 7).
#[derive(Debug, Clone, Copy, Default)]
struct PairGeo {
    r: f64,
    inv_r: f64,
    g: f64,
}

/// The geometry of the pair of records `ri`, `rj` at the distance `r` (of the neighbour
/// list), and `x_i - x_j`.
#[inline(always)]
fn pair_geo<const D: usize>(ri: &[f64], rj: &[f64], r: f64) -> (PairGeo, [f64; D]) {
    let dx: [f64; D] = std::array::from_fn(|k| ri[k] - rj[k]);
    let inv_r = 1.0 / r;
    let (fi, fj) = (&ri[2 * D..], &rj[2 * D..]);
    let g = grad_pair_core::<D>(r, inv_r, (fi[H], fi[IH]), (fj[H], fj[IH]));
    (PairGeo { r, inv_r, g }, dx)
}

thread_local! {
    /// The buffer of [`PairGeo`]s of [`compute_rates`], kept between calls.
    static PAIR_GEOS: std::cell::RefCell<Vec<Vec<PairGeo>>> = const { std::cell::RefCell::new(Vec::new()) };
}

/// Calls `f(i, j, r_ij)` for every pair evaluated once, in index order: the serial form of
/// [`blocked_pairs`], for the tests.
#[inline(always)]
#[cfg(test)]
fn for_each_pair(nl: &NeighbourList, n_real: usize, mut f: impl FnMut(usize, usize, f64)) {
    for i in 0..n_real {
        for (&j, &r) in nl.of(i).iter().zip(nl.dist_of(i)) {
            let j = j as usize;
            if j < n_real && j < i {
                continue; // evaluated from j
            }
            f(i, j, r);
        }
    }
}

/// The real particles of one block of [`blocked_pairs`]: at least 256, and at most 256
/// blocks. A function of the number of particles only, never of the thread count.
fn block_len(n: usize) -> usize {
    n.div_ceil(256).max(256)
}

/// Every pair evaluated once: each real particle `i` with each `j` of its list except the
/// real ones of lower index (whose list holds `i`: the lists are symmetric between real
/// particles), in parallel over blocks of consecutive real particles ([`block_len`]; after the
/// particles' Morton ordering, `engine::ordering`, a block is a compact patch of space),
/// with sums that do not depend on the thread count.
///
/// `pair(ctx, i, j, r, acc_i)` evaluates the pair `i, j` at distance `r`, adds `i`'s terms
/// to `acc_i` and returns the partner's share when `j` is real. The share goes to `acc[j]`
/// at once when `j` is in `i`'s block, else to the block's outbox for `j`'s block; when
/// every block is done, each block adds the shares sent to its particles, `partner(acc_j,
/// share)`, in the order of the blocks that sent them and, within one, of the pairs. So each particle's
/// sum runs over its pairs in an order fixed by the particle order alone. `ctx` holds one
/// context per block (the pair geometry of that block's pairs, in order).
#[inline(always)]
fn blocked_pairs<S, T, C>(
    nl: &NeighbourList,
    n: usize,
    acc: &mut [S],
    ctx: &mut [C],
    pair: impl Fn(&mut C, usize, usize, f64, &mut S) -> Option<T> + Sync,
    partner: impl Fn(&mut S, &T) + Sync,
) where
    S: Send,
    T: Send + Sync,
    C: Send,
{
    let bl = block_len(n);
    let nb = n.div_ceil(bl);
    debug_assert_eq!(ctx.len(), nb);
    // each block's outbox, one list per receiving block (only later blocks receive: the
    // partner of a pair has the higher index), each in the pairs' order
    let outboxes: Vec<Vec<Vec<(u32, T)>>> = acc[..n]
        .par_chunks_mut(bl)
        .zip(ctx.par_iter_mut())
        .enumerate()
        .map(|(b, (block, c))| {
            let base = b * bl;
            let end = base + block.len();
            let mut out: Vec<Vec<(u32, T)>> = (0..nb - b).map(|_| Vec::new()).collect();
            for i in base..end {
                for (&j, &r) in nl.of(i).iter().zip(nl.dist_of(i)) {
                    let j = j as usize;
                    if j < n && j < i {
                        continue; // evaluated from j
                    }
                    let Some(t) = pair(c, i, j, r, &mut block[i - base]) else {
                        continue;
                    };
                    if j < end {
                        partner(&mut block[j - base], &t);
                    } else {
                        out[j / bl - b].push((j as u32, t));
                    }
                }
            }
            out
        })
        .collect();
    let boxes = &outboxes;
    acc[..n]
        .par_chunks_mut(bl)
        .enumerate()
        .for_each(|(b, block)| {
            let base = b * bl;
            for (src, o) in boxes.iter().enumerate().take(b) {
                for (j, t) in &o[b - src] {
                    partner(&mut block[*j as usize - base], t);
                }
            }
        });
}

/// A particle's sums for its gradients ([`gradients`]): `sum_j V_j (p_j - p_i) grad_i W`,
/// the same for each velocity component (row `a`: `dv_a`), and the moment matrix.
#[derive(Debug, Clone, Copy)]
struct GradSums<const D: usize> {
    gp: [f64; D],
    gv: [[f64; D]; D],
    mm: [[f64; D]; D],
}

impl<const D: usize> Default for GradSums<D> {
    fn default() -> Self {
        GradSums {
            gp: [0.0; D],
            gv: [[0.0; D]; D],
            mm: [[0.0; D]; D],
        }
    }
}

/// One side's terms of a pair in [`gradients`]: the partner's volume times `g`, the
/// pair's differences of pressure and velocity and its separation `x_i - x_j` (the same
/// from both sides: both signs flip).
#[derive(Debug, Clone, Copy)]
struct GradTerm<const D: usize> {
    w: f64,
    dp: f64,
    dv: [f64; D],
    dx: [f64; D],
}

impl<const D: usize> GradSums<D> {
    #[inline(always)]
    fn add(&mut self, t: &GradTerm<D>) {
        let (w, dp) = (t.w, t.dp);
        for a in 0..D {
            self.gp[a] += w * dp * t.dx[a];
            for b in 0..D {
                self.mm[a][b] -= w * t.dx[a] * t.dx[b];
                self.gv[a][b] += w * t.dv[a] * t.dx[b];
            }
        }
    }
}

/// Per-particle gradients for the reconstruction, packed in `out` ([`grad_stride`] per
/// particle), for every particle of the store (ghosts: their source's, mirrored; zero for
/// fixed particles), over the neighbours of the same material (a reconstruction never
/// reaches across an interface), from the records `rec` ([`prepare`]). The SPH gradient
/// `grad f_i = sum_j (m_j/rho_j) (f_j - f_i) grad_i W_ij` (eq. (11) of the paper with the
/// difference form, exact for constant `f`), with planar densities in quasi-1D geometry,
/// corrected by the kernel's moment matrix. Each pair is visited once ([`blocked_pairs`]),
/// its geometry kept in `geo` (one list per block, in the pairs' order) for the pair
/// loop, and its terms given to both particles (`(f_j - f_i)(x_i - x_j)` is the same from
/// both sides); in parallel over blocks, with sums that do not depend on the thread count.
fn gradients<const D: usize>(
    p: &Particles<D>,
    nl: &NeighbourList,
    prm: &SchemeParams,
    rec: &[f64],
    out: &mut [f64],
    geo: &mut Vec<Vec<PairGeo>>,
) {
    let (s, gs) = (stride(D), grad_stride(D));
    let n = p.n_real;
    let limited = prm.limiter != Limiter::None;
    // the kernel's moment matrices M = -sum_j V_j dx dx^T g (exact gradients of linear
    // fields: grad f = M^-1 sum_j V_j (f_j - f_i) grad_i W_ij, Bonet & Lok 1999), which
    // also hold where the kernel is cut by an interface or a free surface
    let mut sums = vec![GradSums::<D>::default(); n];
    geo.resize(n.div_ceil(block_len(n)), Vec::new());
    geo.iter_mut().for_each(Vec::clear);
    blocked_pairs(
        nl,
        n,
        &mut sums,
        geo,
        #[inline(always)]
        |geo, i, j, r, own| {
            let ri = &rec[i * s..][..s];
            let rj = &rec[j * s..][..s];
            let (pg, dx) = pair_geo::<D>(ri, rj, r);
            geo.push(pg);
            let (fi, fj) = (&ri[2 * D..], &rj[2 * D..]);
            if !limited || fj[MAT] != fi[MAT] || pg.r == 0.0 {
                return None;
            }
            let dp = fj[P] - fi[P];
            let dv: [f64; D] = std::array::from_fn(|a| rj[D + a] - ri[D + a]);
            // i's terms with j's volume, then j's with i's (both signs flip)
            own.add(&GradTerm {
                w: fj[VOL] * pg.g,
                dp,
                dv,
                dx,
            });
            // a ghost or fixed partner: its gradient is not summed
            (j < n).then_some(GradTerm {
                w: fi[VOL] * pg.g,
                dp,
                dv,
                dx,
            })
        },
        #[inline(always)]
        |acc, t| acc.add(t),
    );
    if !limited {
        return;
    }
    out[..n * gs]
        .par_chunks_mut(gs)
        .zip(sums.par_iter_mut())
        .with_min_len(128)
        .for_each(|(g, sm)| {
            let m = &mut sm.mm;
            for (k, row) in m.iter_mut().enumerate() {
                row[k] += GRADIENT_REGULARISATION;
            }
            match invert(*m) {
                Some(inv) => {
                    for row in 0..=D {
                        // row 0: grad p; rows 1..=D: grad v_a (each a D-vector)
                        let o = if row == 0 { 0 } else { D + (row - 1) * D };
                        let raw: [f64; D] = if row == 0 { sm.gp } else { sm.gv[row - 1] };
                        for k in 0..D {
                            g[o + k] = (0..D).map(|l| inv[k][l] * raw[l]).sum();
                        }
                    }
                }
                None => g.iter_mut().for_each(|x| *x = 0.0),
            }
        });
    mirror_to_ghosts(p, out);
}

/// The ghosts' gradients: their source's, mirrored in every axis across which the ghost
/// is reflected (`grad p`: the normal component reversed; `dv_a/dx_b` times `s_a s_b`,
/// `s = -1` on a reflected axis, the rule of a mirrored velocity; for a no-slip face,
/// whose ghosts carry `-v`, this is only approximate). With the mirrored gradients a pair
/// of a particle and a ghost is the mirror image of the pair of their sources, so that a
/// symmetry plane conserves energy as the pairs inside do.
fn mirror_to_ghosts<const D: usize>(p: &Particles<D>, out: &mut [f64]) {
    let stride = D + D * D;
    for gi in p.n_fixed_end..p.len() {
        let s = p.src[gi] as usize;
        let sign: [f64; D] = std::array::from_fn(|k| {
            let (a, b) = (p.x[gi][k], p.x[s][k]);
            if (a - b).abs() > 1e-12 * (a.abs() + b.abs()) {
                -1.0
            } else {
                1.0
            }
        });
        for k in 0..D {
            out[gi * stride + k] = sign[k] * out[s * stride + k];
            for b in 0..D {
                out[gi * stride + D + k * D + b] =
                    sign[k] * sign[b] * out[s * stride + D + k * D + b];
            }
        }
    }
}

/// The regularisation `lambda` of the corrected gradients, `grad f = (M + lambda I)^-1
/// sum_j V_j (f_j - f_i) grad_i W_ij` ([`gradients`]; `M` is dimensionless, about `I`
/// for a full kernel). The moment matrix of a particle with few neighbours of its own
/// material (spray, a shield one or two particles thick, a products fragment, the air in
/// a corner) is nearly singular, and its inverse multiplied the particle's gradients, and
/// the reconstruction's slopes, by up to 1e6; the inverse of `M + lambda I` is bounded by
/// `1/lambda` and changes continuously with the particles (before, a matrix below `1e-6`
/// of its scale switched the gradients to zero). Measured on the contact shield 1.0 at
/// 30 x 30 to 0.3 ms with three 1e-12 perturbations of the initial positions: without
/// it the gauge peaks moved by up to 5.9 %, with 0.1 by at most 2.4e-11 (relative); a
/// full kernel's gradients are 10 % smaller (docs/multimaterial.md section 7).
pub const GRADIENT_REGULARISATION: f64 = 0.1;

/// Inverse of a small symmetric positive matrix by Gauss-Jordan elimination with partial
/// pivoting; `None` when it is (nearly) singular (a particle with too few neighbours of
/// its own material to fix a gradient in every direction).
fn invert<const D: usize>(m: [[f64; D]; D]) -> Option<[[f64; D]; D]> {
    let mut a = m;
    let mut inv = [[0.0; D]; D];
    for (k, row) in inv.iter_mut().enumerate() {
        row[k] = 1.0;
    }
    let scale = (0..D).map(|k| m[k][k].abs()).fold(0.0, f64::max);
    if !(scale > 0.0) {
        return None;
    }
    for c in 0..D {
        let piv = (c..D).max_by(|&x, &y| a[x][c].abs().total_cmp(&a[y][c].abs()))?;
        if a[piv][c].abs() < 1e-6 * scale {
            return None;
        }
        a.swap(c, piv);
        inv.swap(c, piv);
        let d = 1.0 / a[c][c];
        for k in 0..D {
            a[c][k] *= d;
            inv[c][k] *= d;
        }
        for r in 0..D {
            if r != c {
                let f = a[r][c];
                for k in 0..D {
                    a[r][k] -= f * a[c][k];
                    inv[r][k] -= f * inv[c][k];
                }
            }
        }
    }
    Some(inv)
}

/// The pressure that particle `k` brings to its pairs: its EOS pressure, but never below
/// zero for a gas (a gas cannot pull; a negative value only comes from an internal energy
/// predicted below zero in a violent expansion, which the step then clips, and it must not
/// enter the interface state, where it would act as tension and as a pressure jump).
#[inline(always)]
fn pressure<const D: usize>(p: &Particles<D>, prm: &SchemeParams, k: usize) -> f64 {
    if prm.is_gas(p.mat[k]) {
        p.p[k].max(0.0)
    } else {
        p.p[k]
    }
}

/// Computes the rates of every real particle with the Riemann pair interaction.
///
/// Each pair of real particles is evaluated once (its terms are symmetric: the same `p*`,
/// `u*` and weight for `i, j` and `j, i`, exactly, in floating point), from the particle of
/// the lower index, and its terms go to both; a pair with a ghost or a fixed particle goes
/// to the real one only. The pairs run in parallel over blocks of particles, with sums
/// that are the same for any thread count ([`blocked_pairs`]). Measured on the 50 x 50 chamber without water (refined
/// charge, to its settled state, one thread): the rates took 47 s against 138 s with every
/// pair evaluated from both sides.
pub fn compute_rates<const D: usize>(
    p: &Particles<D>,
    nl: &NeighbourList,
    prm: &SchemeParams,
    geo: Option<&GeoFactors>,
    number: &[(f64, bool)],
    scratch: &mut Vec<f64>,
    out: &mut Vec<Rates<D>>,
) {
    // the pair geometry's buffer is kept between calls (one per thread)
    let mut pair_geos = PAIR_GEOS.with(|b| std::mem::take(&mut *b.borrow_mut()));
    let (rec, grads) = prepare(p, nl, prm, geo, number, scratch, &mut pair_geos);
    let n = p.n_real;
    let mut sums = vec![Sums::<D>::default(); n];
    // per block: its pairs' geometry and the next one's place
    let mut ctx: Vec<(&[PairGeo], usize)> = pair_geos.iter().map(|g| (&g[..], 0)).collect();
    blocked_pairs(
        nl,
        n,
        &mut sums,
        &mut ctx,
        #[inline(always)]
        |(geos, k), i, j, _, own| {
            let pg = &geos[*k];
            *k += 1;
            let t = pair_terms::<D>(i, j, pg, rec, grads, prm)?;
            let (fi, fj) = (
                &rec[i * stride(D)..][2 * D..stride(D)],
                &rec[j * stride(D)..][2 * D..stride(D)],
            );
            let (mi, mj) = (fi[M], fj[M]);
            own.add(&t, mj, fj[VOL], 1.0);
            if j >= p.n_fixed_end {
                // a ghost: its push is also the mirror face's (the wall load)
                let f = mj * t.w * t.ps;
                super::rates::add_mirror_push(p, j, |k| -f * t.e[k], &mut own.mirror);
            }
            let mut hoop = 0.0;
            if let Some(g) = geo {
                // the pair form of the quasi-1D energy source (docs/equations.md, section
                // 8): the pair's work on the two shells, p* u* (A_i - A_j), shared half and
                // half, so that it cancels the pair terms' energy residual exactly
                let da = g.area(rec[i * stride(D)]) - g.area(rec[j * stride(D)]);
                let q = 0.5 * t.w * t.ps * t.us * da;
                own.hoop += mj * q;
                hoop = mi * q;
            }
            (j < n).then(|| Share::of(&t, mi, fi[VOL], hoop))
        },
        #[inline(always)]
        |acc, sh| sh.add_to(acc),
    );
    PAIR_GEOS.with(|b| *b.borrow_mut() = pair_geos);
    out.resize(n, Rates::default());
    for (i, (r, s)) in out.iter_mut().zip(&sums).enumerate() {
        *r = s.rates(i, p, geo);
    }
}

/// The largest ratio of a particle's own volume `m/rho` to its kernel volume
/// `1/sum_j W_ij` that its pair weights take (see [`weight_densities`]).
pub const VOLUME_BOUND: f64 = 2.0;

/// The densities that enter the pair weights `S_ij`: each particle's own density, but
/// never below `m_i / (VOLUME_BOUND V_i)`, `V_i = 1/sum_j W_ij` its kernel volume (the
/// number-density volume, itself and all its neighbours, every material, ghosts
/// included; ghosts take their source's, fixed particles their own density).
///
/// The continuity density of a particle can run far below what its neighbours' spacing
/// gives: a heavy products particle flung ahead of the products into air, or bouncing off
/// a wall, expands by its pairs with the fast light air (measured, 50 x 50 chamber: a
/// products particle at 2.4e-4 kg/m^3 among air at 2-3 kg/m^3, a volume of 480 m^2 on a
/// kernel of 2e-4 m^2). With weights `1/(rho_i rho_j)` its neighbours then take its volume,
/// and their density rates, without bound, and the air beside it went to 1e-8 kg/m^3 and
/// the step collapsed. Bounding the weights' volume by the kernel volume keeps every pair
/// weight `V_j W_ij` of order one. Where the continuity density and the spacing agree
/// (within a factor `VOLUME_BOUND`) the weights are the particles' own: Sod, the water-air
/// tubes and the 1000:1 contact are unchanged (measured bit for bit). The density and
/// energy rates still share each pair's weight, so the second law per particle
/// ([`heats_both`]) and the pairwise conservation hold with any weights.
fn weight_densities<const D: usize>(
    p: &Particles<D>,
    nl: &NeighbourList,
    number: &[(f64, bool)],
    rec: &mut [f64],
) {
    let s = stride(D);
    rec[..p.n_real * s]
        .par_chunks_mut(s)
        .with_min_len(128)
        .enumerate()
        .for_each(|(i, r)| {
            let f = &mut r[2 * D..];
            let num = number.get(i).is_some_and(|t| t.1);
            f[NUM] = if num { 1.0 } else { 0.0 };
            f[RW] = f[RHO];
            if nl.listed(i) && !num {
                // planar in quasi-1D geometry, as the kernel sum
                f[RW] = f[RW].max(number_density_of(p, nl, i) / VOLUME_BOUND);
            }
        });
    // fixed particles take their own density; ghosts their source's weight
    for k in p.n_real..p.n_fixed_end {
        rec[k * s + 2 * D + RW] = rec[k * s + 2 * D + RHO];
    }
    for g in p.n_fixed_end..p.len() {
        let src = p.src[g] as usize;
        for f in [RW, NUM] {
            rec[g * s + 2 * D + f] = rec[src * s + 2 * D + f];
        }
    }
}

/// The change of `p` and of the axial velocity `u = v . e` over the separation `d`, from
/// a particle's gradients `g` ([`grad_stride`]) projected, for the reconstruction.
#[inline(always)]
fn projected<const D: usize>(g: &[f64], d: &[f64; D], e: &[f64; D]) -> (f64, f64) {
    let mut dp = 0.0;
    let mut du = 0.0;
    for a in 0..D {
        dp += g[a] * d[a];
        let mut row = 0.0;
        for b in 0..D {
            row += g[D + a * D + b] * d[b];
        }
        du += e[a] * row;
    }
    (dp, du)
}

/// The terms of one pair `i, j` (see the module doc), as seen from `i`: the axis `e_ij`
/// from `i` to `j`, the interface state, the axial speeds and the weights. From `j` the
/// axis and the speeds change sign and the rest is the same.
#[derive(Debug, Clone, Copy)]
struct PairTerms<const D: usize> {
    /// Unit vector from `i` to `j`.
    e: [f64; D],
    /// `2 S_ij |dW_ij/dr|` (the pair weight without the partner's mass).
    w: f64,
    /// `|dW_ij/dr|`.
    gw: f64,
    /// The interface pressure `p*`, Pa.
    ps: f64,
    /// The interface velocity `u*` along `e`, m/s.
    us: f64,
    /// `u_i - u*` and `u* - u_j` (axial, m/s).
    di: f64,
    dj: f64,
    /// `u_i - u_j`, m/s (approach speed when positive).
    approach: f64,
    /// `|v_i - v_j|^2`, m^2/s^2.
    v2: f64,
}

/// The terms of the pair `i, j`, or `None` for two particles at one point.
#[inline(always)]
fn pair_terms<const D: usize>(
    i: usize,
    j: usize,
    pg: &PairGeo,
    rec: &[f64],
    grads: &[f64],
    prm: &SchemeParams,
) -> Option<PairTerms<D>> {
    let (s, gs) = (stride(D), grad_stride(D));
    let ri = &rec[i * s..][..s];
    let rj = &rec[j * s..][..s];
    let (fi, fj) = (&ri[2 * D..], &rj[2 * D..]);
    if pg.r == 0.0 {
        return None;
    }
    let (r, inv_r) = (pg.r, pg.inv_r);
    let d: [f64; D] = std::array::from_fn(|k| rj[k] - ri[k]); // x_j - x_i
    let mut e = [0.0; D];
    let (mut ui, mut uj, mut v2) = (0.0, 0.0, 0.0);
    for k in 0..D {
        e[k] = d[k] * inv_r;
        ui += ri[D + k] * e[k];
        uj += rj[D + k] * e[k];
        let w = ri[D + k] - rj[D + k];
        v2 += w * w;
    }
    // grad_i W_ij = (x_i - x_j) g = |dW/dr| e, with |dW/dr| = -r g
    let gw = -r * pg.g;
    let (pi, pj) = (fi[P], fj[P]);
    let same = fi[MAT] == fj[MAT];
    let gi = &grads[i * gs..][..gs];
    let gj = &grads[j * gs..][..gs];
    // limited reconstruction to the midpoint
    let (p_l, u_l, p_r, u_r) = if same {
        // the pair's difference `c` against each particle's difference on its far side
        // (`2 g.d - c`, from its gradient g: the SPH analogue of MUSCL's one-sided
        // differences, zero on the far side of a jump)
        let (dpi, dui) = projected(gi, &d, &e);
        let (dpj, duj) = projected(gj, &d, &e);
        let (dp_c, du_c) = (pj - pi, uj - ui);
        let lim = |g: f64, c: f64| limit(2.0 * g - c, c, prm.limiter);
        (
            pi + 0.5 * lim(dpi, dp_c),
            ui + 0.5 * lim(dui, du_c),
            pj - 0.5 * lim(dpj, dp_c),
            uj - 0.5 * lim(duj, du_c),
        )
    } else {
        // across a material interface the pressure is taken first order (the light side's
        // state decides p* by the impedance weights, and a slope through the jump would
        // hand it the heavy side's pressure); the velocity, continuous across a contact,
        // is reconstructed with each side's own (same-material) gradient: the heavy side
        // sets u*, and without its slope u* = u_heavy, so that its interface pairs would
        // give it no volume change at all (a products particle beside air would expand
        // only through its products neighbours, like a particle at a free surface)
        let (_, dui) = projected(gi, &d, &e);
        let (_, duj) = projected(gj, &d, &e);
        let du_c = uj - ui;
        let (ext_i, ext_j) = if fi[RT] * fi[C] >= fj[RT] * fj[C] {
            (0.5 * dui, 0.5 * limit(duj, du_c, prm.limiter))
        } else {
            (0.5 * limit(dui, du_c, prm.limiter), 0.5 * duj)
        };
        (pi, ui + ext_i, pj, uj - ext_j)
    };
    let (rci, rcj) = ((fi[RT], fi[C]), (fj[RT], fj[C]));
    // the second-law fallback (see `heats_both`): the reconstruction's increments
    // halved, then the first-order state, which always passes
    let (mut ps, mut us) = acoustic_star(p_l, u_l, rci, p_r, u_r, rcj, prm.shock_slope);
    if !heats_both(ps, us, (pi, ui), (pj, uj)) {
        let mid = |own: f64, rec: f64| own + 0.5 * (rec - own);
        (ps, us) = acoustic_star(
            mid(pi, p_l),
            mid(ui, u_l),
            rci,
            mid(pj, p_r),
            mid(uj, u_r),
            rcj,
            prm.shock_slope,
        );
        if !heats_both(ps, us, (pi, ui), (pj, uj)) {
            (ps, us) = acoustic_star(pi, ui, rci, pj, uj, rcj, prm.shock_slope);
        }
    }
    // a gas cannot take tension: between gases the interface pressure of an opening
    // pair stays >= 0; otherwise >= the lower of the two pressures if that is negative
    // (a liquid under tension, docs/multimaterial.md)
    let floor = if fi[GAS] > 0.0 && fj[GAS] > 0.0 {
        0.0
    } else {
        pi.min(pj).min(0.0)
    };
    ps = ps.max(floor);
    // the pair's symmetric weight S_ij (see the module doc), with the weight densities
    let (wi, wj) = (fi[RW], fj[RW]);
    let s_ij = if same && !(fi[NUM] > 0.0 && fj[NUM] > 0.0) {
        let m = 0.5 * (wi + wj);
        1.0 / (m * m)
    } else {
        1.0 / (wi * wj)
    };
    Some(PairTerms {
        e,
        w: 2.0 * s_ij * gw,
        gw,
        ps,
        us,
        di: ui - us,
        dj: us - uj,
        approach: ui - uj,
        v2,
    })
}

/// A pair's terms for its partner `j` in [`compute_rates`], reduced to what `j`'s sums
/// take (the blocks' outboxes hold one per pair across a block boundary: in 3D most
/// pairs), each product formed as [`Sums::add`] forms it, so that the sums are the same
/// bits as from the whole terms.
#[derive(Debug, Clone, Copy)]
struct Share<const D: usize> {
    /// The axis from `i` to `j`.
    e: [f64; D],
    /// `m_i 2 S_ij |dW/dr|`.
    w: f64,
    ps: f64,
    /// `u* - u_j`.
    dj: f64,
    /// `(m_i/rho_i) |dW/dr| (u_i - u_j)`.
    div: f64,
    approach: f64,
    v2: f64,
    /// `j`'s share of the quasi-1D pair source.
    hoop: f64,
}

impl<const D: usize> Share<D> {
    /// The share of the pair `t` for its partner, with `i`'s mass `m` and planar volume
    /// `vol`.
    #[inline(always)]
    fn of(t: &PairTerms<D>, m: f64, vol: f64, hoop: f64) -> Self {
        Share {
            e: t.e,
            w: m * t.w,
            ps: t.ps,
            dj: t.dj,
            div: vol * t.gw * t.approach,
            approach: t.approach,
            v2: t.v2,
            hoop,
        }
    }

    /// Adds the share to the partner's sums: [`Sums::add`] from the partner's side.
    #[inline(always)]
    fn add_to(&self, acc: &mut Sums<D>) {
        let f = self.w * self.ps;
        for k in 0..D {
            acc.dv[k] -= -f * self.e[k];
        }
        acc.de += f * self.dj;
        acc.rho += self.w * self.dj;
        acc.div += self.div;
        if self.approach > acc.mu_max {
            acc.mu_max = self.approach;
        }
        if self.v2 > acc.vrel2 {
            acc.vrel2 = self.v2;
        }
        acc.pairs += 1;
        acc.hoop += self.hoop;
    }
}

/// A real particle's sums over its pairs, turned into its [`Rates`] at the end.
#[derive(Debug, Clone, Copy)]
struct Sums<const D: usize> {
    dv: [f64; D],
    /// `sum_j 2 m_j S_ij p* (u_i - u*) |grad W|`
    de: f64,
    /// `sum_j 2 m_j S_ij (u_i - u*) |grad W|`
    rho: f64,
    /// `sum_j (m_j/rho_j) (u_i - u_j) |grad W|`
    div: f64,
    mu_max: f64,
    vrel2: f64,
    pairs: u32,
    /// Quasi-1D only: `sum_j m_j (1/2) 2 S_ij |grad W| p* u* (A_i - A_j)`, with the shell
    /// measures `A` up to their constant ([`GeoFactors::area`]).
    hoop: f64,
    /// The ghosts' pushes by face ([`Rates::mirror_dv`]).
    mirror: [[f64; D]; 2],
}

impl<const D: usize> Default for Sums<D> {
    fn default() -> Self {
        Sums {
            dv: [0.0; D],
            de: 0.0,
            rho: 0.0,
            div: 0.0,
            mu_max: 0.0,
            vrel2: 0.0,
            pairs: 0,
            hoop: 0.0,
            mirror: [[0.0; D]; 2],
        }
    }
}

impl<const D: usize> Sums<D> {
    /// Adds the pair `t` with the partner's mass `m` and planar volume `vol = m/rho`;
    /// `side` is 1 for the particle the terms were computed from (`i`), -1 for its
    /// partner (`j`).
    #[inline(always)]
    fn add(&mut self, t: &PairTerms<D>, m: f64, vol: f64, side: f64) {
        let w = m * t.w;
        let f = w * t.ps;
        // the axis from the particle to its partner is `side e`
        for k in 0..D {
            self.dv[k] -= side * f * t.e[k];
        }
        let du = if side > 0.0 { t.di } else { t.dj };
        self.de += f * du;
        self.rho += w * du;
        self.div += vol * t.gw * t.approach;
        if t.approach > self.mu_max {
            self.mu_max = t.approach;
        }
        if t.v2 > self.vrel2 {
            self.vrel2 = t.v2;
        }
        self.pairs += 1;
    }

    /// The rates of real particle `i` from its sums.
    fn rates(&self, i: usize, p: &Particles<D>, geo: Option<&GeoFactors>) -> Rates<D> {
        let rhoi = p.rho[i] * geo.map_or(1.0, |g| g.g[i]);
        let mut acc = Rates::<D> {
            dv: self.dv,
            de: self.de,
            v_rel_max: self.vrel2.sqrt(),
            mu_max: self.mu_max,
            divv: -self.div,
            drho: rhoi * rhoi * self.rho,
            dln_rho_planar: rhoi * self.rho,
            pairs: self.pairs,
            mirror_dv: self.mirror,
        };
        if let Some(g) = geo {
            // geometric source terms (docs/equations.md)
            let hoop = self.hoop * g.hoop_weight(i, p.x[i][0]);
            g.add_sources(i, p, &mut acc, Some(hoop));
        }
        acc
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::engine::neighbors::Grid;
    use crate::engine::particles::Seed;
    use crate::exact::riemann::{Primitive, RiemannProblem};
    use crate::vector::{dot, sub};

    /// The acoustic state of two equal states is that state; swapping the sides mirrors it;
    /// for a weak wave it is the exact Riemann solution to second order in the amplitude.
    #[test]
    fn acoustic_star_is_the_linearised_riemann_solution() {
        let (p, u) = acoustic_star(2e5, 3.0, (1.2, 400.0), 2e5, 3.0, (1.2, 400.0), 1.5);
        assert!((p - 2e5).abs() < 1e-9 && (u - 3.0).abs() < 1e-12);
        let l = (1e9, 10.0, (1000.0, 1500.0));
        let r = (1e5, -5.0, (1.0, 374.0));
        let (p1, u1) = acoustic_star(l.0, l.1, l.2, r.0, r.1, r.2, 1.2);
        let (p2, u2) = acoustic_star(r.0, -r.1, r.2, l.0, -l.1, l.2, 1.2);
        assert!((p1 - p2).abs() < 1e-9 * p1.abs() && (u1 + u2).abs() < 1e-9 * u1.abs());
        // weak waves in an ideal gas (gamma 1.4): amplitude eps, error O(eps^2)
        for eps in [1e-2, 1e-3] {
            let (rl, pl, rr, pr) = (1.0, 1e5 * (1.0 + eps), 1.0 / (1.0 + eps), 1e5);
            let (ul, ur) = (10.0 * eps, -20.0 * eps);
            let c = |rho: f64, p: f64| (1.4 * p / rho).sqrt();
            let exact =
                RiemannProblem::new(Primitive::new(rl, ul, pl), Primitive::new(rr, ur, pr), 1.4)
                    .solve()
                    .unwrap();
            // no shock impedance: the linearised solver itself
            let (ps, us) = acoustic_star(pl, ul, (rl, c(rl, pl)), pr, ur, (rr, c(rr, pr)), 0.0);
            let dp = (ps - exact.p_star()).abs() / (pl - pr);
            let du = (us - exact.u_star()).abs() / c(1.0, 1e5);
            assert!(
                dp < 2.0 * eps && du < eps * eps,
                "eps {eps}: dp {dp}, du {du}"
            );
        }
    }

    /// The limiters: zero at an extremum, the common slope where both agree, bounded by
    /// twice the smaller one.
    #[test]
    fn limiters_are_tvd() {
        for l in [Limiter::Minmod, Limiter::VanLeer] {
            assert_eq!(limit(1.0, -2.0, l), 0.0);
            assert!((limit(0.7, 0.7, l) - 0.7).abs() < 1e-15);
            for (a, b) in [(1.0, 3.0), (-0.2, -5.0), (4.0, 0.5)] {
                let s: f64 = limit(a, b, l);
                assert!(s * a > 0.0 && s.abs() <= 2.0 * a.abs().min(b.abs()) + 1e-15);
            }
        }
        assert_eq!(limit(1.0, 1.0, Limiter::None), 0.0);
    }

    fn random_particles(n: usize, seed: u64) -> Particles<3> {
        let mut rnd = super::super::tests::uniform(seed);
        let mut seeds = Vec::new();
        for _ in 0..n {
            let heavy = rnd() < 0.3;
            seeds.push(Seed::<3> {
                x: [rnd(), rnd(), rnd()],
                v: [rnd() - 0.5, rnd() - 0.5, rnd() - 0.5],
                m: if heavy { 1000.0 } else { 1.0 } * (0.5 + rnd()),
                rho: if heavy { 1000.0 } else { 1.0 } * (1.0 + rnd()),
                e: 1.0 + rnd(),
                h: 0.1 + 0.1 * rnd(),
                mat: heavy as u16,
                t_burn: f64::INFINITY,
            });
        }
        let mut p = Particles::from_seeds(&seeds, &[]);
        for i in 0..p.len() {
            // the liquid (material 1) also under tension
            p.p[i] = if p.mat[i] == 1 { rnd() - 0.3 } else { rnd() };
            p.c[i] = 1.0 + rnd();
        }
        p
    }

    /// Total momentum and total energy rates vanish for a random two-material state of
    /// 1000:1 masses and densities (interface state shared by both particles of a pair), with
    /// every limiter and with the liquid under tension.
    #[test]
    fn pair_terms_conserve_momentum_and_energy() {
        let p = random_particles(300, 777);
        for_each_limiter(&p, |limiter, _, out| {
            let mut tot = [0.0; 3];
            let (mut scale, mut power, mut pscale) = (0.0, 0.0, 0.0);
            for i in 0..p.n_real {
                for k in 0..3 {
                    tot[k] += p.m[i] * out[i].dv[k];
                    scale += (p.m[i] * out[i].dv[k]).abs();
                }
                let w = p.m[i] * (dot(&p.v[i], &out[i].dv) + out[i].de);
                power += w;
                pscale += w.abs() + (p.m[i] * out[i].de).abs();
            }
            assert!(tot.iter().all(|t| t.abs() < 1e-12 * scale), "{tot:?}");
            assert!(
                power.abs() < 1e-12 * pscale,
                "{limiter:?}: energy rate {power}"
            );
        });
    }

    /// Quasi-1D spherical symmetry: the total energy rate `sum_i M_i (v_i Dv_i/Dt +
    /// De_i/Dt)` with the true masses `M_i = m_i r0_i^2` (up to `4 pi`) vanishes for a random
    /// two-material state away from the axis, every limiter: the energy source in its pair
    /// form cancels the pair terms' residual (docs/equations.md section 8; with the
    /// per-particle source `-n p v/(rho r)` it does not).
    #[test]
    fn quasi_1d_pair_terms_conserve_energy() {
        let mut rnd = super::super::tests::uniform(31);
        let seeds: Vec<Seed<1>> = (0..200)
            .map(|_| {
                let heavy = rnd() < 0.3;
                Seed::<1> {
                    x: [0.5 + rnd()],
                    v: [rnd() - 0.5],
                    m: if heavy { 1000.0 } else { 1.0 } * (0.5 + rnd()) * 0.005,
                    rho: if heavy { 1000.0 } else { 1.0 } * (1.0 + rnd()),
                    e: 1.0 + rnd(),
                    h: 0.01 + 0.01 * rnd(),
                    mat: heavy as u16,
                    t_burn: f64::INFINITY,
                }
            })
            .collect();
        let mut p = Particles::from_seeds(&seeds, &[]);
        for i in 0..p.len() {
            p.p[i] = rnd();
            p.c[i] = 1.0 + rnd();
        }
        // initial radii within 10 % of the current ones
        let r0: Vec<f64> = p.x.iter().map(|x| x[0] * (0.9 + 0.2 * rnd())).collect();
        let g: Vec<f64> =
            p.x.iter()
                .zip(&r0)
                .map(|(x, r)| (x[0] / r).powi(2))
                .collect();
        let geo = GeoFactors { n: 2.0, g: &g };
        let nl = neighbours(&p, 2.0 * p.h.iter().cloned().fold(0.0, f64::max));
        for limiter in LIMITERS {
            let prm = params_with(limiter);
            let mut out = Vec::new();
            compute_rates(&p, &nl, &prm, Some(&geo), &[], &mut Vec::new(), &mut out);
            let (mut power, mut scale) = (0.0, 0.0);
            for i in 0..p.n_real {
                let big_m = p.m[i] * r0[i] * r0[i];
                let (kin, int) = (big_m * p.v[i][0] * out[i].dv[0], big_m * out[i].de);
                power += kin + int;
                scale += kin.abs() + int.abs();
            }
            assert!(scale > 0.0);
            assert!(
                power.abs() < 1e-12 * scale,
                "{limiter:?}: energy rate {power} (scale {scale})"
            );
        }
    }

    /// The second law per pair, within [`COOLING_TOLERANCE`]: no pair makes a particle
    /// work at a pressure beyond `(1 +- kappa)` of its own (`(p* - p_i)(u_i - u*) >= -kappa
    /// |p_i (u_i - u*)|`, both sides), for a random two-material state of 1000:1 masses with
    /// every limiter (the reconstructed states are second order and would break it; the
    /// fallback of `heats_both` keeps it), and some pairs do use the tolerance.
    #[test]
    fn no_pair_cools_a_particle_beyond_the_tolerance() {
        let p = random_particles(300, 4242);
        let nl = neighbours(&p, 2.0 * p.h.iter().cloned().fold(0.0, f64::max));
        let mut failed_strict = 0;
        for limiter in LIMITERS {
            let prm = params_with(limiter);
            let mut buf = Vec::new();
            let mut geo = Vec::new();
            let (rec, grads) = prepare(&p, &nl, &prm, None, &[], &mut buf, &mut geo);
            // the blocks' pairs one after the other: the order of for_each_pair
            let geo = geo.concat();
            let s = stride(3);
            let mut k = 0;
            for_each_pair(&nl, p.n_real, |i, j, _| {
                let pg = &geo[k];
                k += 1;
                let Some(t) = pair_terms::<3>(i, j, pg, rec, grads, &prm) else {
                    return;
                };
                let (pi, pj) = (rec[i * s + 2 * 3 + P], rec[j * s + 2 * 3 + P]);
                // each side's heating beyond its isentrope on this pair, and the bound
                for (own, du) in [(pi, t.di), (pj, t.dj)] {
                    let heat = (t.ps - own) * du;
                    let bound = -COOLING_TOLERANCE * (own * du).abs();
                    let tol = 1e-12 * (t.ps * du).abs();
                    assert!(
                        heat >= bound - tol,
                        "{limiter:?}, pair {i} {j}: heating {heat} below {bound}"
                    );
                    if heat < -tol {
                        failed_strict += 1;
                    }
                }
                if limiter == Limiter::None {
                    // the first-order state heats both sides
                    assert!(t.ps.is_finite());
                }
            });
        }
        // the tolerance is used: some reconstructed pairs cool a side a little
        assert!(failed_strict > 0, "no pair cools a side at all");
    }

    const LIMITERS: [Limiter; 3] = [Limiter::None, Limiter::Minmod, Limiter::VanLeer];

    /// The Riemann scheme with `limiter`, material 0 a gas.
    fn params_with(limiter: Limiter) -> SchemeParams {
        SchemeParams {
            kind: super::super::SchemeKind::Riemann,
            limiter,
            gas_mask: 0b01,
            ..Default::default()
        }
    }

    /// The Riemann rates of `p` (material 0 a gas) with each limiter, handed to `check`.
    fn for_each_limiter(
        p: &Particles<3>,
        mut check: impl FnMut(Limiter, &SchemeParams, &[Rates<3>]),
    ) {
        let nl = neighbours(p, 2.0 * p.h.iter().cloned().fold(0.0, f64::max));
        for limiter in LIMITERS {
            let prm = params_with(limiter);
            let mut out = Vec::new();
            compute_rates(p, &nl, &prm, None, &[], &mut Vec::new(), &mut out);
            check(limiter, &prm, &out);
        }
    }

    /// The pair loops in blocks ([`blocked_pairs`]) give the same rates, bit for bit, on
    /// 1, 2 and 3 threads (1200 random particles: 5 blocks, pairs across every block
    /// boundary), and within 1e-12 those of the serial loop over the same pairs.
    #[test]
    fn blocked_pairs_do_not_depend_on_the_thread_count() {
        let p = random_particles(1200, 31);
        let nl = neighbours(&p, 2.0 * p.h.iter().cloned().fold(0.0, f64::max));
        let prm = params_with(Limiter::VanLeer);
        let run = |threads: usize| {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            let mut out = Vec::new();
            pool.install(|| compute_rates(&p, &nl, &prm, None, &[], &mut Vec::new(), &mut out));
            out
        };
        let bits = |r: &[Rates<3>]| -> Vec<u64> {
            r.iter()
                .flat_map(|x| [x.dv[0], x.dv[1], x.dv[2], x.de, x.drho].map(f64::to_bits))
                .collect()
        };
        let one = run(1);
        assert!(bits(&one) == bits(&run(2)) && bits(&one) == bits(&run(3)));
        // the serial loop: every pair from its lower index, in index order
        let mut buf = Vec::new();
        let mut geo = Vec::new();
        let (rec, grads) = prepare(&p, &nl, &prm, None, &[], &mut buf, &mut geo);
        let geo = geo.concat();
        let mut sums = vec![Sums::<3>::default(); p.n_real];
        let mut k = 0;
        let st = stride(3);
        for_each_pair(&nl, p.n_real, |i, j, _| {
            let pg = &geo[k];
            k += 1;
            if let Some(t) = pair_terms::<3>(i, j, pg, rec, grads, &prm) {
                let (vi, vj) = (rec[i * st + 6 + VOL], rec[j * st + 6 + VOL]);
                sums[i].add(&t, p.m[j], vj, 1.0);
                sums[j].add(&t, p.m[i], vi, -1.0);
            }
        });
        let scale = one.iter().map(|r| r.de.abs()).fold(0.0, f64::max);
        for (i, s) in sums.iter().enumerate() {
            let want = s.rates(i, &p, None);
            assert!((want.de - one[i].de).abs() <= 1e-12 * scale, "particle {i}");
        }
    }

    /// The gradients of a linear field (`p = p0 + a . x`, `v = B x`), visited once per pair
    /// and given to both particles, equal the per-particle sums over each whole list
    /// computed here by brute force: `(M + lambda I)^-1 M a` with the kernel's moment matrix
    /// `M` over the particle's own material (exact, `a`, where `lambda` is zero), for a
    /// random two-material cloud of 1000:1 masses and densities.
    #[test]
    fn gradients_visited_once_equal_the_brute_force_sums_on_a_linear_field() {
        let mut p = random_particles(300, 99);
        let a = [3.0, -2.0, 0.5];
        let b = [[0.1, 0.2, -0.3], [0.0, -0.4, 0.7], [0.25, 0.5, 0.0]];
        for k in 0..p.len() {
            p.p[k] = 10.0 + dot(&a, &p.x[k]);
            p.v[k] = std::array::from_fn(|r| dot(&b[r], &p.x[k]));
        }
        let nl = neighbours(&p, 2.0 * p.h.iter().cloned().fold(0.0, f64::max));
        let prm = SchemeParams {
            gas_mask: 0b01,
            ..Default::default()
        };
        let mut buf = Vec::new();
        let (_, grads) = prepare(&p, &nl, &prm, None, &[], &mut buf, &mut Vec::new());
        let gs = grad_stride(3);
        let mut checked = 0;
        for i in 0..p.n_real {
            let mut m = [[0.0; 3]; 3];
            for &j in nl.of(i) {
                let j = j as usize;
                if p.mat[j] != p.mat[i] {
                    continue;
                }
                let dx: [f64; 3] = std::array::from_fn(|k| p.x[i][k] - p.x[j][k]);
                let r = dot(&dx, &dx).sqrt();
                // the pair loop's kernel gradient (its core checked in rates.rs)
                let (hi, hj) = (p.h[i], p.h[j]);
                let g = grad_pair_core::<3>(r, 1.0 / r, (hi, 1.0 / hi), (hj, 1.0 / hj));
                let vol = p.m[j] / p.rho[j];
                for k in 0..3 {
                    for l in 0..3 {
                        m[k][l] -= vol * g * dx[k] * dx[l];
                    }
                }
            }
            let mut reg = m;
            for (k, row) in reg.iter_mut().enumerate() {
                row[k] += GRADIENT_REGULARISATION;
            }
            let Some(inv) = invert(reg) else { continue };
            // the expected gradient of any linear f with gradient c: (M + lambda I)^-1 M c
            let expect = |c: [f64; 3]| -> [f64; 3] {
                let mc: [f64; 3] = std::array::from_fn(|k| dot(&m[k], &c));
                std::array::from_fn(|k| dot(&inv[k], &mc))
            };
            let got = &grads[i * gs..][..gs];
            let mut pairs = vec![(expect(a), &got[..3])];
            for (row, br) in b.iter().enumerate() {
                pairs.push((expect(*br), &got[3 + 3 * row..6 + 3 * row]));
            }
            for (want, got) in pairs {
                let scale = want.iter().map(|x| x.abs()).fold(1e-3, f64::max);
                for k in 0..3 {
                    assert!(
                        (got[k] - want[k]).abs() <= 1e-9 * scale,
                        "particle {i}: {got:?} vs {want:?}"
                    );
                }
            }
            checked += 1;
        }
        assert!(checked > 200, "{checked} particles");
    }

    /// Each pair evaluated once and given to both particles equals every pair evaluated
    /// from both sides (a brute-force sum per particle over its whole list), with every
    /// limiter, on a random two-material state of 1000:1 masses and densities.
    #[test]
    fn pairs_evaluated_once_equal_pairs_evaluated_from_both_sides() {
        let p = random_particles(300, 4242);
        for_each_limiter(&p, |limiter, prm, out| {
            let nl = neighbours(&p, 2.0 * p.h.iter().cloned().fold(0.0, f64::max));
            let mut buf = Vec::new();
            let (rec, grads) = prepare(&p, &nl, prm, None, &[], &mut buf, &mut Vec::new());
            let mut checked = 0;
            for i in 0..p.n_real {
                let mut s = Sums::<3>::default();
                for &j in nl.of(i) {
                    let j = j as usize;
                    let st = stride(3);
                    let (ri, rj) = (&rec[i * st..(i + 1) * st], &rec[j * st..(j + 1) * st]);
                    let r = dot(&sub(&p.x[i], &p.x[j]), &sub(&p.x[i], &p.x[j])).sqrt();
                    let (pg, _) = pair_geo::<3>(ri, rj, r);
                    if let Some(t) = pair_terms::<3>(i, j, &pg, rec, grads, prm) {
                        s.add(&t, p.m[j], p.m[j] / p.rho[j], 1.0);
                    }
                }
                let want = s.rates(i, &p, None);
                let got = &out[i];
                let close = |a: f64, b: f64, scale: f64| (a - b).abs() <= 1e-9 * scale;
                let acc = want.dv.iter().map(|x| x.abs()).sum::<f64>();
                assert!(
                    (0..3).all(|k| close(got.dv[k], want.dv[k], acc))
                        && close(got.de, want.de, want.de.abs())
                        && close(got.drho, want.drho, want.drho.abs())
                        && close(got.divv, want.divv, want.divv.abs())
                        && got.pairs == want.pairs
                        && got.mu_max == want.mu_max,
                    "{limiter:?}, particle {i}: {got:?} vs {want:?}"
                );
                checked += want.pairs;
            }
            assert!(checked > 1000, "{checked} pairs");
        });
    }

    /// The neighbour lists of `p` with a grid of cell `cell`.
    fn neighbours<const D: usize>(p: &Particles<D>, cell: f64) -> NeighbourList {
        let grid = Grid::build(&p.x, cell);
        let mut nl = NeighbourList::default();
        nl.rebuild(&grid, &p.x, &p.h, p.n_real);
        nl
    }

    /// Particles of spacing `dx` at `x` with velocities `v`, at 1e5 Pa: material 1 where
    /// `heavy`, of density `rho_heavy`, material 0 at 1 kg/m^3; sound speeds `c[material]`.
    fn lattice<const D: usize>(
        x: &[[f64; D]],
        v: &[[f64; D]],
        heavy: impl Fn(usize) -> bool,
        rho_heavy: f64,
        dx: f64,
        c: [f64; 2],
    ) -> (Particles<D>, NeighbourList) {
        let seeds: Vec<Seed<D>> = (0..x.len())
            .map(|i| {
                let rho = if heavy(i) { rho_heavy } else { 1.0 };
                Seed::<D> {
                    x: x[i],
                    v: v[i],
                    m: rho * dx.powi(D as i32),
                    rho,
                    e: 1.0,
                    h: 1.3 * dx,
                    mat: heavy(i) as u16,
                    t_burn: f64::INFINITY,
                }
            })
            .collect();
        let mut p = Particles::from_seeds(&seeds, &[]);
        for i in 0..p.len() {
            p.p[i] = 1e5;
            p.c[i] = c[p.mat[i] as usize];
        }
        let nl = neighbours(&p, 2.6 * dx);
        (p, nl)
    }

    /// A products particle whose continuity density has collapsed (1e-6 of its own, as
    /// measured for one flung ahead of the products) among air on a 2D lattice: the air's
    /// density rates stay of the order of the intact state's (the weights take the kernel
    /// volume), where with the particles' own densities they grow a millionfold.
    #[test]
    fn a_collapsed_neighbour_does_not_drive_the_air() {
        let dx = 0.01;
        let mut rnd = super::super::tests::uniform(99);
        let x: Vec<[f64; 2]> = (0..15 * 15)
            .map(|k| [(k / 15) as f64 * dx, (k % 15) as f64 * dx])
            .collect();
        let v: Vec<[f64; 2]> = x
            .iter()
            .map(|_| [100.0 * (rnd() - 0.5), 100.0 * (rnd() - 0.5)])
            .collect();
        let heavy = 7 * 15 + 7;
        let (mut p, nl) = lattice(&x, &v, |i| i == heavy, 25.0, dx, [374.0, 300.0]);
        let prm = SchemeParams {
            kind: super::super::SchemeKind::Riemann,
            gas_mask: 0b11,
            ..Default::default()
        };
        let largest_air_rate = |p: &Particles<2>| {
            let mut out = Vec::new();
            compute_rates(p, &nl, &prm, None, &[], &mut Vec::new(), &mut out);
            (0..p.n_real)
                .filter(|&i| i != heavy)
                .map(|i| (out[i].drho / p.rho[i]).abs())
                .fold(0.0, f64::max)
        };
        let intact = largest_air_rate(&p);
        p.rho[heavy] *= 1e-6;
        let collapsed = largest_air_rate(&p);
        assert!(intact > 0.0);
        assert!(
            collapsed < 3.0 * intact,
            "air density rate {collapsed} 1/s against {intact} 1/s intact"
        );
    }

    /// A 1D lattice of equal spacing with a 1000:1 density jump at one pressure and at rest
    /// is an equilibrium: no acceleration, no density or energy change anywhere.
    #[test]
    fn contact_of_1000_to_1_at_one_pressure_is_an_equilibrium() {
        let dx = 0.01;
        let x: Vec<[f64; 1]> = (0..60).map(|i| [i as f64 * dx]).collect();
        let (p, nl) = lattice(&x, &[[2.0]; 60], |i| i < 30, 1000.0, dx, [374.0, 1500.0]);
        let prm = SchemeParams {
            kind: super::super::SchemeKind::Riemann,
            gas_mask: 0b01,
            ..Default::default()
        };
        let mut out = Vec::new();
        compute_rates(&p, &nl, &prm, None, &[], &mut Vec::new(), &mut out);
        // away from the open ends of the lattice
        for (i, r) in out.iter().enumerate().take(55).skip(5) {
            let a_scale = 1e5 / (p.rho[i] * dx);
            assert!(
                r.dv[0].abs() < 1e-12 * a_scale,
                "particle {i}: a = {}",
                r.dv[0]
            );
            assert!(
                r.drho.abs() < 1e-12 * p.rho[i] * 374.0 / dx,
                "drho {}",
                r.drho
            );
            assert!(
                r.de.abs() < 1e-12 * 1e5 / p.rho[i] * 374.0 / dx,
                "de {}",
                r.de
            );
        }
    }
}
