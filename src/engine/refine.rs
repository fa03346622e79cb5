//! Particle splitting (adaptive refinement) of particles that have grown much bigger than
//! their neighbours.
//!
//! With the paper's masses (rho x cell area, docs/chamber.md) the TNT charge of the
//! chamber is 9 (50 x 50) or 64 (100 x 100) particles, each about 1000 times heavier than
//! the air beside it. Expanding to fill most of the chamber, each products particle would
//! have to grow to hundreds of air-particle volumes: one particle cannot describe that
//! region. A particle whose volume `V_i = m_i/rho_i` exceeds `ratio` times the mean volume
//! of its neighbours is replaced by `2^D` daughters (Feldman & Bonet 2007, Int. J. Numer.
//! Meth. Eng. 72; Vacondio et al. 2013, Comput. Methods Appl. Mech. Eng. 256), at the
//! centres of the `2^D` sub-cubes of the cube of volume `V_i` around the parent, each with
//! mass `m_i/2^D`, `h_i/2`, and the parent's velocity, density and specific internal
//! energy. Mass, momentum, kinetic and internal energy are therefore conserved exactly
//! (the daughters' centre of mass is the parent's position unless a plane is nearer than
//! half the cube side, in which case the pattern is shifted inside). Particles next to a
//! liquid or solid do not split (see [`candidates`]). Used with
//! [`crate::engine::smoothing::SmoothingParams::volume_floor`] and [`crate::physics::scheme::PairKernel::MaxH`],
//! which let a heavy particle's volume grow in the first place.

use crate::engine::boundary::Plane;
use crate::engine::neighbors::NeighbourList;
use crate::engine::particles::{Particles, Seed};
use serde::{Deserialize, Serialize};

/// Parameters of the particle splitting (case section `[refine]`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RefineParams {
    /// Split particles at all (default false: the paper's scheme).
    pub split: bool,
    /// A particle splits when its volume exceeds `ratio` times the mean volume of its
    /// neighbours (> 1; default `2^D + 1`, so that the daughters are not smaller than
    /// their neighbours).
    pub ratio: f64,
    /// Splitting stops when the number of real particles would exceed this multiple of
    /// the initial number (a bound on the cost).
    pub max_growth: f64,
    /// Also split gas particles that have a liquid or solid neighbour (default false).
    pub beside_liquids: bool,
}

impl Default for RefineParams {
    fn default() -> Self {
        RefineParams {
            split: false,
            ratio: 0.0,
            max_growth: 4.0,
            beside_liquids: false,
        }
    }
}

impl RefineParams {
    /// The split ratio for dimension `d` (0 = the default `2^d + 1`).
    pub fn ratio(&self, d: usize) -> f64 {
        if self.ratio > 0.0 {
            self.ratio
        } else {
            (1usize << d) as f64 + 1.0
        }
    }
}

/// Real particles to split: volume above `ratio` times the mean volume of the neighbours in
/// `nl` (ghosts included), of a material marked in `gas[mat]`, with every neighbour of such
/// a material too. Liquids and solids keep the paper's particles, and so do the gas
/// particles beside them: a precaution (not measured) against daughters smaller than the
/// particles of a water shield slipping through the gaps between them (unless
/// `beside_liquids`).
pub fn candidates<const D: usize>(
    p: &Particles<D>,
    nl: &NeighbourList,
    ratio: f64,
    gas: &[bool],
    beside_liquids: bool,
) -> Vec<usize> {
    let is_gas = |i: usize| gas.get(p.mat[i] as usize).copied().unwrap_or(false);
    (0..p.n_real)
        .filter(|&i| {
            let nb = nl.of(i);
            if !is_gas(i)
                || nb.is_empty()
                || !(beside_liquids || nb.iter().all(|&j| is_gas(j as usize)))
            {
                return false;
            }
            let mean: f64 = nb
                .iter()
                .map(|&j| p.m[j as usize] / p.rho[j as usize])
                .sum::<f64>()
                / nb.len() as f64;
            p.m[i] / p.rho[i] > ratio * mean
        })
        .collect()
}

/// Splits the real particles `which` (see the module doc). Daughters keep a quarter of the
/// parent's cube side (half their spacing) from symmetry planes and that plus `wall_margin` (m; twice the range
/// of the wall repulsion, which a daughter placed inside would feel as a kick of
/// `(r0/r)^12`) from walls. Ghosts are removed (the caller rebuilds them); new particles
/// get ids from `next_id` on. Returns the number of particles added.
pub fn split<const D: usize>(
    p: &mut Particles<D>,
    which: &[usize],
    planes: &[Plane],
    wall_margin: f64,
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
        // the pattern's centre at least half a side inside every plane (daughters at least
        // a quarter side, half their spacing, as on a lattice beside a mirror plane)
        let mut c = p.x[i];
        for pl in planes {
            let k = pl.axis;
            let depth = 2.0 * q + pl.kind.keep_clear(wall_margin);
            if pl.depth(c[k]) < depth {
                c[k] = if pl.upper {
                    pl.pos - depth
                } else {
                    pl.pos + depth
                };
            }
        }
        let m = p.m[i] / n_daughters as f64;
        let h = 0.5 * p.h[i];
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
    // insert after the real block, before the fixed particles (their id, p and c kept)
    let fixed: Vec<(Seed<D>, u32, f64, f64)> = (p.n_real..p.n_fixed_end)
        .map(|j| {
            let s = Seed {
                x: p.x[j],
                v: p.v[j],
                m: p.m[j],
                rho: p.rho[j],
                e: p.e[j],
                h: p.h[j],
                mat: p.mat[j],
                t_burn: p.t_burn[j],
            };
            (s, p.id[j], p.p[j], p.c[j])
        })
        .collect();
    p.n_fixed_end = p.n_real;
    p.clear_ghosts();
    for s in &added {
        p.push(s, u32::MAX);
        *p.id.last_mut().expect("just pushed") = *next_id;
        *next_id += 1;
    }
    p.n_real += added.len();
    for (s, id, pf, cf) in &fixed {
        p.push(s, u32::MAX);
        *p.id.last_mut().expect("just pushed") = *id;
        *p.p.last_mut().expect("just pushed") = *pf;
        *p.c.last_mut().expect("just pushed") = *cf;
    }
    p.n_fixed_end = p.n_real + fixed.len();
    added.len()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::engine::boundary::FaceKind;

    fn seed(x: [f64; 2], m: f64, rho: f64) -> Seed<2> {
        Seed {
            x,
            v: [3.0, -4.0],
            m,
            rho,
            e: 2.5e5,
            h: 0.02,
            mat: 0,
            t_burn: f64::INFINITY,
        }
    }

    /// Splitting conserves mass, momentum, kinetic and internal energy and the centre of
    /// mass exactly, keeps the fixed block after the real one, and the daughters tile the
    /// parent's volume.
    #[test]
    fn split_conserves_mass_momentum_energy_and_tiles_the_parent() {
        let real = [seed([0.3, 0.3], 0.04, 1.0), seed([0.1, 0.2], 1e-4, 1.0)];
        let fixed = [seed([0.9, 0.9], 7e-4, 2.0)];
        let mut p = Particles::from_seeds(&real, &fixed);
        let totals = |p: &Particles<2>| {
            let mut s = [0.0; 6];
            for i in 0..p.n_real {
                s[0] += p.m[i];
                s[1] += p.m[i] * p.v[i][0];
                s[2] += p.m[i] * p.v[i][1];
                s[3] += p.m[i] * p.e[i];
                s[4] += p.m[i] * p.x[i][0];
                s[5] += p.m[i] * p.x[i][1];
            }
            s
        };
        let before = totals(&p);
        let mut next = 3;
        let added = split(&mut p, &[0], &[], 0.0, &mut next);
        assert_eq!(added, 3);
        assert_eq!((p.n_real, p.n_fixed_end, p.len()), (5, 6, 6));
        let after = totals(&p);
        for k in 0..6 {
            assert!((after[k] - before[k]).abs() <= 1e-14 * before[k].abs().max(1e-3));
        }
        // the fixed particle kept its identity and state
        assert_eq!((p.id[5], p.m[5], p.x[5]), (2, 7e-4, [0.9, 0.9]));
        // daughters: the parent's volume 0.04 m^2 (side 0.2) in four 0.1 x 0.1 cells
        let d: Vec<usize> = (0..p.n_real).filter(|&i| p.m[i] == 0.01).collect();
        assert_eq!(d.len(), 4);
        for &i in &d {
            assert!(((p.x[i][0] - 0.3).abs() - 0.05).abs() < 1e-12);
            assert!(((p.x[i][1] - 0.3).abs() - 0.05).abs() < 1e-12);
            assert_eq!(p.h[i], 0.01);
        }
        let mut ids = p.id.clone();
        ids.sort();
        assert_eq!(ids, vec![0, 1, 2, 3, 4, 5]);
    }

    /// A parent on a symmetry plane has its daughters shifted inside the plane, and beside
    /// a wall beyond the wall margin.
    #[test]
    fn daughters_stay_inside_the_planes() {
        let mut p = Particles::from_seeds(&[seed([0.0, 0.49], 0.04, 1.0)], &[]);
        let planes = [
            Plane {
                axis: 0,
                pos: 0.0,
                upper: false,
                kind: FaceKind::Symmetry,
            },
            Plane {
                axis: 1,
                pos: 0.5,
                upper: true,
                kind: FaceKind::Wall,
            },
        ];
        split(&mut p, &[0], &planes, 0.01, &mut 1);
        for x in &p.x {
            // quarter side 0.05: at least 0.05 from x = 0, 0.06 below y = 0.5
            assert!(x[0] >= 0.05 - 1e-12 && x[1] <= 0.44 + 1e-12, "{x:?}");
        }
    }

    /// Only particles much bigger than their neighbours are candidates.
    #[test]
    fn candidates_are_the_particles_bigger_than_their_neighbours() {
        use crate::engine::neighbors::Grid;
        let mut seeds = Vec::new();
        for i in 0..10 {
            for j in 0..10 {
                seeds.push(seed([i as f64 * 0.01, j as f64 * 0.01], 1e-4, 1.0));
            }
        }
        seeds[55].m = 1e-3; // ten times the volume of the others
        let p = Particles::from_seeds(&seeds, &[]);
        let grid = Grid::build(&p.x, 0.04);
        let mut nl = NeighbourList::default();
        nl.rebuild(&grid, &p.x, &p.h, p.n_real);
        assert_eq!(candidates(&p, &nl, 5.0, &[true], false), vec![55]);
        assert!(candidates(&p, &nl, 5.0, &[false], false).is_empty());
        // a neighbour of a material that is not a gas (a liquid) prevents the split,
        // unless splitting beside liquids is asked for
        let mut q = p.clone();
        q.mat[56] = 1;
        assert!(candidates(&q, &nl, 5.0, &[true, false], false).is_empty());
        assert_eq!(candidates(&q, &nl, 5.0, &[true, false], true), vec![55]);
        assert_eq!(candidates(&q, &nl, 5.0, &[true, true], false), vec![55]);
    }
}
