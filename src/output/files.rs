//! Outputs, each written atomically (to a temporary name in the same folder, then renamed):
//! `final.csv` (and the particle snapshots `particles_NNNN.csv`), `gauges.csv`,
//! `summary.json`, ParaView `.vtu` snapshots and a `.pvd` series. The run's other tables
//! are in [`crate::output::csv`].

use crate::engine::particles::Particles;
use crate::vector::to3;
use std::fs::{self, File};
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};

/// Writes a file atomically: the closure writes to `NAME.tmp`, which is renamed to `NAME`
/// only when everything succeeded; on error the temporary file is removed and the error
/// names the file (`cannot write PATH: ...`).
pub fn write_atomic<F>(path: &Path, f: F) -> io::Result<()>
where
    F: FnOnce(&mut BufWriter<File>) -> io::Result<()>,
{
    let tmp: PathBuf = {
        let mut s = path.as_os_str().to_owned();
        s.push(".tmp");
        s.into()
    };
    let res = (|| {
        let mut w = BufWriter::new(File::create(&tmp)?);
        f(&mut w)?;
        w.flush()?;
        w.into_inner().map_err(|e| e.into_error())?.sync_all()?;
        fs::rename(&tmp, path)
    })();
    res.map_err(|e| {
        let _ = fs::remove_file(&tmp);
        io::Error::new(e.kind(), format!("cannot write {}: {e}", path.display()))
    })
}

const AXES: [&str; 3] = ["x", "y", "z"];

/// `final.csv`: every real particle, columns `x (y z) vx (vy vz) m rho p e h material`.
pub fn write_particles_csv<const D: usize>(
    path: &Path,
    p: &Particles<D>,
    names: &[String],
) -> io::Result<()> {
    write_atomic(path, |w| {
        let mut hdr: Vec<String> = AXES[..D].iter().map(|a| a.to_string()).collect();
        hdr.extend(AXES[..D].iter().map(|a| format!("v{a}")));
        hdr.extend(
            ["m", "rho", "p", "e", "h", "material"]
                .iter()
                .map(|s| s.to_string()),
        );
        writeln!(w, "{}", hdr.join(","))?;
        let mut order: Vec<usize> = (0..p.n_real).collect();
        order.sort_by_key(|&i| p.id[i]);
        for i in order {
            for k in 0..D {
                write!(w, "{:e},", p.x[i][k])?;
            }
            for k in 0..D {
                write!(w, "{:e},", p.v[i][k])?;
            }
            writeln!(
                w,
                "{:e},{:e},{:e},{:e},{:e},{}",
                p.m[i], p.rho[i], p.p[i], p.e[i], p.h[i], names[p.mat[i] as usize]
            )?;
        }
        Ok(())
    })
}

/// `gauges.csv`: column `t` (s) then one pressure column (Pa) per gauge.
pub fn write_gauges_csv(
    path: &Path,
    names: &[String],
    t: &[f64],
    p: &[Vec<f64>],
) -> io::Result<()> {
    write_atomic(path, |w| {
        write!(w, "t")?;
        for n in names {
            write!(w, ",{n}")?;
        }
        writeln!(w)?;
        for (k, tk) in t.iter().enumerate() {
            write!(w, "{tk:e}")?;
            for g in p {
                write!(w, ",{:e}", g[k])?;
            }
            writeln!(w)?;
        }
        Ok(())
    })
}

/// A ParaView unstructured-grid snapshot (`.vtu`, ASCII, one vertex cell per particle) of
/// the real particles with velocity, density, pressure, energy, h, mass and material.
pub fn write_vtu<const D: usize>(path: &Path, p: &Particles<D>, time: f64) -> io::Result<()> {
    let n = p.n_real;
    write_atomic(path, |w| {
        writeln!(w, "<?xml version=\"1.0\"?>")?;
        writeln!(
            w,
            "<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\">"
        )?;
        writeln!(w, "<UnstructuredGrid>")?;
        writeln!(w, "<FieldData><DataArray type=\"Float64\" Name=\"TIME\" NumberOfTuples=\"1\" format=\"ascii\">{time:e}</DataArray></FieldData>")?;
        writeln!(w, "<Piece NumberOfPoints=\"{n}\" NumberOfCells=\"{n}\">")?;
        writeln!(
            w,
            "<Points><DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">"
        )?;
        for i in 0..n {
            let x = to3(&p.x[i]);
            writeln!(w, "{:e} {:e} {:e}", x[0], x[1], x[2])?;
        }
        writeln!(w, "</DataArray></Points>")?;
        writeln!(
            w,
            "<Cells><DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">"
        )?;
        for i in 0..n {
            write!(w, "{i} ")?;
        }
        writeln!(
            w,
            "\n</DataArray><DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">"
        )?;
        for i in 0..n {
            write!(w, "{} ", i + 1)?;
        }
        writeln!(
            w,
            "\n</DataArray><DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">"
        )?;
        for _ in 0..n {
            write!(w, "1 ")?;
        }
        writeln!(w, "\n</DataArray></Cells>")?;
        writeln!(w, "<PointData Scalars=\"pressure\" Vectors=\"velocity\">")?;
        writeln!(w, "<DataArray type=\"Float64\" Name=\"velocity\" NumberOfComponents=\"3\" format=\"ascii\">")?;
        for i in 0..n {
            let v = to3(&p.v[i]);
            writeln!(w, "{:e} {:e} {:e}", v[0], v[1], v[2])?;
        }
        writeln!(w, "</DataArray>")?;
        let scalars: [(&str, &[f64]); 5] = [
            ("density", &p.rho),
            ("pressure", &p.p),
            ("energy", &p.e),
            ("h", &p.h),
            ("mass", &p.m),
        ];
        for (name, data) in scalars {
            writeln!(
                w,
                "<DataArray type=\"Float64\" Name=\"{name}\" format=\"ascii\">"
            )?;
            for v in &data[..n] {
                write!(w, "{v:e} ")?;
            }
            writeln!(w, "\n</DataArray>")?;
        }
        writeln!(
            w,
            "<DataArray type=\"Int32\" Name=\"material\" format=\"ascii\">"
        )?;
        for m in &p.mat[..n] {
            write!(w, "{m} ")?;
        }
        writeln!(w, "\n</DataArray>")?;
        writeln!(w, "</PointData>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>")?;
        Ok(())
    })
}

/// A ParaView `.pvd` collection listing `(time, file name)` snapshots.
pub fn write_pvd(path: &Path, entries: &[(f64, String)]) -> io::Result<()> {
    write_atomic(path, |w| {
        writeln!(w, "<?xml version=\"1.0\"?>")?;
        writeln!(
            w,
            "<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>"
        )?;
        for (t, f) in entries {
            writeln!(w, "<DataSet timestep=\"{t:e}\" part=\"0\" file=\"{f}\"/>")?;
        }
        writeln!(w, "</Collection>\n</VTKFile>")
    })
}

/// Writes a value as JSON atomically, pretty-printed. It goes through a
/// [`serde_json::Value`], so that object keys come out sorted whatever the field order of
/// the struct (the layout `summary.json` always had); non-finite numbers become `null`.
pub fn write_json<T: serde::Serialize>(path: &Path, v: &T) -> io::Result<()> {
    let v = serde_json::to_value(v).map_err(io::Error::other)?;
    write_atomic(path, |w| {
        serde_json::to_writer_pretty(&mut *w, &v).map_err(io::Error::other)?;
        writeln!(w)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn atomic_write_leaves_nothing_on_error() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("a.txt");
        let r = write_atomic(&path, |w| {
            writeln!(w, "half")?;
            Err(io::Error::other("boom"))
        });
        assert!(r.is_err());
        assert!(!path.exists());
        assert_eq!(fs::read_dir(dir.path()).unwrap().count(), 0);
        write_atomic(&path, |w| writeln!(w, "ok")).unwrap();
        assert_eq!(fs::read_to_string(&path).unwrap(), "ok\n");
    }
}
