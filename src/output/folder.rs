//! A run's output folder, owned by the run through a manifest.
//!
//! A run claims its folder before the first step ([`OutputFolder::claim`]): it writes the
//! manifest `blastsph-manifest.txt`, the list of the files the run writes there, which
//! also checks that the folder can be written. Each name goes into the manifest before
//! its file is written, so that a run killed half-way leaves a manifest naming every file
//! it made. Reusing a folder is refused when it holds anything that is not in its
//! manifest (a file the program did not write, or a sub-folder), and when it holds an
//! earlier run's files, unless the caller overwrites: then exactly the files named in the
//! manifest are removed. Nothing the program did not write is deleted or overwritten.

use std::collections::BTreeSet;
use std::fs;
use std::io::{self, Write};
use std::path::{Path, PathBuf};

/// The manifest's file name.
pub const MANIFEST: &str = "blastsph-manifest.txt";

/// Why a folder cannot be claimed.
#[derive(Debug, thiserror::Error)]
pub enum FolderError {
    #[error(
        "output folder {dir} holds {what} that blastsph did not write ({first}); nothing there \
         is removed: choose another folder with --out"
    )]
    Foreign {
        dir: String,
        what: &'static str,
        first: String,
    },
    #[error(
        "output folder {dir} holds the outputs of an earlier run ({count} files{status}); \
         pass --overwrite to replace them (only the files its manifest names are removed), \
         or choose another folder with --out"
    )]
    Used {
        dir: String,
        count: usize,
        status: String,
    },
    #[error("output folder {dir}: {source}")]
    Io {
        dir: String,
        #[source]
        source: io::Error,
    },
}

/// The folder a run writes into, with the names its manifest holds.
#[derive(Debug, Clone)]
pub struct OutputFolder {
    dir: PathBuf,
    files: BTreeSet<String>,
}

impl OutputFolder {
    /// Claims `dir` for a new run (see the module doc): creates it, refuses it when it
    /// holds files that are not in its manifest, or an earlier run's files without
    /// `overwrite` (with it, removes exactly the files the manifest names), and writes
    /// the manifest with `names`, the files the run will write whatever happens.
    pub fn claim<I: IntoIterator<Item = String>>(
        dir: &Path,
        overwrite: bool,
        names: I,
    ) -> Result<Self, FolderError> {
        let io_err = |source: io::Error| FolderError::Io {
            dir: dir.display().to_string(),
            source,
        };
        fs::create_dir_all(dir).map_err(io_err)?;
        for name in Self::check(dir, overwrite)? {
            fs::remove_file(dir.join(name)).map_err(io_err)?;
        }
        let mut f = OutputFolder {
            dir: dir.to_path_buf(),
            files: BTreeSet::new(),
        };
        f.files.extend(names);
        f.write().map_err(io_err)?;
        Ok(f)
    }

    /// Whether `dir` can be claimed, without changing anything: `Ok` with the earlier
    /// run's files that a claim with `overwrite` removes (none for a missing or empty
    /// folder), else the error the claim would give.
    pub fn check(dir: &Path, overwrite: bool) -> Result<Vec<String>, FolderError> {
        let io_err = |source: io::Error| FolderError::Io {
            dir: dir.display().to_string(),
            source,
        };
        if !dir.exists() {
            return Ok(Vec::new());
        }
        let owned = read_manifest(dir).map_err(io_err)?;
        let mut present = Vec::new();
        for entry in fs::read_dir(dir).map_err(io_err)? {
            let entry = entry.map_err(io_err)?;
            let name = entry.file_name().to_string_lossy().into_owned();
            if name == MANIFEST {
                continue;
            }
            let is_dir = entry.file_type().map_err(io_err)?.is_dir();
            // a temporary file of an atomic write the run was killed in is the run's too
            let base = name.strip_suffix(".tmp").unwrap_or(&name);
            if is_dir || !owned.contains(base) {
                return Err(FolderError::Foreign {
                    dir: dir.display().to_string(),
                    what: if is_dir { "a folder" } else { "files" },
                    first: name,
                });
            }
            present.push(name);
        }
        if !present.is_empty() && !overwrite {
            let status = fs::read_to_string(dir.join("summary.json"))
                .ok()
                .and_then(|s| serde_json::from_str::<serde_json::Value>(&s).ok())
                .and_then(|v| v.get("status").and_then(|s| s.as_str()).map(String::from))
                .map(|s| format!(", status {s}"))
                .unwrap_or_default();
            return Err(FolderError::Used {
                dir: dir.display().to_string(),
                count: present.len(),
                status,
            });
        }
        Ok(present)
    }

    /// Opens the folder of a run that goes on in it (a resumed run): its manifest is
    /// kept and extended, nothing is checked or removed.
    pub fn reopen(dir: &Path) -> Result<Self, FolderError> {
        let files = read_manifest(dir).map_err(|source| FolderError::Io {
            dir: dir.display().to_string(),
            source,
        })?;
        Ok(OutputFolder {
            dir: dir.to_path_buf(),
            files,
        })
    }

    /// Adds `names` to the manifest (rewritten atomically) before their files are written.
    pub fn add<I: IntoIterator<Item = String>>(&mut self, names: I) -> io::Result<()> {
        let before = self.files.len();
        self.files.extend(names);
        if self.files.len() == before {
            return Ok(());
        }
        self.write()
    }

    /// At the end of the run, after the figures: the manifest becomes exactly the files
    /// now in the folder (it held none but the run's own when it was claimed), so that the
    /// names claimed for files the run did not write in the end are dropped.
    pub fn finish(&mut self) -> io::Result<()> {
        let mut names = BTreeSet::new();
        for entry in fs::read_dir(&self.dir)? {
            let entry = entry?;
            let name = entry.file_name().to_string_lossy().into_owned();
            if entry.file_type()?.is_file() && name != MANIFEST && !name.ends_with(".tmp") {
                names.insert(name);
            }
        }
        self.files = names;
        self.write()
    }

    fn write(&self) -> io::Result<()> {
        crate::output::files::write_atomic(&self.dir.join(MANIFEST), |w| {
            writeln!(
                w,
                "# blastsph: the files one run wrote into this folder (--overwrite removes \
                 exactly these)"
            )?;
            for n in &self.files {
                writeln!(w, "{n}")?;
            }
            Ok(())
        })
    }
}

/// The names in `dir`'s manifest (empty when there is none).
fn read_manifest(dir: &Path) -> io::Result<BTreeSet<String>> {
    match fs::read_to_string(dir.join(MANIFEST)) {
        Ok(s) => Ok(s
            .lines()
            .map(str::trim)
            .filter(|l| !l.is_empty() && !l.starts_with('#'))
            // a name is a plain file name: a manifest that names a path removes nothing
            .filter(|l| !l.contains(['/', '\\']) && *l != ".." && *l != ".")
            .map(String::from)
            .collect()),
        Err(e) if e.kind() == io::ErrorKind::NotFound => Ok(BTreeSet::new()),
        Err(e) => Err(e),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn names(v: &[&str]) -> Vec<String> {
        v.iter().map(|s| s.to_string()).collect()
    }

    /// A folder is claimed once; reused, it is refused without `overwrite`; with it, only
    /// the manifest's files go; a file the program did not write blocks the claim and
    /// survives it.
    #[test]
    fn a_folder_is_owned_by_its_manifest() {
        let tmp = tempfile::tempdir().unwrap();
        let dir = tmp.path().join("run");
        let mut f = OutputFolder::claim(&dir, false, names(&["a.csv"])).unwrap();
        fs::write(dir.join("a.csv"), "1").unwrap();
        f.add(names(&["b.csv"])).unwrap();
        fs::write(dir.join("b.csv"), "2").unwrap();
        fs::write(dir.join("c.png"), "3").unwrap();
        f.finish().unwrap();
        // reused: refused, nothing removed
        let e = OutputFolder::claim(&dir, false, names(&[])).unwrap_err();
        assert!(matches!(e, FolderError::Used { count: 3, .. }), "{e}");
        assert!(dir.join("a.csv").exists());
        // overwritten: the three files go, the manifest is new
        OutputFolder::claim(&dir, true, names(&["a.csv"])).unwrap();
        assert!(!dir.join("a.csv").exists() && !dir.join("c.png").exists());
        let m = read_manifest(&dir).unwrap();
        assert_eq!(m.into_iter().collect::<Vec<_>>(), names(&["a.csv"]));
        // a foreign file: refused even with overwrite, and kept
        fs::write(dir.join("notes.txt"), "mine").unwrap();
        let e = OutputFolder::claim(&dir, true, names(&[])).unwrap_err();
        assert!(matches!(e, FolderError::Foreign { .. }), "{e}");
        assert!(e.to_string().contains("notes.txt"), "{e}");
        assert_eq!(fs::read_to_string(dir.join("notes.txt")).unwrap(), "mine");
        // a folder without a manifest holding anything is foreign
        let other = tmp.path().join("other");
        fs::create_dir_all(other.join("sub")).unwrap();
        let e = OutputFolder::claim(&other, true, names(&[])).unwrap_err();
        assert!(
            matches!(
                e,
                FolderError::Foreign {
                    what: "a folder",
                    ..
                }
            ),
            "{e}"
        );
    }

    /// A manifest naming a path outside the folder removes nothing there.
    #[test]
    fn a_manifest_cannot_name_a_path() {
        let tmp = tempfile::tempdir().unwrap();
        let dir = tmp.path().join("run");
        fs::create_dir_all(&dir).unwrap();
        let victim = tmp.path().join("victim.txt");
        fs::write(&victim, "keep").unwrap();
        fs::write(dir.join(MANIFEST), "../victim.txt\n").unwrap();
        OutputFolder::claim(&dir, true, names(&[])).unwrap();
        assert!(victim.exists());
    }
}
