//! Cubic spline smoothing kernel (Monaghan 1992), paper eq. (13), and its gradient, eq. (12).
//!
//! `W(S, h) = alpha_d * { 2/3 - S^2 + S^3/2        (0 <= S <= 1)
//!                       { (2 - S)^3 / 6             (1 <  S <= 2)
//!                       { 0                         (S > 2)`,  `S = r/h`,
//! with `alpha_d = 1/h, 15/(7 pi h^2), 3/(2 pi h^3)` in 1D, 2D, 3D. Support radius `2h`.

use std::f64::consts::PI;

/// Support radius of the kernel in units of `h` (lambda = 2 in the paper).
pub const SUPPORT: f64 = 2.0;

/// Normalisation constant `alpha_d * h^d` of eq. (13) for dimension `d` (1, 2 or 3).
#[inline(always)]
pub const fn sigma(d: usize) -> f64 {
    match d {
        1 => 1.0,
        2 => 15.0 / (7.0 * PI),
        _ => 3.0 / (2.0 * PI),
    }
}

/// `h^-d`, the dimensional factor of `alpha_d`.
#[inline(always)]
fn inv_h_pow<const D: usize>(h: f64) -> f64 {
    let ih = 1.0 / h;
    match D {
        1 => ih,
        2 => ih * ih,
        _ => ih * ih * ih,
    }
}

/// Kernel value `W(r, h)` in m^-D, eq. (13).
#[inline(always)]
pub fn w<const D: usize>(r: f64, h: f64) -> f64 {
    let ih = 1.0 / h;
    let s = r * ih;
    // both pieces evaluated and one selected: no branch to mispredict in the pair sums
    let inner = 2.0 / 3.0 - s * s + 0.5 * s * s * s;
    let t = (2.0 - s).max(0.0);
    let outer = t * t * t * (1.0 / 6.0);
    let f = if s < 1.0 { inner } else { outer };
    let ihd = match D {
        1 => ih,
        2 => ih * ih,
        _ => ih * ih * ih,
    };
    sigma(D) * ihd * f
}

/// Radial derivative `dW/dr` in m^-(D+1), from differentiating eq. (13).
#[inline(always)]
pub fn dw_dr<const D: usize>(r: f64, h: f64) -> f64 {
    let s = r / h;
    let f = if s < 1.0 {
        -2.0 * s + 1.5 * s * s
    } else if s < 2.0 {
        let t = 2.0 - s;
        -0.5 * t * t
    } else {
        0.0
    };
    sigma(D) * inv_h_pow::<D>(h) * f / h
}

/// `(1/r) dW/dr`, so that `grad_i W_ij = x_ij * grad_factor(r, h)`, eq. (12).
/// Finite at `r = 0` (the limit is `-2 alpha_d / h^(d+2)`).
#[inline(always)]
pub fn grad_factor<const D: usize>(r: f64, h: f64) -> f64 {
    grad_factor_ih::<D>(r, 1.0 / h)
}

/// [`grad_factor`] with the inverse smoothing length `ih = 1/h` given (saves divisions in
/// the pair loop): `(1/r) dW/dr = alpha_d h^-2 g(s)`, `g = -2 + 3s/2` (s < 1),
/// `-(2-s)^2/(2s)` (1 <= s < 2), 0 beyond.
#[inline(always)]
pub fn grad_factor_ih<const D: usize>(r: f64, ih: f64) -> f64 {
    let s = r * ih;
    if s >= 2.0 {
        return 0.0;
    }
    let g = if s < 1.0 {
        -2.0 + 1.5 * s
    } else {
        let t = 2.0 - s;
        -0.5 * t * t / s
    };
    let ih2 = ih * ih;
    let ihd = match D {
        1 => ih,
        2 => ih2,
        _ => ih2 * ih,
    };
    sigma(D) * ihd * ih2 * g
}

/// Volume of the unit ball in `d` dimensions (length 2 in 1D, pi in 2D, 4 pi / 3 in 3D).
pub fn unit_ball_volume(d: usize) -> f64 {
    match d {
        1 => 2.0,
        2 => PI,
        _ => 4.0 * PI / 3.0,
    }
}

/// Coefficient `c_d` of eq. (20): 1/4, (1/(4 pi))^(1/2), (3/(32 pi))^(1/3). It is the `h`
/// for which `N` particles of volume `m/rho` fill the support ball of radius `2h`.
pub fn c_d(d: usize) -> f64 {
    match d {
        1 => 0.25,
        2 => (1.0 / (4.0 * PI)).sqrt(),
        _ => (3.0 / (32.0 * PI)).cbrt(),
    }
}

/// `x^(1/d)` for dimension `d` as `x`, `sqrt(x)` or `cbrt(x)`. Not `powf(1/d)`: where
/// `d` is a constant the compiler may turn `pow(x, 0.5)` into `sqrt(x)`, and the two
/// differ in the last bit for a few `x` (libm's `pow` is not correctly rounded), so that
/// one case built through two call sites (`run` and `sweep`) started from initial
/// smoothing lengths one ulp apart and ended in different states (issue 15).
#[inline]
pub fn root_d(x: f64, d: usize) -> f64 {
    match d {
        1 => x,
        2 => x.sqrt(),
        _ => x.cbrt(),
    }
}

/// Default target neighbour count `N0` (self included): the paper's 5 and 21 (section 4.4)
/// in 1D and 2D, and 81 in 3D instead of its 57. On a cubic lattice at rest eq. (20) with
/// 57 gives `h = 1.19` spacings, and the lattice is linearly unstable there: a uniform gas
/// at rest in a box of symmetry planes grew velocities from round-off to 2 % of its sound
/// speed within 800 steps, at every Courant number tried down to 0.2 (as Dehnen & Aly
/// 2012, MNRAS 425, find for the cubic spline at small `h`). It stays at rest for `N0`
/// between about 66 and 100 (`h = 1.25 - 1.44` spacings); 81 is the lattice count of
/// that band's middle (`h = 1.34`, near the 2D `1.29`). Pinned by the static-box tests
/// (tests/multimaterial.rs).
pub fn default_neighbours(d: usize) -> usize {
    match d {
        1 => 5,
        2 => 21,
        _ => 81,
    }
}

/// Initial smoothing length, eq. (20): `h0 = c_d (N0 m / rho0)^(1/d)` for equal
/// neighbour masses `m` (kg, or kg/m^(3-d)) and density `rho0`.
pub fn initial_h(d: usize, n0: usize, m: f64, rho0: f64) -> f64 {
    let vol = n0 as f64 * m / rho0;
    c_d(d) * root_d(vol, d)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Integral of W over R^D by a midpoint rule in radial shells, compared with 1.
    fn normalisation<const D: usize>(h: f64) -> f64 {
        let n = 20000;
        let rmax = 2.0 * h;
        let dr = rmax / n as f64;
        let mut s = 0.0;
        for k in 0..n {
            let r = (k as f64 + 0.5) * dr;
            let shell = match D {
                1 => 2.0,
                2 => 2.0 * PI * r,
                _ => 4.0 * PI * r * r,
            };
            s += w::<D>(r, h) * shell * dr;
        }
        s
    }

    #[test]
    fn kernel_is_normalised_in_1d_2d_3d() {
        for h in [0.01, 0.7, 3.0] {
            assert!((normalisation::<1>(h) - 1.0).abs() < 1e-7);
            assert!((normalisation::<2>(h) - 1.0).abs() < 1e-7);
            assert!((normalisation::<3>(h) - 1.0).abs() < 1e-7);
        }
    }

    /// Lattice sum sum_j W(x_j) dx^D = 1 on a uniform lattice (a discrete check, 2D).
    #[test]
    fn lattice_sum_is_close_to_one() {
        let dx = 1.0;
        let h = 1.3 * dx;
        let mut s = 0.0;
        for i in -4i32..=4 {
            for j in -4i32..=4 {
                let r = ((i * i + j * j) as f64).sqrt() * dx;
                s += w::<2>(r, h) * dx * dx;
            }
        }
        assert!((s - 1.0).abs() < 0.01, "lattice sum {s}");
    }

    fn check_gradient<const D: usize>() {
        let h = 0.37;
        for k in 1..200 {
            let r = k as f64 * 0.0041;
            let eps = 1e-6;
            let fd = (w::<D>(r + eps, h) - w::<D>(r - eps, h)) / (2.0 * eps);
            let an = dw_dr::<D>(r, h);
            assert!(
                (fd - an).abs() <= 1e-6 * an.abs().max(1e-3 * sigma(D) / h.powi(D as i32 + 1)),
                "D={D} r={r}: fd {fd} analytic {an}"
            );
            let gf = grad_factor::<D>(r, h) * r;
            assert!((gf - an).abs() <= 1e-12 * an.abs().max(1.0));
        }
    }

    #[test]
    fn gradient_matches_finite_difference() {
        check_gradient::<1>();
        check_gradient::<2>();
        check_gradient::<3>();
    }

    #[test]
    fn eq20_gives_the_lattice_neighbour_counts() {
        // On a unit lattice (m/rho = 1) count sites strictly inside 2 h0: 5, 21, 81.
        for d in 1..=3usize {
            let n0 = default_neighbours(d);
            let h = initial_h(d, n0, 1.0, 1.0);
            let r2max = (2.0 * h) * (2.0 * h);
            let mut count = 0;
            let lim = 4i32;
            let range = -lim..=lim;
            for i in range.clone() {
                for j in if d >= 2 { range.clone() } else { 0..=0 } {
                    for k in if d >= 3 { range.clone() } else { 0..=0 } {
                        if ((i * i + j * j + k * k) as f64) < r2max {
                            count += 1;
                        }
                    }
                }
            }
            assert_eq!(count, n0, "dimension {d}, h0 = {h}");
        }
    }
}
