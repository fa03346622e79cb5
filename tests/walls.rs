//! Rigid walls (type-II mirrors plus type-I repulsion, paper section 4.5).

use blastsph::setup::case::CaseSource;

fn boxed_gas(extra: &str) -> CaseSource {
    let text = format!(
        r#"
name = "box"
dimension = 2
[domain]
min = [0.0, 0.0]
max = [0.2, 0.1]
faces = {{ x_min = "wall", x_max = "wall", y_min = "wall", y_max = "wall" }}
[time]
end = 2.0e-3
[particles]
spacing = 0.005
[[regions]]
material = "air"
shape = {{ type = "box", min = [0.0, 0.0], max = [0.2, 0.1] }}
{extra}
"#
    );
    CaseSource {
        file: "box.toml".into(),
        text,
    }
}

/// A gas at rest in a closed box stays at rest: velocities stay at round-off.
#[test]
fn gas_at_rest_in_a_closed_box_stays_at_rest() {
    let src = boxed_gas("");
    let c = src.parse(&[]).unwrap();
    let mut sim = src.build::<2>(&c).unwrap().sim;
    sim.evaluate();
    for _ in 0..100 {
        sim.advance(f64::INFINITY).unwrap();
    }
    let c0 = sim.particles.c[0];
    let vmax = (0..sim.particles.n_real)
        .map(|i| blastsph::vector::norm2(&sim.particles.v[i]).sqrt())
        .fold(0.0, f64::max);
    println!(
        "after {} steps: max |v| = {vmax:e} m/s (c = {c0} m/s)",
        sim.step
    );
    assert!(vmax < 1e-9 * c0, "max |v| = {vmax}");
}

/// A hot gas slug (1000:1 pressure ratio) bouncing between rigid walls for many transits:
/// no particle ever leaves the box, the run stays physical and conserves energy, on the
/// default scheme.
#[test]
fn shocked_gas_never_leaves_the_box() {
    let src = boxed_gas(
        "[[regions]]\nmaterial = \"air\"\nshape = { type = \"box\", min = [0.0, 0.0], max = [0.05, 0.1] }\ne = 2.5e8\n",
    );
    let mut c = src.parse(&[]).unwrap();
    c.regions.swap(0, 1); // the hot slug first, in priority order
    let mut sim = src.build::<2>(&c).unwrap().sim;
    sim.evaluate();
    let e0 = sim.total_energy();
    while sim.t < 2.0e-4 {
        sim.advance(f64::INFINITY)
            .expect("a particle left the box or the run went unphysical");
    }
    let drift = sim.total_energy() / e0 - 1.0;
    println!("{} steps, energy drift {drift:e}", sim.step);
    assert!(drift.abs() < 0.02, "energy drift {drift}");
    let p = &sim.particles;
    for i in 0..p.n_real {
        let x = p.x[i];
        assert!(
            x[0] >= 0.0 && x[0] <= 0.2 && x[1] >= 0.0 && x[1] <= 0.1,
            "particle {i} at {x:?}"
        );
    }
}
