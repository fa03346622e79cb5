//! Boundaries: mirror (reflective) planes on the faces of the domain box.
//!
//! A mirror plane places, for every particle within `reach` of it, a ghost (the type-II
//! virtual particle of the paper, section 4.5; Libersky & Petschek 1993) at the mirror
//! position with the same mass, density, energy, pressure, sound speed and smoothing
//! length. Planes are processed in turn over real particles *and the ghosts of earlier
//! planes*, so corners get the mirror of the mirror. Each [`FaceKind`] carries its rules together: the velocity of
//! its ghosts ([`FaceKind::ghost_velocity`]), its force and the step limit of that force
//! ([`FaceKind::repels`], [`WallRepulsion`] in `wall.rs`) and what happens to a particle
//! found beyond it ([`FaceKind::on_crossing`]). Three velocity rules:
//! - `symmetry`: normal component reversed, tangential kept (symmetry plane, free-slip wall);
//! - `no_slip`: the whole velocity reversed (the paper's "opposite velocities");
//! - `wall`: the `symmetry` mirrors (type II; normal component reversed) plus the type-I
//!   repulsion of Monaghan (1994), docs/boundaries.md,
//!   `F/m = D [(r0/r)^12 - (r0/r)^4] / r` normal to the wall for `r < r0`. The type-I
//!   particles are taken as a continuous layer on the wall, so the force acts along the
//!   wall normal at the particle's distance `r` from it; they are not added to the SPH
//!   sums, where the mirrors already complete the kernel support.
//!
//! An `open` face has no ghosts and no force: particles may leave through it.

mod wall;

pub use wall::{wall_repulsion, WallRepulsion};

use crate::engine::particles::Particles;
use crate::vector::Vector;
use serde::{Deserialize, Serialize};

/// What happens at one face of the domain box.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum FaceKind {
    /// Nothing: particles may leave through this face (they are counted).
    #[default]
    Open,
    /// Mirror plane with the normal velocity reversed (symmetry plane).
    Symmetry,
    /// Mirror plane with the full velocity reversed (the paper's "opposite velocities" of
    /// section 4.5; no repulsion).
    NoSlip,
    /// Rigid wall (paper section 4.5, docs/boundaries.md): type-II mirror particles with
    /// the mirrored velocity (normal component reversed: the inviscid, slip wall, whose
    /// mirror system conserves energy exactly; reversing the tangential component too, as
    /// `no_slip` does, feeds energy into a chamber through the one-sided ghost pairs) plus
    /// the type-I repulsive force of [`wall_repulsion`]; a particle found beyond it stops
    /// the run.
    Wall,
}

/// What happens to a real particle found beyond a face after the drift.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Crossing {
    /// Nothing: it has left the domain (an open face).
    Leave,
    /// Put back by reflecting its position and normal velocity (legitimate by symmetry:
    /// symmetry and no-slip mirror planes; [`reflect_crossings`]).
    Reflect,
    /// The run stops: nothing can pass a rigid wall ([`escaped`]).
    Stop,
}

impl FaceKind {
    /// Whether the face is a mirror plane with ghosts (all kinds but `open`).
    #[inline]
    pub fn mirrors(self) -> bool {
        self != FaceKind::Open
    }

    /// Velocity of the ghost of particle `i` (real, or a ghost of an earlier plane) across
    /// a mirror plane normal to `axis`: normal component reversed (`symmetry`, `wall`),
    /// or the opposite of the real particle's velocity (`no_slip`). Not called for `open`
    /// faces (no ghosts; returns the velocity unchanged).
    #[inline]
    pub fn ghost_velocity<const D: usize>(
        self,
        p: &Particles<D>,
        i: usize,
        axis: usize,
    ) -> Vector<D> {
        let mut v = p.v[i];
        match self {
            FaceKind::Symmetry | FaceKind::Wall => v[axis] = -v[axis],
            // opposite of the real particle's velocity, also for a corner ghost
            // (reversing the intermediate ghost's again would restore +v)
            FaceKind::NoSlip => {
                let src = if i < p.n_real { i } else { p.src[i] as usize };
                v = p.v[src];
                v.iter_mut().for_each(|c| *c = -*c);
            }
            FaceKind::Open => {}
        }
        v
    }

    /// Whether the face acts on the particles by the type-I repulsion (with its step
    /// limit), [`WallRepulsion`]: only walls.
    #[inline]
    pub fn repels(self) -> bool {
        self == FaceKind::Wall
    }

    /// What happens to a real particle found beyond the face.
    #[inline]
    pub fn on_crossing(self) -> Crossing {
        match self {
            FaceKind::Open => Crossing::Leave,
            FaceKind::Symmetry | FaceKind::NoSlip => Crossing::Reflect,
            FaceKind::Wall => Crossing::Stop,
        }
    }
}

/// A mirror plane `x[axis] = pos`; `upper` is true for the max face (fluid below it).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Plane {
    pub axis: usize,
    pub pos: f64,
    pub upper: bool,
    pub kind: FaceKind,
}

impl Plane {
    /// Signed distance of point coordinate `xa` (along `axis`) into the fluid side.
    #[inline]
    pub fn depth(&self, xa: f64) -> f64 {
        if self.upper {
            self.pos - xa
        } else {
            xa - self.pos
        }
    }
}

/// Rebuilds all ghosts for the planes; real particles within `reach` (m) of a plane are
/// mirrored. Returns the number of ghosts.
pub fn build_ghosts<const D: usize>(p: &mut Particles<D>, planes: &[Plane], reach: f64) -> usize {
    let support = vec![reach; p.n_fixed_end];
    build_ghosts_within(p, planes, &support)
}

/// Rebuilds all ghosts for the planes, only those that some real particle can interact
/// with. `support[i]` (real and fixed particles) bounds `2 h_i` over the evaluation, m.
///
/// A real particle `m` and the ghost of `s` across a plane are at least `d_m + d_s` apart
/// (their depths into the fluid), and interact only within `2 max(h_m, h_s)`: the ghost is
/// needed only if `d_s < support_s`, or if `d_s < support_m - d_m` for a real `m` whose
/// distance along the plane from `s` is below `support_m`. The second bound is kept per
/// bin along the plane (bins of the mean support), so that a few large particles near
/// one end of a plane do not mirror the whole plane. Ghosts of ghosts (corners) are built
/// from the ghosts of the earlier planes in the same way. Returns the number of ghosts.
pub fn build_ghosts_within<const D: usize>(
    p: &mut Particles<D>,
    planes: &[Plane],
    support: &[f64],
) -> usize {
    p.clear_ghosts();
    let sup = |p: &Particles<D>, i: usize| -> f64 {
        let s = if i < p.n_fixed_end {
            i
        } else {
            p.src[i] as usize
        };
        support.get(s).copied().unwrap_or(2.0 * p.h[i])
    };
    let mut bins = PlaneBins::<D>::default();
    for pl in planes {
        if !pl.kind.mirrors() {
            continue;
        }
        let n_now = p.len();
        let sources = || (0..p.n_real).chain(p.n_fixed_end..n_now);
        bins.reset(p, pl.axis, sources(), |i| sup(p, i));
        for m in 0..p.n_real {
            let (d, s) = (pl.depth(p.x[m][pl.axis]), sup(p, m));
            if d < s {
                bins.stamp(&p.x[m], s, s - d);
            }
        }
        for i in sources() {
            let d = pl.depth(p.x[i][pl.axis]);
            if d < sup(p, i) || d < bins.reach(&p.x[i]) {
                let mut x = p.x[i];
                x[pl.axis] = 2.0 * pl.pos - x[pl.axis];
                let v = pl.kind.ghost_velocity(p, i, pl.axis);
                p.push_ghost(i, x, v);
            }
        }
    }
    p.len() - p.n_fixed_end
}

/// Bins over the coordinates along a plane (the axes other than its normal), holding the
/// largest depth to which some real particle near the bin needs ghosts.
#[derive(Debug)]
struct PlaneBins<const D: usize> {
    normal: usize,
    lo: [f64; D],
    inv_w: f64,
    dims: [usize; D],
    reach: Vec<f64>,
}

impl<const D: usize> Default for PlaneBins<D> {
    fn default() -> Self {
        PlaneBins {
            normal: 0,
            lo: [0.0; D],
            inv_w: 1.0,
            dims: [1; D],
            reach: Vec::new(),
        }
    }
}

impl<const D: usize> PlaneBins<D> {
    /// Bins of about the mean support over the sources' extent along the plane.
    fn reset<P: Fn(usize) -> f64>(
        &mut self,
        p: &Particles<D>,
        normal: usize,
        sources: impl Iterator<Item = usize>,
        sup: P,
    ) {
        self.normal = normal;
        let mut lo = [f64::INFINITY; D];
        let mut hi = [f64::NEG_INFINITY; D];
        let (mut count, mut sum) = (0usize, 0.0);
        for i in sources {
            if D > 1 {
                for k in 0..D {
                    lo[k] = lo[k].min(p.x[i][k]);
                    hi[k] = hi[k].max(p.x[i][k]);
                }
            }
            sum += sup(i);
            count += 1;
        }
        let mut w = sum / count.max(1) as f64;
        if !(w > 0.0 && w.is_finite()) {
            w = 1.0;
        }
        let max_bins = 4 * count + 16;
        loop {
            let mut total = 1usize;
            for k in 0..D {
                self.dims[k] = if k == normal || count == 0 {
                    1
                } else {
                    ((hi[k] - lo[k]) / w).max(0.0) as usize + 1
                };
                total = total.saturating_mul(self.dims[k]);
            }
            if total <= max_bins {
                break;
            }
            w *= 2.0;
        }
        self.lo = lo;
        self.inv_w = 1.0 / w;
        let total: usize = self.dims.iter().product();
        self.reach.clear();
        self.reach.resize(total, 0.0);
    }

    /// The bin range `[a, b]` along axis `k` covering coordinates `t - r ..= t + r`.
    fn span(&self, k: usize, t: f64, r: f64) -> (usize, usize) {
        let top = self.dims[k] - 1;
        let a = ((t - r - self.lo[k]) * self.inv_w).max(0.0) as usize;
        let b = ((t + r - self.lo[k]) * self.inv_w).max(0.0) as usize;
        (a.min(top), b.min(top))
    }

    /// Raises the reach of the bins within `r` of `x` along the plane to `value`.
    fn stamp(&mut self, x: &[f64; D], r: f64, value: f64) {
        let mut lo = [0usize; D];
        let mut hi = [0usize; D];
        for k in 0..D {
            if k != self.normal {
                (lo[k], hi[k]) = self.span(k, x[k], r * (1.0 + 1e-12));
            }
        }
        let mut at = lo;
        loop {
            let mut c = 0;
            let mut stride = 1;
            for k in 0..D {
                c += at[k] * stride;
                stride *= self.dims[k];
            }
            if self.reach[c] < value {
                self.reach[c] = value;
            }
            let mut k = 0;
            while k < D {
                if at[k] < hi[k] {
                    at[k] += 1;
                    break;
                }
                at[k] = lo[k];
                k += 1;
            }
            if k == D {
                return;
            }
        }
    }

    /// The reach of the bin of `x`.
    fn reach(&self, x: &[f64; D]) -> f64 {
        let mut c = 0;
        let mut stride = 1;
        for k in 0..D {
            if k != self.normal {
                c += self.span(k, x[k], 0.0).0 * stride;
            }
            stride *= self.dims[k];
        }
        self.reach[c]
    }
}

/// Copies the current smoothing length, density, energy, pressure and sound speed of each
/// ghost's source particle into the ghost (after the sources changed within a step).
pub fn refresh_ghosts<const D: usize>(p: &mut Particles<D>) {
    for g in p.n_fixed_end..p.len() {
        let s = p.src[g] as usize;
        p.h[g] = p.h[s];
        p.rho[g] = p.rho[s];
        p.e[g] = p.e[s];
        p.p[g] = p.p[s];
        p.c[g] = p.c[s];
    }
}

/// First real particle beyond a wall, if any: (index, plane).
pub fn escaped<const D: usize>(p: &Particles<D>, planes: &[Plane]) -> Option<(usize, Plane)> {
    for pl in planes
        .iter()
        .filter(|pl| pl.kind.on_crossing() == Crossing::Stop)
    {
        for i in 0..p.n_real {
            if pl.depth(p.x[i][pl.axis]) < 0.0 {
                return Some((i, *pl));
            }
        }
    }
    None
}

/// Puts back a real particle that crossed a symmetry or no-slip mirror plane (legitimate
/// by symmetry) by reflecting its position and normal velocity. Returns how many were
/// reflected. Walls are not handled here: crossing a wall is an error ([`escaped`]).
pub fn reflect_crossings<const D: usize>(
    p: &mut Particles<D>,
    v_half: &mut [Vector<D>],
    planes: &[Plane],
) -> usize {
    let mut n = 0;
    for pl in planes
        .iter()
        .filter(|pl| pl.kind.on_crossing() == Crossing::Reflect)
    {
        for i in 0..p.n_real {
            if pl.depth(p.x[i][pl.axis]) < 0.0 {
                p.x[i][pl.axis] = 2.0 * pl.pos - p.x[i][pl.axis];
                p.v[i][pl.axis] = -p.v[i][pl.axis];
                // the closing kick starts from the half-step velocity: flip it too
                if let Some(vh) = v_half.get_mut(i) {
                    vh[pl.axis] = -vh[pl.axis];
                }
                n += 1;
            }
        }
    }
    n
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::engine::particles::Seed;

    fn seed(x: [f64; 2], v: [f64; 2]) -> Seed<2> {
        Seed {
            x,
            v,
            m: 1.0,
            rho: 1.0,
            e: 1.0,
            h: 0.1,
            mat: 0,
            t_burn: f64::INFINITY,
        }
    }

    /// The two planes x = 0 and y = 0 meeting at a corner.
    fn corner(kind: FaceKind) -> [Plane; 2] {
        [0, 1].map(|axis| Plane {
            axis,
            pos: 0.0,
            upper: false,
            kind,
        })
    }

    /// Partners of every real particle, as sorted positions: the ghosts that
    /// [`build_ghosts_within`] leaves out must be ones that no real particle interacts with,
    /// so the pair lists equal those with every particle within the largest support of a
    /// plane mirrored (a brute-force superset).
    fn partners<const D: usize>(p: &Particles<D>) -> Vec<Vec<Vec<u64>>> {
        crate::engine::neighbors::pair_lists(&p.x, &p.h, p.n_real)
            .iter()
            .map(|l| {
                let mut v: Vec<Vec<u64>> = l
                    .iter()
                    .map(|&j| p.x[j].iter().map(|a| a.to_bits()).collect())
                    .collect();
                v.sort();
                v
            })
            .collect()
    }

    fn local_ghosts_keep_every_pair<const D: usize>(seed: u64) {
        let mut state = seed;
        let mut rand = move || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut seeds = Vec::new();
        for k in 0..300 {
            let mut x = [0.0; D];
            for a in x.iter_mut() {
                *a = rand();
            }
            // a few large particles among small ones, some of them near the planes
            let h = if k % 37 == 0 {
                0.15
            } else {
                0.01 + 0.04 * rand()
            };
            seeds.push(Seed::<D> {
                x,
                v: [0.0; D],
                m: 1.0,
                rho: 1.0,
                e: 1.0,
                h,
                mat: 0,
                t_burn: f64::INFINITY,
            });
        }
        let planes: Vec<Plane> = (0..D)
            .flat_map(|axis| {
                [false, true].map(|upper| Plane {
                    axis,
                    pos: if upper { 1.0 } else { 0.0 },
                    upper,
                    kind: if axis == 0 {
                        FaceKind::Wall
                    } else {
                        FaceKind::Symmetry
                    },
                })
            })
            .collect();
        let mut all = Particles::from_seeds(&seeds, &[]);
        let h_max = all.h.iter().cloned().fold(0.0, f64::max);
        let n_all = build_ghosts(&mut all, &planes, 2.0 * h_max);
        let mut local = Particles::from_seeds(&seeds, &[]);
        let support: Vec<f64> = local.h.iter().map(|h| 2.0 * h).collect();
        let n_local = build_ghosts_within(&mut local, &planes, &support);
        assert!(n_local < n_all, "{n_local} of {n_all}");
        assert_eq!(partners(&local), partners(&all));
    }

    #[test]
    fn local_ghosts_keep_every_pair_2d() {
        for seed in 1..6 {
            local_ghosts_keep_every_pair::<2>(seed);
        }
    }

    #[test]
    fn local_ghosts_keep_every_pair_3d() {
        for seed in 1..4 {
            local_ghosts_keep_every_pair::<3>(seed);
        }
    }

    #[test]
    fn local_ghosts_keep_every_pair_1d() {
        local_ghosts_keep_every_pair::<1>(7);
    }

    #[test]
    fn corner_gets_mirror_of_mirror() {
        let mut p = Particles::from_seeds(&[seed([0.05, 0.05], [1.0, 2.0])], &[]);
        let planes = corner(FaceKind::Symmetry);
        assert_eq!(build_ghosts(&mut p, &planes, 0.2), 3);
        let mut xs: Vec<_> = p.x[1..].to_vec();
        xs.sort_by(|a, b| a.partial_cmp(b).unwrap());
        assert_eq!(xs, vec![[-0.05, -0.05], [-0.05, 0.05], [0.05, -0.05]]);
        // the corner ghost has both components reversed
        let k = (1..4).find(|&k| p.x[k] == [-0.05, -0.05]).unwrap();
        assert_eq!(p.v[k], [-1.0, -2.0]);
        assert!(p.src[1..].iter().all(|&s| s == 0));
    }

    #[test]
    fn repulsion_is_zero_beyond_r0_and_repulsive_inside() {
        assert_eq!(wall_repulsion(1.0, 1.0, 5.0), 0.0);
        assert_eq!(wall_repulsion(2.0, 1.0, 5.0), 0.0);
        // (r0/r)^12 - (r0/r)^4 at r = r0/2: 4096 - 16
        assert!((wall_repulsion(0.5, 1.0, 1.0) - 4080.0 / 0.5).abs() < 1e-9);
        assert!(wall_repulsion(0.9, 1.0, 1.0) > 0.0);
    }

    #[test]
    fn no_slip_corner_ghost_has_the_opposite_velocity() {
        let mut p = Particles::from_seeds(&[seed([0.05, 0.05], [1.0, 2.0])], &[]);
        let planes = corner(FaceKind::NoSlip);
        assert_eq!(build_ghosts(&mut p, &planes, 0.2), 3);
        assert!(p.v[1..].iter().all(|v| *v == [-1.0, -2.0]));
    }

    #[test]
    fn wall_ghosts_are_the_symmetry_mirror_images() {
        let ghosts = |kind| {
            let mut p = Particles::from_seeds(&[seed([0.05, 0.05], [1.0, 2.0])], &[]);
            build_ghosts(&mut p, &corner(kind), 0.2);
            (p.x[1..].to_vec(), p.v[1..].to_vec())
        };
        assert_eq!(ghosts(FaceKind::Wall), ghosts(FaceKind::Symmetry));
    }

    /// Each kind's rules: which mirror, which repel, what a crossing does, what distance
    /// new particles keep.
    #[test]
    fn face_kinds_carry_their_rules() {
        use FaceKind::*;
        assert_eq!(
            [Open, Symmetry, NoSlip, Wall].map(|k| (k.mirrors(), k.repels(), k.on_crossing())),
            [
                (false, false, Crossing::Leave),
                (true, false, Crossing::Reflect),
                (true, false, Crossing::Reflect),
                (true, true, Crossing::Stop),
            ]
        );
    }

    /// The wall repulsion on one particle at half its range from a lower wall, moving
    /// toward it at 1 m/s, computed by hand: `r0 = h/6`, `D = 1 m^2/s^2` (no explosive,
    /// sound speed below 1 m/s), the force `D (2^12 - 2^4)/r` into the fluid, the step
    /// limit `2 xi / omega` with `omega^2 = D (13 2^12 - 5 2^4)/r^2`, and the power `m a v`.
    #[test]
    fn wall_repulsion_force_step_limit_and_power_by_hand() {
        let h = 0.06;
        let mut p = Particles::from_seeds(
            &[Seed {
                x: [0.005],
                v: [-1.0],
                m: 2.0,
                rho: 1.0,
                e: 1.0,
                h,
                mat: 0,
                t_burn: f64::INFINITY,
            }],
            &[],
        );
        p.c[0] = 0.0;
        let wall = [Plane {
            axis: 0,
            pos: 0.0,
            upper: false,
            kind: FaceKind::Wall,
        }];
        let mut rates = vec![crate::physics::scheme::Rates::<1>::default()];
        let mut w = WallRepulsion::default();
        w.apply(&wall, &p, &[], 0.3, &mut rates, |_| true);
        assert!((w.range() - 0.01).abs() < 1e-15);
        let a = (4096.0 - 16.0) / 0.005;
        assert!((rates[0].dv[0] - a).abs() < 1e-9 * a);
        let (dt, who) = w.step_limit();
        let want = 0.6 * 0.005 / (13.0 * 4096.0 - 80.0f64).sqrt();
        assert!(want < 0.01 / 8f64.sqrt());
        assert!(
            (dt - want).abs() < 1e-12 * want && who == 0,
            "{dt} vs {want}"
        );
        assert!((w.power() + 2.0 * a).abs() < 1e-9 * a);
    }

    /// The lower wall `x = 0` of the strike tests.
    const LOWER_WALL_X: Plane = Plane {
        axis: 0,
        pos: 0.0,
        upper: false,
        kind: FaceKind::Wall,
    };

    /// One particle at 0.015 m from the wall `x = 0` moving towards it at `v_in` (m/s),
    /// outside the range (0.01 m, `h/6`), with the sound speed that fixes `D = 1e4
    /// m^2/s^2` at the wall's first application.
    fn striking_particle(v_in: f64) -> Particles<1> {
        let mut p = Particles::from_seeds(
            &[Seed {
                x: [0.015],
                v: [-v_in],
                m: 1.0,
                rho: 1.0,
                e: 0.0,
                h: 0.06,
                mat: 0,
                t_burn: f64::INFINITY,
            }],
            &[],
        );
        p.c[0] = 100.0;
        p
    }

    /// A particle striking a wall and thrown back by the repulsion alone (no pressure: no
    /// sound speed, no neighbours), integrated by the leapfrog with the repulsion's own
    /// step limit: the force is conservative, so it leaves at the speed it came, within
    /// 5 % (measured: speed out / in 1.0013, 1.023, 1.030 at 0.3, 1 and 3 times
    /// `sqrt(D)`; with the step limit used before 2026-12-15, night, 1.0013, 1.013 and
    /// 7.74).
    #[test]
    fn particle_bounces_off_a_wall_at_the_speed_it_came() {
        let wall = [LOWER_WALL_X];
        let mut worst: f64 = 0.0;
        for v_in in [30.0, 100.0, 300.0] {
            let mut p = striking_particle(v_in);
            let mut w = WallRepulsion::default();
            let mut rates = vec![crate::physics::scheme::Rates::<1>::default()];
            w.apply(&wall, &p, &[], 0.3, &mut rates, |_| true);
            p.c[0] = 0.0;
            let mut steps = 0;
            while !(p.v[0][0] > 0.0 && p.x[0][0] > 0.015) {
                let dt = w.step_limit().0.min(1e-5);
                p.v[0][0] += 0.5 * dt * rates[0].dv[0];
                p.x[0][0] += dt * p.v[0][0];
                rates[0] = Default::default();
                w.apply(&wall, &p, &[], 0.3, &mut rates, |_| true);
                p.v[0][0] += 0.5 * dt * rates[0].dv[0];
                steps += 1;
                assert!(steps < 100_000 && p.x[0][0] > 0.0, "{:?}", p.x[0]);
            }
            let ratio = p.v[0][0] / v_in;
            println!("v_in {v_in}: v_out / v_in = {ratio:.5} after {steps} steps");
            worst = worst.max((ratio - 1.0).abs());
        }
        assert!(worst < 0.05, "speed changed by {worst}");
    }

    /// The same strike with the force in the sub-cycled drift (r-RESPA,
    /// `WallRepulsion::drift`), in outer steps far longer than the bounce (1 ms, the
    /// particle crossing the 0.01 m range in 0.03-0.3 ms): the particle still leaves at
    /// the speed it came, within 0.5 % up to 30 times `sqrt(D)` (measured: 1.00067,
    /// 1.00168, 1.00256, 1.00341 at 0.3, 1, 3 and 30 times, in 77-208 sub-steps); the work
    /// recorded is the change of its kinetic energy; a particle moving away from the wall
    /// or out of reach drifts in one piece.
    #[test]
    fn subcycled_drift_bounces_a_particle_at_the_speed_it_came() {
        let wall = [LOWER_WALL_X];
        let mut worst: f64 = 0.0;
        for v_in in [30.0, 100.0, 300.0, 3000.0] {
            let p = striking_particle(v_in);
            let mut w = WallRepulsion::default();
            w.set_subcycle(true);
            let mut rates = vec![crate::physics::scheme::Rates::<1>::default()];
            w.apply(&wall, &p, &[], 0.3, &mut rates, |_| true);
            assert!(w.subcycles() && rates[0].dv[0] == 0.0 && w.step_limit().0.is_infinite());
            let (mut x, mut v) = ([0.015], [-v_in]);
            let mut work = 0.0;
            for _ in 0..3 {
                work += w.drift(&wall, 0, 0.06, &mut x, &mut v, 1e-3);
                assert!(x[0] > 0.0, "{x:?}");
            }
            let ratio = v[0] / v_in;
            let de = 0.5 * (v[0] * v[0] - v_in * v_in);
            println!(
                "v_in {v_in}: v_out / v_in = {ratio:.5}, {} sub-steps",
                w.substeps
            );
            assert!((work - de).abs() <= 1e-9 * v_in * v_in, "{work} vs {de}");
            worst = worst.max((ratio - 1.0).abs());
            // moving away: one piece, no sub-steps
            let before = w.substeps;
            let (mut x, mut v) = ([0.5], [-1.0]);
            assert_eq!(w.drift(&wall, 0, 0.06, &mut x, &mut v, 1e-3), 0.0);
            assert!(x[0] == 0.5 - 1e-3 && v[0] == -1.0 && w.substeps == before);
        }
        assert!(worst < 0.005, "speed changed by {worst}");
    }

    #[test]
    fn far_particles_get_no_ghost() {
        let mut p = Particles::from_seeds(&[seed([0.5, 0.5], [0.0, 0.0])], &[]);
        let planes = [Plane {
            axis: 0,
            pos: 0.0,
            upper: false,
            kind: FaceKind::NoSlip,
        }];
        assert_eq!(build_ghosts(&mut p, &planes, 0.2), 0);
    }
}
