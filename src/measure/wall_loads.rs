//! Wall loads: the pressure the fluid exerts on each rigid wall, as a structure would feel
//! it, from the wall's own forces on the particles (docs/boundaries.md, "Wall loads").
//!
//! A wall acts on the fluid through its mirror particles (the ghosts' pair forces,
//! [`crate::physics::scheme::Rates::mirror_dv`]) and its type-I repulsion
//! ([`crate::engine::integrate::Simulation::repulsion_acceleration`]). By Newton's third
//! law the fluid pushes the wall back with the opposite force; summed over the particles
//! whose position along the wall lies in a segment and divided by the segment's measure
//! (1 m^2 in 1D, its length times 1 m in 2D, its area in 3D), it is the mean pressure on
//! that segment, Pa:
//!
//! `p_seg = -(1/A) sum_i m_i (a_mirror,i + a_repulsion,i) . n`, `n` the wall's outward normal.
//!
//! Each segment's record is a [`GaugeTrace`], so that it reports the same measures as a
//! pressure gauge: the peak (the reflected pressure), the arrival, the impulse and the
//! positive phase.

use crate::engine::boundary::{FaceKind, Plane};
use crate::engine::integrate::Simulation;
use crate::measure::gauges::{GaugeTrace, Incident};
use crate::measure::summary::{finite, WallLoadSummary};
use crate::physics::scheme::Geometry;
use crate::vector::Vector;

/// The segments of one wall: equal boxes along the wall's axes, numbered with the first
/// axis along the wall fastest.
#[derive(Debug, Clone)]
pub struct WallGrid<const D: usize> {
    /// Index of the wall's plane in the simulation's planes.
    pub plane: usize,
    /// Index of the wall's first segment in [`WallLoads::traces`].
    pub first: usize,
    /// The wall's lower corner, its segments' lengths and counts per axis (the normal
    /// axis: one segment of length 0).
    pub lo: Vector<D>,
    pub step: Vector<D>,
    pub count: [usize; D],
    /// A segment's measure, m^(d-1) (1 in 1D).
    pub area: f64,
}

impl<const D: usize> WallGrid<D> {
    /// Spreads `value` over the segments that the particle at `x` covers, a box of side
    /// `side` (m) centred on it along the wall (clamped to the wall's ends), in proportion
    /// to the overlap: so that a segment's load does not depend on how many particle
    /// centres happen to fall in it. Adds to `out` (indexed as [`WallLoads::traces`]).
    fn spread(&self, x: &Vector<D>, side: f64, value: f64, out: &mut [f64]) {
        // (segment index offset, weight) along each axis of the wall, then their product
        let mut cells: Vec<(usize, f64)> = vec![(0, 1.0)];
        let mut stride = 1;
        for a in 0..D {
            let n = self.count[a];
            if n > 1 || self.step[a] > 0.0 {
                let end = self.lo[a] + n as f64 * self.step[a];
                let half = 0.5 * side.min(end - self.lo[a]);
                // the box, moved inside the wall where it overhangs an end
                let c = x[a].clamp(self.lo[a] + half, end - half);
                let (b0, b1) = (c - half, c + half);
                let mut along = Vec::new();
                if half > 0.0 {
                    let first =
                        (((b0 - self.lo[a]) / self.step[a]).floor().max(0.0) as usize).min(n - 1);
                    for k in first..n {
                        let (s0, s1) = (
                            self.lo[a] + k as f64 * self.step[a],
                            self.lo[a] + (k + 1) as f64 * self.step[a],
                        );
                        if s0 >= b1 {
                            break;
                        }
                        let overlap = s1.min(b1) - s0.max(b0);
                        if overlap > 0.0 {
                            along.push((k, overlap / (b1 - b0)));
                        }
                    }
                }
                if along.is_empty() {
                    let k = ((c - self.lo[a]) / self.step[a]).floor().max(0.0) as usize;
                    along.push((k.min(n - 1), 1.0));
                }
                cells = cells
                    .iter()
                    .flat_map(|&(i, w)| along.iter().map(move |&(k, v)| (i + k * stride, w * v)))
                    .collect();
            }
            stride *= n;
        }
        for (i, w) in cells {
            out[self.first + i] += w * value;
        }
    }
}

/// The wall segments of a run and their pressure records.
#[derive(Debug, Clone, Default)]
pub struct WallLoads<const D: usize> {
    pub walls: Vec<WallGrid<D>>,
    /// Sample times, s.
    pub times: Vec<f64>,
    /// One record per segment (named `FACE@AXIS=CENTRE;...`, positioned at its centre).
    pub traces: Vec<GaugeTrace>,
}

/// The faces that carry a wall load: the rigid walls (`wall`, `no_slip`); a symmetry
/// plane is not a structure.
fn is_wall(pl: &Plane) -> bool {
    matches!(pl.kind, FaceKind::Wall | FaceKind::NoSlip)
}

const AXES: [&str; 3] = ["x", "y", "z"];

impl<const D: usize> WallLoads<D> {
    /// The segments of every wall of `sim` within the domain box `[min, max]`, each at
    /// most `segment` m long along each axis of the wall (equal segments covering the
    /// wall; `segment <= 0`: a tenth of the wall's longest side), with their first sample.
    /// None without walls or in quasi-1D geometry (where the particles' masses are not
    /// per unit area of a plane).
    pub fn new(sim: &Simulation<D>, min: &Vector<D>, max: &Vector<D>, segment: f64) -> Self {
        let mut w = WallLoads::default();
        if sim.geometry != Geometry::Planar {
            return w;
        }
        for (k, pl) in sim.planes.iter().enumerate() {
            if !is_wall(pl) {
                continue;
            }
            let longest = (0..D)
                .filter(|&a| a != pl.axis)
                .map(|a| max[a] - min[a])
                .fold(0.0, f64::max);
            let len = if segment > 0.0 {
                segment
            } else {
                longest / 10.0
            };
            let mut count = [1usize; D];
            let mut step = [0.0; D];
            for a in (0..D).filter(|&a| a != pl.axis) {
                let extent = max[a] - min[a];
                count[a] = ((extent / len) * (1.0 - 1e-9)).ceil().max(1.0) as usize;
                step[a] = extent / count[a] as f64;
            }
            let total: usize = count.iter().product();
            let area: f64 = (0..D).filter(|&a| a != pl.axis).map(|a| step[a]).product();
            let face = format!("{}_{}", AXES[pl.axis], if pl.upper { "max" } else { "min" });
            w.walls.push(WallGrid {
                plane: k,
                first: w.traces.len(),
                lo: *min,
                step,
                count,
                area,
            });
            for c in 0..total {
                let mut rest = c;
                let mut centre = [pl.pos; D];
                let mut along = Vec::new();
                for a in (0..D).filter(|&a| a != pl.axis) {
                    centre[a] = min[a] + ((rest % count[a]) as f64 + 0.5) * step[a];
                    rest /= count[a];
                    along.push(format!("{}={:.4}", AXES[a], centre[a]));
                }
                let name = if along.is_empty() {
                    face.clone()
                } else {
                    format!("{face}@{}", along.join(";"))
                };
                w.traces.push(GaugeTrace {
                    name,
                    position: centre.to_vec(),
                    p: Vec::new(),
                    material: Vec::new(),
                });
            }
        }
        w.times.clear();
        if !w.walls.is_empty() {
            w.sample(sim);
        }
        w
    }

    /// Whether the run has wall segments.
    pub fn is_empty(&self) -> bool {
        self.walls.is_empty()
    }

    /// Samples every segment at the current state (rates evaluated).
    pub fn sample(&mut self, sim: &Simulation<D>) {
        if self.walls.is_empty() {
            return;
        }
        let p = self.pressures(sim);
        self.times.push(sim.t);
        for (tr, v) in self.traces.iter_mut().zip(p) {
            tr.p.push(v);
        }
    }

    /// Every segment's measures (as a gauge's, [`GaugeTrace::summary`], with the
    /// chamber's incident-shock window `peak_window`: peak, arrival, impulse, positive
    /// phase) of its record averaged over the last `average` s at each sample
    /// ([`running_mean`]; 0: the samples as they are), and its last pressure.
    pub fn summaries(&self, peak_window: Option<f64>, average: f64) -> Vec<WallLoadSummary> {
        // the walls are in the air: each segment's first reading is the ambient
        let how = peak_window.map(|window| Incident {
            window,
            ambient: 0.0,
        });
        self.traces
            .iter()
            .map(|g| {
                let smooth = GaugeTrace {
                    p: running_mean(&self.times, &g.p, average),
                    ..g.clone()
                };
                WallLoadSummary {
                    load: smooth.summary(&self.times, how),
                    final_p: g.p.last().copied().and_then(finite),
                }
            })
            .collect()
    }
}

/// The mean of the record `p(t)` over the window `[t_k - width, t_k]` at each sample `k`
/// (trapezoidal, the window's start interpolated; shorter at the start of the record;
/// `width <= 0`: `p` itself). A wall load sampled every step holds the single-step
/// impulses of particles struck back by the wall (a heavy products particle: 20 times
/// the reflected pressure for one step of 0.3 us in the 25 x 25 chamber); averaged over
/// a few microseconds, as a transducer or a structure responds, the impulse stays and the
/// peak is the load's.
pub fn running_mean(t: &[f64], p: &[f64], width: f64) -> Vec<f64> {
    if !(width > 0.0) || t.len() < 2 {
        return p.to_vec();
    }
    // cumulative integral, trapezoidal
    let mut cum = vec![0.0; t.len()];
    for k in 1..t.len() {
        let (a, b) = (p[k - 1], p[k]);
        let seg = if a.is_finite() && b.is_finite() {
            0.5 * (a + b) * (t[k] - t[k - 1])
        } else {
            0.0
        };
        cum[k] = cum[k - 1] + seg;
    }
    let at = |x: f64, j: usize| -> f64 {
        // integral up to x, with t[j] <= x <= t[j + 1]
        if j + 1 >= t.len() || x <= t[j] {
            return cum[j];
        }
        let f = (x - t[j]) / (t[j + 1] - t[j]);
        let px = p[j] + f * (p[j + 1] - p[j]);
        let seg = if px.is_finite() && p[j].is_finite() {
            0.5 * (p[j] + px) * (x - t[j])
        } else {
            0.0
        };
        cum[j] + seg
    };
    let mut j = 0;
    (0..t.len())
        .map(|k| {
            let start = t[k] - width;
            if start <= t[0] {
                return if k == 0 { p[0] } else { cum[k] / (t[k] - t[0]) };
            }
            while t[j + 1] < start {
                j += 1;
            }
            (cum[k] - at(start, j)) / width
        })
        .collect()
}

impl<const D: usize> WallLoads<D> {
    /// The mean pressure on each segment at the current state, Pa (see the module doc).
    pub fn pressures(&self, sim: &Simulation<D>) -> Vec<f64> {
        let p = &sim.particles;
        let planes = &sim.planes;
        let mut force = vec![0.0; self.traces.len()];
        for i in 0..p.n_real.min(sim.rates.len()) {
            let rep = sim.repulsion_acceleration(i);
            let mirror = &sim.rates[i].mirror_dv;
            for wall in &self.walls {
                let pl = &planes[wall.plane];
                let a = pl.axis;
                let mut acc = mirror[pl.upper as usize][a];
                // the repulsion along this axis belongs to the nearest repelling plane on it
                if rep[a] != 0.0 && pl.kind.repels() {
                    let d = pl.depth(p.x[i][a]);
                    let nearest = planes
                        .iter()
                        .filter(|q| q.axis == a && q.kind.repels())
                        .all(|q| q.depth(p.x[i][a]) >= d);
                    if nearest {
                        acc += rep[a];
                    }
                }
                if acc != 0.0 {
                    let outward = if pl.upper { 1.0 } else { -1.0 };
                    // the particle's extent along the wall: its volume's side
                    let side = crate::physics::kernel::root_d(p.m[i] / p.rho[i], D);
                    wall.spread(&p.x[i], side, -p.m[i] * acc * outward, &mut force);
                }
            }
        }
        for wall in &self.walls {
            let n: usize = wall.count.iter().product();
            for f in &mut force[wall.first..wall.first + n] {
                *f /= wall.area;
            }
        }
        force
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The running mean of a linear ramp `p = t` over `w` is `t - w/2` once the window
    /// is inside the record, on an uneven sampling; of a constant, the constant.
    #[test]
    fn running_mean_of_a_ramp_lags_it_by_half_the_window() {
        let t: Vec<f64> = (0..400).map(|k| (k as f64).powf(1.3) * 1e-3).collect();
        let w = 0.5;
        let m = running_mean(&t, &t, w);
        for k in 0..t.len() {
            if t[k] > w {
                assert!((m[k] - (t[k] - 0.5 * w)).abs() < 1e-12, "{k}: {}", m[k]);
            }
        }
        let c = running_mean(&t, &vec![3.0; t.len()], w);
        assert!(c.iter().all(|&x| (x - 3.0).abs() < 1e-12));
        assert_eq!(running_mean(&t, &t, 0.0), t);
    }

    /// A spike of one sample keeps its impulse: averaged over `w` it is at most its
    /// impulse (the trapezoids on either side, `S dt`) divided by `w`.
    #[test]
    fn running_mean_spreads_a_spike_over_the_window() {
        let dt = 1e-3;
        let t: Vec<f64> = (0..2000).map(|k| k as f64 * dt).collect();
        let mut p = vec![1.0; t.len()];
        p[1000] = 1001.0;
        let m = running_mean(&t, &p, 0.1);
        let peak = m.iter().cloned().fold(0.0, f64::max);
        let want = 1.0 + 1000.0 * dt / 0.1;
        assert!((peak - want).abs() < 1e-9, "{peak} vs {want}");
    }

    /// Spreading a particle's load over the segments it covers keeps the whole of it,
    /// anywhere along a 2D wall of 7 segments and a 3D wall of 3 x 4 (the weights of the
    /// overlaps sum to 1, by brute force over a grid of positions and sizes), and gives a
    /// box inside one segment to that segment only.
    #[test]
    fn spreading_keeps_a_particles_whole_load() {
        let g2 = WallGrid::<2> {
            plane: 0,
            first: 2,
            lo: [0.5, 0.0],
            step: [0.0, 0.1],
            count: [1, 7],
            area: 0.1,
        };
        let g3 = WallGrid::<3> {
            plane: 0,
            first: 0,
            lo: [0.0, 0.0, 1.0],
            step: [0.2, 0.1, 0.0],
            count: [3, 4, 1],
            area: 0.02,
        };
        for a in 0..50 {
            for s in [1e-4, 0.03, 0.1, 0.25, 2.0] {
                let y = -0.1 + a as f64 * 0.02;
                let mut out = vec![0.0; 9];
                g2.spread(&[0.5, y], s, 1.0, &mut out);
                let sum: f64 = out.iter().sum();
                assert!((sum - 1.0).abs() < 1e-12, "2D y {y} side {s}: {sum}");
                assert!(out[..2].iter().all(|&v| v == 0.0));
                let mut out = vec![0.0; 12];
                g3.spread(&[y * 0.8, 0.35 - y, 1.0], s, 1.0, &mut out);
                let sum: f64 = out.iter().sum();
                assert!((sum - 1.0).abs() < 1e-12, "3D {y} side {s}: {sum}");
            }
        }
        let mut out = vec![0.0; 9];
        g2.spread(&[0.5, 0.35], 0.02, 2.0, &mut out);
        assert_eq!(out[2 + 3], 2.0);
    }
}
