//! Water, Mie-Grueneisen EOS with a cubic Us-Up Hugoniot, eqs. (5)/(6).

use crate::physics::eos::{non_negative, positive_above, EquationOfState};

/// Mie-Grueneisen EOS, eqs. (5)/(6), with mu = rho/rho0 - 1 and E = rho0 e the
/// internal energy per unit *reference* volume (Pa), as the paper states below (6):
///
/// - compression, mu > 0, eq. (5):
///   p = rho0 C^2 mu [1 + (1 - gamma0/2) mu - (a/2) mu^2] / D(mu)^2 + (gamma0 + a mu) E,
///   D(mu) = 1 - (S1 - 1) mu - S2 mu^2/(mu + 1) - S3 mu^3/(mu + 1)^2
/// - expansion, mu <= 0, eq. (6): p = rho0 C^2 mu + (gamma0 + a mu) E
///
/// Defaults: Steinberg (1987) water, Table 2, with **corrected** S2 and S3.
/// Table 2 prints S2 = 1.986, S3 = 1.2268; with those the denominator D(mu) of (5)
/// vanishes at mu ~ 0.44 (p -> infinity well inside the range mu < 0.8 the paper
/// uses), so they are a transcription error. The usual Steinberg set
/// S2 = -1.986, S3 = 0.2268 keeps D > 0 up to mu = 0.8 and is used here
/// (docs/eos.md).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MieGruneisen {
    /// Reference density rho0, kg/m^3.
    pub rho0: f64,
    /// Reference sound speed C (C0), m/s.
    pub c0: f64,
    /// Grueneisen coefficient gamma0 (dimensionless).
    pub gamma0: f64,
    /// Volume correction coefficient a of gamma0 (dimensionless).
    pub a: f64,
    /// Hugoniot slope coefficient S1 (dimensionless).
    pub s1: f64,
    /// Hugoniot coefficient S2 (dimensionless); corrected sign, see the type's doc.
    pub s2: f64,
    /// Hugoniot coefficient S3 (dimensionless); corrected value, see the type's doc.
    pub s3: f64,
}

impl Default for MieGruneisen {
    /// Table 2 (Steinberg water) with S2 = -1.986, S3 = 0.2268 (corrected, see above).
    fn default() -> Self {
        Self {
            rho0: 1000.0,
            c0: 1480.0,
            gamma0: 0.5,
            a: 0.0,
            s1: 2.56,
            s2: -1.986,
            s3: 0.2268,
        }
    }
}

impl MieGruneisen {
    /// Denominator base D(mu) of eq. (5) (before squaring):
    /// D = 1 - (S1 - 1) mu - S2 mu^2/(mu + 1) - S3 mu^3/(mu + 1)^2.
    #[inline]
    pub fn denominator(&self, mu: f64) -> f64 {
        let q = mu / (mu + 1.0);
        1.0 - (self.s1 - 1.0) * mu - self.s2 * mu * q - self.s3 * mu * q * q
    }

    /// dD/dmu = -(S1 - 1) - S2 mu(mu + 2)/(mu + 1)^2 - S3 mu^2 (mu + 3)/(mu + 1)^3.
    #[inline]
    fn denominator_derivative(&self, mu: f64) -> f64 {
        let q = mu / (mu + 1.0);
        -(self.s1 - 1.0)
            - self.s2 * q * (mu + 2.0) / (mu + 1.0)
            - self.s3 * q * q * (mu + 3.0) / (mu + 1.0)
    }
}

impl EquationOfState for MieGruneisen {
    fn check(&self) -> Result<(), (&'static str, String)> {
        positive_above("rho0", self.rho0, 0.0)?;
        positive_above("c0", self.c0, 0.0)?;
        non_negative("gamma0", self.gamma0)
    }

    /// Not a gas: a liquid.
    #[inline]
    fn is_gas(&self) -> bool {
        false
    }

    /// Eq. (5) for mu > 0, eq. (6) for mu <= 0, with E = rho0 e.
    #[inline]
    fn pressure(&self, rho: f64, e: f64) -> f64 {
        let mu = rho / self.rho0 - 1.0;
        let en = self.rho0 * e;
        let k = self.rho0 * self.c0 * self.c0;
        let cold = if mu > 0.0 {
            let num = 1.0 + (1.0 - 0.5 * self.gamma0) * mu - 0.5 * self.a * mu * mu;
            let d = self.denominator(mu);
            k * mu * num / (d * d)
        } else {
            k * mu
        };
        cold + (self.gamma0 + self.a * mu) * en
    }

    /// Derivative of eqs. (5)/(6): c^2 = (dp/dmu)_e / rho0 + p/rho^2 (gamma0 + a mu) rho0,
    /// with, for mu > 0, d/dmu[mu N/D^2] = (N + mu N')/D^2 - 2 mu N D'/D^3.
    #[inline]
    fn sound_speed_sq(&self, rho: f64, e: f64) -> f64 {
        let mu = rho / self.rho0 - 1.0;
        let en = self.rho0 * e;
        let k = self.rho0 * self.c0 * self.c0;
        let dcold = if mu > 0.0 {
            let num = 1.0 + (1.0 - 0.5 * self.gamma0) * mu - 0.5 * self.a * mu * mu;
            let dnum = (1.0 - 0.5 * self.gamma0) - self.a * mu;
            let d = self.denominator(mu);
            let dd = self.denominator_derivative(mu);
            k * ((num + mu * dnum) / (d * d) - 2.0 * mu * num * dd / (d * d * d))
        } else {
            k
        };
        let dp_dmu = dcold + self.a * en;
        let p = self.pressure(rho, e);
        dp_dmu / self.rho0 + p / (rho * rho) * (self.gamma0 + self.a * mu) * self.rho0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::eos::test_util::{fd_sound_speed_sq, rel};
    use crate::physics::eos::WaterPoly;

    #[test]
    fn reference_sound_speed() {
        let m = MieGruneisen::default();
        let c = m.sound_speed_sq(1000.0, 0.0).sqrt();
        assert!(rel(c, 1480.0) < 1e-12, "c = {c}");
        // Just above mu = 0 (compression branch) too.
        let c = m.sound_speed_sq(1000.0 * (1.0 + 1e-9), 0.0).sqrt();
        assert!(rel(c, 1480.0) < 1e-6, "c = {c}");
    }

    #[test]
    fn denominator_positive_with_corrected_coefficients() {
        let m = MieGruneisen::default();
        let mut dmin = f64::INFINITY;
        for i in 0..=8000 {
            let mu = 0.8 * i as f64 / 8000.0;
            let d = m.denominator(mu);
            assert!(d > 0.0, "D({mu}) = {d}");
            dmin = dmin.min(d);
        }
        eprintln!(
            "MG corrected: min D on [0, 0.8] = {dmin:.4}, D(0.8) = {:.4}",
            m.denominator(0.8)
        );
        // The printed coefficients (S2 = +1.986, S3 = 1.2268) make D vanish near mu = 0.44.
        let printed = MieGruneisen {
            s2: 1.986,
            s3: 1.2268,
            ..m
        };
        assert!(printed.denominator(0.43) > 0.0);
        assert!(printed.denominator(0.45) < 0.0);
        let (mut lo, mut hi) = (0.43, 0.45);
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if printed.denominator(mid) > 0.0 {
                lo = mid
            } else {
                hi = mid
            }
        }
        eprintln!("MG printed: D = 0 at mu = {lo:.5}");
        assert!((lo - 0.44).abs() < 0.01);
    }

    #[test]
    fn sound_speed_vs_finite_difference() {
        let m = MieGruneisen::default();
        let with_a = MieGruneisen { a: 0.3, ..m };
        for eos in [m, with_a] {
            for mu in [-0.3, -0.1, -0.01, 0.01, 0.05, 0.1, 0.3, 0.5, 0.8] {
                for e in [0.0, 1e3, 1e5, 1e6] {
                    let rho = eos.rho0 * (1.0 + mu);
                    let a = eos.sound_speed_sq(rho, e);
                    let f = fd_sound_speed_sq(&eos, rho, e);
                    assert!(rel(a, f) < 1e-5, "a {} mu {mu} e {e}: {a} vs {f}", eos.a);
                }
            }
        }
    }

    #[test]
    fn agrees_with_polynomial_fit() {
        // Both describe Steinberg's Hugoniot; at e = 0 compare the cold curves.
        let m = MieGruneisen::default();
        let w = WaterPoly::default();
        let mut worst: f64 = 0.0;
        for i in 1..=30 {
            let mu = 0.01 * i as f64;
            let rho = 1000.0 * (1.0 + mu);
            let pm = m.pressure(rho, 0.0);
            let pw = w.pressure(rho, 0.0);
            let r = rel(pm, pw);
            if i % 5 == 0 {
                eprintln!(
                    "mu {mu:.2}: MG {pm:.4e} Pa, poly {pw:.4e} Pa, rel diff {:.2} %",
                    100.0 * r
                );
            }
            worst = worst.max(r);
        }
        eprintln!(
            "MG vs poly, e = 0, mu in (0, 0.3]: worst rel diff {:.2} %",
            100.0 * worst
        );
        assert!(worst < 0.10, "worst {worst}");
        // Expansion: both linear in mu with rho0 C^2 = 2.190 GPa vs a1 = 2.19 GPa.
        for mu in [-0.1, -0.3] {
            let rho = 1000.0 * (1.0 + mu);
            assert!(rel(m.pressure(rho, 0.0), w.pressure(rho, 0.0)) < 2e-3);
        }
    }
}
