//! Ideal (gamma-law) gas, eq. (3): air.

use crate::physics::eos::{positive_above, EquationOfState};

/// Ideal gas, eq. (3): p = (gamma - 1) rho e.
///
/// Default: air with gamma = 1.4 (paper, section 3; rho 1 kg/m^3 and
/// e = 2.5e5 J/kg give p = 1 bar).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct IdealGas {
    /// Ratio of specific heats gamma (dimensionless).
    pub gamma: f64,
}

impl Default for IdealGas {
    fn default() -> Self {
        Self { gamma: 1.4 }
    }
}

impl EquationOfState for IdealGas {
    fn check(&self) -> Result<(), (&'static str, String)> {
        positive_above("gamma", self.gamma, 1.0)
    }

    /// A gas: an ideal gas (air).
    #[inline]
    fn is_gas(&self) -> bool {
        true
    }

    /// Eq. (3): p = (gamma - 1) rho e.
    #[inline]
    fn pressure(&self, rho: f64, e: f64) -> f64 {
        (self.gamma - 1.0) * rho * e
    }

    /// c^2 = gamma p / rho = gamma (gamma - 1) e (docs/eos.md, from eq. (3)).
    #[inline]
    fn sound_speed_sq(&self, _rho: f64, e: f64) -> f64 {
        self.gamma * (self.gamma - 1.0) * e
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::eos::test_util::{fd_sound_speed_sq, rel};

    #[test]
    fn one_bar_air() {
        let air = IdealGas::default();
        let p = air.pressure(1.0, 2.5e5);
        assert!(rel(p, 1e5) < 1e-12, "p = {p}");
        // c = sqrt(1.4 * 1e5 / 1) = 374.17 m/s
        let c = air.sound_speed_sq(1.0, 2.5e5).sqrt();
        assert!(rel(c, 374.165_738_677_394_1) < 1e-9, "c = {c}");
    }

    #[test]
    fn sound_speed_vs_finite_difference() {
        for gamma in [1.4, 1.67, 3.0] {
            let g = IdealGas { gamma };
            for (rho, e) in [(1.0, 2.5e5), (0.01, 1e4), (5.0, 3e6), (1.225, 2.0e5)] {
                let a = g.sound_speed_sq(rho, e);
                let f = fd_sound_speed_sq(&g, rho, e);
                assert!(
                    rel(a, f) < 1e-5,
                    "gamma {gamma} rho {rho} e {e}: {a} vs {f}"
                );
                // and c^2 = gamma p / rho
                assert!(rel(a, gamma * g.pressure(rho, e) / rho) < 1e-12);
            }
        }
    }
}
