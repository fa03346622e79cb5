//! Gauges (`measure::gauges`): the pressure a gauge reads and the material that covers it,
//! against brute-force sums over every particle.

use blastsph::physics::kernel;
use blastsph::setup::case::CaseSource;

/// Water beside air at one pressure in 2D, the air at twice the water's spacing: at every
/// point along a line across the interface the gauge's pressure is the Shepard
/// interpolation `sum_j V_j p_j W_j / sum_j V_j W_j` over every particle within its support
/// (brute force, no grid), and the covering material is the one with the largest share of
/// `sum_j V_j W_j`; a gauge restricted to the air reads the air's sum alone.
#[test]
fn a_gauge_reads_the_covering_fluid_and_names_it() {
    let src = CaseSource {
        file: "two.toml".into(),
        text: r#"
name = "two"
dimension = 2
[domain]
min = [0.0, 0.0]
max = [0.2, 0.1]
faces = { x_min = "symmetry", x_max = "symmetry", y_min = "symmetry", y_max = "symmetry" }
[time]
end = 1.0e-6
[[regions]]
material = "water"
shape = { type = "box", min = [0.0, 0.0], max = [0.1, 0.1] }
spacing = 0.004
p = 2.0e5
[[regions]]
material = "air"
shape = { type = "box", min = [0.1, 0.0], max = [0.2, 0.1] }
spacing = 0.008
p = 2.0e5
"#
        .into(),
    };
    let c = src.parse(&[]).unwrap();
    let mut sim = src.build::<2>(&c).unwrap().sim;
    sim.evaluate();
    let names: Vec<&str> = sim.materials.iter().map(|m| m.name.as_str()).collect();
    let air = names.iter().position(|n| *n == "air").unwrap();
    let mut only_air = vec![false; names.len()];
    only_air[air] = true;
    let p = &sim.particles;
    let mut seen = std::collections::BTreeSet::new();
    for k in 0..=40 {
        let q = [0.06 + 0.002 * k as f64, 0.05];
        // brute force over every particle (ghosts included), per material
        let mut share = vec![0.0; names.len()];
        let (mut num, mut den, mut num_air, mut den_air) = (0.0, 0.0, 0.0, 0.0);
        for j in 0..p.len() {
            let r = ((q[0] - p.x[j][0]).powi(2) + (q[1] - p.x[j][1]).powi(2)).sqrt();
            if r >= 2.0 * p.h[j] {
                continue;
            }
            let w = p.m[j] / p.rho[j] * kernel::w::<2>(r, p.h[j]);
            num += w * p.p[j];
            den += w;
            share[p.mat[j] as usize] += w;
            if p.mat[j] as usize == air {
                num_air += w * p.p[j];
                den_air += w;
            }
        }
        let want = share
            .iter()
            .enumerate()
            .max_by(|a, b| a.1.total_cmp(b.1))
            .unwrap()
            .0;
        let (pg, cover) = sim.pressure_and_cover(&q, None).unwrap();
        assert!(
            (pg - num / den).abs() < 1e-9 * pg,
            "x {}: {pg} vs {}",
            q[0],
            num / den
        );
        assert_eq!(cover as usize, want, "x {}: shares {share:?}", q[0]);
        seen.insert(names[cover as usize]);
        match sim.pressure_and_cover(&q, Some(&only_air)) {
            Some((pa, c)) => {
                assert_eq!(c as usize, air);
                assert!((pa - num_air / den_air).abs() < 1e-9 * pa);
            }
            None => assert_eq!(den_air, 0.0, "x {}", q[0]),
        }
    }
    // the line crosses from the water into the air
    assert_eq!(seen.len(), 2, "{seen:?}");
}
