//! The rigid wall's type-I repulsion (Monaghan 1994; paper section 4.5, docs/boundaries.md):
//! the force, its constants and the step limit that resolves it. The wall's
//! ghosts are the symmetry mirrors ([`super::FaceKind::ghost_velocity`]); a particle found
//! beyond a wall stops the run ([`super::escaped`]).

use super::Plane;
use crate::engine::particles::Particles;
use crate::physics::material::Material;
use crate::physics::scheme::Rates;

/// Type-I wall repulsion (Monaghan 1994): acceleration along the wall normal, m/s^2, of a
/// particle at distance `r` (m) from the wall, `D [(r0/r)^12 - (r0/r)^4] / r` for
/// `r < r0`, zero beyond; `d_coef` (m^2/s^2) is of the order of the largest squared speed.
#[inline]
pub fn wall_repulsion(r: f64, r0: f64, d_coef: f64) -> f64 {
    if r >= r0 || r <= 0.0 {
        return 0.0;
    }
    let q = r0 / r;
    let q4 = q * q * q * q;
    d_coef * (q4 * q4 * q4 - q4) / r
}

/// The step that resolves the repulsion for a particle at depth `r` (m) from a wall,
/// moving towards it at `toward` (m/s; not positive: away), with the force's range `r0`,
/// constant `d` and the Courant number `xi` (infinite where nothing limits it): an
/// approaching particle moves at most a fraction `xi` of its distance to the onset plus a
/// tenth of the range (so that it gets there), and inside the range at most `xi` of a
/// tenth of its depth (the stiffness grows as `r^-14`, so a step must not carry it much
/// deeper); inside the range also `omega dt <= 2 xi` for a small oscillation at its
/// depth, `omega^2 = |da/dr| = d (13 q^12 - 5 q^4)/r^2`, `q = r0/r`. The step limit of
/// [`WallRepulsion::apply`] and the sub-steps of [`WallRepulsion::drift`].
#[inline]
fn step_rule(r: f64, r0: f64, toward: f64, d: f64, xi: f64) -> f64 {
    let mut dt = f64::INFINITY;
    if toward > 0.0 {
        dt = xi * ((r - r0).max(0.0) + 0.1 * r.min(r0)) / toward;
    }
    if r < r0 && r > 0.0 {
        let q4 = (r0 / r).powi(4);
        let omega = (d * (13.0 * q4 * q4 * q4 - 5.0 * q4)).sqrt() / r;
        dt = dt.min(2.0 * xi / omega);
    }
    dt
}

/// The Courant number of the sub-steps of [`WallRepulsion::drift`]. They cost little (only
/// the particles within reach of a wall take them, and without neighbours), so they take
/// a sixth of the default Courant number: a particle striking a wall at 0.3 to 30 times
/// `sqrt(D)` leaves at its speed within 0.07-0.34 % (0.4-1.0 % with 0.1, 2.6-4.4 % with
/// 0.3; test `subcycled_drift_bounces_a_particle_at_the_speed_it_came`).
pub const SUBSTEP_COURANT: f64 = 0.05;

/// The type-I wall force of a run (the function [`wall_repulsion`] on every repelling
/// plane) with its constants and the step limit it sets.
///
/// The force must be conservative, or a chamber gains energy at every wall reflection
/// (measured: +50 % in 250 us with `r0 = h/3` and `D` the running maximum of
/// `|v|^2 + c^2`), so both parameters are constants, fixed at the first application:
/// `r0` is a property of the walls, `h(0)/6` of the particles that start next to a wall
/// (the smallest; the mirrors carry the wall pressure, the repulsion is a last barrier that
/// lets the first layer compress to a third of its initial spacing from the wall), the
/// same for every particle (with each particle's own `h(0)/6`, finely resolved products
/// particles got a range 8 times shorter and a stiffness 8 times higher, and the chamber
/// gained 5 % of its energy in kicks at the wall), and `D` a constant of each material: the
/// square of its detonation velocity for an explosive, else of the largest initial sound
/// speed of its particles (at least 1 m/s). (With one `D`, `D_CJ^2`, for every particle,
/// the dense air pressed against a chamber's walls sat inside the range and held the
/// step at `r0/sqrt(8 D)`, 1.1e-7 s, for 91 % of the steps of a 50 x 50 run;
/// docs/boundaries.md.) The step
/// resolves the force ("wall repulsion" in the step limiter): an approaching particle
/// moves in one step at most a fraction xi of its distance to the repulsion's onset plus
/// a tenth of the range, and inside the range at most a fraction xi of a tenth of its
/// depth (the stiffness grows as `r^-14`); inside the range also `omega dt <= 2 xi` (0.6
/// at the default Courant number), with `omega^2 = |da/dr| = D (13 q^12 - 5 q^4)/r^2`,
/// `q = r0/r`, the frequency of a small oscillation at the particle's depth. (Before
/// 2026-12-15, night, an approaching particle could always take `r0/sqrt(8 D)` and inside
/// the step was `min(r0/sqrt(8 D), xi sqrt(r/a))`: a particle faster than `sqrt(D)` took
/// one step deep into the force (thrown back at 7.7 times its speed in the test
/// `particle_bounces_off_a_wall_at_the_speed_it_came`), and deep in the force `omega dt`
/// exceeded 1: a lone water particle striking a chamber wall at 830 m/s came back at
/// 1030 m/s, and the shield 1.4 at 50 x 50 gained 3.6 % of its energy by 1 ms;
/// docs/boundaries.md.)
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct WallRepulsion {
    /// Smallest stable step of the particles under the wall repulsion, s, and which.
    dt: (f64, usize),
    /// Constant range `r0` (m) of the wall repulsion (0 until the first application).
    r0: f64,
    /// Per material: its constant `D`, m^2/s^2 (see the type's doc).
    d_mat: Vec<f64>,
    /// Power of the wall repulsion at the current state, W/m^(3-d).
    power: f64,
    /// Per real particle: its own step limit, s (infinite away from the walls), and its
    /// wall acceleration per axis, m/s^2, as of its last evaluation.
    dt_of: Vec<f64>,
    acc_of: Vec<[f64; 3]>,
    /// Whether the force is integrated in the drift, sub-cycled ([`Self::drift`]), rather
    /// than in the rates with the step limit (individual time steps).
    subcycle: bool,
    /// Sub-steps taken by [`Self::drift`] so far, and the most in one drift.
    pub substeps: u64,
    pub max_substeps: u64,
}

impl Default for WallRepulsion {
    fn default() -> Self {
        WallRepulsion {
            dt: (f64::INFINITY, 0),
            r0: 0.0,
            d_mat: Vec::new(),
            power: 0.0,
            dt_of: Vec::new(),
            acc_of: Vec::new(),
            subcycle: false,
            substeps: 0,
            max_substeps: 0,
        }
    }
}

impl WallRepulsion {
    /// The range `r0` of the repulsion, m (0 before the first application).
    pub fn range(&self) -> f64 {
        self.r0
    }

    /// Power of the repulsion at the state of the last application, W/m^(3-d).
    pub fn power(&self) -> f64 {
        self.power
    }

    /// Whether the force acts in the drift ([`Self::drift`]; set with
    /// [`Self::set_subcycle`]) rather than in the rates with its step limit.
    pub fn subcycles(&self) -> bool {
        self.subcycle
    }

    /// Puts the force in the drift (`true`: one global step) or in the rates with its step
    /// limit (`false`, the default: individual time steps, whose drift is not sub-cycled).
    pub fn set_subcycle(&mut self, on: bool) {
        self.subcycle = on;
    }

    /// The step limit of the last application, s, and the particle that set it
    /// (infinite without walls).
    pub fn step_limit(&self) -> (f64, usize) {
        self.dt
    }

    /// The repulsion's acceleration of real particle `i` per axis as of its last
    /// evaluation, m/s^2, when the force acts in the rates (zero when it acts in the drift,
    /// and without walls).
    pub fn acceleration_of(&self, i: usize) -> [f64; 3] {
        self.acc_of.get(i).copied().unwrap_or([0.0; 3])
    }

    /// The step limit of real particle `i` as of its last evaluation, s (infinite away
    /// from the walls and without walls).
    pub fn step_limit_of(&self, i: usize) -> f64 {
        self.dt_of.get(i).copied().unwrap_or(f64::INFINITY)
    }

    /// Adds the repulsion of every repelling plane to the accelerations `rates[i].dv` of
    /// the real particles evaluated in this step (`active(i)`; all with global steps) and
    /// records their step limits and the power (see the type's doc); `xi` is the Courant
    /// number. The constants are set at the first call that finds a wall, from the
    /// particles and the materials' detonation velocities. The step limit and the power
    /// cover every real particle, the others' as of their last evaluation.
    pub fn apply<const D: usize>(
        &mut self,
        planes: &[Plane],
        p: &Particles<D>,
        materials: &[Material],
        xi: f64,
        rates: &mut [Rates<D>],
        active: impl Fn(usize) -> bool,
    ) {
        self.dt = (f64::INFINITY, 0);
        if !planes.iter().any(|pl| pl.kind.repels()) {
            return;
        }
        let n = p.n_real;
        self.dt_of.resize(n, f64::INFINITY);
        self.acc_of.resize(n, [0.0; 3]);
        for i in (0..n).filter(|&i| active(i)) {
            self.dt_of[i] = f64::INFINITY;
            self.acc_of[i] = [0.0; 3];
        }
        if self.r0 == 0.0 {
            let walls: Vec<&Plane> = planes.iter().filter(|pl| pl.kind.repels()).collect();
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
            self.r0 = if h0.is_finite() { h0 / 6.0 } else { 0.0 };
            // per material: D_CJ^2 for an explosive, else its largest initial c^2
            let nm = p.mat[..p.n_real]
                .iter()
                .map(|&m| m as usize + 1)
                .max()
                .unwrap_or(0);
            self.d_mat = (0..nm)
                .map(|k| {
                    let det = materials
                        .get(k)
                        .and_then(|m| m.explosive.map(|e| e.velocity))
                        .unwrap_or(0.0);
                    let c = (0..p.n_real)
                        .filter(|&i| p.mat[i] as usize == k)
                        .map(|i| p.c[i])
                        .fold(1.0, f64::max);
                    det.max(c).powi(2)
                })
                .collect();
        }
        if self.subcycle {
            // the force acts in the drift (Self::drift), not in the rates
            self.power = 0.0;
            return;
        }
        let r0 = self.r0;
        for pl in planes.iter().filter(|pl| pl.kind.repels()) {
            for i in (0..n).filter(|&i| active(i)) {
                let r = pl.depth(p.x[i][pl.axis]);
                if r >= 2.0 * p.h[i].max(r0) {
                    continue; // neither approaching nor inside the range
                }
                let d_i = self.d_mat.get(p.mat[i] as usize).copied().unwrap_or(1.0);
                // speed toward the wall: no step may carry a particle near the wall across
                // more than a fraction xi of its distance to it, or it lands deep inside the
                // stiff (r^-13) repulsion and is thrown back with energy it never had
                let toward = if pl.upper {
                    p.v[i][pl.axis]
                } else {
                    -p.v[i][pl.axis]
                };
                self.dt_of[i] = self.dt_of[i].min(step_rule(r, r0, toward, d_i, xi));
                let a = wall_repulsion(r, r0, d_i);
                if a != 0.0 {
                    // the force points into the fluid
                    let an = if pl.upper { -a } else { a };
                    rates[i].dv[pl.axis] += an;
                    self.acc_of[i][pl.axis] += an;
                }
            }
        }
        let mut power = 0.0;
        for i in 0..n {
            if self.dt_of[i] < self.dt.0 {
                self.dt = (self.dt_of[i], i);
            }
            for k in 0..D {
                power += p.m[i] * self.acc_of[i][k] * p.v[i][k];
            }
        }
        self.power = power;
    }

    /// The drift of one real particle (material `mat`, smoothing length `h`, m) over `dt`
    /// (s) from its half-step velocity `v`, with the wall repulsion integrated in it: the
    /// inner loop of the multiple-time-step leapfrog (r-RESPA, Tuckerman, Berne & Martyna
    /// 1992, J. Chem. Phys. 97), in which the SPH forces kick at the outer step and the stiff
    /// wall force, which depends only on the particle's distance to each wall, is
    /// integrated by velocity-Verlet sub-steps that resolve it, by the rules of the step
    /// limit ([`step_rule`]) with the Courant number [`SUBSTEP_COURANT`]. An axis with no
    /// wall within reach of the particle in this step drifts in one piece. `x` and `v` are updated (`v` is
    /// then the half-step velocity of the closing kick); returns the work of the force on
    /// the particle, J/kg.
    pub fn drift<const D: usize>(
        &mut self,
        planes: &[Plane],
        mat: u16,
        h: f64,
        x: &mut [f64; D],
        v: &mut [f64; D],
        dt: f64,
    ) -> f64 {
        let xi = SUBSTEP_COURANT;
        /// A bound on the sub-steps of one drift (a particle the force cannot stop would
        /// otherwise take steps without end; it then drifts the rest of the step, and the
        /// wall check after the drift stops the run if it crossed).
        const MAX_SUBSTEPS: u64 = 1_000_000;
        let r0 = self.r0;
        let mut work = 0.0;
        for axis in 0..D {
            let walls = || {
                planes
                    .iter()
                    .filter(move |pl| pl.kind.repels() && pl.axis == axis)
            };
            // within reach: inside the range, or able to enter it in this step
            let reaches = |pl: &Plane| {
                let r = pl.depth(x[axis]);
                let toward = if pl.upper { v[axis] } else { -v[axis] };
                r < r0 || r - r0 <= toward.max(0.0) * dt
            };
            if r0 == 0.0 || !walls().any(reaches) {
                x[axis] += dt * v[axis];
                continue;
            }
            let d_i = self.d_mat.get(mat as usize).copied().unwrap_or(1.0);
            let acc = |xa: f64| -> f64 {
                walls()
                    .map(|pl| {
                        let a = wall_repulsion(pl.depth(xa), r0, d_i);
                        if pl.upper {
                            -a
                        } else {
                            a
                        }
                    })
                    .sum()
            };
            // the step limit of Self::apply at this state
            let limit = |xa: f64, va: f64| -> f64 {
                let mut dt = f64::INFINITY;
                for pl in walls() {
                    let r = pl.depth(xa);
                    if r >= 2.0 * h.max(r0) {
                        continue;
                    }
                    let toward = if pl.upper { va } else { -va };
                    dt = dt.min(step_rule(r, r0, toward, d_i, xi));
                }
                dt
            };
            let (mut xa, mut va) = (x[axis], v[axis]);
            let v0 = va;
            let mut a = acc(xa);
            let mut t = 0.0;
            let mut k = 0;
            loop {
                let rest = dt - t;
                let step = limit(xa, va).min(rest);
                if k >= MAX_SUBSTEPS || !(step > 0.0) {
                    xa += rest * va;
                    break;
                }
                va += 0.5 * step * a;
                xa += step * va;
                a = acc(xa);
                va += 0.5 * step * a;
                t += step;
                k += 1;
                if step == rest {
                    break;
                }
            }
            self.substeps += k;
            self.max_substeps = self.max_substeps.max(k);
            work += 0.5 * (va * va - v0 * v0);
            x[axis] = xa;
            v[axis] = va;
        }
        work
    }
}
