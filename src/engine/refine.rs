//! Volume-adaptive gas: a gas particle whose volume `V_i = m_i / rho_i` has grown beyond
//! `ratio` times its target volume (from the layout's spacing field [`SpacingField`], by
//! the rule [`Target`]), or that is far heavier than a neighbour of its own material
//! ([`heavier_than_neighbours`]), is replaced by `2^D` daughters (Feldman & Bonet 2007,
//! Int. J. Numer. Meth. Eng. 72; Vacondio et al. 2013, Comput. Methods Appl. Mech. Eng.
//! 256: the ideas, not their patterns). So a gas keeps the resolution of the layout as it
//! expands, and particles side by side keep similar volumes whatever their materials
//! (docs/chamber.md section 2, docs/multimaterial.md).
//!
//! The daughters sit at the centres of the `2^D` sub-cubes of the cube of volume `V_i`
//! around the parent, each with mass `m_i / 2^D`, the `h` of eq. (20) for that mass, and
//! the parent's velocity, density, specific internal energy and burn time. Dividing by a
//! power of two is exact in floating point, so mass, momentum, kinetic and internal energy
//! are conserved to the last bit of each product, and the centre of mass too unless a
//! boundary plane is nearer than the pattern allows (it is then shifted inside, [`split`]).

use crate::engine::boundary::{FaceKind, Plane};
use crate::engine::neighbors::NeighbourList;
use crate::engine::particles::{Particles, Seed};
use serde::{Deserialize, Serialize};

/// The spacing field of a graded layout, m: `spacing` up to the L-infinity radius `core`
/// (from the layout's corner `origin`), growing linearly to `outer_spacing` at `outer`, and
/// `outer_spacing` beyond. Its slope `(outer_spacing - spacing) / (outer - core)` is the
/// relative growth of a shell's width per shell, so that neighbouring shells differ in
/// width by the factor `1 + slope` at most. A uniform lattice is the field with
/// `spacing = outer_spacing`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SpacingField {
    pub spacing: f64,
    pub core: f64,
    pub outer: f64,
    pub outer_spacing: f64,
}

impl SpacingField {
    /// A uniform field of spacing `w`, m.
    pub fn uniform(w: f64) -> Self {
        SpacingField {
            spacing: w,
            core: 0.0,
            outer: 0.0,
            outer_spacing: w,
        }
    }

    /// The target spacing at L-infinity radius `r`, m.
    pub fn at(&self, r: f64) -> f64 {
        if r <= self.core || self.outer <= self.core {
            self.spacing
        } else if r >= self.outer {
            self.outer_spacing
        } else {
            self.spacing
                + (self.outer_spacing - self.spacing) * (r - self.core) / (self.outer - self.core)
        }
    }
}

/// Parameters of the volume-adaptive gas (case section `[refine]`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RefineParams {
    /// Split gas particles at all (default false; the chamber cases set it).
    pub split: bool,
    /// A gas particle splits when its volume exceeds `ratio` times the field's target
    /// volume where it sits (default 2: its daughters then start at half the target).
    pub ratio: f64,
    /// Splitting stops when the real particles would exceed this multiple of their initial
    /// number (a bound on the cost; reaching it is counted in `split_refused`).
    pub max_growth: f64,
    /// The target spacing, m, for a case without a graded layout (unset: the graded
    /// layout's field, else the spacing of its regions when they share one).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub spacing: Option<f64>,
    /// Where the field's own target applies ([`Target`]; default `interface`).
    pub target: Target,
}

/// Which gas is held at the field's spacing.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Target {
    /// Gas beside another material (a liquid, or the other gas) is held at the field's
    /// spacing `w(x)`; each hop of neighbours further from every interface doubles the
    /// target volume, up to the field's coarsest spacing (`outer_spacing`). So particles
    /// of unlike materials meet at one volume, and a gas coarsens smoothly (a factor 2 in
    /// volume per hop) inside itself, where it expands freely.
    #[default]
    Interface,
    /// Every gas particle is held at the field's `w(x)` where it sits.
    Field,
}

impl Default for RefineParams {
    fn default() -> Self {
        RefineParams {
            split: false,
            ratio: 2.0,
            max_growth: 8.0,
            spacing: None,
            target: Target::Interface,
        }
    }
}

/// Where the target volumes come from: the field and its corner, m.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Resolution {
    pub field: SpacingField,
    pub origin: Vec<f64>,
}

impl Resolution {
    /// The target volume `w^D` at `x`, m^D.
    pub fn target_volume<const D: usize>(&self, x: &[f64; D]) -> f64 {
        let r = (0..D)
            .map(|k| (x[k] - self.origin.get(k).copied().unwrap_or(0.0)).abs())
            .fold(0.0, f64::max);
        self.field.at(r).powi(D as i32)
    }
}

/// The number of neighbour hops of every real particle from the nearest interface,
/// capped at `cap`: 1 for a particle with a neighbour in `nb` of another material (a real
/// particle or a ghost; the fixed wall particles do not count), then one more per hop
/// through the real particles' lists (`cap` sweeps at most; a particle without a list
/// keeps `cap`).
pub fn interface_hops<const D: usize>(p: &Particles<D>, nb: &NeighbourList, cap: u32) -> Vec<u32> {
    let n = p.n_real;
    let mut hops: Vec<u32> = (0..n)
        .map(|i| {
            let beside = nb.listed(i)
                && nb.of(i).iter().any(|&j| {
                    let j = j as usize;
                    (j < n || j >= p.n_fixed_end) && p.mat[j] != p.mat[i]
                });
            if beside {
                1
            } else {
                cap
            }
        })
        .collect();
    for _ in 1..cap {
        let mut changed = false;
        for i in 0..n {
            if hops[i] <= 2 || !nb.listed(i) {
                continue;
            }
            let best = nb
                .of(i)
                .iter()
                .filter(|&&j| (j as usize) < n)
                .map(|&j| hops[j as usize])
                .min()
                .unwrap_or(cap);
            if best + 1 < hops[i] {
                hops[i] = best + 1;
                changed = true;
            }
        }
        if !changed {
            break;
        }
    }
    hops
}

/// Whether each real particle is more than `2^(D+1)` times heavier than a real neighbour
/// of its own material: more than one split's factor `2^D` (and the layout's variation
/// within a factor 2) apart. Such a particle is split whatever its volume
/// ([`candidates`]), so that one material never holds particles two generations apart
/// side by side: a heavy products particle among daughters 256 times lighter, compressed
/// and cold, kept 1.4e8 Pa in a settled chamber at 6e6 Pa.
pub fn heavier_than_neighbours<const D: usize>(p: &Particles<D>, nb: &NeighbourList) -> Vec<bool> {
    let n = p.n_real;
    let factor = f64::powi(2.0, D as i32 + 1);
    (0..n)
        .map(|i| {
            nb.listed(i)
                && nb.of(i).iter().any(|&j| {
                    let j = j as usize;
                    j < n && p.mat[j] == p.mat[i] && p.m[i] > factor * p.m[j]
                })
        })
        .collect()
}

/// The hops of [`interface_hops`] needed for the target volume `w^D 2^(hops - 1)` of a field
/// to reach its coarsest `outer_spacing^D` from its finest.
pub fn hop_cap(field: &SpacingField, d: usize) -> u32 {
    let r = (field.outer_spacing / field.spacing)
        .max(1.0)
        .powi(d as i32);
    r.log2().ceil().max(0.0) as u32 + 1
}

/// Real gas particles (`gas[mat]`) whose volume exceeds `ratio` times their target volume:
/// the field's `w(x)^D`, times `2^(hops[i] - 1)` when `hops` are given (the
/// [`Target::Interface`] rule: the field's own beside another material), at most the
/// field's coarsest `outer_spacing^D`; and, where `heavy` is given, those it marks
/// ([`heavier_than_neighbours`]).
pub fn candidates<const D: usize>(
    p: &Particles<D>,
    res: &Resolution,
    ratio: f64,
    gas: &[bool],
    hops: Option<&[u32]>,
    heavy: Option<&[bool]>,
) -> Vec<usize> {
    let coarse = res
        .field
        .outer_spacing
        .max(res.field.spacing)
        .powi(D as i32);
    (0..p.n_real)
        .filter(|&i| {
            if !gas.get(p.mat[i] as usize).copied().unwrap_or(false) {
                return false;
            }
            if heavy.is_some_and(|h| h[i]) {
                return true;
            }
            let mut target = res.target_volume(&p.x[i]);
            if let Some(h) = hops {
                target = (target * f64::powi(2.0, h[i].saturating_sub(1) as i32))
                    .min(coarse)
                    .max(target);
            }
            p.m[i] > ratio * target * p.rho[i]
        })
        .collect()
}

/// Splits the real particles `which` (see the module doc). The pattern's centre is kept at
/// least half the parent's cube side inside every plane (each daughter a quarter side,
/// half its spacing, as on a lattice beside a mirror plane), and inside walls by
/// `wall_margin` more (m; the range of the wall repulsion, which a daughter placed inside
/// it would feel as a kick). `n0`: the target neighbour count of eq. (20). Ghosts are
/// removed (the caller rebuilds them); the fixed
/// particles keep their place after the real ones; new particles get ids from `next_id`
/// on. Returns the number of particles added.
pub fn split<const D: usize>(
    p: &mut Particles<D>,
    which: &[usize],
    planes: &[Plane],
    wall_margin: f64,
    n0: usize,
    next_id: &mut u32,
) -> usize {
    if which.is_empty() {
        return 0;
    }
    let n_daughters = 1usize << D;
    let mut added: Vec<Seed<D>> = Vec::with_capacity(which.len() * (n_daughters - 1));
    for &i in which {
        let side = crate::physics::kernel::root_d(p.m[i] / p.rho[i], D);
        let q = 0.25 * side;
        let mut c = p.x[i];
        for pl in planes {
            let k = pl.axis;
            let wall = matches!(pl.kind, FaceKind::Wall | FaceKind::NoSlip);
            let depth = 2.0 * q + if wall { wall_margin } else { 0.0 };
            // a lattice cell beside the plane (depth = 2q up to round-off) stays put
            if pl.depth(c[k]) < depth * (1.0 - 1e-9) {
                c[k] = if pl.upper {
                    pl.pos - depth
                } else {
                    pl.pos + depth
                };
            }
        }
        let m = p.m[i] / n_daughters as f64;
        let h = crate::physics::kernel::initial_h(D, n0, m, p.rho[i]);
        for d in 0..n_daughters {
            let mut x = c;
            for (k, xk) in x.iter_mut().enumerate() {
                *xk += if d >> k & 1 == 1 { q } else { -q };
            }
            if d == 0 {
                p.x[i] = x;
                p.m[i] = m;
                p.h[i] = h;
            } else {
                added.push(Seed {
                    x,
                    v: p.v[i],
                    m,
                    rho: p.rho[i],
                    e: p.e[i],
                    h,
                    mat: p.mat[i],
                    t_burn: p.t_burn[i],
                });
            }
        }
    }
    p.insert_real(&added, next_id);
    added.len()
}

#[cfg(test)]
mod tests;
