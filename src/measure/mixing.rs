//! Material mixing and mass resolution at interfaces (docs/multimaterial.md section 8):
//! gas particles stranded inside water (`stray_particles` of `summary.json`), the particle
//! count of each material and the largest mass ratio between neighbouring particles.
//!
//! A **stray** gas particle is a real gas particle (air or detonation products) whose
//! `2 D` nearest real particles are all of non-gas materials (water), each of them in bulk
//! water (at least half of its own `2 D` nearest are water): gas that has crossed into a
//! water layer. Water spray in gas is physical and is not counted: neither the spray
//! (only gas particles are tested) nor a gas particle among drops (a drop's nearest are
//! mostly gas). A gas particle with fewer than `2 D` real particles within its kernel
//! support is not counted either. `2 D` is the nearest ring of a square or cubic lattice.

use crate::engine::integrate::Simulation;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// Stray gas particles at one time.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct StraySample {
    /// Time, s.
    pub t: f64,
    /// Gas particles whose `2 D` nearest real particles are all water.
    pub count: usize,
}

/// The largest neighbour mass ratio seen over a run, where and when.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct MassRatio {
    /// `max m_j / m_i` over the real pairs within the kernel support `2 h_i` of `i`.
    pub ratio: f64,
    /// Time of the sample that gave it, s.
    pub t: f64,
    /// The materials of the heavier and the lighter particle.
    pub heavy: String,
    pub light: String,
}

/// `summary.json`'s record of particle counts, neighbour masses and stray gas.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct ResolutionSummary {
    /// Real particles per material at the start.
    pub particles_initial: BTreeMap<String, usize>,
    /// Real particles per material at the end (splitting adds daughters).
    pub particles_final: BTreeMap<String, usize>,
    /// The largest neighbour mass ratio, sampled every [`RATIO_EVERY`] steps and at every
    /// snapshot.
    pub max_neighbour_mass_ratio: MassRatio,
    /// Stray gas particles at each snapshot (runs that hold both gas and water; empty
    /// otherwise).
    pub stray_particles: Vec<StraySample>,
    /// The largest stray count, sampled with the mass ratio (every [`RATIO_EVERY`] steps and
    /// at every snapshot; gas crossing a shield may be in it only for a few microseconds).
    pub stray_max: Option<StraySample>,
    /// The largest neighbour volume ratio `max V_j / V_i` (`V = m / rho`), sampled with the
    /// mass ratio: the invariant of one particle size across materials.
    #[serde(default)]
    pub max_volume_ratio: VolumeRatio,
    /// Whether the shield holds, at each snapshot (runs with an explosive and a liquid).
    #[serde(default)]
    pub shield: Vec<ShieldSample>,
}

/// The largest neighbour volume ratio seen over a run, where and when.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct VolumeRatio {
    /// `max V_j / V_i` over the real pairs within the kernel support `2 h_i` of `i`.
    pub ratio: f64,
    /// Time of the sample that gave it, s.
    pub t: f64,
    /// The materials of the larger and the smaller particle.
    pub large: String,
    pub small: String,
}

/// Products against the liquid around them at one time, per direction sector about the
/// origin (5 degree sectors of the polar angle in 2D; 10 x 10 degree sectors of the polar
/// and azimuthal angles in 3D): the liquid's inner edge in a sector is the smallest
/// radius of its liquid particles there.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ShieldSample {
    /// Time, s.
    pub t: f64,
    /// Products particles beyond the liquid's inner edge of their sector.
    pub products_beyond: usize,
    /// The largest excess of the products' outermost radius over the liquid's inner edge
    /// among the sectors that hold both, m (negative: the products are inside everywhere).
    pub penetration_m: f64,
}

/// Steps between two samples of the neighbour mass ratio.
pub const RATIO_EVERY: u64 = 20;

/// Real particles per material, by name (materials with none are left out).
pub fn particles_by_material<const D: usize>(
    sim: &Simulation<D>,
    names: &[String],
) -> BTreeMap<String, usize> {
    let mut n = vec![0usize; names.len()];
    for &m in &sim.particles.mat[..sim.particles.n_real] {
        n[m as usize] += 1;
    }
    names
        .iter()
        .zip(n)
        .filter(|(_, k)| *k > 0)
        .map(|(s, k)| (s.clone(), k))
        .collect()
}

/// Whether the run holds a gas and a non-gas material, so that gas can stray into water.
pub fn can_stray<const D: usize>(sim: &Simulation<D>) -> bool {
    let gas = sim.gas_materials();
    let p = &sim.particles;
    let (mut g, mut w) = (false, false);
    for &m in &p.mat[..p.n_real] {
        if gas[m as usize] {
            g = true;
        } else {
            w = true;
        }
    }
    g && w
}

/// The `k` nearest real particles of real particle `i` other than itself, within its
/// kernel support `2 h_i`, as `(index, is gas)` (fewer when fewer lie there). Uses the
/// neighbour grid of the last evaluation.
fn nearest<const D: usize>(
    sim: &Simulation<D>,
    gas: &[bool],
    i: usize,
    k: usize,
    near: &mut Vec<(f64, usize, bool)>,
) {
    let p = &sim.particles;
    near.clear();
    sim.grid.for_each_within(&p.x[i], 2.0 * p.h[i], |j, _, r2| {
        if j != i && j < p.n_real {
            near.push((r2, j, gas[p.mat[j] as usize]));
        }
    });
    if near.len() > k {
        near.select_nth_unstable_by(k - 1, |a, b| a.0.total_cmp(&b.0));
        near.truncate(k);
    }
}

/// Stray gas particles of the current state (module doc): gas particles whose `2 D`
/// nearest real particles are all water, each of which has water for at least half of
/// its own `2 D` nearest (bulk water, not spray). Uses the neighbour grid of the last
/// evaluation.
pub fn stray_gas<const D: usize>(sim: &Simulation<D>) -> usize {
    let gas = sim.gas_materials();
    let p = &sim.particles;
    let k = 2 * D;
    let (mut near, mut theirs) = (Vec::with_capacity(64), Vec::with_capacity(64));
    (0..p.n_real)
        .filter(|&i| gas[p.mat[i] as usize])
        .filter(|&i| {
            nearest(sim, &gas, i, k, &mut near);
            near.len() == k
                && near.iter().all(|&(_, _, is_gas)| !is_gas)
                && near.iter().all(|&(_, j, _)| {
                    nearest(sim, &gas, j, k, &mut theirs);
                    let water = theirs.iter().filter(|t| !t.2).count();
                    2 * water >= k
                })
        })
        .count()
}

/// The largest `m_j / m_i` over the real pairs with `|x_i - x_j| < 2 h_i`, with the
/// materials of `j` (heavier) and `i` (lighter); `(1, 0, 0)` for a single particle.
pub fn max_neighbour_mass_ratio<const D: usize>(sim: &Simulation<D>) -> (f64, u16, u16) {
    let p = &sim.particles;
    max_neighbour_ratio(sim, |i| p.m[i])
}

/// The largest `V_j / V_i` (`V = m / rho`) over the same pairs, with the materials of the
/// larger and the smaller particle.
pub fn max_neighbour_volume_ratio<const D: usize>(sim: &Simulation<D>) -> (f64, u16, u16) {
    let p = &sim.particles;
    max_neighbour_ratio(sim, |i| p.m[i] / p.rho[i])
}

/// The largest `q_j / q_i` over the real pairs with `|x_i - x_j| < 2 h_i`.
fn max_neighbour_ratio<const D: usize>(
    sim: &Simulation<D>,
    q: impl Fn(usize) -> f64,
) -> (f64, u16, u16) {
    let p = &sim.particles;
    let mut best = (1.0, 0u16, 0u16);
    if let Some(&m) = p.mat[..p.n_real].first() {
        best = (1.0, m, m);
    }
    for i in 0..p.n_real {
        let qi = q(i);
        sim.grid.for_each_within(&p.x[i], 2.0 * p.h[i], |j, _, _| {
            if j < p.n_real && q(j) > best.0 * qi {
                best = (q(j) / qi, p.mat[j], p.mat[i]);
            }
        });
    }
    best
}

/// The direction sector of `x` about the origin (see [`ShieldSample`]).
fn sector<const D: usize>(x: &[f64; D]) -> usize {
    let deg = |a: f64| a.to_degrees() + 180.0;
    match D {
        1 => usize::from(x[0] >= 0.0),
        2 => (deg(x[1].atan2(x[0])) / 5.0) as usize,
        _ => {
            let r = crate::vector::norm2(x).sqrt().max(f64::MIN_POSITIVE);
            let polar = (x[2] / r).clamp(-1.0, 1.0).acos().to_degrees();
            let azimuth = deg(x[1].atan2(x[0]));
            (polar / 10.0) as usize * 37 + (azimuth / 10.0) as usize
        }
    }
}

/// The shield sample of the current state, if the run holds an explosive and a liquid.
pub fn shield_sample<const D: usize>(sim: &Simulation<D>) -> Option<ShieldSample> {
    let p = &sim.particles;
    let gas = sim.gas_materials();
    let products: Vec<bool> = sim
        .materials
        .iter()
        .map(|m| m.explosive.is_some())
        .collect();
    let n = match D {
        1 => 2,
        2 => 73,
        _ => 19 * 37,
    };
    let (mut inner, mut outer) = (vec![f64::INFINITY; n], vec![f64::NEG_INFINITY; n]);
    let (mut any_p, mut any_l) = (false, false);
    for i in 0..p.n_real {
        let m = p.mat[i] as usize;
        let r = crate::vector::norm2(&p.x[i]).sqrt();
        let k = sector(&p.x[i]).min(n - 1);
        if products[m] {
            outer[k] = outer[k].max(r);
            any_p = true;
        } else if !gas[m] {
            inner[k] = inner[k].min(r);
            any_l = true;
        }
    }
    if !(any_p && any_l) {
        return None;
    }
    let products_beyond = (0..p.n_real)
        .filter(|&i| {
            products[p.mat[i] as usize]
                && crate::vector::norm2(&p.x[i]).sqrt() > inner[sector(&p.x[i]).min(n - 1)]
        })
        .count();
    let penetration_m = inner
        .iter()
        .zip(&outer)
        .filter(|(a, b)| a.is_finite() && b.is_finite())
        .map(|(a, b)| b - a)
        .fold(f64::NEG_INFINITY, f64::max);
    Some(ShieldSample {
        t: sim.t,
        products_beyond,
        penetration_m,
    })
}

impl ResolutionSummary {
    /// Takes a sample of the neighbour mass ratio and, where `stray`, of the stray gas;
    /// returns the stray count (0 without `stray`).
    pub fn sample<const D: usize>(
        &mut self,
        sim: &Simulation<D>,
        names: &[String],
        stray: bool,
    ) -> usize {
        self.sample_ratio(sim, names);
        if !stray {
            return 0;
        }
        let count = stray_gas(sim);
        if self.stray_max.is_none_or(|m| count > m.count) {
            self.stray_max = Some(StraySample { t: sim.t, count });
        }
        count
    }

    /// Takes a sample of the neighbour mass and volume ratios.
    pub fn sample_ratio<const D: usize>(&mut self, sim: &Simulation<D>, names: &[String]) {
        let (ratio, large, small) = max_neighbour_volume_ratio(sim);
        if ratio > self.max_volume_ratio.ratio {
            let name = |m: u16| names.get(m as usize).cloned().unwrap_or_default();
            self.max_volume_ratio = VolumeRatio {
                ratio,
                t: sim.t,
                large: name(large),
                small: name(small),
            };
        }
        let (ratio, heavy, light) = max_neighbour_mass_ratio(sim);
        if ratio > self.max_neighbour_mass_ratio.ratio {
            let name = |m: u16| names.get(m as usize).cloned().unwrap_or_default();
            self.max_neighbour_mass_ratio = MassRatio {
                ratio,
                t: sim.t,
                heavy: name(heavy),
                light: name(light),
            };
        }
    }

    /// The largest stray count sampled over the run (0 when none was taken).
    pub fn max_stray(&self) -> usize {
        self.stray_max.map_or(0, |s| s.count)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::setup::case::CaseSource;

    /// A 2D water box (spacing 1 cm, 20 x 20) holding one lone air site at (0.055, 0.055)
    /// and a 2 x 2 air island at (0.13-0.15, 0.13-0.15); the air at half the water's
    /// spacing-density so that the masses differ.
    fn sim() -> Simulation<2> {
        let text = r#"name = "mixing"
dimension = 2
[domain]
min = [0.0, 0.0]
max = [0.2, 0.2]
[time]
end = 1e-6
[particles]
spacing = 0.01
[[regions]]
material = "air"
shape = { type = "box", min = [0.05, 0.05], max = [0.06, 0.06] }
[[regions]]
material = "air"
shape = { type = "box", min = [0.13, 0.13], max = [0.15, 0.15] }
rho = 2.0
[[regions]]
material = "water"
shape = { type = "box", min = [0.0, 0.0], max = [0.2, 0.2] }
"#;
        let src = CaseSource {
            file: "mixing.toml".into(),
            text: text.into(),
        };
        let case = src.parse(&[]).unwrap();
        let mut sim = src.build::<2>(&case).unwrap().sim;
        sim.evaluate();
        sim
    }

    #[test]
    fn only_the_lone_gas_particle_is_stray() {
        let s = sim();
        let names: Vec<String> = s.materials.iter().map(|m| m.name.clone()).collect();
        let n = particles_by_material(&s, &names);
        assert_eq!(n["air"], 5);
        assert_eq!(n["water"], 395);
        assert!(can_stray(&s));
        // the island's particles each have two air and two water particles nearest
        assert_eq!(stray_gas(&s), 1);
    }

    /// Spray, not a layer: four single water particles (drops) on the four nearest sites
    /// of one air particle in a 2D air box (spacing 1 cm). The air particle's four nearest
    /// are all water, but every drop's nearest are air: nothing is stray.
    #[test]
    fn a_gas_particle_among_drops_is_not_stray() {
        let drop = |x: f64, y: f64| {
            format!(
                "[[regions]]\nmaterial = \"water\"\nshape = {{ type = \"box\", min = [{}, {}], max = [{}, {}] }}\n",
                x - 0.005,
                y - 0.005,
                x + 0.005,
                y + 0.005
            )
        };
        let mut text = String::from(
            "name = \"spray\"\ndimension = 2\n[domain]\nmin = [0.0, 0.0]\nmax = [0.2, 0.2]\n\
             [time]\nend = 1e-6\n[particles]\nspacing = 0.01\n",
        );
        for (x, y) in [
            (0.095, 0.105),
            (0.115, 0.105),
            (0.105, 0.095),
            (0.105, 0.115),
        ] {
            text.push_str(&drop(x, y));
        }
        text.push_str(
            "[[regions]]\nmaterial = \"air\"\nshape = { type = \"box\", min = [0.0, 0.0], max = [0.2, 0.2] }\n",
        );
        let src = CaseSource {
            file: "spray.toml".into(),
            text,
        };
        let case = src.parse(&[]).unwrap();
        let mut s = src.build::<2>(&case).unwrap().sim;
        s.evaluate();
        let names: Vec<String> = s.materials.iter().map(|m| m.name.clone()).collect();
        assert_eq!(particles_by_material(&s, &names)["water"], 4);
        // the air particle at (0.105, 0.105) has the four drops nearest
        let p = &s.particles;
        let centre = (0..p.n_real)
            .find(|&i| (p.x[i][0] - 0.105).abs() < 1e-9 && (p.x[i][1] - 0.105).abs() < 1e-9)
            .unwrap();
        let gas = s.gas_materials();
        let mut near = Vec::new();
        nearest(&s, &gas, centre, 4, &mut near);
        assert!(near.iter().all(|t| !t.2), "{near:?}");
        assert_eq!(stray_gas(&s), 0);
    }

    #[test]
    fn mass_ratio_is_the_brute_force_maximum() {
        let s = sim();
        let p = &s.particles;
        let mut best = 1.0f64;
        for i in 0..p.n_real {
            for j in 0..p.n_real {
                let r2: f64 = (0..2).map(|k| (p.x[i][k] - p.x[j][k]).powi(2)).sum();
                if r2 < 4.0 * p.h[i] * p.h[i] {
                    best = best.max(p.m[j] / p.m[i]);
                }
            }
        }
        let (ratio, heavy, light) = max_neighbour_mass_ratio(&s);
        assert_eq!(ratio, best);
        // water (1000 kg/m^3) against the 1 kg/m^3 air: exactly 1000
        assert!((ratio - 1000.0).abs() < 1e-9, "{ratio}");
        assert_eq!(s.materials[heavy as usize].name, "water");
        assert_eq!(s.materials[light as usize].name, "air");
    }

    /// A TNT square inside a water square inside air (one spacing, 2D quarter): no
    /// products beyond the water's inner edge and a negative penetration (half a spacing
    /// inside); a products particle moved into the water's middle is beyond the inner
    /// edge of its sector, by its radius less that edge. The neighbour volume ratio is the
    /// brute-force maximum.
    #[test]
    fn shield_sample_finds_products_past_the_water() {
        let text = r#"name = "shield"
dimension = 2
[domain]
min = [0.0, 0.0]
max = [0.1, 0.1]
[time]
end = 1e-6
[particles]
spacing = 0.005
[[regions]]
material = "tnt"
shape = { type = "box", min = [0.0, 0.0], max = [0.03, 0.03] }
[[regions]]
material = "water"
shape = { type = "box", min = [0.0, 0.0], max = [0.06, 0.06] }
[[regions]]
material = "air"
shape = { type = "box", min = [0.0, 0.0], max = [0.1, 0.1] }
"#;
        let src = CaseSource {
            file: "shield.toml".into(),
            text: text.into(),
        };
        let case = src.parse(&[]).unwrap();
        let mut s = src.build::<2>(&case).unwrap().sim;
        s.evaluate();
        let a = shield_sample(&s).unwrap();
        assert_eq!(a.products_beyond, 0);
        assert!(a.penetration_m < 0.0, "{a:?}");
        let p = &s.particles;
        let vol = |i: usize| p.m[i] / p.rho[i];
        let mut best = 1.0f64;
        for i in 0..p.n_real {
            for j in 0..p.n_real {
                let r2: f64 = (0..2).map(|k| (p.x[i][k] - p.x[j][k]).powi(2)).sum();
                if r2 < 4.0 * p.h[i] * p.h[i] {
                    best = best.max(vol(j) / vol(i));
                }
            }
        }
        let (ratio, _, _) = max_neighbour_volume_ratio(&s);
        assert_eq!(ratio, best);
        // the products particle nearest the axis y = 0 at the charge's edge, moved to
        // x = 0.0425 (the water's middle): beyond the edge at 0.0325 of its sector
        let p = &mut s.particles;
        let i = (0..p.n_real)
            .filter(|&i| p.mat[i] == 0)
            .max_by(|&i, &j| (p.x[i][0] - p.x[i][1]).total_cmp(&(p.x[j][0] - p.x[j][1])))
            .unwrap();
        p.x[i] = [0.0425, 0.0025];
        let b = shield_sample(&s).unwrap();
        assert_eq!(b.products_beyond, 1, "{b:?}");
        let edge = (0.0325f64.powi(2) + 0.0025f64.powi(2)).sqrt();
        let r = (0.0425f64.powi(2) + 0.0025f64.powi(2)).sqrt();
        assert!((b.penetration_m - (r - edge)).abs() < 1e-12, "{b:?}");
    }
}
