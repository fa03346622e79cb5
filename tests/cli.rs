//! The command-line program: built-in cases, errors on bad input, outputs.

use blastsph::measure::summary::Summary;
use std::process::Command;

fn blastsph() -> Command {
    Command::new(env!("CARGO_BIN_EXE_blastsph"))
}

#[test]
fn lists_builtin_cases() {
    let out = blastsph().arg("cases").output().unwrap();
    assert!(out.status.success());
    let s = String::from_utf8_lossy(&out.stdout);
    for c in ["sod", "sod-liu", "sedov2d", "sedov3d"] {
        assert!(s.contains(c), "{s}");
    }
}

#[test]
fn bad_case_file_fails_cleanly_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let text =
        String::from_utf8(blastsph().args(["show", "sod"]).output().unwrap().stdout).unwrap();
    let bad = text.replacen("rho = 0.125", "rho = -0.125", 1);
    let path = dir.path().join("bad.toml");
    std::fs::write(&path, &bad).unwrap();
    let out_dir = dir.path().join("out");
    let out = blastsph()
        .args([
            "run",
            path.to_str().unwrap(),
            "--quiet",
            "--out",
            out_dir.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    let line = bad
        .lines()
        .position(|l| l.contains("rho = -0.125"))
        .unwrap()
        + 1;
    assert!(
        err.contains("bad.toml")
            && err.contains("regions[1].rho")
            && err.contains(&format!(":{line}")),
        "{err}"
    );
    assert!(!out_dir.exists());
    // unknown key
    let bad = text.replacen("[time]", "[time]\ncourrant = 0.3", 1);
    std::fs::write(&path, &bad).unwrap();
    let out = blastsph()
        .args(["check", path.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("courrant"));
}

#[test]
fn run_writes_all_outputs() {
    let dir = tempfile::tempdir().unwrap();
    let out = blastsph()
        .args([
            "run",
            "sod",
            "--quiet",
            "--set",
            "particles.n=300",
            "--out",
            dir.path().to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    for f in [
        "summary.json",
        "final.csv",
        "gauges.csv",
        "sod.pvd",
        "snap_0000.vtu",
        "snap_0001.vtu",
    ] {
        assert!(dir.path().join(f).exists(), "{f} missing");
    }
    // the file keeps the keys it always had (other tools read it) ...
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("summary.json")).unwrap())
            .unwrap();
    for k in [
        "case",
        "dimension",
        "particles",
        "steps",
        "t_end",
        "wall_s",
        "particle_steps_per_s",
        "mass_drift",
        "energy_drift",
        "gauges",
    ] {
        assert!(s.get(k).is_some(), "summary lacks {k}");
    }
    // ... and reads back as the typed summary
    let s = Summary::read(&dir.path().join("summary.json")).unwrap();
    let g = &s.gauges[0];
    assert!(g.peak_p.unwrap() > 0.1 && g.arrival_t.is_some());
    let csv = std::fs::read_to_string(dir.path().join("final.csv")).unwrap();
    assert!(csv.starts_with("x,vx,m,rho,p,e,h,material"));
    assert!(!std::fs::read_dir(dir.path()).unwrap().any(|e| e
        .unwrap()
        .path()
        .extension()
        .is_some_and(|x| x == "tmp")));
}

/// `sweep` runs every value, normalises by the reference run and rejects a bad key before
/// running anything.
#[test]
fn sweep_tabulates_against_the_reference() {
    let dir = tempfile::tempdir().unwrap();
    let out_dir = dir.path().join("sweep");
    let out = blastsph()
        .args([
            "sweep",
            "sod",
            "--param",
            "particles.n=200,400",
            "--reference",
            "particles.n=100",
            "--out",
            out_dir.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let csv = std::fs::read_to_string(out_dir.join("sweep.csv")).unwrap();
    let rows: Vec<&str> = csv.lines().collect();
    assert_eq!(rows.len(), 4, "{csv}"); // header, reference, two values
    let head: Vec<&str> = rows[0].split(',').collect();
    let k = head.iter().position(|h| *h == "peak x0.7 / ref").unwrap();
    assert_eq!(rows[1].split(',').nth(k), Some("1.0000"));
    // the shock tube gets sharper with more particles: the ratio is a real number here
    let r: f64 = rows[3].split(',').nth(k).unwrap().parse().unwrap();
    assert!(r > 0.5 && r < 2.0, "{r}");
    assert!(out_dir.join("sweep.md").exists());
    // a key the case does not have: an error naming it, and no run folder
    let bad_dir = dir.path().join("bad");
    let out = blastsph()
        .args([
            "sweep",
            "sod",
            "--param",
            "particles.nn=1,2",
            "--out",
            bad_dir.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("nn"));
    assert!(!bad_dir.join("particles.nn=1").exists());
}

/// Every bad value below is refused before anything is written: a non-zero exit, a message
/// that names the key and says what was expected, and no output folder.
#[test]
fn bad_values_are_refused_by_key_and_write_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let cases: &[(&str, &str, &str)] = &[
        ("regions.0.p=nan", "regions[0].p", "finite"),
        (
            "materials.gas.eos.gamma=nan",
            "materials.gas.eos.gamma",
            "finite",
        ),
        (
            "materials.gas.eos.gamma=1",
            "materials.gas.eos.gamma",
            "> 1",
        ),
        (
            "materials.gas.eos.gamma=0",
            "materials.gas.eos.gamma",
            "> 1",
        ),
        (
            "materials.gas.eos.gamma=-1.4",
            "materials.gas.eos.gamma",
            "> 1",
        ),
        ("time.output_times=[0.1,inf]", "time.output_times", "finite"),
        ("scheme.shock_slope=-1", "scheme.shock_slope", ">= 0"),
        ("smoothing.h_min=-1", "smoothing.h_min", ">= 0"),
        ("smoothing.h_max=1e-9", "smoothing.h_max", "no neighbours"),
        ("smoothing.neighbours=0", "smoothing.neighbours", ">= 2"),
        ("time.dt_max=-1", "time.dt_max", ">= 0"),
        ("time.max_steps=0", "time.max_steps", "at least 1"),
        ("name=/tmp/blastsph-escape", "name", "letters, digits"),
        ("name=../../x", "name", "letters, digits"),
        ("name=", "name", "letters, digits"),
        ("name=.hidden", "name", "letters, digits"),
    ];
    for (k, (set, key, expected)) in cases.iter().enumerate() {
        let out_dir = dir.path().join(format!("out{k}"));
        let out = blastsph()
            .args(["run", "sod", "--quiet", "--set", set, "--out"])
            .arg(&out_dir)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "--set {set}: {err}");
        assert!(
            err.contains(key) && err.contains(expected),
            "--set {set}: expected `{key}` and `{expected}` in: {err}"
        );
        assert!(!out_dir.exists(), "--set {set} wrote {}", out_dir.display());
    }
    assert!(!std::path::Path::new("/tmp/blastsph-escape.pvd").exists());
    // a region that states neither its pressure nor its energy, of a material without a
    // default energy
    let text =
        String::from_utf8(blastsph().args(["show", "sod"]).output().unwrap().stdout).unwrap();
    let bad = text.replacen("p = 0.1\n", "", 1);
    assert_ne!(bad, text);
    let path = dir.path().join("no_p.toml");
    std::fs::write(&path, bad).unwrap();
    let out = blastsph().arg("check").arg(&path).output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(
        err.contains("regions[1].p") && err.contains("neither"),
        "{err}"
    );
}

/// A stop by `time.max_steps` says so in words (no particle is blamed).
#[test]
fn a_stop_by_max_steps_says_so() {
    let dir = tempfile::tempdir().unwrap();
    let out = blastsph()
        .args([
            "run",
            "sod",
            "--quiet",
            "--no-plots",
            "--set",
            "time.max_steps=5",
        ])
        .arg("--out")
        .arg(dir.path().join("r"))
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(
        err.contains("stopped at step 5") && err.contains("time.max_steps = 5"),
        "{err}"
    );
    assert!(
        !err.contains("unphysical") && !err.contains("particle 0"),
        "{err}"
    );
}

/// Sweeps: a repeated value and too many runs are refused before any run; a reference run
/// that fails is an error, with no ratios.
#[test]
fn sweeps_refuse_repeats_caps_and_a_failed_reference() {
    let dir = tempfile::tempdir().unwrap();
    let sweep = |args: &[&str], out: &std::path::Path| {
        let mut c = blastsph();
        c.args(["sweep", "sod"]).args(args).arg("--out").arg(out);
        c.output().unwrap()
    };
    // refused before any run, with `what` in the message and no folder
    let refused = |name: &str, args: &[&str], what: &str| {
        let out_dir = dir.path().join(name);
        let out = sweep(args, &out_dir);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{err}");
        assert!(err.contains(what), "{err}");
        assert!(!out_dir.exists());
    };
    let repeat = ["--param", "particles.n=100,200,100.0", "--jobs", "2"];
    refused("repeat", &repeat, "repeats");
    let cap = ["--param", "particles.n=100:400:100", "--max-runs", "3"];
    refused("cap", &cap, "--max-runs 3");
    let out_dir = dir.path().join("failed-ref");
    let out = sweep(
        &[
            "--param",
            "particles.n=100,200",
            "--reference",
            "time.max_steps=2",
        ],
        &out_dir,
    );
    let err = String::from_utf8_lossy(&out.stderr);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(
        err.contains("reference run") && err.contains("failed"),
        "{err}"
    );
    assert!(!stdout.contains("relative to the reference"), "{stdout}");
    let csv = std::fs::read_to_string(out_dir.join("sweep.csv")).unwrap();
    assert!(!csv.contains("/ ref"), "{csv}");
}

/// `converge` refuses fewer than three values and values that do not refine the particles
/// (before or after the runs), naming the key, with status 1; a study of three runs
/// writes its table, figure and the runs' folders.
#[test]
fn converge_refuses_what_it_cannot_study_and_writes_its_table() {
    let dir = tempfile::tempdir().unwrap();
    let converge = |param: &str, out: &std::path::Path| {
        let mut c = blastsph();
        c.args([
            "converge",
            "sod",
            "--param",
            param,
            "--set",
            "time.end=0.02",
        ])
        .arg("--out")
        .arg(out);
        c.output().unwrap()
    };
    let two = dir.path().join("two");
    let out = converge("particles.n=100,200", &two);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(err.contains("at least three values"), "{err}");
    assert!(!two.exists());
    // a key that does not change the particle count
    let same = dir.path().join("same");
    let out = converge("time.courant=0.2,0.25,0.3", &same);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(err.contains("same particle count"), "{err}");
    let ok = dir.path().join("ok");
    let out = converge("particles.n=100,200,400", &ok);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{err}");
    for f in [
        "converge.md",
        "converge.csv",
        "converge.png",
        "particles.n=400/summary.json",
    ] {
        assert!(ok.join(f).is_file(), "{f} missing");
    }
    let md = std::fs::read_to_string(ok.join("converge.md")).unwrap();
    assert!(
        md.contains("| L1 rho |") && md.contains("extrapolated"),
        "{md}"
    );
}

/// `optimise` refuses an unknown measure (listing the known ones), bad bounds, an unknown
/// key and a `--per` it cannot divide by, before any run, with status 1; a search on the
/// Sod tube (the gauge's peak grows with the left pressure: the minimum at the lower
/// bound) ends near the bound and writes its path.
#[test]
fn optimise_refuses_what_it_cannot_search_and_writes_its_path() {
    let dir = tempfile::tempdir().unwrap();
    let optimise = |args: &[&str], out: &std::path::Path| {
        let mut c = blastsph();
        c.args(["optimise", "sod", "--set", "particles.n=200"])
            .args(args)
            .arg("--out")
            .arg(out);
        c.output().unwrap()
    };
    let p = ["--param", "regions.0.p=0.5:2"];
    for (name, args, what) in [
        (
            "measure",
            vec![p[0], p[1], "--minimise", "peak y"],
            "peak x0.7",
        ),
        (
            "bounds",
            vec!["--param", "regions.0.p=2:1", "--minimise", "peak x0.7"],
            "lo < hi",
        ),
        (
            "key",
            vec!["--param", "regions.0.pp=1:2", "--minimise", "peak x0.7"],
            "pp",
        ),
        (
            "per",
            vec![p[0], p[1], "--minimise", "peak x0.7", "--per", "mass.water"],
            "--per mass.water",
        ),
    ] {
        let out_dir = dir.path().join(name);
        let out = optimise(&args, &out_dir);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{name}: {err}");
        assert!(err.contains(what), "{name}: {err}");
        assert!(!out_dir.exists(), "{name}");
    }
    let ok = dir.path().join("ok");
    let out = optimise(&[p[0], p[1], "--minimise", "peak x0.7"], &ok);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    for f in ["optimise.md", "optimise.csv", "optimise.png"] {
        assert!(ok.join(f).is_file(), "{f} missing");
    }
    let line = stdout.lines().find(|l| l.starts_with("optimum:")).unwrap();
    let x: f64 = line
        .split("regions.0.p=")
        .nth(1)
        .and_then(|s| s.split_whitespace().next())
        .unwrap()
        .parse()
        .unwrap();
    assert!(x < 0.55, "{line}");
}

/// A run owns its folder: a second run into it is refused (its files untouched) unless
/// `--overwrite`, which replaces exactly the files of the manifest; a file the program did
/// not write blocks the run and is kept.
#[test]
fn a_used_output_folder_is_refused_unless_overwritten() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    let run = |extra: &[&str]| {
        blastsph()
            .args([
                "run",
                "sod",
                "--quiet",
                "--no-plots",
                "--set",
                "particles.n=200",
            ])
            .args(extra)
            .arg("--out")
            .arg(&out)
            .output()
            .unwrap()
    };
    assert!(run(&[]).status.success());
    let manifest = std::fs::read_to_string(out.join("blastsph-manifest.txt")).unwrap();
    for f in [
        "final.csv",
        "gauges.csv",
        "history.csv",
        "summary.json",
        "sod.pvd",
    ] {
        assert!(manifest.lines().any(|l| l == f), "{f} not in {manifest}");
    }
    let before = std::fs::read(out.join("final.csv")).unwrap();
    let second = run(&["--set", "time.end=0.1"]);
    let err = String::from_utf8_lossy(&second.stderr);
    assert_eq!(second.status.code(), Some(1), "{err}");
    assert!(
        err.contains("--overwrite") && err.contains("earlier run"),
        "{err}"
    );
    assert_eq!(std::fs::read(out.join("final.csv")).unwrap(), before);
    // overwritten: a new run, with no file of the first left (it had two snapshots, this
    // one stops at the first output time)
    let third = run(&["--overwrite", "--set", "time.end=0.01"]);
    assert!(
        third.status.success(),
        "{}",
        String::from_utf8_lossy(&third.stderr)
    );
    assert_ne!(std::fs::read(out.join("final.csv")).unwrap(), before);
    assert!(!out.join("snap_0001.vtu").exists());
    // a foreign file: refused even with --overwrite, and kept
    std::fs::write(out.join("notes.txt"), "mine").unwrap();
    let fourth = run(&["--overwrite"]);
    let err = String::from_utf8_lossy(&fourth.stderr);
    assert_eq!(fourth.status.code(), Some(1), "{err}");
    assert!(err.contains("notes.txt"), "{err}");
    assert_eq!(
        std::fs::read_to_string(out.join("notes.txt")).unwrap(),
        "mine"
    );
}

/// SIGINT / SIGTERM stop a real run after a whole step: exit 130 / 143, and the records so
/// far are written (`gauges.csv`, `history.csv`, `summary.json` with `status =
/// "interrupted"`, the state as `interrupted_state.csv`).
#[cfg(unix)]
#[test]
fn a_signal_stops_a_run_and_keeps_its_records() {
    for (sig, code) in [("-INT", 130), ("-TERM", 143)] {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("run");
        // a run of minutes: 20 000 particles in the shock tube
        let child = blastsph()
            .args(["run", "sod", "--quiet", "--no-plots", "--no-snapshots"])
            .args(["--set", "particles.n=20000", "--out"])
            .arg(&out)
            .stdout(std::process::Stdio::piped())
            .stderr(std::process::Stdio::piped())
            .spawn()
            .unwrap();
        std::thread::sleep(std::time::Duration::from_millis(1500));
        let killed = Command::new("kill")
            .args([sig, &child.id().to_string()])
            .status()
            .unwrap();
        assert!(killed.success());
        let res = child.wait_with_output().unwrap();
        let err = String::from_utf8_lossy(&res.stderr);
        assert_eq!(res.status.code(), Some(code), "{sig}: {err}");
        assert!(err.contains("interrupted"), "{err}");
        let s: Summary =
            serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap())
                .unwrap();
        assert_eq!(s.status.as_str(), "interrupted");
        assert!(s.steps > 0, "{sig}: no step before the signal");
        let history = std::fs::read_to_string(out.join("history.csv")).unwrap();
        let gauges = std::fs::read_to_string(out.join("gauges.csv")).unwrap();
        // a header, the initial state and one row per step
        assert_eq!(history.lines().count() as u64, s.steps + 2, "{sig}");
        assert_eq!(gauges.lines().count() as u64, s.steps + 2, "{sig}");
        assert!(out.join("interrupted_state.csv").exists());
        assert!(!out.join("final.csv").exists());
    }
}

/// A case too large for the memory this process may use is refused with the estimate,
/// before anything is allocated or written (here under a 4 GB address-space limit).
#[cfg(unix)]
#[test]
fn a_case_too_large_for_the_memory_is_refused_with_the_estimate() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("big");
    let bin = env!("CARGO_BIN_EXE_blastsph");
    for cmd in ["check sod", "run sod --quiet --out"] {
        let script = format!(
            "ulimit -v 4000000; exec {bin} {cmd} {} --set particles.n=20000000",
            if cmd.starts_with("run") {
                out.to_str().unwrap()
            } else {
                ""
            }
        );
        let res = Command::new("sh").args(["-c", &script]).output().unwrap();
        let err = String::from_utf8_lossy(&res.stderr);
        assert_eq!(res.status.code(), Some(1), "{cmd}: {err}");
        assert!(
            err.contains("20000000 particles need about") && err.contains("GB"),
            "{cmd}: {err}"
        );
        assert!(!out.exists());
    }
}

/// One computation whatever the way in: `run` (1 and 2 threads), `sweep` (two runs at a
/// time) and the library API, called from here (so that the generic code is compiled at
/// another call site), give byte-identical `final.csv` for the contact shield at 50 x 50
/// past 50 us. Before, initial smoothing lengths computed as `powf(0.5)` at one call site
/// and `sqrt` at another differed by one ulp in two particles, and the runs parted.
#[test]
fn run_sweep_and_library_compute_the_same_state() {
    use blastsph::job::observer::NoObserver;
    use blastsph::setup::case::CaseSource;
    let dir = tempfile::tempdir().unwrap();
    let set = [
        "chamber.cells=50",
        "time.end=5.5e-5",
        "time.output_times=[5.5e-5]",
    ];
    let run = |threads: &str, out: &std::path::Path| {
        let mut c = blastsph();
        c.args([
            "--threads",
            threads,
            "run",
            "chamber-contact",
            "--quiet",
            "--no-plots",
        ]);
        for s in set {
            c.args(["--set", s]);
        }
        let r = c.arg("--out").arg(out).output().unwrap();
        assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
        std::fs::read(out.join("final.csv")).unwrap()
    };
    let one = run("1", &dir.path().join("run1"));
    assert_eq!(one, run("2", &dir.path().join("run2")), "1 and 2 threads");
    let mut c = blastsph();
    c.args(["sweep", "chamber-contact", "--jobs", "2"]);
    c.args(["--param", "chamber.water=0.8,1.0"]);
    for s in set {
        c.args(["--set", s]);
    }
    let sweep_dir = dir.path().join("sweep");
    let r = c.arg("--out").arg(&sweep_dir).output().unwrap();
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let swept = std::fs::read(sweep_dir.join("chamber.water=1.0/final.csv")).unwrap();
    assert_eq!(one, swept, "run and sweep");
    let src = CaseSource::resolve("chamber-contact").unwrap();
    let sets: Vec<String> = set.iter().map(|s| s.to_string()).collect();
    let lib = dir.path().join("lib");
    let case = src.parse(&sets).unwrap();
    let opts = blastsph::job::run::RunOptions {
        out: lib.clone(),
        quiet: true,
        snapshots: true,
        plots: false,
        overwrite: false,
        checkpoint_every: None,
    };
    blastsph::job::run::run_with(src.build::<2>(&case).unwrap(), &opts, &NoObserver).unwrap();
    assert_eq!(
        one,
        std::fs::read(lib.join("final.csv")).unwrap(),
        "run and library"
    );
}

/// Periodic checkpoints through the command line: a run that writes them often leaves its
/// last one, and `blastsph resume` from it repeats the run's end exactly; a folder without
/// a checkpoint is a clear error.
#[test]
fn resume_continues_from_the_last_periodic_checkpoint() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    let r = blastsph()
        .args([
            "run",
            "sod",
            "--quiet",
            "--no-plots",
            "--checkpoint-every",
            "0.05",
        ])
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    assert!(out.join("checkpoint.bin").exists());
    let before: Vec<Vec<u8>> = ["final.csv", "gauges.csv", "history.csv"]
        .iter()
        .map(|f| std::fs::read(out.join(f)).unwrap())
        .collect();
    let r = blastsph()
        .args(["--threads", "2", "resume", "--quiet"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    for (k, f) in ["final.csv", "gauges.csv", "history.csv"]
        .iter()
        .enumerate()
    {
        assert!(
            std::fs::read(out.join(f)).unwrap() == before[k],
            "{f} differs"
        );
    }
    let empty = dir.path().join("empty");
    std::fs::create_dir_all(&empty).unwrap();
    let r = blastsph().arg("resume").arg(&empty).output().unwrap();
    let err = String::from_utf8_lossy(&r.stderr);
    assert_eq!(r.status.code(), Some(1), "{err}");
    assert!(err.contains("checkpoint.bin"), "{err}");
}
