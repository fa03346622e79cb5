//! Stiffened gas (Saurel & Abgrall 1999): a liquid model, water by default.

use crate::physics::eos::{non_negative, positive_above, EquationOfState};

/// Stiffened gas: p = (gamma - 1) rho e - gamma p_inf, c^2 = gamma (p + p_inf) / rho.
///
/// Saurel & Abgrall (1999), "A multiphase Godunov method for compressible multifluid and
/// multiphase flows", J. Comput. Phys. 150, 425-467: an ideal gas in the shifted pressure
/// p + p_inf, which stiffens the liquid through the large constant `p_inf` (docs/eos.md).
/// Default: water with gamma = 4.4 and p_inf = 6e8 Pa (same paper); another common water
/// fit is gamma = 7.15, p_inf = 3e8 Pa. At rho 1000 kg/m^3 the pressure is zero for
/// e = gamma p_inf / ((gamma - 1) rho) = 7.765e5 J/kg, not for e = 0 (e = 0 gives
/// p = -gamma p_inf).
///
/// In this code it is a liquid, never a gas ([`EquationOfState::is_gas`] is `false`): it
/// takes no part in a chamber's gas pressure, the gas number density, the volume floor on
/// `h` or splitting, even though its form is that of a shifted ideal gas.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct StiffenedGas {
    /// Ratio of specific heats gamma (dimensionless, > 1).
    pub gamma: f64,
    /// Stiffening pressure p_inf, Pa.
    pub p_inf: f64,
}

impl Default for StiffenedGas {
    /// Water after Saurel & Abgrall (1999): gamma 4.4, p_inf 6e8 Pa.
    fn default() -> Self {
        Self {
            gamma: 4.4,
            p_inf: 6e8,
        }
    }
}

impl EquationOfState for StiffenedGas {
    fn check(&self) -> Result<(), (&'static str, String)> {
        positive_above("gamma", self.gamma, 1.0)?;
        non_negative("p_inf", self.p_inf)
    }

    /// Not a gas: a liquid model (water), see the struct documentation.
    #[inline]
    fn is_gas(&self) -> bool {
        false
    }

    /// p = (gamma - 1) rho e - gamma p_inf (Saurel & Abgrall 1999).
    #[inline]
    fn pressure(&self, rho: f64, e: f64) -> f64 {
        (self.gamma - 1.0) * rho * e - self.gamma * self.p_inf
    }

    /// c^2 = gamma (p + p_inf) / rho = gamma (gamma - 1) (e - p_inf / rho)
    /// (docs/eos.md, from c^2 = (dp/drho)_e + p/rho^2 (dp/de)_rho).
    #[inline]
    fn sound_speed_sq(&self, rho: f64, e: f64) -> f64 {
        self.gamma * (self.pressure(rho, e) + self.p_inf) / rho
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::eos::test_util::{fd_sound_speed_sq, rel};

    /// Water at rest: p = 0 at e = gamma p_inf / ((gamma - 1) rho), and there
    /// c = sqrt(gamma p_inf / rho) = sqrt(4.4 * 6e8 / 1000) = 1624.8 m/s.
    #[test]
    fn water_at_zero_pressure() {
        let w = StiffenedGas::default();
        let rho = 1000.0;
        let e0 = w.gamma * w.p_inf / ((w.gamma - 1.0) * rho);
        assert!(w.pressure(rho, e0).abs() < 1e-6, "p = {}", w.pressure(rho, e0));
        let c = w.sound_speed_sq(rho, e0).sqrt();
        assert!(rel(c, (2.64e6f64).sqrt()) < 1e-12, "c = {c}");
        // e = 0 is deep tension: p = -gamma p_inf.
        assert!(rel(w.pressure(rho, 0.0), -2.64e9) < 1e-12);
        assert!(!w.is_gas() && !w.is_inert());
    }

    /// p_inf = 0 is the ideal gas of eq. (3).
    #[test]
    fn zero_p_inf_is_the_ideal_gas() {
        use crate::physics::eos::IdealGas;
        let sg = StiffenedGas {
            gamma: 1.4,
            p_inf: 0.0,
        };
        let ig = IdealGas { gamma: 1.4 };
        for (rho, e) in [(1.0, 2.5e5), (5.0, 3e6)] {
            assert!(rel(sg.pressure(rho, e), ig.pressure(rho, e)) < 1e-14);
            assert!(rel(sg.sound_speed_sq(rho, e), ig.sound_speed_sq(rho, e)) < 1e-14);
        }
    }

    #[test]
    fn sound_speed_vs_finite_difference() {
        for (gamma, p_inf) in [(4.4, 6e8), (7.15, 3e8), (1.4, 0.0), (2.0, 1e5)] {
            let g = StiffenedGas { gamma, p_inf };
            for rho in [900.0, 1000.0, 1100.0, 1.0] {
                // Energies that give p from -0.5 p_inf (tension) to 1e9 Pa.
                for p in [-0.5 * p_inf, 0.0, 1e5, 1e9] {
                    if p + p_inf <= 0.0 {
                        continue; // c = 0 (p_inf = 0, p = 0): no relative check
                    }
                    let e = (p + gamma * p_inf) / ((gamma - 1.0) * rho);
                    let a = g.sound_speed_sq(rho, e);
                    let f = fd_sound_speed_sq(&g, rho, e);
                    assert!(
                        rel(a, f) < 1e-5,
                        "gamma {gamma} p_inf {p_inf} rho {rho} e {e}: {a} vs {f}"
                    );
                    // and c^2 = gamma (p + p_inf) / rho
                    let pp = g.pressure(rho, e);
                    assert!(rel(a, gamma * (pp + p_inf) / rho) < 1e-12);
                }
            }
        }
    }
}
