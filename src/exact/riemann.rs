//! Exact Riemann solver for the one-dimensional Euler equations with a
//! stiffened gas on each side, `p = (gamma_K - 1) rho e - gamma_K p_inf_K`
//! (Saurel & Abgrall 1999), which is the ideal gas `p = (gamma - 1) rho e`
//! for `p_inf = 0`.
//!
//! The star-region pressure is the root of the pressure function of Toro
//! (2009), *Riemann Solvers and Numerical Methods for Fluid Dynamics*, 3rd
//! ed., ch. 4, found by Newton-Raphson iteration (§4.3); the complete wave
//! pattern (shocks or rarefactions on either side, including the interior
//! of a centred fan) is then sampled along rays `xi = (x - x0) / t` (§4.4,
//! §4.5).
//!
//! Two materials: a stiffened gas is an ideal gas in the shifted pressure
//! `P = p + p_inf` (its Hugoniot and isentropes are the ideal-gas ones in
//! `P`, and `c^2 = gamma P / rho`), while the momentum balance and the
//! contact conditions involve `p` itself. Every formula of Toro's ideal-gas
//! solver is therefore used side by side with that side's `gamma_K` and its
//! pressures shifted by its own `p_inf_K`; only the differences `p - p_K` in
//! the pressure functions and the contact condition `p*_L = p*_R` stay
//! unshifted (docs/verification.md, "Two materials"). With `p_inf = 0` and
//! one `gamma` on both sides this is exactly Toro's solver.
//!
//! Conventions: `Primitive` holds density, velocity and pressure; `left` is
//! the state at `x < x0` (material `left_material`), `right` the state at
//! `x > x0` (material `right_material`) at `t = 0`; the contact keeps the
//! materials apart for all times. Both states must have positive density and
//! positive shifted pressure `p + p_inf` (so a liquid side may be in
//! tension). Initial data that would generate a vacuum (or, for a liquid,
//! the state `p = -p_inf` of zero sound speed) are rejected with an error,
//! not solved. Units: SI or any consistent set.

/// Primitive state: density, velocity, pressure.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Primitive {
    pub rho: f64,
    pub u: f64,
    pub p: f64,
}

impl Primitive {
    pub fn new(rho: f64, u: f64, p: f64) -> Self {
        Self { rho, u, p }
    }

    /// Ideal-gas sound speed `c = sqrt(gamma p / rho)` (Toro 2009, ch. 1);
    /// for a stiffened gas use [`StiffGas::sound_speed`].
    pub fn sound_speed(&self, gamma: f64) -> f64 {
        (gamma * self.p / self.rho).sqrt()
    }

    /// Ideal-gas conserved variables `(rho, rho u, E)` with
    /// `E = rho u^2 / 2 + p / (gamma - 1)` (Toro 2009, §3.1); for a
    /// stiffened gas use [`StiffGas::conserved`].
    pub fn conserved(&self, gamma: f64) -> [f64; 3] {
        StiffGas::ideal(gamma).conserved(self)
    }

    /// Ideal-gas physical flux `(rho u, rho u^2 + p, u (E + p))` of the 1D
    /// Euler equations (Toro 2009, §3.1); for a stiffened gas use
    /// [`StiffGas::flux`].
    pub fn flux(&self, gamma: f64) -> [f64; 3] {
        StiffGas::ideal(gamma).flux(self)
    }

    /// Mirror image under `x -> -x` (velocity changes sign).
    pub fn mirrored(&self) -> Self {
        Self {
            rho: self.rho,
            u: -self.u,
            p: self.p,
        }
    }
}

/// The material of one side of a Riemann problem: a stiffened gas
/// `p = (gamma - 1) rho e - gamma p_inf` (Saurel & Abgrall 1999), the ideal
/// gas for `p_inf = 0`. The same model as
/// `crate::physics::eos::StiffenedGas` (this module depends on nothing else
/// in the crate, hence its own type).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StiffGas {
    /// Ratio of specific heats gamma (dimensionless, > 1).
    pub gamma: f64,
    /// Stiffening pressure p_inf (Pa or the problem's pressure unit), >= 0.
    pub p_inf: f64,
}

impl StiffGas {
    pub fn new(gamma: f64, p_inf: f64) -> Self {
        Self { gamma, p_inf }
    }

    /// The ideal gas `p = (gamma - 1) rho e` (`p_inf = 0`).
    pub fn ideal(gamma: f64) -> Self {
        Self { gamma, p_inf: 0.0 }
    }

    /// Sound speed `c = sqrt(gamma (p + p_inf) / rho)`.
    pub fn sound_speed(&self, s: &Primitive) -> f64 {
        (self.gamma * (s.p + self.p_inf) / s.rho).sqrt()
    }

    /// Specific internal energy `e = (p + gamma p_inf) / ((gamma - 1) rho)`,
    /// the stiffened-gas EOS solved for `e` (J/kg in SI).
    pub fn internal_energy(&self, s: &Primitive) -> f64 {
        (s.p + self.gamma * self.p_inf) / ((self.gamma - 1.0) * s.rho)
    }

    /// Conserved variables `(rho, rho u, E)` with `E = rho u^2 / 2 + rho e`
    /// and `e` from [`StiffGas::internal_energy`] (Toro 2009, §3.1).
    pub fn conserved(&self, s: &Primitive) -> [f64; 3] {
        [
            s.rho,
            s.rho * s.u,
            0.5 * s.rho * s.u * s.u + s.rho * self.internal_energy(s),
        ]
    }

    /// Physical flux `(rho u, rho u^2 + p, u (E + p))` (Toro 2009, §3.1).
    pub fn flux(&self, s: &Primitive) -> [f64; 3] {
        let e = self.conserved(s)[2];
        [s.rho * s.u, s.rho * s.u * s.u + s.p, s.u * (e + s.p)]
    }

    fn check(&self, side: &str) -> Result<(), String> {
        let (g, pi) = (self.gamma, self.p_inf);
        if !(g.is_finite() && g > 1.0) {
            return Err(format!("{side} gamma must be finite and > 1, got {g}"));
        }
        if !(pi.is_finite() && pi >= 0.0) {
            return Err(format!("{side} p_inf must be finite and >= 0, got {pi}"));
        }
        Ok(())
    }
}

/// Riemann problem: piecewise constant data separated at a diaphragm, each
/// side with its own material.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RiemannProblem {
    pub left: Primitive,
    pub right: Primitive,
    pub left_material: StiffGas,
    pub right_material: StiffGas,
}

/// A non-linear wave bounding the star region on one side.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Wave {
    /// Shock moving with `speed`.
    Shock { speed: f64 },
    /// Centred rarefaction. `head` is the edge in contact with the initial
    /// (unperturbed) state, `tail` the edge in contact with the star region.
    /// For the left wave `head < tail`, for the right wave `tail < head`.
    Rarefaction { head: f64, tail: f64 },
}

impl Wave {
    pub fn is_shock(&self) -> bool {
        matches!(self, Wave::Shock { .. })
    }

    /// Smallest signal speed belonging to this wave.
    pub fn min_speed(&self) -> f64 {
        match *self {
            Wave::Shock { speed } => speed,
            Wave::Rarefaction { head, tail } => head.min(tail),
        }
    }

    /// Largest signal speed belonging to this wave.
    pub fn max_speed(&self) -> f64 {
        match *self {
            Wave::Shock { speed } => speed,
            Wave::Rarefaction { head, tail } => head.max(tail),
        }
    }
}

/// Solved Riemann problem: star state and wave structure.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RiemannSolution {
    left: Primitive,
    right: Primitive,
    left_material: StiffGas,
    right_material: StiffGas,
    p_star: f64,
    u_star: f64,
    rho_star_left: f64,
    rho_star_right: f64,
    left_wave: Wave,
    right_wave: Wave,
    iterations: usize,
}

/// Relative change of the shifted pressure `p + min(p_inf_L, p_inf_R)` at
/// which the Newton iteration stops.
const PRESSURE_TOLERANCE: f64 = 1e-14;
const MAX_ITERATIONS: usize = 200;

fn check_state(s: &Primitive, m: &StiffGas, side: &str) -> Result<(), String> {
    if !(s.rho.is_finite() && s.u.is_finite() && s.p.is_finite()) {
        return Err(format!("{side} state is not finite: {s:?}"));
    }
    if s.rho <= 0.0 || s.p + m.p_inf <= 0.0 {
        return Err(format!(
            "{side} state needs rho > 0 and p + p_inf > 0 (vacuum data are not supported): \
             {s:?}, p_inf = {}",
            m.p_inf
        ));
    }
    Ok(())
}

impl RiemannProblem {
    /// One ideal gas `p = (gamma - 1) rho e` on both sides.
    pub fn new(left: Primitive, right: Primitive, gamma: f64) -> Self {
        Self::two_materials(left, StiffGas::ideal(gamma), right, StiffGas::ideal(gamma))
    }

    /// `left` of material `left_material`, `right` of `right_material`.
    pub fn two_materials(
        left: Primitive,
        left_material: StiffGas,
        right: Primitive,
        right_material: StiffGas,
    ) -> Self {
        Self {
            left,
            right,
            left_material,
            right_material,
        }
    }

    /// The problem seen in a mirror `x -> -x`: left and right (states and
    /// materials) swap and velocities change sign.
    pub fn mirrored(&self) -> Self {
        Self {
            left: self.right.mirrored(),
            right: self.left.mirrored(),
            left_material: self.right_material,
            right_material: self.left_material,
        }
    }

    /// Lowest star pressure with a positive shifted pressure on both sides,
    /// `-min(p_inf_L, p_inf_R)` (0 for ideal gases, Toro 2009 §4.3.1).
    fn p_min(&self) -> f64 {
        // `0.0 - x` rather than `-x`: +0, not -0, for two ideal gases.
        0.0 - self.left_material.p_inf.min(self.right_material.p_inf)
    }

    /// Pressure function of one side and its derivative with respect to p,
    /// with the side's pressures shifted by its `p_inf` (`P = p + p_inf`).
    ///
    /// Shock branch (p > p_K): `f_K = (p - p_K) sqrt(A_K / (P + B_K))`,
    /// `A_K = 2 / ((gamma + 1) rho_K)`, `B_K = (gamma - 1) P_K / (gamma + 1)`
    /// (Toro 2009, eqs. 4.6-4.8). Rarefaction branch (p <= p_K):
    /// `f_K = 2 c_K / (gamma - 1) ((P / P_K)^((gamma - 1) / (2 gamma)) - 1)`
    /// with `c_K^2 = gamma P_K / rho_K` (same equations). Derivatives: Toro
    /// (2009) eq. 4.37.
    fn pressure_function(p: f64, s: &Primitive, m: &StiffGas) -> (f64, f64) {
        let g = m.gamma;
        let c = m.sound_speed(s);
        let (pk, pp) = (s.p + m.p_inf, p + m.p_inf);
        if p > s.p {
            let a = 2.0 / ((g + 1.0) * s.rho);
            let b = (g - 1.0) / (g + 1.0) * pk;
            let q = (a / (pp + b)).sqrt();
            let f = (p - s.p) * q;
            let df = q * (1.0 - 0.5 * (p - s.p) / (b + pp));
            (f, df)
        } else {
            let z = (g - 1.0) / (2.0 * g);
            let ratio = pp / pk;
            let f = 2.0 * c / (g - 1.0) * (ratio.powf(z) - 1.0);
            let df = 1.0 / (s.rho * c) * ratio.powf(-(g + 1.0) / (2.0 * g));
            (f, df)
        }
    }

    /// `f(p) = f_L(p) + f_R(p) + (u_R - u_L)` (Toro 2009, eq. 4.5) and its
    /// derivative.
    fn total_pressure_function(&self, p: f64) -> (f64, f64) {
        let (fl, dfl) = Self::pressure_function(p, &self.left, &self.left_material);
        let (fr, dfr) = Self::pressure_function(p, &self.right, &self.right_material);
        (fl + fr + (self.right.u - self.left.u), dfl + dfr)
    }

    /// Initial guess of the Newton iteration, strictly above `p_min`.
    ///
    /// One material on both sides: the two-rarefaction approximation (Toro
    /// 2009, eq. 4.46) in the shifted pressure, exact when both waves are
    /// rarefactions and above `p_min` whenever the vacuum check passed. Two
    /// materials: the primitive-variable guess (Toro 2009, eq. 4.47), moved
    /// half-way between `p_min` and the larger initial pressure if it is not
    /// above `p_min`.
    fn initial_guess(&self, cl: f64, cr: f64) -> f64 {
        let (l, r) = (self.left, self.right);
        let (ml, mr) = (self.left_material, self.right_material);
        let p_min = self.p_min();
        let du = r.u - l.u;
        let p = if ml == mr {
            let (g, pi) = (ml.gamma, ml.p_inf);
            let z = (g - 1.0) / (2.0 * g);
            let num = cl + cr - 0.5 * (g - 1.0) * du;
            let den = cl / (l.p + pi).powf(z) + cr / (r.p + pi).powf(z);
            (num / den).powf(1.0 / z) - pi
        } else {
            0.5 * (l.p + r.p) - 0.125 * du * (l.rho + r.rho) * (cl + cr)
        };
        if p.is_finite() && p > p_min {
            p
        } else if ml == mr {
            // Toro's fallback, the mean: above p_min as both p_K are.
            0.5 * (l.p + r.p)
        } else {
            // Above p_min since the side of the smaller p_inf has p_K > p_min.
            p_min + 0.5 * (l.p.max(r.p) - p_min)
        }
    }

    /// Solve the Riemann problem exactly.
    ///
    /// Errors on non-finite or non-positive densities, on `p + p_inf <= 0`
    /// on either side, on `gamma <= 1` or `p_inf < 0`, and on data that
    /// generate a vacuum: the root must lie above `p_min = -min(p_inf_L,
    /// p_inf_R)`, i.e. `f(p_min) < 0`. For ideal gases (`p_min = 0`) this is
    /// Toro's pressure positivity condition (2009, eq. 4.40),
    /// `2 c_L / (gamma_L - 1) + 2 c_R / (gamma_R - 1) > u_R - u_L`, which is
    /// also the condition for two stiffened gases of equal `p_inf`.
    pub fn solve(&self) -> Result<RiemannSolution, String> {
        let (ml, mr) = (self.left_material, self.right_material);
        ml.check("left")?;
        mr.check("right")?;
        check_state(&self.left, &ml, "left")?;
        check_state(&self.right, &mr, "right")?;
        let (l, r) = (self.left, self.right);
        let cl = ml.sound_speed(&l);
        let cr = mr.sound_speed(&r);
        let du = r.u - l.u;
        let p_min = self.p_min();
        // Generalised pressure positivity condition (Toro 2009, eq. 4.40).
        let (f_min, _) = self.total_pressure_function(p_min);
        if f_min >= 0.0 || f_min.is_nan() {
            let du_crit = 2.0 * cl / (ml.gamma - 1.0) + 2.0 * cr / (mr.gamma - 1.0);
            return Err(format!(
                "vacuum is generated: f(p_min = {p_min}) = {f_min} >= 0 \
                 (u_R - u_L = {du}, 2 c_L/(gamma_L - 1) + 2 c_R/(gamma_R - 1) = {du_crit})"
            ));
        }

        let mut p = self.initial_guess(cl, cr);
        // Smallest distance kept from p_min (Toro 2009, §4.3.1: a small
        // positive floor for the ideal gas).
        let floor = 1e-300_f64.max(1e-16 * (l.p + ml.p_inf).min(r.p + mr.p_inf));
        let p_floor = p_min + floor;

        // Newton-Raphson on f(p) = 0 (Toro 2009, eq. 4.44). f is monotone
        // increasing and concave, so after at most one step the iterates
        // approach the root monotonically from below; iterates below p_min
        // are clamped to a small floor above it (Toro 2009, §4.3.1). A
        // bracket is kept and bisection takes over if a step ever leaves it.
        let (mut lo, mut hi) = (p_min, f64::INFINITY);
        let mut iterations = 0;
        let mut converged = false;
        while iterations < MAX_ITERATIONS {
            iterations += 1;
            let (f, df) = self.total_pressure_function(p);
            if f == 0.0 {
                converged = true;
                break;
            }
            if f < 0.0 {
                lo = lo.max(p);
            } else {
                hi = hi.min(p);
            }
            let mut p_new = p - f / df;
            if !p_new.is_finite() || p_new < lo || p_new > hi {
                p_new = if hi.is_finite() {
                    0.5 * (lo + hi)
                } else {
                    p_min + 2.0 * (p - p_min).max(floor)
                };
            }
            let p_new = p_new.max(p_floor);
            // Relative change of the shifted pressure (of p itself for ideal gases).
            let change = 2.0 * (p_new - p).abs() / ((p_new - p_min) + (p - p_min));
            p = p_new;
            if change < PRESSURE_TOLERANCE {
                converged = true;
                break;
            }
        }
        if !converged {
            return Err(format!(
                "Newton iteration for p* did not converge in {MAX_ITERATIONS} iterations"
            ));
        }
        let p_star = p;
        let (fl, _) = Self::pressure_function(p_star, &l, &ml);
        let (fr, _) = Self::pressure_function(p_star, &r, &mr);
        // Star velocity (Toro 2009, eq. 4.9).
        let u_star = 0.5 * (l.u + r.u) + 0.5 * (fr - fl);

        let (rho_star_left, left_wave) = star_side(&l, &ml, cl, p_star, u_star, -1.0);
        let (rho_star_right, right_wave) = star_side(&r, &mr, cr, p_star, u_star, 1.0);

        Ok(RiemannSolution {
            left: l,
            right: r,
            left_material: ml,
            right_material: mr,
            p_star,
            u_star,
            rho_star_left,
            rho_star_right,
            left_wave,
            right_wave,
            iterations,
        })
    }
}

/// Star density and wave of one side (`sign = -1` left, `+1` right), with the
/// side's pressures shifted by its `p_inf`.
///
/// Shock: density from the Hugoniot (Toro 2009, eqs. 4.50 / 4.57), speed
/// (eqs. 4.52 / 4.59). Rarefaction: isentropic density (eqs. 4.53 / 4.60),
/// `c*` (eqs. 4.54 / 4.61), head and tail speeds (eqs. 4.55 / 4.62).
fn star_side(
    s: &Primitive,
    m: &StiffGas,
    c: f64,
    p_star: f64,
    u_star: f64,
    sign: f64,
) -> (f64, Wave) {
    let g = m.gamma;
    let ratio = (p_star + m.p_inf) / (s.p + m.p_inf);
    if p_star > s.p {
        let gm = (g - 1.0) / (g + 1.0);
        let rho = s.rho * (ratio + gm) / (gm * ratio + 1.0);
        let speed = s.u + sign * c * ((g + 1.0) / (2.0 * g) * ratio + (g - 1.0) / (2.0 * g)).sqrt();
        (rho, Wave::Shock { speed })
    } else {
        let z = (g - 1.0) / (2.0 * g);
        let rho = s.rho * ratio.powf(1.0 / g);
        let c_star = c * ratio.powf(z);
        (
            rho,
            Wave::Rarefaction {
                head: s.u + sign * c,
                tail: u_star + sign * c_star,
            },
        )
    }
}

impl RiemannSolution {
    /// Pressure in the star region (continuous across the contact).
    pub fn p_star(&self) -> f64 {
        self.p_star
    }

    /// Velocity of the contact (and of the fluid) in the star region.
    pub fn u_star(&self) -> f64 {
        self.u_star
    }

    /// Density between the left wave and the contact.
    pub fn rho_star_left(&self) -> f64 {
        self.rho_star_left
    }

    /// Density between the contact and the right wave.
    pub fn rho_star_right(&self) -> f64 {
        self.rho_star_right
    }

    /// Left-facing wave (shock or rarefaction).
    pub fn left_wave(&self) -> Wave {
        self.left_wave
    }

    /// Right-facing wave (shock or rarefaction).
    pub fn right_wave(&self) -> Wave {
        self.right_wave
    }

    /// The gamma of the left material: the common gamma of a problem built
    /// with [`RiemannProblem::new`] (one ideal gas). For two materials use
    /// [`RiemannSolution::gamma_left`] / [`RiemannSolution::gamma_right`].
    pub fn gamma(&self) -> f64 {
        self.left_material.gamma
    }

    /// Gamma of the material left of the contact.
    pub fn gamma_left(&self) -> f64 {
        self.left_material.gamma
    }

    /// Gamma of the material right of the contact.
    pub fn gamma_right(&self) -> f64 {
        self.right_material.gamma
    }

    /// `p_inf` of the material left of the contact.
    pub fn p_inf_left(&self) -> f64 {
        self.left_material.p_inf
    }

    /// `p_inf` of the material right of the contact.
    pub fn p_inf_right(&self) -> f64 {
        self.right_material.p_inf
    }

    /// Material left of the contact.
    pub fn left_material(&self) -> StiffGas {
        self.left_material
    }

    /// Material right of the contact.
    pub fn right_material(&self) -> StiffGas {
        self.right_material
    }

    /// Material on the ray `xi`: the left one for `xi <= u*` (the side
    /// [`RiemannSolution::sample`] takes on the contact itself), else the
    /// right one.
    pub fn material_at(&self, xi: f64) -> StiffGas {
        if xi <= self.u_star {
            self.left_material
        } else {
            self.right_material
        }
    }

    /// Specific internal energy of the state `s` sampled on the ray `xi`,
    /// `e = (p + gamma p_inf) / ((gamma - 1) rho)` with the material on that
    /// ray ([`RiemannSolution::material_at`]).
    pub fn internal_energy(&self, xi: f64, s: &Primitive) -> f64 {
        self.material_at(xi).internal_energy(s)
    }

    pub fn left_state(&self) -> Primitive {
        self.left
    }

    pub fn right_state(&self) -> Primitive {
        self.right
    }

    /// Newton iterations used for p*.
    pub fn iterations(&self) -> usize {
        self.iterations
    }

    /// Largest absolute signal speed of the pattern (useful to size a domain).
    pub fn max_signal_speed(&self) -> f64 {
        self.left_wave
            .min_speed()
            .abs()
            .max(self.right_wave.max_speed().abs())
            .max(self.u_star.abs())
    }

    /// State on the ray `xi = (x - x0) / t` (Toro 2009, §4.5).
    pub fn sample(&self, xi: f64) -> Primitive {
        if xi <= self.u_star {
            let star = Primitive::new(self.rho_star_left, self.u_star, self.p_star);
            let l = self.left;
            match self.left_wave {
                Wave::Shock { speed } => {
                    if xi <= speed {
                        l
                    } else {
                        star
                    }
                }
                Wave::Rarefaction { head, tail } => {
                    if xi <= head {
                        l
                    } else if xi >= tail {
                        star
                    } else {
                        // Inside the left fan (Toro 2009, eq. 4.56), with
                        // p + p_inf on the ideal-gas isentrope.
                        let m = self.left_material;
                        let g = m.gamma;
                        let cl = m.sound_speed(&l);
                        let base = 2.0 / (g + 1.0) + (g - 1.0) / ((g + 1.0) * cl) * (l.u - xi);
                        Primitive::new(
                            l.rho * base.powf(2.0 / (g - 1.0)),
                            2.0 / (g + 1.0) * (cl + 0.5 * (g - 1.0) * l.u + xi),
                            (l.p + m.p_inf) * base.powf(2.0 * g / (g - 1.0)) - m.p_inf,
                        )
                    }
                }
            }
        } else {
            let star = Primitive::new(self.rho_star_right, self.u_star, self.p_star);
            let r = self.right;
            match self.right_wave {
                Wave::Shock { speed } => {
                    if xi >= speed {
                        r
                    } else {
                        star
                    }
                }
                Wave::Rarefaction { head, tail } => {
                    if xi >= head {
                        r
                    } else if xi <= tail {
                        star
                    } else {
                        // Inside the right fan (Toro 2009, eq. 4.63), with
                        // p + p_inf on the ideal-gas isentrope.
                        let m = self.right_material;
                        let g = m.gamma;
                        let cr = m.sound_speed(&r);
                        let base = 2.0 / (g + 1.0) - (g - 1.0) / ((g + 1.0) * cr) * (r.u - xi);
                        Primitive::new(
                            r.rho * base.powf(2.0 / (g - 1.0)),
                            2.0 / (g + 1.0) * (-cr + 0.5 * (g - 1.0) * r.u + xi),
                            (r.p + m.p_inf) * base.powf(2.0 * g / (g - 1.0)) - m.p_inf,
                        )
                    }
                }
            }
        }
    }
}

/// Profile at position `x` and time `t` for a diaphragm at `x0`.
///
/// For `t <= 0` the initial data are returned (`left` for `x < x0`, `right`
/// for `x >= x0`).
pub fn sample_at(sol: &RiemannSolution, x: f64, x0: f64, t: f64) -> Primitive {
    if t <= 0.0 {
        if x < x0 {
            sol.left
        } else {
            sol.right
        }
    } else {
        sol.sample((x - x0) / t)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn prim(rho: f64, u: f64, p: f64) -> Primitive {
        Primitive::new(rho, u, p)
    }

    /// Toro (2009) Table 4.1: the five tests of §4.3.3, gamma = 1.4.
    fn toro_tests() -> [(RiemannProblem, [f64; 4]); 5] {
        let g = 1.4;
        [
            (
                RiemannProblem::new(prim(1.0, 0.0, 1.0), prim(0.125, 0.0, 0.1), g),
                // Toro (2009) Table 4.2: p*, u*, rho*L, rho*R.
                [0.30313, 0.92745, 0.42632, 0.26557],
            ),
            (
                RiemannProblem::new(prim(1.0, -2.0, 0.4), prim(1.0, 2.0, 0.4), g),
                [0.00189, 0.00000, 0.02185, 0.02185],
            ),
            (
                RiemannProblem::new(prim(1.0, 0.0, 1000.0), prim(1.0, 0.0, 0.01), g),
                [460.894, 19.5975, 0.57506, 5.99924],
            ),
            (
                RiemannProblem::new(prim(1.0, 0.0, 0.01), prim(1.0, 0.0, 100.0), g),
                [46.0950, -6.19633, 5.99242, 0.57511],
            ),
            (
                RiemannProblem::new(
                    prim(5.99924, 19.5975, 460.894),
                    prim(5.99242, -6.19633, 46.0950),
                    g,
                ),
                [1691.64, 8.68975, 14.2823, 31.0426],
            ),
        ]
    }

    #[test]
    fn toro_table_4_2() {
        // Decimals printed in Toro's Table 4.2; the tolerance is half a unit
        // in the last printed digit.
        let decimals: [[i32; 4]; 5] = [
            [5, 5, 5, 5],
            [5, 5, 5, 5],
            [3, 4, 5, 5],
            [4, 5, 5, 5],
            [2, 5, 4, 4],
        ];
        for (k, (prob, expected)) in toro_tests().iter().enumerate() {
            let sol = prob.solve().unwrap();
            let got = [
                sol.p_star(),
                sol.u_star(),
                sol.rho_star_left(),
                sol.rho_star_right(),
            ];
            for i in 0..4 {
                let mut tol = 0.5 * 10f64.powi(-decimals[k][i]);
                if k == 4 && i < 2 {
                    // Toro's p* = 1691.64 and u* = 8.68975 for test 5 are
                    // off by 4e-6 and 3e-6 relative: an independent bisection
                    // of the Hugoniot relations gives 1691.64696 and 8.689774.
                    // Check those two to 1e-5 relative instead.
                    tol = 1e-5 * expected[i].abs();
                }
                assert!(
                    (got[i] - expected[i]).abs() <= tol * 1.0000001,
                    "test {}: quantity {i}: got {} expected {} (tol {tol})",
                    k + 1,
                    got[i],
                    expected[i]
                );
            }
        }
    }

    #[test]
    fn sod_star_state() {
        let sol = RiemannProblem::new(prim(1.0, 0.0, 1.0), prim(0.125, 0.0, 0.1), 1.4)
            .solve()
            .unwrap();
        assert!((sol.p_star() - 0.30313).abs() < 5e-6);
        assert!((sol.u_star() - 0.92745).abs() < 5e-6);
        assert!(sol.iterations() <= 8, "{} iterations", sol.iterations());
        assert!(!sol.left_wave().is_shock());
        assert!(sol.right_wave().is_shock());
    }

    #[test]
    fn wave_types_of_toro_tests() {
        // Test 1: rarefaction + shock; 2: two rarefactions; 3: rarefaction +
        // shock; 4: shock + rarefaction; 5: two shocks.
        let expected = [
            (false, true),
            (false, false),
            (false, true),
            (true, false),
            (true, true),
        ];
        for ((prob, _), (ls, rs)) in toro_tests().iter().zip(expected) {
            let sol = prob.solve().unwrap();
            assert_eq!(sol.left_wave().is_shock(), ls);
            assert_eq!(sol.right_wave().is_shock(), rs);
        }
    }

    /// Midpoint-rule integral of the conserved variables of the sampled
    /// solution over [-x_max, x_max] at time t.
    fn integrate_conserved(sol: &RiemannSolution, x_max: f64, t: f64, n: usize) -> [f64; 3] {
        let g = sol.gamma();
        let dx = 2.0 * x_max / n as f64;
        let mut sum = [0.0; 3];
        for i in 0..n {
            let x = -x_max + (i as f64 + 0.5) * dx;
            let u = sample_at(sol, x, 0.0, t).conserved(g);
            for k in 0..3 {
                sum[k] += u[k] * dx;
            }
        }
        sum
    }

    #[test]
    fn conservation_against_flux_balance() {
        // d/dt int U dx = F(U_L) - F(U_R) as long as no wave has reached the
        // ends of the interval. This uses only the sampled profile and the
        // initial data, not the solver's internal star values.
        let liu = RiemannProblem::new(prim(1.0, 0.0, 1.0), prim(0.25, 0.0, 0.1795), 1.4);
        let mut problems: Vec<RiemannProblem> = toro_tests().iter().map(|(p, _)| *p).collect();
        problems.push(liu);
        for (k, prob) in problems.iter().enumerate() {
            let sol = prob.solve().unwrap();
            let g = prob.left_material.gamma;
            let x_max = 1.5 * sol.max_signal_speed() + 1.0;
            let t = 1.0;
            let n = 2_000_000;
            let got = integrate_conserved(&sol, x_max, t, n);
            let ul = prob.left.conserved(g);
            let ur = prob.right.conserved(g);
            let fl = prob.left.flux(g);
            let fr = prob.right.flux(g);
            for i in 0..3 {
                let initial = x_max * (ul[i] + ur[i]);
                let expected = initial + t * (fl[i] - fr[i]);
                let scale = x_max * (ul[i].abs() + ur[i].abs()) + fl[i].abs() + fr[i].abs();
                let rel = (got[i] - expected).abs() / scale;
                assert!(
                    rel < 2e-5,
                    "problem {k} component {i}: integral {} expected {expected} (rel {rel:e})",
                    got[i]
                );
            }
        }
    }

    #[test]
    fn mirror_symmetry() {
        for (prob, _) in toro_tests() {
            let a = prob.solve().unwrap();
            let b = prob.mirrored().solve().unwrap();
            let rel = |x: f64, y: f64| (x - y).abs() / (x.abs() + y.abs() + 1e-300);
            assert!(rel(a.p_star(), b.p_star()) < 1e-12);
            assert!((a.u_star() + b.u_star()).abs() < 1e-12 * (1.0 + a.u_star().abs()));
            assert!(rel(a.rho_star_left(), b.rho_star_right()) < 1e-12);
            assert!(rel(a.rho_star_right(), b.rho_star_left()) < 1e-12);
            let smax = a.max_signal_speed();
            for i in 0..=200 {
                let xi = -1.2 * smax + 2.4 * smax * i as f64 / 200.0;
                // Skip rays that sit exactly on a discontinuity.
                let s = a.sample(xi);
                let m = b.sample(-xi);
                let scale_u = 1.0 + s.u.abs();
                if (xi - a.u_star()).abs() < 1e-9 {
                    continue;
                }
                assert!(rel(s.rho, m.rho) < 1e-10, "xi {xi}: {s:?} vs {m:?}");
                assert!(
                    (s.u + m.u).abs() < 1e-10 * scale_u,
                    "xi {xi}: {s:?} vs {m:?}"
                );
                assert!(rel(s.p, m.p) < 1e-10, "xi {xi}: {s:?} vs {m:?}");
            }
        }
    }

    #[test]
    fn fan_is_continuous_and_isentropic() {
        // At the fan edges the fan formulae must meet the neighbouring states,
        // and inside the fan p / rho^gamma and the Riemann invariant of the
        // crossing family are constant.
        for (prob, _) in toro_tests() {
            let sol = prob.solve().unwrap();
            let g = prob.left_material.gamma;
            if let Wave::Rarefaction { head, tail } = sol.left_wave() {
                let l = prob.left;
                let eps = 1e-9 * (1.0 + head.abs() + tail.abs());
                let at_head = sol.sample(head + eps);
                let at_tail = sol.sample(tail - eps);
                assert!((at_head.p - l.p).abs() < 1e-6 * l.p);
                assert!((at_tail.p - sol.p_star()).abs() < 1e-6 * l.p);
                let jl = l.u + 2.0 * l.sound_speed(g) / (g - 1.0);
                let sl = l.p / l.rho.powf(g);
                for i in 1..50 {
                    let xi = head + (tail - head) * i as f64 / 50.0;
                    let s = sol.sample(xi);
                    let j = s.u + 2.0 * s.sound_speed(g) / (g - 1.0);
                    assert!((j - jl).abs() < 1e-10 * jl.abs().max(1.0));
                    assert!(((s.p / s.rho.powf(g)) - sl).abs() < 1e-10 * sl);
                    // Characteristic condition xi = u - c inside a left fan.
                    assert!((s.u - s.sound_speed(g) - xi).abs() < 1e-10 * (1.0 + xi.abs()));
                }
            }
            if let Wave::Rarefaction { head, tail } = sol.right_wave() {
                let r = prob.right;
                let jr = r.u - 2.0 * r.sound_speed(g) / (g - 1.0);
                let sr = r.p / r.rho.powf(g);
                for i in 1..50 {
                    let xi = tail + (head - tail) * i as f64 / 50.0;
                    let s = sol.sample(xi);
                    let j = s.u - 2.0 * s.sound_speed(g) / (g - 1.0);
                    assert!((j - jr).abs() < 1e-10 * jr.abs().max(1.0));
                    assert!(((s.p / s.rho.powf(g)) - sr).abs() < 1e-10 * sr);
                    assert!((s.u + s.sound_speed(g) - xi).abs() < 1e-10 * (1.0 + xi.abs()));
                }
            }
        }
    }

    #[test]
    fn liu_liu_shock_tube() {
        // Liu & Liu SPH book shock tube: rho 1 / 0.25, p 1 / 0.1795, u = 0.
        let prob = RiemannProblem::new(prim(1.0, 0.0, 1.0), prim(0.25, 0.0, 0.1795), 1.4);
        let sol = prob.solve().unwrap();
        let (p, u) = (sol.p_star(), sol.u_star());
        assert!(p > 0.1795 && p < 1.0, "p* = {p}");
        assert!(u > 0.0);
        // Rarefaction to the left, shock to the right, contact in between.
        let Wave::Rarefaction { head, tail } = sol.left_wave() else {
            panic!("expected a left rarefaction");
        };
        let Wave::Shock { speed } = sol.right_wave() else {
            panic!("expected a right shock");
        };
        assert!(
            head < tail && tail < u && u < speed,
            "{head} {tail} {u} {speed}"
        );
        assert!((head + (1.4f64).sqrt()).abs() < 1e-14);
        // Density rises through the shock and drops through the rarefaction.
        assert!(sol.rho_star_right() > 0.25 && sol.rho_star_left() < 1.0);
        // The Rankine-Hugoniot mass condition across the right shock.
        let m_flux_ahead = 0.25 * (0.0 - speed);
        let m_flux_behind = sol.rho_star_right() * (u - speed);
        assert!((m_flux_ahead - m_flux_behind).abs() < 1e-12);
    }

    #[test]
    fn rejects_vacuum_and_bad_input() {
        let vac = RiemannProblem::new(prim(1.0, -10.0, 0.4), prim(1.0, 10.0, 0.4), 1.4);
        assert!(vac.solve().is_err());
        let bad = RiemannProblem::new(prim(-1.0, 0.0, 1.0), prim(1.0, 0.0, 1.0), 1.4);
        assert!(bad.solve().is_err());
        let bad_p = RiemannProblem::new(prim(1.0, 0.0, 0.0), prim(1.0, 0.0, 1.0), 1.4);
        assert!(bad_p.solve().is_err());
        let bad_g = RiemannProblem::new(prim(1.0, 0.0, 1.0), prim(1.0, 0.0, 1.0), 1.0);
        assert!(bad_g.solve().is_err());
        let nan = RiemannProblem::new(prim(1.0, f64::NAN, 1.0), prim(1.0, 0.0, 1.0), 1.4);
        assert!(nan.solve().is_err());
    }

    #[test]
    fn uniform_state_is_trivial() {
        let s = prim(1.3, 0.7, 2.1);
        let sol = RiemannProblem::new(s, s, 1.4).solve().unwrap();
        assert!((sol.p_star() - 2.1).abs() < 1e-12);
        assert!((sol.u_star() - 0.7).abs() < 1e-12);
        for xi in [-5.0, -1.0, 0.0, 0.7, 1.0, 5.0] {
            let q = sol.sample(xi);
            assert!((q.rho - 1.3).abs() < 1e-12 && (q.u - 0.7).abs() < 1e-12);
        }
    }

    #[test]
    fn sample_at_maps_position_and_time() {
        let sol = RiemannProblem::new(prim(1.0, 0.0, 1.0), prim(0.125, 0.0, 0.1), 1.4)
            .solve()
            .unwrap();
        let x0 = 0.5;
        let t = 0.2;
        for x in [0.0, 0.3, 0.5, 0.6, 0.7, 0.9, 1.0] {
            assert_eq!(sample_at(&sol, x, x0, t), sol.sample((x - x0) / t));
        }
        assert_eq!(sample_at(&sol, 0.4, x0, 0.0), prim(1.0, 0.0, 1.0));
        assert_eq!(sample_at(&sol, 0.6, x0, 0.0), prim(0.125, 0.0, 0.1));
    }

    // ---- Two materials (stiffened gases, Saurel & Abgrall 1999) ----

    /// Water after Saurel & Abgrall (1999): gamma 4.4, p_inf 6e8 Pa.
    fn water() -> StiffGas {
        StiffGas::new(4.4, 6e8)
    }

    fn air() -> StiffGas {
        StiffGas::ideal(1.4)
    }

    /// Water at 1e9 Pa (left) against air at 1e5 Pa of density `rho_air` (right),
    /// both at rest (docs/verification.md).
    fn water_air(rho_air: f64) -> RiemannProblem {
        RiemannProblem::two_materials(
            prim(1000.0, 0.0, 1e9),
            water(),
            prim(rho_air, 0.0, 1e5),
            air(),
        )
    }

    /// Two-material problems, left wave + right wave: water rarefaction + air
    /// shock (twice); air rarefaction + water shock (compressed air driving into
    /// water); two shocks (collision); two rarefactions; two waters of different
    /// fits, rarefaction + shock, and pulled apart into tension (p* < 0, two
    /// rarefactions).
    fn two_material_problems() -> Vec<RiemannProblem> {
        vec![
            water_air(50.0),
            water_air(1.0),
            RiemannProblem::two_materials(
                prim(50.0, 0.0, 1e8),
                air(),
                prim(1000.0, 0.0, 1e5),
                water(),
            ),
            RiemannProblem::two_materials(
                prim(1000.0, 100.0, 1e5),
                water(),
                prim(1.2, -300.0, 1e5),
                air(),
            ),
            RiemannProblem::two_materials(
                prim(1000.0, -20.0, 1e5),
                water(),
                prim(1.2, 50.0, 1e5),
                air(),
            ),
            RiemannProblem::two_materials(
                prim(1000.0, 0.0, 2e8),
                water(),
                prim(1050.0, 10.0, 1e5),
                StiffGas::new(7.15, 3e8),
            ),
            RiemannProblem::two_materials(
                prim(1000.0, -10.0, 1e5),
                water(),
                prim(1000.0, 10.0, 1e5),
                StiffGas::new(7.15, 3e8),
            ),
        ]
    }

    /// The former ideal-gas solver (one gamma, Toro 2009 ch. 4, eqs. 4.5-4.62),
    /// kept here as the reference the general solver must reproduce:
    /// `[p*, u*, rho*L, rho*R, left wave min speed, left max, right min, right max]`.
    fn ideal_gas_reference(l: Primitive, r: Primitive, g: f64) -> [f64; 8] {
        let cl = l.sound_speed(g);
        let cr = r.sound_speed(g);
        let f = |p: f64, s: &Primitive, c: f64| -> (f64, f64) {
            if p > s.p {
                let a = 2.0 / ((g + 1.0) * s.rho);
                let b = (g - 1.0) / (g + 1.0) * s.p;
                let q = (a / (p + b)).sqrt();
                ((p - s.p) * q, q * (1.0 - 0.5 * (p - s.p) / (b + p)))
            } else {
                let z = (g - 1.0) / (2.0 * g);
                (
                    2.0 * c / (g - 1.0) * ((p / s.p).powf(z) - 1.0),
                    1.0 / (s.rho * c) * (p / s.p).powf(-(g + 1.0) / (2.0 * g)),
                )
            }
        };
        let z = (g - 1.0) / (2.0 * g);
        let du = r.u - l.u;
        let mut p = ((cl + cr - 0.5 * (g - 1.0) * du) / (cl / l.p.powf(z) + cr / r.p.powf(z)))
            .powf(1.0 / z);
        for _ in 0..100 {
            let (fl, dfl) = f(p, &l, cl);
            let (fr, dfr) = f(p, &r, cr);
            let p_new = (p - (fl + fr + du) / (dfl + dfr)).max(1e-16 * l.p.min(r.p));
            let done = 2.0 * (p_new - p).abs() / (p_new + p) < 1e-14;
            p = p_new;
            if done {
                break;
            }
        }
        let u = 0.5 * (l.u + r.u) + 0.5 * (f(p, &r, cr).0 - f(p, &l, cl).0);
        let gm = (g - 1.0) / (g + 1.0);
        let side = |s: &Primitive, c: f64, sign: f64| -> (f64, f64, f64) {
            let ratio = p / s.p;
            if p > s.p {
                let speed = s.u + sign * c * ((g + 1.0) / (2.0 * g) * ratio + z).sqrt();
                (s.rho * (ratio + gm) / (gm * ratio + 1.0), speed, speed)
            } else {
                let (head, tail) = (s.u + sign * c, u + sign * c * ratio.powf(z));
                (s.rho * ratio.powf(1.0 / g), head.min(tail), head.max(tail))
            }
        };
        let (rl, l0, l1) = side(&l, cl, -1.0);
        let (rr, r0, r1) = side(&r, cr, 1.0);
        [p, u, rl, rr, l0, l1, r0, r1]
    }

    /// (a) With p_inf = 0 and one gamma the two-material solver is the ideal-gas
    /// solver: Toro's five tests, star values and wave speeds to 1e-12 relative, and
    /// the profile of `two_materials` equals that of `new`.
    #[test]
    fn zero_p_inf_reproduces_the_ideal_gas_solver() {
        for (k, (prob, _)) in toro_tests().iter().enumerate() {
            let g = prob.left_material.gamma;
            let reference = ideal_gas_reference(prob.left, prob.right, g);
            let two = RiemannProblem::two_materials(
                prob.left,
                StiffGas::new(g, 0.0),
                prob.right,
                StiffGas::new(g, 0.0),
            );
            let sol = two.solve().unwrap();
            let got = [
                sol.p_star(),
                sol.u_star(),
                sol.rho_star_left(),
                sol.rho_star_right(),
                sol.left_wave().min_speed(),
                sol.left_wave().max_speed(),
                sol.right_wave().min_speed(),
                sol.right_wave().max_speed(),
            ];
            // u* of Toro's test 2 is 0: compare it on the scale of the sound speed.
            let scale = [
                1.0,
                1.0 + prob.left.sound_speed(g),
                1.0,
                1.0,
                1.0,
                1.0,
                1.0,
                1.0,
            ];
            for i in 0..8 {
                let tol = 1e-12 * reference[i].abs().max(scale[i]);
                assert!(
                    (got[i] - reference[i]).abs() <= tol,
                    "test {}: quantity {i}: {} vs {}",
                    k + 1,
                    got[i],
                    reference[i]
                );
            }
            let one = prob.solve().unwrap();
            assert_eq!(one, sol);
        }
    }

    /// (b) The published reference values (docs/verification.md): water at 1e9 Pa
    /// against air at 1e5 Pa, to the digits given.
    #[test]
    fn water_against_air_reference_values() {
        for (rho_air, p_ref, u_ref) in [(50.0, 1.42e7, 483.0), (1.0, 4.80e5, 492.0)] {
            let sol = water_air(rho_air).solve().unwrap();
            let (p, u) = (sol.p_star(), sol.u_star());
            // Three significant digits: half a unit in the last one.
            assert!(
                (p - p_ref).abs() <= 0.005 * 10f64.powf(p_ref.log10().floor()),
                "air {rho_air} kg/m^3: p* = {p} Pa, expected {p_ref}"
            );
            assert!(
                (u - u_ref).abs() <= 0.5,
                "air {rho_air} kg/m^3: u* = {u} m/s, expected {u_ref}"
            );
            // Water expands (rarefaction), air is shocked.
            assert!(!sol.left_wave().is_shock() && sol.right_wave().is_shock());
            assert!(sol.iterations() <= 30, "{} iterations", sol.iterations());
            assert_eq!((sol.gamma_left(), sol.p_inf_left()), (4.4, 6e8));
            assert_eq!((sol.gamma_right(), sol.p_inf_right()), (1.4, 0.0));
            assert_eq!(sol.gamma(), 4.4);
        }
    }

    /// Rays just inside the waves of a solution, on both sides of each edge.
    fn eps_of(sol: &RiemannSolution) -> f64 {
        1e-9 * (1.0 + sol.max_signal_speed())
    }

    /// (c) Across each shock the sampled states satisfy the Rankine-Hugoniot
    /// conditions `F(U_b) - S U_b = F(U_a) - S U_a` (mass, momentum and energy
    /// fluxes equal in the shock frame) with `E = rho u^2 / 2 + rho e` and `e` of
    /// the stiffened gas; across a rarefaction `(p + p_inf) / rho^gamma` and the
    /// Riemann invariant `u +- 2 c / (gamma - 1)` are constant, `xi = u -+ c`, and
    /// the fan meets the neighbouring states.
    #[test]
    fn two_material_jump_conditions_and_fans() {
        let mut shocks = 0;
        let mut fans = 0;
        for (k, prob) in two_material_problems().iter().enumerate() {
            let sol = prob.solve().unwrap();
            let eps = eps_of(&sol);
            for (wave, m, sign, initial) in [
                (sol.left_wave(), prob.left_material, -1.0, prob.left),
                (sol.right_wave(), prob.right_material, 1.0, prob.right),
            ] {
                match wave {
                    Wave::Shock { speed } => {
                        shocks += 1;
                        let ahead = sol.sample(speed + sign * eps);
                        let behind = sol.sample(speed - sign * eps);
                        assert_eq!(ahead, initial, "problem {k}");
                        let (ua, ub) = (m.conserved(&ahead), m.conserved(&behind));
                        let (fa, fb) = (m.flux(&ahead), m.flux(&behind));
                        for i in 0..3 {
                            let ja = fa[i] - speed * ua[i];
                            let jb = fb[i] - speed * ub[i];
                            let scale = fa[i].abs()
                                + fb[i].abs()
                                + (speed * ua[i]).abs()
                                + (speed * ub[i]).abs();
                            assert!(
                                (ja - jb).abs() <= 1e-11 * scale,
                                "problem {k} sign {sign} component {i}: {ja} vs {jb}"
                            );
                        }
                    }
                    Wave::Rarefaction { head, tail } => {
                        fans += 1;
                        let g = m.gamma;
                        let pk = initial.p + m.p_inf;
                        // Fan edges meet the initial and the star states.
                        let at_head = sol.sample(head + sign * eps);
                        let in_head = sol.sample(head - sign * eps);
                        let at_tail = sol.sample(tail - sign * eps);
                        assert_eq!(at_head, initial);
                        assert!((in_head.p - initial.p).abs() < 1e-6 * pk);
                        assert!((at_tail.p - sol.p_star()).abs() < 1e-6 * pk);
                        let star_rho = if sign < 0.0 {
                            sol.rho_star_left()
                        } else {
                            sol.rho_star_right()
                        };
                        assert!((at_tail.rho - star_rho).abs() < 1e-6 * star_rho);
                        let j0 = initial.u - sign * 2.0 * m.sound_speed(&initial) / (g - 1.0);
                        let s0 = pk / initial.rho.powf(g);
                        for i in 1..50 {
                            let xi = head + (tail - head) * i as f64 / 50.0;
                            let s = sol.sample(xi);
                            let c = m.sound_speed(&s);
                            let j = s.u - sign * 2.0 * c / (g - 1.0);
                            let cscale = 1.0 + c + s.u.abs();
                            assert!((j - j0).abs() < 1e-10 * cscale, "problem {k}: {j} vs {j0}");
                            let sk = (s.p + m.p_inf) / s.rho.powf(g);
                            assert!((sk - s0).abs() < 1e-10 * s0, "problem {k}: {sk} vs {s0}");
                            assert!((s.u + sign * c - xi).abs() < 1e-10 * cscale);
                        }
                        // The star state is on the same isentrope.
                        let ss = (sol.p_star() + m.p_inf) / star_rho.powf(g);
                        assert!((ss - s0).abs() < 1e-10 * s0);
                    }
                }
            }
        }
        assert!(shocks >= 6 && fans >= 8, "{shocks} shocks, {fans} fans");
    }

    /// (d) The mirrored two-material problem gives the mirrored solution.
    #[test]
    fn two_material_mirror_symmetry() {
        let rel = |x: f64, y: f64| (x - y).abs() / (x.abs() + y.abs() + 1e-300);
        for prob in two_material_problems() {
            let a = prob.solve().unwrap();
            let b = prob.mirrored().solve().unwrap();
            assert_eq!(b.left_material(), a.right_material());
            assert!(rel(a.p_star(), b.p_star()) < 1e-12);
            let uscale = 1.0 + a.max_signal_speed();
            assert!((a.u_star() + b.u_star()).abs() < 1e-12 * uscale);
            assert!(rel(a.rho_star_left(), b.rho_star_right()) < 1e-12);
            assert!(rel(a.rho_star_right(), b.rho_star_left()) < 1e-12);
            let smax = a.max_signal_speed();
            for i in 0..=400 {
                let xi = -1.2 * smax + 2.4 * smax * i as f64 / 400.0;
                if (xi - a.u_star()).abs() < 1e-9 * uscale {
                    continue; // on the contact
                }
                let (s, m) = (a.sample(xi), b.sample(-xi));
                assert!(rel(s.rho, m.rho) < 1e-10, "xi {xi}: {s:?} vs {m:?}");
                assert!(
                    (s.u + m.u).abs() < 1e-10 * uscale,
                    "xi {xi}: {s:?} vs {m:?}"
                );
                assert!(
                    (s.p - m.p).abs() < 1e-10 * (s.p.abs() + a.p_inf_left() + a.p_inf_right()),
                    "xi {xi}: {s:?} vs {m:?}"
                );
                assert_eq!(a.material_at(xi), b.material_at(-xi));
            }
        }
    }

    /// (e) Mechanical equilibrium at the contact: pressure and velocity are
    /// continuous, the star velocities reached from each side through its own
    /// pressure function (`u*_L = u_L - f_L(p*)`, `u*_R = u_R + f_R(p*)`, Toro 2009
    /// eq. 4.9) agree, and the materials change there.
    #[test]
    fn contact_is_in_pressure_and_velocity_equilibrium() {
        for (k, prob) in two_material_problems().iter().enumerate() {
            let sol = prob.solve().unwrap();
            let eps = eps_of(&sol);
            let (a, b) = (
                sol.sample(sol.u_star() - eps),
                sol.sample(sol.u_star() + eps),
            );
            assert_eq!((a.p, a.u), (b.p, b.u), "problem {k}");
            assert_eq!((a.rho, b.rho), (sol.rho_star_left(), sol.rho_star_right()));
            let p = sol.p_star();
            let (fl, _) = RiemannProblem::pressure_function(p, &prob.left, &prob.left_material);
            let (fr, _) = RiemannProblem::pressure_function(p, &prob.right, &prob.right_material);
            let (ul, ur) = (prob.left.u - fl, prob.right.u + fr);
            let scale = 1.0 + sol.max_signal_speed();
            assert!((ul - ur).abs() < 1e-10 * scale, "problem {k}: {ul} vs {ur}");
            assert!((ul - sol.u_star()).abs() < 1e-10 * scale);
            assert_eq!(sol.material_at(sol.u_star() - eps), prob.left_material);
            assert_eq!(sol.material_at(sol.u_star() + eps), prob.right_material);
            if k == 6 {
                assert!(p < 0.0, "water pulled apart: p* = {p} Pa");
            }
            // Both star states have a positive shifted pressure and sound speed.
            assert!(p + prob.left_material.p_inf > 0.0 && p + prob.right_material.p_inf > 0.0);
        }
    }

    /// The conserved integrals of the sampled two-material profile, each ray with
    /// its own material's energy, against the flux balance of the initial data
    /// (as `conservation_against_flux_balance` does for one gas).
    #[test]
    fn two_material_conservation_against_flux_balance() {
        for (k, prob) in two_material_problems().iter().enumerate() {
            let sol = prob.solve().unwrap();
            let x_max = 1.5 * sol.max_signal_speed();
            let (t, n) = (1.0, 400_000);
            let dx = 2.0 * x_max / n as f64;
            let mut got = [0.0; 3];
            for i in 0..n {
                let xi = -x_max + (i as f64 + 0.5) * dx;
                let s = sol.sample(xi);
                let u = sol.material_at(xi).conserved(&s);
                for c in 0..3 {
                    got[c] += u[c] * dx;
                }
            }
            let (ml, mr) = (prob.left_material, prob.right_material);
            let (ul, ur) = (ml.conserved(&prob.left), mr.conserved(&prob.right));
            let (fl, fr) = (ml.flux(&prob.left), mr.flux(&prob.right));
            for c in 0..3 {
                let expected = x_max * (ul[c] + ur[c]) + t * (fl[c] - fr[c]);
                let scale = x_max * (ul[c].abs() + ur[c].abs()) + fl[c].abs() + fr[c].abs();
                let rel = (got[c] - expected).abs() / scale;
                assert!(
                    rel < 2e-5,
                    "problem {k} component {c}: {} vs {expected}",
                    got[c]
                );
            }
        }
    }

    /// The energy accessor inverts the stiffened-gas EOS on each side.
    #[test]
    fn internal_energy_of_sampled_states() {
        let sol = water_air(50.0).solve().unwrap();
        let smax = sol.max_signal_speed();
        for i in 0..=100 {
            let xi = -1.1 * smax + 2.2 * smax * i as f64 / 100.0;
            let s = sol.sample(xi);
            let m = sol.material_at(xi);
            let e = sol.internal_energy(xi, &s);
            let p = (m.gamma - 1.0) * s.rho * e - m.gamma * m.p_inf;
            assert!((p - s.p).abs() < 1e-12 * (s.p.abs() + m.gamma * m.p_inf));
        }
        // Undisturbed water: e = (p + gamma p_inf) / ((gamma - 1) rho).
        let w = sol.sample(-1.1 * smax);
        let e = sol.internal_energy(-1.1 * smax, &w);
        assert!((e - (1e9 + 4.4 * 6e8) / (3.4 * 1000.0)).abs() < 1e-9 * e);
    }

    #[test]
    fn two_material_rejects_vacuum_and_bad_input() {
        let ok = |l: Primitive, ml: StiffGas, r: Primitive, mr: StiffGas| {
            RiemannProblem::two_materials(l, ml, r, mr).solve()
        };
        // Water and air pulled apart faster than the waves can follow.
        assert!(ok(prim(1000.0, -1e4, 1e5), water(), prim(1.0, 1e4, 1e5), air()).is_err());
        // p + p_inf <= 0 is not a state; water in moderate tension is.
        assert!(ok(prim(1000.0, 0.0, -7e8), water(), prim(1.0, 0.0, 1e5), air()).is_err());
        let t = ok(
            prim(1000.0, 0.0, -1e8),
            water(),
            prim(1000.0, 0.0, 1e5),
            water(),
        )
        .unwrap();
        assert!(t.p_star() > -1e8 && t.p_star() < 1e5);
        // Bad materials.
        let bad_g = StiffGas::new(1.0, 6e8);
        assert!(ok(prim(1000.0, 0.0, 1e5), bad_g, prim(1.0, 0.0, 1e5), air()).is_err());
        let bad_pi = StiffGas::new(4.4, -1.0);
        assert!(ok(prim(1000.0, 0.0, 1e5), bad_pi, prim(1.0, 0.0, 1e5), air()).is_err());
    }
}
