//! The one place that owns the time loop: leapfrog integration, eq. (18), with the time
//! step (19) as corrected in docs/pitfalls.md.
//!
//! The leapfrog is written in its kick-drift-kick form, which is eq. (18) with the
//! half-step velocities made explicit and allows a variable step:
//! `v(n+1/2) = v(n) + dt/2 a(n)`, `x(n+1) = x(n) + dt v(n+1/2)`, then the rates at n+1 are
//! evaluated with the predicted `v*, rho*, e* = (.)(n+1/2) + dt/2 (rate at n)`, and
//! `(.)(n+1) = (.)(n+1/2) + dt/2 (rate at n+1)`. Density and energy are advanced the same way,
//! except that with a kernel-sum density the density is not integrated: it is the sum at
//! x(n+1) computed by the evaluation. How the density is updated is the scheme's
//! [`DensityPlan`] ([`SchemeParams::density_plan`]), which the loop follows.
//!
//! The loop calls, and decides nothing of: the scheme's rates ([`SchemeParams::rates`]),
//! the boundaries' ghosts, force and crossing rules ([`crate::engine::boundary`]), the
//! burn model ([`detonation::burn_state`], [`detonation::hold_unburnt`]), the step control
//! ([`crate::engine::step_control`]) and the quasi-1D bookkeeping
//! ([`crate::engine::geometry`]).

use crate::engine::boundary::{self, Plane, WallRepulsion};
use crate::engine::neighbors::{self, Candidates, Grid, NeighbourList};
use crate::engine::ordering;
use crate::engine::particles::Particles;
use crate::engine::refine::{RefineParams, Resolution};
use crate::engine::smoothing::{self, SmoothingMode, SmoothingParams};
use crate::engine::timebins::TimeBins;
use crate::engine::timing::{Lap, PhaseTimes};
use crate::physics::detonation;
use crate::physics::eos::EquationOfState;
use crate::physics::material::Material;
use crate::physics::scheme::{self, DensityPlan, Rates, SchemeParams};
use crate::vector::Vector;
use serde::{Deserialize, Serialize};

use crate::engine::step_control;

use crate::engine::step_control::StepParams;

/// Counters of the safeguards that changed the solution (reported in the summary).
#[derive(Debug, Clone, Copy, Default, Serialize, Deserialize, PartialEq)]
pub struct Counters {
    /// EOS evaluations whose c^2 fell below the floor (burnt or non-inert material only).
    pub c2_clamped: u64,
    /// Particle updates in which a bound on `h` was applied.
    pub h_bound_hits: u64,
    /// Particles reflected back across a symmetry plane.
    pub plane_reflections: u64,
    /// Particle updates whose internal energy was clipped at zero.
    pub e_clipped: u64,
    /// Particle updates whose pressure was clipped by a cavitation cut-off.
    pub p_clipped: u64,
    /// Energy added by clipping negative internal energies at zero, J/m^(3-d) (planar
    /// mass, without the quasi-1D shell factor).
    pub e_clip_energy: f64,
    /// Density floor (`DensityPlan::Floor`): particle updates given their number density
    /// outright or lifted to the same-material summation density.
    pub rho_resummed: u64,
    /// Individual time steps: particles woken by the limiter (their step cut short).
    #[serde(default)]
    pub woken: u64,
    /// Individual time steps: particle updates whose stable step was below one tick of
    /// the cycle (they took the tick).
    #[serde(default)]
    pub dt_under_resolved: u64,
    /// Volume-adaptive gas ([`crate::engine::refine`]): particles split into `2^D`.
    #[serde(default)]
    pub splits: u64,
    /// Splits not made because the real particles would have exceeded
    /// `refine.max_growth` times their initial number.
    #[serde(default)]
    pub split_refused: u64,
    /// The real particles' initial number, which `refine.max_growth` refers to.
    #[serde(default)]
    pub particles_initial: u64,
}

/// A simulation that went unphysical, where and when; or, with no position, one that
/// stopped for a reason that belongs to no particle (`time.max_steps` reached).
#[derive(Debug, Clone, thiserror::Error)]
pub struct Unphysical {
    pub step: u64,
    pub t: f64,
    pub id: u32,
    /// The particle's position, m (empty: no particle is at fault).
    pub position: Vec<f64>,
    pub what: String,
}

impl std::fmt::Display for Unphysical {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let (step, t, what) = (self.step, self.t, &self.what);
        if self.position.is_empty() {
            write!(f, "stopped at step {step}, t = {t:.6e} s: {what}")
        } else {
            write!(
                f,
                "unphysical state at step {step}, t = {t:.6e} s: particle {} at {:?}: {what}",
                self.id, self.position
            )
        }
    }
}

/// Everything the time loop needs; the state is public for observers and outputs.
pub struct Simulation<const D: usize> {
    pub particles: Particles<D>,
    pub materials: Vec<Material>,
    pub scheme: SchemeParams,
    pub smoothing: SmoothingParams,
    pub stepping: StepParams,
    pub planes: Vec<Plane>,
    /// Quasi-1D symmetry (planar unless a 1D case says otherwise).
    pub geometry: scheme::Geometry,
    /// Initial radius of every real and fixed particle, m (quasi-1D geometry).
    pub r0: Vec<f64>,
    /// `g = (r/r0)^n` of every particle at the current state ([`crate::engine::geometry`]).
    pub(super) geo: Vec<f64>,
    /// Current time, s.
    pub t: f64,
    /// Steps taken.
    pub step: u64,
    /// Last step size, s.
    pub dt: f64,
    /// The particle and the criterion that set the stable step of the last step.
    pub dt_limiter: (usize, &'static str),
    pub counters: Counters,
    /// Rates of the real particles at the current state.
    pub rates: Vec<Rates<D>>,
    /// Grid over all particles at the current state (valid after `evaluate`).
    pub grid: Grid<D>,
    /// Largest smoothing length over all particles at the current state, m.
    pub h_max: f64,
    /// Interacting pairs of the real particles at the current state.
    pub neighbours: NeighbourList,
    /// Candidate partners of the smoothing-length correction (adaptive `h`).
    cands: Candidates,
    /// Whether `cands` holds this evaluation's candidates.
    cands_valid: bool,
    /// Pair interactions in the last evaluation.
    pub pairs: u64,
    /// Real particles evaluated (and kicked) in the last step: all of them with one global
    /// step, the active ones with individual steps.
    pub updates: u64,
    /// Individual time steps ([`crate::engine::timebins`]; `stepping.levels > 0`).
    pub bins: TimeBins,
    woken: Vec<(usize, f64)>,
    /// Wall-clock seconds spent in each phase of the step so far.
    pub timing: PhaseTimes,
    scratch: Vec<f64>,
    h_old: Vec<f64>,
    v_half: Vec<Vector<D>>,
    rho_half: Vec<f64>,
    e_half: Vec<f64>,
    /// The type-I repulsion of the walls, its constants and its step limit.
    pub(super) wall: WallRepulsion,
    /// Work done by the wall repulsion so far, J/m^(3-d) (diagnostic).
    pub wall_work: f64,
    /// Mean acceleration of each real particle by the wall repulsion over the last step
    /// when it acts in the drift (its velocity change there over the step), m/s^2.
    drift_wall_dv: Vec<Vector<D>>,
    /// The density floor's targets at the current positions (`DensityPlan::Floor`).
    floor: Vec<(f64, bool)>,
    /// How the density is updated, as decided by the scheme at the last evaluation.
    density_plan: DensityPlan,
    evaluated: bool,
    dt_first: f64,
    /// Volume-adaptive gas ([`crate::engine::refine`]); off by default.
    pub refine: RefineParams,
    /// The target volumes of the splitting (the layout's spacing field).
    pub resolution: Option<Resolution>,
}

impl<const D: usize> Simulation<D> {
    /// Creates a simulation from particles at t = 0.
    pub fn new(
        particles: Particles<D>,
        materials: Vec<Material>,
        scheme: SchemeParams,
        smoothing: SmoothingParams,
        stepping: StepParams,
        planes: Vec<Plane>,
    ) -> Self {
        Simulation {
            particles,
            materials,
            scheme,
            smoothing,
            stepping,
            planes,
            geometry: scheme::Geometry::Planar,
            r0: Vec::new(),
            geo: Vec::new(),
            t: 0.0,
            step: 0,
            dt: 0.0,
            dt_limiter: (0, "none"),
            counters: Counters::default(),
            rates: Vec::new(),
            grid: Grid::default(),
            h_max: 0.0,
            neighbours: NeighbourList::default(),
            cands: Candidates::default(),
            cands_valid: false,
            pairs: 0,
            updates: 0,
            bins: TimeBins::default(),
            woken: Vec::new(),
            timing: PhaseTimes::default(),
            scratch: Vec::new(),
            h_old: Vec::new(),
            v_half: Vec::new(),
            rho_half: Vec::new(),
            e_half: Vec::new(),
            floor: Vec::new(),
            density_plan: DensityPlan::Continuity,
            wall: WallRepulsion::default(),
            wall_work: 0.0,
            drift_wall_dv: Vec::new(),
            evaluated: false,
            dt_first: 0.0,
            refine: RefineParams::default(),
            resolution: None,
        }
    }

    /// Heap memory held by the simulation's state and work arrays, bytes (particles,
    /// grid, candidate and pair lists, rates and the leapfrog's half-step arrays).
    pub fn heap_bytes(&self) -> usize {
        use std::mem::size_of;
        self.particles.heap_bytes()
            + self.grid.heap_bytes()
            + self.neighbours.heap_bytes()
            + self.cands.heap_bytes()
            + self.rates.capacity() * size_of::<Rates<D>>()
            + (self.scratch.capacity()
                + self.h_old.capacity()
                + self.rho_half.capacity()
                + self.e_half.capacity()
                + self.r0.capacity()
                + self.geo.capacity())
                * 8
            + self.v_half.capacity() * size_of::<Vector<D>>()
            + self.floor.capacity() * 16
    }

    /// Per material: whether its EOS is a gas (the chamber gas and the products).
    pub fn gas_materials(&self) -> Vec<bool> {
        self.materials.iter().map(|m| m.eos.is_gas()).collect()
    }

    /// [`Simulation::gas_materials`] as bits: bit `k` set for a gas material `k < 64`.
    fn gas_mask(&self) -> u64 {
        self.gas_materials()
            .iter()
            .enumerate()
            .filter(|&(k, &g)| k < 64 && g)
            .fold(0, |mask, (k, _)| mask | 1 << k)
    }

    /// Pressure and sound speed of real and fixed particles from their EOS, or from the
    /// burn model while a particle is explosive ([`detonation::burn_state`]; an explosive
    /// particle not yet reached by the front is inert: p = 0, c = 0, unless the model says
    /// otherwise).
    fn update_eos(&mut self) {
        let p = &mut self.particles;
        let floor = self.stepping.c2_floor;
        let mut clamped = 0u64;
        let mut clipped = 0u64;
        let solid_c = self.scheme.kind == scheme::SchemeKind::Riemann;
        for i in 0..p.n_fixed_end {
            let mat = &self.materials[p.mat[i] as usize];
            if let Some((pr, c)) =
                detonation::burn_state(self.scheme.unburnt, mat, p, i, self.t, floor, solid_c)
            {
                p.p[i] = pr;
                p.c[i] = c;
                continue;
            }
            let (mut pr, c, cl) = mat.eos.state(p.rho[i], p.e[i], floor);
            if let Some(pmin) = mat.p_min {
                if pr < pmin {
                    pr = pmin;
                    clipped += 1;
                }
            }
            p.p[i] = pr;
            p.c[i] = c;
            // the inert material's zero sound speed is by design, not a clamp
            clamped += (cl && !mat.eos.is_inert()) as u64;
        }
        self.counters.c2_clamped += clamped;
        self.counters.p_clipped += clipped;
    }

    /// Copies the sources' state into the ghosts and rebuilds the neighbour lists.
    fn refresh_neighbours(&mut self) {
        let mut lap = Lap::start();
        boundary::refresh_ghosts(&mut self.particles);
        self.h_max = self.particles.h.iter().cloned().fold(0.0, f64::max);
        self.timing.ghosts_s += lap.lap();
        let p = &self.particles;
        if self.cands_valid {
            self.neighbours
                .rebuild_from(&self.grid, &self.cands, &p.x, &p.h, p.n_real);
        } else {
            self.neighbours.rebuild(&self.grid, &p.x, &p.h, p.n_real);
        }
        self.timing.neighbours_s += lap.lap();
    }

    /// Builds ghosts and the grid, corrects `h`, and evaluates the rates at the current state.
    pub fn evaluate(&mut self) {
        self.evaluate_with(None);
    }

    /// [`Simulation::evaluate`] for the real particles marked in `active` only (all without
    /// it): the others keep their `h` and the rates of their last evaluation, and serve as
    /// neighbours with their predicted state (individual time steps).
    fn evaluate_with(&mut self, active: Option<&[bool]>) {
        let is_active = |i: usize| active.is_none_or(|a| a[i]);
        // which materials are gases (the volume floor on h, the gas number density)
        self.scheme.gas_mask = self.gas_mask();
        if self.h_old.len() != self.particles.n_real {
            self.h_old = self.particles.h[..self.particles.n_real].to_vec();
        }
        // the largest support 2h each real or fixed particle can have in this evaluation
        // (h is bounded per step, engine::smoothing), which decides the ghosts needed
        let adaptive = self.smoothing.mode != SmoothingMode::Fixed;
        let mut support = std::mem::take(&mut self.scratch);
        support.clear();
        let p = &self.particles;
        support.extend((0..p.n_fixed_end).map(|i| {
            if adaptive && i < p.n_real && is_active(i) {
                2.0 * p.h[i].max(smoothing::h_upper(&self.smoothing, self.h_old[i]))
            } else {
                2.0 * p.h[i]
            }
        }));
        let mut lap = Lap::start();
        self.update_eos();
        self.timing.eos_s += lap.lap();
        boundary::build_ghosts_within(&mut self.particles, &self.planes, &support);
        self.scratch = support;
        self.timing.ghosts_s += lap.lap();
        let cell = neighbors::cell_size(&self.particles.h);
        self.grid.rebuild(&self.particles.x, cell);
        self.cands_valid = false;
        self.timing.grid_s += lap.lap();
        // the scheme decides how the density is updated; the loop follows its plan
        let plan = self.scheme.density_plan();
        self.density_plan = plan;
        if self.smoothing.mode != SmoothingMode::Fixed || active.is_some() {
            // one candidate gather for the h correction and every pair list of the step
            smoothing::gather_candidates(
                &mut self.cands,
                &self.grid,
                &self.particles.x,
                &self.particles.h,
                &self.h_old,
                &self.smoothing,
                active,
            );
            self.cands_valid = true;
            self.timing.neighbours_s += lap.lap();
        }
        match self.smoothing.mode {
            SmoothingMode::Adaptive => {
                let hits = smoothing::correct(
                    &mut self.particles,
                    &self.cands,
                    &self.h_old,
                    &self.smoothing,
                );
                self.counters.h_bound_hits += hits as u64;
                self.timing.smoothing_s += lap.lap();
            }
            SmoothingMode::Density => {
                // with a kernel-sum density: two fixed-point sweeps rho(h) -> h(rho)
                for _ in 0..if plan.is_sum() { 2 } else { 1 } {
                    if plan.is_sum() {
                        self.refresh_neighbours();
                        lap.lap();
                        scheme::summation_density(&mut self.particles, &self.neighbours);
                        self.timing.density_s += lap.lap();
                    }
                    let hits =
                        smoothing::from_density(&mut self.particles, &self.h_old, &self.smoothing);
                    self.counters.h_bound_hits += hits as u64;
                    self.timing.smoothing_s += lap.lap();
                }
            }
            SmoothingMode::Fixed => {}
        }
        self.refresh_neighbours();
        lap.lap();
        let gas = self.gas_materials();
        let rho0: Vec<Option<f64>> = self.materials.iter().map(|m| m.rho0).collect();
        let quasi_1d = self.update_geo();
        if let Some(changed) = plan.apply(
            &mut self.particles,
            &self.neighbours,
            scheme::DensityMaterials {
                gas: &gas,
                rho0: &rho0,
                mass_weighted: self.refine.split,
            },
            &mut self.floor,
            quasi_1d.then_some(&self.geo[..]),
        ) {
            self.counters.rho_resummed += changed as u64;
            self.update_eos();
            boundary::refresh_ghosts(&mut self.particles);
        }
        self.timing.density_s += lap.lap();
        let geo = quasi_1d.then(|| scheme::GeoFactors {
            n: self.geometry.n(),
            g: &self.geo,
        });
        self.scheme.rates(
            &self.particles,
            &self.neighbours,
            geo.as_ref(),
            &self.floor,
            &mut self.scratch,
            &mut self.rates,
        );
        self.timing.rates_s += lap.lap();
        let nl = &self.neighbours;
        // one global step: the wall force in the sub-cycled drift (r-RESPA)
        self.wall.set_subcycle(self.stepping.levels == 0);
        self.wall.apply(
            &self.planes,
            &self.particles,
            &self.materials,
            self.stepping.courant,
            &mut self.rates,
            |i| nl.listed(i),
        );
        // unreacted explosive held at rest (UnburntModel::Hold)
        detonation::hold_unburnt(
            self.scheme.unburnt,
            &self.particles,
            self.t,
            &mut self.rates,
            |i| nl.listed(i),
        );
        let listed = (0..self.particles.n_real).filter(|&i| nl.listed(i));
        (self.pairs, self.updates) = listed.fold((0, 0), |(pairs, n), i| {
            (pairs + self.rates[i].pairs as u64, n + 1)
        });
        self.timing.walls_s += lap.lap();
        self.evaluated = true;
    }

    /// Time step: eq. (19) corrected, with the other criteria of
    /// [`step_control::stable_dt_limiter`].
    pub fn stable_dt(&self) -> f64 {
        self.stable_dt_limiter().0
    }

    /// The stable step with the particle and the criterion that set it
    /// ([`step_control::stable_dt_limiter`]).
    pub fn stable_dt_limiter(&self) -> (f64, usize, &'static str) {
        step_control::stable_dt_limiter(
            &self.particles,
            &self.rates,
            &self.materials,
            &self.scheme,
            &self.stepping,
            self.t,
            self.wall.step_limit(),
        )
    }

    /// Advances by one step of at most `dt_limit` seconds; returns the step taken.
    ///
    /// With individual time steps (`stepping.levels > 0`, [`crate::engine::timebins`]) a
    /// step is one substep of a cycle: the particles whose steps end at its end are
    /// evaluated and kicked, the others drift. `dt_limit` then bounds the cycle that
    /// starts at this call (if the last one has ended), which ends with every particle
    /// synchronised.
    pub fn advance(&mut self, dt_limit: f64) -> Result<f64, Unphysical> {
        let dt = if self.stepping.levels > 0 {
            self.step_block(dt_limit)?
        } else {
            self.step_once(dt_limit)?
        };
        Ok(dt)
    }

    /// Whether every particle is at the same time with its rates evaluated there (always
    /// with one global step; at the end of each cycle with individual steps).
    pub fn synchronised(&self) -> bool {
        self.stepping.levels == 0 || self.bins.synchronised()
    }

    /// A step that collapsed by many orders of magnitude means a particle is running away:
    /// the diagnostic, if `dt` (set by particle `who`, criterion `why`) did.
    fn collapsed(&mut self, dt: f64, who: usize, why: &str) -> Result<(), Unphysical> {
        if self.dt_first == 0.0 {
            self.dt_first = dt;
        }
        if dt > self.stepping.dt_collapse * self.dt_first {
            return Ok(());
        }
        let p = &self.particles;
        Err(self.unphysical(
            who,
            format!(
                "time step collapsed to {dt:e} s ({:.1e} of the first step), set by {why} \
                 (rho = {:e}, e = {:e}, p = {:e}, v = {:?}, h = {:e})",
                dt / self.dt_first,
                p.rho[who],
                p.e[who],
                p.p[who],
                p.v[who],
                p.h[who]
            ),
        ))
    }

    /// The stable step of real particle `i` (individual time steps): its own criteria of
    /// [`step_control::particle_dt`], the wall's limit on it and `dt_max`.
    fn particle_step(&self, i: usize) -> (f64, &'static str) {
        let (mut dt, mut why) = step_control::particle_dt(
            &self.particles,
            &self.rates,
            &self.materials,
            &self.scheme,
            &self.stepping,
            self.t,
            i,
        );
        let wall = self.wall.step_limit_of(i);
        if wall < dt {
            (dt, why) = (wall, "wall repulsion");
        }
        if self.stepping.dt_max > 0.0 && self.stepping.dt_max < dt {
            (dt, why) = (self.stepping.dt_max, "dt_max");
        }
        (dt, why)
    }

    /// Opens the step of real particle `i` of individual time steps: the first half kick
    /// over its step, and `h` at its start.
    fn open_step(&mut self, i: usize) {
        let half = 0.5 * self.bins.step_of(i);
        let p = &self.particles;
        let r = &self.rates[i];
        self.h_old[i] = p.h[i];
        for k in 0..D {
            self.v_half[i][k] = p.v[i][k] + half * r.dv[k];
        }
        self.rho_half[i] = p.rho[i] + half * r.drho;
        self.e_half[i] = p.e[i] + half * r.de;
    }

    /// One substep of individual time steps (see [`Simulation::advance`] and
    /// [`crate::engine::timebins`]): kick-drift-kick per particle on its own step, the
    /// inactive particles' velocity, density and energy predicted by their last rates,
    /// `(.)(t) = (.)(t_0) + (t - t_0) rate(t_0)`, and their `h` by eq. (21).
    fn step_block(&mut self, dt_limit: f64) -> Result<f64, Unphysical> {
        if !self.evaluated {
            self.evaluate();
        }
        let mut lap = Lap::start();
        let n = self.particles.n_real;
        if self.bins.synchronised() {
            // every particle at the same time: a new cycle
            self.bins.levels = self.stepping.levels;
            let steps: Vec<(f64, &'static str)> = (0..n).map(|i| self.particle_step(i)).collect();
            let (who, &(dt_min, why)) =
                steps
                    .iter()
                    .enumerate()
                    .fold((0, &(f64::INFINITY, "none")), |b, s| {
                        if s.1 .0 < b.1 .0 {
                            s
                        } else {
                            b
                        }
                    });
            self.collapsed(dt_min, who, why)?;
            self.dt_limiter = (who, why);
            let dt: Vec<f64> = steps.iter().map(|s| s.0).collect();
            let (nl, p) = (&self.neighbours, &self.particles);
            self.bins
                .start_cycle(self.t, &dt, dt_limit, |i| real_neighbours(nl, p, i));
            self.v_half.resize(n, [0.0; D]);
            self.rho_half.resize(n, 0.0);
            self.e_half.resize(n, 0.0);
            self.h_old.resize(n, 0.0);
            for i in 0..n {
                self.open_step(i);
            }
        }
        let (moved, t_new) = self.bins.next_tick();
        let now = self.bins.now();
        let dt = moved as f64 * self.bins.tick();
        // every particle drifts; its velocity, density and energy are predicted at the new
        // time (for an active one these are the predictor of the closing kick)
        let p = &mut self.particles;
        for i in 0..n {
            let r = &self.rates[i];
            let w = self.bins.elapsed(i, now) - 0.5 * self.bins.step_of(i);
            for k in 0..D {
                p.x[i][k] += dt * self.v_half[i][k];
                p.v[i][k] = self.v_half[i][k] + w * r.dv[k];
            }
            p.rho[i] = self.rho_half[i] + w * r.drho;
            p.e[i] = self.e_half[i] + w * r.de;
        }
        self.finish_drift(dt, t_new)?;
        self.timing.step_s += lap.lap();
        let active = self.bins.take_active();
        self.evaluate_with(Some(&active));
        lap.lap();
        // the closing kick of the active particles (the inactive ones have no floor
        // target: their densities are kept)
        let halves: Vec<Option<f64>> = (0..n)
            .map(|i| active[i].then(|| 0.5 * self.bins.step_of(i)))
            .collect();
        self.closing_kick(|i| halves[i]);
        self.wall_work += self.wall.power() * dt;
        self.check()?;
        // new steps of the active particles, the limiter and the sleepers it wakes
        let mut dts = vec![f64::INFINITY; n];
        let mut finest = (f64::INFINITY, 0, "none");
        for i in (0..n).filter(|&i| active[i]) {
            let (d, why) = self.particle_step(i);
            dts[i] = d;
            if d < finest.0 {
                finest = (d, i, why);
            }
        }
        self.bins.restore_active(active);
        if finest.0.is_finite() {
            self.collapsed(finest.0, finest.1, finest.2)?;
            self.dt_limiter = (finest.1, finest.2);
        }
        let (nl, p) = (&self.neighbours, &self.particles);
        self.bins
            .rebin(|i| dts[i], |i| real_neighbours(nl, p, i), &mut self.woken);
        // a woken particle's step was cut by `cut`: its opening half kick is reduced by
        // the half kick over the cut, and the drift it made since by the same velocity
        let p = &mut self.particles;
        for &(j, cut) in &self.woken {
            let r = &self.rates[j];
            let d = -0.5 * cut;
            let since = self.bins.elapsed(j, now);
            for k in 0..D {
                self.v_half[j][k] += d * r.dv[k];
                p.x[j][k] += since * d * r.dv[k];
            }
            self.rho_half[j] += d * r.drho;
            self.e_half[j] += d * r.de;
        }
        if !self.bins.synchronised() {
            for i in 0..n {
                if self.bins.active()[i] {
                    self.open_step(i);
                }
            }
        }
        self.counters.woken = self.bins.woken;
        self.counters.dt_under_resolved = self.bins.under_resolved;
        self.timing.step_s += lap.lap();
        Ok(dt)
    }

    /// One leapfrog step (see [`Simulation::advance`]).
    fn step_once(&mut self, dt_limit: f64) -> Result<f64, Unphysical> {
        if !self.evaluated {
            self.evaluate();
        }
        if self.step == 0 {
            // a layout coarser than the target field is split before the first step
            self.refine_particles();
        }
        let mut lap = Lap::start();
        let (dt_stable, who, why) = self.stable_dt_limiter();
        self.collapsed(dt_stable, who, why)?;
        let dt = dt_stable.min(dt_limit);
        self.dt_limiter = (who, why);
        self.wall_work += self.wall.power() * dt;
        let n = self.particles.n_real;
        let p = &mut self.particles;
        let half = 0.5 * dt;
        self.v_half.resize(n, [0.0; D]);
        self.rho_half.resize(n, 0.0);
        self.e_half.resize(n, 0.0);
        self.h_old.clear();
        self.h_old.extend_from_slice(&p.h[..n]);
        // with the wall force in the drift (WallRepulsion::drift, r-RESPA): the SPH half
        // kick, the sub-cycled drift under the wall force, the SPH half kick
        let subcycle = self.wall.subcycles();
        let mut wall_work = 0.0;
        self.drift_wall_dv.clear();
        self.drift_wall_dv
            .resize(if subcycle { n } else { 0 }, [0.0; D]);
        for i in 0..n {
            let r = &self.rates[i];
            let mut vh = p.v[i];
            for k in 0..D {
                vh[k] += half * r.dv[k];
            }
            if subcycle {
                let (x, h, mat) = (&mut p.x[i], p.h[i], p.mat[i]);
                let before = vh;
                wall_work += p.m[i] * self.wall.drift(&self.planes, mat, h, x, &mut vh, dt);
                if vh != before {
                    self.drift_wall_dv[i] = std::array::from_fn(|k| (vh[k] - before[k]) / dt);
                }
            } else {
                for k in 0..D {
                    p.x[i][k] += dt * vh[k];
                }
            }
            for k in 0..D {
                p.v[i][k] = vh[k] + half * r.dv[k];
            }
            self.v_half[i] = vh;
            self.rho_half[i] = p.rho[i] + half * r.drho;
            self.e_half[i] = p.e[i] + half * r.de;
            p.rho[i] = self.rho_half[i] + half * r.drho;
            p.e[i] = self.e_half[i] + half * r.de;
        }
        self.wall_work += wall_work;
        self.finish_drift(dt, self.t + dt)?;
        if D > 1 && self.step.is_multiple_of(ordering::REORDER_EVERY) {
            self.reorder();
        }
        self.timing.step_s += lap.lap();
        self.evaluate();
        lap.lap();
        self.closing_kick(|_| Some(half));
        self.check()?;
        self.refine_particles();
        self.timing.step_s += lap.lap();
        Ok(dt)
    }

    /// Sorts the real particles along the Morton curve of the cells of the neighbour grid
    /// ([`ordering`]), between the drift and the evaluation of a step of one global step,
    /// where the only state that spans the two is the particles, their half-step values,
    /// `h` at the step's start, the drift's wall force and the limiting particle: all
    /// permuted with them. The ghosts are dropped (the evaluation rebuilds them).
    fn reorder(&mut self) {
        let n = self.particles.n_real;
        let cell = 0.5 * neighbors::cell_size(&self.particles.h[..n]);
        let order = ordering::morton_order(&self.particles.x[..n], cell);
        if order.iter().enumerate().all(|(k, &i)| k == i) {
            return;
        }
        self.particles.permute_real(&order);
        for v in [
            &mut self.rho_half,
            &mut self.e_half,
            &mut self.h_old,
            &mut self.r0,
        ] {
            ordering::permute(v, &order);
        }
        ordering::permute(&mut self.v_half, &order);
        ordering::permute(&mut self.drift_wall_dv, &order);
        if self.dt_limiter.0 < n {
            // its new place
            self.dt_limiter.0 = order
                .iter()
                .position(|&i| i == self.dt_limiter.0)
                .unwrap_or(0);
        }
        self.evaluated = false;
        self.cands_valid = false;
    }

    /// The closing half kick of the real particles `i` with `half(i) = Some(dt_i / 2)`:
    /// velocity, energy and (unless it is a kernel sum, which `evaluate` has just
    /// computed at the new positions and must not be overwritten by the
    /// continuity-integrated value) density from their half-step values and the new
    /// rates; a negative internal energy clipped at zero and counted; then the density
    /// floor of the evaluation, which the kick must not undo.
    fn closing_kick(&mut self, half: impl Fn(usize) -> Option<f64>) {
        let n = self.particles.n_real;
        let p = &mut self.particles;
        let integrate_rho = self.density_plan.integrated();
        let mut clipped = 0;
        let mut clip_energy = 0.0;
        for i in 0..n {
            let Some(half) = half(i) else {
                continue;
            };
            let r = &self.rates[i];
            for k in 0..D {
                p.v[i][k] = self.v_half[i][k] + half * r.dv[k];
            }
            if integrate_rho {
                p.rho[i] = self.rho_half[i] + half * r.drho;
            }
            p.e[i] = self.e_half[i] + half * r.de;
            if p.e[i] < 0.0 {
                clip_energy -= p.m[i] * p.e[i];
                p.e[i] = 0.0;
                clipped += 1;
            }
        }
        self.counters.e_clip_energy += clip_energy;
        self.counters.e_clipped += clipped;
        if self.density_plan.bounds_after_kick() {
            scheme::apply_floor(&mut self.particles.rho[..n], &self.floor);
        }
    }

    /// After the drift of a step of `dt` seconds that ends at time `t`: `h` predicted by
    /// (21), crossings of symmetry planes reflected, a particle beyond a wall stops the run;
    /// the clock advanced and the state checked.
    fn finish_drift(&mut self, dt: f64, t: f64) -> Result<(), Unphysical> {
        let p = &mut self.particles;
        if self.smoothing.mode != SmoothingMode::Fixed {
            let rates = &self.rates;
            smoothing::predict(p, |i| rates[i].dln_rho_planar, dt);
        }
        self.counters.plane_reflections +=
            boundary::reflect_crossings(p, &mut self.v_half, &self.planes) as u64;
        self.inside_walls()?;
        self.t = t;
        self.step += 1;
        self.dt = dt;
        self.check()
    }

    /// The acceleration of real particle `i` by the walls' repulsion, m/s^2: its mean over
    /// the last step when the force acts in the drift (one global step), else its value at
    /// the particle's last evaluation (a diagnostic: the wall loads).
    pub fn repulsion_acceleration(&self, i: usize) -> Vector<D> {
        if self.wall.subcycles() {
            self.drift_wall_dv.get(i).copied().unwrap_or([0.0; D])
        } else {
            let a = self.wall.acceleration_of(i);
            std::array::from_fn(|k| a[k])
        }
    }

    /// Stops the run if a real particle is found beyond a wall.
    fn inside_walls(&self) -> Result<(), Unphysical> {
        match boundary::escaped(&self.particles, &self.planes) {
            Some((i, pl)) => Err(self.unphysical(
                i,
                format!(
                    "particle crossed the wall {}{} = {} m",
                    ["x", "y", "z"][pl.axis],
                    if pl.upper { "_max" } else { "_min" },
                    pl.pos
                ),
            )),
            None => Ok(()),
        }
    }

    fn unphysical(&self, i: usize, what: String) -> Unphysical {
        let p = &self.particles;
        Unphysical {
            step: self.step,
            t: self.t,
            id: p.id.get(i).copied().unwrap_or(0),
            position: p.x.get(i).map(|x| x.to_vec()).unwrap_or_default(),
            what,
        }
    }

    /// Stops on NaN/inf or non-positive density.
    pub fn check(&self) -> Result<(), Unphysical> {
        let p = &self.particles;
        for i in 0..p.n_real {
            let finite = p.x[i].iter().chain(p.v[i].iter()).all(|a| a.is_finite())
                && p.e[i].is_finite()
                && p.h[i].is_finite()
                && p.p[i].is_finite();
            if !finite {
                return Err(self.unphysical(
                    i,
                    format!(
                        "non-finite state (v = {:?}, rho = {:e}, e = {:e}, p = {:e}, h = {:e})",
                        p.v[i], p.rho[i], p.e[i], p.p[i], p.h[i]
                    ),
                ));
            }
            if !(p.rho[i] > 0.0) {
                return Err(
                    self.unphysical(i, format!("density {:e} kg/m^3 is not positive", p.rho[i]))
                );
            }
        }
        Ok(())
    }

    /// Total energy (kinetic + internal) of the real particles, J (per m^(3-D)).
    pub fn total_energy(&self) -> f64 {
        let (k, i) = self.energies();
        k + i
    }

    /// SPH interpolation of the pressure at point `q` (Shepard-normalised eq. (9)):
    /// `p(q) = sum_j V_j p_j W(q - x_j, h_j) / sum_j V_j W(q - x_j, h_j)`, `V_j = m_j/rho_j`.
    /// Uses the grid of the last evaluation; returns `None` when no particle covers `q`.
    /// With `only`, a mask over the materials, only particles of the marked materials count.
    pub fn interpolate_pressure(&self, q: &Vector<D>, only: Option<&[bool]>) -> Option<f64> {
        self.pressure_and_cover(q, only).map(|(p, _)| p)
    }

    /// [`Simulation::interpolate_pressure`] and the material that covers the point: the one
    /// with the largest share `sum_j V_j W_j` of the interpolation's weight (among the first
    /// eight materials found around the point; every material enters the pressure).
    pub fn pressure_and_cover(&self, q: &Vector<D>, only: Option<&[bool]>) -> Option<(f64, u16)> {
        let p = &self.particles;
        let mut num = 0.0;
        let mut den = 0.0;
        // the weight per material (few materials: a short list)
        let mut share: [(u16, f64); 8] = [(u16::MAX, 0.0); 8];
        self.grid.for_each_within(q, 2.0 * self.h_max, |j, _, r2| {
            let h = p.h[j];
            if r2 < 4.0 * h * h && only.is_none_or(|m| m[p.mat[j] as usize]) {
                let w = p.m[j] / p.rho[j] * crate::physics::kernel::w::<D>(r2.sqrt(), h);
                num += w * p.p[j];
                den += w;
                let mat = p.mat[j];
                if let Some(s) = share.iter_mut().find(|s| s.0 == mat || s.0 == u16::MAX) {
                    s.0 = mat;
                    s.1 += w;
                }
            }
        });
        let cover = share
            .iter()
            .filter(|s| s.0 != u16::MAX)
            .max_by(|a, b| a.1.total_cmp(&b.1))
            .map_or(u16::MAX, |s| s.0);
        (den > 0.0).then(|| (num / den, cover))
    }

    /// Mean pressure over the real particles (the EOS is used as is).
    pub fn mean_pressure(&self) -> f64 {
        let p = &self.particles;
        let vol: f64 = (0..p.n_real).map(|i| p.m[i] / p.rho[i]).sum();
        let pv: f64 = (0..p.n_real).map(|i| p.p[i] * p.m[i] / p.rho[i]).sum();
        pv / vol
    }

    /// Pressure of material `mat` at `(rho, e)` (helper for tools and tests).
    pub fn pressure_of(&self, mat: usize, rho: f64, e: f64) -> f64 {
        self.materials[mat].eos.pressure(rho, e)
    }
}

/// The real neighbours of real particle `i` in `nl`: its real partners and the sources of
/// its ghost partners (fixed particles left out).
fn real_neighbours<'a, const D: usize>(
    nl: &'a NeighbourList,
    p: &'a Particles<D>,
    i: usize,
) -> impl Iterator<Item = usize> + 'a {
    nl.of(i).iter().filter_map(move |&j| {
        let j = j as usize;
        if j < p.n_real {
            Some(j)
        } else if j >= p.n_fixed_end {
            let s = p.src[j] as usize;
            (s < p.n_real).then_some(s)
        } else {
            None
        }
    })
}

mod refine_step;
pub mod state;
#[cfg(test)]
mod tests;
