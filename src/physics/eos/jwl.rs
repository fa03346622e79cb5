//! Jones-Wilkins-Lee (JWL) EOS, eq. (2): TNT detonation products.

use crate::physics::eos::{positive_above, EquationOfState};

/// JWL equation of state, eq. (2) (Dobratz 1981), with eta = rho / rho0:
///
/// p = A (1 - omega eta / R1) exp(-R1/eta) + B (1 - omega eta / R2) exp(-R2/eta) + omega rho e
///
/// (the paper's last term "omega eta rho0 E" is omega rho e, E being per unit mass).
/// Defaults: TNT, Table 1. The burn parameters of Table 1 (detonation velocity
/// 6930 m/s, E0 = 4.29 MJ/kg, p_CJ = 21 GPa) belong to the programmed burn, not here.
/// For eta -> 0 the exponentials vanish and JWL tends to an ideal gas with
/// gamma = 1 + omega.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Jwl {
    /// Coefficient A, Pa.
    pub a: f64,
    /// Coefficient B, Pa.
    pub b: f64,
    /// Exponent R1 (dimensionless).
    pub r1: f64,
    /// Exponent R2 (dimensionless).
    pub r2: f64,
    /// Grueneisen-like coefficient omega (dimensionless).
    pub omega: f64,
    /// Reference (unreacted explosive) density rho0, kg/m^3.
    pub rho0: f64,
}

impl Default for Jwl {
    /// TNT, Table 1 of the paper.
    fn default() -> Self {
        Self {
            a: 371.2e9,
            b: 3.21e9,
            r1: 4.15,
            r2: 0.95,
            omega: 0.30,
            rho0: 1630.0,
        }
    }
}

impl EquationOfState for Jwl {
    fn check(&self) -> Result<(), (&'static str, String)> {
        for (k, v) in [
            ("a", self.a),
            ("b", self.b),
            ("r1", self.r1),
            ("r2", self.r2),
            ("omega", self.omega),
            ("rho0", self.rho0),
        ] {
            positive_above(k, v, 0.0)?;
        }
        Ok(())
    }

    /// A gas: detonation products.
    #[inline]
    fn is_gas(&self) -> bool {
        true
    }

    /// Eq. (2): p = A(1 - w eta/R1) e^(-R1/eta) + B(1 - w eta/R2) e^(-R2/eta) + w rho e.
    #[inline]
    fn pressure(&self, rho: f64, e: f64) -> f64 {
        let eta = rho / self.rho0;
        let w = self.omega;
        self.a * (1.0 - w * eta / self.r1) * (-self.r1 / eta).exp()
            + self.b * (1.0 - w * eta / self.r2) * (-self.r2 / eta).exp()
            + w * rho * e
    }

    /// Derivative of eq. (2), docs/eos.md:
    /// c^2 = (1/rho)[A e^(-R1/eta)(R1/eta - w - w eta/R1) + B e^(-R2/eta)(R2/eta - w - w eta/R2)]
    ///       + w (e + p/rho).
    #[inline]
    fn sound_speed_sq(&self, rho: f64, e: f64) -> f64 {
        let eta = rho / self.rho0;
        let w = self.omega;
        let t1 = self.a * (-self.r1 / eta).exp() * (self.r1 / eta - w - w * eta / self.r1);
        let t2 = self.b * (-self.r2 / eta).exp() * (self.r2 / eta - w - w * eta / self.r2);
        let p = self.pressure(rho, e);
        (t1 + t2) / rho + w * (e + p / rho)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::eos::test_util::{fd_sound_speed_sq, rel};
    use crate::physics::eos::IdealGas;

    const E0: f64 = 4.29e6;

    #[test]
    fn initial_state_check_values() {
        let j = Jwl::default();
        let p = j.pressure(1630.0, E0);
        let c = j.sound_speed_sq(1630.0, E0).sqrt();
        eprintln!("JWL (rho0, E0): p = {p:.6e} Pa, c = {c:.2} m/s");
        assert!(rel(p, 8.376e9) < 1e-3, "p = {p}");
        assert!(rel(c, 4080.0) < 5e-3, "c = {c}");
    }

    #[test]
    fn cj_state_check_values() {
        let j = Jwl::default();
        let (rho, e) = (2227.6, 6.018e6);
        let p = j.pressure(rho, e);
        let c = j.sound_speed_sq(rho, e).sqrt();
        eprintln!("JWL CJ: p = {p:.6e} Pa, c = {c:.2} m/s (D - u_CJ = 6930 - 6930(1 - 1630/2227.6) = {:.1})",
            6930.0 * 1630.0 / 2227.6);
        assert!(rel(p, 20.99e9) < 5e-3, "p = {p}");
        assert!(rel(c, 5070.0) < 1e-2, "c = {c}");
    }

    #[test]
    fn low_density_limit_is_ideal_gas() {
        let j = Jwl::default();
        let g = IdealGas {
            gamma: 1.0 + j.omega,
        };
        let rho = 1e-3 * j.rho0;
        for e in [1e5, E0, 1e7] {
            let pj = j.pressure(rho, e);
            let pg = g.pressure(rho, e);
            assert!(rel(pj, pg) < 1e-6, "e {e}: {pj} vs {pg}");
            let cj = j.sound_speed_sq(rho, e);
            let cg = g.sound_speed_sq(rho, e);
            assert!(rel(cj, cg) < 1e-6, "e {e}: c2 {cj} vs {cg}");
        }
    }

    #[test]
    fn sound_speed_vs_finite_difference() {
        let j = Jwl::default();
        for eta in [
            0.01, 0.05, 0.1, 0.2, 0.3, 0.5, 0.7, 0.9, 1.0, 1.1, 1.2, 1.3667, 1.4,
        ] {
            for e in [1e5, 1e6, E0, 6.018e6] {
                let rho = eta * j.rho0;
                let a = j.sound_speed_sq(rho, e);
                let f = fd_sound_speed_sq(&j, rho, e);
                assert!(a > 0.0);
                assert!(rel(a, f) < 1e-5, "eta {eta} e {e}: {a} vs {f}");
            }
        }
    }
}
