//! The paper's confined-chamber setups (sections 6-7, Fig. 6; docs/chamber.md): a
//! square TNT charge of half-thickness `a` at the centre of a rigid square chamber, modelled
//! as a quarter with symmetry planes x = 0 and y = 0 and rigid walls at x = L and y = L,
//! optionally surrounded by an air gap and a square water shield.
//!
//! A `[chamber]` table in a case file (its type, [`ChamberSpec`], is in the schema) generates the domain, the regions (on one stretched
//! tensor grid whose cell edges fall on every interface) and, unless the case gives its
//! own, the paper's four gauges (Table 3). Every key can be swept with `--set chamber.KEY=`.

use crate::engine::boundary::FaceKind;
use crate::physics::detonation::Detonation;
use crate::setup::layout::{graded_shell_edges, stretched_edges, SpacingField};
use crate::setup::schema::{
    ChamberLayout, ChamberSpec, Domain, Gauge, Initiation, Layout, Region, Shape,
};
use std::collections::BTreeMap;

/// The paper's observation points (Table 3), m.
pub const PAPER_GAUGES: [(&str, [f64; 2]); 4] = [
    ("A y=0.1", [0.0, 0.1]),
    ("B y=0.2", [0.0, 0.2]),
    ("C y=0.3", [0.0, 0.3]),
    ("D x=y=0.2", [0.2, 0.2]),
];

/// What the generator produces.
pub struct Expanded {
    pub domain: Domain,
    pub regions: Vec<Region>,
    /// The paper's gauges (used when the case gives none).
    pub gauges: Vec<Gauge>,
}

impl ChamberSpec {
    /// Outer edge of the air gap, m.
    pub fn gap_edge(&self) -> f64 {
        self.charge * (1.0 + self.gap)
    }

    /// Outer edge of the water shield, m.
    pub fn shield_edge(&self) -> f64 {
        self.charge * (1.0 + self.gap + self.water)
    }

    /// Width of the first cell, m, such that `cells` cells growing by `factor` span L.
    pub fn first_cell(&self) -> f64 {
        let n = self.cells as i32;
        if self.factor > 1.0 {
            self.half_side * (self.factor - 1.0) / (self.factor.powi(n) - 1.0)
        } else {
            self.half_side / self.cells as f64
        }
    }

    /// Cell edges (m, from the origin to L): the paper's progression of `cells` cells with
    /// every interface moved to its nearest edge (the cells of each layer scaled to fill it).
    pub fn edges(&self) -> Vec<f64> {
        stretched_edges(
            0.0,
            self.first_cell(),
            self.factor,
            &self.breaks(),
            0.0,
            self.half_side,
        )
        .unwrap_or_default()
    }

    /// The spacing at the walls of the graded layout, m.
    pub fn wall_spacing(&self) -> f64 {
        self.half_side / self.cells as f64
    }

    /// L-infinity radius of the graded layout's core (the outermost layer plus the air
    /// margin), m, at most the half side.
    pub fn core_edge(&self) -> f64 {
        (self.shield_edge() + self.margin * self.charge).min(self.half_side)
    }

    /// The spacing field the graded layout shares between every material (docs/chamber.md
    /// section 2).
    pub fn field(&self) -> SpacingField {
        let outer = self.wall_spacing();
        SpacingField {
            spacing: outer / self.core_refine,
            core: self.core_edge(),
            outer: self.half_side,
            outer_spacing: outer,
        }
    }

    /// Shell edges of the graded layout (L-infinity radii, m, from the origin to L): the
    /// field's progression with every interface moved to its nearest edge.
    pub fn shell_edges(&self) -> Vec<f64> {
        graded_shell_edges(&self.field(), &self.breaks(), self.half_side).unwrap_or_default()
    }

    /// Coordinates that must be cell edges: the charge, gap and shield surfaces, the wall.
    fn breaks(&self) -> Vec<f64> {
        let mut b = vec![self.charge];
        if self.gap > 0.0 {
            b.push(self.gap_edge());
        }
        if self.water > 0.0 {
            b.push(self.shield_edge());
        }
        b.push(self.half_side);
        b
    }

    /// Checks the parameters; `Err((key, message))` names the offending key.
    pub fn check(&self) -> Result<(), (&'static str, String)> {
        let pos = |k: &'static str, v: f64| {
            if v > 0.0 && v.is_finite() {
                Ok(())
            } else {
                Err((k, format!("expected a positive length in m, got {v}")))
            }
        };
        pos("chamber.half_side", self.half_side)?;
        pos("chamber.charge", self.charge)?;
        if !(self.peak_window > 0.0 && self.peak_window.is_finite()) {
            return Err((
                "chamber.peak_window",
                format!("expected a positive time in s, got {}", self.peak_window),
            ));
        }
        for (k, v) in [("chamber.gap", self.gap), ("chamber.water", self.water)] {
            if !(v >= 0.0 && v.is_finite()) {
                return Err((
                    k,
                    format!("expected a thickness >= 0 in units of chamber.charge, got {v}"),
                ));
            }
        }
        if !(self.shield_edge() < self.half_side) {
            return Err((
                "chamber.water",
                format!(
                    "charge + gap + water reach {} m: expected less than the chamber half side {} m",
                    self.shield_edge(),
                    self.half_side
                ),
            ));
        }
        if !(1..=16).contains(&self.shield_refine) {
            return Err((
                "chamber.shield_refine",
                format!(
                    "expected 1 to 16 particles per shield cell and axis, got {}",
                    self.shield_refine
                ),
            ));
        }
        if !(1..=16).contains(&self.charge_refine) {
            return Err((
                "chamber.charge_refine",
                format!(
                    "expected 1 to 16 particles per charge cell and axis, got {}",
                    self.charge_refine
                ),
            ));
        }
        if !(2..=20_000).contains(&self.cells) {
            return Err((
                "chamber.cells",
                format!("expected 2 to 20000 cells per axis, got {}", self.cells),
            ));
        }
        if !(self.factor >= 1.0 && self.factor <= 1.2) {
            return Err((
                "chamber.factor",
                format!("expected a growth factor in [1, 1.2], got {}", self.factor),
            ));
        }
        if !(self.core_refine >= 1.0 && self.core_refine <= 64.0) {
            return Err((
                "chamber.core_refine",
                format!(
                    "expected a ratio of the wall spacing to the core's in [1, 64], got {}",
                    self.core_refine
                ),
            ));
        }
        if !(self.margin >= 0.0 && self.margin.is_finite()) {
            return Err((
                "chamber.margin",
                format!(
                    "expected a thickness >= 0 in units of chamber.charge, got {}",
                    self.margin
                ),
            ));
        }
        if self.layout == ChamberLayout::Graded {
            // the refinements of one material belong to the paper's grid
            for (key, k) in [
                ("chamber.charge_refine", self.charge_refine),
                ("chamber.shield_refine", self.shield_refine),
            ] {
                if k != 1 {
                    return Err((
                        key,
                        format!(
                            "{key} refines one material of layout = \"paper\"; layout = \
                             \"graded\" gives every material one spacing (core_refine, margin)"
                        ),
                    ));
                }
            }
        }
        if self.walls == FaceKind::Open {
            return Err((
                "chamber.walls",
                "the chamber is closed: expected \"wall\", \"symmetry\" or \"no_slip\"".into(),
            ));
        }
        Ok(())
    }

    /// The domain, regions and default gauges of the chamber in `d` dimensions (2: the
    /// paper's quarter of a square chamber; 3: the octant of a cube chamber around a cube
    /// charge, symmetry planes x = y = z = 0 and walls at x = y = z = L; docs/chamber.md).
    pub fn expand(&self, d: usize) -> Expanded {
        let l = self.half_side;
        let mut faces = BTreeMap::new();
        for a in ["x", "y", "z"].iter().take(d) {
            faces.insert(format!("{a}_min"), FaceKind::Symmetry);
            faces.insert(format!("{a}_max"), self.walls);
        }
        let domain = Domain {
            min: vec![0.0; d],
            max: vec![l; d],
            faces,
        };
        let graded = self.layout == ChamberLayout::Graded;
        let layout = if graded {
            let f = self.field();
            Layout::Graded {
                origin: vec![0.0; d],
                spacing: f.spacing,
                core: f.core,
                outer: f.outer,
                outer_spacing: f.outer_spacing,
                breaks: self.breaks(),
            }
        } else {
            Layout::Stretched {
                origin: vec![0.0; d],
                spacing: self.first_cell(),
                factor: self.factor,
                breaks: self.breaks(),
            }
        };
        let square = |s: f64| Shape::Box {
            min: vec![0.0; d],
            max: vec![s; d],
        };
        let region = |name: &str, material: &str, s: f64| Region {
            name: name.into(),
            material: material.into(),
            shape: square(s),
            rho: None,
            p: None,
            e: None,
            velocity: None,
            spacing: None,
            layout: layout.clone(),
            h: None,
            fixed: false,
            detonation: None,
        };
        // regions in priority order: a cell inside an earlier region is not filled again
        let mut charge = region("charge", &self.explosive, self.charge);
        if self.charge_refine > 1 && !graded {
            let k = self.charge_refine as f64;
            charge.layout = Layout::Stretched {
                origin: vec![0.0; d],
                spacing: self.first_cell() / k,
                factor: self.factor.powf(1.0 / k),
                breaks: vec![self.charge],
            };
        }
        charge.detonation = Some(match self.initiation {
            Initiation::Programmed => Detonation::Programmed {
                point: vec![0.0; d],
                velocity: None,
            },
            Initiation::Instantaneous => Detonation::Instantaneous,
        });
        let mut regions = vec![charge];
        if self.gap > 0.0 {
            regions.push(region("gap", &self.gas, self.gap_edge()));
        }
        if self.water > 0.0 {
            let mut shield = region("shield", &self.shield, self.shield_edge());
            if self.shield_refine > 1 && !graded {
                // the refined progression, with edges on the charge, the gap and the
                // shield surfaces (the charge region, earlier, keeps its own cells)
                let k = self.shield_refine as f64;
                let mut breaks = vec![self.charge];
                if self.gap > 0.0 {
                    breaks.push(self.gap_edge());
                }
                breaks.push(self.shield_edge());
                shield.layout = Layout::Stretched {
                    origin: vec![0.0; d],
                    spacing: self.first_cell() / k,
                    factor: self.factor.powf(1.0 / k),
                    breaks,
                };
            }
            regions.push(shield);
        }
        regions.push(region("chamber air", &self.gas, l));
        let gauges = PAPER_GAUGES
            .iter()
            .map(|(n, x)| Gauge {
                name: n.to_string(),
                // in 3D in the plane z = 0: on the axis and the face diagonal
                position: (0..d).map(|k| x.get(k).copied().unwrap_or(0.0)).collect(),
                // whatever covers the gauge: air, products or water (issue 16)
                materials: Vec::new(),
            })
            .collect();
        Expanded {
            domain,
            regions,
            gauges,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn first_cell_spans_the_quarter() {
        let c = ChamberSpec::default();
        // sum of 100 cells growing by 1.01 from the first one = L
        let s: f64 = (0..c.cells)
            .map(|k| c.first_cell() * c.factor.powi(k as i32))
            .sum();
        assert!((s - c.half_side).abs() < 1e-12);
        // the paper's layout: about 2.93 mm at the origin
        assert!((c.first_cell() - 2.933e-3).abs() < 1e-6);
    }

    #[test]
    fn grid_has_the_cells_and_puts_every_interface_on_an_edge() {
        for (gap, water) in [(0.0, 0.0), (0.0, 0.4), (0.0, 1.0), (0.0, 1.8), (1.0, 2.0)] {
            let c = ChamberSpec {
                gap,
                water,
                ..Default::default()
            };
            let e = c.edges();
            assert_eq!(e.len() - 1, c.cells, "gap {gap} water {water}");
            for b in c.breaks() {
                assert!(e.iter().any(|&x| (x - b).abs() < 1e-12), "{b} not an edge");
            }
            // widths grow away from the origin (by the factor, and by at most the rounding of
            // a thin layer to whole cells where an interface moved to its nearest edge)
            for w in e.windows(3) {
                let r = (w[2] - w[1]) / (w[1] - w[0]);
                assert!(r > 0.8 && r < 1.25, "ratio {r}");
            }
        }
    }

    /// The shells follow the spacing field: the core's spacing inside the core (each
    /// layer a whole number of shells of nearly that width), widths growing outward by at
    /// most the field's slope beyond it, every interface and the wall on an edge; the
    /// cells tile the quarter (their areas sum to L^2) with nearly square cells.
    #[test]
    fn shells_follow_the_field_and_put_every_interface_on_an_edge() {
        for (gap, water) in [(0.0, 0.0), (0.0, 0.4), (0.0, 1.0), (0.0, 1.8), (1.0, 2.0)] {
            for cells in [50, 71, 100] {
                let c = ChamberSpec {
                    gap,
                    water,
                    cells,
                    layout: ChamberLayout::Graded,
                    ..Default::default()
                };
                let e = c.shell_edges();
                let f = c.field();
                for b in c.breaks() {
                    assert!(e.iter().any(|&x| (x - b).abs() < 1e-12), "{b} not an edge");
                }
                let slope = (f.outer_spacing - f.spacing) / (f.outer - f.core);
                for w in e.windows(3) {
                    let (w1, w2) = (w[1] - w[0], w[2] - w[1]);
                    // the width against the field at the shell's middle: within the
                    // rounding of a layer to whole shells (at most a half shell over the
                    // layer's few shells)
                    let target = f.at(0.5 * (w[1] + w[2]));
                    assert!((w2 / target - 1.0).abs() < 0.2, "{w2} vs {target}");
                    // neighbouring shells: at most the slope's growth and that rounding
                    let r = w2 / w1;
                    assert!(r < (1.0 + slope) * 1.2 && r > 1.0 / 1.2, "ratio {r}");
                }
                let cells2 = crate::setup::layout::graded_cells::<2>(&[0.0, 0.0], &e);
                let area: f64 = cells2.iter().map(|c| c.1).sum();
                assert!((area - 0.25).abs() < 1e-12, "area {area}");
                // the field: the core's spacing L / (cells core_refine), the wall's L / cells
                assert!((f.spacing - 0.5 / (cells as f64 * 4.0)).abs() < 1e-15);
                assert!((f.outer_spacing - 0.5 / cells as f64).abs() < 1e-15);
            }
        }
    }

    #[test]
    fn shield_mass_ratio_matches_the_paper() {
        // the paper quotes 1.84 x the TNT mass for a shield of thickness 1
        let c = ChamberSpec {
            water: 1.0,
            ..Default::default()
        };
        let a = c.charge;
        let s = c.shield_edge();
        let ratio = (s * s - a * a) * 1000.0 / (a * a * 1630.0);
        assert!((ratio - 1.84).abs() < 0.005, "{ratio}");
    }

    #[test]
    fn bad_thickness_is_rejected_with_its_key() {
        let c = ChamberSpec {
            water: 30.0,
            ..Default::default()
        };
        assert_eq!(c.check().unwrap_err().0, "chamber.water");
        let c = ChamberSpec {
            gap: -1.0,
            ..Default::default()
        };
        assert_eq!(c.check().unwrap_err().0, "chamber.gap");
    }
}
