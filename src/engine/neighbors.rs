//! Cell-linked-list neighbour search, O(N) per step.
//!
//! **Support convention** (used everywhere in the code): particles `i` and `j` interact when
//! `r_ij < 2 max(h_i, h_j)`, through a kernel symmetric in `i` and `j` so that momentum and
//! energy are conserved pairwise: by default the mean kernel
//! `W_ij = (W(r_ij, h_i) + W(r_ij, h_j))/2` (Hernquist & Katz 1989), or with
//! `pair_kernel = "max_h"` the kernel of the larger `h`, `W(r_ij, max(h_i, h_j))`, whose
//! support is exactly this one ([`crate::physics::scheme::PairKernel`]); the artificial viscosity uses
//! `h_ij = (h_i + h_j)/2` as in eq. (16). The neighbour count that drives the smoothing
//! length (paper section 4.4) is the number of particles within the particle's own support
//! `2 h_i`, self included, as in the paper; every one of them interacts with it.
//! (The mean-h convention `r < h_i + h_j` was tried first: with the paper's count it let a
//! particle beside large-h neighbours shrink its h without bound, or lose all partners.)
//!
//! The grid is a counting sort of particles into cubic cells of side `cell` (twice the
//! median `h`); positions are stored again in cell order so that the candidate scan reads
//! contiguous memory. A query of radius `R` scans the cells that the ball of radius `R`
//! overlaps. Each step the smoothing-length correction gathers [`Candidates`] once per
//! real particle, and the interacting pairs are filtered from them into a
//! [`NeighbourList`] that the pair loops use.

use crate::vector::Vector;

/// A uniform grid of cells holding particle indices sorted by cell.
#[derive(Debug, Clone)]
pub struct Grid<const D: usize> {
    origin: Vector<D>,
    inv_cell: f64,
    /// Cell side, m.
    pub cell: f64,
    dims: [usize; D],
    strides: [usize; D],
    /// `start[c]..start[c+1]` are the entries of cell `c` in `sorted`/`xs`.
    start: Vec<u32>,
    /// Particle indices in cell order.
    sorted: Vec<u32>,
    /// Positions in cell order.
    xs: Vec<Vector<D>>,
}

impl<const D: usize> Default for Grid<D> {
    fn default() -> Self {
        Grid {
            origin: [0.0; D],
            inv_cell: 1.0,
            cell: 1.0,
            dims: [1; D],
            strides: [1; D],
            start: vec![0, 0],
            sorted: Vec::new(),
            xs: Vec::new(),
        }
    }
}

impl<const D: usize> Grid<D> {
    /// Builds the grid over all positions `x` with cells of side at least `min_cell` (m).
    /// The cell side grows if the box would need more than `8 N + 64` cells (so memory
    /// stays linear in N); queries of any radius remain correct.
    pub fn build(x: &[Vector<D>], min_cell: f64) -> Self {
        let mut g = Grid::<D>::default();
        g.rebuild(x, min_cell);
        g
    }

    /// Rebuilds in place, reusing allocations.
    pub fn rebuild(&mut self, x: &[Vector<D>], min_cell: f64) {
        assert!(
            min_cell > 0.0 && min_cell.is_finite(),
            "cell size {min_cell}"
        );
        let n = x.len();
        let mut lo = [f64::INFINITY; D];
        let mut hi = [f64::NEG_INFINITY; D];
        for p in x {
            for k in 0..D {
                lo[k] = lo[k].min(p[k]);
                hi[k] = hi[k].max(p[k]);
            }
        }
        if n == 0 {
            lo = [0.0; D];
            hi = [0.0; D];
        }
        let mut cell = min_cell;
        let max_cells = 8 * n + 64;
        let dims = loop {
            let mut dims = [1usize; D];
            let mut total = 1usize;
            for k in 0..D {
                dims[k] = ((hi[k] - lo[k]) / cell).floor() as usize + 1;
                total = total.saturating_mul(dims[k]);
            }
            if total <= max_cells {
                break dims;
            }
            cell *= 1.5;
        };
        self.origin = lo;
        self.cell = cell;
        self.inv_cell = 1.0 / cell;
        self.dims = dims;
        let mut stride = 1;
        for k in 0..D {
            self.strides[k] = stride;
            stride *= dims[k];
        }
        let ncell = stride;
        self.start.clear();
        self.start.resize(ncell + 1, 0);
        let mut cid = Vec::with_capacity(n);
        for p in x {
            let c = self.cell_of(p);
            cid.push(c as u32);
            self.start[c + 1] += 1;
        }
        for c in 0..ncell {
            self.start[c + 1] += self.start[c];
        }
        self.sorted.clear();
        self.sorted.resize(n, 0);
        self.xs.clear();
        self.xs.resize(n, [0.0; D]);
        let mut fill: Vec<u32> = self.start[..ncell].to_vec();
        for (i, &c) in cid.iter().enumerate() {
            let slot = fill[c as usize] as usize;
            fill[c as usize] += 1;
            self.sorted[slot] = i as u32;
            self.xs[slot] = x[i];
        }
    }

    /// Heap memory held, bytes.
    pub fn heap_bytes(&self) -> usize {
        self.start.capacity() * 4
            + self.sorted.capacity() * 4
            + self.xs.capacity() * std::mem::size_of::<Vector<D>>()
    }

    #[inline(always)]
    fn coord(&self, p: &Vector<D>, k: usize) -> usize {
        // truncation equals floor for c >= 0 (and avoids a libm call); negatives clamp to 0
        let c = (p[k] - self.origin[k]) * self.inv_cell;
        if c < 0.0 {
            0
        } else {
            (c as usize).min(self.dims[k] - 1)
        }
    }

    #[inline(always)]
    fn cell_of(&self, p: &Vector<D>) -> usize {
        let mut c = 0;
        for k in 0..D {
            c += self.coord(p, k) * self.strides[k];
        }
        c
    }

    /// Calls `f(j, dx, r2)` for every particle `j` with `|q - x_j|^2 < radius^2`, where
    /// `dx = q - x_j`, scanning the cells that the ball overlaps. Deterministic order
    /// (cell order).
    #[inline(always)]
    pub fn for_each_within<F: FnMut(usize, Vector<D>, f64)>(
        &self,
        q: &Vector<D>,
        radius: f64,
        mut f: F,
    ) {
        let r2max = radius * radius;
        self.rows(q, radius, |a, b| {
            for s in a..b {
                let xj = &self.xs[s];
                let mut dx = [0.0; D];
                let mut r2 = 0.0;
                for k in 0..D {
                    dx[k] = q[k] - xj[k];
                    r2 += dx[k] * dx[k];
                }
                if r2 < r2max {
                    f(self.sorted[s] as usize, dx, r2);
                }
            }
        });
    }

    /// Appends `(j, |q - x_j|^2)` to `out` for every particle `j` with
    /// `|q - x_j| < radius`, in the order of [`Grid::for_each_within`]. In 2D and 3D
    /// branch-free: each scanned particle is written and kept by advancing the length, so
    /// that the ~1/3 of them inside the ball cost no mispredicted branch (chamber: the
    /// whole run 1.2 times faster). In 1D the cell order is the order along the line, the
    /// branch is predictable and the plain test is faster (measured: 1.3 times). The
    /// room for the writes is made once per query in 2D, once per row of cells in 3D
    /// (each measured faster there, docs/measurements.md 2026-12-22 third session).
    #[inline(always)]
    pub fn gather_into(&self, q: &Vector<D>, radius: f64, out: &mut Vec<(u32, f64)>) {
        let r2max = radius * radius;
        if D == 1 {
            self.rows(q, radius, |a, b| {
                for (xj, &j) in self.xs[a..b].iter().zip(&self.sorted[a..b]) {
                    let d = q[0] - xj[0];
                    if d * d < r2max {
                        out.push((j, d * d));
                    }
                }
            });
            return;
        }
        if D > 2 {
            // row by row (measured on `sedov3d`: 7 % faster than room for the whole block)
            self.rows(q, radius, |a, b| {
                let mut len = out.len();
                out.resize(len + (b - a), (0, 0.0));
                for (xj, &j) in self.xs[a..b].iter().zip(&self.sorted[a..b]) {
                    let r2 = dist2(q, xj);
                    out[len] = (j, r2);
                    len += (r2 < r2max) as usize;
                }
                out.truncate(len);
            });
            return;
        }
        // 2D: room for every scanned entry at once, then each row written into it (the
        // 50 x 50 chamber 2-3 % faster than row by row, the same bits)
        let mut scanned = 0;
        self.rows(q, radius, |a, b| scanned += b - a);
        let start = out.len();
        out.resize(start + scanned, (0, 0.0));
        let room = &mut out[start..];
        let mut len = 0;
        self.rows(q, radius, |a, b| {
            for (xj, &j) in self.xs[a..b].iter().zip(&self.sorted[a..b]) {
                let r2 = dist2(q, xj);
                room[len] = (j, r2);
                len += (r2 < r2max) as usize;
            }
        });
        out.truncate(start + len);
    }

    /// Calls `f(a, b)` for each row of the cells that the ball of `radius` around `q`
    /// overlaps, `a..b` its entries in `sorted`/`xs` (an odometer over the cell block; the
    /// innermost axis 0 is contiguous in memory), in cell order.
    #[inline(always)]
    fn rows(&self, q: &Vector<D>, radius: f64, mut f: impl FnMut(usize, usize)) {
        let Some((lo, hi)) = self.block(q, radius) else {
            return;
        };
        let mut idx = lo;
        loop {
            let mut base = 0;
            for k in 1..D {
                base += idx[k] * self.strides[k];
            }
            f(
                self.start[base + lo[0]] as usize,
                self.start[base + hi[0] + 1] as usize,
            );
            let mut k = 1;
            loop {
                if k >= D {
                    return;
                }
                if idx[k] < hi[k] {
                    idx[k] += 1;
                    break;
                }
                idx[k] = lo[k];
                k += 1;
            }
        }
    }
}

/// `|a - b|^2`, summed axis by axis in order (every search of this module sums so).
#[inline(always)]
fn dist2<const D: usize>(a: &Vector<D>, b: &Vector<D>) -> f64 {
    let mut r2 = 0.0;
    for k in 0..D {
        let d = a[k] - b[k];
        r2 += d * d;
    }
    r2
}

/// Cell side for a set of smoothing lengths: twice the median `h`, so that particles with a
/// typical `h` scan `3^D` cells and those with a large `h` scan more (the search stays O(N)
/// when `h` varies by large factors, as across a blast front).
pub fn cell_size(h: &[f64]) -> f64 {
    let mut s: Vec<f64> = h
        .iter()
        .cloned()
        .filter(|x| *x > 0.0 && x.is_finite())
        .collect();
    if s.is_empty() {
        return 1.0;
    }
    let k = s.len() / 2;
    let (_, m, _) = s.select_nth_unstable_by(k, |a, b| a.partial_cmp(b).unwrap());
    2.0 * *m
}

/// Particles per parallel work unit of the gathers (and per storage chunk).
const CHUNK: usize = 512;

impl<const D: usize> Grid<D> {
    /// Cell of a point, as its linear index.
    #[inline(always)]
    pub fn cell_index(&self, p: &Vector<D>) -> usize {
        self.cell_of(p)
    }

    /// The cell index ranges `lo ..= hi` per axis that the ball of `radius` around `q`
    /// overlaps, or `None` when it overlaps no cell: every point within `radius` of `q`
    /// lies in cells `floor(c - R) ..= floor(c + R)` along each axis (cell units,
    /// truncation = floor for values >= 0; every particle's cell coordinate lies in
    /// `[0, dims)`); a small margin covers rounding.
    #[inline(always)]
    fn block(&self, q: &Vector<D>, radius: f64) -> Option<([usize; D], [usize; D])> {
        let rc = radius * self.inv_cell * (1.0 + 1e-12);
        let mut lo = [0usize; D];
        let mut hi = [0usize; D];
        for k in 0..D {
            let c = (q[k] - self.origin[k]) * self.inv_cell;
            let (a, b) = (c - rc, c + rc);
            if b < 0.0 || a >= self.dims[k] as f64 {
                return None;
            }
            lo[k] = a.max(0.0) as usize;
            hi[k] = (b as usize).min(self.dims[k] - 1);
        }
        Some((lo, hi))
    }

    /// Number of cells.
    pub fn cells(&self) -> usize {
        self.start.len() - 1
    }

    /// The smallest of `per_cell` over the cells that the ball of `radius` around `q`
    /// overlaps (infinite where it overlaps none).
    pub fn min_over_ball(&self, q: &Vector<D>, radius: f64, per_cell: &[f64]) -> f64 {
        let Some((lo, hi)) = self.block(q, radius) else {
            return f64::INFINITY;
        };
        let mut best = f64::INFINITY;
        let mut idx = lo;
        loop {
            let mut base = 0;
            for k in 1..D {
                base += idx[k] * self.strides[k];
            }
            for v in &per_cell[base + lo[0]..=base + hi[0]] {
                best = best.min(*v);
            }
            let mut k = 1;
            loop {
                if k >= D {
                    return best;
                }
                if idx[k] < hi[k] {
                    idx[k] += 1;
                    break;
                }
                idx[k] = lo[k];
                k += 1;
            }
        }
    }
}

/// One work unit's share of a compressed list: the entries of its particles and where
/// each particle's entries start.
#[derive(Debug, Clone, Default)]
struct Chunk<T> {
    off: Vec<u32>,
    items: Vec<T>,
}

/// Refills `chunks` in parallel for particles `0..n`: `push(i, items)` appends the
/// entries of particle `i`.
fn fill_chunks<T: Send + Clone>(
    chunks: &mut Vec<Chunk<T>>,
    n: usize,
    push: impl Fn(usize, &mut Vec<T>) + Sync,
) {
    use rayon::prelude::*;
    chunks.resize(
        n.div_ceil(CHUNK),
        Chunk {
            off: Vec::new(),
            items: Vec::new(),
        },
    );
    chunks.par_iter_mut().enumerate().for_each(|(c, ch)| {
        ch.off.clear();
        ch.items.clear();
        ch.off.push(0);
        for i in c * CHUNK..((c + 1) * CHUNK).min(n) {
            push(i, &mut ch.items);
            ch.off.push(ch.items.len() as u32);
        }
    });
}

/// [`fill_chunks`] for a [`NeighbourList`]: `push(i, items, d2)` appends the entries of
/// particle `i` with their squared distances, which are turned into distances (in
/// `dist`, the same places as the entries).
fn fill_list(
    chunks: &mut Vec<Chunk<u32>>,
    dist: &mut Vec<Vec<f64>>,
    n: usize,
    push: impl Fn(usize, &mut Vec<u32>, &mut Vec<f64>) + Sync,
) {
    use rayon::prelude::*;
    let nc = n.div_ceil(CHUNK);
    chunks.resize(
        nc,
        Chunk {
            off: Vec::new(),
            items: Vec::new(),
        },
    );
    dist.resize(nc, Vec::new());
    chunks
        .par_iter_mut()
        .zip(dist.par_iter_mut())
        .enumerate()
        .for_each(|(c, (ch, d))| {
            ch.off.clear();
            ch.items.clear();
            d.clear();
            ch.off.push(0);
            for i in c * CHUNK..((c + 1) * CHUNK).min(n) {
                push(i, &mut ch.items, d);
                ch.off.push(ch.items.len() as u32);
            }
            for r in d.iter_mut() {
                *r = r.sqrt();
            }
        });
}

/// The entries of particle `i` in `chunks`.
#[inline(always)]
fn entries<T>(chunks: &[Chunk<T>], i: usize) -> &[T] {
    let ch = &chunks[i / CHUNK];
    let k = i % CHUNK;
    &ch.items[ch.off[k] as usize..ch.off[k + 1] as usize]
}

/// Candidate partners of every real particle within a radius of its own choosing, with
/// their squared distances, gathered once per step from the grid: the smoothing-length
/// correction counts within them and the pair list is filtered from them.
#[derive(Debug, Clone, Default)]
pub struct Candidates {
    chunks: Vec<Chunk<(u32, f64)>>,
    /// Gather radius of each real particle, m.
    radius: Vec<f64>,
}

impl Candidates {
    /// Gathers, for each real particle `i < n_real`, every particle `j` (self included)
    /// with `|x_i - x_j| < radius(i)`, in cell order. A radius of 0 marks a particle that
    /// is not evaluated in this step (individual time steps, `engine::timebins`): it gets
    /// no candidates and no pair list.
    pub fn gather<const D: usize>(
        &mut self,
        grid: &Grid<D>,
        x: &[Vector<D>],
        n_real: usize,
        radius: impl Fn(usize) -> f64 + Sync,
    ) {
        self.radius.clear();
        self.radius.extend((0..n_real).map(&radius));
        let radii = &self.radius;
        fill_chunks(&mut self.chunks, n_real, |i, items| {
            if radii[i] > 0.0 {
                grid.gather_into(&x[i], radii[i], items);
            }
        });
    }

    /// The candidates `(j, r^2)` of real particle `i` (self included).
    #[inline(always)]
    pub fn of(&self, i: usize) -> &[(u32, f64)] {
        entries(&self.chunks, i)
    }

    /// Heap memory held, bytes.
    pub fn heap_bytes(&self) -> usize {
        self.radius.capacity() * 8
            + self
                .chunks
                .iter()
                .map(|c| c.off.capacity() * 4 + c.items.capacity() * 16)
                .sum::<usize>()
    }

    /// The gather radius of real particle `i`, m (0: not evaluated in this step).
    #[inline(always)]
    pub fn radius(&self, i: usize) -> f64 {
        self.radius[i]
    }

    /// Whether real particle `i` has candidates in this step (a gather radius above 0).
    #[inline(always)]
    pub fn active(&self, i: usize) -> bool {
        self.radius[i] > 0.0
    }
}

/// Interacting pairs of every real particle as a compressed list: `of(i)` are the
/// neighbours `j != i` of real particle `i` (real, fixed or ghost) with
/// `r_ij < 2 max(h_i, h_j)`, in a fixed order (the same for any thread count).
///
/// Built from the [`Candidates`] of each real particle (everything within its gather
/// radius `R_i >= 2 h_i`, in cell order), filtered by the convention, plus the pairs that
/// lie beyond `R_i` but within `2 h_j` of a larger partner `j`. Only the particles whose
/// support can exceed the gather radius of a real particle nearby search for those
/// (a particle whose `2 h_j` is below the smallest `R` of the cells its support overlaps
/// cannot have any): in a smooth flow almost none, beside a large-`h` region its rim.
///
/// With individual time steps only the particles evaluated in the step (those with
/// candidates, [`Candidates::active`]) have a list ([`NeighbourList::listed`]); the others'
/// lists are empty and their rates are kept from their last evaluation.
#[derive(Debug, Clone, Default)]
pub struct NeighbourList {
    chunks: Vec<Chunk<u32>>,
    /// The distance `r_ij` (m) of each entry of `chunks`, in the same places: the root of
    /// the squared distance the gather computed, `(x_i - x_j)^2` summed over the axes in
    /// order, which is what every pair loop computed again before (so that reading it
    /// here changes no bit).
    dist: Vec<Vec<f64>>,
    /// Whether each real particle has a list in this step.
    listed: Vec<bool>,
    /// Candidates of the lists built without given candidates (radius `2 h_i`).
    own: Candidates,
    /// Per grid cell, the smallest gather radius of the real particles in it.
    r_min: Vec<f64>,
    extra: Vec<Vec<(u32, f64)>>,
    pairs: usize,
}

impl NeighbourList {
    /// Neighbours of real particle `i`.
    #[inline(always)]
    pub fn of(&self, i: usize) -> &[u32] {
        entries(&self.chunks, i)
    }

    /// The distances `r_ij` (m) of the neighbours of real particle `i`, in the order of
    /// [`NeighbourList::of`].
    #[inline(always)]
    pub fn dist_of(&self, i: usize) -> &[f64] {
        let k = i % CHUNK;
        let ch = &self.chunks[i / CHUNK];
        &self.dist[i / CHUNK][ch.off[k] as usize..ch.off[k + 1] as usize]
    }

    /// Number of pairs stored (each pair counted from both real sides).
    pub fn pairs(&self) -> usize {
        self.pairs
    }

    /// Whether real particle `i` is evaluated in this step (has a list): every real
    /// particle with global steps, the active ones with individual steps.
    #[inline(always)]
    pub fn listed(&self, i: usize) -> bool {
        self.listed[i]
    }

    /// Whether every real particle has a list (no particle is inactive in this step).
    pub fn complete(&self) -> bool {
        self.listed.iter().all(|&l| l)
    }

    /// Heap memory held, bytes.
    pub fn heap_bytes(&self) -> usize {
        self.chunks
            .iter()
            .map(|c| (c.off.capacity() + c.items.capacity()) * 4)
            .sum::<usize>()
            + self.dist.iter().map(|d| d.capacity() * 8).sum::<usize>()
            + self.own.heap_bytes()
            + self.r_min.capacity() * 8
            + self.listed.capacity()
            + self
                .extra
                .iter()
                .map(|e| e.capacity() * 16 + 24)
                .sum::<usize>()
    }

    /// Rebuilds the lists for `x`, `h` (all particles) with `n_real` real particles first,
    /// gathering candidates within `2 h_i`.
    pub fn rebuild<const D: usize>(
        &mut self,
        grid: &Grid<D>,
        x: &[Vector<D>],
        h: &[f64],
        n_real: usize,
    ) {
        let mut own = std::mem::take(&mut self.own);
        own.gather(grid, x, n_real, |i| 2.0 * h[i] * (1.0 + 1e-12));
        self.rebuild_from(grid, &own, x, h, n_real);
        self.own = own;
    }

    /// Rebuilds the lists from `cands`, gathered at the same positions with radii of at
    /// least `2 h_i`.
    pub fn rebuild_from<const D: usize>(
        &mut self,
        grid: &Grid<D>,
        cands: &Candidates,
        x: &[Vector<D>],
        h: &[f64],
        n_real: usize,
    ) {
        use rayon::prelude::*;
        // the pairs beyond a real particle's gather radius, found from the larger side:
        // particle j must search only if a real m with R_m <= r_mj < 2 h_j can exist
        self.r_min.clear();
        self.r_min.resize(grid.cells(), f64::INFINITY);
        for i in (0..n_real).filter(|&i| cands.active(i)) {
            let c = grid.cell_index(&x[i]);
            self.r_min[c] = self.r_min[c].min(cands.radius(i));
        }
        let r_min = &self.r_min;
        let n = x.len();
        let found: Vec<Vec<(u32, u32, f64)>> = (0..n.div_ceil(CHUNK))
            .into_par_iter()
            .map(|c| {
                let mut out = Vec::new();
                for j in c * CHUNK..((c + 1) * CHUNK).min(n) {
                    let reach = 2.0 * h[j];
                    if reach < grid.min_over_ball(&x[j], reach, r_min) {
                        continue;
                    }
                    // the same r2 as in m's gather: (a - b)^2 = (b - a)^2 exactly
                    let mut add = |m: usize, r2: f64| {
                        if m < n_real && m != j && r2 < reach * reach {
                            let rm = cands.radius(m);
                            if rm > 0.0 && r2 >= rm * rm {
                                out.push((m as u32, j as u32, r2));
                            }
                        }
                    };
                    if j < n_real && cands.radius(j) >= reach {
                        // a real particle's own candidates cover its support
                        for &(m, r2) in cands.of(j) {
                            add(m as usize, r2);
                        }
                    } else {
                        grid.for_each_within(&x[j], reach, |m, _, r2| add(m, r2));
                    }
                }
                out
            })
            .collect();
        self.extra.resize(n_real, Vec::new());
        self.extra.iter_mut().for_each(|e| e.clear());
        for (m, j, r2) in found.into_iter().flatten() {
            self.extra[m as usize].push((j, r2));
        }
        self.listed.clear();
        self.listed.extend((0..n_real).map(|i| cands.active(i)));
        let extra = &self.extra;
        // the entries with their squared distances, then the roots in one pass
        fill_list(&mut self.chunks, &mut self.dist, n_real, |i, items, d2| {
            let hi = h[i];
            let c = cands.of(i);
            if D == 1 {
                for &(j, r2) in c {
                    let hm = hi.max(h[j as usize]);
                    if j as usize != i && r2 < 4.0 * hm * hm {
                        items.push(j);
                        d2.push(r2);
                    }
                }
            } else {
                // branch-free filter (as in Grid::gather_into)
                let mut len = items.len();
                items.resize(len + c.len(), 0);
                d2.resize(len + c.len(), 0.0);
                for &(j, r2) in c {
                    let hm = hi.max(h[j as usize]);
                    items[len] = j;
                    d2[len] = r2;
                    len += (j as usize != i && r2 < 4.0 * hm * hm) as usize;
                }
                items.truncate(len);
                d2.truncate(len);
            }
            for &(j, r2) in &extra[i] {
                items.push(j);
                d2.push(r2);
            }
        });
        self.pairs = self.chunks.iter().map(|c| c.items.len()).sum();
    }
}

/// All pairs `(i, j)`, `i != j`, with `i < n_query` that interact (the support convention
/// above), from [`NeighbourList`]; each list sorted. Used by tests and tools.
pub fn pair_lists<const D: usize>(x: &[Vector<D>], h: &[f64], n_query: usize) -> Vec<Vec<usize>> {
    let grid = Grid::build(x, cell_size(h));
    let mut nl = NeighbourList::default();
    nl.rebuild(&grid, x, h, n_query);
    (0..n_query)
        .map(|i| {
            let mut l: Vec<usize> = nl.of(i).iter().map(|&j| j as usize).collect();
            l.sort_unstable();
            l
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn brute<const D: usize>(x: &[Vector<D>], h: &[f64]) -> Vec<Vec<usize>> {
        (0..x.len())
            .map(|i| {
                (0..x.len())
                    .filter(|&j| {
                        let hm = h[i].max(h[j]);
                        j != i
                            && crate::vector::norm2(&crate::vector::sub(&x[i], &x[j]))
                                < 4.0 * hm * hm
                    })
                    .collect()
            })
            .collect()
    }

    fn cloud<const D: usize>(pts: &[(Vec<f64>, f64)]) -> (Vec<Vector<D>>, Vec<f64>) {
        let x = pts
            .iter()
            .map(|(p, _)| {
                let mut a = [0.0; D];
                a.copy_from_slice(&p[..D]);
                a
            })
            .collect();
        let h = pts.iter().map(|(_, h)| *h).collect();
        (x, h)
    }

    fn strategy() -> impl Strategy<Value = Vec<(Vec<f64>, f64)>> {
        prop::collection::vec(
            (prop::collection::vec(-1.0f64..1.0, 3), 0.005f64..0.12),
            1..400,
        )
    }

    /// [`Grid::gather_into`] (branch-free in 2D and 3D, plain in 1D) returns what the
    /// closure scan [`Grid::for_each_within`] finds, in the same order, appended to what
    /// `out` held; the radius of each query is four times the point's `h`.
    fn gather_equals_scan<const D: usize>(pts: &[(Vec<f64>, f64)]) -> Result<(), TestCaseError> {
        let (x, h) = cloud::<D>(pts);
        let grid = Grid::build(&x, cell_size(&h));
        for (q, &hq) in x.iter().zip(&h) {
            let mut a = vec![(7, 1.0)];
            grid.for_each_within(q, 4.0 * hq, |j, _, r2| a.push((j as u32, r2)));
            let mut b = vec![(7, 1.0)];
            grid.gather_into(q, 4.0 * hq, &mut b);
            prop_assert_eq!(&a, &b);
        }
        Ok(())
    }

    /// Every entry's stored distance is the root of its squared distance summed axis by
    /// axis, bit for bit (the pair loops read it instead of computing it again), also for
    /// the pairs found from the larger partner's side (smoothing lengths that differ by up
    /// to 24 times).
    fn distances_are_exact<const D: usize>(pts: &[(Vec<f64>, f64)]) -> Result<(), TestCaseError> {
        let (x, h) = cloud::<D>(pts);
        let grid = Grid::build(&x, cell_size(&h));
        let mut nl = NeighbourList::default();
        nl.rebuild(&grid, &x, &h, x.len());
        for i in 0..x.len() {
            prop_assert_eq!(nl.of(i).len(), nl.dist_of(i).len());
            for (&j, &r) in nl.of(i).iter().zip(nl.dist_of(i)) {
                let d = crate::vector::sub(&x[i], &x[j as usize]);
                prop_assert_eq!(r.to_bits(), crate::vector::norm2(&d).sqrt().to_bits());
            }
        }
        Ok(())
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(40))]
        #[test]
        fn list_distances_are_exact(pts in strategy()) {
            distances_are_exact::<1>(&pts)?;
            distances_are_exact::<2>(&pts)?;
            distances_are_exact::<3>(&pts)?;
        }
        #[test]
        fn gather_into_equals_the_scan(pts in strategy()) {
            gather_equals_scan::<1>(&pts)?;
            gather_equals_scan::<2>(&pts)?;
            gather_equals_scan::<3>(&pts)?;
        }
        #[test]
        fn grid_pairs_equal_brute_force_1d(pts in strategy()) {
            let (x, h) = cloud::<1>(&pts);
            prop_assert_eq!(pair_lists(&x, &h, x.len()), brute(&x, &h));
        }
        #[test]
        fn grid_pairs_equal_brute_force_2d(pts in strategy()) {
            let (x, h) = cloud::<2>(&pts);
            prop_assert_eq!(pair_lists(&x, &h, x.len()), brute(&x, &h));
        }
        #[test]
        fn grid_pairs_equal_brute_force_3d(pts in strategy()) {
            let (x, h) = cloud::<3>(&pts);
            prop_assert_eq!(pair_lists(&x, &h, x.len()), brute(&x, &h));
        }
    }

    #[test]
    fn coarsened_grid_still_finds_all_pairs() {
        // Two far-apart clusters force the cell size to grow (cell cap); pairs must survive.
        let mut x: Vec<Vector<2>> = Vec::new();
        for i in 0..50 {
            x.push([i as f64 * 0.01, 0.0]);
            x.push([1.0e4 + i as f64 * 0.01, 5.0e3]);
        }
        let h = vec![0.012; x.len()];
        assert_eq!(pair_lists(&x, &h, x.len()), brute(&x, &h));
    }
}
