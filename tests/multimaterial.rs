//! Multi-material interfaces with the Riemann scheme (`scheme.kind = "riemann"`,
//! docs/multimaterial.md): a two-material shock tube against its exact solution, contacts
//! of 1000:1 density at one pressure, and a TNT charge in free air (conservation).

use blastsph::exact::riemann::{Primitive, RiemannProblem, StiffGas};
use blastsph::job::run::RunReport;
use blastsph::measure::summary::Verification;
use blastsph::physics::eos::EquationOfState;
use blastsph::setup::case::CaseSource;

mod common;

/// Runs a built-in case, or the case given as TOML `text` (named `case`), of dimension `D`.
fn run_case<const D: usize>(case: &str, text: Option<&str>, set: &[&str]) -> RunReport<D> {
    match text {
        Some(t) => common::run_source(
            &CaseSource {
                file: case.to_string(),
                text: t.to_string(),
            },
            set,
        ),
        None => common::run_case(case, set),
    }
}

/// The water-air tube (water, stiffened gas, at 1 GPa against air at 50 kg/m^3, and the
/// harder 1000:1 variant with air at 1 kg/m^3) against the exact two-material Riemann
/// solution written in the project: L1 of density, velocity and pressure per material,
/// relative to the exact star state; pressure and velocity continuous across the contact
/// and near the exact star values; energy conserved.
#[test]
fn water_air_tube_matches_the_two_material_exact_solution() {
    let water = StiffGas::new(4.4, 6.0e8);
    let air = StiffGas::ideal(1.4);
    for rho_air in [50.0, 1.0] {
        let r = run_case::<1>(
            "water-air-tube",
            None,
            &[
                &format!("regions.1.rho={rho_air}"),
                &format!("reference.right.rho={rho_air}"),
            ],
        );
        let sol = RiemannProblem::two_materials(
            Primitive::new(1000.0, 0.0, 1e9),
            water,
            Primitive::new(rho_air, 0.0, 1e5),
            air,
        )
        .solve()
        .unwrap();
        let (ps, us) = (sol.p_star(), sol.u_star());
        let rho_air_star = sol.rho_star_right();
        let Some(Verification::Riemann(v)) = &r.summary.verification else {
            panic!("no Riemann verification: {:?}", r.summary.verification);
        };
        let (wl, ar, contact) = (v.l1_left.unwrap(), v.l1_right.unwrap(), v.contact.unwrap());
        println!(
            "water-air tube, air {rho_air} kg/m^3: p* = {ps:.4e}, u* = {us:.2}; L1 water \
             {wl:?}, air {ar:?}; contact p {:.4e} | {:.4e}, u {:.2} | {:.2}; drift {:.1e}",
            contact[0], contact[1], contact[2], contact[3], r.summary.energy_drift
        );
        // water: density within 0.5 % of 1000, velocity 3 % of u*, pressure 1 % of 1 GPa
        assert!(
            wl[0] < 5.0 && wl[1] < 0.03 * us && wl[2] < 1e7,
            "water L1 {wl:?}"
        );
        // air: density 3 % of its star density, velocity 2 % of u*, pressure 3 % of p*
        assert!(
            ar[0] < 0.03 * rho_air_star && ar[1] < 0.02 * us && ar[2] < 0.03 * ps,
            "air L1 {ar:?} (rho* {rho_air_star})"
        );
        // continuous across the contact, and near the exact interface state
        assert!((contact[0] - contact[1]).abs() < 0.1 * ps, "{contact:?}");
        assert!((contact[2] - contact[3]).abs() < 0.01 * us, "{contact:?}");
        for k in 0..2 {
            assert!((contact[k] - ps).abs() < 0.25 * ps, "contact p {contact:?}");
            assert!(
                (contact[2 + k] - us).abs() < 0.02 * us,
                "contact u {contact:?}"
            );
        }
        assert!(r.summary.energy_drift.abs() < 1e-4);
    }
}

/// A contact of 1000:1 density at one pressure (both ideal gases, equal spacing) in 1D and
/// 2D: after 100 sound-crossing times of a smoothing length of the light side, every
/// particle is still at rest to 1e-3 of the light side's sound speed.
#[test]
fn contact_of_1000_to_1_density_stays_at_rest() {
    let c_light = (1.4f64 * 1e5).sqrt();
    let case = |dim: usize| {
        let (box_max, split, faces) = if dim == 1 {
            (
                "[1.0]",
                ("[0.0]", "[0.5]", "[0.5]", "[1.0]"),
                r#"{ x_min = "symmetry", x_max = "symmetry" }"#,
            )
        } else {
            (
                "[0.4, 0.2]",
                ("[0.0, 0.0]", "[0.2, 0.2]", "[0.2, 0.0]", "[0.4, 0.2]"),
                r#"{ x_min = "symmetry", x_max = "symmetry", y_min = "symmetry", y_max = "symmetry" }"#,
            )
        };
        let min = if dim == 1 { "[0.0]" } else { "[0.0, 0.0]" };
        let spacing = if dim == 1 { 0.005 } else { 0.01 };
        // 100 h / c of the light side, h = 1.3 spacing
        let end = 100.0 * 1.3 * spacing / c_light;
        format!(
            r#"name = "contact"
dimension = {dim}
[domain]
min = {min}
max = {box_max}
faces = {faces}
[time]
end = {end}
[scheme]
kind = "riemann"
[particles]
spacing = {spacing}
[materials.heavy]
eos = {{ type = "ideal_gas", gamma = 1.4 }}
[materials.light]
eos = {{ type = "ideal_gas", gamma = 1.4 }}
[[regions]]
name = "heavy"
material = "heavy"
shape = {{ type = "box", min = {}, max = {} }}
rho = 1000.0
p = 1e5
[[regions]]
name = "light"
material = "light"
shape = {{ type = "box", min = {}, max = {} }}
rho = 1.0
p = 1e5
"#,
            split.0, split.1, split.2, split.3
        )
    };
    for density in ["continuity", "gas_number"] {
        let set = format!("scheme.density={density}");
        let vmax1 = {
            let r = run_case::<1>("contact-1d", Some(&case(1)), &[&set]);
            let p = &r.sim.particles;
            (0..p.n_real).map(|i| p.v[i][0].abs()).fold(0.0, f64::max)
        };
        let vmax2 = {
            let r = run_case::<2>("contact-2d", Some(&case(2)), &[&set]);
            let p = &r.sim.particles;
            (0..p.n_real)
                .map(|i| p.v[i][0].hypot(p.v[i][1]))
                .fold(0.0, f64::max)
        };
        println!(
            "1000:1 contact, density {density}: max |v|/c_light = {:.1e} (1D), {:.1e} (2D)",
            vmax1 / c_light,
            vmax2 / c_light
        );
        assert!(
            vmax1 < 1e-3 * c_light && vmax2 < 1e-3 * c_light,
            "density {density}"
        );
    }
}

/// The free-air sphere (1 kg TNT in air, quasi-1D spherical) through the detonation and
/// the first 60 us of the blast (the charge's energy handed to the air across a 1630:1
/// interface): it runs, and total energy is conserved to 0.5 %.
#[test]
fn tnt_sphere_in_free_air_runs_and_conserves_energy() {
    let r = run_case::<1>("free-air-sphere", None, &["time.end=6e-5"]);
    let drift = r.summary.energy_drift;
    println!(
        "free-air sphere to 60 us: energy drift {drift:.2e}, {} steps",
        r.summary.steps
    );
    assert!(drift.abs() < 0.005, "energy drift {drift}");
    // the air has been set moving: a shock beyond the charge radius
    let p = &r.sim.particles;
    let air = p.mat.iter().copied().max().unwrap();
    let r_shock = (0..p.n_real)
        .filter(|&i| p.mat[i] == air && p.p[i] > 2.0 * 101325.0)
        .map(|i| p.x[i][0])
        .fold(0.0, f64::max);
    assert!(r_shock > 3.0 * 0.0527, "shock at {r_shock} m");
}

/// The free-air sphere to its end time (13 ms) at half the case's resolution (TNT 1 mm,
/// air 4 mm): the shock passes 20 charge radii and every gauge from 1 to 5 m records it;
/// total energy is conserved to 0.5 % (issue 13); the peak overpressures lie within
/// -25 % / +15 % of Kinney & Graham's empirical law (measured 0.78-0.97 at this
/// resolution, docs/verification.md section 2b); arrivals grow and impulses fall with the
/// distance, and every positive phase ends within the run.
#[test]
#[ignore = "long verification suite, run by .ci/run (about 2 minutes)"]
fn tnt_sphere_in_free_air_follows_kinney_graham_to_5_m() {
    let r = run_case::<1>(
        "free-air-sphere",
        None,
        &["regions.0.spacing=1e-3", "regions.1.spacing=4e-3"],
    );
    let drift = r.summary.energy_drift;
    assert!(drift.abs() < 0.005, "energy drift {drift}");
    let Some(Verification::FreeAir(v)) = &r.summary.verification else {
        panic!("no free-air verification: {:?}", r.summary.verification);
    };
    let far: Vec<_> = v.peaks.iter().filter(|g| g.r >= 1.0).collect();
    assert_eq!(far.len(), 5, "gauges at 1-5 m: {:?}", v.peaks);
    let mut last = (0.0, f64::INFINITY);
    for g in &far {
        println!(
            "free air, R = {} m: peak {:.4e} Pa ({:.3} of K&G), arrival {:?} s, impulse {:?} Pa s",
            g.r, g.overpressure_sph, g.ratio, g.arrival_sph, g.impulse_sph
        );
        assert!(
            (0.75..1.15).contains(&g.ratio),
            "R = {} m: peak {} of the law",
            g.r,
            g.ratio
        );
        let (t, imp) = (g.arrival_sph.unwrap(), g.impulse_sph.unwrap());
        assert!(
            t > last.0 && imp < last.1,
            "R = {} m: arrival {t}, impulse {imp}",
            g.r
        );
        last = (t, imp);
    }
    for g in r.summary.gauges.iter() {
        assert!(g.positive_duration.is_some(), "{}: phase not ended", g.name);
    }
}

/// A static gas mixture in 2D: detonation products (JWL) at 100 kg/m^3 beside air at
/// 1 kg/m^3, both at 1e6 Pa, the products at half the air's spacing (particles 25 times
/// heavier), for about 6 sound-crossing times of the box: the pressure stays uniform.
#[test]
fn static_gas_mixture_stays_at_one_pressure() {
    let text = r#"name = "mixture"
dimension = 2
[domain]
min = [0.0, 0.0]
max = [0.4, 0.2]
faces = { x_min = "symmetry", x_max = "symmetry", y_min = "symmetry", y_max = "symmetry" }
[time]
end = 2e-3
[scheme]
kind = "riemann"
[[regions]]
name = "products"
material = "tnt"
shape = { type = "box", min = [0.0, 0.0], max = [0.2, 0.2] }
spacing = 0.005
rho = 100.0
p = 1e6
[[regions]]
name = "air"
material = "air"
shape = { type = "box", min = [0.2, 0.0], max = [0.4, 0.2] }
spacing = 0.01
rho = 1.0
p = 1e6
"#;
    for density in ["continuity", "gas_number"] {
        let set = format!("scheme.density={density}");
        let r = run_case::<2>("mixture", Some(text), &[&set]);
        let p = &r.sim.particles;
        let dev = (0..p.n_real)
            .map(|i| (p.p[i] / 1e6 - 1.0).abs())
            .fold(0.0, f64::max);
        println!(
            "static mixture, density {density}: largest pressure deviation {:.2} %",
            100.0 * dev
        );
        assert!(dev < 0.015, "density {density}: pressure deviation {dev}");
    }
}

/// Products (JWL, 100 kg/m^3), air (1 kg/m^3) and water (1000 kg/m^3) side by side at
/// 5e6 Pa (the settled chamber's pressure) in a `D`-dimensional box of symmetry planes
/// (mass ratio 1000 across the air-water interface), for at least 1000 steps: every
/// particle stays within 1 % of the common pressure and at rest to 1e-3 of the air's
/// sound speed. Twice: all three on one
/// spacing, and the two gases at twice the water's spacing with splitting on, so that
/// every gas particle is split once before the first step into daughters of the water's
/// volume (`refine.spacing` = the water's spacing). (1 % of the pressure is a density
/// strain of 2e-5 in the water.)
fn three_materials_at_one_pressure<const D: usize>(split: bool) {
    let (w, len, across) = if D == 2 {
        (0.01, 0.2, 0.2)
    } else {
        (0.0125, 0.1, 0.05)
    };
    let vec = |x: f64, y: f64| {
        let mut v = vec![format!("{x}"), format!("{y}")];
        if D == 3 {
            v.push(format!("{y}"));
        }
        format!("[{}]", v.join(", "))
    };
    let mut faces = vec!["x_min = \"symmetry\"", "x_max = \"symmetry\""];
    faces.extend(["y_min = \"symmetry\"", "y_max = \"symmetry\""]);
    if D == 3 {
        faces.extend(["z_min = \"symmetry\"", "z_max = \"symmetry\""]);
    }
    let mut text = format!(
        "name = \"three\"\ndimension = {D}\n[domain]\nmin = {}\nmax = {}\nfaces = {{ {} }}\n\
         [time]\nend = 2e-3\n[particles]\nspacing = {w}\n",
        vec(0.0, 0.0),
        vec(3.0 * len, across),
        faces.join(", ")
    );
    let gas_spacing = if split { 2.0 * w } else { w };
    for (k, (mat, rho, spacing)) in [
        ("tnt", 100.0, gas_spacing),
        ("air", 1.0, gas_spacing),
        ("water", 1000.0, w),
    ]
    .into_iter()
    .enumerate()
    {
        text += &format!(
            "[[regions]]\nname = \"{mat}\"\nmaterial = \"{mat}\"\nshape = {{ type = \"box\", \
             min = {}, max = {} }}\nrho = {rho}\np = 5e6\nspacing = {spacing}\n",
            vec(k as f64 * len, 0.0),
            vec((k + 1) as f64 * len, across)
        );
    }
    let spacing = format!("refine.spacing={w}");
    let set: Vec<&str> = if split {
        vec!["refine.split=true", &spacing]
    } else {
        vec![]
    };
    let r = run_case::<D>("three", Some(&text), &set);
    let p = &r.sim.particles;
    let c_air = (1.4f64 * 5e6).sqrt();
    let per_gas = (len / w).round() as usize * ((across / w).round() as usize).pow(D as u32 - 1);
    let gas = p.mat[..p.n_real]
        .iter()
        .filter(|&&m| r.sim.materials[m as usize].eos.is_gas())
        .count();
    assert_eq!(gas, 2 * per_gas, "gas particles at the water's volume");
    if split {
        assert_eq!(r.summary.counters.splits as usize, (2 * per_gas) >> D);
    }
    let dev = (0..p.n_real)
        .map(|i| (p.p[i] / 5e6 - 1.0).abs())
        .fold(0.0, f64::max);
    let v = (0..p.n_real)
        .map(|i| p.v[i].iter().map(|x| x * x).sum::<f64>().sqrt())
        .fold(0.0, f64::max);
    println!(
        "three materials {D}D, split {split}: {} steps, pressure within {:.3} %, speeds below \
         {:.2e} of the air's sound speed",
        r.summary.steps,
        100.0 * dev,
        v / c_air
    );
    assert!(r.summary.steps >= 1000, "{} steps", r.summary.steps);
    assert!(dev < 0.01, "pressure deviation {dev}");
    assert!(v < 1e-3 * c_air, "largest speed {v} m/s");
}

#[test]
fn products_air_and_water_stay_at_one_pressure_2d() {
    three_materials_at_one_pressure::<2>(false);
    three_materials_at_one_pressure::<2>(true);
}

#[test]
fn products_air_and_water_stay_at_one_pressure_3d() {
    three_materials_at_one_pressure::<3>(false);
    three_materials_at_one_pressure::<3>(true);
}
