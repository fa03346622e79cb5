//! Planar Chapman-Jouguet detonation followed by the Taylor rarefaction.
//!
//! A slab of explosive of density `rho0` occupies `x >= 0` and is initiated
//! on the plane `x = 0` at `t = 0`; the front runs to `+x` at the detonation
//! velocity `D`. The products are a polytropic gas `p = K rho^gamma`
//! (index `gamma`), the unreacted explosive is at rest with `p = 0`
//! (docs/detonation.md). The flow depends on `x/t` only (Taylor 1950, "The
//! dynamics of the combustion products behind plane and spherical
//! detonation fronts in explosives", Proc. R. Soc. A 200, 235; Zel'dovich &
//! Raizer 1967 ch. I, Courant & Friedrichs 1948 ch. III on centred simple
//! waves).
//!
//! * CJ state (strong detonation into `p0 = 0`): mass `rho0 D = rho (D - u)`,
//!   momentum `p = rho0 D u`, CJ condition `D - u = c` with
//!   `c^2 = gamma p / rho` give `u_CJ = D/(gamma+1)`,
//!   `p_CJ = rho0 D^2/(gamma+1)`, `rho_CJ = rho0 (gamma+1)/gamma`,
//!   `c_CJ = gamma D/(gamma+1)`.
//! * Behind it a centred simple wave (fan) whose C+ characteristics are the
//!   rays `x/t = u + c`, with the C- Riemann invariant
//!   `u - 2c/(gamma-1) = u_CJ - 2 c_CJ/(gamma-1) = -D/(gamma-1)` carried
//!   from the front: `c = ((gamma-1) x/t + D)/(gamma+1)`,
//!   `u = (2/(gamma+1)) (x/t - D/2)`, and isentropic
//!   `p = p_CJ (c/c_CJ)^(2 gamma/(gamma-1))`,
//!   `rho = rho_CJ (c/c_CJ)^(2/(gamma-1))` (docs/detonation.md).
//! * Rigid wall at `x = 0`: the fan ends where `u = 0`, i.e. `x/t = D/2`,
//!   `c = D/2`; the gas is at rest on `0 <= x <= D t/2`.
//! * Free end (vacuum for `x < 0`): the fan continues to the escape front
//!   `c = 0`, at `x/t = -D/(gamma-1)` (= `-D/2` for `gamma = 3`); beyond it
//!   there is vacuum.

/// Boundary condition on the initiation plane `x = 0`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EndCondition {
    /// Rigid wall: products are brought to rest at `x = 0`.
    RigidWall,
    /// Free surface: products escape into vacuum towards `-x`.
    FreeEnd,
}

/// Exact CJ detonation + Taylor wave for a polytropic product gas.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TaylorWave {
    /// Initial density of the explosive (kg/m^3).
    pub rho0: f64,
    /// Detonation velocity (m/s).
    pub d: f64,
    /// Polytropic index of the products.
    pub gamma: f64,
    pub end: EndCondition,
}

impl TaylorWave {
    pub fn new(rho0: f64, d: f64, gamma: f64, end: EndCondition) -> Self {
        Self {
            rho0,
            d,
            gamma,
            end,
        }
    }

    /// Check `rho0 > 0`, `d > 0`, `gamma > 1` (all finite).
    pub fn validate(&self) -> Result<(), String> {
        if !(self.rho0.is_finite() && self.rho0 > 0.0) {
            return Err(format!("rho0 must be finite and > 0, got {}", self.rho0));
        }
        if !(self.d.is_finite() && self.d > 0.0) {
            return Err(format!("d must be finite and > 0, got {}", self.d));
        }
        if !(self.gamma.is_finite() && self.gamma > 1.0) {
            return Err(format!("gamma must be finite and > 1, got {}", self.gamma));
        }
        Ok(())
    }

    /// Product index that reproduces a given CJ pressure:
    /// `gamma = rho0 D^2 / p_CJ - 1` (inverse of [`TaylorWave::p_cj`]).
    pub fn gamma_for_p_cj(rho0: f64, d: f64, p_cj: f64) -> f64 {
        rho0 * d * d / p_cj - 1.0
    }

    /// CJ pressure `p_CJ = rho0 D^2 / (gamma + 1)` (see module docs).
    pub fn p_cj(&self) -> f64 {
        self.rho0 * self.d * self.d / (self.gamma + 1.0)
    }

    /// CJ particle velocity `u_CJ = D / (gamma + 1)`.
    pub fn u_cj(&self) -> f64 {
        self.d / (self.gamma + 1.0)
    }

    /// CJ density `rho_CJ = rho0 (gamma + 1) / gamma`.
    pub fn rho_cj(&self) -> f64 {
        self.rho0 * (self.gamma + 1.0) / self.gamma
    }

    /// CJ sound speed `c_CJ = gamma D / (gamma + 1) = D - u_CJ`.
    pub fn c_cj(&self) -> f64 {
        self.gamma * self.d / (self.gamma + 1.0)
    }

    /// Heat of reaction per unit mass consistent with this CJ state for a
    /// polytropic gas detonating into `p0 = 0`: `q = D^2 / (2 (gamma^2 - 1))`
    /// (CJ point of the Hugoniot `e - e0 = p (v0 - v)/2`,
    /// `e = p v/(gamma-1) - q`; e.g. Fickett & Davis 1979, *Detonation*,
    /// ch. 2, polytropic model).
    pub fn heat_of_reaction(&self) -> f64 {
        self.d * self.d / (2.0 * (self.gamma * self.gamma - 1.0))
    }

    /// `x/t` of the rear end of the fan: `D/2` for the rigid wall (where
    /// `u = 0`), `-D/(gamma-1)` for the free end (escape front, `c = 0`).
    pub fn rear_edge_speed(&self) -> f64 {
        match self.end {
            EndCondition::RigidWall => 0.5 * self.d,
            EndCondition::FreeEnd => -self.d / (self.gamma - 1.0),
        }
    }

    /// Plateau state at a rigid wall, `(rho, p)`: `c = D/2`,
    /// `rho = rho_CJ (c/c_CJ)^(2/(gamma-1))`,
    /// `p = p_CJ (c/c_CJ)^(2 gamma/(gamma-1))`.
    pub fn wall_state(&self) -> (f64, f64) {
        let (rho, _, p) = self.fan(0.5 * self.d);
        (rho, p)
    }

    /// Fan state on the ray `x/t = v` (see module docs).
    fn fan(&self, v: f64) -> (f64, f64, f64) {
        let g = self.gamma;
        let c = ((g - 1.0) * v + self.d) / (g + 1.0);
        let u = 2.0 / (g + 1.0) * (v - 0.5 * self.d);
        let ratio = (c / self.c_cj()).max(0.0);
        let rho = self.rho_cj() * ratio.powf(2.0 / (g - 1.0));
        let p = self.p_cj() * ratio.powf(2.0 * g / (g - 1.0));
        (rho, u, p)
    }

    /// `(rho, u, p)` at position `x` and time `t`.
    ///
    /// * `x > D t` (and `t <= 0`, `x >= 0`): unreacted explosive
    ///   `(rho0, 0, 0)`.
    /// * Behind the front: the Taylor fan, then the wall plateau on
    ///   `0 <= x <= D t/2` (rigid wall) or, for the free end, the fan down to
    ///   the escape front `x = -D t/(gamma-1)` and vacuum `(0, 0, 0)`
    ///   beyond it.
    /// * Rigid wall, `x < 0`: no material, `(0, 0, 0)`.
    pub fn state(&self, x: f64, t: f64) -> (f64, f64, f64) {
        if x < 0.0 && (self.end == EndCondition::RigidWall || t <= 0.0) {
            return (0.0, 0.0, 0.0);
        }
        if t <= 0.0 || x > self.d * t {
            return (self.rho0, 0.0, 0.0);
        }
        let v = x / t;
        match self.end {
            EndCondition::RigidWall => {
                if v <= 0.5 * self.d {
                    let (rho, p) = self.wall_state();
                    (rho, 0.0, p)
                } else {
                    self.fan(v)
                }
            }
            EndCondition::FreeEnd => {
                if v < self.rear_edge_speed() {
                    (0.0, 0.0, 0.0)
                } else {
                    self.fan(v)
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rel(a: f64, b: f64) -> f64 {
        (a - b).abs() / b.abs()
    }

    const RHO0: f64 = 1630.0;
    const D: f64 = 6930.0;

    fn tnt(gamma: f64, end: EndCondition) -> TaylorWave {
        TaylorWave::new(RHO0, D, gamma, end)
    }

    #[test]
    fn gamma3_cj_state() {
        // docs/detonation.md: p_CJ = rho0 D^2/4 = 19.57 GPa, u_CJ = D/4,
        // rho_CJ = 4 rho0/3, c_CJ = 3D/4.
        let w = tnt(3.0, EndCondition::RigidWall);
        assert!(w.validate().is_ok());
        assert!((w.p_cj() / 1e9 - 19.57).abs() < 0.005, "{}", w.p_cj());
        assert!(rel(w.p_cj(), RHO0 * D * D / 4.0) < 1e-15);
        assert!(rel(w.u_cj(), D / 4.0) < 1e-15);
        assert!(rel(w.rho_cj(), 4.0 * RHO0 / 3.0) < 1e-15);
        assert!(rel(w.c_cj(), 0.75 * D) < 1e-15);
    }

    #[test]
    fn general_gamma_reduces_to_gamma3_closed_forms() {
        // Fan of docs/detonation.md for gamma = 3, xi = x/(D t):
        // u = D(xi/2 - 1/4), c = D(xi/2 + 1/4), rho = (4 rho0/3)(1+2xi)/3,
        // p = p_CJ ((1+2xi)/3)^3.
        let t = 2.0e-6;
        for end in [EndCondition::RigidWall, EndCondition::FreeEnd] {
            let w = tnt(3.0, end);
            let lo = if end == EndCondition::RigidWall {
                0.5
            } else {
                -0.5
            };
            for i in 0..=100 {
                let xi = lo + (1.0 - lo) * i as f64 / 100.0;
                let (rho, u, p) = w.state(xi * D * t, t);
                let rho_ref = 4.0 * RHO0 / 3.0 * (1.0 + 2.0 * xi) / 3.0;
                let u_ref = D * (0.5 * xi - 0.25);
                let p_ref = w.p_cj() * ((1.0 + 2.0 * xi) / 3.0).powi(3);
                assert!((rho - rho_ref).abs() < 1e-12 * RHO0, "xi {xi}");
                assert!((u - u_ref).abs() < 1e-12 * D, "xi {xi}");
                assert!((p - p_ref).abs() < 1e-12 * w.p_cj(), "xi {xi}");
                if rho > 0.0 {
                    let c = (3.0 * p / rho).sqrt();
                    assert!((c - D * (0.5 * xi + 0.25)).abs() < 1e-9 * D, "xi {xi}");
                }
            }
        }
    }

    #[test]
    fn gamma3_wall_plateau() {
        let w = tnt(3.0, EndCondition::RigidWall);
        let t = 5.0e-6;
        let (rho_w, p_w) = w.wall_state();
        assert!(rel(p_w, 8.0 / 27.0 * w.p_cj()) < 1e-14);
        assert!(rel(rho_w, 8.0 / 9.0 * RHO0) < 1e-14);
        for i in 0..=50 {
            let x = 0.5 * D * t * i as f64 / 50.0;
            let (rho, u, p) = w.state(x, t);
            assert!(rel(rho, rho_w) < 1e-14 && u == 0.0 && rel(p, p_w) < 1e-14);
        }
        // The fan meets the plateau continuously at x = D t/2.
        let (rho, u, p) = w.state(0.5 * D * t * (1.0 + 1e-12), t);
        assert!(rel(rho, rho_w) < 1e-9 && u.abs() < 1e-6 && rel(p, p_w) < 1e-9);
    }

    #[test]
    fn gamma3_free_end() {
        let w = tnt(3.0, EndCondition::FreeEnd);
        let t = 5.0e-6;
        let (_, u0, p0) = w.state(0.0, t);
        assert!(rel(p0, w.p_cj() / 27.0) < 1e-14);
        assert!(rel(u0, -D / 4.0) < 1e-14);
        assert!(rel(w.rear_edge_speed(), -0.5 * D) < 1e-15);
        // Density and pressure vanish at the escape front, vacuum beyond.
        let (rho_e, _, p_e) = w.state(-0.5 * D * t * (1.0 - 1e-9), t);
        assert!(rho_e < 1e-6 * RHO0 && p_e < 1e-12 * w.p_cj());
        assert_eq!(w.state(-0.5 * D * t * 1.001, t), (0.0, 0.0, 0.0));
    }

    #[test]
    fn ahead_of_front_and_at_front() {
        for gamma in [2.0, 2.7277, 3.0] {
            for end in [EndCondition::RigidWall, EndCondition::FreeEnd] {
                let w = tnt(gamma, end);
                let t = 3.0e-6;
                assert_eq!(w.state(D * t * 1.0001, t), (RHO0, 0.0, 0.0));
                assert_eq!(w.state(0.01, 0.0), (RHO0, 0.0, 0.0));
                let (rho, u, p) = w.state(D * t, t);
                assert!(rel(rho, w.rho_cj()) < 1e-14);
                assert!(rel(u, w.u_cj()) < 1e-14);
                assert!(rel(p, w.p_cj()) < 1e-14);
            }
        }
    }

    #[test]
    fn cj_state_satisfies_jump_and_sonic_conditions() {
        for gamma in [1.4, 2.0, 2.7277, 3.0, 4.0] {
            let w = tnt(gamma, EndCondition::FreeEnd);
            let (rho, u, p) = (w.rho_cj(), w.u_cj(), w.p_cj());
            // Mass and momentum across the front (p0 = 0, u0 = 0).
            assert!(rel(rho * (D - u), RHO0 * D) < 1e-14);
            assert!(rel(p, RHO0 * D * u) < 1e-14);
            // Sonic (CJ) condition with c^2 = gamma p / rho.
            let c = (gamma * p / rho).sqrt();
            assert!(rel(D - u, c) < 1e-14);
            assert!(rel(w.c_cj(), c) < 1e-14);
            // Energy jump with heat of reaction q: the Hugoniot
            // p v/(gamma-1) - q = p (v0 - v)/2 at the CJ point.
            let (v, v0) = (1.0 / rho, 1.0 / RHO0);
            let lhs = p * v / (gamma - 1.0) - w.heat_of_reaction();
            assert!(rel(lhs, 0.5 * p * (v0 - v)) < 1e-12);
        }
    }

    #[test]
    fn table1_cj_pressure_implies_gamma_2_73() {
        // docs/detonation.md: Table 1's 21 GPa implies gamma ~ 2.73.
        let g = TaylorWave::gamma_for_p_cj(RHO0, D, 21.0e9);
        assert!((g - 2.73).abs() < 0.005, "{g}");
        assert!(rel(tnt(g, EndCondition::RigidWall).p_cj(), 21.0e9) < 1e-14);
    }

    #[test]
    fn riemann_invariant_and_characteristics_in_the_fan() {
        // Independent of the fan formulae: from (rho, u, p) alone,
        // c = sqrt(gamma p / rho); then u - 2c/(gamma-1) is constant,
        // p / rho^gamma is constant and the rays are C+ characteristics
        // x/t = u + c.
        for gamma in [1.4, 2.0, 2.7277, 3.0] {
            let w = tnt(gamma, EndCondition::FreeEnd);
            let t = 4.0e-6;
            let j_cj = w.u_cj() - 2.0 * w.c_cj() / (gamma - 1.0);
            let s_cj = w.p_cj() / w.rho_cj().powf(gamma);
            let lo = w.rear_edge_speed() * 0.95;
            for i in 0..=200 {
                let v = lo + (D - lo) * i as f64 / 200.0;
                let (rho, u, p) = w.state(v * t, t);
                let c = (gamma * p / rho).sqrt();
                let j = u - 2.0 * c / (gamma - 1.0);
                assert!(
                    (j - j_cj).abs() < 1e-9 * D,
                    "gamma {gamma} v {v}: {j} vs {j_cj}"
                );
                assert!(rel(p / rho.powf(gamma), s_cj) < 1e-9);
                assert!((u + c - v).abs() < 1e-9 * D);
            }
        }
    }

    /// Composite Simpson rule of `fun` over [a, b] with n (even) intervals.
    fn simpson(fun: impl Fn(f64) -> f64, a: f64, b: f64, n: usize) -> f64 {
        let h = (b - a) / n as f64;
        let mut acc = fun(a) + fun(b);
        for i in 1..n {
            let w = if i % 2 == 1 { 4.0 } else { 2.0 };
            acc += w * fun(a + i as f64 * h);
        }
        acc * h / 3.0
    }

    #[test]
    fn conservation_of_mass_momentum_energy() {
        // Swept explosive mass rho0 D t. Momentum: the wall pushes with p_w,
        // so int rho u = p_w t; with a free end nothing pushes, so 0.
        // Energy: the reaction releases rho0 q D t and the wall does no work.
        let t = 7.0e-6;
        for gamma in [1.4, 2.0, 2.7277, 3.0] {
            for end in [EndCondition::RigidWall, EndCondition::FreeEnd] {
                let w = tnt(gamma, end);
                let a = match end {
                    EndCondition::RigidWall => 0.0,
                    EndCondition::FreeEnd => w.rear_edge_speed() * t,
                };
                let b = D * t;
                let n = 200_000;
                // Split at the plateau edge so Simpson sees smooth pieces.
                let split = if end == EndCondition::RigidWall {
                    0.5 * D * t
                } else {
                    0.0
                };
                let int =
                    |q: &dyn Fn(f64) -> f64| simpson(q, a, split, n) + simpson(q, split, b, n);
                let mass = int(&|x| w.state(x, t).0);
                assert!(
                    rel(mass, RHO0 * D * t) < 1e-8,
                    "gamma {gamma} {end:?}: mass {mass} vs {}",
                    RHO0 * D * t
                );
                let momentum = int(&|x| {
                    let (rho, u, _) = w.state(x, t);
                    rho * u
                });
                let expected = match end {
                    EndCondition::RigidWall => w.wall_state().1 * t,
                    EndCondition::FreeEnd => 0.0,
                };
                let scale = RHO0 * D * D * t;
                assert!(
                    (momentum - expected).abs() < 1e-8 * scale,
                    "gamma {gamma} {end:?}: momentum {momentum} vs {expected}"
                );
                let energy = int(&|x| {
                    let (rho, u, p) = w.state(x, t);
                    0.5 * rho * u * u + p / (gamma - 1.0)
                });
                let released = RHO0 * w.heat_of_reaction() * D * t;
                assert!(
                    rel(energy, released) < 1e-8,
                    "gamma {gamma} {end:?}: energy {energy} vs {released}"
                );
            }
        }
    }

    #[test]
    fn wall_side_is_empty_and_validation() {
        let w = tnt(3.0, EndCondition::RigidWall);
        assert_eq!(w.state(-1e-3, 1e-6), (0.0, 0.0, 0.0));
        assert!(tnt(1.0, EndCondition::FreeEnd).validate().is_err());
        assert!(TaylorWave::new(-1.0, D, 3.0, EndCondition::FreeEnd)
            .validate()
            .is_err());
        assert!(TaylorWave::new(RHO0, 0.0, 3.0, EndCondition::FreeEnd)
            .validate()
            .is_err());
    }
}
