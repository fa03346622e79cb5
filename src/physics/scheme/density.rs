//! The density estimators that are kernel sums over the positions (the continuity density
//! is a rate of the pair loops): the same-material summation density, eq. (9), the number
//! density and the Riemann scheme's floor. Which of them runs when is decided by
//! [`DensityPlan`].

use super::pair_w;
#[cfg(doc)]
use super::{DensityMode, SchemeParams};
use crate::engine::neighbors::NeighbourList;
use crate::engine::particles::Particles;
use crate::physics::kernel;
use rayon::prelude::*;

/// Summation density over neighbours of the same material, eq. (9) with `f = rho`,
/// self term included: `rho_i = sum_j m_j (W(r_ij, h_i) + W(r_ij, h_j))/2`. Writes real
/// particles only.
pub fn summation_density<const D: usize>(p: &mut Particles<D>, nl: &NeighbourList) {
    let n = p.n_real;
    let pr: &Particles<D> = p;
    let rho: Vec<f64> = (0..n)
        .into_par_iter()
        .with_min_len(128)
        .map(|i| {
            if !nl.listed(i) {
                return pr.rho[i];
            }
            same_material_sum(pr, nl, i)
        })
        .collect();
    p.rho[..n].copy_from_slice(&rho);
}

/// `sum_j m_j W_ij` over particle `i` itself and its neighbours of the same material.
#[inline]
fn same_material_sum<const D: usize>(p: &Particles<D>, nl: &NeighbourList, i: usize) -> f64 {
    let (hi, mi) = (p.h[i], p.mat[i]);
    let mut num = p.m[i] * kernel::w::<D>(0.0, hi);
    for (&j, &r) in nl.of(i).iter().zip(nl.dist_of(i)) {
        let j = j as usize;
        if p.mat[j] == mi {
            num += p.m[j] * pair_w::<D>(r, hi, p.h[j]);
        }
    }
    num
}

/// Number density, `rho_i = m_i sum_j W_ij` over particle `i` itself and all its
/// neighbours (every material, ghosts included) with the symmetrised kernel (see
/// [`DensityMode::GasNumber`]). Writes real particles only.
pub fn number_density<const D: usize>(p: &mut Particles<D>, nl: &NeighbourList) {
    let n = p.n_real;
    let pr: &Particles<D> = p;
    let rho: Vec<f64> = (0..n)
        .into_par_iter()
        .with_min_len(128)
        .map(|i| {
            if nl.listed(i) {
                number_density_of(pr, nl, i)
            } else {
                pr.rho[i]
            }
        })
        .collect();
    p.rho[..n].copy_from_slice(&rho);
}

/// `m_i sum_j W_ij` over particle `i` itself and all its neighbours.
#[inline]
pub(super) fn number_density_of<const D: usize>(
    p: &Particles<D>,
    nl: &NeighbourList,
    i: usize,
) -> f64 {
    let hi = p.h[i];
    let mut sum = kernel::w::<D>(0.0, hi);
    for (&j, &r) in nl.of(i).iter().zip(nl.dist_of(i)) {
        sum += pair_w::<D>(r, hi, p.h[j as usize]);
    }
    p.m[i] * sum
}

/// The density a mass-matched gas particle takes outright: its number density, which gives
/// every particle in the kernel the same volume, or, with `mass_weighted` (a run that
/// splits gas particles, [`DensityMaterials::mass_weighted`]) and among neighbours of its
/// own material only, the summation density, eq. (9), `sum_j m_j W_ij`, which weighs each
/// neighbour by its mass and so gives the density whatever the masses. After a split the
/// daughters (`2^d` times lighter) sit beside their parent's peers: on the number density
/// the daughters took 0.55-0.96 of their parent's density and the peers more than theirs,
/// and the transient that followed gained energy in the time integration (`sedov2d` with
/// splitting: +0.77 % against +0.044 % with the summation). Without splitting the rule is
/// not applied: on the paper's chamber grid it moved the long suite's marginal chamber
/// checks (one stray gas particle behind the gap and the 1.8 shield at 40 x 40).
fn gas_density_of<const D: usize>(
    p: &Particles<D>,
    nl: &NeighbourList,
    i: usize,
    mass_weighted: bool,
) -> f64 {
    let mi = p.mat[i];
    if mass_weighted && nl.of(i).iter().all(|&j| p.mat[j as usize] == mi) {
        same_material_sum(p, nl, i)
    } else {
        number_density_of(p, nl, i)
    }
}

/// A gas particle of the Riemann scheme takes its number density (with `density =
/// "gas_number"`) only where every neighbour is a gas, none is more than this factor
/// lighter than it, and none is more than this factor heavier while taking less than half
/// its volume (a denser material at a finer spacing); elsewhere it keeps the continuity
/// density with the floor of [`floor_targets`]. The number density gives every particle
/// in the kernel the same volume: among particles of equal mass it is the summation
/// density, eq. (9), which tiles the space, but across a jump in mass it misjudges:
/// - a products particle 1000 times heavier than the air around it needs hundreds of air
///   volumes; on the number density it got one, and its energy, integrated with the
///   Riemann rates, drained to zero (the light air beside it keeps the number density:
///   its volume is the spacing);
/// - air at 1 kg/m^3 beside products 25 times heavier at half its spacing (a static
///   mixture at one pressure) went 22 % above the common pressure;
/// - a products particle of the contact shield (1.6 times the water's mass) on its number
///   density lost 60 % of its energy in 5 us, far more than its expansion's work: a gas
///   particle beside a liquid keeps its continuity density.
///
/// Measured in docs/multimaterial.md section 7. A factor 4 lets the daughters of a split
/// (a quarter of the parent's mass in 2D) sit beside their parents' peers.
pub const MASS_MATCH: f64 = 4.0;

/// Whether real particle `i` (of a material marked in `number`, a gas) is to take its
/// number density (see [`MASS_MATCH`]): every neighbour is of a marked material, none is
/// more than [`MASS_MATCH`] times lighter, and none is more than [`MASS_MATCH`] times
/// heavier with less than half of particle `i`'s volume `m/rho`.
fn mass_matched<const D: usize>(
    p: &Particles<D>,
    nl: &NeighbourList,
    i: usize,
    number: &[bool],
) -> bool {
    let (mi, vi) = (p.m[i], p.m[i] / p.rho[i]);
    nl.of(i).iter().all(|&j| {
        let j = j as usize;
        let mj = p.m[j];
        let heavy_and_fine = mj > MASS_MATCH * mi && 2.0 * mj / p.rho[j] < vi;
        number.get(p.mat[j] as usize).copied().unwrap_or(false)
            && mi <= MASS_MATCH * mj
            && !heavy_and_fine
    })
}

/// The floor of [`DensityPlan::Floor`] for every real particle: where all of its
/// neighbours are of its own material, its summation density (eq. (9) over them; in
/// quasi-1D geometry the planar sum divided by the factor `g`), capped at `cap[material]`;
/// at a material interface none (0). Returned as `(floor, false)` for [`apply_floor`]
/// (a floor only). At an interface the summation misjudges the density (the kernel sees
/// part of the particle's material only, and `h`, set by the neighbour count over every
/// material, can be far below the particle's own spacing, so that the self term inflates
/// it: on the water-air tube the water particle at the contact was lifted from 806 to
/// 839 kg/m^3 and the first air particles to 2-3 times the contact pressure).
/// With `number` (the Riemann scheme's `gas_number`): a gas particle whose neighbours
/// match it ([`MASS_MATCH`]) takes its number density outright, `(rho, true)`; any other
/// gas particle gets the floor also at an interface (without it the products of the
/// 50 x 50 chamber with `chamber.charge_refine = 8` over-expanded: the particle volumes
/// summed to 0.407 m^2 at 2 ms for the quarter chamber's 0.25, against 0.274 with it).
pub fn floor_targets<const D: usize>(
    p: &Particles<D>,
    nl: &NeighbourList,
    cap: &[f64],
    number: &[bool],
    geo: Option<&[f64]>,
    mass_weighted: bool,
) -> Vec<(f64, bool)> {
    (0..p.n_real)
        .into_par_iter()
        .with_min_len(128)
        .map(|i| {
            if !nl.listed(i) {
                return (0.0, false);
            }
            let g = geo.map_or(1.0, |g| g[i]);
            let mi = p.mat[i];
            let gas = number.get(mi as usize).copied().unwrap_or(false);
            if gas && mass_matched(p, nl, i, number) {
                return (gas_density_of(p, nl, i, mass_weighted) / g, true);
            }
            if !gas && nl.of(i).iter().any(|&j| p.mat[j as usize] != mi) {
                return (0.0, false);
            }
            let sum = same_material_sum(p, nl, i) / g;
            let c = cap.get(mi as usize).copied().unwrap_or(f64::INFINITY);
            (sum.min(c), false)
        })
        .collect()
}

/// Applies the targets of [`floor_targets`]: a density taken outright where the target
/// says so, else at least the floor (a zero or NaN floor changes nothing). Returns how
/// many densities were changed.
pub fn apply_floor(rho: &mut [f64], targets: &[(f64, bool)]) -> usize {
    let mut count = 0;
    for (r, &(sum, interior)) in rho.iter_mut().zip(targets) {
        if interior || sum > *r {
            *r = sum;
            count += 1;
        }
    }
    count
}

/// How the density is updated in one evaluation and the closing kick of its step, as
/// decided by [`super::SchemeParams::density_plan`]; the time loop follows it.
/// What the density plans need of each material: whether it is a gas, and its
/// reference density.
#[derive(Debug, Clone, Copy)]
pub struct DensityMaterials<'a> {
    pub gas: &'a [bool],
    pub rho0: &'a [Option<f64>],
    /// Neighbours of one material may differ in mass by `2^d` (the run splits gas
    /// particles): a gas among its own material takes the summation density
    /// ([`gas_density_of`]).
    pub mass_weighted: bool,
}

impl DensityMaterials<'_> {
    /// The materials that take their number density: the gases where `gas_number`, else
    /// none.
    fn number(&self, gas_number: bool) -> Vec<bool> {
        self.gas.iter().map(|&g| gas_number && g).collect()
    }

    /// The cap of each material's density floor: its reference density for a liquid or a
    /// solid (infinite when unknown), none for a gas.
    fn caps(&self) -> Vec<f64> {
        self.gas
            .iter()
            .zip(self.rho0)
            .map(|(&g, r)| {
                if g {
                    f64::INFINITY
                } else {
                    r.unwrap_or(f64::INFINITY)
                }
            })
            .collect()
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DensityPlan {
    /// Integrated by the continuity equation, eq. (17a), only.
    Continuity,
    /// The same-material summation density, eq. (9) ([`summation_density`]), not
    /// integrated in time: it is computed at every evaluation (also within the
    /// density-based smoothing-length iteration) and the closing kick keeps it.
    Sum,
    /// The Riemann scheme's density: the continuity density, never below the summation
    /// density over the particle's own material where all of its neighbours are of that
    /// material (`floor_targets`; for a liquid capped at its reference density). The
    /// floor catches the integrated density where it has drifted below what the particles'
    /// spacing says, which happens in the strong expansion of detonation products: there
    /// pairs of particles ran to zero density (1e-9 kg/m^3) within a few steps while their
    /// neighbours kept 1-10 kg/m^3, and the step collapsed (docs/multimaterial.md).
    /// With `gas_number` a gas particle among gas neighbours of alike mass takes its number
    /// density outright ([`MASS_MATCH`]).
    Floor { gas_number: bool },
}

impl DensityPlan {
    /// Whether the closing kick integrates the density by its rate (false for a kernel
    /// sum, which `evaluate` has just computed at the new positions and must not be
    /// overwritten).
    pub fn integrated(self) -> bool {
        !self.is_sum()
    }

    /// Whether the density is a kernel sum of the positions (the density-based smoothing
    /// length then iterates `rho(h) -> h(rho)`).
    pub fn is_sum(self) -> bool {
        matches!(self, DensityPlan::Sum)
    }

    /// Whether the closing kick is followed by the floor ([`apply_floor`] with the targets
    /// of the evaluation), so that it does not undo it.
    pub fn bounds_after_kick(self) -> bool {
        matches!(self, DensityPlan::Floor { .. })
    }

    /// The kernel-sum density of this plan at the current positions (real particles; the
    /// neighbour lists built). The floor's targets are written into `targets`; a material
    /// is a gas where `mats.gas[mat]`, and a liquid or solid gets its reference density
    /// `mats.rho0[mat]` (infinite when unknown) as the cap of its floor; `geo` holds the
    /// quasi-1D factors `g` (planar density `g rho`) where the geometry is not planar.
    /// Returns `None` when the plan computes no density here (the state is unchanged), else
    /// how many densities the floor changed (0 for the summation).
    pub fn apply<const D: usize>(
        self,
        p: &mut Particles<D>,
        nl: &NeighbourList,
        mats: DensityMaterials,
        targets: &mut Vec<(f64, bool)>,
        geo: Option<&[f64]>,
    ) -> Option<usize> {
        match self {
            DensityPlan::Continuity => None,
            DensityPlan::Floor { gas_number } => {
                let number = mats.number(gas_number);
                *targets = floor_targets(p, nl, &mats.caps(), &number, geo, mats.mass_weighted);
                let n = p.n_real;
                Some(apply_floor(&mut p.rho[..n], targets))
            }
            DensityPlan::Sum => {
                summation_density(p, nl);
                Some(0)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::engine::neighbors::Grid;
    use crate::engine::particles::Seed;

    /// The Riemann scheme's gas number density ([`MASS_MATCH`]) on a 2D lattice of light
    /// gas (material 0) holding two 4 x 4 blocks of a gas 25 times heavier (material 1),
    /// one of the light gas's volume and one of a quarter of it (a denser gas), beside a
    /// liquid strip (material 2), checked against a brute-force kernel sum over every
    /// particle: a gas particle with only gas neighbours, none much lighter and none much
    /// heavier and finer, takes `m_i sum_j W_ij` outright; the others keep their density
    /// (no outright target), and so does the liquid. The light gas beside the first block
    /// takes the number density, beside the second it does not.
    #[test]
    fn number_density_only_among_gas_of_alike_mass() {
        let (n, dx, h) = (16usize, 0.01, 0.013);
        let mat_of = |ix: usize, iy: usize| {
            if ix < 2 {
                2u16
            } else if (7..11).contains(&ix) && ((2..6).contains(&iy) || (10..14).contains(&iy)) {
                1
            } else {
                0
            }
        };
        let mut seeds = Vec::new();
        for iy in 0..n {
            for ix in 0..n {
                let mat = mat_of(ix, iy);
                let rho = [1.0, 25.0, 1000.0][mat as usize];
                // the second block's continuity density four times its lattice density
                let fine = if mat == 1 && iy >= 10 { 4.0 } else { 1.0 };
                seeds.push(Seed::<2> {
                    x: [(ix as f64 + 0.5) * dx, (iy as f64 + 0.5) * dx],
                    v: [0.0; 2],
                    m: rho * dx * dx,
                    // the continuity densities, off the kernel sum, so that a kept one shows
                    rho: 0.9 * fine * rho,
                    e: 1.0,
                    h,
                    mat,
                    t_burn: f64::INFINITY,
                });
            }
        }
        let p = Particles::from_seeds(&seeds, &[]);
        let mut nl = NeighbourList::default();
        nl.rebuild(&Grid::build(&p.x, 2.0 * h), &p.x, &p.h, p.n_real);
        let number = [true, true, false];
        let cap = [f64::INFINITY, f64::INFINITY, 1000.0];
        let targets = floor_targets(&p, &nl, &cap, &number, None, false);
        let (mut outright, mut kept) = (0, 0);
        for i in 0..p.n_real {
            let near: Vec<usize> = (0..p.n_real)
                .filter(|&j| {
                    j != i
                        && crate::vector::norm2(&crate::vector::sub(&p.x[i], &p.x[j])).sqrt()
                            < kernel::SUPPORT * h
                })
                .collect();
            let vol = |k: usize| p.m[k] / p.rho[k];
            let alike = p.mat[i] != 2
                && near.iter().all(|&j| {
                    let heavy_fine = p.m[j] > MASS_MATCH * p.m[i] && 2.0 * vol(j) < vol(i);
                    p.mat[j] != 2 && p.m[i] <= MASS_MATCH * p.m[j] && !heavy_fine
                });
            let (target, out) = targets[i];
            if alike {
                let sum: f64 = near
                    .iter()
                    .map(|&j| {
                        let r = crate::vector::norm2(&crate::vector::sub(&p.x[i], &p.x[j])).sqrt();
                        kernel::w::<2>(r, h)
                    })
                    .sum::<f64>()
                    + kernel::w::<2>(0.0, h);
                let exact = p.m[i] * sum;
                assert!(
                    out && (target - exact).abs() < 1e-12 * exact,
                    "particle {i}: {target} vs {exact}"
                );
                outright += 1;
            } else {
                assert!(
                    !out,
                    "particle {i} (material {}) took an outright density",
                    p.mat[i]
                );
                kept += 1;
            }
        }
        // both kinds occur: the light gas far from the blocks, the blocks' own cores, and
        // the particles at the jumps
        assert!(
            outright > 100 && kept > 50,
            "{outright} outright, {kept} kept"
        );
        // the light gas just outside each block (x = 6.5 dx, y = 3.5 dx and 11.5 dx)
        let at = |ix: usize, iy: usize| targets[iy * n + ix].1;
        assert!(
            at(6, 3) && !at(6, 11),
            "beside the coarse block, beside the fine one"
        );
    }
}
