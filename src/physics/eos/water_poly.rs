//! Water, polynomial EOS of Chisum & Shin (1997), eqs. (7)/(8): the default water model.

use crate::physics::eos::{positive_above, EquationOfState};

/// Polynomial water EOS, eqs. (7)/(8) (Chisum & Shin 1997, fit to Steinberg's
/// Hugoniot), with mu = rho/rho0 - 1 and e per unit mass:
///
/// - compression, mu > 0, eq. (7): p = a1 mu + a2 mu^2 + a3 mu^3 + (b0 + b1 mu + b2 mu^2) rho0 e
/// - expansion, mu <= 0, eq. (8):  p = a1 mu + (b0 + b1 mu) rho0 e
///
/// The paper prints the mu^2 energy coefficient of (7) as b1; it is kept as its own
/// coefficient `b2`, defaulting to b1 = 1.3937 (docs/eos.md). Valid for mu < 0.8.
/// Both p and c^2 are continuous at mu = 0. The expansion branch goes negative in
/// tension (no cavitation cut-off here; that belongs to the material model).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct WaterPoly {
    /// Reference density rho0, kg/m^3.
    pub rho0: f64,
    /// Linear coefficient a1, Pa.
    pub a1: f64,
    /// Quadratic coefficient a2 (compression only), Pa.
    pub a2: f64,
    /// Cubic coefficient a3 (compression only), Pa.
    pub a3: f64,
    /// Energy coefficient b0 (dimensionless).
    pub b0: f64,
    /// Energy coefficient b1 of mu (dimensionless).
    pub b1: f64,
    /// Energy coefficient b2 of mu^2 (compression only, dimensionless); printed as b1.
    pub b2: f64,
}

impl Default for WaterPoly {
    /// Paper, after eq. (8): rho0 1000, a1 2.19 GPa, a2 9.224 GPa, a3 8.767 GPa,
    /// b0 0.4934, b1 = b2 = 1.3937.
    fn default() -> Self {
        Self {
            rho0: 1000.0,
            a1: 2.19e9,
            a2: 9.224e9,
            a3: 8.767e9,
            b0: 0.4934,
            b1: 1.3937,
            b2: 1.3937,
        }
    }
}

impl WaterPoly {
    /// Eq. (7), compression branch, as a function of mu.
    #[inline]
    fn p_compression(&self, mu: f64, e: f64) -> f64 {
        mu * (self.a1 + mu * (self.a2 + mu * self.a3))
            + (self.b0 + mu * (self.b1 + mu * self.b2)) * self.rho0 * e
    }

    /// Eq. (8), expansion branch, as a function of mu.
    #[inline]
    fn p_expansion(&self, mu: f64, e: f64) -> f64 {
        self.a1 * mu + (self.b0 + self.b1 * mu) * self.rho0 * e
    }
}

impl EquationOfState for WaterPoly {
    fn check(&self) -> Result<(), (&'static str, String)> {
        positive_above("rho0", self.rho0, 0.0)?;
        positive_above("a1", self.a1, 0.0)
    }

    /// Not a gas: a liquid.
    #[inline]
    fn is_gas(&self) -> bool {
        false
    }

    /// Eq. (7) for mu > 0, eq. (8) for mu <= 0.
    #[inline]
    fn pressure(&self, rho: f64, e: f64) -> f64 {
        let mu = rho / self.rho0 - 1.0;
        if mu > 0.0 {
            self.p_compression(mu, e)
        } else {
            self.p_expansion(mu, e)
        }
    }

    /// Derivative of eqs. (7)/(8): c^2 = (dp/dmu)_e / rho0 + p/rho^2 (dp/de)_rho with
    /// (dp/de) = (b0 + b1 mu [+ b2 mu^2]) rho0.
    #[inline]
    fn sound_speed_sq(&self, rho: f64, e: f64) -> f64 {
        let mu = rho / self.rho0 - 1.0;
        let re = self.rho0 * e;
        let (dp_dmu, g) = if mu > 0.0 {
            (
                self.a1
                    + mu * (2.0 * self.a2 + 3.0 * mu * self.a3)
                    + (self.b1 + 2.0 * self.b2 * mu) * re,
                self.b0 + mu * (self.b1 + mu * self.b2),
            )
        } else {
            (self.a1 + self.b1 * re, self.b0 + self.b1 * mu)
        };
        let p = self.pressure(rho, e);
        dp_dmu / self.rho0 + p / (rho * rho) * g * self.rho0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::eos::test_util::{fd_sound_speed_sq, rel};

    #[test]
    fn reference_sound_speed() {
        let w = WaterPoly::default();
        let c = w.sound_speed_sq(1000.0, 0.0).sqrt();
        eprintln!("water poly c(mu=0, e=0) = {c:.3} m/s");
        assert!(rel(c, 1480.0) < 1e-2, "c = {c}");
        assert_eq!(w.pressure(1000.0, 0.0), 0.0);
    }

    #[test]
    fn continuity_at_mu_zero() {
        let w = WaterPoly::default();
        for e in [0.0, 1e4, 3e5, -1e4] {
            // Both branch formulas at mu = 0 give b0 rho0 e.
            let pc0 = w.p_compression(0.0, e);
            let pe0 = w.p_expansion(0.0, e);
            assert_eq!(pc0, pe0, "e {e}");
            assert_eq!(w.pressure(1000.0, e), pe0);
            // Limits from either side of mu = 0 through `pressure`: no jump beyond the
            // linear change a1 dmu + b1 rho0 e dmu over dmu = 2 eps.
            let eps = 1e-9;
            let pc = w.pressure(1000.0 * (1.0 + eps), e);
            let pe = w.pressure(1000.0 * (1.0 - eps), e);
            let linear = 2.0 * eps * (w.a1 + w.b1 * w.rho0 * e);
            assert!(
                (pc - pe - linear).abs() <= 1e-3 * linear.abs(),
                "e {e}: {pc} - {pe} vs {linear}"
            );
            // c^2 is continuous too (same a1 and b1 in both branches).
            let cc = w.sound_speed_sq(1000.0 * (1.0 + eps), e);
            let ce = w.sound_speed_sq(1000.0 * (1.0 - eps), e);
            assert!(rel(cc, ce) < 1e-6, "e {e}: {cc} vs {ce}");
        }
    }

    #[test]
    fn sound_speed_vs_finite_difference() {
        let w = WaterPoly::default();
        for mu in [-0.3, -0.1, -0.05, -0.01, 0.01, 0.05, 0.1, 0.3, 0.5, 0.8] {
            for e in [0.0, 1e3, 1e5, 1e6] {
                let rho = w.rho0 * (1.0 + mu);
                let a = w.sound_speed_sq(rho, e);
                let f = fd_sound_speed_sq(&w, rho, e);
                assert!(rel(a, f) < 1e-5, "mu {mu} e {e}: {a} vs {f}");
            }
        }
    }

    #[test]
    fn b2_is_the_mu_squared_energy_coefficient() {
        let w = WaterPoly::default();
        let w2 = WaterPoly { b2: 0.0, ..w };
        let (mu, e) = (0.2, 1e5);
        let rho = 1000.0 * (1.0 + mu);
        let d = w.pressure(rho, e) - w2.pressure(rho, e);
        assert!(rel(d, w.b2 * mu * mu * w.rho0 * e) < 1e-9);
        // No effect in expansion.
        assert_eq!(w.pressure(900.0, e), w2.pressure(900.0, e));
    }
}
