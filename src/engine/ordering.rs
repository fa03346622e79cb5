//! The order of the real particles in memory: along a Morton (Z-order) curve of cells,
//! so that neighbours in space are neighbours in the arrays.
//!
//! Every pass over the pairs reads each particle's neighbours' records; in the order the
//! particles were made (row by row, region by region), and more so once a blast has
//! mixed them, those records lie far apart in memory and most reads miss the caches.
//! Measured (2026-12-21, this machine, one thread): the 100 x 100 chamber's first 20 us
//! took 20.0 s in the order of the setup and 27.5 s with the particles shuffled at random.
//! The time loop ([`crate::engine::integrate`]) sorts the particles along the curve every
//! [`REORDER_EVERY`] steps; the order is a function of the positions alone, so it is the
//! same for any thread count, and a particle keeps its identity (`Particles::id`), by
//! which the outputs are written.

use crate::vector::Vector;

/// Steps between two reorderings (2D and 3D, one global step). A particle moves by at
/// most a fraction of its smoothing length per step, so the order stays good for many
/// steps; a sort costs about as much as one pass over the particles.
pub const REORDER_EVERY: u64 = 50;

/// Bits per axis of the Morton key (`D` axes in 64 bits).
const fn bits(d: usize) -> u32 {
    if d <= 2 {
        32
    } else {
        64 / d as u32
    }
}

/// Spreads the low `b` bits of `v` so that bit `k` goes to bit `k d` (for a key of `d`
/// interleaved axes).
fn spread(v: u64, d: usize, b: u32) -> u64 {
    let mut out = 0u64;
    for k in 0..b as usize {
        out |= ((v >> k) & 1) << (k * d);
    }
    out
}

/// The Morton key of position `x` on cells of side `cell` from the corner `lo`.
fn key<const D: usize>(x: &Vector<D>, lo: &Vector<D>, cell: f64) -> u64 {
    let b = bits(D);
    let max = (1u64 << b) - 1;
    let mut k = 0u64;
    for a in 0..D {
        let c = ((x[a] - lo[a]) / cell).floor();
        let c = if c.is_finite() && c > 0.0 {
            (c as u64).min(max)
        } else {
            0
        };
        k |= spread(c, D, b) << a;
    }
    k
}

/// The order of the points `x` along the Morton curve of cells of side `cell` (m):
/// `order[k]` is the index of the point that goes to place `k`. Points of one cell keep
/// their relative order (a stable sort), so that the order depends on the positions and
/// the present order only.
pub fn morton_order<const D: usize>(x: &[Vector<D>], cell: f64) -> Vec<usize> {
    let mut lo = [f64::INFINITY; D];
    for p in x {
        for a in 0..D {
            lo[a] = lo[a].min(p[a]);
        }
    }
    let cell = if cell > 0.0 && cell.is_finite() {
        cell
    } else {
        1.0
    };
    let mut keyed: Vec<(u64, usize)> = x
        .iter()
        .enumerate()
        .map(|(i, p)| (key(p, &lo, cell), i))
        .collect();
    keyed.sort_by_key(|&(k, _)| k);
    keyed.into_iter().map(|(_, i)| i).collect()
}

/// `v[k] = old v[order[k]]` for the first `order.len()` entries of `v` (the rest kept).
pub fn permute<T: Copy>(v: &mut [T], order: &[usize]) {
    if v.len() < order.len() {
        return;
    }
    let old: Vec<T> = v[..order.len()].to_vec();
    for (slot, &from) in v.iter_mut().zip(order) {
        *slot = old[from];
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The order is a permutation, and each point's key is at least its predecessor's
    /// (checked against the keys computed one by one).
    #[test]
    fn morton_order_is_a_sorted_permutation() {
        let mut z = 7u64;
        let mut rnd = || {
            z = z
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (z >> 11) as f64 / (1u64 << 53) as f64
        };
        let x: Vec<[f64; 2]> = (0..500).map(|_| [rnd(), rnd() - 0.5]).collect();
        let order = morton_order(&x, 0.05);
        let mut seen = vec![false; x.len()];
        for &i in &order {
            assert!(!seen[i]);
            seen[i] = true;
        }
        let lo = [
            x.iter().map(|p| p[0]).fold(f64::INFINITY, f64::min),
            x.iter().map(|p| p[1]).fold(f64::INFINITY, f64::min),
        ];
        for w in order.windows(2) {
            assert!(key(&x[w[0]], &lo, 0.05) <= key(&x[w[1]], &lo, 0.05));
        }
    }

    /// In a cell grid of 2^k x 2^k cells the Morton curve visits the four quadrants one
    /// after the other: every point of the first quarter of the order lies in the lower
    /// left quadrant.
    #[test]
    fn the_curve_fills_one_quadrant_before_the_next() {
        let x: Vec<[f64; 2]> = (0..64)
            .flat_map(|i| (0..64).map(move |j| [i as f64 + 0.5, j as f64 + 0.5]))
            .collect();
        let order = morton_order(&x, 1.0);
        for &i in &order[..1024] {
            assert!(x[i][0] < 32.0 && x[i][1] < 32.0);
        }
        for &i in &order[3072..] {
            assert!(x[i][0] > 32.0 && x[i][1] > 32.0);
        }
    }

    #[test]
    fn permute_moves_entries_to_their_places() {
        let mut v = [10, 11, 12, 13, 99];
        permute(&mut v, &[2, 0, 3, 1]);
        assert_eq!(v, [12, 10, 13, 11, 99]);
    }
}
