//! The confined-chamber studies (paper section 7) on a coarser grid than the paper's
//! 100 x 100, so that CI stays fast: what water must do to the blast, and the bookkeeping
//! every chamber run must get right (conservation, no particle leaving the chamber, exact
//! material masses from the layer geometry).

use blastsph::job::observer::NoObserver;
use blastsph::job::sweep::{self, Point};
use blastsph::measure::summary::{Status, Summary};
use blastsph::setup::case::CaseSource;

/// Cells per axis of the quarter chamber in these tests (the paper: 100; 40 so that the
/// long suite stays within CI's time: with the three runs at 50 x 50 the long chamber
/// tests took 1216 s of a 37-minute fresh-clone CI on 2026-12-15, other work sharing the
/// cores; at 40 x 40, 553 s of 20.5 minutes; `blastsph paper --quick` runs the chamber at
/// 50 x 50).
const CELLS: usize = 40;
/// Shield thicknesses (units of the charge half-thickness 0.025 m) tested: the paper's
/// contact shields that this grid resolves with at least three particles across (its cells
/// are about 10 mm wide at the charge, so 1.4 and 1.8, 35 and 45 mm, get 3.4 and 4.4
/// particles; the paper's 0.4 and 0.8, 10 and 20 mm, would get one and two, and measured at
/// 50 x 50 with the previous hybrid scheme they raised the nearest gauge's peak: 76 and 60
/// bar against 57 bar without water; `blastsph paper` runs them at 100 x 100).
const WATER: [f64; 2] = [1.4, 1.8];

/// The paper's four gauges as air-blast gauges (they read the air only, with gaps where
/// none covers them): the chamber's own gauges read whatever covers them, and behind the
/// thick shields of this coarse grid that is the products that pass the shield (measured
/// at 50 x 50: gauge A reads 0.93 / 1.38 times the no-water peak behind 1.4 / 1.8, from
/// the products, against 0.26 / 0.07 for the air; docs/measurements.md).
const AIR_GAUGES: &str = r#"
[[gauges]]
name = "A y=0.1"
position = [0.0, 0.1]
materials = ["air"]
[[gauges]]
name = "B y=0.2"
position = [0.0, 0.2]
materials = ["air"]
[[gauges]]
name = "C y=0.3"
position = [0.0, 0.3]
materials = ["air"]
[[gauges]]
name = "D x=y=0.2"
position = [0.2, 0.2]
materials = ["air"]
"#;

fn runs() -> (Summary, Vec<Summary>) {
    let out = std::env::temp_dir().join(format!("blastsph-chamber-test-{}", std::process::id()));
    let builtin = CaseSource::resolve("chamber-contact").unwrap();
    let src = CaseSource {
        file: builtin.file.clone(),
        text: format!("{}\n{AIR_GAUGES}", builtin.text),
    };
    let mut points = vec![Point {
        label: "water=0".into(),
        overrides: vec![format!("chamber.cells={CELLS}"), "chamber.water=0".into()],
    }];
    for w in WATER {
        points.push(Point {
            label: format!("water={w}"),
            overrides: vec![
                format!("chamber.cells={CELLS}"),
                format!("chamber.water={w}"),
            ],
        });
    }
    let threads = 1;
    let jobs = std::thread::available_parallelism()
        .map_or(1, |n| n.get())
        .clamp(1, 4);
    let mut s = sweep::run_all(&src, &points, &out, jobs, threads, false, &NoObserver).unwrap();
    let _ = std::fs::remove_dir_all(&out);
    let air = s.remove(0);
    (air, s)
}

/// Gauge `k`'s peak pressure, Pa (NaN when missing).
fn peak(s: &Summary, k: usize) -> f64 {
    s.gauge_peak(k)
}

/// Gauge `k`'s arrival time, s (NaN when missing).
fn arrival(s: &Summary, k: usize) -> f64 {
    s.gauge_arrival(k)
}

#[test]
#[ignore = "long verification suite, run by .ci/run (three 40 x 40 chamber runs; with the next test 44 s on 2026-12-15, evening, the wall force sub-cycled)"]
fn water_mitigates_the_blast_in_the_chamber() {
    let (air, water) = runs();
    // the measurements first, so that a failing run still shows them
    for (s, w) in std::iter::once((&air, 0.0)).chain(water.iter().zip(WATER)) {
        println!(
            "water {w}: {} drift {:+.3e} p_eq {:?} settled {} at {:?} s, spread {:?}, \
             gauges' level {:?} | peaks {:?} | arrivals {:?} | wall {:?} s | stray gas {:?} | \
             particles {:?}, largest neighbour mass ratio {:?}",
            s.status,
            s.energy_drift,
            s.equilibrium_p(),
            s.equilibrium().is_some_and(|e| e.settled),
            s.equilibrium().and_then(|e| e.t),
            s.equilibrium().and_then(|e| e.spread),
            s.equilibrium().and_then(|e| e.gauges_p),
            (0..4).map(|k| peak(s, k)).collect::<Vec<_>>(),
            (0..4).map(|k| arrival(s, k)).collect::<Vec<_>>(),
            s.wall_s,
            s.resolution
                .stray_particles
                .iter()
                .map(|x| x.count)
                .collect::<Vec<_>>(),
            s.resolution.particles_final,
            s.resolution.max_neighbour_mass_ratio,
        );
    }
    for (s, w) in std::iter::once((&air, 0.0)).chain(water.iter().zip(WATER)) {
        bookkeeping(s, 0.0, w);
        // no gas inside the water while the shield flies (issue 13). Later the water
        // strikes the walls and pools in the far corner, where it can close over air
        // (measured, 40 x 40, shield 1.8: two air particles inside the corner pool at
        // 3.9 ms, an entrained bubble rather than gas crossing a shield)
        let early: Vec<_> = s
            .resolution
            .stray_particles
            .iter()
            .filter(|x| x.t <= 2.0e-3)
            .collect();
        // (a run without water has no gas to stray and no samples)
        assert!(
            w == 0.0 || !early.is_empty(),
            "water {w}: no snapshot to 2 ms sampled"
        );
        for x in early {
            assert_eq!(
                x.count, 0,
                "water {w}: {} stray gas particles at {} s",
                x.count, x.t
            );
        }
    }
    // the walls' load at the end beside the gas volume average, printed only: without
    // water the 2D chamber's walls carry 16 % (40 x 40) to 39 % (50 x 50) more than the
    // volume-averaged gas pressure (its pressure is not uniform at rest, the air along the
    // walls above the average; docs/measurements.md), behind the shields within 3 %
    for (s, w) in std::iter::once((&air, 0.0)).chain(water.iter().zip(WATER)) {
        walls_carry_the_gas_pressure(s, &format!("water {w}"), f64::INFINITY);
    }
    let p_air = air.equilibrium_p().unwrap();
    for (s, w) in water.iter().zip(WATER) {
        // water lowers the equilibrium gas pressure
        let p = s.equilibrium_p().unwrap();
        assert!(
            p < p_air,
            "water {w}: p_eq {p} not below the no-water {p_air}"
        );
        // and the peak at the nearest gauge (0, 0.1)
        let (pk, pk_air) = (peak(s, 0), peak(&air, 0));
        assert!(
            pk < pk_air,
            "water {w}: nearest peak {pk} not below {pk_air}"
        );
    }
    // the shock arrives later behind water at every gauge, and the later the thicker the
    // water at the gauges beyond 0.1 m. At (0, 0.1), 3 cm (four cells, under two kernel
    // widths) beyond the thickest shield, the order among the shields is not fixed even
    // in principle. An estimate: 1 cm more water costs the shock about 2-3 us (at an
    // assumed 3-5 km/s in the water) and shortens the air path in front of the shield by
    // 1 cm, about 5 us for the air shock driven by the shell (measured at 1.5-1.8 km/s; the
    // air shock at about 2 km/s). On a grid this coarse the smeared front of the air next to the
    // water decides (measured at 50 x 50: 20.3 / 22.7 / 19.7 us behind water 1.0 / 1.4 / 1.8, which is why
    // gauge A's arrivals are not ordered among the shields).
    let n = air.gauges.len();
    for k in 0..n {
        let t_air = arrival(&air, k);
        let mut prev = t_air;
        for (s, w) in water.iter().zip(WATER) {
            let t = arrival(s, k);
            assert!(
                t > t_air,
                "gauge {k}: arrival {t} behind water {w} not later than without water {t_air}"
            );
            if k > 0 {
                assert!(
                    t > prev,
                    "gauge {k}: arrival {t} behind water {w} not later than {prev}"
                );
            }
            prev = t;
        }
    }
}

/// What every chamber run must get right (`gap`, `w`: the air gap and the shield thickness
/// in charge half-thicknesses, 0 without water): completed, energy conserved, no particle
/// outside, the material masses exact, settled by 5 ms (issue 13) at an equilibrium
/// pressure.
fn bookkeeping(s: &Summary, gap: f64, w: f64) {
    let a = 0.025;
    let label = format!("gap {gap}, water {w}");
    assert_eq!(s.status, Status::Completed, "{label}: {:?}", s.error);
    // energy conserved within 2 % (the bound required of every chamber run), no
    // particle outside the chamber
    let drift = s.energy_drift;
    assert!(drift.abs() < 0.02, "{label}: energy drift {drift}");
    assert_eq!(s.escaped_particles, 0, "{label}");
    // the masses follow from the layer geometry (interfaces on cell edges)
    let m = &s.mass_by_material;
    let tnt = 1630.0 * a * a;
    assert!((m["tnt"] - tnt).abs() < 1e-9 * tnt, "{label}");
    if w > 0.0 {
        let (inner, outer) = (a * (1.0 + gap), a * (1.0 + gap + w));
        let mw = 1000.0 * (outer * outer - inner * inner);
        assert!(
            (m["water"] - mw).abs() < 1e-9 * mw,
            "{label}: water mass {} vs {mw}",
            m["water"]
        );
    }
    assert!(
        s.equilibrium_p().is_some_and(|p| p > 1.0e5),
        "{label}: no equilibrium pressure"
    );
    assert!(
        s.equilibrium().is_some_and(|e| e.settled),
        "{label}: not settled by 5 ms: {:?}",
        s.equilibrium()
    );
}

/// The chamber with an air gap (gap 1, water 1, 40 x 40, to its settled state): no gas
/// inside the water at any snapshot nor in any of the samples taken every 20 steps
/// (issue 13: with the paper's scheme the hot gap air crossed the shield at 10-15 km/s),
/// and the bookkeeping of every chamber run. Measured on 2026-12-22: no stray gas at all.
#[test]
#[ignore = "long verification suite, run by .ci/run (one 40 x 40 chamber run, about 30 s)"]
fn gap_air_stays_out_of_the_water() {
    let out = std::env::temp_dir().join(format!("blastsph-gap-test-{}", std::process::id()));
    let src = CaseSource::resolve("chamber-gap").unwrap();
    let points = vec![Point {
        label: "gap".into(),
        overrides: vec![format!("chamber.cells={CELLS}")],
    }];
    let s = sweep::run_all(&src, &points, &out, 1, 1, false, &NoObserver).unwrap();
    let _ = std::fs::remove_dir_all(&out);
    let s = &s[0];
    let strays: Vec<_> = s
        .resolution
        .stray_particles
        .iter()
        .map(|x| x.count)
        .collect();
    println!(
        "gap 1, water 1: p_eq {:?}, settled {:?}, stray gas at the snapshots {strays:?}, \
         largest sampled {:?}",
        s.equilibrium_p(),
        s.equilibrium().map(|e| (e.settled, e.t)),
        s.resolution.stray_max
    );
    bookkeeping(s, 1.0, 1.0);
    assert!(!strays.is_empty(), "no snapshot sampled");
    assert!(strays.iter().all(|&c| c == 0), "stray gas {strays:?}");
    assert_eq!(s.resolution.stray_max.map_or(0, |x| x.count), 0);
}

/// The chamber at `cells` x `cells` to `end` (s), unperturbed and with its initial
/// positions perturbed at the 1e-12 relative level with three seeds
/// (`particles.perturbation`), run two at a time.
fn perturbed_runs(case: &str, cells: usize, end: Option<f64>, extra: &[&str]) -> Vec<Summary> {
    let out = std::env::temp_dir().join(format!(
        "blastsph-perturbed-{case}-{cells}-{}",
        std::process::id()
    ));
    let src = CaseSource::resolve(case).unwrap();
    let points: Vec<Point> = (0..4)
        .map(|seed| {
            let mut overrides = vec![format!("chamber.cells={cells}")];
            overrides.extend(extra.iter().map(|s| s.to_string()));
            if let Some(t) = end {
                overrides.push(format!("time.end={t}"));
            }
            if seed > 0 {
                overrides.push("particles.perturbation=1e-12".into());
                overrides.push(format!("particles.seed={seed}"));
            }
            Point {
                label: format!("seed={seed}"),
                overrides,
            }
        })
        .collect();
    let s = sweep::run_all(&src, &points, &out, 2, 1, false, &NoObserver).unwrap();
    let _ = std::fs::remove_dir_all(&out);
    for r in &s {
        assert_eq!(r.status, Status::Completed, "{:?}", r.error);
    }
    s
}

/// Robust answers: perturbing the initial positions at the 1e-12 relative level moves no
/// gauge peak by 2 % or more and no arrival by 5 % or more (contact shield 1.0, 30 x 30,
/// the incident shocks to 0.3 ms), on the default scheme. Measured on 2026-12-15 (night):
/// the peaks within 2.4e-11 (relative). The default moved the peaks by up to 5.9 % before its corrected gradients were regularised
/// (`riemann::GRADIENT_REGULARISATION`, docs/multimaterial.md section 7).
#[test]
fn gauge_peaks_do_not_depend_on_1e_12_perturbations() {
    {
        let name = "default";
        let s = perturbed_runs("chamber-contact", 30, Some(3e-4), &[]);
        let base = &s[0];
        for (k, r) in s.iter().enumerate().skip(1) {
            for g in 0..base.gauges.len() {
                let (p0, p) = (peak(base, g), peak(r, g));
                let (t0, t) = (arrival(base, g), arrival(r, g));
                println!("{name}: seed {k} gauge {g}: peak {p:e} ({p0:e}), arrival {t:e} ({t0:e})");
                assert!(
                    (p / p0 - 1.0).abs() < 0.02,
                    "{name}: seed {k} gauge {g}: peak {p} vs {p0}"
                );
                assert!(
                    (t / t0 - 1.0).abs() < 0.05,
                    "{name}: seed {k} gauge {g}: arrival {t} vs {t0}"
                );
            }
        }
    }
}

/// Robust answers: the equilibrium pressure of the chamber without water (24 x 24, every run
/// to 5 ms) changes by less than 1 % when the initial positions are perturbed at the 1e-12
/// level (issue 13). The equilibrium pressure is the window mean of the gas volume average
/// (`blastsph::measure::equilibrium`); the gauges' level is printed beside it. Measured on
/// 2026-12-21, every run settled: `equilibrium_p` 54.67 / 54.70 / 54.55 / 54.74 bar (within
/// 0.22 %), the gauges' level 53.8 / 54.0 / 54.8 / 55.6 bar (3.4 %): on this grid the
/// gauges read a few particles each. Every run goes to 5 ms (`equilibrium.stop = false`): a run that settles stops
/// there, and runs stopped at different times moved by 2.5 % (previous scheme).
#[test]
#[ignore = "long verification suite, run by .ci/run (four 24 x 24 chamber runs to 5 ms)"]
fn gas_pressure_does_not_depend_on_1e_12_perturbations() {
    // every run to 5 ms: a run that settles stops there, and the runs would be compared at
    // different times
    let s = perturbed_runs("chamber-air", 24, None, &["equilibrium.stop=false"]);
    let p_eq = |r: &Summary| r.equilibrium_p().unwrap_or(f64::NAN);
    for r in &s {
        println!(
            "equilibrium {:e} Pa, gauges' level {:?}, gas volume average at the end {:?} \
             (settled {})",
            p_eq(r),
            r.equilibrium().and_then(|e| e.gauges_p),
            r.equilibrium().and_then(|e| e.gas_volume_average_p),
            r.equilibrium().is_some_and(|e| e.settled)
        );
    }
    let p0 = p_eq(&s[0]);
    for (k, r) in s.iter().enumerate().skip(1) {
        let p = p_eq(r);
        assert!((p / p0 - 1.0).abs() < 0.01, "seed {k}: {p} vs {p0}");
    }
}

/// At the end of a settled chamber run the walls carry the gas pressure: the mean of the
/// wall segments' last loads (equal segments) within `tol` of the gas volume average.
fn walls_carry_the_gas_pressure(s: &Summary, label: &str, tol: f64) {
    let loads: Vec<f64> = s.wall_loads.iter().filter_map(|w| w.final_p).collect();
    assert!(!loads.is_empty(), "{label}: no wall loads");
    let mean = loads.iter().sum::<f64>() / loads.len() as f64;
    let gas = s
        .equilibrium()
        .and_then(|e| e.gas_volume_average_p)
        .unwrap();
    println!(
        "{label}: wall load at the end {mean:.4e} Pa (segments {:.4e} to {:.4e}), gas {gas:.4e}",
        loads.iter().cloned().fold(f64::INFINITY, f64::min),
        loads.iter().cloned().fold(0.0, f64::max)
    );
    assert!(
        (mean / gas - 1.0).abs() < tol,
        "{label}: wall load {mean} against the gas pressure {gas}"
    );
}

/// The 3D chamber without water (`chamber3d-air`, an octant of 20 cells per axis, 8063
/// particles): completed, energy conserved within 2 %, no particle outside, the TNT mass
/// exact, settled with its equilibrium pressure inside the 3D energy bracket
/// 0.3-0.4 E/V, and its walls loaded with the gas pressure at the end within 5 % (the
/// chamber still rings: kinetic fraction 3e-3). Measured on 2026-12-21: settled at 3.9 ms at
/// 4.30 bar (bracket 3.37-4.50), wall load 4.17 bar (-3 %), 64 s on 2 threads.
#[test]
#[ignore = "long verification suite, run by .ci/run (one 3D chamber run, about a minute)"]
fn chamber3d_without_water_settles_inside_the_energy_bracket() {
    let out = std::env::temp_dir().join(format!("blastsph-chamber3d-{}", std::process::id()));
    let src = CaseSource::resolve("chamber3d-air").unwrap();
    let points = vec![Point {
        label: "air".into(),
        overrides: vec![],
    }];
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    let mut s = sweep::run_all(&src, &points, &out, 1, threads, false, &NoObserver).unwrap();
    let _ = std::fs::remove_dir_all(&out);
    let s = s.remove(0);
    let e = s.equilibrium().unwrap();
    println!(
        "3D: {:?}, drift {:+.3e}, p_eq {:?} settled {} at {:?}, bracket {:?}, {} s",
        s.status, s.energy_drift, e.p, e.settled, e.t, e.energy_bracket, s.wall_s
    );
    assert_eq!(s.status, Status::Completed, "{:?}", s.error);
    assert!(
        s.energy_drift.abs() < 0.02,
        "energy drift {}",
        s.energy_drift
    );
    assert_eq!(s.escaped_particles, 0);
    let a: f64 = 0.025;
    let tnt = 1630.0 * a.powi(3);
    let m = s.mass_by_material["tnt"];
    assert!((m - tnt).abs() < 1e-9 * tnt, "TNT mass {m} vs {tnt}");
    assert!(e.settled, "not settled");
    let b = e.energy_bracket.as_ref().unwrap();
    assert!(b.within, "p_eq {:?} outside {} .. {}", e.p, b.low, b.high);
    walls_carry_the_gas_pressure(&s, "3D", 0.05);
}

/// The graded layout with volume-adaptive gas (`chamber.layout = "graded"`, `refine.split`;
/// docs/chamber.md section 2): the contact shield 1.0 at 30 cells (core 4.2 mm) to 20 us,
/// when the 25 mm water layer is intact. No products particle lies beyond the water's
/// inner edge of its direction sector and none is stranded in the water; the gas has split
/// (daughters made) and every material keeps its mass exactly through the splits (the
/// summary's masses against the layer geometry); the energy is conserved within 0.5 %.
#[test]
fn graded_shield_holds_the_products_while_the_water_is_intact() {
    let out = std::env::temp_dir().join(format!("blastsph-graded-{}", std::process::id()));
    let src = CaseSource::resolve("chamber-contact").unwrap();
    let points = vec![Point {
        label: "graded".into(),
        overrides: [
            "chamber.cells=30",
            "chamber.charge_refine=1",
            "chamber.layout=graded",
            "refine.split=true",
            "time.end=2e-5",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect(),
    }];
    let s = sweep::run_all(&src, &points, &out, 1, 1, false, &NoObserver)
        .unwrap()
        .remove(0);
    let _ = std::fs::remove_dir_all(&out);
    assert_eq!(s.status, Status::Completed, "{:?}", s.error);
    let shield = &s.resolution.shield;
    println!("graded shield at 20 us: {shield:?}, {:?}", s.counters);
    let last = shield.last().expect("a shield sample at the end");
    assert!((last.t - 2e-5).abs() < 1e-9, "{last:?}");
    assert_eq!(last.products_beyond, 0, "{last:?}");
    assert!(last.penetration_m < 0.0, "{last:?}");
    assert_eq!(s.resolution.stray_max.map_or(0, |x| x.count), 0);
    assert!(s.counters.splits > 0, "no split: {:?}", s.counters);
    let (a, edge) = (0.025, 0.05);
    let m = &s.mass_by_material;
    assert!((m["tnt"] - 1630.0 * a * a).abs() < 1e-12, "{m:?}");
    assert!(
        (m["water"] - 1000.0 * (edge * edge - a * a)).abs() < 1e-12,
        "{m:?}"
    );
    assert!((m["air"] - (0.25 - edge * edge)).abs() < 1e-12, "{m:?}");
    assert!(
        s.energy_drift.abs() < 0.005,
        "energy drift {}",
        s.energy_drift
    );
}
