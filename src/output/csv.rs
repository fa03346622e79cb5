//! The run's tables besides the particle and gauge files ([`crate::output::files`]):
//! `history.csv`, the 1D profiles `profile_NNNN.csv`, the snapshot index `snapshots.csv`,
//! `equilibrium.csv` and the underwater explosion's `peaks.csv`. Each is written atomically.

use crate::engine::particles::Particles;
use crate::output::files::write_atomic;
use std::io::{self, Write};
use std::path::Path;

/// One row of `history.csv`: time, energies, burnt fraction and what limited the step.
pub struct HistoryRow {
    /// (t, dt, kinetic, internal, total energy, burnt fraction).
    pub values: [f64; 6],
    /// The criterion that set the stable step and the material of the particle it came from.
    pub limiter: (&'static str, String),
}

/// `history.csv`: one row per step.
pub fn write_history(path: &Path, rows: &[HistoryRow]) -> io::Result<()> {
    write_atomic(path, |w| {
        writeln!(
            w,
            "t,dt,kinetic,internal,total,burnt_fraction,dt_limited_by,dt_limiting_material"
        )?;
        for r in rows {
            let v = &r.values;
            writeln!(
                w,
                "{:e},{:e},{:e},{:e},{:e},{:e},{},{}",
                v[0], v[1], v[2], v[3], v[4], v[5], r.limiter.0, r.limiter.1
            )?;
        }
        Ok(())
    })
}

/// An exact 1D profile at the snapshot's time: `x -> (rho, u, p)`.
pub type ExactProfile<'a> = &'a dyn Fn(f64) -> (f64, f64, f64);

/// 1D profile at time `t`: `t,x,rho,u,p,e,h,material` and, with an exact solution,
/// `rho_exact,u_exact,p_exact` at each particle; rows sorted by position.
pub fn write_profile<const D: usize>(
    path: &Path,
    p: &Particles<D>,
    t: f64,
    exact: Option<ExactProfile>,
) -> io::Result<()> {
    let mut order: Vec<usize> = (0..p.n_real).collect();
    order.sort_by(|&a, &b| {
        p.x[a][0]
            .partial_cmp(&p.x[b][0])
            .unwrap_or(std::cmp::Ordering::Equal)
    });
    write_atomic(path, |w| {
        write!(w, "t,x,rho,u,p,e,h,material")?;
        if exact.is_some() {
            write!(w, ",rho_exact,u_exact,p_exact")?;
        }
        writeln!(w)?;
        for i in order {
            let x = p.x[i][0];
            write!(
                w,
                "{:e},{:e},{:e},{:e},{:e},{:e},{:e},{}",
                t, x, p.rho[i], p.v[i][0], p.p[i], p.e[i], p.h[i], p.mat[i]
            )?;
            if let Some((r, u, pe)) = exact.map(|f| f(x)) {
                write!(w, ",{r:e},{u:e},{pe:e}")?;
            }
            writeln!(w)?;
        }
        Ok(())
    })
}

/// `snapshots.csv`: index and time (s) of every `particles_NNNN.csv`.
pub fn write_snapshot_index(path: &Path, s: &[(usize, f64)]) -> io::Result<()> {
    write_atomic(path, |w| {
        writeln!(w, "index,t")?;
        for (k, t) in s {
            writeln!(w, "{k},{t:e}")?;
        }
        Ok(())
    })
}

/// `equilibrium.csv`: t, mean gauge pressure, the gauges' instantaneous spread,
/// volume-averaged gas pressure, kinetic energy fraction, then each gauge's reading for the
/// settling test (Pa; `equilibrium.reads`). `samples` are `(t, p_bar, spread)`, `gas`
/// `(gas pressure, kinetic fraction)` and `readings(k)` the gauges' readings of sample `k`.
pub fn write_equilibrium<'a>(
    path: &Path,
    gauges: &[String],
    samples: &[(f64, f64, f64)],
    gas: &[(f64, f64)],
    readings: impl Fn(usize) -> &'a [f64],
) -> io::Result<()> {
    write_atomic(path, |w| {
        write!(
            w,
            "t,p_gauges,gauge_spread,p_gas_volume_average,kinetic_fraction"
        )?;
        for g in gauges {
            write!(w, ",{g}")?;
        }
        writeln!(w)?;
        for (k, (r, g)) in samples.iter().zip(gas).enumerate() {
            write!(w, "{:e},{:e},{:e},{:e},{:e}", r.0, r.1, r.2, g.0, g.1)?;
            for p in readings(k) {
                write!(w, ",{p:e}")?;
            }
            writeln!(w)?;
        }
        Ok(())
    })
}

/// `peaks.csv`: gauge, R/a, R (m), SPH peak (Pa), Cole peak (Pa), ratio; the numbers as in
/// `summary.json` (`null` where not finite).
pub fn write_peaks(path: &Path, rows: &[(&str, [f64; 5])]) -> io::Result<()> {
    let num = |x: f64| serde_json::Value::from(x).to_string();
    write_atomic(path, |w| {
        writeln!(w, "gauge,r_over_a,r,peak_sph,peak_cole,ratio")?;
        for (gauge, v) in rows {
            writeln!(
                w,
                "{gauge},{},{},{},{},{}",
                num(v[0]),
                num(v[1]),
                num(v[2]),
                num(v[3]),
                num(v[4])
            )?;
        }
        Ok(())
    })
}
