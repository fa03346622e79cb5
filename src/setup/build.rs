//! From a validated [`Case`] to a [`Built`] simulation, one function per stage: the
//! material table ([`CaseSource::materials`]), the particles of each region (layout,
//! initial state, detonation times), the blast deposit, the boundary planes, the
//! simulation, the snapshot times and the gauges.

use crate::engine::boundary::Plane;
use crate::engine::integrate::Simulation;
use crate::engine::particles::{Particles, Seed};
use crate::engine::refine::{Resolution, SpacingField};
use crate::engine::step_control::StepParams;
use crate::physics::detonation::{self, Detonation};
use crate::physics::kernel;
use crate::physics::material::Material;
use crate::setup::case::CaseSource;
use crate::setup::error::CaseError;
use crate::setup::initial_state::deposit;
use crate::setup::layout::{graded_cells, graded_shell_edges, lattice_edges, stretched_edges};
use crate::setup::memory;
use crate::setup::schema::{face_axis, Case, Layout, Region, Time};
use crate::vector::Vector;

/// A built case: the simulation plus what the driver needs (outputs, gauges).
pub struct Built<const D: usize> {
    pub sim: Simulation<D>,
    pub case: Case,
    /// Name, position and, when the gauge is restricted, the mask over the simulation's
    /// materials that it sees.
    pub gauges: Vec<(String, Vector<D>, Option<Vec<bool>>)>,
    /// Snapshot times, s, sorted, ending with `time.end`.
    pub output_times: Vec<f64>,
    pub domain_min: Vector<D>,
    pub domain_max: Vector<D>,
}

impl CaseSource {
    /// Builds the particles and the simulation for dimension `D` (must equal `case.dimension`).
    pub fn build<const D: usize>(&self, case: &Case) -> Result<Built<D>, CaseError> {
        assert_eq!(D, case.dimension);
        let mats = self.materials(case)?;
        let (real, fixed) = self.particles::<D>(case, &mats)?;
        let particles = Particles::from_seeds(&real, &fixed);
        let sim = simulation(case, particles, mats, planes::<D>(case));
        let output_times = output_times(&case.time);
        let gauges = gauges(case, &sim);
        Ok(Built {
            sim,
            gauges,
            output_times,
            domain_min: arr::<D>(&case.domain.min),
            domain_max: arr::<D>(&case.domain.max),
            case: case.clone(),
        })
    }

    /// The real and the fixed particles of all regions, in region order, with the blast
    /// energy deposited on the real ones.
    fn particles<const D: usize>(
        &self,
        case: &Case,
        mats: &[Material],
    ) -> Result<(Vec<Seed<D>>, Vec<Seed<D>>), CaseError> {
        let equal_mass = equal_mass(case, mats, D);
        let n0 = case.smoothing.target(D);
        self.check_memory::<D>(case, mats, equal_mass)?;
        let mut real = Vec::new();
        let mut fixed = Vec::new();
        for (k, r) in case.regions.iter().enumerate() {
            let seeds = self.region_particles::<D>(case, k, mats, equal_mass, n0)?;
            if r.fixed {
                fixed.extend(seeds);
            } else {
                real.extend(seeds);
            }
        }
        if real.is_empty() {
            return Err(self.err("regions", "the regions produced no particle"));
        }
        // a ceiling on h below the particles' own smoothing lengths leaves them without
        // neighbours: the run would crawl on steps of 1e-14 s instead of stopping
        let (h_min, h_max) = (case.smoothing.h_min, case.smoothing.h_max);
        let smallest = real.iter().map(|s| s.h).fold(f64::INFINITY, f64::min);
        if h_max > 0.0 && h_max < 0.5 * smallest {
            return Err(self.err(
                "smoothing.h_max",
                format!(
                    "h_max = {h_max:e} m is below half of the smallest initial smoothing \
                     length ({smallest:e} m): the particles would have no neighbours"
                ),
            ));
        }
        let largest = real.iter().map(|s| s.h).fold(0.0, f64::max);
        if h_min > 2.0 * largest {
            return Err(self.err(
                "smoothing.h_min",
                format!(
                    "h_min = {h_min:e} m is above twice the largest initial smoothing length \
                     ({largest:e} m): every kernel would span many times its spacing"
                ),
            ));
        }
        perturb(&mut real, case.particles.perturbation, case.particles.seed);
        if let Some(b) = &case.blast {
            deposit(&mut real, &arr::<D>(&b.center), b.energy, b.radius)
                .map_err(|m| self.err("blast.radius", m))?;
        }
        Ok((real, fixed))
    }

    /// Refuses a case whose particles would need more memory than the process may use
    /// ([`memory`]), before any is allocated: first the lattice sites of the regions'
    /// bounding boxes (a bound), and only where that bound does not fit, the sites that
    /// become particles, counted without allocating.
    fn check_memory<const D: usize>(
        &self,
        case: &Case,
        mats: &[Material],
        equal_mass: Option<f64>,
    ) -> Result<(), CaseError> {
        let Some(avail) = memory::available() else {
            return Ok(());
        };
        let mut layouts = Vec::new();
        for (k, r) in case.regions.iter().enumerate() {
            let rho = r.rho.or(mats[mat_index(mats, &r.material)].rho0).unwrap();
            layouts.push(self.sites::<D>(case, k, rho, equal_mass)?);
        }
        let bound: u64 = layouts.iter().map(Sites::bound).sum();
        if memory::estimate(D, bound) <= avail {
            return Ok(());
        }
        let mut count = 0u64;
        for (k, sites) in layouts.iter().enumerate() {
            sites.for_each(|x, _| {
                let r = &case.regions[k];
                if r.shape.contains(x) && !case.regions[..k].iter().any(|q| q.shape.contains(x)) {
                    count += 1;
                }
            });
        }
        let need = memory::estimate(D, count);
        if need > avail {
            return Err(self.err(
                "regions",
                format!(
                    "{count} particles need about {} (estimated, {} B per particle in {D}D), \
                     more than the {} this process may use: coarsen the spacing",
                    memory::describe(need),
                    memory::bytes_per_particle(D),
                    memory::describe(avail)
                ),
            ));
        }
        Ok(())
    }

    /// The particles of region `k`: one per cell of its layout whose centre is inside the
    /// region and inside no earlier region; mass = rho x cell volume, `h` from eq. (20)
    /// with `n0` neighbours unless given.
    fn region_particles<const D: usize>(
        &self,
        case: &Case,
        k: usize,
        mats: &[Material],
        equal_mass: Option<f64>,
        n0: usize,
    ) -> Result<Vec<Seed<D>>, CaseError> {
        let r = &case.regions[k];
        let mi = mat_index(mats, &r.material);
        let mat = &mats[mi];
        let rho = r.rho.or(mat.rho0).unwrap();
        let e = self.region_energy(k, r, mat, rho)?;
        let v = r.velocity.as_deref().map(arr::<D>).unwrap_or([0.0; D]);
        let sites = self.sites::<D>(case, k, rho, equal_mass)?;
        if sites.bound() > 50_000_000 {
            return Err(self.err(
                &format!("regions[{k}].spacing"),
                format!("{} lattice sites; expected at most 5e7", sites.bound()),
            ));
        }
        let mut seeds = Vec::new();
        sites.for_each(|x, cell| {
            let x = *x;
            if !r.shape.contains(&x) || case.regions[..k].iter().any(|q| q.shape.contains(&x)) {
                return;
            }
            let m = rho * cell;
            let h = r.h.unwrap_or_else(|| kernel::initial_h(D, n0, m, rho));
            seeds.push(Seed {
                x,
                v,
                m,
                rho,
                e,
                h,
                mat: mi as u16,
                t_burn: burn_time(mat, r, &x),
            });
        });
        Ok(seeds)
    }

    /// The cells of the layout of region `k` (of density `rho`) over its bounding box.
    fn sites<const D: usize>(
        &self,
        case: &Case,
        k: usize,
        rho: f64,
        equal_mass: Option<f64>,
    ) -> Result<Sites<D>, CaseError> {
        let r = &case.regions[k];
        // the shape's bounding box within the domain (a region may reach through a
        // symmetry face: the lattice then starts on the plane)
        let (mut lo, mut hi) = r.shape.bounds();
        for a in 0..D {
            lo[a] = lo[a].max(case.domain.min[a]);
            hi[a] = hi[a].min(case.domain.max[a]);
        }
        match &r.layout {
            Layout::Lattice => {
                let spacing = r
                    .spacing
                    .or_else(|| equal_mass.map(|m| kernel::root_d(m / rho, D)))
                    .or(case.particles.spacing)
                    .unwrap();
                lattice_edges(&lo[..D], &hi[..D], spacing)
                    .map(Sites::Tensor)
                    .ok_or_else(|| {
                        self.err(
                            &format!("regions[{k}].spacing"),
                            format!(
                                "spacing {spacing:e} m gives too many lattice sites (at most 5e7)"
                            ),
                        )
                    })
            }
            Layout::Stretched {
                origin,
                spacing,
                factor,
                breaks,
            } => (0..D)
                .map(|a| {
                    stretched_edges(origin[a], *spacing, *factor, breaks, lo[a], hi[a]).ok_or_else(
                        || {
                            self.err(
                                &format!("regions[{k}].layout.spacing"),
                                "the stretched layout needs more than 1e7 cells along an axis",
                            )
                        },
                    )
                })
                .collect::<Result<_, _>>()
                .map(Sites::Tensor),
            Layout::Graded { origin, breaks, .. } => {
                let field = r.layout.field().expect("a graded layout");
                let end = (0..D).map(|a| hi[a] - origin[a]).fold(0.0, f64::max);
                let too_many = || {
                    self.err(
                        &format!("regions[{k}].layout.spacing"),
                        "the graded layout needs more than 1e7 shells or 5e7 cells",
                    )
                };
                let edges = graded_shell_edges(&field, breaks, end).ok_or_else(too_many)?;
                // a bound on the cells before they are made: the orthant's volume over the
                // smallest cell
                let smallest = field.spacing.min(field.outer_spacing);
                if (end / smallest).powi(D as i32) > 5.0e7 {
                    return Err(too_many());
                }
                Ok(Sites::Cells(graded_cells::<D>(origin, &edges)))
            }
        }
    }
}

/// The cells of a region's layout: a tensor grid (per-axis edges) or a list of cells.
enum Sites<const D: usize> {
    Tensor(Vec<Vec<f64>>),
    Cells(Vec<([f64; D], f64)>),
}

impl<const D: usize> Sites<D> {
    /// The number of cells (a bound on the particles the region gets).
    fn bound(&self) -> u64 {
        match self {
            Sites::Tensor(edges) => edges.iter().map(|e| e.len() as u64 - 1).product(),
            Sites::Cells(c) => c.len() as u64,
        }
    }

    /// Calls `f(centre, cell volume)` for every cell.
    fn for_each(&self, mut f: impl FnMut(&[f64; D], f64)) {
        match self {
            Sites::Tensor(edges) => for_each_site::<D>(edges, f),
            Sites::Cells(c) => c.iter().for_each(|(x, v)| f(x, *v)),
        }
    }
}

/// Index of the material `name` in the table.
fn mat_index(mats: &[Material], name: &str) -> usize {
    mats.iter().position(|m| m.name == name).unwrap()
}

/// `[particles] perturbation`: `x_k <- x_k (1 + a u)`, `u` uniform in [-1, 1] from a
/// SplitMix64 stream keyed by `seed`, the particle's index and the axis (the same
/// perturbation for any thread count and platform).
fn perturb<const D: usize>(real: &mut [Seed<D>], a: f64, seed: u64) {
    if a == 0.0 {
        return;
    }
    for (i, s) in real.iter_mut().enumerate() {
        for k in 0..D {
            let key = seed ^ ((i as u64) << 2 | k as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15);
            let u = (splitmix64(key) >> 11) as f64 / (1u64 << 53) as f64;
            s.x[k] *= 1.0 + a * (2.0 * u - 1.0);
        }
    }
}

/// SplitMix64 (Steele, Lea & Flood 2014): one output of the generator seeded with `z`.
fn splitmix64(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The particle mass for `particles.n` equal-mass particles, kg (kg/m^(3-d) in 1D and
/// 2D): the mass of the regions without their own spacing over `n`.
fn equal_mass(case: &Case, mats: &[Material], d: usize) -> Option<f64> {
    case.particles.n.map(|n| {
        let total: f64 = case
            .regions
            .iter()
            .filter(|r| r.spacing.is_none())
            .map(|r| {
                let rho = r.rho.or(mats[mat_index(mats, &r.material)].rho0).unwrap();
                rho * r.shape.volume(d)
            })
            .sum();
        total / n as f64
    })
}

/// Burn time of a particle at `x` of region `r` (of material `mat`), s: never for an
/// inert material, 0 for an instantaneous initiation (the default), else the programmed
/// burn time from the initiation point.
fn burn_time(mat: &Material, r: &Region, x: &[f64]) -> f64 {
    match (&mat.explosive, &r.detonation) {
        (None, _) => f64::INFINITY,
        (Some(_), None | Some(Detonation::Instantaneous)) => 0.0,
        (Some(ex), Some(Detonation::Programmed { point, velocity })) => {
            detonation::burn_time(x, point, velocity.unwrap_or(ex.velocity))
        }
    }
}

/// A symmetry, wall or no-slip plane for each face named in `[domain.faces]`.
fn planes<const D: usize>(case: &Case) -> Vec<Plane> {
    let mut planes = Vec::new();
    for (face, kind) in &case.domain.faces {
        let (axis, upper) = face_axis(face, D).unwrap();
        let pos = if upper {
            case.domain.max[axis]
        } else {
            case.domain.min[axis]
        };
        planes.push(Plane {
            axis,
            pos,
            upper,
            kind: *kind,
        });
    }
    planes
}

/// The simulation of the particles with the case's scheme, smoothing, time step,
/// geometry and refinement.
fn simulation<const D: usize>(
    case: &Case,
    particles: Particles<D>,
    mats: Vec<Material>,
    planes: Vec<Plane>,
) -> Simulation<D> {
    let stepping = StepParams {
        courant: case.time.courant,
        dt_max: case.time.dt_max,
        density_change: case.time.density_change,
        levels: case.time.levels,
        ..Default::default()
    };
    let mut sim = Simulation::new(
        particles,
        mats,
        case.scheme,
        case.smoothing,
        stepping,
        planes,
    );
    sim.set_geometry(case.geometry);
    sim.refine = case.refine;
    sim.resolution = resolution(case);
    sim
}

/// The target volumes of the volume-adaptive gas: `refine.spacing` as a uniform field,
/// else the field of the first graded layout, else the one spacing of the lattice
/// regions (none when they have several; the validation refuses `refine.split` then).
pub(crate) fn resolution(case: &Case) -> Option<Resolution> {
    let d = case.dimension;
    if let Some(w) = case.refine.spacing {
        return Some(Resolution {
            field: SpacingField::uniform(w),
            origin: case.domain.min.clone(),
        });
    }
    if let Some((r, f)) = case
        .regions
        .iter()
        .find_map(|r| r.layout.field().map(|f| (r, f)))
    {
        let Layout::Graded { origin, .. } = &r.layout else {
            unreachable!("only a graded layout has a field")
        };
        return Some(Resolution {
            field: f,
            origin: origin.clone(),
        });
    }
    let mut spacings = case
        .regions
        .iter()
        .filter(|r| matches!(r.layout, Layout::Lattice))
        .map(|r| r.spacing.or(case.particles.spacing));
    let first = spacings.next()??;
    spacings.all(|s| s == Some(first)).then(|| Resolution {
        field: SpacingField::uniform(first),
        origin: vec![0.0; d],
    })
}

/// Snapshot times, s: `output_times` before the end, every `output_every`, and the end,
/// sorted, without duplicates.
fn output_times(time: &Time) -> Vec<f64> {
    // snapshot times after the end (e.g. after `--set time.end=`) are skipped
    let mut output_times: Vec<f64> = time
        .output_times
        .iter()
        .copied()
        .filter(|&t| t < time.end)
        .collect();
    if time.output_every > 0.0 {
        let mut t = time.output_every;
        while t < time.end * (1.0 - 1e-12) {
            output_times.push(t);
            t += time.output_every;
        }
    }
    output_times.push(time.end);
    output_times.sort_by(|a, b| a.partial_cmp(b).unwrap());
    output_times.dedup_by(|a, b| (*a - *b).abs() <= 1e-12 * time.end);
    output_times
}

/// Name, position and material mask of each gauge (no mask: it sees every material).
fn gauges<const D: usize>(
    case: &Case,
    sim: &Simulation<D>,
) -> Vec<(String, Vector<D>, Option<Vec<bool>>)> {
    case.gauges
        .iter()
        .map(|g| {
            let mask = (!g.materials.is_empty()).then(|| {
                sim.materials
                    .iter()
                    .map(|m| g.materials.contains(&m.name))
                    .collect()
            });
            (g.name.clone(), arr::<D>(&g.position), mask)
        })
        .collect()
}

/// The first `D` components of `v` as a vector.
fn arr<const D: usize>(v: &[f64]) -> Vector<D> {
    let mut a = [0.0; D];
    a.copy_from_slice(&v[..D]);
    a
}

/// Calls `f(centre, cell volume)` for every cell of the per-axis `edges`, axis 0 fastest.
fn for_each_site<const D: usize>(edges: &[Vec<f64>], mut f: impl FnMut(&[f64; D], f64)) {
    let n: Vec<usize> = edges.iter().map(|e| e.len() - 1).collect();
    let total: usize = n.iter().product();
    for lin in 0..total {
        let mut x = [0.0; D];
        let mut cell = 1.0;
        let mut rem = lin;
        for a in 0..D {
            let c = rem % n[a];
            rem /= n[a];
            x[a] = 0.5 * (edges[a][c] + edges[a][c + 1]);
            cell *= edges[a][c + 1] - edges[a][c];
        }
        f(&x, cell);
    }
}
