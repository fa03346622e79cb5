//! The initial thermodynamic state of the particles: a region's specific internal energy
//! (given, found from a pressure through the EOS, or the material's own) and the point
//! energy deposit of a `[blast]`.
//!
//! [`energy_for_pressure`] is a generic root find over
//! [`crate::physics::eos::EquationOfState`]: it could become a method of that trait.

use crate::engine::particles::Seed;
use crate::physics::kernel;
use crate::physics::material::Material;
use crate::setup::case::CaseSource;
use crate::setup::error::CaseError;
use crate::setup::schema::Region;
use crate::vector::Vector;

impl CaseSource {
    /// Specific internal energy of region `k` (of material `mat`, at density `rho`), J/kg:
    /// its `e`, else the energy that gives its `p`, else the material's `e0` (or 0).
    pub(super) fn region_energy(
        &self,
        k: usize,
        r: &Region,
        mat: &Material,
        rho: f64,
    ) -> Result<f64, CaseError> {
        Ok(match (r.e, r.p) {
            (Some(e), _) => e,
            (None, Some(p)) => energy_for_pressure(mat, rho, p).ok_or_else(|| {
                self.err(
                    &format!("regions[{k}].p"),
                    format!(
                        "no e >= 0 gives p = {p} Pa at rho = {rho} for `{}`",
                        mat.name
                    ),
                )
            })?,
            (None, None) => mat.e0.unwrap_or(0.0),
        })
    }
}

/// Specific energy that gives pressure `p` at density `rho` (bisection on the EOS, which
/// is monotone in `e` for every EOS of the library).
pub fn energy_for_pressure(mat: &Material, rho: f64, p: f64) -> Option<f64> {
    use crate::physics::eos::EquationOfState;
    let f = |e: f64| mat.eos.pressure(rho, e) - p;
    if f(0.0) >= 0.0 {
        return if f(0.0).abs() <= 1e-12 * p.abs().max(1.0) {
            Some(0.0)
        } else {
            None
        };
    }
    let mut hi = 1.0;
    while f(hi) < 0.0 {
        hi *= 2.0;
        if hi > 1e30 {
            return None;
        }
    }
    let mut lo = 0.0;
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if f(mid) < 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Some(0.5 * (lo + hi))
}

/// Adds `energy` to the seeds within `radius` of `center`, kernel weighted.
pub(super) fn deposit<const D: usize>(
    seeds: &mut [Seed<D>],
    center: &Vector<D>,
    energy: f64,
    radius: f64,
) -> Result<(), String> {
    let h = 0.5 * radius;
    let w: Vec<f64> = seeds
        .iter()
        .map(|s| {
            kernel::w::<D>(
                crate::vector::norm2(&crate::vector::sub(&s.x, center)).sqrt(),
                h,
            )
        })
        .collect();
    let tot: f64 = w.iter().sum();
    if tot <= 0.0 {
        return Err(
            "no particle lies within the blast radius; expected a radius of a few spacings".into(),
        );
    }
    for (s, wi) in seeds.iter_mut().zip(&w) {
        s.e += energy * wi / tot / s.m;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::material;

    #[test]
    fn pressure_is_converted_through_the_eos() {
        let m = material::builtin("air").unwrap();
        let e = energy_for_pressure(&m, 1.0, 1e5).unwrap();
        assert!((e - 2.5e5).abs() < 1e-6 * 2.5e5);
    }

    /// The bisection also inverts the stiffened gas (Saurel & Abgrall 1999), whose
    /// pressure at e = 0 is -gamma p_inf: p = 1e9 Pa at rho 1000 kg/m^3 needs
    /// e = (p + gamma p_inf) / ((gamma - 1) rho), and a pressure in tension above
    /// -gamma p_inf is reached too.
    #[test]
    fn pressure_is_converted_through_the_stiffened_gas() {
        use crate::physics::eos::{EquationOfState, StiffenedGas};
        let m = material::builtin("water_sg").unwrap();
        let sg = StiffenedGas::default();
        let rho = 1000.0;
        for p in [1e9, 1e5, 0.0, -1e8] {
            let e = energy_for_pressure(&m, rho, p).unwrap();
            let exact = (p + sg.gamma * sg.p_inf) / ((sg.gamma - 1.0) * rho);
            assert!((e - exact).abs() < 1e-12 * exact, "p {p}: e {e} vs {exact}");
            assert!((m.eos.pressure(rho, e) - p).abs() < 1e-6 * 6e8);
        }
        // Below -gamma p_inf no e >= 0 gives p.
        assert!(energy_for_pressure(&m, rho, -3e9).is_none());
    }
}
