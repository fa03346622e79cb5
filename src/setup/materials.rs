//! The material table of a case: the built-in materials, overridden or extended by the
//! case's `[materials]` tables.

use crate::physics::material::{self, Material};
use crate::setup::case::CaseSource;
use crate::setup::error::CaseError;
use crate::setup::schema::Case;
use serde::Deserialize;

impl CaseSource {
    /// The material table: built-ins overridden or extended by the case.
    pub fn materials(&self, c: &Case) -> Result<Vec<Material>, CaseError> {
        let mut out: Vec<Material> = material::BUILTIN
            .iter()
            .map(|n| material::builtin(n).unwrap())
            .collect();
        for (name, v) in &c.materials {
            let key = format!("materials.{name}");
            let merged = match material::builtin(name) {
                Some(b) => {
                    let mut base =
                        toml::Value::try_from(&b).map_err(|e| self.err(&key, e.to_string()))?;
                    merge(&mut base, v);
                    base
                }
                None => v.clone(),
            };
            let mut m = Material::deserialize(merged).map_err(|e| self.err(&key, e.to_string()))?;
            m.name = name.clone();
            use crate::physics::eos::EquationOfState;
            m.eos
                .check()
                .map_err(|(k, msg)| self.err(&format!("{key}.eos.{k}"), msg))?;
            if let Some(v) = m.rho0 {
                if !(v > 0.0 && v.is_finite()) {
                    return Err(self.err(
                        &format!("{key}.rho0"),
                        format!("expected a positive reference density in kg/m^3, got {v}"),
                    ));
                }
            }
            if let Some(e0) = m.e0 {
                if !(e0 >= 0.0 && e0.is_finite()) {
                    return Err(self.err(
                        &format!("{key}.e0"),
                        format!("expected a non-negative energy in J/kg, got {e0}"),
                    ));
                }
            }
            if let Some(x) = &m.explosive {
                for (k, v) in [("velocity", x.velocity), ("e0", x.e0), ("p_cj", x.p_cj)] {
                    if !(v > 0.0 && v.is_finite()) {
                        return Err(self.err(
                            &format!("{key}.explosive.{k}"),
                            format!("expected a positive finite value, got {v}"),
                        ));
                    }
                }
            }
            match out.iter_mut().find(|x| x.name == *name) {
                Some(slot) => *slot = m,
                None => out.push(m),
            }
        }
        Ok(out)
    }
}

/// Deep merge of TOML tables: keys of `over` replace those of `base`. Changing the EOS
/// `type` drops the old EOS keys.
fn merge(base: &mut toml::Value, over: &toml::Value) {
    match (base, over) {
        (toml::Value::Table(b), toml::Value::Table(o)) => {
            if o.contains_key("type") && b.get("type") != o.get("type") {
                b.clear();
            }
            for (k, v) in o {
                match b.get_mut(k) {
                    Some(slot) if slot.is_table() && v.is_table() => merge(slot, v),
                    _ => {
                        b.insert(k.clone(), v.clone());
                    }
                }
            }
        }
        (b, o) => *b = o.clone(),
    }
}
