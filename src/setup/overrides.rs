//! `--set KEY=VALUE` overrides: applied to the case's TOML tree before it is deserialised,
//! at a dotted path whose numbers index arrays (`regions.0.rho=2`).

use crate::setup::case::CaseSource;
use crate::setup::error::{key_in_message, CaseError};
use crate::setup::schema::Case;
use serde::Deserialize;

impl CaseSource {
    /// The case with the `--set key=value` overrides applied (the text itself has already
    /// been checked, so errors here name `--set` or the file "after --set").
    pub(super) fn with_overrides(&self, overrides: &[String]) -> Result<Case, CaseError> {
        let mut v: toml::Value =
            toml::from_str(&self.text).map_err(|e| self.err("-", e.to_string()))?;
        for o in overrides {
            let (k, val) = o.split_once('=').ok_or_else(|| CaseError {
                file: "--set".into(),
                key: o.clone(),
                line: None,
                message: "expected KEY=VALUE, e.g. particles.n=1600".into(),
            })?;
            set_path(&mut v, k.trim(), parse_value(val.trim())).map_err(|m| CaseError {
                file: "--set".into(),
                key: k.trim().into(),
                line: None,
                message: m,
            })?;
        }
        self.check_finite(&v, &format!("{} (after --set)", self.file))?;
        Case::deserialize(v).map_err(|e| {
            let message = e.to_string();
            CaseError {
                file: format!("{} (after --set)", self.file),
                key: key_in_message(&message).unwrap_or("-").to_string(),
                line: None,
                message,
            }
        })
    }
}

/// A TOML value written on the command line; anything that is not one is a string.
fn parse_value(s: &str) -> toml::Value {
    let doc = format!("v = {s}");
    match toml::from_str::<toml::Table>(&doc) {
        Ok(mut t) => t.remove("v").unwrap(),
        Err(_) => toml::Value::String(s.to_string()),
    }
}

/// Sets `value` at a dotted path (`a.b.2.c`: numbers index arrays).
fn set_path(root: &mut toml::Value, path: &str, value: toml::Value) -> Result<(), String> {
    let parts: Vec<&str> = path.split('.').collect();
    let mut cur = root;
    for (k, part) in parts.iter().enumerate() {
        let last = k + 1 == parts.len();
        if let Ok(idx) = part.parse::<usize>() {
            let arr = cur
                .as_array_mut()
                .ok_or_else(|| format!("`{part}` indexes something that is not an array"))?;
            let len = arr.len();
            let slot = arr
                .get_mut(idx)
                .ok_or_else(|| format!("index {idx} out of range (array has {len} entries)"))?;
            if last {
                *slot = value;
                return Ok(());
            }
            cur = slot;
        } else {
            let tab = cur
                .as_table_mut()
                .ok_or_else(|| format!("`{part}` is inside something that is not a table"))?;
            if last {
                tab.insert(part.to_string(), value);
                return Ok(());
            }
            cur = tab
                .entry(part.to_string())
                .or_insert_with(|| toml::Value::Table(Default::default()));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use crate::setup::case::CaseSource;

    #[test]
    fn overrides_apply_and_bad_overrides_fail() {
        let s = CaseSource::resolve("sod").unwrap();
        let c = s.parse(&["particles.n=1600".into()]).unwrap();
        assert_eq!(c.particles.n, Some(1600));
        let b = s.build::<1>(&c).unwrap();
        assert!((b.sim.particles.n_real as f64 - 1600.0).abs() < 5.0);
        assert!(s.parse(&["particles.n=-3".into()]).is_err());
        assert!(s.parse(&["regions.7.rho=1".into()]).is_err());
        assert!(s.parse(&["nonsense".into()]).is_err());
    }
}
