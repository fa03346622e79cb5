//! Structure-of-arrays particle store, generic over the dimension `D`.
//!
//! Layout of every array: `[0, n_real)` real particles that evolve, `[n_real, n_fixed_end)`
//! fixed particles (they take part in the sums but never move or change, e.g. the ends of
//! a shock tube or type-I wall particles), then `[n_fixed_end, len)` ghost (mirror)
//! particles, rebuilt every step by [`crate::engine::boundary`].

use crate::vector::Vector;
use serde::{Deserialize, Serialize};

/// Particle state in SI units. Fields are public on purpose: physics modules are small
/// functions over these arrays. Serialisable for checkpoints (the vectors flattened,
/// [`flat_vectors`]).
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct Particles<const D: usize> {
    /// Position, m.
    #[serde(with = "flat_vectors")]
    pub x: Vec<Vector<D>>,
    /// Velocity, m/s.
    #[serde(with = "flat_vectors")]
    pub v: Vec<Vector<D>>,
    /// Mass, kg (per m^(3-D) in 1D and 2D).
    pub m: Vec<f64>,
    /// Density, kg/m^3 (per m^(3-D)).
    pub rho: Vec<f64>,
    /// Specific internal energy, J/kg.
    pub e: Vec<f64>,
    /// Smoothing length, m.
    pub h: Vec<f64>,
    /// Pressure, Pa (from the EOS).
    pub p: Vec<f64>,
    /// Sound speed, m/s (from the EOS).
    pub c: Vec<f64>,
    /// Material index into the case's material table.
    pub mat: Vec<u16>,
    /// Stable identity of the particle (index at creation), kept through reordering.
    pub id: Vec<u32>,
    /// Time at which an explosive particle is reached by the detonation front, s
    /// (`f64::INFINITY` for particles that never burn or are not explosive).
    pub t_burn: Vec<f64>,
    /// For ghosts: index of the real particle they mirror (`u32::MAX` otherwise).
    pub src: Vec<u32>,
    /// Number of real particles.
    pub n_real: usize,
    /// End of the fixed block (`n_real + number of fixed particles`).
    pub n_fixed_end: usize,
}

/// `Vec<[f64; D]>` as one flat `Vec<f64>` (serde derives no array impl for a generic `D`).
pub mod flat_vectors {
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    pub fn serialize<S: Serializer, const D: usize>(
        v: &[[f64; D]],
        s: S,
    ) -> Result<S::Ok, S::Error> {
        v.iter()
            .flat_map(|a| a.iter().copied())
            .collect::<Vec<f64>>()
            .serialize(s)
    }

    pub fn deserialize<'de, De: Deserializer<'de>, const D: usize>(
        d: De,
    ) -> Result<Vec<[f64; D]>, De::Error> {
        let flat = Vec::<f64>::deserialize(d)?;
        if D == 0 || flat.len() % D != 0 {
            return Err(serde::de::Error::custom(format!(
                "{} numbers do not make vectors of {D}",
                flat.len()
            )));
        }
        Ok(flat
            .chunks_exact(D)
            .map(|c| std::array::from_fn(|k| c[k]))
            .collect())
    }
}

/// One particle's initial state, used when building a case.
#[derive(Debug, Clone, Copy)]
pub struct Seed<const D: usize> {
    pub x: Vector<D>,
    pub v: Vector<D>,
    pub m: f64,
    pub rho: f64,
    pub e: f64,
    pub h: f64,
    pub mat: u16,
    pub t_burn: f64,
}

impl<const D: usize> Particles<D> {
    /// Builds the store from real and fixed seeds.
    pub fn from_seeds(real: &[Seed<D>], fixed: &[Seed<D>]) -> Self {
        let mut p = Particles::<D>::default();
        for s in real.iter().chain(fixed.iter()) {
            p.push(s, u32::MAX);
        }
        p.n_real = real.len();
        p.n_fixed_end = real.len() + fixed.len();
        for (k, id) in p.id.iter_mut().enumerate() {
            *id = k as u32;
        }
        p
    }

    /// Appends one particle (used for seeds and ghosts); pressure and sound speed start at 0.
    pub fn push(&mut self, s: &Seed<D>, src: u32) {
        self.x.push(s.x);
        self.v.push(s.v);
        self.m.push(s.m);
        self.rho.push(s.rho);
        self.e.push(s.e);
        self.h.push(s.h);
        self.p.push(0.0);
        self.c.push(0.0);
        self.mat.push(s.mat);
        self.id.push(u32::MAX);
        self.t_burn.push(s.t_burn);
        self.src.push(src);
    }

    /// Total number of particles, ghosts included.
    pub fn len(&self) -> usize {
        self.x.len()
    }

    /// True when there is no particle at all.
    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }

    /// Heap memory held by the arrays (their capacities), bytes.
    pub fn heap_bytes(&self) -> usize {
        use std::mem::size_of;
        let v = size_of::<Vector<D>>();
        (self.x.capacity() + self.v.capacity()) * v
            + (self.m.capacity()
                + self.rho.capacity()
                + self.e.capacity()
                + self.h.capacity()
                + self.p.capacity()
                + self.c.capacity()
                + self.t_burn.capacity())
                * 8
            + self.mat.capacity() * 2
            + (self.id.capacity() + self.src.capacity()) * 4
    }

    /// Inserts `seeds` as real particles after the real block, before the fixed ones
    /// (which keep their identity, pressure and sound speed), with ids from `next_id` on
    /// (advanced); the ghosts are removed (the next evaluation rebuilds them).
    pub fn insert_real(&mut self, seeds: &[Seed<D>], next_id: &mut u32) {
        if seeds.is_empty() {
            return;
        }
        self.clear_ghosts();
        let at = self.n_real;
        let k = seeds.len();
        let fresh = |n| (0..n).map(|_| Default::default());
        fn splice<T: Clone>(v: &mut Vec<T>, at: usize, new: impl Iterator<Item = T>) {
            v.splice(at..at, new);
        }
        splice(&mut self.x, at, seeds.iter().map(|s| s.x));
        splice(&mut self.v, at, seeds.iter().map(|s| s.v));
        splice(&mut self.m, at, seeds.iter().map(|s| s.m));
        splice(&mut self.rho, at, seeds.iter().map(|s| s.rho));
        splice(&mut self.e, at, seeds.iter().map(|s| s.e));
        splice(&mut self.h, at, seeds.iter().map(|s| s.h));
        splice(&mut self.p, at, fresh(k));
        splice(&mut self.c, at, fresh(k));
        splice(&mut self.mat, at, seeds.iter().map(|s| s.mat));
        let first = *next_id;
        splice(&mut self.id, at, (0..k as u32).map(|j| first + j));
        *next_id += k as u32;
        splice(&mut self.t_burn, at, seeds.iter().map(|s| s.t_burn));
        splice(&mut self.src, at, std::iter::repeat_n(u32::MAX, k));
        self.n_real += k;
        self.n_fixed_end += k;
    }

    /// Removes all ghosts.
    pub fn clear_ghosts(&mut self) {
        let n = self.n_fixed_end;
        self.x.truncate(n);
        self.v.truncate(n);
        self.m.truncate(n);
        self.rho.truncate(n);
        self.e.truncate(n);
        self.h.truncate(n);
        self.p.truncate(n);
        self.c.truncate(n);
        self.mat.truncate(n);
        self.id.truncate(n);
        self.t_burn.truncate(n);
        self.src.truncate(n);
    }

    /// Puts the real particles in the order `order` (`order[k]`: the index of the particle
    /// that goes to place `k`, a permutation of `0..n_real`), after removing the ghosts
    /// (their sources' indices would be stale; the next evaluation rebuilds them).
    pub fn permute_real(&mut self, order: &[usize]) {
        use crate::engine::ordering::permute;
        debug_assert_eq!(order.len(), self.n_real);
        self.clear_ghosts();
        permute(&mut self.x, order);
        permute(&mut self.v, order);
        permute(&mut self.m, order);
        permute(&mut self.rho, order);
        permute(&mut self.e, order);
        permute(&mut self.h, order);
        permute(&mut self.p, order);
        permute(&mut self.c, order);
        permute(&mut self.mat, order);
        permute(&mut self.id, order);
        permute(&mut self.t_burn, order);
    }

    /// Appends a ghost: a copy of particle `i` at position `x` with velocity `v`.
    pub fn push_ghost(&mut self, i: usize, x: Vector<D>, v: Vector<D>) {
        let src = if i < self.n_real {
            i as u32
        } else {
            self.src[i]
        };
        self.x.push(x);
        self.v.push(v);
        self.m.push(self.m[i]);
        self.rho.push(self.rho[i]);
        self.e.push(self.e[i]);
        self.h.push(self.h[i]);
        self.p.push(self.p[i]);
        self.c.push(self.c[i]);
        self.mat.push(self.mat[i]);
        self.id.push(u32::MAX);
        self.t_burn.push(f64::INFINITY);
        self.src.push(src);
    }
}
