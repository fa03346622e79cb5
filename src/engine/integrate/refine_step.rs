//! The step's volume-adaptive gas ([`crate::engine::refine`]): after a step, the gas
//! particles that have outgrown the layout's target volume are split and the rates
//! evaluated again.

use super::Simulation;
use crate::engine::refine;
use crate::physics::scheme;

impl<const D: usize> Simulation<D> {
    /// Splits the gas particles that have grown beyond the target volume of the layout
    /// ([`crate::engine::refine`]; with `refine.split` and a resolution field, one global
    /// step, planar geometry) and re-evaluates the rates at the new particles, so that the
    /// next step opens on them; within `refine.max_growth` times the initial count.
    pub(super) fn refine_particles(&mut self) {
        let Some(res) = &self.resolution else {
            return;
        };
        if !self.refine.split
            || self.stepping.levels > 0
            || self.geometry != scheme::Geometry::Planar
        {
            return;
        }
        let p = &self.particles;
        if self.counters.particles_initial == 0 {
            self.counters.particles_initial = p.n_real as u64;
        }
        let gas = self.gas_materials();
        let mut which = if self.refine.target == refine::Target::Interface {
            let heavy = refine::heavier_than_neighbours(p, &self.neighbours);
            // the hops only raise the target: none over the field's, none over theirs
            let over_field =
                refine::candidates(p, res, self.refine.ratio, &gas, None, Some(&heavy));
            if over_field.is_empty() {
                return;
            }
            let cap = refine::hop_cap(&res.field, D);
            let hops = refine::interface_hops(p, &self.neighbours, cap);
            refine::candidates(p, res, self.refine.ratio, &gas, Some(&hops), Some(&heavy))
        } else {
            refine::candidates(p, res, self.refine.ratio, &gas, None, None)
        };
        if which.is_empty() {
            return;
        }
        let room = (self.refine.max_growth * self.counters.particles_initial as f64) as usize;
        let per = (1usize << D) - 1;
        let allowed = room.saturating_sub(p.n_real) / per;
        if which.len() > allowed {
            self.counters.split_refused += (which.len() - allowed) as u64;
            which.truncate(allowed);
            if which.is_empty() {
                return;
            }
        }
        let mut next_id = p.id[..p.n_fixed_end].iter().copied().max().unwrap_or(0) + 1;
        let margin = self.wall.range();
        let n0 = self
            .smoothing
            .neighbours
            .unwrap_or_else(|| crate::physics::kernel::default_neighbours(D));
        refine::split(
            &mut self.particles,
            &which,
            &self.planes,
            margin,
            n0,
            &mut next_id,
        );
        self.counters.splits += which.len() as u64;
        let n = self.particles.n_real;
        self.h_old = self.particles.h[..n].to_vec();
        self.cands_valid = false;
        self.evaluate();
    }
}
