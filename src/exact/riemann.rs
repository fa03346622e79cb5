//! Exact Riemann solver for the one-dimensional Euler equations of an ideal
//! gas, `p = (gamma - 1) rho e`.
//!
//! The star-region pressure is the root of the pressure function of Toro
//! (2009), *Riemann Solvers and Numerical Methods for Fluid Dynamics*, 3rd
//! ed., ch. 4, found by Newton-Raphson iteration (§4.3); the complete wave
//! pattern (shocks or rarefactions on either side, including the interior
//! of a centred fan) is then sampled along rays `xi = (x - x0) / t` (§4.4,
//! §4.5).
//!
//! Conventions: `Primitive` holds density, velocity and pressure; `left` is
//! the state at `x < x0`, `right` the state at `x > x0` at `t = 0`. Both
//! states must have positive density and pressure. Initial data that would
//! generate a vacuum (Toro's pressure positivity condition fails) are
//! rejected with an error, not solved.

/// Primitive state of an ideal gas: density, velocity, pressure.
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

    /// Ideal-gas sound speed `c = sqrt(gamma p / rho)` (Toro 2009, ch. 1).
    pub fn sound_speed(&self, gamma: f64) -> f64 {
        (gamma * self.p / self.rho).sqrt()
    }

    /// Conserved variables `(rho, rho u, E)` with
    /// `E = rho u^2 / 2 + p / (gamma - 1)` (Toro 2009, §3.1).
    pub fn conserved(&self, gamma: f64) -> [f64; 3] {
        [
            self.rho,
            self.rho * self.u,
            0.5 * self.rho * self.u * self.u + self.p / (gamma - 1.0),
        ]
    }

    /// Physical flux `(rho u, rho u^2 + p, u (E + p))` of the 1D Euler
    /// equations (Toro 2009, §3.1).
    pub fn flux(&self, gamma: f64) -> [f64; 3] {
        let e = self.conserved(gamma)[2];
        [
            self.rho * self.u,
            self.rho * self.u * self.u + self.p,
            self.u * (e + self.p),
        ]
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

/// Riemann problem: piecewise constant data separated at a diaphragm.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RiemannProblem {
    pub left: Primitive,
    pub right: Primitive,
    pub gamma: f64,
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
    gamma: f64,
    p_star: f64,
    u_star: f64,
    rho_star_left: f64,
    rho_star_right: f64,
    left_wave: Wave,
    right_wave: Wave,
    iterations: usize,
}

/// Relative change of `p` at which the Newton iteration stops.
const PRESSURE_TOLERANCE: f64 = 1e-14;
const MAX_ITERATIONS: usize = 200;

fn check_state(s: &Primitive, side: &str) -> Result<(), String> {
    if !(s.rho.is_finite() && s.u.is_finite() && s.p.is_finite()) {
        return Err(format!("{side} state is not finite: {s:?}"));
    }
    if s.rho <= 0.0 || s.p <= 0.0 {
        return Err(format!(
            "{side} state needs rho > 0 and p > 0 (vacuum data are not supported): {s:?}"
        ));
    }
    Ok(())
}

impl RiemannProblem {
    pub fn new(left: Primitive, right: Primitive, gamma: f64) -> Self {
        Self { left, right, gamma }
    }

    /// The problem seen in a mirror `x -> -x`: left and right swap and
    /// velocities change sign.
    pub fn mirrored(&self) -> Self {
        Self {
            left: self.right.mirrored(),
            right: self.left.mirrored(),
            gamma: self.gamma,
        }
    }

    /// Pressure function of one side and its derivative with respect to p.
    ///
    /// Shock branch (p > p_K): `f_K = (p - p_K) sqrt(A_K / (p + B_K))`,
    /// `A_K = 2 / ((gamma + 1) rho_K)`, `B_K = (gamma - 1) p_K / (gamma + 1)`
    /// (Toro 2009, eqs. 4.6-4.8). Rarefaction branch (p <= p_K):
    /// `f_K = 2 c_K / (gamma - 1) ((p / p_K)^((gamma - 1) / (2 gamma)) - 1)`
    /// (same equations). Derivatives: Toro (2009) eq. 4.37.
    fn pressure_function(&self, p: f64, s: &Primitive) -> (f64, f64) {
        let g = self.gamma;
        let c = s.sound_speed(g);
        if p > s.p {
            let a = 2.0 / ((g + 1.0) * s.rho);
            let b = (g - 1.0) / (g + 1.0) * s.p;
            let q = (a / (p + b)).sqrt();
            let f = (p - s.p) * q;
            let df = q * (1.0 - 0.5 * (p - s.p) / (b + p));
            (f, df)
        } else {
            let z = (g - 1.0) / (2.0 * g);
            let ratio = p / s.p;
            let f = 2.0 * c / (g - 1.0) * (ratio.powf(z) - 1.0);
            let df = 1.0 / (s.rho * c) * ratio.powf(-(g + 1.0) / (2.0 * g));
            (f, df)
        }
    }

    /// `f(p) = f_L(p) + f_R(p) + (u_R - u_L)` (Toro 2009, eq. 4.5) and its
    /// derivative.
    fn total_pressure_function(&self, p: f64) -> (f64, f64) {
        let (fl, dfl) = self.pressure_function(p, &self.left);
        let (fr, dfr) = self.pressure_function(p, &self.right);
        (fl + fr + (self.right.u - self.left.u), dfl + dfr)
    }

    /// Solve the Riemann problem exactly.
    ///
    /// Errors on non-finite or non-positive densities / pressures, on
    /// `gamma <= 1`, and on data that generate a vacuum (Toro 2009, eq.
    /// 4.40: a vacuum forms when `2 (c_L + c_R) / (gamma - 1) <= u_R - u_L`).
    pub fn solve(&self) -> Result<RiemannSolution, String> {
        let g = self.gamma;
        if !(g.is_finite() && g > 1.0) {
            return Err(format!("gamma must be finite and > 1, got {g}"));
        }
        check_state(&self.left, "left")?;
        check_state(&self.right, "right")?;
        let (l, r) = (self.left, self.right);
        let cl = l.sound_speed(g);
        let cr = r.sound_speed(g);
        let du = r.u - l.u;
        // Pressure positivity condition (Toro 2009, eq. 4.40).
        let du_crit = 2.0 * (cl + cr) / (g - 1.0);
        if du_crit <= du {
            return Err(format!(
                "vacuum is generated: u_R - u_L = {du} >= 2 (c_L + c_R)/(gamma - 1) = {du_crit}"
            ));
        }

        // Initial guess: two-rarefaction approximation (Toro 2009, eq. 4.46),
        // exact when both waves are rarefactions and positive whenever the
        // positivity condition holds.
        let z = (g - 1.0) / (2.0 * g);
        let num = cl + cr - 0.5 * (g - 1.0) * du;
        let den = cl / l.p.powf(z) + cr / r.p.powf(z);
        let mut p = (num / den).powf(1.0 / z);
        let p_floor = 1e-300_f64.max(1e-16 * l.p.min(r.p));
        if !(p.is_finite() && p > 0.0) {
            p = 0.5 * (l.p + r.p);
        }

        // Newton-Raphson on f(p) = 0 (Toro 2009, eq. 4.44). f is monotone
        // increasing and concave, so after at most one step the iterates
        // approach the root monotonically from below; negative iterates are
        // clamped to a small positive floor (Toro 2009, §4.3.1). A bracket is
        // kept and bisection takes over if a step ever leaves it.
        let (mut lo, mut hi) = (0.0_f64, f64::INFINITY);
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
                    2.0 * p.max(p_floor)
                };
            }
            let p_new = p_new.max(p_floor);
            let change = 2.0 * (p_new - p).abs() / (p_new + p);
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
        let (fl, _) = self.pressure_function(p_star, &l);
        let (fr, _) = self.pressure_function(p_star, &r);
        // Star velocity (Toro 2009, eq. 4.9).
        let u_star = 0.5 * (l.u + r.u) + 0.5 * (fr - fl);

        let gm = (g - 1.0) / (g + 1.0);
        let (rho_star_left, left_wave) = if p_star > l.p {
            // Left shock: density (Toro 2009, eq. 4.50), speed (eq. 4.52).
            let ratio = p_star / l.p;
            let rho = l.rho * (ratio + gm) / (gm * ratio + 1.0);
            let speed = l.u - cl * ((g + 1.0) / (2.0 * g) * ratio + (g - 1.0) / (2.0 * g)).sqrt();
            (rho, Wave::Shock { speed })
        } else {
            // Left rarefaction: isentropic density (Toro 2009, eq. 4.53),
            // c*_L (eq. 4.54), head and tail speeds (eq. 4.55).
            let ratio = p_star / l.p;
            let rho = l.rho * ratio.powf(1.0 / g);
            let c_star = cl * ratio.powf(z);
            (
                rho,
                Wave::Rarefaction {
                    head: l.u - cl,
                    tail: u_star - c_star,
                },
            )
        };
        let (rho_star_right, right_wave) = if p_star > r.p {
            // Right shock: density (Toro 2009, eq. 4.57), speed (eq. 4.59).
            let ratio = p_star / r.p;
            let rho = r.rho * (ratio + gm) / (gm * ratio + 1.0);
            let speed = r.u + cr * ((g + 1.0) / (2.0 * g) * ratio + (g - 1.0) / (2.0 * g)).sqrt();
            (rho, Wave::Shock { speed })
        } else {
            // Right rarefaction (Toro 2009, eqs. 4.60-4.62).
            let ratio = p_star / r.p;
            let rho = r.rho * ratio.powf(1.0 / g);
            let c_star = cr * ratio.powf(z);
            (
                rho,
                Wave::Rarefaction {
                    head: r.u + cr,
                    tail: u_star + c_star,
                },
            )
        };

        Ok(RiemannSolution {
            left: l,
            right: r,
            gamma: g,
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

impl RiemannSolution {
    /// Pressure in the star region.
    pub fn p_star(&self) -> f64 {
        self.p_star
    }

    /// Velocity of the contact (and of the gas) in the star region.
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

    pub fn gamma(&self) -> f64 {
        self.gamma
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
        let g = self.gamma;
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
                        // Inside the left fan (Toro 2009, eq. 4.56).
                        let cl = l.sound_speed(g);
                        let base = 2.0 / (g + 1.0) + (g - 1.0) / ((g + 1.0) * cl) * (l.u - xi);
                        Primitive::new(
                            l.rho * base.powf(2.0 / (g - 1.0)),
                            2.0 / (g + 1.0) * (cl + 0.5 * (g - 1.0) * l.u + xi),
                            l.p * base.powf(2.0 * g / (g - 1.0)),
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
                        // Inside the right fan (Toro 2009, eq. 4.63).
                        let cr = r.sound_speed(g);
                        let base = 2.0 / (g + 1.0) - (g - 1.0) / ((g + 1.0) * cr) * (r.u - xi);
                        Primitive::new(
                            r.rho * base.powf(2.0 / (g - 1.0)),
                            2.0 / (g + 1.0) * (-cr + 0.5 * (g - 1.0) * r.u + xi),
                            r.p * base.powf(2.0 * g / (g - 1.0)),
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
            let g = prob.gamma;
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
            let g = prob.gamma;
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
}
