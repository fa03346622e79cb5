//! The dynamic state of a [`Simulation`] between two steps, for checkpoints: what the next
//! step reads that the case does not give (the particles, the rates of the last
//! evaluation, which the opening kick uses, the wall force's last state, time, step and
//! counters). Everything else is either static (rebuilt from the case) or rebuilt by the
//! next evaluation (grid, neighbour lists, ghosts' data, scratch), so that a simulation
//! restored into a freshly built one steps on exactly as the original.

use super::{Counters, Simulation};
use crate::engine::boundary::WallRepulsion;
use crate::engine::particles::Particles;
use crate::physics::scheme::Rates;
use serde::{Deserialize, Serialize};

/// [`Simulation`]'s state.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct SimState<const D: usize> {
    pub particles: Particles<D>,
    /// Rates of the real particles: `drho, de, divv, mu_max, v_rel_max, dln_rho_planar`,
    /// then `dv` (`D`), per particle.
    pub rates: Vec<f64>,
    pub rate_pairs: Vec<u32>,
    pub r0: Vec<f64>,
    pub geo: Vec<f64>,
    pub t: f64,
    pub step: u64,
    pub dt: f64,
    pub counters: Counters,
    pub h_max: f64,
    pub wall: WallRepulsion,
    pub wall_work: f64,
    pub dt_first: f64,
    pub evaluated: bool,
}

/// Scalars of a [`Rates`] in the order of [`SimState::rates`].
const RATE_SCALARS: usize = 6;

impl<const D: usize> Simulation<D> {
    /// The state to save (see the module doc). Individual time steps keep more state (the
    /// bins): a checkpoint is refused there by the caller.
    pub fn state(&self) -> SimState<D> {
        let mut rates = Vec::with_capacity(self.rates.len() * (RATE_SCALARS + D));
        for r in &self.rates {
            rates.extend([
                r.drho,
                r.de,
                r.divv,
                r.mu_max,
                r.v_rel_max,
                r.dln_rho_planar,
            ]);
            rates.extend_from_slice(&r.dv);
        }
        SimState {
            particles: self.particles.clone(),
            rates,
            rate_pairs: self.rates.iter().map(|r| r.pairs).collect(),
            r0: self.r0.clone(),
            geo: self.geo.clone(),
            t: self.t,
            step: self.step,
            dt: self.dt,
            counters: self.counters,
            h_max: self.h_max,
            wall: self.wall.clone(),
            wall_work: self.wall_work,
            dt_first: self.dt_first,
            evaluated: self.evaluated,
        }
    }

    /// Puts a saved state into this simulation, built from the same case; `Err` when the
    /// state does not fit it (inconsistent lengths).
    pub fn restore(&mut self, s: SimState<D>) -> Result<(), String> {
        let p = &s.particles;
        let n = p.m.len();
        let lens = [
            p.x.len(),
            p.v.len(),
            p.rho.len(),
            p.e.len(),
            p.h.len(),
            p.p.len(),
            p.c.len(),
            p.mat.len(),
            p.id.len(),
            p.t_burn.len(),
            p.src.len(),
        ];
        let rates_ok = s.rates.len() == s.rate_pairs.len() * (RATE_SCALARS + D);
        if lens.iter().any(|&l| l != n)
            || p.n_real > p.n_fixed_end
            || p.n_fixed_end > n
            || !rates_ok
        {
            return Err(format!(
                "the saved state is inconsistent ({n} particles, {} rates)",
                s.rate_pairs.len()
            ));
        }
        self.particles = s.particles;
        self.rates = s
            .rates
            .chunks_exact(RATE_SCALARS + D)
            .zip(&s.rate_pairs)
            .map(|(c, &pairs)| Rates::<D> {
                drho: c[0],
                de: c[1],
                divv: c[2],
                mu_max: c[3],
                v_rel_max: c[4],
                dln_rho_planar: c[5],
                dv: std::array::from_fn(|k| c[RATE_SCALARS + k]),
                pairs,
                // a diagnostic (the wall loads), recomputed by the next step's evaluation
                mirror_dv: [[0.0; D]; 2],
            })
            .collect();
        self.r0 = s.r0;
        self.geo = s.geo;
        self.t = s.t;
        self.step = s.step;
        self.dt = s.dt;
        self.counters = s.counters;
        self.h_max = s.h_max;
        self.wall = s.wall;
        self.wall_work = s.wall_work;
        self.dt_first = s.dt_first;
        self.evaluated = s.evaluated;
        Ok(())
    }
}
