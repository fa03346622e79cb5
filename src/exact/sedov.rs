//! Sedov-Taylor point-blast similarity solution for an ideal gas of
//! uniform density `rho0` and zero pressure, in planar (`dim = 1`),
//! cylindrical (`dim = 2`) and spherical (`dim = 3`) geometry.
//!
//! # Similarity form
//!
//! With the shock radius `R(t) = xi0 (E t^2 / rho0)^(1/(dim+2))`,
//! `Rdot = delta R / t`, `delta = 2 / (dim + 2)` and `lam = r / R`:
//!
//! ```text
//! u = Rdot f(lam),   rho = rho0 g(lam),   p = rho0 Rdot^2 h(lam)
//! ```
//!
//! (Sedov 1959, *Similarity and Dimensional Methods in Mechanics*, ch. IV;
//! Zel'dovich & Raizer 1967, *Physics of Shock Waves*, ch. I, "strong
//! explosion"). Substituting into the radial Euler
//! equations
//!
//! ```text
//! rho_t + u rho_r + rho (u_r + (dim-1) u / r) = 0
//! u_t + u u_r + p_r / rho = 0
//! (d/dt + u d/dr) ln(p rho^-gamma) = 0
//! ```
//!
//! and using `lam_t = -lam Rdot / R`, `Rddot R / Rdot^2 = (delta-1)/delta`
//! gives, with `w = f - lam` and `' = d/dlam`,
//!
//! ```text
//! g f' + w g'                    = -(dim-1) g f / lam      (continuity)
//! w f'          + h' / g         = -((delta-1)/delta) f    (momentum)
//!   - gamma w g'/g + w h'/h      = -2 (delta-1)/delta      (entropy)
//! ```
//!
//! a linear 3x3 system for `(f', g', h')`, derived here from the Euler
//! equations (Sedov 1959 ch. IV reaches the equivalent system in the
//! variables `u = (r/t) V` etc.). It is solved at each point by Gaussian
//! elimination and integrated with adaptive RK4 in `s = ln lam` for the
//! unknowns `(f, ln g, h)`, which makes the centre regular: there
//! `f ~ lam / gamma`, `g ~ lam^(dim/(gamma-1))`, `h -> const`.
//!
//! Integrated inward as it stands, the system is unstable near the centre:
//! a perturbation of `f/lam` grows like `lam^-dim`. That mode is the one
//! that violates Sedov's energy integral
//! `(g f^2/2 + h/(gamma-1)) (lam - f) = h f`, so `f` is projected back onto
//! the integral (a few Newton steps from the current value) after every
//! step. Below `lam = 1e-8` the centre asymptotics are used.
//!
//! For spherical geometry with `gamma >= 7` the solution has an evacuated
//! core instead of the regular centre; that range is rejected.
//!
//! Boundary values at the strong shock `lam = 1`: the Rankine-Hugoniot
//! relations for a shock of speed `Rdot` into cold gas at rest give
//! `rho2 = rho0 (gamma+1)/(gamma-1)`, `u2 = 2 Rdot/(gamma+1)`,
//! `p2 = 2 rho0 Rdot^2/(gamma+1)` (strong-shock limit, Zel'dovich & Raizer
//! 1967 ch. I), i.e. `f = 2/(gamma+1)`, `g = (gamma+1)/(gamma-1)`,
//! `h = 2/(gamma+1)`.
//!
//! # Energy
//!
//! `E = sigma rho0 Rdot^2 R^dim I`, `I = int_0^1 (g f^2/2 + h/(gamma-1))
//! lam^(dim-1) dlam`, with `sigma = 2` (planar: both half-spaces
//! counted, `E` per unit area), `2 pi` (cylindrical, `E` per unit length),
//! `4 pi` (spherical). Hence `E = alpha rho0 R^(dim+2) / t^2` with
//! `alpha = sigma delta^2 I` and `xi0 = alpha^(-1/(dim+2))`.
//!
//! The ambient medium is cold (`p = 0`), as the similarity solution needs.

use std::f64::consts::PI;

/// Tolerance of the adaptive RK4 integration of the similarity ODEs.
const ODE_TOL: f64 = 1e-12;
/// Largest step in `s = ln lam` (keeps the interpolation table dense).
const MAX_STEP: f64 = 0.01;
/// Inner end of the integration; below it the centre asymptotics are used.
const LAMBDA_MIN: f64 = 1e-8;

/// One tabulated point of the similarity solution, in `s = ln lam`.
#[derive(Debug, Clone, Copy)]
struct Node {
    s: f64,
    /// `(f, ln g, h)`
    y: [f64; 3],
    /// `d/ds` of `y`
    dy: [f64; 3],
}

/// Sedov-Taylor blast wave for one `(gamma, dim)`.
#[derive(Debug, Clone)]
pub struct Sedov {
    gamma: f64,
    dim: usize,
    alpha: f64,
    xi0: f64,
    energy_integral: f64,
    mass_integral: f64,
    nodes: Vec<Node>,
}

/// Geometric factor of the volume element `dV = sigma r^(dim-1) dr`
/// (planar: both sides of the plane).
pub fn sigma(dim: usize) -> f64 {
    match dim {
        1 => 2.0,
        2 => 2.0 * PI,
        _ => 4.0 * PI,
    }
}

/// Solve `a x = b` for a 3x3 system by Gaussian elimination with partial
/// pivoting.
fn solve3(mut a: [[f64; 3]; 3], mut b: [f64; 3]) -> Option<[f64; 3]> {
    for col in 0..3 {
        let piv = (col..3)
            .max_by(|&i, &j| a[i][col].abs().total_cmp(&a[j][col].abs()))
            .unwrap_or(col);
        let pivot = a[piv][col].abs();
        if pivot.is_nan() || pivot <= 1e-300 {
            return None;
        }
        a.swap(col, piv);
        b.swap(col, piv);
        for row in col + 1..3 {
            let m = a[row][col] / a[col][col];
            let pivot_row = a[col];
            for (x, p) in a[row][col..].iter_mut().zip(&pivot_row[col..]) {
                *x -= m * p;
            }
            b[row] -= m * b[col];
        }
    }
    let mut x = [0.0; 3];
    for row in (0..3).rev() {
        let mut acc = b[row];
        for k in row + 1..3 {
            acc -= a[row][k] * x[k];
        }
        x[row] = acc / a[row][row];
    }
    if x.iter().all(|v| v.is_finite()) {
        Some(x)
    } else {
        None
    }
}

impl Sedov {
    /// Integrate the similarity ODEs for ideal-gas index `gamma > 1` and
    /// geometry `dim` in {1, 2, 3}.
    pub fn new(gamma: f64, dim: usize) -> Result<Self, String> {
        if !(1..=3).contains(&dim) {
            return Err(format!("dim must be 1, 2 or 3, got {dim}"));
        }
        if !(gamma.is_finite() && gamma > 1.0) {
            return Err(format!("gamma must be finite and > 1, got {gamma}"));
        }
        if dim == 3 && gamma >= 7.0 {
            // For gamma >= 7 the spherical solution no longer reaches the
            // centre with f ~ lam/gamma: integrating inward, w = f - lam and
            // h go to zero at a finite lam (an evacuated core; it appears
            // sharply at gamma = 7, the solution at gamma = 6.99 is regular).
            return Err(format!(
                "spherical Sedov solution with gamma = {gamma} >= 7 has an evacuated core; not supported"
            ));
        }
        let mut sedov = Sedov {
            gamma,
            dim,
            alpha: f64::NAN,
            xi0: f64::NAN,
            energy_integral: f64::NAN,
            mass_integral: f64::NAN,
            nodes: Vec::new(),
        };
        sedov.integrate()?;
        Ok(sedov)
    }

    fn delta(&self) -> f64 {
        2.0 / (self.dim as f64 + 2.0)
    }

    /// Right-hand side `(F, G, H) = lam (f', g'/g, h')` of the similarity
    /// system at `lam` for `(f, g, h)`.
    ///
    /// The three rows are the continuity, momentum and entropy equations of
    /// the module documentation, multiplied by `lam/g`, `lam g` and `1/lam`
    /// respectively so that every coefficient stays bounded as `g -> 0` at
    /// the centre:
    ///
    /// ```text
    /// F + w G                 = -(dim-1) f
    /// g w F + H               = -B g f lam,     B = (delta-1)/delta
    /// -gamma (w/lam) G + w/(lam h) H = -A,      A = 2 (delta-1)/delta
    /// ```
    fn rhs_similarity(&self, lam: f64, f: f64, g: f64, h: f64) -> Option<[f64; 3]> {
        let d = self.dim as f64;
        let delta = self.delta();
        let b_coef = (delta - 1.0) / delta;
        let a_coef = 2.0 * (delta - 1.0) / delta;
        let w = f - lam;
        let a = [
            [1.0, w, 0.0],
            [g * w, 0.0, 1.0],
            [0.0, -self.gamma * w / lam, w / (lam * h)],
        ];
        let rhs = [-(d - 1.0) * f, -b_coef * g * f * lam, -a_coef];
        solve3(a, rhs)
    }

    /// Residual of Sedov's energy integral and its derivative in `f`.
    ///
    /// The energy inside the self-similar surface `lam = const` does not
    /// change with time (the total energy is constant and the flow is
    /// self-similar), so the energy flux through that surface vanishes:
    /// `(g f^2/2 + h/(gamma-1)) (lam - f) = h f` (Sedov 1959, ch. IV, the
    /// energy integral; it follows from the total-energy equation
    /// `e_t + r^(1-dim) (r^(dim-1) (e + p) u)_r = 0` with
    /// `delta (dim + 2) = 2`, and holds at `lam = 1` by Rankine-Hugoniot).
    /// With `kappa = (gamma-1) g / h` it reads
    /// `q(f) = kappa f^2 (f - lam) + 2 (gamma f - lam) = 0`.
    fn energy_integral_residual(&self, lam: f64, f: f64, g: f64, h: f64) -> (f64, f64) {
        let gam = self.gamma;
        let kappa = (gam - 1.0) * g / h;
        (
            kappa * f * f * (f - lam) + 2.0 * (gam * f - lam),
            kappa * (3.0 * f * f - 2.0 * lam * f) + 2.0 * gam,
        )
    }

    /// Project `f` onto the energy integral by a few Newton steps started
    /// from `f` itself (so the branch followed from the shock is kept).
    ///
    /// Integrating the three ODEs inward as they stand is unstable near the
    /// centre: a perturbation of `f/lam` grows like `lam^-dim`, and it is
    /// exactly the mode that violates the energy integral. Projecting after
    /// every step removes it. If Newton does not settle quickly (a nearly
    /// double root), `f` is returned unchanged.
    fn project_velocity(&self, lam: f64, f: f64, g: f64, h: f64) -> f64 {
        let mut x = f;
        for _ in 0..8 {
            let (q, dq) = self.energy_integral_residual(lam, x, g, h);
            if q == 0.0 || dq == 0.0 || dq.is_nan() {
                break;
            }
            let step = q / dq;
            x -= step;
            if step.abs() <= 1e-15 * lam {
                break;
            }
        }
        let (q, _) = self.energy_integral_residual(lam, x, g, h);
        if x.is_finite() && (x - f).abs() <= 1e-6 * lam && q.abs() <= 1e-12 * lam {
            x
        } else {
            f
        }
    }

    /// Derivatives with respect to `s = ln lam` of the integrated vector
    /// `(f, ln g, h, I_E, I_M)`, where `I_E(lam) = int_lam^1 (g f^2/2 +
    /// h/(gamma-1)) l^(dim-1) dl` and `I_M(lam) = int_lam^1 g l^(dim-1) dl`.
    fn rhs(&self, s: f64, y: &[f64; 5]) -> Option<[f64; 5]> {
        let lam = s.exp();
        let (f, g, h) = (y[0], y[1].exp(), y[2]);
        if h.is_nan() || h <= 0.0 {
            return None;
        }
        let d = self.rhs_similarity(lam, f, g, h)?;
        let lam_d = lam.powi(self.dim as i32);
        let e = 0.5 * g * f * f + h / (self.gamma - 1.0);
        Some([d[0], d[1], d[2], -e * lam_d, -g * lam_d])
    }

    /// Classical fourth-order Runge-Kutta step.
    fn rk4(&self, s: f64, y: &[f64; 5], ds: f64) -> Option<[f64; 5]> {
        let add = |y: &[f64; 5], k: &[f64; 5], c: f64| {
            let mut out = *y;
            for i in 0..5 {
                out[i] += c * k[i];
            }
            out
        };
        let k1 = self.rhs(s, y)?;
        let k2 = self.rhs(s + 0.5 * ds, &add(y, &k1, 0.5 * ds))?;
        let k3 = self.rhs(s + 0.5 * ds, &add(y, &k2, 0.5 * ds))?;
        let k4 = self.rhs(s + ds, &add(y, &k3, ds))?;
        let mut out = *y;
        for i in 0..5 {
            out[i] += ds / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
        Some(out)
    }

    /// Integrate from the shock (`s = 0`) to `s = ln LAMBDA_MIN` with
    /// step-doubling error control (RK4 with Richardson extrapolation),
    /// projecting `f` onto the energy integral after every step, and fill
    /// the interpolation table and the energy and mass integrals.
    fn integrate(&mut self) -> Result<(), String> {
        let g = self.gamma;
        // Strong-shock Rankine-Hugoniot values at lam = 1.
        let mut y = [
            2.0 / (g + 1.0),
            ((g + 1.0) / (g - 1.0)).ln(),
            2.0 / (g + 1.0),
            0.0,
            0.0,
        ];
        let s_end = LAMBDA_MIN.ln();
        let mut s = 0.0;
        let mut ds = -1e-4;
        let fail = |s: f64| {
            format!(
                "Sedov ODE integration failed at lam = {:e} (gamma {}, dim {})",
                s.exp(),
                self.gamma,
                self.dim
            )
        };
        let push = |nodes: &mut Vec<Node>, s: f64, y: &[f64; 5], d: &[f64; 5]| {
            nodes.push(Node {
                s,
                y: [y[0], y[1], y[2]],
                dy: [d[0], d[1], d[2]],
            });
        };
        let mut nodes = Vec::new();
        let d0 = self.rhs(s, &y).ok_or_else(|| fail(s))?;
        push(&mut nodes, s, &y, &d0);
        let mut steps = 0usize;
        while s - s_end > 1e-12 {
            steps += 1;
            if steps > 1_000_000 {
                return Err(fail(s));
            }
            if s + ds < s_end {
                ds = s_end - s;
            }
            let full = self.rk4(s, &y, ds);
            let half = self
                .rk4(s, &y, 0.5 * ds)
                .and_then(|m| self.rk4(s + 0.5 * ds, &m, 0.5 * ds));
            let (full, half) = match (full, half) {
                (Some(a), Some(b)) => (a, b),
                _ => {
                    ds *= 0.25;
                    if ds.abs() < 1e-14 {
                        return Err(fail(s));
                    }
                    continue;
                }
            };
            let mut err: f64 = 0.0;
            for i in 0..5 {
                let scale = ODE_TOL * (1.0 + half[i].abs());
                err = err.max((half[i] - full[i]).abs() / 15.0 / scale);
            }
            if err <= 1.0 {
                s += ds;
                for i in 0..5 {
                    y[i] = half[i] + (half[i] - full[i]) / 15.0;
                }
                y[0] = self.project_velocity(s.exp(), y[0], y[1].exp(), y[2]);
                let d = self.rhs(s, &y).ok_or_else(|| fail(s))?;
                push(&mut nodes, s, &y, &d);
            } else if ds.abs() < 1e-12 {
                return Err(fail(s));
            }
            let factor = if err > 0.0 {
                (0.9 * err.powf(-0.2)).clamp(0.2, 4.0)
            } else {
                4.0
            };
            ds = (ds * factor).max(-MAX_STEP);
        }

        // Contributions of [0, LAMBDA_MIN] from the centre asymptotics
        // h ~ const, g ~ lam^G with G = d ln g / d ln lam.
        let last = nodes.last().copied().ok_or_else(|| fail(s))?;
        let d = self.dim as f64;
        let lam_m = LAMBDA_MIN;
        let g_m = last.y[1].exp();
        let energy_tail = last.y[2] / (g - 1.0) * lam_m.powf(d) / d;
        let mass_tail = g_m * lam_m.powf(d) / (d + last.dy[1]);
        self.energy_integral = y[3] + energy_tail;
        self.mass_integral = y[4] + mass_tail;
        let delta = self.delta();
        self.alpha = sigma(self.dim) * delta * delta * self.energy_integral;
        self.xi0 = self.alpha.powf(-1.0 / (d + 2.0));
        self.nodes = nodes;
        if !(self.xi0.is_finite() && self.xi0 > 0.0) {
            return Err(fail(s_end));
        }
        Ok(())
    }

    pub fn gamma(&self) -> f64 {
        self.gamma
    }

    pub fn dim(&self) -> usize {
        self.dim
    }

    /// Dimensionless constant of `R = xi0 (E t^2 / rho0)^(1/(dim+2))`.
    pub fn xi0(&self) -> f64 {
        self.xi0
    }

    /// `alpha` of `E = alpha rho0 R^(dim+2) / t^2`, i.e.
    /// `sigma delta^2 I = xi0^-(dim+2)`.
    pub fn alpha(&self) -> f64 {
        self.alpha
    }

    /// `I = int_0^1 (g f^2/2 + h/(gamma-1)) lam^(dim-1) dlam`.
    pub fn energy_integral(&self) -> f64 {
        self.energy_integral
    }

    /// `int_0^1 g lam^(dim-1) dlam`, equal to `1/dim` by mass conservation.
    pub fn mass_integral(&self) -> f64 {
        self.mass_integral
    }

    /// Number of tabulated points of the similarity solution.
    pub fn table_len(&self) -> usize {
        self.nodes.len()
    }

    /// Shock radius `R = xi0 (E t^2 / rho0)^(1/(dim+2))` for blast energy
    /// `energy` (J in 3D, J/m in 2D, J/m^2 in 1D with both sides of the
    /// plane counted). Zero for `t <= 0`.
    pub fn shock_radius(&self, energy: f64, rho0: f64, t: f64) -> f64 {
        if t <= 0.0 {
            return 0.0;
        }
        self.xi0 * (energy * t * t / rho0).powf(1.0 / (self.dim as f64 + 2.0))
    }

    /// Shock speed `Rdot = delta R / t`.
    pub fn shock_speed(&self, energy: f64, rho0: f64, t: f64) -> f64 {
        if t <= 0.0 {
            return f64::INFINITY;
        }
        self.delta() * self.shock_radius(energy, rho0, t) / t
    }

    /// Similarity functions `(f, g, h)` at `lam = r/R` in `[0, 1]`
    /// (values outside are clamped to that interval).
    ///
    /// Cubic Hermite interpolation in `s = ln lam` of the tabulated
    /// `(f, ln g, h)` with their exact ODE derivatives, `f` then projected
    /// onto the energy integral. Below `lam = 1e-8` the centre asymptotics
    /// (`ln g` linear in `ln lam`, `h = const`, `f` from the energy
    /// integral, i.e. `f ~ lam / gamma`) are used.
    pub fn profile(&self, lam: f64) -> (f64, f64, f64) {
        let lam = lam.clamp(0.0, 1.0);
        let last = self.nodes[self.nodes.len() - 1];
        if lam <= 0.0 {
            return (0.0, 0.0, last.y[2]);
        }
        let s = lam.ln();
        let (f, lng, h) = if s <= last.s {
            (
                last.y[0] * lam / LAMBDA_MIN,
                last.y[1] + last.dy[1] * (s - last.s),
                last.y[2],
            )
        } else {
            // Nodes are ordered by decreasing s.
            let idx = self.nodes.partition_point(|n| n.s > s);
            if idx == 0 {
                let n = self.nodes[0];
                (n.y[0], n.y[1], n.y[2])
            } else {
                let a = self.nodes[idx - 1];
                let b = self.nodes[idx.min(self.nodes.len() - 1)];
                let hs = b.s - a.s;
                if hs == 0.0 {
                    (a.y[0], a.y[1], a.y[2])
                } else {
                    let t = (s - a.s) / hs;
                    let t2 = t * t;
                    let t3 = t2 * t;
                    let h00 = 2.0 * t3 - 3.0 * t2 + 1.0;
                    let h10 = t3 - 2.0 * t2 + t;
                    let h01 = -2.0 * t3 + 3.0 * t2;
                    let h11 = t3 - t2;
                    let v = |i: usize| {
                        h00 * a.y[i] + h10 * hs * a.dy[i] + h01 * b.y[i] + h11 * hs * b.dy[i]
                    };
                    (v(0), v(1), v(2))
                }
            }
        };
        let g = lng.exp();
        (self.project_velocity(lam, f, g, h), g, h)
    }

    /// Density, velocity and pressure at signed coordinate `r` (distance
    /// from the centre; in 1D the sign gives the side, and the velocity is
    /// returned along the coordinate, i.e. odd in `r`) at time `t`, for
    /// blast energy `energy` in ambient density `rho0`.
    ///
    /// Outside the shock (`|r| > R`) and for `t <= 0`: `(rho0, 0, 0)`.
    pub fn state(&self, r: f64, energy: f64, rho0: f64, t: f64) -> (f64, f64, f64) {
        if t <= 0.0 {
            return (rho0, 0.0, 0.0);
        }
        let big_r = self.shock_radius(energy, rho0, t);
        let x = r.abs();
        if x.is_nan() || x > big_r {
            return (rho0, 0.0, 0.0);
        }
        let rdot = self.delta() * big_r / t;
        let (f, g, h) = self.profile(x / big_r);
        let sign = if r < 0.0 { -1.0 } else { 1.0 };
        (rho0 * g, sign * rdot * f, rho0 * rdot * rdot * h)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rel(a: f64, b: f64) -> f64 {
        (a - b).abs() / b.abs()
    }

    #[test]
    fn published_xi0_and_alpha() {
        // Kamm & Timmes (2007), "On efficient generation of numerically
        // robust Sedov solutions", LA-UR-07-2849, Table 4, gamma = 1.4, in
        // E = alpha rho0 R^(dim+2) / t^2 (values as quoted in the LANL
        // ExactPack test suite):
        //   spherical   alpha = 0.851072 (also the E used by many codes to
        //                                put the shock at r = 1 at t = 1)
        //   cylindrical alpha = 0.984041
        //   planar      alpha = 0.538548, energy of ONE half-space (our
        //                                planar E counts both sides, so our
        //                                alpha is twice theirs).
        // Spherical agrees to 2e-7. Cylindrical and planar differ by 3.4e-5
        // and 3.6e-4; ExactPack's own tests accept those two only to 1e-4 /
        // 1e-3 and mark the 1e-6 comparison as an expected failure, and our
        // planar value is confirmed to 1e-9 by the independent unconstrained
        // integration below. So they are checked to those looser bounds.
        let s3 = Sedov::new(1.4, 3).unwrap();
        assert!(rel(s3.alpha(), 0.851072) < 1e-6, "{}", s3.alpha());
        assert!(rel(s3.xi0(), f64::powf(0.851072, -0.2)) < 1e-6);
        assert!((s3.xi0() - 1.032777).abs() < 1e-6, "{}", s3.xi0());
        let s2 = Sedov::new(1.4, 2).unwrap();
        assert!(rel(s2.alpha(), 0.984041) < 5e-5, "{}", s2.alpha());
        let s1 = Sedov::new(1.4, 1).unwrap();
        assert!(rel(0.5 * s1.alpha(), 0.538548) < 5e-4, "{}", s1.alpha());
        // Spherical gamma = 5/3: xi0 = 1.15167 (the value used for supernova
        // remnants, e.g. Ostriker & McKee 1988, Rev. Mod. Phys. 60, 1).
        // Note 1.15167 belongs to gamma = 5/3, not to gamma = 1.4.
        let s = Sedov::new(5.0 / 3.0, 3).unwrap();
        assert!((s.xi0() - 1.15167).abs() < 5e-6, "xi0 = {}", s.xi0());
        // Taylor (1950), Proc. R. Soc. A 201, 159: S(1.4) = 1.033.
        assert!((s3.xi0() - 1.033).abs() < 5e-4);
    }

    /// Plain fixed-step RK4 in `lam` itself of the three ODEs (with the
    /// hand elimination, no log variables, no energy-integral projection)
    /// plus the energy integral as a fourth component.
    fn unconstrained(gamma: f64, dim: usize, lam_end: f64, n: usize) -> Vec<(f64, [f64; 4])> {
        let d = dim as f64;
        let delta = 2.0 / (d + 2.0);
        let b = (delta - 1.0) / delta;
        let a = 2.0 * b;
        let rhs = |lam: f64, y: [f64; 4]| -> [f64; 4] {
            let (f, g, h) = (y[0], y[1], y[2]);
            let w = f - lam;
            let gg = (g * w * (d - 1.0) * f - b * f * lam * g + a * h * lam / w)
                / (gamma * h - g * w * w);
            let hh = h * (gamma * gg - a * lam / w);
            let ff = -(d - 1.0) * f - w * gg;
            let e = 0.5 * g * f * f + h / (gamma - 1.0);
            [
                ff / lam,
                gg * g / lam,
                hh / lam,
                -e * lam.powi(dim as i32 - 1),
            ]
        };
        let mut y = [
            2.0 / (gamma + 1.0),
            (gamma + 1.0) / (gamma - 1.0),
            2.0 / (gamma + 1.0),
            0.0,
        ];
        let step = -(1.0 - lam_end) / n as f64;
        let mut out = vec![(1.0, y)];
        for i in 0..n {
            let lam = 1.0 + i as f64 * step;
            let add = |y: [f64; 4], k: [f64; 4], c: f64| {
                let mut o = y;
                for j in 0..4 {
                    o[j] += c * k[j];
                }
                o
            };
            let k1 = rhs(lam, y);
            let k2 = rhs(lam + 0.5 * step, add(y, k1, 0.5 * step));
            let k3 = rhs(lam + 0.5 * step, add(y, k2, 0.5 * step));
            let k4 = rhs(lam + step, add(y, k3, step));
            for j in 0..4 {
                y[j] += step / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]);
            }
            out.push((1.0 + (i + 1) as f64 * step, y));
        }
        out
    }

    #[test]
    fn unconstrained_integration_agrees() {
        // Independent numerics for the same physics: profiles agree to 1e-8
        // away from the centre (where the unconstrained system is stable
        // enough), and for planar geometry, where the unstable mode only
        // grows like 1/lam, the full energy integral and alpha agree too.
        let gamma = 1.4;
        for dim in 1..=3 {
            let s = Sedov::new(gamma, dim).unwrap();
            let lam_end: f64 = if dim == 1 { 1e-3 } else { 0.05 };
            let n = ((1.0 - lam_end) / 5e-5).round() as usize;
            let sol = unconstrained(gamma, dim, lam_end, n);
            for idx in [2000, 6000, 10000, 14000, 18000] {
                let (lam, y) = sol[idx];
                let (f, g, h) = s.profile(lam);
                assert!(
                    rel(f, y[0]) < 1e-8,
                    "dim {dim} lam {lam}: f {f} vs {}",
                    y[0]
                );
                assert!(
                    rel(g, y[1]) < 1e-8,
                    "dim {dim} lam {lam}: g {g} vs {}",
                    y[1]
                );
                assert!(
                    rel(h, y[2]) < 1e-8,
                    "dim {dim} lam {lam}: h {h} vs {}",
                    y[2]
                );
            }
            if dim == 1 {
                let (lam, y) = sol[sol.len() - 1];
                let tail = y[2] / (gamma - 1.0) * lam;
                let alpha = 2.0 * (2.0f64 / 3.0).powi(2) * (y[3] + tail);
                assert!(rel(alpha, s.alpha()) < 1e-9, "{alpha} vs {}", s.alpha());
            }
        }
    }

    #[test]
    fn three_by_three_solve_matches_elimination_by_hand() {
        // Eliminating f' and h' by hand from the three equations gives
        //   G = [g w (dim-1) f - B f lam g + A h lam / w] / (gamma h - g w^2)
        //   H = h (gamma G - A lam / w),  F = -(dim-1) f - w G.
        for dim in 1..=3 {
            let s = Sedov::new(1.4, dim).unwrap();
            let d = dim as f64;
            let delta = 2.0 / (d + 2.0);
            let b = (delta - 1.0) / delta;
            let a = 2.0 * b;
            for lam in [0.999, 0.9, 0.6, 0.3, 0.05] {
                let (f, g, h) = s.profile(lam);
                let w = f - lam;
                let gg = (g * w * (d - 1.0) * f - b * f * lam * g + a * h * lam / w)
                    / (1.4 * h - g * w * w);
                let hh = h * (1.4 * gg - a * lam / w);
                let ff = -(d - 1.0) * f - w * gg;
                let x = s.rhs_similarity(lam, f, g, h).unwrap();
                assert!((x[0] - ff).abs() < 1e-10 * (1.0 + ff.abs()));
                assert!((x[1] - gg).abs() < 1e-10 * (1.0 + gg.abs()));
                assert!((x[2] - hh).abs() < 1e-10 * (1.0 + hh.abs()));
            }
        }
    }

    #[test]
    fn energy_first_integral_is_invariant_of_the_odes() {
        // The ODEs do not contain the total-energy equation, yet its first
        // integral Q = (g f^2/2 + h/(gamma-1)) (lam - f) - h f must be
        // conserved by them (dQ/ds = 0 on Q = 0): a check of the derivation.
        // dQ/ds from the chain rule with (F, G, H) of the 3x3 system:
        for gamma in [1.2, 1.4, 5.0 / 3.0, 3.0] {
            for dim in 1..=3 {
                let s = Sedov::new(gamma, dim).unwrap();
                for i in 1..100 {
                    let lam = i as f64 / 100.0;
                    let (f, g, h) = s.profile(lam);
                    let [ff, gg, hh] = s.rhs_similarity(lam, f, g, h).unwrap();
                    let e = 0.5 * g * f * f + h / (gamma - 1.0);
                    let de = 0.5 * g * f * f * gg + g * f * ff + hh / (gamma - 1.0);
                    let dq = de * (lam - f) + e * (lam - ff) - hh * f - h * ff;
                    assert!(
                        dq.abs() < 1e-9 * h * lam,
                        "gamma {gamma} dim {dim} lam {lam}: dQ/ds = {dq:e}"
                    );
                    let q = e * (lam - f) - h * f;
                    assert!(q.abs() < 1e-12 * h * lam);
                }
            }
        }
    }

    /// Composite Simpson rule of `fun` over [0, b] with n (even) intervals.
    fn simpson(fun: impl Fn(f64) -> f64, b: f64, n: usize) -> f64 {
        let hstep = b / n as f64;
        let mut acc = fun(0.0) + fun(b);
        for i in 1..n {
            let w = if i % 2 == 1 { 4.0 } else { 2.0 };
            acc += w * fun(i as f64 * hstep);
        }
        acc * hstep / 3.0
    }

    #[test]
    fn energy_and_mass_of_sampled_profile() {
        // Physical units: 1 MJ (per m^dim-3) into air-like rho0 = 1.2 at t = 1 ms.
        let (energy, rho0, t) = (1.0e6, 1.2, 1.0e-3);
        for gamma in [1.4, 5.0 / 3.0, 1.2] {
            for dim in 1..=3 {
                let s = Sedov::new(gamma, dim).unwrap();
                let big_r = s.shock_radius(energy, rho0, t);
                let sig = sigma(dim);
                let rpow = |r: f64| r.powi(dim as i32 - 1);
                let e_total = simpson(
                    |r| {
                        let (rho, u, p) = s.state(r, energy, rho0, t);
                        sig * rpow(r) * (0.5 * rho * u * u + p / (gamma - 1.0))
                    },
                    big_r,
                    20_000,
                );
                assert!(
                    rel(e_total, energy) < 1e-6,
                    "gamma {gamma} dim {dim}: E = {e_total}"
                );
                let mass = simpson(
                    |r| sig * rpow(r) * s.state(r, energy, rho0, t).0,
                    big_r,
                    20_000,
                );
                let swept = rho0 * sig * big_r.powi(dim as i32) / dim as f64;
                assert!(
                    rel(mass, swept) < 1e-6,
                    "gamma {gamma} dim {dim}: mass {mass} vs {swept}"
                );
                assert!(rel(s.mass_integral(), 1.0 / dim as f64) < 1e-9);
            }
        }
    }

    #[test]
    fn post_shock_values_match_rankine_hugoniot() {
        let (energy, rho0, t) = (2.5, 0.7, 0.3);
        for gamma in [1.4, 5.0 / 3.0] {
            for dim in 1..=3 {
                let s = Sedov::new(gamma, dim).unwrap();
                let big_r = s.shock_radius(energy, rho0, t);
                let d = s.shock_speed(energy, rho0, t);
                assert!(rel(d, 2.0 / (dim as f64 + 2.0) * big_r / t) < 1e-14);
                let (rho, u, p) = s.state(big_r * (1.0 - 1e-10), energy, rho0, t);
                assert!(rel(rho, rho0 * (gamma + 1.0) / (gamma - 1.0)) < 1e-8);
                assert!(rel(u, 2.0 * d / (gamma + 1.0)) < 1e-8);
                assert!(rel(p, 2.0 * rho0 * d * d / (gamma + 1.0)) < 1e-8);
                // Just outside: ambient.
                assert_eq!(
                    s.state(big_r * (1.0 + 1e-12), energy, rho0, t),
                    (rho0, 0.0, 0.0)
                );
                // Planar symmetry: velocity odd, density and pressure even.
                let (r1, u1, p1) = s.state(0.5 * big_r, energy, rho0, t);
                let (r2, u2, p2) = s.state(-0.5 * big_r, energy, rho0, t);
                assert!(r1 == r2 && u1 == -u2 && p1 == p2);
            }
        }
    }

    #[test]
    fn shock_radius_scaling() {
        let s = Sedov::new(1.4, 3).unwrap();
        let r1 = s.shock_radius(1.0, 1.0, 1.0);
        assert!((r1 - s.xi0()).abs() < 1e-15);
        // R ~ t^(2/5) E^(1/5) rho0^(-1/5) in 3D.
        let r2 = s.shock_radius(32.0, 1.0, 1.0);
        assert!(rel(r2, 2.0 * r1) < 1e-14);
        let r3 = s.shock_radius(1.0, 1.0, 32.0);
        assert!(rel(r3, 4.0 * r1) < 1e-14);
        assert_eq!(s.shock_radius(1.0, 1.0, 0.0), 0.0);
    }

    #[test]
    fn centre_asymptotics() {
        // f -> lam / gamma, d ln g / d ln lam -> dim / (gamma - 1), h -> const.
        for gamma in [1.4, 5.0 / 3.0] {
            for dim in 1..=3 {
                let s = Sedov::new(gamma, dim).unwrap();
                let lam = 1e-4;
                let (f, _, h) = s.profile(lam);
                assert!(rel(f / lam, 1.0 / gamma) < 1e-4, "f/lam = {}", f / lam);
                let (_, g1, _) = s.profile(2e-4);
                let (_, g2, _) = s.profile(1e-4);
                let slope = (g1 / g2).ln() / 2f64.ln();
                assert!(rel(slope, dim as f64 / (gamma - 1.0)) < 1e-4);
                let (_, _, h0) = s.profile(0.0);
                assert!(rel(h, h0) < 1e-6);
                // Well-behaved at and below the table end.
                let (f3, g3, h3) = s.profile(1e-12);
                assert!(f3 >= 0.0 && g3 >= 0.0 && h3 > 0.0, "{f3} {g3} {h3}");
            }
        }
    }

    /// Kamm & Timmes (2007) Tables 1-3, gamma = 1.4: lam and the
    /// post-shock-normalised f/f2, g/g2, h/h2, printed to 4 decimals (values
    /// as quoted in the LANL ExactPack test suite).
    fn kamm_timmes_tables() -> Vec<(usize, Vec<[f64; 4]>)> {
        vec![
            (
                1,
                vec![
                    [0.9797, 0.9699, 0.8620, 0.9159],
                    [0.9420, 0.9157, 0.6662, 0.7917],
                    [0.9013, 0.8598, 0.5159, 0.6922],
                    [0.8565, 0.8017, 0.3981, 0.6119],
                    [0.8050, 0.7390, 0.3020, 0.5458],
                    [0.7419, 0.6677, 0.2201, 0.4905],
                    [0.7029, 0.6263, 0.1823, 0.4661],
                    [0.6553, 0.5780, 0.1453, 0.4437],
                    [0.5925, 0.5173, 0.1075, 0.4230],
                    [0.5396, 0.4682, 0.0826, 0.4112],
                    [0.4912, 0.4244, 0.0641, 0.4037],
                    [0.4589, 0.3957, 0.0535, 0.4001],
                    [0.4161, 0.3580, 0.0415, 0.3964],
                    [0.3480, 0.2988, 0.0263, 0.3929],
                    [0.2810, 0.2410, 0.0153, 0.3911],
                    [0.2320, 0.1989, 0.0095, 0.3905],
                    [0.1680, 0.1440, 0.0042, 0.3901],
                    [0.1040, 0.0891, 0.0013, 0.3900],
                ],
            ),
            (
                2,
                vec![
                    [0.9998, 0.9996, 0.9972, 0.9984],
                    [0.9802, 0.9645, 0.7651, 0.8658],
                    [0.9644, 0.9374, 0.6281, 0.7829],
                    [0.9476, 0.9097, 0.5161, 0.7122],
                    [0.9295, 0.8812, 0.4233, 0.6513],
                    [0.9096, 0.8514, 0.3450, 0.5982],
                    [0.8725, 0.7999, 0.2427, 0.5266],
                    [0.8442, 0.7638, 0.1892, 0.4884],
                    [0.8094, 0.7226, 0.1415, 0.4545],
                    [0.7629, 0.6720, 0.0974, 0.4241],
                    [0.7242, 0.6327, 0.0718, 0.4074],
                    [0.6894, 0.5990, 0.0545, 0.3969],
                    [0.6390, 0.5521, 0.0362, 0.3867],
                    [0.5745, 0.4943, 0.0208, 0.3794],
                    [0.5180, 0.4448, 0.0123, 0.3760],
                    [0.4748, 0.4074, 0.0079, 0.3746],
                    [0.4222, 0.3620, 0.0044, 0.3737],
                    [0.3654, 0.3133, 0.0021, 0.3732],
                    [0.3000, 0.2572, 0.0008, 0.3730],
                    [0.2500, 0.2143, 0.0003, 0.3729],
                    [0.2000, 0.1714, 0.0001, 0.3729],
                    [0.1500, 0.1286, 0.0000, 0.3729],
                    [0.1000, 0.0857, 0.0000, 0.3729],
                ],
            ),
            (
                3,
                vec![
                    [0.9913, 0.9814, 0.8388, 0.9116],
                    [0.9773, 0.9529, 0.6454, 0.7992],
                    [0.9622, 0.9238, 0.4984, 0.7082],
                    [0.9342, 0.8745, 0.3248, 0.5929],
                    [0.9080, 0.8335, 0.2275, 0.5238],
                    [0.8747, 0.7872, 0.1508, 0.4674],
                    [0.8359, 0.7398, 0.0968, 0.4273],
                    [0.7950, 0.6952, 0.0620, 0.4021],
                    [0.7493, 0.6497, 0.0379, 0.3857],
                    [0.6788, 0.5844, 0.0174, 0.3732],
                    [0.5794, 0.4971, 0.0052, 0.3672],
                    [0.4560, 0.3909, 0.0009, 0.3656],
                    [0.3600, 0.3086, 0.0001, 0.3655],
                    [0.2960, 0.2537, 0.0000, 0.3655],
                    [0.2000, 0.1714, 0.0000, 0.3655],
                    [0.1040, 0.0891, 0.0000, 0.3655],
                ],
            ),
        ]
    }

    #[test]
    fn kamm_timmes_profile_tables() {
        let gamma: f64 = 1.4;
        let (f2, g2, h2) = (
            2.0 / (gamma + 1.0),
            (gamma + 1.0) / (gamma - 1.0),
            2.0 / (gamma + 1.0),
        );
        for (dim, rows) in kamm_timmes_tables() {
            let s = Sedov::new(gamma, dim).unwrap();
            let norm = |lam: f64| {
                let (f, g, h) = s.profile(lam);
                [f / f2, g / g2, h / h2]
            };
            for row in rows {
                let lam = row[0];
                let v = norm(lam);
                // The table's lam is itself rounded to 4 decimals: allow
                // the resulting slope * 5e-5 on top of the printed 5e-5.
                let dl = 1e-6;
                let vp = norm((lam + dl).min(1.0));
                let vm = norm(lam - dl);
                for k in 0..3 {
                    let slope = (vp[k] - vm[k]).abs() / (2.0 * dl);
                    let tol = 5e-5 + 5e-5 * slope + 1e-5;
                    assert!(
                        (v[k] - row[k + 1]).abs() <= tol,
                        "dim {dim} lam {lam} column {k}: {} vs {} (tol {tol})",
                        v[k],
                        row[k + 1]
                    );
                }
            }
        }
    }

    #[test]
    fn rejects_bad_input() {
        assert!(Sedov::new(1.4, 0).is_err());
        assert!(Sedov::new(1.4, 4).is_err());
        assert!(Sedov::new(1.0, 3).is_err());
        assert!(Sedov::new(f64::NAN, 3).is_err());
    }

    #[test]
    fn wide_gamma_range_conserves_mass() {
        for gamma in [1.05, 1.1, 1.3, 2.0, 3.0, 5.0, 6.9, 20.0] {
            for dim in 1..=3 {
                if dim == 3 && gamma >= 7.0 {
                    assert!(Sedov::new(gamma, dim).is_err());
                    continue;
                }
                let s = Sedov::new(gamma, dim).unwrap();
                assert!(
                    rel(s.mass_integral(), 1.0 / dim as f64) < 1e-8,
                    "gamma {gamma} dim {dim}: {}",
                    s.mass_integral()
                );
            }
        }
    }
}
