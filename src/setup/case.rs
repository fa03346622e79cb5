//! [`CaseSource`]: a case's text and where it came from, and the pipeline that turns it
//! into a validated [`Case`]: read ([`CaseSource::resolve`]), check the text, apply the
//! `--set` overrides ([`crate::setup::overrides`]), generate a `[chamber]`'s domain and
//! regions, validate ([`crate::setup::validate`]); [`CaseSource::build`]
//! ([`crate::setup::build`]) then makes the simulation.
//!
//! Every error names the file, the key and (where it can be found) the line, and says what
//! was expected. See the README for the format; the built-in cases in `cases/` are examples.

use crate::setup::builtin::BUILTIN;
use crate::setup::error::{locate, CaseError};
use crate::setup::schema::Case;
use std::path::Path;

/// Source text of a case with where it came from.
#[derive(Debug, Clone)]
pub struct CaseSource {
    /// File name (or `builtin:NAME`).
    pub file: String,
    pub text: String,
}

impl CaseSource {
    /// A built-in case by name, or a file path.
    pub fn resolve(name_or_path: &str) -> Result<Self, CaseError> {
        if let Some((n, t)) = BUILTIN.iter().find(|(n, _)| *n == name_or_path) {
            return Ok(CaseSource {
                file: format!("builtin:{n}"),
                text: t.to_string(),
            });
        }
        let path = Path::new(name_or_path);
        let text = std::fs::read_to_string(path).map_err(|e| CaseError {
            file: name_or_path.to_string(),
            key: "-".into(),
            line: None,
            message: format!(
                "cannot read the case file ({e}); built-in cases are: {}",
                BUILTIN
                    .iter()
                    .map(|(n, _)| *n)
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        })?;
        Ok(CaseSource {
            file: name_or_path.to_string(),
            text,
        })
    }

    /// An error at `key` of this case, with the key's line in the text where it is found.
    pub(super) fn err(&self, key: &str, message: impl Into<String>) -> CaseError {
        CaseError {
            file: self.file.clone(),
            key: key.to_string(),
            line: locate(&self.text, key),
            message: message.into(),
        }
    }

    /// Parses and validates, applying `--set key=value` overrides.
    pub fn parse(&self, overrides: &[String]) -> Result<Case, CaseError> {
        // First pass on the text itself: syntax, unknown keys and types with line numbers.
        let direct: Result<Case, toml::de::Error> = toml::from_str(&self.text);
        if let Err(e) = &direct {
            let line = e
                .span()
                .map(|s| self.text[..s.start].lines().count().max(1));
            return Err(CaseError {
                file: self.file.clone(),
                key: "-".into(),
                line,
                message: e.message().to_string(),
            });
        }
        let case = if overrides.is_empty() {
            let tree: toml::Value =
                toml::from_str(&self.text).map_err(|e| self.err("-", e.to_string()))?;
            self.check_finite(&tree, &self.file)?;
            direct.unwrap()
        } else {
            self.with_overrides(overrides)?
        };
        let mut case = case;
        self.expand_chamber(&mut case)?;
        self.validate(&case)?;
        Ok(case)
    }
}

impl CaseSource {
    /// Every number of the case's tree `v` is finite: TOML reads `nan` and `inf`, and no
    /// key of a case takes them (a NaN pressure ran to the end and reported success). The
    /// error names the first such key, as the validation does (`regions[0].p`); `file` is
    /// the file name, or the file "after --set".
    pub(super) fn check_finite(&self, v: &toml::Value, file: &str) -> Result<(), CaseError> {
        match first_non_finite(v, String::new()) {
            None => Ok(()),
            Some((key, x)) => {
                let mut e = self.err(&key, format!("expected a finite number, got {x}"));
                e.file = file.to_string();
                Err(e)
            }
        }
    }
}

/// The key (in the validation's notation, `a.b[2].c`) and value of the first non-finite
/// float in `v`, depth first in the tree's order.
fn first_non_finite(v: &toml::Value, path: String) -> Option<(String, f64)> {
    match v {
        toml::Value::Float(x) if !x.is_finite() => Some((path, *x)),
        toml::Value::Table(t) => t.iter().find_map(|(k, x)| {
            let p = if path.is_empty() {
                k.clone()
            } else {
                format!("{path}.{k}")
            };
            first_non_finite(x, p)
        }),
        toml::Value::Array(a) => a.iter().enumerate().find_map(|(i, x)| {
            // an array of tables is indexed as `regions[0]`, a plain array as its key
            let p = if x.is_table() {
                format!("{path}[{i}]")
            } else {
                path.clone()
            };
            first_non_finite(x, p)
        }),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::setup::tests::src;

    #[test]
    fn errors_name_key_and_line() {
        let base = CaseSource::resolve("sod").unwrap().text;
        let bad = base.replacen("rho = 1.0", "rho = -1.0", 1);
        let e = src(&bad).parse(&[]).unwrap_err();
        assert_eq!(e.key, "regions[0].rho");
        let line = bad.lines().position(|l| l.contains("rho = -1.0")).unwrap() + 1;
        assert_eq!(e.line, Some(line), "{e}");
        let bad = base.replacen("[time]", "[time]\nbogus = 3", 1);
        let e = src(&bad).parse(&[]).unwrap_err();
        assert!(e.message.contains("bogus"), "{e}");
        assert!(e.line.is_some());
        let bad = base.replacen("end = 0.2", "end = \"soon\"", 1);
        assert!(src(&bad).parse(&[]).is_err());
    }
}
