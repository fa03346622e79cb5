//! Quasi-1D bookkeeping of the simulation (cylindrical and spherical symmetry of a 1D
//! case, docs/equations.md; the factors are [`crate::physics::scheme::GeoFactors`]):
//! the initial radii, the factors `g = (r/r0)^n` at the current state, and the true-mass
//! weights of the diagnostics (mass, energies), which are 1 in planar geometry.

use crate::engine::integrate::Simulation;
use crate::physics::scheme;
use crate::vector::norm2;

impl<const D: usize> Simulation<D> {
    /// Sets the quasi-1D geometry (1D only); records the initial radii.
    pub fn set_geometry(&mut self, g: scheme::Geometry) {
        self.geometry = g;
        self.r0 = self.particles.x[..self.particles.n_fixed_end]
            .iter()
            .map(|x| x[0].abs())
            .collect();
    }

    /// Fills `g = (r/r0)^n` for all particles (ghosts take their source's); false when
    /// planar.
    pub(super) fn update_geo(&mut self) -> bool {
        if self.geometry == scheme::Geometry::Planar || D != 1 {
            return false;
        }
        let n = self.geometry.n();
        let p = &self.particles;
        self.geo.clear();
        for i in 0..p.len() {
            let k = if i < p.n_fixed_end {
                i
            } else {
                p.src[i] as usize
            };
            let r0 = self.r0[k];
            let r = p.x[k][0].abs();
            // an integer power by multiplication (see kernel::root_d on powf)
            let q = r / r0;
            let g = match n as i32 {
                1 => q,
                2 => q * q,
                _ => q.powf(n),
            };
            self.geo.push(if r0 > 0.0 { g } else { 1.0 });
        }
        true
    }

    /// True-mass weight of particle i: 1 (planar) or the shell measure at r0.
    #[inline]
    fn weight(&self, i: usize) -> f64 {
        if self.geometry == scheme::Geometry::Planar {
            1.0
        } else {
            self.geometry.measure(self.r0[i])
        }
    }

    /// Total mass of the real particles, kg (per m^(3-D) in planar 1D/2D).
    pub fn total_mass(&self) -> f64 {
        (0..self.particles.n_real)
            .map(|i| self.weight(i) * self.particles.m[i])
            .sum()
    }

    /// Kinetic and internal energy of the real particles, J (per m^(3-D) when planar).
    pub fn energies(&self) -> (f64, f64) {
        let p = &self.particles;
        let mut ek = 0.0;
        let mut ei = 0.0;
        for i in 0..p.n_real {
            let m = self.weight(i) * p.m[i];
            ek += 0.5 * m * norm2(&p.v[i]);
            ei += m * p.e[i];
        }
        (ek, ei)
    }

    /// Mass of each material among the real particles, kg (per m^(3-D)).
    pub fn mass_by_material(&self) -> Vec<f64> {
        let mut out = vec![0.0; self.materials.len()];
        let p = &self.particles;
        for i in 0..p.n_real {
            out[p.mat[i] as usize] += self.weight(i) * p.m[i];
        }
        out
    }
}
