//! Figures of a run, made from the files in its output folder (so that `blastsph plot DIR`
//! and the end of a run draw the same thing): gauge pressure histories, 1D profiles with
//! the exact solution beside them, and the energy / burn history.

use crate::output::plot::{Plot, Series};
use std::fs;
use std::io;
use std::path::{Path, PathBuf};

/// Reads a CSV file with a header line into (column names, rows of numbers); non-numeric
/// cells become NaN.
pub fn read_csv(path: &Path) -> io::Result<(Vec<String>, Vec<Vec<f64>>)> {
    let text = fs::read_to_string(path)?;
    let mut lines = text.lines();
    let head: Vec<String> = lines
        .next()
        .ok_or_else(|| {
            io::Error::new(
                io::ErrorKind::InvalidData,
                format!("{}: empty file", path.display()),
            )
        })?
        .split(',')
        .map(|s| s.trim().to_string())
        .collect();
    let rows = lines
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            l.split(',')
                .map(|c| c.trim().parse::<f64>().unwrap_or(f64::NAN))
                .collect()
        })
        .collect();
    Ok((head, rows))
}

fn column(head: &[String], name: &str) -> Option<usize> {
    head.iter().position(|h| h == name)
}

/// Draws every figure the folder's files allow; returns the PNG files written.
pub fn plot_run_dir(dir: &Path) -> io::Result<Vec<PathBuf>> {
    let mut out = Vec::new();
    gauges_figure(dir, &mut out)?;
    wall_loads_figure(dir, &mut out)?;
    profiles_figure(dir, &mut out)?;
    peaks_figure(dir, &mut out)?;
    snapshots_figure(dir, &mut out)?;
    equilibrium_figure(dir, &mut out)?;
    energy_figure(dir, &mut out)?;
    Ok(out)
}

/// `gauges.png`: the pressure history of every gauge.
fn gauges_figure(dir: &Path, out: &mut Vec<PathBuf>) -> io::Result<()> {
    let g = dir.join("gauges.csv");
    if g.exists() {
        let (head, rows) = read_csv(&g)?;
        if head.len() > 1 && !rows.is_empty() {
            let mut plot = Plot::new("Gauge pressure histories", "time t (s)", "pressure p (Pa)");
            for (k, name) in head.iter().enumerate().skip(1) {
                plot = plot.series(Series::line(
                    name.clone(),
                    rows.iter()
                        .map(|r| (r[0], r.get(k).copied().unwrap_or(f64::NAN)))
                        .collect(),
                ));
            }
            let f = dir.join("gauges.png");
            plot.write_png(&f)?;
            out.push(f);
        }
    }
    Ok(())
}

/// `wall_loads.png`: the pressure on each wall against time, one panel per wall, one
/// line per segment (labelled by its centre along the wall): the records averaged over
/// `[wall_loads] average` (`wall_loads_mean.csv`) where the run wrote them, else as
/// sampled.
fn wall_loads_figure(dir: &Path, out: &mut Vec<PathBuf>) -> io::Result<()> {
    let mean = dir.join("wall_loads_mean.csv");
    let averaged = mean.exists();
    let f = if averaged {
        mean
    } else {
        dir.join("wall_loads.csv")
    };
    if !f.exists() {
        return Ok(());
    }
    let (head, rows) = read_csv(&f)?;
    if head.len() < 2 || rows.is_empty() {
        return Ok(());
    }
    // the walls in their order of appearance, each with its columns
    let mut walls: Vec<(String, Vec<usize>)> = Vec::new();
    for (k, name) in head.iter().enumerate().skip(1) {
        let face = name.split('@').next().unwrap_or(name).to_string();
        match walls.iter_mut().find(|(w, _)| *w == face) {
            Some((_, cols)) => cols.push(k),
            None => walls.push((face, vec![k])),
        }
    }
    let panels: Vec<Plot> = walls
        .iter()
        .map(|(face, cols)| {
            let what = if averaged { " (running mean)" } else { "" };
            let mut plot = Plot::new(
                format!("Load on the wall {face} by segment{what}"),
                "time t (s)",
                "wall pressure p (Pa)",
            );
            for &k in cols {
                let label = head[k].split_once('@').map_or("", |(_, at)| at);
                let pts: Vec<(f64, f64)> = rows.iter().map(|r| (r[0], r[k])).collect();
                plot = plot.series(Series::line(label.to_string(), thin(&pts, 2000)));
            }
            plot
        })
        .collect();
    let png = dir.join("wall_loads.png");
    crate::output::plot::write_panels(&png, &panels, 2.min(panels.len()), 900, 600)?;
    out.push(png);
    Ok(())
}

/// `profiles.png`: the 1D pressure profiles, with the exact solution where it was written.
fn profiles_figure(dir: &Path, out: &mut Vec<PathBuf>) -> io::Result<()> {
    let mut profiles: Vec<PathBuf> = fs::read_dir(dir)?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| {
            p.file_name()
                .and_then(|n| n.to_str())
                .is_some_and(|n| n.starts_with("profile_") && n.ends_with(".csv"))
        })
        .collect();
    profiles.sort();
    if !profiles.is_empty() {
        let mut plot = Plot::new(
            "Pressure profiles (SPH: markers, exact: dashed)",
            "position x (m)",
            "pressure p (Pa)",
        );
        for f in &profiles {
            let (head, rows) = read_csv(f)?;
            let (Some(ix), Some(ip), Some(it)) =
                (column(&head, "x"), column(&head, "p"), column(&head, "t"))
            else {
                continue;
            };
            let t = rows.first().map(|r| r[it]).unwrap_or(f64::NAN);
            let mut pts: Vec<(f64, f64)> = rows.iter().map(|r| (r[ix], r[ip])).collect();
            pts.sort_by(|a, b| a.0.partial_cmp(&b.0).unwrap_or(std::cmp::Ordering::Equal));
            plot = plot.series(Series::markers(format!("t = {:.3e} s", t), thin(&pts, 400)));
            if let Some(ie) = column(&head, "p_exact") {
                let mut ex: Vec<(f64, f64)> = rows.iter().map(|r| (r[ix], r[ie])).collect();
                ex.sort_by(|a, b| a.0.partial_cmp(&b.0).unwrap_or(std::cmp::Ordering::Equal));
                plot = plot.series(Series::dashed("", thin(&ex, 800)));
            }
        }
        let f = dir.join("profiles.png");
        plot.write_png(&f)?;
        out.push(f);
    }
    Ok(())
}

/// `peaks.png`: the underwater explosion's peaks against Cole's law.
fn peaks_figure(dir: &Path, out: &mut Vec<PathBuf>) -> io::Result<()> {
    let pk = dir.join("peaks.csv");
    if pk.exists() {
        let (head, rows) = read_csv(&pk)?;
        if let (Some(ia), Some(is), Some(ic)) = (
            column(&head, "r_over_a"),
            column(&head, "peak_sph"),
            column(&head, "peak_cole"),
        ) {
            let plot = Plot::new(
                "Underwater explosion: peak pressure",
                "distance R/a",
                "peak pressure (Pa)",
            )
            .log_x()
            .log_y()
            .series(Series::line_markers(
                "SPH",
                rows.iter().map(|r| (r[ia], r[is])).collect(),
            ))
            .series(Series::dashed(
                "Cole (1948)",
                rows.iter().map(|r| (r[ia], r[ic])).collect(),
            ));
            let f = dir.join("peaks.png");
            plot.write_png(&f)?;
            out.push(f);
        }
    }
    Ok(())
}

/// `particles_NNNN_density.png` and `_pressure.png`: scatter plots of the 2D particle
/// snapshots.
fn snapshots_figure(dir: &Path, out: &mut Vec<PathBuf>) -> io::Result<()> {
    let snaps = dir.join("snapshots.csv");
    if snaps.exists() {
        let (_, rows) = read_csv(&snaps)?;
        for r in rows {
            let (k, t) = (r[0] as usize, r[1]);
            let f = dir.join(format!("particles_{k:04}.csv"));
            if !f.exists() {
                continue;
            }
            let (head, rows) = read_csv(&f)?;
            let col = |n: &str| column(&head, n);
            let (Some(ix), Some(iy), Some(ir), Some(ip)) =
                (col("x"), col("y"), col("rho"), col("p"))
            else {
                continue;
            };
            let get = |c: usize| rows.iter().map(|r| r[c]).collect::<Vec<f64>>();
            let (x, y) = (get(ix), get(iy));
            let us = t * 1e6;
            for (c, what, unit, name) in [
                (ir, "density", "rho (kg/m^3)", "density"),
                (ip, "pressure", "p (Pa)", "pressure"),
            ] {
                let out_f = dir.join(format!("particles_{k:04}_{name}.png"));
                crate::output::plot::write_scatter(
                    &out_f,
                    &format!("{what} at t = {us:.0} us"),
                    &x,
                    &y,
                    &get(c),
                    unit,
                    true,
                )?;
                out.push(out_f);
            }
        }
    }
    Ok(())
}

/// `equilibrium.png`: the chamber pressure: mean of the gauges, volume-averaged gas and
/// each gauge's reading for the settling test.
fn equilibrium_figure(dir: &Path, out: &mut Vec<PathBuf>) -> io::Result<()> {
    let eq = dir.join("equilibrium.csv");
    if eq.exists() {
        let (head, rows) = read_csv(&eq)?;
        if rows.len() > 1 {
            let pts = |c: usize| -> Vec<(f64, f64)> {
                thin(
                    &rows
                        .iter()
                        .filter(|r| r.len() > c)
                        .map(|r| (r[0], r[c] / 1e5))
                        .collect::<Vec<_>>(),
                    2000,
                )
            };
            // log axis: the blast (kbar) and the late level (tens of bar) both readable
            let mut plot = Plot::new("Chamber pressure", "time t (s)", "pressure (bar)")
                .log_y()
                .series(Series::line("mean of the gauges", pts(1)))
                .series(Series::dashed("volume-averaged gas", pts(3)));
            // each gauge's reading for the settling test (columns after the fifth)
            for (c, name) in head.iter().enumerate().skip(5) {
                plot = plot.series(Series::line(name, pts(c)));
            }
            let f = dir.join("equilibrium.png");
            plot.write_png(&f)?;
            out.push(f);
        }
    }
    Ok(())
}

/// `energy.png`: the kinetic, internal and total energy history.
fn energy_figure(dir: &Path, out: &mut Vec<PathBuf>) -> io::Result<()> {
    let h = dir.join("history.csv");
    if h.exists() {
        let (head, rows) = read_csv(&h)?;
        if rows.len() > 1 {
            let mut plot = Plot::new("Energy history", "time t (s)", "energy (J, per m^(3-d))");
            for name in ["kinetic", "internal", "total"] {
                if let Some(k) = column(&head, name) {
                    plot = plot.series(Series::line(
                        name,
                        thin(&rows.iter().map(|r| (r[0], r[k])).collect::<Vec<_>>(), 2000),
                    ));
                }
            }
            let f = dir.join("energy.png");
            plot.write_png(&f)?;
            out.push(f);
        }
    }
    Ok(())
}

/// At most about `n` points, evenly picked (keeps plots light).
fn thin(p: &[(f64, f64)], n: usize) -> Vec<(f64, f64)> {
    let step = p.len().div_ceil(n.max(1)).max(1);
    p.iter().step_by(step).cloned().collect()
}
