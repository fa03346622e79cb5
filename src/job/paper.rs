//! `blastsph paper`: reproduces the studies of Liu, Liu & Lam (2002), sections 5 and 7, and
//! writes a report folder (`report.md` with the paper's published numbers beside ours, and
//! the figures as PNG).

use crate::job::observer::RunObserver;
use crate::job::sweep::{self, Point};
use crate::measure::summary::{Summary, Verification};
use crate::output::plot::{Plot, Series};
use crate::setup::case::CaseSource;
use std::fmt::Write as _;
use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// The paper's Table 4: water thickness (units of 0.025 m), equilibrium pressure (bar).
pub const TABLE4: [(f64, f64); 6] = [
    (0.0, 48.3),
    (0.4, 35.6),
    (0.8, 28.4),
    (1.0, 8.6),
    (1.4, 15.8),
    (1.8, 26.8),
];

/// Non-contact results (section 7.3): (gap, water, equilibrium pressure in bar, % of no water).
pub const NON_CONTACT: [(f64, f64, f64, f64); 2] = [(1.0, 1.0, 8.0, 16.6), (1.0, 2.0, 11.4, 23.6)];

/// Options of the reproduction.
#[derive(Debug, Clone)]
pub struct PaperOptions {
    pub out: PathBuf,
    /// Extra overrides of every chamber run (e.g. `chamber.cells=50` for a quick look).
    pub chamber_set: Vec<String>,
    /// Runs at a time and threads per run.
    pub jobs: usize,
    pub threads: usize,
    /// Leave out the 1D verification runs (slabs, underwater explosion).
    pub chamber_only: bool,
    /// Replace the files of an earlier reproduction's runs (see
    /// [`crate::output::folder`]); without it a used run folder is refused.
    pub overwrite: bool,
}

struct Job {
    key: &'static str,
    case: &'static str,
    point: Point,
}

fn job(key: &'static str, case: &'static str, label: &str, set: Vec<String>) -> Job {
    Job {
        key,
        case,
        point: Point {
            label: label.to_string(),
            overrides: set,
        },
    }
}

/// Runs everything, reporting each run's start and end to `obs`, and writes `report.md`;
/// returns its path.
pub fn reproduce(opts: &PaperOptions, obs: &dyn RunObserver) -> anyhow::Result<PathBuf> {
    let started = Instant::now();
    std::fs::create_dir_all(&opts.out)?;
    let jobs = job_list(opts);
    let summaries = run_jobs(&jobs, opts, obs)?;
    let get = |key: &str| -> Vec<(&Job, &Summary)> {
        jobs.iter()
            .zip(&summaries)
            .filter(|(j, _)| j.key == key)
            .filter_map(|(j, s)| s.as_ref().map(|s| (j, s)))
            .collect()
    };
    let mut md = header(opts);
    if !opts.chamber_only {
        verification_section(&mut md, &get("slab-wall"), &get("slab-free"), &get("undex"));
    }
    let air = get("air");
    let contact = get("contact");
    let gap = get("gap");
    chamber_section(&mut md, &opts.out, &air, &contact, &gap)?;
    let wall = started.elapsed().as_secs_f64();
    let _ = writeln!(
        md,
        "\n## Run time\n\n{} runs in {:.0} s ({:.1} min) of wall time, {} at a time with {} \
         thread(s) each, on a machine with {} cores.\n",
        jobs.len(),
        wall,
        wall / 60.0,
        opts.jobs,
        opts.threads,
        std::thread::available_parallelism().map_or(0, |n| n.get())
    );
    let path = opts.out.join("report.md");
    crate::output::files::write_atomic(&path, |w| w.write_all(md.as_bytes()))?;
    Ok(path)
}

/// The runs of the reproduction: the verification cases (unless `chamber_only`), then the
/// chamber without water, the contact shields of Table 4 and the air-gap cases.
fn job_list(opts: &PaperOptions) -> Vec<Job> {
    let cs = |extra: &[String]| {
        let mut v = opts.chamber_set.clone();
        v.extend(extra.iter().cloned());
        v
    };
    let mut jobs = Vec::new();
    if !opts.chamber_only {
        jobs.push(job("slab-wall", "tnt-slab-wall", "slab-wall", vec![]));
        jobs.push(job("slab-free", "tnt-slab-free", "slab-free", vec![]));
        jobs.push(job("undex", "undex-sphere", "undex-sphere", vec![]));
    }
    jobs.push(job("air", "chamber-air", "chamber-air", cs(&[])));
    for (w, _) in &TABLE4[1..] {
        jobs.push(job(
            "contact",
            "chamber-contact",
            &format!("contact-water={w}"),
            cs(&[format!("chamber.water={w}")]),
        ));
    }
    for (g, w, _, _) in &NON_CONTACT {
        jobs.push(job(
            "gap",
            "chamber-gap",
            &format!("gap={g}-water={w}"),
            cs(&[format!("chamber.gap={g}"), format!("chamber.water={w}")]),
        ));
    }
    jobs
}

/// Runs every job, `opts.jobs` at a time; the summaries in the order of `jobs`.
fn run_jobs(
    jobs: &[Job],
    opts: &PaperOptions,
    obs: &dyn RunObserver,
) -> anyhow::Result<Vec<Option<Summary>>> {
    // one pool of runs for all cases, `jobs` at a time, the long chamber runs first so that
    // the short ones fill the gaps at the end
    let mut sources: Vec<(&str, CaseSource)> = Vec::new();
    for j in jobs {
        if !sources.iter().any(|(c, _)| *c == j.case) {
            sources.push((j.case, CaseSource::resolve(j.case)?));
        }
    }
    let src_of = |case: &str| &sources.iter().find(|(c, _)| *c == case).unwrap().1;
    let mut order: Vec<usize> = (0..jobs.len()).collect();
    order.sort_by_key(|&k| !jobs[k].case.starts_with("chamber"));
    let runs: Vec<(&CaseSource, Point)> = order
        .iter()
        .map(|&k| (src_of(jobs[k].case), jobs[k].point.clone()))
        .collect();
    let res = sweep::run_many(
        &runs,
        &opts.out.join("runs"),
        opts.jobs,
        opts.threads,
        opts.overwrite,
        obs,
    )?;
    let mut summaries: Vec<Option<Summary>> = vec![None; jobs.len()];
    for (k, s) in order.into_iter().zip(res) {
        summaries[k] = Some(s);
    }
    Ok(summaries)
}

/// The report's title and the paragraph on how it was made.
fn header(opts: &PaperOptions) -> String {
    let mut md = String::new();
    let _ = writeln!(
        md,
        "# Reproduction of Liu, Liu & Lam (2002), \"Investigations into water mitigation using a meshless particle method\"\n"
    );
    let _ = writeln!(
        md,
        "Written by `blastsph paper` (blastsph {}). Chamber overrides: `{}`. Every run's \
         folder (summary.json, gauges.csv, history.csv, equilibrium.csv, snapshots, figures) \
         is under `runs/`.\n",
        env!("CARGO_PKG_VERSION"),
        if opts.chamber_set.is_empty() {
            "none (the paper's 100 x 100 layout)".to_string()
        } else {
            opts.chamber_set.join(" ")
        }
    );
    md
}

fn rel(run_label: &str, file: &str) -> String {
    format!("runs/{}/{file}", sweep::folder_name(run_label))
}

/// A number that may be missing, NaN when it is.
fn f(v: Option<f64>) -> f64 {
    v.unwrap_or(f64::NAN)
}

fn verification_section(
    md: &mut String,
    wall: &[(&Job, &Summary)],
    free: &[(&Job, &Summary)],
    undex: &[(&Job, &Summary)],
) {
    let _ = writeln!(md, "## Section 5: verification\n");
    let _ = writeln!(
        md,
        "### 1D TNT slab detonation (Figs. 3, 4)\n\nThe paper shows the profiles only; we \
         compare with the exact CJ detonation followed by the Taylor wave.\n\n\
         | run | peak / p_CJ | front x (m) | exact front (m) | plateau / exact | L1(p) rel | status |\n|---|---|---|---|---|---|---|"
    );
    for (j, s) in wall.iter().chain(free) {
        let m = match &s.verification {
            Some(Verification::Taylor(c)) => Some(c.metrics),
            _ => None,
        };
        let m = |what: fn(&crate::measure::verify::SlabMetrics) -> f64| f(m.as_ref().map(what));
        let _ = writeln!(
            md,
            "| {} | {:.3} | {:.4} | {:.4} | {:.3} | {:.3} | {} |",
            j.point.label,
            m(|m| m.peak_p) / m(|m| m.p_cj),
            m(|m| m.front_x),
            m(|m| m.front_exact),
            m(|m| m.plateau_p) / m(|m| m.plateau_exact),
            m(|m| m.l1_rel),
            s.status
        );
    }
    for (j, _) in wall.iter().chain(free) {
        let _ = writeln!(
            md,
            "\n![{} profiles]({})",
            j.point.label,
            rel(&j.point.label, "profiles.png")
        );
    }
    let _ = writeln!(
        md,
        "\nThe paper's Figs. 3-4 show a CJ spike near 21 GPa and the expansion behind it; the \
         SPH front is smeared over a few smoothing lengths, which is what the L1 error measures.\n"
    );
    let _ = writeln!(
        md,
        "### Spherical underwater explosion (Fig. 5)\n\n| gauge | R/a | SPH peak (MPa) | Cole (MPa) | SPH/Cole |\n|---|---|---|---|---|"
    );
    for (j, s) in undex {
        let peaks = match &s.verification {
            Some(Verification::Cole(c)) => &c.peaks[..],
            _ => &[],
        };
        for r in peaks {
            let _ = writeln!(
                md,
                "| {} | {:.1} | {:.2} | {:.2} | {:.3} |",
                r.gauge,
                r.r_over_a,
                r.peak_sph / 1e6,
                r.peak_cole / 1e6,
                r.ratio
            );
        }
        let _ = writeln!(
            md,
            "\n![underwater peaks]({})\n",
            rel(&j.point.label, "peaks.png")
        );
    }
    let _ = writeln!(
        md,
        "The paper reports agreement with Cole's law in Fig. 5 without numbers. Our peaks are \
         above Cole near the charge and below it far out: the shock is smeared over a few \
         particle spacings, which lowers its peak more the farther it has travelled (peaks rise \
         4-6 % per doubling of the resolution).\n"
    );
}

/// Gauge names of a summary in order.
fn gauge_names(s: &Summary) -> Vec<String> {
    s.gauges.iter().map(|g| g.name.clone()).collect()
}

/// Gauge `k`'s peak pressure, Pa.
fn peak(s: &Summary, k: usize) -> f64 {
    s.gauge_peak(k)
}

/// Gauge `k`'s arrival time, s.
fn arrival(s: &Summary, k: usize) -> f64 {
    s.gauge_arrival(k)
}

/// Displays like the JSON value of an optional flag: `true`, `false` or `null`.
fn flag(b: Option<bool>) -> String {
    b.map_or("null".into(), |b| b.to_string())
}

fn chamber_section(
    md: &mut String,
    out: &Path,
    air: &[(&Job, &Summary)],
    contact: &[(&Job, &Summary)],
    gap: &[(&Job, &Summary)],
) -> anyhow::Result<()> {
    let _ = writeln!(md, "## Section 7: TNT in a rigidly confined chamber\n");
    let Some((aj, a)) = air.first() else {
        let _ = writeln!(md, "(the no-water run is missing)");
        return Ok(());
    };
    let p_air = f(a.equilibrium_p());
    air_part(md, out, &aj.point.label, a, p_air);
    let rows = contact_table(md, a, contact, p_air);
    contact_ratios(md, a, contact);
    contact_figures(md, out, a, contact, &rows)?;
    gap_table(md, out, gap, p_air);
    discussion(md, p_air, &rows, gap, a, contact);
    Ok(())
}

/// The chamber, the definitions, and the run without water (Figs. 7, 8).
fn air_part(md: &mut String, out: &Path, label: &str, a: &Summary, p_air: f64) {
    let e0 = a.energy_initial;
    let eq = a.equilibrium();
    let bracket = eq.and_then(|e| e.energy_bracket);
    let _ = writeln!(
        md,
        "Chamber: quarter model, walls at x = y = L = 0.5 m (docs/chamber.md; the paper \
         does not give the size), {} particles, programmed burn from the centre. The gauges \
         read whatever covers them, as a transducer would: air, products or water \
         (Shepard interpolation over every material; the material at each peak and the \
         share of the time each covered the gauge are in the run's `summary.json`). \
         Arrival: the first time a gauge reads twice the ambient (the larger of its first \
         reading and the chamber's ambient air); peak: the largest pressure within 0.1 ms after it (the \
         incident shock; later reflections and late spikes are in `max_p`). The \
         equilibrium: the chamber has settled once, over the trailing 1 ms, the gauges \
         (reading the gas mixture, air and products, never water) agree in their time \
         means within 0.2 ((max - min)/mean) and their mean stays within 0.2 of its window \
         mean; the equilibrium pressure is then the window mean of the volume-averaged \
         gas pressure (`crate::measure::equilibrium`: less noisy than the gauges, which \
         read a few particles each; their level is `gauges_p`). The run stops there, or \
         at 5 ms with `settled: false` and the means over the last window.\n",
        a.particles
    );
    let _ = writeln!(
        md,
        "### Explosion in air (Figs. 7, 8)\n\n| quantity | blastsph | paper |\n|---|---|---|\n\
         | equilibrium gas pressure (bar) | {:.1} (settled: {}, at t = {:.2} ms) | 48.3 |\n\
         | energy bracket 0.3 E/A - 0.4 E/A (bar) | {:.1} - {:.1} (within: {}) | (48.3 fits L = 0.525-0.61 m) |\n\
         | total energy E (MJ/m) | {:.3} | - |\n| energy drift | {:+.2e} | - |\n| escaped particles | {} | - |\n",
        p_air / 1e5,
        flag(eq.map(|e| e.settled)),
        f(eq.and_then(|e| e.t)) * 1e3,
        f(bracket.map(|b| b.low)) / 1e5,
        f(bracket.map(|b| b.high)) / 1e5,
        flag(bracket.map(|b| b.within)),
        e0 / 1e6,
        a.energy_drift,
        a.escaped_particles
    );
    let names = gauge_names(a);
    let _ = writeln!(md, "| gauge | peak (MPa) | arrival (us) |\n|---|---|---|");
    for (k, n) in names.iter().enumerate() {
        let _ = writeln!(
            md,
            "| {n} | {:.2} | {:.1} |",
            peak(a, k) / 1e6,
            arrival(a, k) * 1e6
        );
    }
    let _ = writeln!(
        md,
        "\n![gauge histories in air (Fig. 8)]({})\n\n![gas pressure]({})\n",
        rel(label, "gauges.png"),
        rel(label, "equilibrium.png")
    );
    snapshot_links(md, label, out, "Fig. 7: explosion in air");
}

/// Table 4: the equilibrium pressure behind each contact shield; returns (thickness,
/// p_eq / p_eq without water) per shield.
fn contact_table(
    md: &mut String,
    a: &Summary,
    contact: &[(&Job, &Summary)],
    p_air: f64,
) -> Vec<(f64, f64)> {
    let _ = writeln!(
        md,
        "### Contact water shield (Table 4, Figs. 9-12)\n\n| water thickness | p_eq (bar) | settled at | normalised (%) | paper p_eq (bar) | paper (%) | energy drift | status |\n|---|---|---|---|---|---|---|---|"
    );
    let _ = writeln!(
        md,
        "| 0 | {:.1} | {} | 100 | 48.3 | 100 | {:+.2e} | {} |",
        p_air / 1e5,
        settled_at(a),
        a.energy_drift,
        a.status
    );
    let mut rows = Vec::new();
    for ((_, s), (w, pp)) in contact.iter().zip(&TABLE4[1..]) {
        let p = f(s.equilibrium_p());
        rows.push((*w, p / p_air));
        let _ = writeln!(
            md,
            "| {w} | {:.1} | {} | {:.1} | {pp} | {:.1} | {:+.2e} | {} |",
            p / 1e5,
            settled_at(s),
            100.0 * p / p_air,
            100.0 * pp / 48.3,
            s.energy_drift,
            s.status
        );
    }
    rows
}

/// Each contact shield's peaks and arrivals over those without water.
fn contact_ratios(md: &mut String, a: &Summary, contact: &[(&Job, &Summary)]) {
    let names = gauge_names(a);
    let _ = writeln!(
        md,
        "\n| water thickness | {} |\n|---|{}",
        names
            .iter()
            .map(|n| format!("peak {n} / air | arrival {n} / air"))
            .collect::<Vec<_>>()
            .join(" | "),
        "---|---|".repeat(names.len())
    );
    for (j, s) in contact {
        let mut row = format!("| {} |", j.point.label.trim_start_matches("contact-water="));
        for k in 0..names.len() {
            let _ = write!(
                row,
                " {:.3} | {:.3} |",
                peak(s, k) / peak(a, k),
                arrival(s, k) / arrival(a, k)
            );
        }
        let _ = writeln!(md, "{row}");
    }
}

/// Figs. 9 and 10 (normalised peaks and arrivals against the thickness), Table 4 as a
/// figure, and the snapshots of the thickness-1 shield.
fn contact_figures(
    md: &mut String,
    out: &Path,
    a: &Summary,
    contact: &[(&Job, &Summary)],
    rows: &[(f64, f64)],
) -> anyhow::Result<()> {
    let names = gauge_names(a);
    // Figs 9 and 10: normalised peaks and arrivals against thickness
    let mut peak_plot = Plot::new(
        "Normalised peak pressure (Fig. 9)",
        "water thickness / 0.025 m",
        "peak / peak without water",
    );
    let mut arr_plot = Plot::new(
        "Normalised arrival time (Fig. 10)",
        "water thickness / 0.025 m",
        "arrival / arrival without water",
    );
    for (k, n) in names.iter().enumerate() {
        let pts = |what: fn(&Summary, usize) -> f64| -> Vec<(f64, f64)> {
            contact
                .iter()
                .zip(&TABLE4[1..])
                .map(|((_, s), (w, _))| (*w, what(s, k) / what(a, k)))
                .filter(|p| p.1.is_finite())
                .collect()
        };
        peak_plot = peak_plot.series(Series::line_markers(n.clone(), pts(peak)));
        arr_plot = arr_plot.series(Series::line_markers(n.clone(), pts(arrival)));
    }
    let eq_pts: Vec<(f64, f64)> = rows.iter().map(|(w, r)| (*w, 100.0 * r)).collect();
    let paper_pts: Vec<(f64, f64)> = TABLE4.iter().map(|(w, p)| (*w, 100.0 * p / 48.3)).collect();
    let eq_plot = Plot::new(
        "Normalised equilibrium pressure (Table 4)",
        "water thickness / 0.025 m",
        "p_eq / p_eq without water (%)",
    )
    .series(Series::line_markers("blastsph", {
        let mut v = vec![(0.0, 100.0)];
        v.extend(eq_pts.iter().cloned());
        v
    }))
    .series(Series::dashed("paper", paper_pts));
    if !contact.is_empty() {
        peak_plot.write_png(&out.join("fig9_peaks.png"))?;
        arr_plot.write_png(&out.join("fig10_arrivals.png"))?;
        eq_plot.write_png(&out.join("table4_equilibrium.png"))?;
        let _ = writeln!(
            md,
            "\n![Fig. 9](fig9_peaks.png)\n\n![Fig. 10](fig10_arrivals.png)\n\n![Table 4](table4_equilibrium.png)\n"
        );
    }
    if let Some((j, _)) = contact.iter().find(|(j, _)| j.point.label.ends_with("=1")) {
        snapshot_links(
            md,
            &j.point.label,
            out,
            "Figs. 11-12: contact shield, thickness 1",
        );
    }
    Ok(())
}

/// The air-gap cases (section 7.3): equilibrium pressures and snapshots.
fn gap_table(md: &mut String, out: &Path, gap: &[(&Job, &Summary)], p_air: f64) {
    let _ = writeln!(
        md,
        "### Air gap before the water (section 7.3, Figs. 13-16)\n\n| gap | water | p_eq (bar) | settled at | normalised (%) | paper (bar) | paper (%) | status |\n|---|---|---|---|---|---|---|---|"
    );
    for ((_, s), (g, w, pb, pc)) in gap.iter().zip(&NON_CONTACT) {
        let p = f(s.equilibrium_p());
        let _ = writeln!(
            md,
            "| {g} | {w} | {:.1} | {} | {:.1} | {pb} | {pc} | {} |",
            p / 1e5,
            settled_at(s),
            100.0 * p / p_air,
            s.status
        );
    }
    for (j, _) in gap {
        snapshot_links(md, &j.point.label, out, &j.point.label);
    }
}

/// When the run's chamber settled (`2.38 ms`), or `not settled (mean of the last window)`.
fn settled_at(s: &Summary) -> String {
    match s.equilibrium().map(|e| (e.settled, e.t)) {
        Some((true, Some(t))) => format!("{:.2} ms", t * 1e3),
        _ => "not settled (mean of the last window)".into(),
    }
}

/// Links to the density and pressure scatter plots of a run that exist.
fn snapshot_links(md: &mut String, label: &str, out: &Path, title: &str) {
    let dir = out.join("runs").join(sweep::folder_name(label));
    let Ok((_, rows)) = crate::output::figures::read_csv(&dir.join("snapshots.csv")) else {
        return;
    };
    let _ = writeln!(md, "\n{title}, particle snapshots:\n");
    for r in rows {
        let k = r[0] as usize;
        if r[1] > 4.0e-4 {
            continue; // the paper's instants are all before 0.4 ms
        }
        for what in ["density", "pressure"] {
            let file = format!("particles_{k:04}_{what}.png");
            if dir.join(&file).exists() {
                let _ = write!(
                    md,
                    "![{what} at {:.0} us]({}) ",
                    r[1] * 1e6,
                    rel(label, &file)
                );
            }
        }
        let _ = writeln!(md);
    }
    let _ = writeln!(md);
}

fn discussion(
    md: &mut String,
    p_air: f64,
    rows: &[(f64, f64)],
    gap: &[(&Job, &Summary)],
    air: &Summary,
    contact: &[(&Job, &Summary)],
) {
    let _ = writeln!(md, "### Where we differ from the paper, and why\n");
    air_discussion(md, p_air, air);
    if let Some(best) = rows
        .iter()
        .cloned()
        .min_by(|a, b| a.1.partial_cmp(&b.1).unwrap_or(std::cmp::Ordering::Equal))
    {
        let _ = writeln!(
            md,
            "- Contact shields: our lowest normalised equilibrium pressure is {:.1} % at \
             thickness {} (paper: 17.8 % at 1.0, and a non-monotonic curve 73.7 / 58.8 / \
             17.8 / 32.7 / 55.5 %). Our scheme conserves total energy (drifts in the table), \
             and without heat conduction or droplet physics the water can hold only the \
             energy that the shock and the pair terms' dissipation put into it, plus its \
             share of the kinetic energy that is dissipated there; the paper's sharp \
             optimum at thickness 1 depends on how the energy is shared between water and \
             gas late in the run, which neither model resolves well (a shield 1.0 is 5 \
             water particles thick at 100 x 100 and 2.5 at 50 x 50; the peaks and arrivals \
             behind it are not converged between the two, README).",
            100.0 * best.1,
            best.0
        );
    }
    let near_reduced = contact.iter().all(|(_, s)| peak(s, 0) < peak(air, 0));
    let _ = writeln!(
        md,
        "- Peak pressures at the nearest gauge are {} by every contact shield (the paper: \
         reduced at every gauge, most at the nearest).",
        if near_reduced {
            "reduced"
        } else {
            "not all reduced"
        }
    );
    for (j, s) in gap {
        let _ = writeln!(
            md,
            "- {}: {:.1} % of the no-water equilibrium pressure (paper: 16.6 % for water 1, \
             23.6 % for water 2).",
            j.point.label,
            100.0 * f(s.equilibrium_p()) / p_air
        );
    }
    if !gap.is_empty() {
        let _ = writeln!(
            md,
            "- The gap cases are the least trustworthy here: at 50 x 50 the hot, light gap air \
             was seen to pass through a shield only 3 particles thick (at 20 us none of the \
             gap-air particles was left inside the water, and air crossed the water layer \
             at 10-15 km/s), and reached the nearest gauge ahead of the water; nothing in \
             the scheme stops one material's particles from passing between another's. \
             Check the gap runs' snapshots before using their numbers."
        );
    }
    let _ = writeln!(md);
}

/// The no-water run against the paper and the energy bracket.
fn air_discussion(md: &mut String, p_air: f64, air: &Summary) {
    let eq = air.equilibrium();
    let b = eq.and_then(|e| e.energy_bracket);
    let (lo, hi) = (f(b.map(|b| b.low)), f(b.map(|b| b.high)));
    let where_ = if p_air < lo {
        "below"
    } else if p_air > hi {
        "above"
    } else {
        "within"
    };
    let _ = writeln!(
        md,
        "- No-water equilibrium pressure: {:.1} bar against the paper's 48.3 bar ({:+.0} %), \
         {where_} the energy bracket {:.1}-{:.1} bar (with the kinetic energy gone, \
         p A = 0.3 E_products + 0.4 E_air for L = 0.5 m). The paper's 48.3 bar is below it \
         too; it fits L = 0.525-0.61 m. With the paper's layout a products particle is \
         about 1330 times heavier than the air particles of the same cell size; the \
         built-in chamber cases place 8 x 8 products particles in each charge cell (about \
         26 times the air's mass) and run the default Riemann scheme with the gas number \
         density among gas particles of alike mass (README), which lets the products fill \
         their share of the chamber. On the paper's layout no density rule does \
         (docs/multimaterial.md section 7). \
         The gauges' level is {:.1} bar; kinetic energy left: {:.1e} of the total.",
        p_air / 1e5,
        100.0 * (p_air / 48.3e5 - 1.0),
        lo / 1e5,
        hi / 1e5,
        f(eq.and_then(|e| e.gauges_p)) / 1e5,
        f(eq.and_then(|e| e.kinetic_fraction)),
    );
}
