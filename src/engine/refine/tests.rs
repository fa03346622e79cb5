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

/// Totals of the real particles: mass, momentum, kinetic and internal energy, mass moment.
fn totals(p: &Particles<2>) -> [f64; 7] {
    let mut s = [0.0; 7];
    for i in 0..p.n_real {
        let v2 = p.v[i][0] * p.v[i][0] + p.v[i][1] * p.v[i][1];
        s[0] += p.m[i];
        s[1] += p.m[i] * p.v[i][0];
        s[2] += p.m[i] * p.v[i][1];
        s[3] += 0.5 * p.m[i] * v2;
        s[4] += p.m[i] * p.e[i];
        s[5] += p.m[i] * p.x[i][0];
        s[6] += p.m[i] * p.x[i][1];
    }
    s
}

/// Splitting conserves mass, momentum, kinetic and internal energy and the centre of
/// mass to round-off, keeps the fixed block after the real one with its identity, and
/// the daughters tile the parent's volume with the `h` of eq. (20) for their volume
/// (`h = sqrt(N0 V / (4 pi))`: `N0` volumes fill the support of radius `2h`).
#[test]
fn split_conserves_mass_momentum_energy_and_tiles_the_parent() {
    let real = [seed([0.3, 0.3], 0.04, 1.0), seed([0.1, 0.2], 1e-4, 1.0)];
    let fixed = [seed([0.9, 0.9], 7e-4, 2.0)];
    let mut p = Particles::from_seeds(&real, &fixed);
    let before = totals(&p);
    let mut next = 3;
    let added = split(&mut p, &[0], &[], 0.0, 21, &mut next);
    assert_eq!(added, 3);
    assert_eq!((p.n_real, p.n_fixed_end, p.len()), (5, 6, 6));
    let after = totals(&p);
    for k in 0..7 {
        assert!(
            (after[k] - before[k]).abs() <= 1e-15 * before[k].abs().max(1e-12),
            "total {k}: {} vs {}",
            after[k],
            before[k]
        );
    }
    assert_eq!((p.id[5], p.m[5], p.x[5]), (2, 7e-4, [0.9, 0.9]));
    let d: Vec<usize> = (0..p.n_real).filter(|&i| p.m[i] == 0.01).collect();
    assert_eq!(d.len(), 4);
    for &i in &d {
        // the parent's volume 0.04 m^2 (side 0.2) in four 0.1 x 0.1 cells
        assert!(((p.x[i][0] - 0.3).abs() - 0.05).abs() < 1e-12);
        assert!(((p.x[i][1] - 0.3).abs() - 0.05).abs() < 1e-12);
        let h = (21.0 * 0.01 / (4.0 * std::f64::consts::PI)).sqrt();
        assert!((p.h[i] / h - 1.0).abs() < 1e-14, "h {}", p.h[i]);
        assert_eq!((p.rho[i], p.e[i], p.v[i]), (1.0, 2.5e5, [3.0, -4.0]));
    }
    let mut ids = p.id.clone();
    ids.sort();
    assert_eq!(ids, vec![0, 1, 2, 3, 4, 5]);
}

/// A parent on a symmetry plane has its daughters shifted inside it, and beside a wall
/// beyond the wall margin too.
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
    split(&mut p, &[0], &planes, 0.01, 21, &mut 1);
    for x in &p.x {
        // quarter side 0.05: at least 0.05 from x = 0, 0.06 below y = 0.5
        assert!(x[0] >= 0.05 - 1e-12 && x[1] <= 0.44 + 1e-12, "{x:?}");
    }
}

/// The candidates are the gas particles whose volume exceeds the ratio times the field's
/// target where they sit (the field graded: a particle of the same volume splits in the
/// core and not where the field is coarse).
#[test]
fn candidates_exceed_the_target_volume_of_the_field() {
    let res = Resolution {
        field: SpacingField {
            spacing: 0.01,
            core: 0.1,
            outer: 0.5,
            outer_spacing: 0.05,
        },
        origin: vec![0.0, 0.0],
    };
    assert_eq!(res.field.at(0.3), 0.03);
    assert!((res.target_volume(&[0.3, -0.1]) - 9e-4).abs() < 1e-15);
    // volumes 2.5e-4 m^2 (2.5 targets in the core) at x = 0.05 and x = 0.3
    let seeds = [
        seed([0.05, 0.0], 2.5e-4, 1.0),
        seed([0.3, 0.0], 2.5e-4, 1.0),
        seed([0.05, 0.01], 1.5e-4, 1.0),
    ];
    let mut p = Particles::from_seeds(&seeds, &[]);
    assert_eq!(candidates(&p, &res, 2.0, &[true], None, None), vec![0]);
    assert!(candidates(&p, &res, 2.0, &[false], None, None).is_empty());
    p.rho[2] = 0.5; // expanded: 3e-4 m^2
    assert_eq!(candidates(&p, &res, 2.0, &[true], None, None), vec![0, 2]);
}

/// The hops from an interface are the graph distance over the neighbour lists: on a
/// square lattice whose supports reach only the four nearest particles, the column index
/// from a column of another material, capped; and the interface rule's target doubles per
/// hop beyond the first.
#[test]
fn interface_hops_count_lattice_columns_from_the_other_material() {
    use crate::engine::neighbors::{cell_size, Grid, NeighbourList};
    let w = 0.01;
    let mut seeds = Vec::new();
    for a in 0..12 {
        for b in 0..3 {
            let mut s = seed([a as f64 * w, b as f64 * w], w * w, 1.0);
            s.h = 0.6 * w; // 2h = 1.2 w: the four nearest only
            s.mat = if a == 0 { 1 } else { 0 };
            seeds.push(s);
        }
    }
    let p = Particles::from_seeds(&seeds, &[]);
    let grid = Grid::build(&p.x, cell_size(&p.h));
    let mut nl = NeighbourList::default();
    nl.rebuild(&grid, &p.x, &p.h, p.n_real);
    let gas = [true, false];
    let hops = interface_hops(&p, &nl, 5);
    for i in 0..p.n_real {
        let column = (p.x[i][0] / w).round() as u32;
        // the liquid column touches the gas: one hop, as the gas beside it
        assert_eq!(hops[i], column.clamp(1, 5), "particle at {:?}", p.x[i]);
    }
    // field 0.01 everywhere up to a coarsest 0.02: targets 1e-4 beside the liquid, then
    // 2e-4, then the coarsest 4e-4; hop_cap reaches it
    let res = Resolution {
        field: SpacingField {
            spacing: w,
            core: 1.0,
            outer: 2.0,
            outer_spacing: 2.0 * w,
        },
        origin: vec![0.0, 0.0],
    };
    assert_eq!(hop_cap(&res.field, 2), 3);
    let mut p = p;
    for i in 0..p.n_real {
        p.m[i] = 3.5e-4; // volume 3.5e-4: above 2 x 1e-4 and 2 x 2e-4 but not 2 x 4e-4
    }
    let which = candidates(&p, &res, 2.0, &gas, Some(&hops), None);
    let columns: Vec<u32> = which
        .iter()
        .map(|&i| (p.x[i][0] / w).round() as u32)
        .collect();
    assert_eq!(columns, vec![1, 1, 1]);
    p.m.iter_mut().for_each(|m| *m = 2.5e-4);
    let which = candidates(&p, &res, 2.0, &gas, Some(&hops), None);
    assert_eq!(which.len(), 3, "only beside the liquid: {which:?}");
}

/// A particle more than `2^(D+1)` times heavier than a neighbour of its own material is
/// marked, whatever the other materials beside it weigh; particles out of range are not
/// neighbours.
#[test]
fn heavy_particles_are_marked_against_their_own_material_only() {
    use crate::engine::neighbors::{cell_size, Grid, NeighbourList};
    let mk = |x: f64, m: f64, mat: u16| {
        let mut s = seed([x, 0.0], m, 1.0);
        s.h = 0.01;
        s.mat = mat;
        s
    };
    let seeds = [
        mk(0.0, 9.0, 0),  // 9 x its neighbour of material 0: marked
        mk(0.01, 1.0, 0), // lighter
        mk(0.02, 1e-3, 1),
        mk(0.5, 100.0, 0),  // far from every other particle
        mk(0.51, 1e3, 1),   // heavy beside another material only
        mk(0.52, 200.0, 1), // 5 x lighter: not enough
    ];
    let p = Particles::from_seeds(&seeds, &[]);
    let grid = Grid::build(&p.x, cell_size(&p.h));
    let mut nl = NeighbourList::default();
    nl.rebuild(&grid, &p.x, &p.h, p.n_real);
    let heavy = heavier_than_neighbours(&p, &nl);
    assert_eq!(heavy, vec![true, false, false, false, false, false]);
}
