//! The one place that owns the time loop: leapfrog integration, eq. (18), with the time
//! step (19) as corrected in REFERENCE.md section 7.
//!
//! The leapfrog is written in its kick-drift-kick form, which is eq. (18) with the
//! half-step velocities made explicit and allows a variable step:
//! `v(n+1/2) = v(n) + dt/2 a(n)`, `x(n+1) = x(n) + dt v(n+1/2)`, then the rates at n+1 are
//! evaluated with the predicted `v*, rho*, e* = (.)(n+1/2) + dt/2 (rate at n)`, and
//! `(.)(n+1) = (.)(n+1/2) + dt/2 (rate at n+1)`. Density and energy are advanced the same way,
//! except that with summation density the density is not integrated: it is the summation
//! at x(n+1) computed by the evaluation.

use crate::engine::boundary::{self, Plane};
use crate::engine::neighbors::{self, Grid, NeighbourList};
use crate::engine::particles::Particles;
use crate::engine::refine::{self, RefineParams};
use crate::engine::smoothing::{self, SmoothingMode, SmoothingParams};
use crate::physics::detonation;
use crate::physics::eos::EquationOfState;
use crate::physics::material::Material;
use crate::physics::scheme::{self, Rates, SchemeParams};
use crate::vector::{norm2, Vector};
use serde::{Deserialize, Serialize};

/// Time-stepping parameters.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct StepParams {
    /// Courant number xi of eq. (19).
    pub courant: f64,
    /// Largest step, s (0 = none).
    pub dt_max: f64,
    /// Floor on the squared sound speed, m^2/s^2 (REFERENCE.md section 1).
    pub c2_floor: f64,
    /// The run stops when the stable step falls below this fraction of the first step.
    pub dt_collapse: f64,
    /// Largest relative density change of a particle in one step (0 = the Courant
    /// number). The explicit pressure work `p/rho^2 Drho` is exact only if p changes
    /// little within the step: water slamming into a wall at 2 km/s doubled its density
    /// within a few steps of 30 % and the chamber gained 10 % of its energy.
    pub density_change: f64,
}

impl Default for StepParams {
    fn default() -> Self {
        StepParams {
            courant: 0.3,
            dt_max: 0.0,
            c2_floor: 1e-12,
            dt_collapse: 1e-7,
            density_change: 0.0,
        }
    }
}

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
    /// Hybrid density: particle updates given the same-material summation density
    /// (interior particles, and interface particles whose continuity density fell below it).
    pub rho_resummed: u64,
    /// Particles split into `2^D` daughters ([`crate::engine::refine`]).
    pub splits: u64,
}

/// A simulation that went unphysical: where and when.
#[derive(Debug, Clone, thiserror::Error)]
#[error("unphysical state at step {step}, t = {t:.6e} s: particle {id} at {position:?}: {what}")]
pub struct Unphysical {
    pub step: u64,
    pub t: f64,
    pub id: u32,
    pub position: Vec<f64>,
    pub what: String,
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
    geo: Vec<f64>,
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
    /// Pair interactions in the last evaluation.
    pub pairs: u64,
    scratch: Vec<f64>,
    h_old: Vec<f64>,
    v_half: Vec<Vector<D>>,
    rho_half: Vec<f64>,
    e_half: Vec<f64>,
    /// Smallest stable step of the particles under the wall repulsion, s, and which.
    wall_dt: (f64, usize),
    /// Constant range `r0` (m) of the wall repulsion (0 until the first evaluation), and
    /// its `D`, m^2/s^2.
    wall_r0: f64,
    wall_d: f64,
    /// Power of the wall repulsion at the current state, W/m^(3-d).
    wall_power: f64,
    /// Work done by the wall repulsion so far, J/m^(3-d) (diagnostic).
    pub wall_work: f64,
    /// Summation targets of the hybrid density at the current positions.
    hybrid: Vec<(f64, bool)>,
    evaluated: bool,
    dt_first: f64,
    /// Particle splitting ([`crate::engine::refine`]); off by default.
    pub refine: RefineParams,
    /// Number of real particles at the first split check (bounds the growth).
    n_initial: usize,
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
            pairs: 0,
            scratch: Vec::new(),
            h_old: Vec::new(),
            v_half: Vec::new(),
            rho_half: Vec::new(),
            e_half: Vec::new(),
            hybrid: Vec::new(),
            wall_dt: (f64::INFINITY, 0),
            wall_r0: 0.0,
            wall_d: 0.0,
            wall_power: 0.0,
            wall_work: 0.0,
            evaluated: false,
            dt_first: 0.0,
            refine: RefineParams::default(),
            n_initial: 0,
        }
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

    /// Splits the real particles that have grown much bigger than their neighbours
    /// ([`crate::engine::refine`]) and re-evaluates the rates; needs the neighbour lists of the
    /// current positions (as left by [`Simulation::advance`]).
    fn refine_particles(&mut self) {
        let p = &self.particles;
        if self.n_initial == 0 {
            self.n_initial = p.n_real;
        }
        let room = (self.refine.max_growth * self.n_initial as f64) as usize;
        let per = (1usize << D) - 1;
        if p.n_real + per > room {
            return;
        }
        let gas = self.gas_materials();
        let mut which = refine::candidates(
            p,
            &self.neighbours,
            self.refine.ratio(D),
            &gas,
            self.refine.beside_liquids,
        );
        which.truncate((room - p.n_real) / per);
        if which.is_empty() {
            return;
        }
        let mut next_id = p.id[..p.n_fixed_end].iter().copied().max().unwrap_or(0) + 1;
        let margin = 2.0 * self.wall_r0;
        refine::split(
            &mut self.particles,
            &which,
            &self.planes,
            margin,
            &mut next_id,
        );
        self.counters.splits += which.len() as u64;
        self.h_old = self.particles.h[..self.particles.n_real].to_vec();
        self.evaluate();
    }

    /// Pressure and sound speed of real and fixed particles from their EOS (an explosive
    /// particle not yet reached by the front is inert: p = 0, c = 0).
    fn update_eos(&mut self) {
        let p = &mut self.particles;
        let floor = self.stepping.c2_floor;
        let mut clamped = 0u64;
        let mut clipped = 0u64;
        for i in 0..p.n_fixed_end {
            let mat = &self.materials[p.mat[i] as usize];
            if self.scheme.unburnt == scheme::UnburntModel::Ramp && p.t_burn[i].is_finite() {
                let f = match (mat.explosive, mat.rho0) {
                    (Some(ex), Some(r0)) => {
                        detonation::burn_fraction(self.t, p.t_burn[i], ex.velocity, p.h[i]).max(
                            detonation::beta_fraction(p.rho[i], r0, ex.velocity, ex.p_cj),
                        )
                    }
                    _ => 1.0,
                };
                let (pe, c, _) = mat.eos.state(p.rho[i], p.e[i], floor);
                p.p[i] = f * pe;
                p.c[i] = if f > 0.0 { c } else { 0.0 };
                continue;
            }
            if detonation::unburnt(p, i, self.t) {
                let (pr, c) = match (self.scheme.unburnt, mat.rho0, mat.explosive) {
                    (scheme::UnburntModel::Compressible, Some(r0), Some(ex)) if p.rho[i] > r0 => {
                        let pref = mat.eos.pressure(r0, ex.e0);
                        let (pe, c, _) = mat.eos.state(p.rho[i], p.e[i], floor);
                        ((pe - pref).max(0.0), c)
                    }
                    _ => (0.0, 0.0),
                };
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
            clamped += (cl && !matches!(mat.eos, crate::physics::eos::Eos::Inert(_))) as u64;
        }
        self.counters.c2_clamped += clamped;
        self.counters.p_clipped += clipped;
    }

    /// Adds the type-I wall force (crate::engine::boundary::wall_repulsion) to the real particles'
    /// accelerations. The force must be conservative, or a chamber gains energy at every
    /// wall reflection (measured: +50 % in 250 us with `r0 = h/3` and `D` the running
    /// maximum of `|v|^2 + c^2`), so both parameters are constants: `r0` is a property of
    /// the walls, `h(0)/6` of the particles that start next to a wall (the smallest; the
    /// mirrors carry the wall pressure, the repulsion is a last barrier that lets the first
    /// layer compress to a third of its initial spacing from the wall), the same for every
    /// particle (with each particle's own `h(0)/6`, finely resolved products particles got a
    /// range 8 times shorter and a stiffness 8 times higher, and the chamber gained 5 % of
    /// its energy in kicks at the wall), and `D` the square of the largest detonation
    /// velocity (else of the largest initial sound speed, at least 1 m/s). The step
    /// resolves the force ("wall repulsion" in the step limiter): no approaching particle
    /// moves more than a fraction xi of its distance to the repulsion's onset in one step,
    /// and within the repulsion the step is at most `1/omega = r0/sqrt(8 D)` (half the
    /// leapfrog's stability limit for the force's linear rise `8 D (r0 - r)/r0^2` at its
    /// onset) and at most `xi sqrt(r/a)`.
    fn apply_wall_repulsion(&mut self) {
        self.wall_dt = (f64::INFINITY, 0);
        if !self
            .planes
            .iter()
            .any(|pl| pl.kind == boundary::FaceKind::Wall)
        {
            return;
        }
        let p = &self.particles;
        if self.wall_r0 == 0.0 {
            let walls: Vec<&boundary::Plane> = self
                .planes
                .iter()
                .filter(|pl| pl.kind == boundary::FaceKind::Wall)
                .collect();
            let near = (0..p.n_real)
                .filter(|&i| {
                    walls
                        .iter()
                        .any(|pl| pl.depth(p.x[i][pl.axis]) < 2.0 * p.h[i])
                })
                .map(|i| p.h[i])
                .fold(f64::INFINITY, f64::min);
            let any = p.h[..p.n_real]
                .iter()
                .cloned()
                .fold(f64::INFINITY, f64::min);
            let h0 = if near.is_finite() { near } else { any };
            self.wall_r0 = if h0.is_finite() { h0 / 6.0 } else { 0.0 };
            let det = self
                .materials
                .iter()
                .filter_map(|m| m.explosive.map(|e| e.velocity))
                .fold(0.0, f64::max);
            let c0 = p.c[..p.n_real].iter().cloned().fold(1.0, f64::max);
            self.wall_d = if det > 0.0 { det * det } else { c0 * c0 };
        }
        let xi = self.stepping.courant;
        let r0 = self.wall_r0;
        let t_stiff = r0 / (8.0 * self.wall_d).sqrt();
        let mut power = 0.0;
        for pl in self
            .planes
            .iter()
            .filter(|pl| pl.kind == boundary::FaceKind::Wall)
        {
            for i in 0..p.n_real {
                let r = pl.depth(p.x[i][pl.axis]);
                // speed toward the wall: no step may carry a particle near the wall across
                // more than a fraction xi of its distance to it, or it lands deep inside the
                // stiff (r^-13) repulsion and is thrown back with energy it never had
                let toward = if pl.upper {
                    p.v[i][pl.axis]
                } else {
                    -p.v[i][pl.axis]
                };
                if r < 2.0 * p.h[i].max(r0) && toward > 0.0 {
                    let dt = (xi * (r - r0) / toward).max(t_stiff);
                    if dt < self.wall_dt.0 {
                        self.wall_dt = (dt, i);
                    }
                }
                let a = boundary::wall_repulsion(r, r0, self.wall_d);
                if a != 0.0 {
                    // and resolve the repulsion itself: its stiffness and the distance
                    let dt = (xi * (r / a).sqrt()).min(t_stiff);
                    if dt < self.wall_dt.0 {
                        self.wall_dt = (dt, i);
                    }
                    // the force points into the fluid
                    let an = if pl.upper { -a } else { a };
                    self.rates[i].dv[pl.axis] += an;
                    power += p.m[i] * an * p.v[i][pl.axis];
                }
            }
        }
        self.wall_power = power;
    }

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
    fn update_geo(&mut self) -> bool {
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
            self.geo.push(if r0 > 0.0 { (r / r0).powf(n) } else { 1.0 });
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

    /// Copies the sources' state into the ghosts and rebuilds the neighbour lists.
    fn refresh_neighbours(&mut self) {
        boundary::refresh_ghosts(&mut self.particles);
        self.h_max = self.particles.h.iter().cloned().fold(0.0, f64::max);
        let p = &self.particles;
        self.neighbours.rebuild(&self.grid, &p.x, &p.h, p.n_real);
    }

    /// Largest `h` among real and fixed particles.
    fn h_max_own(&self) -> f64 {
        self.particles.h[..self.particles.n_fixed_end]
            .iter()
            .cloned()
            .fold(0.0, f64::max)
    }

    /// Builds ghosts and the grid, corrects `h`, and evaluates the rates at the current state.
    pub fn evaluate(&mut self) {
        // which materials are gases (the volume floor on h, the gas number density)
        self.scheme.gas_mask = self.gas_mask();
        if self.h_old.len() != self.particles.n_real {
            self.h_old = self.particles.h[..self.particles.n_real].to_vec();
        }
        let adaptive = self.smoothing.mode != SmoothingMode::Fixed;
        let grow = if adaptive {
            self.smoothing.grow.max(1.0)
        } else {
            1.0
        };
        let h_old_max = self
            .h_old
            .iter()
            .cloned()
            .fold(self.h_max_own(), f64::max)
            .max(f64::MIN_POSITIVE);
        let reach = 2.0 * grow * h_old_max;
        self.update_eos();
        boundary::build_ghosts(&mut self.particles, &self.planes, reach);
        let cell = neighbors::cell_size(&self.particles.h);
        self.grid.rebuild(&self.particles.x, cell);
        let summation = self.scheme.density.is_summation();
        match self.smoothing.mode {
            SmoothingMode::Adaptive => {
                let hits = smoothing::correct(
                    &mut self.particles,
                    &self.grid,
                    &self.h_old,
                    &self.smoothing,
                    self.scheme.gas_mask,
                );
                self.counters.h_bound_hits += hits as u64;
            }
            SmoothingMode::Density => {
                // with summation density: two fixed-point sweeps rho(h) -> h(rho)
                for _ in 0..if summation { 2 } else { 1 } {
                    if summation {
                        self.refresh_neighbours();
                        scheme::sum_density(
                            self.scheme.density,
                            &mut self.particles,
                            &self.neighbours,
                            self.scheme.pair_kernel,
                        );
                    }
                    let hits =
                        smoothing::from_density(&mut self.particles, &self.h_old, &self.smoothing);
                    self.counters.h_bound_hits += hits as u64;
                }
            }
            SmoothingMode::Fixed => {}
        }
        self.refresh_neighbours();
        let reinit = !summation
            && self.scheme.reinit_every > 0
            && self.step > 0
            && self.step.is_multiple_of(self.scheme.reinit_every);
        let gas_number = self.scheme.density == scheme::DensityMode::GasNumber;
        let hybrid = self.scheme.density == scheme::DensityMode::Hybrid || gas_number;
        if summation || reinit || hybrid {
            if hybrid {
                let cap: Vec<f64> = self
                    .materials
                    .iter()
                    .map(|m| {
                        if m.eos.is_gas() {
                            f64::NAN
                        } else {
                            m.rho0.unwrap_or(f64::INFINITY)
                        }
                    })
                    .collect();
                let number: Vec<bool> = self
                    .gas_materials()
                    .into_iter()
                    .map(|g| gas_number && g)
                    .collect();
                self.hybrid = scheme::hybrid_targets(
                    &self.particles,
                    &self.neighbours,
                    &cap,
                    &number,
                    self.scheme.pair_kernel,
                );
                let n = self.particles.n_real;
                let changed = scheme::apply_hybrid(&mut self.particles.rho[..n], &self.hybrid);
                self.counters.rho_resummed += changed as u64;
            } else if summation {
                scheme::sum_density(
                    self.scheme.density,
                    &mut self.particles,
                    &self.neighbours,
                    self.scheme.pair_kernel,
                );
            } else {
                scheme::shepard_density(
                    &mut self.particles,
                    &self.neighbours,
                    self.scheme.pair_kernel,
                );
            }
            self.update_eos();
            boundary::refresh_ghosts(&mut self.particles);
        }
        let geo = self.update_geo().then(|| scheme::GeoFactors {
            n: self.geometry.n(),
            g: &self.geo,
        });
        scheme::compute_rates(
            &self.particles,
            &self.neighbours,
            &self.scheme,
            geo.as_ref(),
            &mut self.scratch,
            &mut self.rates,
        );
        self.apply_wall_repulsion();
        if self.scheme.unburnt == scheme::UnburntModel::Hold {
            // unreacted explosive is held at rest with its state unchanged (crate::physics::detonation)
            for i in 0..self.particles.n_real {
                let p = &self.particles;
                if detonation::unburnt(p, i, self.t) {
                    self.rates[i] = Rates::default();
                }
            }
        }
        self.pairs = self.rates.iter().map(|r| r.pairs as u64).sum();
        self.evaluated = true;
    }

    /// Time step: eq. (19) corrected (REFERENCE.md section 7),
    /// `dt = min_i xi h_i / (h_i |div v_i| + c_i + 1.2 (alpha c_i + beta h_i |div v_i|))`,
    /// `dt <= xi sqrt(h_i/|a_i|)`, `dt <= xi h_i / max_j |v_ij|` (no neighbour moves more
    /// than a fraction of `h` in one step, so that `h` can follow an expansion) and `dt <= xi rho_i / |Drho_i/Dt|`; an explosive particle not yet burnt also limits the
    /// step so that the front crosses at most `xi h` per step.
    pub fn stable_dt(&self) -> f64 {
        self.stable_dt_limiter().0
    }

    /// The stable step with the particle and the criterion that set it.
    pub fn stable_dt_limiter(&self) -> (f64, usize, &'static str) {
        let p = &self.particles;
        let xi = self.stepping.courant;
        let (a, b) = (self.scheme.alpha, self.scheme.beta);
        let mut best = (f64::INFINITY, 0usize, "none");
        let mut take = |dt: f64, i: usize, why: &'static str| {
            if dt < best.0 {
                best = (dt, i, why);
            }
        };
        for i in 0..p.n_real {
            let r = &self.rates[i];
            let h = p.h[i];
            let c = p.c[i];
            let hdiv = h * r.divv.abs();
            // the viscous term uses the larger of h|div v| and the largest pair mu_ij
            let denom = hdiv + c + 1.2 * (a * c + b * hdiv.max(r.mu_max));
            if denom > 0.0 {
                take(xi * h / denom, i, "CFL (19)");
            }
            if r.v_rel_max > 0.0 {
                take(xi * h / r.v_rel_max, i, "relative speed of a neighbour");
            }
            // the density may change by at most a fraction xi per step (the paper's
            // continuity form can differ from rho div v near large density contrasts)
            if r.drho != 0.0 {
                let f = if self.stepping.density_change > 0.0 {
                    self.stepping.density_change
                } else {
                    xi
                };
                take(f * p.rho[i] / r.drho.abs(), i, "density change");
            }
            let acc = norm2(&r.dv).sqrt();
            if acc > 0.0 {
                take(xi * (h / acc).sqrt(), i, "acceleration");
            }
            if detonation::unburnt(p, i, self.t) {
                let mat = &self.materials[p.mat[i] as usize];
                if let Some(ex) = mat.explosive {
                    take(xi * h / ex.velocity, i, "detonation front");
                }
            }
        }
        take(self.wall_dt.0, self.wall_dt.1, "wall repulsion");
        if self.stepping.dt_max > 0.0 && self.stepping.dt_max < best.0 {
            best = (self.stepping.dt_max, 0, "dt_max");
        }
        best
    }

    /// Advances by one step of at most `dt_limit` seconds; returns the step taken.
    pub fn advance(&mut self, dt_limit: f64) -> Result<f64, Unphysical> {
        let dt = self.step_once(dt_limit)?;
        if self.refine.split && self.geometry == scheme::Geometry::Planar {
            self.refine_particles();
        }
        Ok(dt)
    }

    /// One leapfrog step (see [`Simulation::advance`]).
    fn step_once(&mut self, dt_limit: f64) -> Result<f64, Unphysical> {
        if !self.evaluated {
            self.evaluate();
        }
        let (dt_stable, who, why) = self.stable_dt_limiter();
        if self.dt_first == 0.0 {
            self.dt_first = dt_stable;
        }
        // a step that collapsed by many orders of magnitude means a particle is running away
        if !(dt_stable > self.stepping.dt_collapse * self.dt_first) {
            let p = &self.particles;
            return Err(self.unphysical(
                who,
                format!(
                    "time step collapsed to {dt_stable:e} s ({:.1e} of the first step), set by {why} \
                     (rho = {:e}, e = {:e}, p = {:e}, v = {:?}, h = {:e})",
                    dt_stable / self.dt_first, p.rho[who], p.e[who], p.p[who], p.v[who], p.h[who]
                ),
            ));
        }
        let dt = dt_stable.min(dt_limit);
        self.dt_limiter = (who, why);
        self.wall_work += self.wall_power * dt;
        let n = self.particles.n_real;
        let p = &mut self.particles;
        let half = 0.5 * dt;
        self.v_half.resize(n, [0.0; D]);
        self.rho_half.resize(n, 0.0);
        self.e_half.resize(n, 0.0);
        self.h_old.clear();
        self.h_old.extend_from_slice(&p.h[..n]);
        for i in 0..n {
            let r = &self.rates[i];
            let mut vh = p.v[i];
            for k in 0..D {
                vh[k] += half * r.dv[k];
                p.x[i][k] += dt * vh[k];
                p.v[i][k] = vh[k] + half * r.dv[k];
            }
            self.v_half[i] = vh;
            self.rho_half[i] = p.rho[i] + half * r.drho;
            self.e_half[i] = p.e[i] + half * r.de;
            p.rho[i] = self.rho_half[i] + half * r.drho;
            p.e[i] = self.e_half[i] + half * r.de;
        }
        if self.smoothing.mode != SmoothingMode::Fixed {
            let rates = &self.rates;
            smoothing::predict(p, |i| rates[i].dln_rho_planar, dt);
        }
        self.counters.plane_reflections +=
            boundary::reflect_crossings(p, &mut self.v_half, &self.planes) as u64;
        if let Some((i, pl)) = boundary::escaped(p, &self.planes) {
            return Err(self.unphysical(
                i,
                format!(
                    "particle crossed the wall {}{} = {} m",
                    ["x", "y", "z"][pl.axis],
                    if pl.upper { "_max" } else { "_min" },
                    pl.pos
                ),
            ));
        }
        self.t += dt;
        self.step += 1;
        self.dt = dt;
        self.check()?;
        self.evaluate();
        let p = &mut self.particles;
        let mut clipped = 0;
        let mut clip_energy = 0.0;
        // With summation density the density is a function of the positions: `evaluate`
        // has just computed it at x(n+1), and it must not be overwritten by the
        // continuity-integrated value (which would make the summation density a mere
        // diagnostic of each evaluation while the state drifts by eq. (17a)).
        let integrate_rho = !self.scheme.density.is_summation();
        for i in 0..n {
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
        if matches!(
            self.scheme.density,
            scheme::DensityMode::Hybrid | scheme::DensityMode::GasNumber
        ) {
            // the closing kick must not undo the summation bound of the evaluation at x(n+1)
            scheme::apply_hybrid(&mut self.particles.rho[..n], &self.hybrid);
        }
        self.check()?;
        Ok(dt)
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
        let p = &self.particles;
        let mut num = 0.0;
        let mut den = 0.0;
        self.grid.for_each_within(q, 2.0 * self.h_max, |j, _, r2| {
            let h = p.h[j];
            if r2 < 4.0 * h * h && only.is_none_or(|m| m[p.mat[j] as usize]) {
                let w = p.m[j] / p.rho[j] * crate::physics::kernel::w::<D>(r2.sqrt(), h);
                num += w * p.p[j];
                den += w;
            }
        });
        (den > 0.0).then(|| num / den)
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
