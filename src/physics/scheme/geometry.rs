//! Quasi-1D geometry (cylindrical and spherical symmetry of a 1D case): the symmetry and
//! the geometric factors that the planar SPH operators take.

use super::Rates;
use crate::engine::particles::Particles;
use serde::{Deserialize, Serialize};

/// Symmetry of a 1D problem (docs/equations.md).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Geometry {
    /// Slab symmetry (plain 1D, and always in 2D/3D).
    #[default]
    Planar,
    /// Cylindrical symmetry: x is the radius, n = 1.
    Cylindrical,
    /// Spherical symmetry: x is the radius, n = 2.
    Spherical,
}

impl Geometry {
    /// Exponent n of the geometric source terms.
    pub fn n(self) -> f64 {
        match self {
            Geometry::Planar => 0.0,
            Geometry::Cylindrical => 1.0,
            Geometry::Spherical => 2.0,
        }
    }

    /// Measure factor of a shell: 1, 2 pi r, 4 pi r^2 (true mass = factor(r0) x 1D mass).
    pub fn measure(self, r: f64) -> f64 {
        match self {
            Geometry::Planar => 1.0,
            Geometry::Cylindrical => 2.0 * std::f64::consts::PI * r.abs(),
            Geometry::Spherical => 4.0 * std::f64::consts::PI * r * r,
        }
    }
}

/// Quasi-1D cylindrical/spherical symmetry with the planar SPH operators (docs/equations.md).
///
/// Particles keep their planar (1D) mass `m = rho0 dr0`. The SPH sums use the planar
/// density `rho* = rho g` with `g = (r/r0)^n`, while `rho` is the true density, so that
/// `Drho/Dt = (1/g) Drho*/Dt - n rho v / r` (the continuity equation with the geometric
/// term), `Dv/Dt = -(1/rho) dp/dr = g x (planar SPH acceleration)` (no geometric term), and
/// `De/Dt = g x (planar SPH energy rate) - n p v / (rho r)`.
pub struct GeoFactors<'a> {
    /// The exponent n.
    pub n: f64,
    /// `g_j = (r_j / r0_j)^n` for every particle (ghosts: their source's).
    pub g: &'a [f64],
}

impl GeoFactors<'_> {
    /// Turns the planar SPH rates of particle `i` (sums with planar densities) into the
    /// quasi-1D ones: `Dv/Dt = g (planar)`, `De/Dt = g (planar) - n p v/(rho r)`,
    /// `Drho/Dt = (planar)/g - n rho v/r`, `div v += n v/r` (docs/equations.md). Shared by
    /// every scheme. `hoop`, where a scheme gives it, replaces the energy source
    /// `-n p v/(rho r)` by that scheme's pair form of it (J/kg/s), which makes the total
    /// energy exact ([`GeoFactors::hoop_weight`]).
    #[inline(always)]
    pub fn add_sources<const D: usize>(
        &self,
        i: usize,
        p: &Particles<D>,
        acc: &mut Rates<D>,
        hoop: Option<f64>,
    ) {
        let gi = self.g[i];
        let r = p.x[i][0];
        let vr_over_r = if r > 0.0 { p.v[i][0] / r } else { 0.0 };
        for k in 0..D {
            acc.dv[k] *= gi;
        }
        acc.de = gi * acc.de + hoop.unwrap_or_else(|| -self.n * p.p[i] / p.rho[i] * vr_over_r);
        acc.drho = acc.drho / gi - self.n * p.rho[i] * vr_over_r;
        acc.divv += self.n * vr_over_r;
    }

    /// The shell measure up to its constant, `|x|^n` (so `A_i - A_j` of a pair, over the
    /// initial measure `A0_i = A_i / g_i`, is `(|x_i|^n - |x_j|^n) g_i / |x_i|^n`).
    #[inline(always)]
    pub fn area(&self, x: f64) -> f64 {
        let r = x.abs();
        if self.n == 2.0 {
            r * r
        } else if self.n == 1.0 {
            r
        } else {
            r.powf(self.n)
        }
    }

    /// `g_i / |x_i|^n = 1 / |x0_i|^n`: the factor that turns a sum of `(A_i - A_j)` terms
    /// into one per unit initial measure of particle `i` (0 for a particle at the axis).
    #[inline(always)]
    pub fn hoop_weight(&self, i: usize, x: f64) -> f64 {
        let a = self.area(x);
        if a > 0.0 {
            self.g[i] / a
        } else {
            0.0
        }
    }
}
