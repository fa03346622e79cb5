//! Particle layouts and shapes: the cell edges of a uniform lattice and of a graded
//! (geometrically stretched) grid, and the geometry of the region shapes (inside test,
//! bounding box, volume).

use crate::physics::kernel;
use crate::setup::schema::Shape;

/// Largest number of lattice sites of one region.
const MAX_SITES: f64 = 5.0e7;

/// Per-axis cell edges of a uniform lattice of `spacing` over the box `[lo, hi]`: the
/// number of cells along each axis rounded (at least one), the spacing adjusted so that the
/// box is filled exactly. `None` when that gives more than 5e7 sites (checked before
/// anything is allocated).
pub(crate) fn lattice_edges(lo: &[f64], hi: &[f64], spacing: f64) -> Option<Vec<Vec<f64>>> {
    let d = lo.len();
    let sites = (0..d).try_fold(1.0f64, |acc, a| {
        let n = ((hi[a] - lo[a]) / spacing).round().max(1.0);
        (spacing > 0.0 && n.is_finite()).then_some(acc * n)
    });
    if !sites.is_some_and(|s| s <= MAX_SITES) {
        return None;
    }
    Some(
        (0..d)
            .map(|a| {
                let n = ((hi[a] - lo[a]) / spacing).round().max(1.0) as usize;
                (0..=n)
                    .map(|k| lo[a] + (hi[a] - lo[a]) * k as f64 / n as f64)
                    .collect()
            })
            .collect(),
    )
}

/// Cell edges along one axis from `o` outward in both directions with widths
/// `dx f^k`, covering `[lo, hi]`.
/// `None` when more than `MAX_EDGES` cells would be needed along the axis.
pub(crate) fn stretched_edges(
    o: f64,
    dx: f64,
    f: f64,
    breaks: &[f64],
    lo: f64,
    hi: f64,
) -> Option<Vec<f64>> {
    const MAX_EDGES: usize = 10_000_000;
    let mut up = vec![o];
    let mut ahead: Vec<f64> = breaks.iter().copied().filter(|&b| b > o).collect();
    ahead.sort_by(f64::total_cmp);
    ahead.dedup();
    // Each break takes the place of the nearest edge of the natural progression
    // o + dx (f^k - 1)/(f - 1) (at least one cell after the previous break); the cells in
    // between keep their natural widths, scaled to fill the segment exactly.
    let natural_edge = |k: f64| {
        if f > 1.0 {
            dx * (f.powf(k) - 1.0) / (f - 1.0)
        } else {
            dx * k
        }
    };
    let nearest = |len: f64| {
        if f > 1.0 {
            (1.0 + len * (f - 1.0) / dx).ln() / f.ln()
        } else {
            len / dx
        }
        .round()
    };
    let mut k_prev = 0usize;
    for b in ahead {
        if *up.last().unwrap() >= hi {
            break;
        }
        let k = nearest(b - o).max(k_prev as f64 + 1.0);
        if !(k < MAX_EDGES as f64) {
            return None;
        }
        let k = k as usize;
        let a = *up.last().unwrap();
        let (na, nb) = (natural_edge(k_prev as f64), natural_edge(k as f64));
        let s = (b - a) / (nb - na);
        for j in k_prev + 1..k {
            up.push(a + s * (natural_edge(j as f64) - na));
        }
        up.push(b);
        k_prev = k;
    }
    let mut w = dx * f.powi(k_prev as i32);
    while *up.last().unwrap() < hi {
        let e = up.last().unwrap() + w;
        up.push(e);
        w *= f;
        if up.len() > MAX_EDGES {
            return None;
        }
    }
    let mut down = Vec::new();
    let (mut e, mut w) = (o, dx);
    while e > lo {
        e -= w;
        down.push(e);
        w *= f;
        if down.len() > MAX_EDGES {
            return None;
        }
    }
    down.reverse();
    down.extend(up);
    Some(down)
}

pub use crate::engine::refine::SpacingField;

/// The shell edges (L-infinity radii, m, from 0 to at least `end`) of a graded layout: the
/// natural progression `r_{k+1} = r_k + w(r_k + w/2)` of the field `w` (the width taken at
/// the shell's middle, by one fixed-point step), with every break moved onto its nearest
/// edge and the shells between two breaks scaled to fill them exactly. `None` when more
/// than 1e7 shells would be needed.
pub(crate) fn graded_shell_edges(
    field: &SpacingField,
    breaks: &[f64],
    end: f64,
) -> Option<Vec<f64>> {
    const MAX_SHELLS: usize = 10_000_000;
    let mut ahead: Vec<f64> = breaks.iter().copied().filter(|&b| b > 0.0).collect();
    ahead.push(end);
    ahead.sort_by(f64::total_cmp);
    ahead.dedup();
    let last = *ahead.last().unwrap();
    // the natural edges, past the last break
    let mut natural = vec![0.0f64];
    while *natural.last().unwrap() < last * (1.0 + 1e-12) + field.at(last) {
        let r = *natural.last().unwrap();
        let w0 = field.at(r);
        let w = field.at(r + 0.5 * w0);
        if !(w > 0.0) || natural.len() > MAX_SHELLS {
            return None;
        }
        natural.push(r + w);
    }
    let mut edges = vec![0.0];
    let mut k_prev = 0usize;
    for b in ahead {
        // the natural edge nearest to b, at least one shell after the previous break
        let k = (k_prev + 1..natural.len())
            .min_by(|&i, &j| (natural[i] - b).abs().total_cmp(&(natural[j] - b).abs()))?;
        let a = *edges.last().unwrap();
        let (na, nb) = (natural[k_prev], natural[k]);
        let s = (b - a) / (nb - na);
        for &e in &natural[k_prev + 1..k] {
            edges.push(a + s * (e - na));
        }
        edges.push(b);
        k_prev = k;
    }
    Some(edges)
}

/// The cells of a graded layout with its corner at `origin` filling the positive orthant
/// out to the L-infinity radius `end` (the last of `edges`), as `(centre, volume)`: the
/// shell between the radii `r_k` and `r_{k+1}` (width `w`) is cut into `D` boxes, box `a`
/// holding the points whose largest coordinate index at or beyond `r_k` is `a` (`x_a` in
/// `[r_k, r_{k+1})`, `x_b < r_k` for `b > a`, `x_b < r_{k+1}` for `b < a`), and each box
/// into `round(length / w)` cells along each of its other axes. A run of shells of equal
/// width is therefore the uniform lattice of that width.
pub(crate) fn graded_cells<const D: usize>(origin: &[f64], edges: &[f64]) -> Vec<([f64; D], f64)> {
    let mut cells = Vec::new();
    for s in edges.windows(2) {
        let (r0, r1) = (s[0], s[1]);
        let w = r1 - r0;
        for a in 0..D {
            // per axis: the interval of this box
            let span: [(f64, f64); D] = std::array::from_fn(|b| match b.cmp(&a) {
                std::cmp::Ordering::Equal => (r0, r1),
                std::cmp::Ordering::Greater => (0.0, r0),
                std::cmp::Ordering::Less => (0.0, r1),
            });
            if span.iter().any(|&(lo, hi)| !(hi > lo)) {
                continue;
            }
            let n: [usize; D] = std::array::from_fn(|b| {
                if b == a {
                    1
                } else {
                    ((span[b].1 - span[b].0) / w).round().max(1.0) as usize
                }
            });
            let widths: [f64; D] = std::array::from_fn(|b| (span[b].1 - span[b].0) / n[b] as f64);
            let vol: f64 = widths.iter().product();
            let total: usize = n.iter().product();
            for mut idx in 0..total {
                let mut x = [0.0; D];
                for b in 0..D {
                    let i = idx % n[b];
                    idx /= n[b];
                    x[b] = origin[b] + span[b].0 + (i as f64 + 0.5) * widths[b];
                }
                cells.push((x, vol));
            }
        }
    }
    cells
}

impl Shape {
    /// Whether the point `x` lies inside: `min <= x < max` for a box, `r < radius` for a
    /// ball, `inner <= r < outer` for a shell.
    pub(crate) fn contains(&self, x: &[f64]) -> bool {
        match self {
            Shape::Box { min, max } => x
                .iter()
                .zip(min.iter().zip(max))
                .all(|(&a, (&lo, &hi))| a >= lo && a < hi),
            Shape::Sphere { center, radius } => dist(x, center) < *radius,
            Shape::Shell {
                center,
                inner,
                outer,
            } => {
                let r = dist(x, center);
                r >= *inner && r < *outer
            }
        }
    }
    /// The bounding box (lower and upper corners), m.
    pub(crate) fn bounds(&self) -> (Vec<f64>, Vec<f64>) {
        match self {
            Shape::Box { min, max } => (min.clone(), max.clone()),
            Shape::Sphere { center, radius: r }
            | Shape::Shell {
                center, outer: r, ..
            } => (
                center.iter().map(|c| c - r).collect(),
                center.iter().map(|c| c + r).collect(),
            ),
        }
    }
    /// Volume, m^d.
    pub(crate) fn volume(&self, d: usize) -> f64 {
        let ball = |r: f64| kernel::unit_ball_volume(d) * r.powi(d as i32);
        match self {
            Shape::Box { min, max } => min.iter().zip(max).map(|(a, b)| b - a).product(),
            Shape::Sphere { radius, .. } => ball(*radius),
            Shape::Shell { inner, outer, .. } => ball(*outer) - ball(*inner),
        }
    }
    /// The vector-valued keys of the shape, for the dimension check.
    pub(crate) fn vectors(&self) -> Vec<(&'static str, &Vec<f64>)> {
        match self {
            Shape::Box { min, max } => vec![("min", min), ("max", max)],
            Shape::Sphere { center, .. } | Shape::Shell { center, .. } => vec![("center", center)],
        }
    }
}

/// Euclidean distance, m.
fn dist(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y) * (x - y))
        .sum::<f64>()
        .sqrt()
}

/// Source text of a case with where it came from.
#[derive(Debug, Clone)]
pub struct CaseSource {
    /// File name (or `builtin:NAME`).
    pub file: String,
    pub text: String,
}

#[cfg(test)]
mod tests {
    use crate::setup::case::CaseSource;
    use crate::setup::tests::src;

    #[test]
    fn stretched_layout_fills_the_region_with_its_mass() {
        let base = CaseSource::resolve("sedov2d").unwrap().text;
        let txt = base.replacen(
            "e = 1.0e-5",
            "e = 1.0e-5\nlayout = { type = \"stretched\", origin = [0.0, 0.0], spacing = 0.004, factor = 1.02 }",
            1,
        );
        let s = src(&txt);
        let c = s.parse(&[]).unwrap();
        let b = s.build::<2>(&c).unwrap();
        let p = &b.sim.particles;
        // mass = rho x area of the cells inside the box (cells straddling the edge are kept
        // when their centre is inside, so compare with the covered area)
        let m: f64 = p.m.iter().sum();
        assert!((m - 0.25).abs() < 0.05 * 0.25, "mass {m}");
        // spacing grows by the factor: the second cell is 1.02 times the first
        let mut xs: Vec<f64> = p.x.iter().filter(|x| x[1] < 0.004).map(|x| x[0]).collect();
        xs.sort_by(|a, b| a.partial_cmp(b).unwrap());
        let d1 = xs[1] - xs[0];
        let d2 = xs[2] - xs[1];
        assert!((d2 / d1 - 1.02).abs() < 1e-9, "{d1} {d2}");
        assert!((xs[0] - 0.002).abs() < 1e-12);
    }
}
