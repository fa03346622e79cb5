//! A `[chamber]` case end to end: generated layers, its keys' checks, the generated
//! gauges, the settling test's default and the refined charge.

use super::src;
use crate::measure::equilibrium::Reads;
use crate::setup::build::Built;
use crate::setup::case::CaseSource;
use crate::setup::schema::Case;

fn chamber() -> CaseSource {
    CaseSource::resolve("chamber-contact").unwrap()
}

fn index(b: &Built<2>, name: &str) -> usize {
    b.sim.materials.iter().position(|m| m.name == name).unwrap()
}

/// The layers' masses of a built 2D chamber against their geometry (gap and water in
/// units of the charge half-thickness 0.025 m): TNT at 1630 kg/m^3, the water shield at
/// 1000, the gas filling the rest of the 0.5 m x 0.5 m quarter at 1 kg/m^3.
fn assert_layer_masses(b: &Built<2>, gap: f64, w: f64, label: &str) {
    let m = b.sim.mass_by_material();
    let names: Vec<&str> = b.sim.materials.iter().map(|m| m.name.as_str()).collect();
    let mass = |n: &str| m[names.iter().position(|&x| x == n).unwrap()];
    let a = 0.025;
    let (inner, edge) = (a * (1.0 + gap), a * (1.0 + gap + w));
    assert!((mass("tnt") - 1630.0 * a * a).abs() < 1e-12, "{label}");
    let water = 1000.0 * (edge * edge - inner * inner);
    assert!(
        (mass("water") - water).abs() < 1e-12 * water.max(1.0),
        "{label}: {} vs {water}",
        mass("water")
    );
    let air = 0.25 - edge * edge + inner * inner - a * a;
    assert!((mass("air") - air).abs() < 1e-12, "{label}");
}

#[test]
fn chamber_case_generates_exact_layers() {
    let s = chamber();
    // products particles of the paper's layout (one per cell) and of the refined charge
    let mut tnt_cells = 0;
    for (w, refine) in [(0.4, 1), (1.0, 1), (1.8, 1), (1.0, 8)] {
        let c = s
            .parse(&[
                format!("chamber.water={w}"),
                format!("chamber.charge_refine={refine}"),
            ])
            .unwrap();
        let b = s.build::<2>(&c).unwrap();
        let tnt = index(&b, "tnt") as u16;
        let n_tnt = b.sim.particles.mat[..b.sim.particles.n_real]
            .iter()
            .filter(|&&m| m == tnt)
            .count();
        if refine == 1 {
            // one particle per cell of the 100 x 100 grid
            assert_eq!(b.sim.particles.n_real, 100 * 100);
            tnt_cells = n_tnt;
        } else {
            // the charge's cells replaced by a grid `refine` times finer per axis
            assert!(n_tnt >= refine * refine * tnt_cells / 2, "{n_tnt}");
            assert_eq!(b.sim.particles.n_real, 100 * 100 - tnt_cells + n_tnt);
        }
        assert_layer_masses(&b, 0.0, w, &format!("water {w} refine {refine}"));
    }
}

/// The refined shield (`chamber.shield_refine`): its water mass and the products' and the
/// air's stay those of the layer geometry (every interface on a cell edge of both grids),
/// with a contact shield and behind a gap, and it has about `k^2` times the water
/// particles of the unrefined shield (at least 3/4 of it: the progressions round to whole
/// cells differently; shield 1.8 at 50 x 50: 1056 against 72).
#[test]
fn a_refined_shield_keeps_the_layer_masses() {
    let s = chamber();
    for (gap, w) in [(0.0, 1.0), (0.0, 1.8), (1.0, 2.0)] {
        let count = |k: usize| {
            let c = s
                .parse(&[
                    "chamber.cells=50".into(),
                    format!("chamber.gap={gap}"),
                    format!("chamber.water={w}"),
                    format!("chamber.shield_refine={k}"),
                ])
                .unwrap();
            let b = s.build::<2>(&c).unwrap();
            assert_layer_masses(&b, gap, w, &format!("gap {gap} water {w} refine {k}"));
            let water_id = index(&b, "water") as u16;
            b.sim.particles.mat[..b.sim.particles.n_real]
                .iter()
                .filter(|&&m| m == water_id)
                .count()
        };
        let (n1, n4) = (count(1), count(4));
        assert!(
            4 * n4 >= 3 * 16 * n1,
            "gap {gap} water {w}: {n4} water particles vs {n1}"
        );
    }
    let e = s.parse(&["chamber.shield_refine=0".into()]).unwrap_err();
    assert_eq!(e.key, "chamber.shield_refine", "{e}");
}

#[test]
fn chamber_case_checks_its_keys() {
    let s = chamber();
    // [chamber] with explicit regions, a shield beyond the wall, a comma in a gauge name
    let e = s.parse(&["chamber.water=30".into()]).unwrap_err();
    assert_eq!(e.key, "chamber.water", "{e}");
    let text = format!(
        "{}\n[[gauges]]\nname = \"a, b\"\nposition = [0.0, 0.1]\n",
        s.text
    );
    let e = src(&text).parse(&[]).unwrap_err();
    assert_eq!(e.key, "gauges[0].name", "{e}");
    let text = format!(
        "{}\n[[gauges]]\nname = \"a\"\nposition = [0.0, 0.1]\nmaterials = [\"aire\"]\n",
        s.text
    );
    let e = src(&text).parse(&[]).unwrap_err();
    assert_eq!(e.key, "gauges[0].materials", "{e}");
    assert!(e.to_string().contains("aire"), "{e}");
    let e = s.parse(&["chamber.charge_refine=0".into()]).unwrap_err();
    assert_eq!(e.key, "chamber.charge_refine", "{e}");
    let text = format!(
        "{}\n[[regions]]\nmaterial = \"air\"\nshape = {{ type = \"box\", min = [0.0, 0.0], max = [0.1, 0.1] }}\n",
        s.text
    );
    let e = src(&text).parse(&[]).unwrap_err();
    assert_eq!(e.key, "chamber", "{e}");
}

#[test]
fn chamber_gauges_read_whatever_covers_them() {
    // the generated gauges read every material (a transducer: air, products or water);
    // the removed option is refused by name
    let s = chamber();
    let b = s.build::<2>(&s.parse(&[]).unwrap()).unwrap();
    assert_eq!(b.gauges.len(), 4);
    for (_, _, mask) in &b.gauges {
        assert!(mask.is_none(), "{mask:?}");
    }
    let e = s
        .parse(&["chamber.gauge_products=true".into()])
        .unwrap_err();
    assert!(e.to_string().contains("gauge_products"), "{e}");
}

#[test]
fn chamber_settling_reads_the_gas_unless_told_otherwise() {
    // what the settling test reads: the gas mixture unless told otherwise
    let s = chamber();
    let eq = |c: &Case| c.equilibrium.unwrap().reads;
    assert_eq!(eq(&s.parse(&[]).unwrap()), Reads::Gas);
    let g = s.parse(&["equilibrium.reads=gauges".into()]).unwrap();
    assert_eq!(eq(&g), Reads::Gauges);
    let e = s.parse(&["equilibrium.reads=air".into()]).unwrap_err();
    assert_eq!(e.key, "equilibrium.reads", "{e}");
    assert!(e.to_string().contains("gauges"), "{e}");
}

#[test]
fn refined_charge_keeps_its_mass() {
    // refined charge: k x k particles per cell, the same TNT mass
    let s = chamber();
    let c = s.parse(&["chamber.charge_refine=3".into()]).unwrap();
    let b = s.build::<2>(&c).unwrap();
    let tnt = index(&b, "tnt");
    let n_tnt = (0..b.sim.particles.n_real)
        .filter(|&i| b.sim.particles.mat[i] as usize == tnt)
        .count();
    let n_cells = crate::setup::schema::ChamberSpec::default()
        .edges()
        .iter()
        .filter(|&&x| x > 0.0 && x <= 0.025 + 1e-12)
        .count();
    // a square number of particles, about 3 per cell along each axis
    let side = (n_tnt as f64).sqrt().round() as usize;
    assert_eq!(side * side, n_tnt);
    assert!(
        side.abs_diff(3 * n_cells) <= 1,
        "{n_tnt} vs {n_cells} cells"
    );
    let m = b.sim.mass_by_material()[tnt];
    assert!((m - 1630.0 * 0.025 * 0.025).abs() < 1e-12);
}

/// The graded layout (`chamber.layout = "graded"`): the layers' masses are those of their
/// geometry (every interface on a shell edge), the charge is a square lattice at the
/// core's spacing, and every particle, whatever its material, has the volume of the
/// spacing field where it sits (within the rounding of the shells to whole cells), so that
/// neighbours' volumes differ by less than a factor 2 (checked over every pair within the
/// kernel support, brute force).
#[test]
fn graded_chamber_puts_every_material_on_one_field() {
    let s = chamber();
    for (gap, w, cells) in [
        (0.0, 0.4, 50),
        (0.0, 1.0, 50),
        (0.0, 1.8, 50),
        (1.0, 1.0, 50),
        (1.0, 2.0, 71),
        (0.0, 1.0, 100),
    ] {
        let c = s
            .parse(&[
                "chamber.charge_refine=1".into(),
                "chamber.layout=graded".into(),
                format!("chamber.gap={gap}"),
                format!("chamber.water={w}"),
                format!("chamber.cells={cells}"),
            ])
            .unwrap();
        let b = s.build::<2>(&c).unwrap();
        let p = &b.sim.particles;
        assert_layer_masses(&b, gap, w, &format!("gap {gap} water {w} cells {cells}"));
        let a = 0.025;
        let field = c.chamber.clone().unwrap().field();
        let tnt = index(&b, "tnt") as u16;
        let n_tnt = p.mat[..p.n_real].iter().filter(|&&m| m == tnt).count();
        let side = (a / field.spacing).round() as usize;
        assert_eq!(n_tnt, side * side, "gap {gap} water {w} cells {cells}");
        let vol = |i: usize| p.m[i] / p.rho[i];
        for i in 0..p.n_real {
            let r = p.x[i][0].max(p.x[i][1]);
            let target = field.at(r).powi(2);
            assert!(
                (vol(i) / target - 1.0).abs() < 0.45,
                "particle {i} at {:?}: volume {} vs the field's {target}",
                p.x[i],
                vol(i)
            );
        }
        let mut worst = 1.0f64;
        for i in 0..p.n_real {
            for j in 0..p.n_real {
                let d2 = (p.x[i][0] - p.x[j][0]).powi(2) + (p.x[i][1] - p.x[j][1]).powi(2);
                if d2 < (2.0 * p.h[i]).powi(2) {
                    worst = worst.max(vol(i) / vol(j));
                }
            }
        }
        assert!(
            worst < 2.0,
            "gap {gap} water {w} cells {cells}: ratio {worst}"
        );
    }
    // the refinements of one material belong to the paper's grid
    let e = s.parse(&["chamber.layout=graded".into()]).unwrap_err();
    assert_eq!(e.key, "chamber.charge_refine", "{e}");
    let e = s
        .parse(&[
            "chamber.charge_refine=1".into(),
            "chamber.core_refine=0.5".into(),
        ])
        .unwrap_err();
    assert_eq!(e.key, "chamber.core_refine", "{e}");
}
