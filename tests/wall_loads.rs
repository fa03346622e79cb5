//! Wall loads (`measure::wall_loads`): the pressure the fluid exerts on a rigid wall, from
//! the wall's own forces on the particles, against the gas pressure at rest and the exact
//! reflected pressure of a planar shock.

mod common;

use blastsph::measure::wall_loads::WallLoads;
use blastsph::setup::case::CaseSource;

/// A closed 2D box of air at rest (walls on all four faces): every wall segment carries
/// the gas pressure at the end of the run, through the whole run pipeline
/// (`summary.json`'s `wall_loads`).
#[test]
fn a_gas_at_rest_loads_its_walls_with_its_pressure() {
    let src = CaseSource {
        file: "box.toml".into(),
        text: r#"
name = "box"
dimension = 2
[domain]
min = [0.0, 0.0]
max = [0.2, 0.1]
faces = { x_min = "wall", x_max = "wall", y_min = "wall", y_max = "wall" }
[time]
end = 1.0e-4
[particles]
spacing = 0.004
[wall_loads]
segment = 0.02
[[regions]]
material = "air"
shape = { type = "box", min = [0.0, 0.0], max = [0.2, 0.1] }
p = 2.0e5
"#
        .into(),
    };
    let r = common::run_source::<2>(&src, &[]);
    let loads = &r.summary.wall_loads;
    // 5 + 5 segments on the short walls, 10 + 10 on the long ones
    assert_eq!(loads.len(), 30);
    let p_gas = r.sim.mean_pressure();
    let mut worst: f64 = 0.0;
    let mut sum = 0.0;
    for w in loads {
        let p = w.final_p.unwrap();
        worst = worst.max((p / p_gas - 1.0).abs());
        sum += p / p_gas - 1.0;
    }
    let mean = sum / loads.len() as f64;
    println!("gas {p_gas:.1} Pa; segments off by {mean:+.2e} on average, at most {worst:.2e}");
    // the pressure force across a plane of a uniform lattice, summed over its pairs,
    // differs from p by +0.95 % at this spacing (the same with the paper's scheme and with
    // fixed h: the kernel's lattice sum; docs/boundaries.md)
    assert!(mean.abs() < 0.015, "the walls' mean load differs by {mean}");
    assert!(
        worst < 0.02,
        "a segment's load differs from the gas pressure by {worst}"
    );
}

/// A planar shock of pressure ratio `y = p2/p1 = 5` in air (gamma 1.4) runs into a rigid
/// wall: the wall then carries the reflected pressure of the ideal-gas reflection formula
/// `p5/p2 = ((3 gamma - 1) y - (gamma - 1)) / ((gamma - 1) y + gamma + 1)` within 5 %,
/// read as the mean wall load after the reflection (before the rarefaction from the open
/// far end arrives). The gas behind the incident shock is set by the Rankine-Hugoniot
/// relations.
#[test]
fn a_reflected_shock_loads_the_wall_with_the_exact_reflected_pressure() {
    let g: f64 = 1.4;
    let (p1, rho1) = (1.0e5, 1.225);
    let y = 5.0;
    let p2 = y * p1;
    let rho2 = rho1 * ((g + 1.0) * y + g - 1.0) / ((g - 1.0) * y + g + 1.0);
    let c1 = (g * p1 / rho1).sqrt();
    let u2 = c1 / g * (y - 1.0) * ((2.0 * g / (g + 1.0)) / (y + (g - 1.0) / (g + 1.0))).sqrt();
    let p5 = p2 * ((3.0 * g - 1.0) * y - (g - 1.0)) / ((g - 1.0) * y + g + 1.0);
    // the incident shock's speed (mass flux across it) and its arrival at the wall x = 1
    let w = rho2 * u2 / (rho2 - rho1);
    let t_hit = 0.3 / w;
    let text = format!(
        r#"
name = "reflection"
dimension = 1
[domain]
min = [-1.0]
max = [1.0]
faces = {{ x_max = "wall" }}
[time]
end = 1.0e-3
[particles]
spacing = 2.0e-3
[materials.gas]
eos = {{ type = "ideal_gas", gamma = {g} }}
[[regions]]
material = "gas"
shape = {{ type = "box", min = [-1.0], max = [0.7] }}
rho = {rho2}
p = {p2}
velocity = [{u2}]
[[regions]]
material = "gas"
shape = {{ type = "box", min = [0.7], max = [1.0] }}
rho = {rho1}
p = {p1}
"#
    );
    let src = CaseSource {
        file: "reflection.toml".into(),
        text,
    };
    let c = src.parse(&[]).unwrap();
    let b = src.build::<1>(&c).unwrap();
    let mut sim = b.sim;
    sim.evaluate();
    let mut loads = WallLoads::new(&sim, &b.domain_min, &b.domain_max, 0.0);
    assert_eq!(loads.traces.len(), 1);
    while sim.t < c.time.end {
        sim.advance(c.time.end - sim.t).unwrap();
        loads.sample(&sim);
    }
    let (t, p) = (&loads.times, &loads.traces[0].p);
    // before the shock: the ambient pressure; after the reflection settles (1.3 t_hit on)
    let before: Vec<f64> = (0..t.len())
        .filter(|&k| t[k] < 0.8 * t_hit)
        .map(|k| p[k])
        .collect();
    let after: Vec<f64> = (0..t.len())
        .filter(|&k| t[k] > 1.3 * t_hit)
        .map(|k| p[k])
        .collect();
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    let (pb, pa) = (mean(&before), mean(&after));
    let peak = p.iter().cloned().fold(0.0, f64::max);
    println!(
        "shock at the wall at {t_hit:.3e} s; load before {pb:.4e} (p1 {p1:.4e}), after {pa:.4e} \
         (exact p5 {p5:.4e}, {:+.2} %), peak {peak:.4e} ({:+.1} %)",
        100.0 * (pa / p5 - 1.0),
        100.0 * (peak / p5 - 1.0)
    );
    // the impulse on the wall: (p5 - p1) from the shock's arrival to the end
    let s = &loads.summaries(None, 0.0)[0];
    let impulse = s.load.impulse.unwrap();
    let exact = (p5 - p1) * (c.time.end - t_hit);
    println!(
        "impulse {impulse:.4e} Pa s (exact {exact:.4e}, {:+.2} %)",
        100.0 * (impulse / exact - 1.0)
    );
    // at rest, a 1D wall reads the gas pressure to the discretisation of the pressure
    // force across a plane (+2.1 % at 1 mm spacing; docs/boundaries.md)
    assert!((pb / p1 - 1.0).abs() < 0.03, "load before the shock {pb}");
    assert!(
        (pa / p5 - 1.0).abs() < 0.05,
        "reflected load {pa} against {p5}"
    );
    assert!(
        (impulse / exact - 1.0).abs() < 0.05,
        "impulse {impulse} against {exact}"
    );
}
