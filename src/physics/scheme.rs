//! The standard SPH scheme of the paper: pair terms of eq. (17) with Monaghan's artificial
//! viscosity, eqs. (14)-(16), gathered per particle (each particle sums over its own
//! neighbours, so the result is the same whatever the number of threads).

use crate::engine::neighbors::NeighbourList;
use crate::engine::particles::Particles;
use crate::physics::kernel;
use crate::vector::{dot, Vector};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// How the density is obtained.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DensityMode {
    /// Integrate the continuity equation, eq. (17a) (default; keeps interfaces sharp).
    Continuity,
    /// Summation density, eq. (9) with f = rho, over neighbours of the same material only
    /// (summing over all materials smears 1000:1 interfaces; REFERENCE.md section 7).
    Summation,
    /// Number-density summation over all neighbours, `rho_i = m_i sum_j W_ij` (Hu & Adams
    /// 2006, J. Comput. Phys. 213; Ott & Schnetter 2003): the kernel sum counts particles,
    /// not mass, so an interface between equal-volume particles of 1630:1 mass stays
    /// sharp, and unlike the continuity density it is always consistent with the particle
    /// distribution (an expanding, nearly empty products core cannot run to zero density
    /// while its particles still fill the kernel). Its thermodynamic partners are
    /// [`MomentumForm::Volume`] and [`EnergyForm::OwnPressure`].
    Number,
    /// Continuity density (eq. 17a, in the chosen [`ContinuityForm`]) at and near material
    /// interfaces, replaced every step by the summation density (eq. 9) over the same
    /// material wherever all of a particle's neighbours are of its own material, and never
    /// below that summation density at an interface (where it covers only part of the
    /// kernel, so it is a lower bound: an outer products particle racing ahead of the rest
    /// into light air otherwise sees its continuity density fall to zero). In a liquid only
    /// the floor applies, capped at the liquid's reference density (it catches the spray of
    /// a cavitated shield, whose continuity density otherwise falls to zero): a reset
    /// changes the density without the pressure work, and for the stiff water EOS the
    /// later expansion then drains the internal energy below zero (the clipping at zero was
    /// measured to create 94 % of a shielded chamber's energy error). Keeps 1000:1 interfaces sharp (and a
    /// light particle among heavy ones keeps its own small volume) while the interior of
    /// each material stays consistent with the particle distribution: the continuity
    /// density alone lets the nearly empty, expanding products core of a chamber run to
    /// zero density (its rate sum cannot follow the expansion, see the Sedov cases).
    Hybrid,
    /// Number density (as [`DensityMode::Number`], over all neighbours) for the gases, the
    /// hybrid continuity density (mixed form, with the summation floor capped at the
    /// reference density) for liquids and solids. In a chamber the products and the air
    /// then share the volume by the particle spacing, whatever their masses (a products
    /// particle is ~1330 times heavier than the air beside it), so that the two gases reach
    /// one pressure; the water keeps its own integrated density, so that air compressed
    /// against a shield does not compress the stiff water through the number sum. Each
    /// particle's pressure term is the partner of its own density rate,
    /// `Drho_i/Dt = sum_j w_i(j) v_ij . grad_i W_ij` with `w_i(j) = m_i` (gas),
    /// `m_j` (liquid, same material) or `rho_i m_j/rho_j` (liquid, other material), and
    /// `m_i Dv_i/Dt = -sum_j (p_i/rho_i^2 m_i w_i(j) + p_j/rho_j^2 m_j w_j(i)) grad_i W_ij`,
    /// so that with [`EnergyForm::OwnPressure`] (`De_i/Dt = p_i/rho_i^2 Drho_i/Dt` plus the
    /// viscous heating) total energy is conserved exactly, pair by pair. Needs
    /// `momentum = "mixed"`, `continuity = "mixed"` and `energy = "own_pressure"`.
    GasNumber,
}

impl DensityMode {
    /// Whether the density is a kernel sum over the positions (not integrated in time).
    pub fn is_summation(self) -> bool {
        matches!(self, DensityMode::Summation | DensityMode::Number)
    }
}

/// Form of the continuity equation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ContinuityForm {
    /// Paper eq. (17a): `Drho_i/Dt = sum_j m_j v_ij . grad_i W_ij`.
    Paper,
    /// Volume form `Drho_i/Dt = rho_i sum_j (m_j/rho_j) v_ij . grad_i W_ij`
    /// (consistent across density jumps; Colagrossi & Landrini 2003). Its thermodynamic
    /// partners are [`MomentumForm::Symmetric`] and [`EnergyForm::OwnPressure`]: only with
    /// both is each particle's pressure work exactly `p_i/rho_i^2 Drho_i/Dt` (also with the
    /// quasi-1D geometric terms); with the paper forms a particle at a density jump gets
    /// pressure work its density does not see (the cavitated water at the undex-sphere
    /// bubble wall stores it at p = 0 and runs away).
    Volume,
    /// The paper's form between particles of the same material and the volume form across
    /// material interfaces: `Drho_i/Dt = sum_{j same} m_j v_ij . grad_i W_ij + rho_i
    /// sum_{j other} (m_j/rho_j) v_ij . grad_i W_ij`. Within a material the rate does not
    /// depend on the neighbours' densities (the volume form's feedback lets a strongly
    /// expanding products core run to zero density); across an interface an air particle
    /// beside TNT no longer receives a rate 1630 times too big (REFERENCE.md section 7).
    /// Known weakness: a products particle isolated among rarefied air takes its volume
    /// change from the air's (large) particle volumes and can be over-compressed (measured
    /// on a 40 x 40 chamber: 5.5 x the TNT density); taking the paper's form for the denser
    /// particle of a pair instead stops that but leaves isolated products particles unable
    /// to expand at all, so the volume form stays.
    /// Its thermodynamic partners are [`MomentumForm::Mixed`] and [`EnergyForm::OwnPressure`].
    Mixed,
}

/// Form of the pressure term in the momentum and energy equations.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MomentumForm {
    /// Paper eq. (17b): `p_i/rho_i^2 + p_j/rho_j^2`.
    Paper,
    /// `(p_i + p_j)/(rho_i rho_j)`, often more robust at large density ratios.
    Symmetric,
    /// Hu & Adams (2006) volume form, `Dv_i/Dt = -(1/m_i) sum_j (p_i V_i^2 + p_j V_j^2)
    /// grad_i W_ij` with `V = m/rho`: the exact Lagrangian partner of the number density
    /// [`DensityMode::Number`] (with [`EnergyForm::OwnPressure`] the pressure work of
    /// particle i is `p_i V_i^2/m_i sum_j v_ij . grad_i W_ij = p_i/rho_i^2 Drho_i/Dt`).
    Volume,
    /// The partner of [`ContinuityForm::Mixed`]: the paper's `p_i/rho_i^2 + p_j/rho_j^2`
    /// between particles of the same material, `(p_i + p_j)/(rho_i rho_j)` across material
    /// interfaces. With [`EnergyForm::OwnPressure`] (pressure work `p_i/rho_i^2` times the
    /// particle's own continuity rate, pair by pair) total energy is conserved exactly and
    /// each particle's pressure work is `p dV` of its integrated density.
    Mixed,
}

/// Form of the energy equation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum EnergyForm {
    /// Paper eq. (17c): the symmetric half-sum
    /// `De_i/Dt = 1/2 sum_j m_j (p_i/rho_i^2 + p_j/rho_j^2 + Pi_ij) v_ij . grad_i W_ij`.
    Paper,
    /// Own-pressure form (Monaghan 1992, eq. 2.23): the pressure work uses only the
    /// particle's own pressure, `De_i/Dt = p_i/rho_i^2 sum_j m_j v_ij . grad_i W_ij
    /// + 1/2 sum_j m_j Pi_ij v_ij . grad_i W_ij` (with the symmetric momentum form:
    /// `p_i/(rho_i rho_j)`). Conserves total energy exactly with the same momentum equation
    /// and cannot drive `e` negative by a neighbour's pressure at a large pressure jump.
    OwnPressure,
}

/// Symmetry of a 1D problem (REFERENCE.md section 3).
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

/// Quasi-1D cylindrical/spherical symmetry with the planar SPH operators (REFERENCE.md 3).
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

/// Parameters of the pair physics.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SchemeParams {
    /// `alpha_Pi` of eq. (14).
    pub alpha: f64,
    /// `beta_Pi` of eq. (14).
    pub beta: f64,
    /// `varphi = eta h_ij` of eq. (15); paper 0.1.
    pub eta: f64,
    pub density: DensityMode,
    pub continuity: ContinuityForm,
    pub momentum: MomentumForm,
    pub energy: EnergyForm,
    /// With continuity density: every this many steps the density is re-initialised by the
    /// Shepard-filtered summation over the same material,
    /// `rho_i = sum_j m_j W_ij / sum_j (m_j/rho_j) W_ij` (Colagrossi & Landrini 2003),
    /// which removes the drift of the continuity density in violent expansions while
    /// keeping material interfaces sharp. 0 = never (the paper's scheme).
    pub reinit_every: u64,
    /// Model of unreacted explosive ahead of the detonation front.
    pub unburnt: UnburntModel,
    /// How the kernel of a pair is symmetrised.
    pub pair_kernel: PairKernel,
    /// `alpha_u` of the artificial thermal conductivity between particles of the same
    /// material (Price 2008, J. Comput. Phys. 227, eq. 28; 0 = none, the paper's scheme):
    /// `De_i/Dt += sum_j m_j alpha_u v_sig (e_i - e_j)/rho_ij  (x_ij/r) . grad_i W_ij` with
    /// `v_sig = sqrt(|p_i - p_j|/rho_ij)`, `rho_ij` the mean density. It conserves the total
    /// energy pair by pair and lets a shock-heated gas particle share its excess internal
    /// energy with its neighbours until their pressures agree: with a summation density a
    /// hot particle cannot take the larger volume its entropy calls for, and stays a
    /// pressure spike (a "pressure blip" at a contact).
    pub conductivity: f64,
    /// Bit `k` set: material `k` is a gas (set by the simulation from its materials; used
    /// by [`DensityMode::GasNumber`]).
    #[serde(skip)]
    pub gas_mask: u64,
}

/// An inconsistent combination of scheme options: the case key at fault and what was
/// expected.
#[derive(Debug, Clone, PartialEq)]
pub struct SchemeError {
    pub key: &'static str,
    pub message: String,
}

impl SchemeParams {
    /// The consistency check of the options, run when a case is read: the viscosity
    /// coefficients, what quasi-1D geometry supports, and the partners that the gas number
    /// density needs.
    pub fn check(&self, geometry: Geometry) -> Result<(), SchemeError> {
        let err = |key: &'static str, message: String| Err(SchemeError { key, message });
        if !(self.alpha >= 0.0 && self.beta >= 0.0 && self.eta > 0.0) {
            return err("scheme", "expected alpha >= 0, beta >= 0, eta > 0".into());
        }
        if geometry != Geometry::Planar {
            if self.density != DensityMode::Continuity {
                return err(
                    "scheme.density",
                    "quasi-1D geometry needs the continuity density".into(),
                );
            }
            if self.momentum == MomentumForm::Volume {
                return err(
                    "scheme.momentum",
                    "quasi-1D geometry supports momentum = \"paper\" or \"symmetric\"".into(),
                );
            }
        }
        if self.density == DensityMode::GasNumber {
            for (key, ok, want) in [
                (
                    "scheme.momentum",
                    self.momentum == MomentumForm::Mixed,
                    "mixed",
                ),
                (
                    "scheme.continuity",
                    self.continuity == ContinuityForm::Mixed,
                    "mixed",
                ),
                (
                    "scheme.energy",
                    self.energy == EnergyForm::OwnPressure,
                    "own_pressure",
                ),
            ] {
                if !ok {
                    return err(
                        key,
                        format!("density = \"gas_number\" needs {key} = \"{want}\" (its thermodynamic partner)"),
                    );
                }
            }
        }
        Ok(())
    }

    /// Whether material `mat` is marked a gas in [`SchemeParams::gas_mask`].
    #[inline(always)]
    pub fn is_gas(&self, mat: u16) -> bool {
        mat < 64 && self.gas_mask >> mat & 1 == 1
    }
}

/// Symmetrisation of the kernel of a pair `i, j` (both are symmetric in `i` and `j`, so
/// that momentum and energy stay conserved pair by pair).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum PairKernel {
    /// `W_ij = (W(r, h_i) + W(r, h_j))/2` (Hernquist & Katz 1989; default).
    #[default]
    Mean,
    /// `W_ij = W(r, max(h_i, h_j))`. Needed where a few particles are much bigger than
    /// their neighbours (the paper's heavy products particles among air, with
    /// [`crate::engine::smoothing::SmoothingParams::volume_floor`]): with the mean kernel a light
    /// particle near the centre of a big one sees `V_big W(r, h_small)/2`, a volume
    /// weight `V_big/V_small` times too large; with the larger `h` every pair weight
    /// `V_j W_ij` stays below `V_j W(0, h_j)`, a bounded fraction of one.
    MaxH,
}

/// The pair kernel `W_ij` (m^-D) of [`PairKernel`].
#[inline(always)]
pub fn pair_w<const D: usize>(r: f64, hi: f64, hj: f64, mode: PairKernel) -> f64 {
    match mode {
        PairKernel::Mean => 0.5 * (kernel::w::<D>(r, hi) + kernel::w::<D>(r, hj)),
        PairKernel::MaxH => kernel::w::<D>(r, hi.max(hj)),
    }
}

/// The pair kernel's `(1/r) dW_ij/dr` (so that `grad_i W_ij = x_ij g`), `ihi = 1/h_i`.
#[inline(always)]
pub fn pair_grad<const D: usize>(r: f64, ihi: f64, hi: f64, hj: f64, mode: PairKernel) -> f64 {
    match mode {
        PairKernel::Mean => {
            0.5 * (kernel::grad_factor_ih::<D>(r, ihi) + kernel::grad_factor_ih::<D>(r, 1.0 / hj))
        }
        PairKernel::MaxH => kernel::grad_factor_ih::<D>(r, 1.0 / hi.max(hj)),
    }
}

/// How unreacted explosive behaves before the front reaches it (see [`crate::physics::detonation`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum UnburntModel {
    /// Inert (p = 0) and held at rest, state unchanged (REFERENCE.md section 2).
    Hold,
    /// Free to move; no pressure under expansion, and under compression the pressure of
    /// its EOS above the reference state, `max(0, p(rho, e) - p(rho0, E0))`, so that the
    /// front can precompress it (a crude ZND spike) instead of piling particles up.
    Compressible,
    /// Programmed burn with a burn fraction (Wilkins' lighting time plus beta burn): the EOS
    /// pressure is scaled by `F = max(F_t, F_beta)`, `F_t = clamp((t - t_b) D/(2h) + 1/2)`
    /// spreading the burn over the kernel width centred on the front, and the compression
    /// fraction [`crate::physics::detonation::beta_fraction`]; the explosive moves freely.
    Ramp,
}

impl Default for SchemeParams {
    fn default() -> Self {
        SchemeParams {
            alpha: 1.0,
            beta: 1.0,
            eta: 0.1,
            density: DensityMode::Continuity,
            continuity: ContinuityForm::Paper,
            momentum: MomentumForm::Paper,
            energy: EnergyForm::Paper,
            reinit_every: 0,
            unburnt: UnburntModel::Ramp,
            pair_kernel: PairKernel::Mean,
            conductivity: 0.0,
            gas_mask: 0,
        }
    }
}

/// Time derivatives and diagnostics of one real particle.
#[derive(Debug, Clone, Copy)]
pub struct Rates<const D: usize> {
    /// `Drho/Dt`, kg/m^3/s.
    pub drho: f64,
    /// `Dv/Dt`, m/s^2.
    pub dv: Vector<D>,
    /// `De/Dt`, W/kg.
    pub de: f64,
    /// SPH estimate of `div v`, 1/s: `-sum_j (m_j/rho_j) v_ij . grad_i W_ij`.
    pub divv: f64,
    /// Largest `h_ij |v_ij . x_ij| / (r^2 + varphi^2)` (the viscous `mu`), m/s, for the step.
    pub mu_max: f64,
    /// Largest relative speed `|v_ij|` to a neighbour, m/s (limits the step so that no
    /// neighbour moves more than a fraction of `h` per step, approaching or receding).
    pub v_rel_max: f64,
    /// `D ln(rho*)/Dt` of the planar density that the kernel sees (= `Drho/Dt / rho` in
    /// planar geometry), 1/s; drives eq. (21).
    pub dln_rho_planar: f64,
    /// Number of interacting neighbours (self excluded).
    pub pairs: u32,
}

impl<const D: usize> Default for Rates<D> {
    fn default() -> Self {
        Rates {
            drho: 0.0,
            dv: [0.0; D],
            de: 0.0,
            divv: 0.0,
            mu_max: 0.0,
            v_rel_max: 0.0,
            dln_rho_planar: 0.0,
            pairs: 0,
        }
    }
}

/// Monaghan artificial viscosity `Pi_ij`, eqs. (14)-(16). `vr = v_ij . x_ij`, `r2 = |x_ij|^2`.
/// Returns `(Pi_ij, |phi_ij|)`.
#[inline(always)]
pub fn artificial_viscosity(
    vr: f64,
    r2: f64,
    h_ij: f64,
    c_ij: f64,
    rho_ij: f64,
    prm: &SchemeParams,
) -> (f64, f64) {
    if vr >= 0.0 {
        return (0.0, 0.0);
    }
    let vphi = prm.eta * h_ij;
    let phi = h_ij * vr / (r2 + vphi * vphi);
    (
        (-prm.alpha * c_ij * phi + prm.beta * phi * phi) / rho_ij,
        -phi,
    )
}

/// Per-particle quantity reused by every pair: `p_i / rho_i^2` (paper form) or `p_i`.
fn pressure_terms<const D: usize>(
    p: &Particles<D>,
    prm: &SchemeParams,
    geo: Option<&GeoFactors>,
    out: &mut Vec<f64>,
) {
    out.clear();
    match (prm.momentum, geo) {
        (MomentumForm::Paper | MomentumForm::Mixed, None) => {
            out.extend(p.p.iter().zip(&p.rho).map(|(&pp, &r)| pp / (r * r)))
        }
        (MomentumForm::Paper | MomentumForm::Mixed, Some(g)) => out.extend((0..p.len()).map(|i| {
            let r = p.rho[i] * g.g[i];
            p.p[i] / (r * r)
        })),
        (MomentumForm::Symmetric, _) => out.extend_from_slice(&p.p),
        // p V^2 = p m^2 / rho^2 (no quasi-1D geometry: rejected by the case checks)
        (MomentumForm::Volume, _) => out.extend((0..p.len()).map(|i| {
            let v = p.m[i] / p.rho[i];
            p.p[i] * v * v
        })),
    }
}

/// Computes the rates of eq. (17) for every real particle over its neighbour list.
pub fn compute_rates<const D: usize>(
    p: &Particles<D>,
    nl: &NeighbourList,
    prm: &SchemeParams,
    geo: Option<&GeoFactors>,
    scratch: &mut Vec<f64>,
    out: &mut Vec<Rates<D>>,
) {
    pressure_terms(p, prm, geo, scratch);
    let pt: &[f64] = scratch;
    out.resize(p.n_real, Rates::default());
    out.par_iter_mut()
        .with_min_len(128)
        .enumerate()
        .for_each(|(i, r)| {
            *r = rates_of(i, p, nl, prm, geo, pt);
        });
}

#[inline(always)]
fn rates_of<const D: usize>(
    i: usize,
    p: &Particles<D>,
    nl: &NeighbourList,
    prm: &SchemeParams,
    geo: Option<&GeoFactors>,
    pt: &[f64],
) -> Rates<D> {
    let xi = p.x[i];
    let vi = p.v[i];
    let hi = p.h[i];
    let ihi = 1.0 / hi;
    let gi = geo.map_or(1.0, |g| g.g[i]);
    let rhoi = p.rho[i] * gi; // planar density (= rho unless quasi-1D geometry)
    let ci = p.c[i];
    let pti = pt[i];
    let mut acc = Rates::<D>::default();
    let mut sum_vol = 0.0; // sum_j (m_j/rho_j) v_ij . grad W
    let mut sum_mass = 0.0; // sum_j m_j v_ij . grad W
    let mut sum_num = 0.0; // sum_j v_ij . grad W
    let mut sum_mixed = 0.0; // mass form within the material, volume form across
    let mati = p.mat[i];
    let gas_number = prm.density == DensityMode::GasNumber;
    let number_i = gas_number && prm.is_gas(mati);
    let mut de = 0.0;
    let mut vrel2 = 0.0;
    for &j in nl.of(i) {
        let j = j as usize;
        let xj = &p.x[j];
        let mut dx = [0.0; D];
        let mut r2 = 0.0;
        for k in 0..D {
            dx[k] = xi[k] - xj[k];
            r2 += dx[k] * dx[k];
        }
        let hj = p.h[j];
        let h_ij = 0.5 * (hi + hj);
        let r = r2.sqrt();
        // symmetrised kernel gradient: grad_i W_ij = dx * g (see crate::engine::neighbors)
        let g = pair_grad::<D>(r, ihi, hi, hj, prm.pair_kernel);
        let vj = &p.v[j];
        let mut vij = [0.0; D];
        for k in 0..D {
            vij[k] = vi[k] - vj[k];
        }
        let vr = dot(&vij, &dx);
        let rhoj = p.rho[j] * geo.map_or(1.0, |g| g.g[j]);
        let mj = p.m[j];
        let (pi_ij, mu) =
            artificial_viscosity(vr, r2, h_ij, 0.5 * (ci + p.c[j]), 0.5 * (rhoi + rhoj), prm);
        let (press, own) = match prm.momentum {
            MomentumForm::Paper => (pti + pt[j], pti),
            MomentumForm::Symmetric => {
                let inv = 1.0 / (rhoi * rhoj);
                ((pti + pt[j]) * inv, pti * inv)
            }
            MomentumForm::Volume => {
                let inv = 1.0 / (p.m[i] * mj);
                ((pti + pt[j]) * inv, pti * inv)
            }
            MomentumForm::Mixed if gas_number => {
                // each particle's weight w(.) of its own density rate (DensityMode::GasNumber)
                let same = p.mat[j] == mati;
                let wi = if number_i {
                    p.m[i] / mj
                } else if same {
                    1.0
                } else {
                    rhoi / rhoj
                };
                let wj = if prm.is_gas(p.mat[j]) {
                    mj / p.m[i]
                } else if same {
                    1.0
                } else {
                    rhoj / rhoi
                };
                (pti * wi + pt[j] * wj, pti * wi)
            }
            MomentumForm::Mixed => {
                if p.mat[j] == mati {
                    (pti + pt[j], pti)
                } else {
                    // (p_i + p_j)/(rho_i rho_j) from pt = p/rho^2
                    let (a, b) = (rhoi / rhoj, rhoj / rhoi);
                    (pti * a + pt[j] * b, pti * a)
                }
            }
        };
        let f = mj * (press + pi_ij) * g;
        for k in 0..D {
            acc.dv[k] -= f * dx[k];
        }
        let vgw = vr * g; // v_ij . grad_i W_ij
        de += match prm.energy {
            EnergyForm::Paper => 0.5 * f * vr,
            EnergyForm::OwnPressure => mj * (own + 0.5 * pi_ij) * vgw,
        };
        if prm.conductivity > 0.0 && p.mat[j] == mati {
            // Price (2008) eq. (28); r g = (x_ij/r) . grad_i W_ij
            let rho_m = 0.5 * (p.rho[i] + p.rho[j]);
            let vsig = ((p.p[i] - p.p[j]).abs() / rho_m).sqrt();
            de += prm.conductivity * mj * vsig * (p.e[i] - p.e[j]) / rho_m * r * g;
        }
        sum_mass += mj * vgw;
        sum_num += vgw;
        sum_mixed += if p.mat[j] == mati {
            mj * vgw
        } else {
            rhoi * mj / rhoj * vgw
        };
        sum_vol += mj / rhoj * vgw;
        if mu > acc.mu_max {
            acc.mu_max = mu;
        }
        let v2 = dot(&vij, &vij);
        if v2 > vrel2 {
            vrel2 = v2;
        }
        acc.pairs += 1;
    }
    acc.de = de;
    acc.v_rel_max = vrel2.sqrt();
    acc.divv = -sum_vol;
    acc.drho = match (prm.density, prm.continuity) {
        // the rate of the number density m_i sum_j W_ij itself (drives h and the step)
        (DensityMode::Number, _) => p.m[i] * sum_num,
        (DensityMode::GasNumber, _) if number_i => p.m[i] * sum_num,
        (_, ContinuityForm::Paper) => sum_mass,
        (_, ContinuityForm::Volume) => rhoi * sum_vol,
        (_, ContinuityForm::Mixed) => sum_mixed,
    };
    // relative rate of the planar density, for the smoothing length (eq. 21)
    acc.dln_rho_planar = acc.drho / rhoi;
    if let Some(g) = geo {
        // geometric source terms (REFERENCE.md section 3), see GeoFactors
        let r = xi[0];
        let vr_over_r = if r > 0.0 { vi[0] / r } else { 0.0 };
        for k in 0..D {
            acc.dv[k] *= gi;
        }
        acc.de = gi * acc.de - g.n * p.p[i] / p.rho[i] * vr_over_r;
        acc.drho = acc.drho / gi - g.n * p.rho[i] * vr_over_r;
        acc.divv += g.n * vr_over_r;
    }
    acc
}

/// Summation density over neighbours of the same material, eq. (9) with `f = rho`,
/// self term included: `rho_i = sum_j m_j (W(r_ij, h_i) + W(r_ij, h_j))/2`. Writes real
/// particles only.
pub fn summation_density<const D: usize>(
    p: &mut Particles<D>,
    nl: &NeighbourList,
    mode: PairKernel,
) {
    let n = p.n_real;
    let pr: &Particles<D> = p;
    let rho: Vec<f64> = (0..n)
        .into_par_iter()
        .with_min_len(128)
        .map(|i| {
            let (num, _) = same_material_sums(pr, nl, i, mode);
            num
        })
        .collect();
    p.rho[..n].copy_from_slice(&rho);
}

/// `(sum_j m_j W_ij, sum_j (m_j/rho_j) W_ij)` over particle `i` itself and its neighbours
/// of the same material, with the pair kernel of `mode`.
#[inline]
fn same_material_sums<const D: usize>(
    p: &Particles<D>,
    nl: &NeighbourList,
    i: usize,
    mode: PairKernel,
) -> (f64, f64) {
    let (xi, hi, mi) = (p.x[i], p.h[i], p.mat[i]);
    let w0 = kernel::w::<D>(0.0, hi);
    let mut num = p.m[i] * w0;
    let mut den = p.m[i] / p.rho[i] * w0;
    for &j in nl.of(i) {
        let j = j as usize;
        if p.mat[j] == mi {
            let r = crate::vector::norm2(&crate::vector::sub(&xi, &p.x[j])).sqrt();
            let w = pair_w::<D>(r, hi, p.h[j], mode);
            num += p.m[j] * w;
            den += p.m[j] / p.rho[j] * w;
        }
    }
    (num, den)
}

/// Number density, `rho_i = m_i sum_j W_ij` over particle `i` itself and all its
/// neighbours (every material, ghosts included) with the symmetrised kernel (see
/// [`DensityMode::Number`]). Writes real particles only.
pub fn number_density<const D: usize>(p: &mut Particles<D>, nl: &NeighbourList, mode: PairKernel) {
    let n = p.n_real;
    let pr: &Particles<D> = p;
    let rho: Vec<f64> = (0..n)
        .into_par_iter()
        .with_min_len(128)
        .map(|i| number_density_of(pr, nl, i, mode))
        .collect();
    p.rho[..n].copy_from_slice(&rho);
}

/// `m_i sum_j W_ij` over particle `i` itself and all its neighbours.
#[inline]
fn number_density_of<const D: usize>(
    p: &Particles<D>,
    nl: &NeighbourList,
    i: usize,
    mode: PairKernel,
) -> f64 {
    let (xi, hi) = (p.x[i], p.h[i]);
    let mut sum = kernel::w::<D>(0.0, hi);
    for &j in nl.of(i) {
        let j = j as usize;
        let r = crate::vector::norm2(&crate::vector::sub(&xi, &p.x[j])).sqrt();
        sum += pair_w::<D>(r, hi, p.h[j], mode);
    }
    p.m[i] * sum
}

/// The kernel-sum density of a [`DensityMode::is_summation`] mode (no-op for the others:
/// the hybrid density goes through [`hybrid_targets`] and [`apply_hybrid`]).
pub fn sum_density<const D: usize>(
    mode: DensityMode,
    p: &mut Particles<D>,
    nl: &NeighbourList,
    pair: PairKernel,
) {
    match mode {
        DensityMode::Summation => summation_density(p, nl, pair),
        DensityMode::Number => number_density(p, nl, pair),
        DensityMode::Continuity | DensityMode::Hybrid | DensityMode::GasNumber => {}
    }
}

/// [`DensityMode::Hybrid`]: for every real particle, its same-material summation density
/// and whether it is to take it outright (all of its neighbours are of its own material).
/// A material with a finite `liquid_cap[mat]` (kg/m^3) only gets the floor, and never above
/// the cap (its reference density, where the liquid's pressure is about zero). A material
/// marked in `number[mat]` takes its number density outright ([`DensityMode::GasNumber`]).
pub fn hybrid_targets<const D: usize>(
    p: &Particles<D>,
    nl: &NeighbourList,
    liquid_cap: &[f64],
    number: &[bool],
    mode: PairKernel,
) -> Vec<(f64, bool)> {
    (0..p.n_real)
        .into_par_iter()
        .with_min_len(128)
        .map(|i| {
            let mi = p.mat[i];
            if number.get(mi as usize).copied().unwrap_or(false) {
                return (number_density_of(p, nl, i, mode), true);
            }
            let cap = liquid_cap.get(mi as usize).copied().unwrap_or(f64::NAN);
            if cap.is_finite() {
                return (same_material_sums(p, nl, i, mode).0.min(cap), false);
            }
            let sum = same_material_sums(p, nl, i, mode).0;
            (sum, nl.of(i).iter().all(|&j| p.mat[j as usize] == mi))
        })
        .collect()
}

/// Applies [`hybrid_targets`]: the summation density in the interior, at least the
/// summation density at interfaces. Returns how many densities were changed.
pub fn apply_hybrid(rho: &mut [f64], targets: &[(f64, bool)]) -> usize {
    let mut count = 0;
    for (r, &(sum, interior)) in rho.iter_mut().zip(targets) {
        if interior || sum > *r {
            *r = sum;
            count += 1;
        }
    }
    count
}

/// Shepard-filtered density over neighbours of the same material (see
/// [`SchemeParams::reinit_every`]). Writes real particles only.
pub fn shepard_density<const D: usize>(p: &mut Particles<D>, nl: &NeighbourList, mode: PairKernel) {
    let n = p.n_real;
    let pr: &Particles<D> = p;
    let rho: Vec<f64> = (0..n)
        .into_par_iter()
        .with_min_len(128)
        .map(|i| {
            let (num, den) = same_material_sums(pr, nl, i, mode);
            if den > 0.0 {
                num / den
            } else {
                pr.rho[i]
            }
        })
        .collect();
    p.rho[..n].copy_from_slice(&rho);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::engine::neighbors::Grid;
    use crate::engine::particles::Seed;

    /// On a uniform 2D lattice at rest with uniform pressure, the momentum rate of an interior
    /// particle vanishes by symmetry and the summation density equals the lattice density.
    #[test]
    fn uniform_lattice_is_in_equilibrium_and_sums_to_its_density() {
        let dx = 0.01;
        let rho0 = 2.0;
        let mut seeds = Vec::new();
        for i in 0..20 {
            for j in 0..20 {
                seeds.push(Seed::<2> {
                    x: [i as f64 * dx, j as f64 * dx],
                    v: [0.0; 2],
                    m: rho0 * dx * dx,
                    rho: rho0,
                    e: 1.0,
                    h: 1.3 * dx,
                    mat: 0,
                    t_burn: f64::INFINITY,
                });
            }
        }
        let mut p = Particles::from_seeds(&seeds, &[]);
        p.p.iter_mut().for_each(|x| *x = 7.0);
        p.c.iter_mut().for_each(|x| *x = 3.0);
        let grid = Grid::build(&p.x, 2.0 * 1.3 * dx);
        let mut nl = NeighbourList::default();
        nl.rebuild(&grid, &p.x, &p.h, p.n_real);
        let mut out = Vec::new();
        let mut scratch = Vec::new();
        compute_rates(
            &p,
            &nl,
            &SchemeParams::default(),
            None,
            &mut scratch,
            &mut out,
        );
        let centre = 10 * 20 + 10;
        assert!(out[centre]
            .dv
            .iter()
            .all(|a| a.abs() < 1e-9 * 7.0 / (rho0 * dx)));
        assert_eq!(out[centre].drho, 0.0);
        summation_density(&mut p, &nl, PairKernel::Mean);
        assert!(
            (p.rho[centre] - rho0).abs() < 0.01 * rho0,
            "{}",
            p.rho[centre]
        );
    }

    /// Thermodynamic consistency (the undex-sphere blow-up): only the volume continuity form
    /// with the symmetric momentum form and the own-pressure energy form gives every particle
    /// exactly `De_i/Dt = p_i/rho_i^2 Drho_i/Dt` (no artificial viscosity), i.e. the pressure
    /// work is exactly `p dV` of its own integrated density, also with the quasi-1D geometric
    /// source terms. The other forms give a particle next to a density jump pressure work
    /// that its density does not see (a spurious entropy change), which a stiff EOS with a
    /// large `dp/de` (the water EOS: `(b0 + b1 mu) rho0` ~ 5e8 Pa per MJ/kg) turns into a
    /// pressure it cannot hold.
    #[test]
    fn own_pressure_symmetric_is_isentropic_with_volume_continuity() {
        let mut seeds = Vec::new();
        let mut s = 777u64;
        let mut rnd = || {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (s >> 11) as f64 / (1u64 << 53) as f64
        };
        // gas (coarse, light) next to water (fine, dense): 20:1 in h, ~10:1 in density
        let mut x = 0.1;
        for i in 0..80 {
            let gas = i < 30;
            let dx = if gas { 2e-3 } else { 1e-4 };
            let rho = if gas { 100.0 } else { 1000.0 } * (1.0 + 0.2 * rnd());
            seeds.push(Seed::<1> {
                x: [x],
                v: [100.0 * rnd()],
                m: rho * dx,
                rho,
                e: 1e5,
                h: 1.3 * dx,
                mat: (!gas) as u16,
                t_burn: f64::INFINITY,
            });
            x += dx;
        }
        let mut p = Particles::from_seeds(&seeds, &[]);
        for i in 0..p.len() {
            p.p[i] = 1e7 * (1.0 + rnd());
            p.c[i] = 1e3;
        }
        let g: Vec<f64> = (0..p.len()).map(|_| 1.0 + 3.0 * rnd()).collect();
        let grid = Grid::build(&p.x, 2.0 * 1.3 * 2e-3);
        let mut nl = NeighbourList::default();
        nl.rebuild(&grid, &p.x, &p.h, p.n_real);
        let worst = |momentum, energy, geo: Option<&GeoFactors>| {
            let prm = SchemeParams {
                alpha: 0.0,
                beta: 0.0,
                continuity: ContinuityForm::Volume,
                momentum,
                energy,
                ..Default::default()
            };
            let mut out = Vec::new();
            compute_rates(&p, &nl, &prm, geo, &mut Vec::new(), &mut out);
            (0..p.n_real)
                .map(|i| {
                    let pdv = p.p[i] / (p.rho[i] * p.rho[i]) * out[i].drho;
                    (out[i].de - pdv).abs() / (out[i].de.abs() + pdv.abs() + 1e-300)
                })
                .fold(0.0, f64::max)
        };
        let geo = GeoFactors { n: 2.0, g: &g };
        for geo in [None, Some(&geo)] {
            let ok = worst(MomentumForm::Symmetric, EnergyForm::OwnPressure, geo);
            assert!(ok < 1e-12, "own pressure + symmetric: {ok}");
            for (momentum, energy) in [
                (MomentumForm::Paper, EnergyForm::Paper),
                (MomentumForm::Paper, EnergyForm::OwnPressure),
                (MomentumForm::Symmetric, EnergyForm::Paper),
            ] {
                let bad = worst(momentum, energy, geo);
                assert!(bad > 0.1, "{momentum:?} {energy:?}: {bad}");
            }
        }
    }

    /// Pairwise antisymmetry: total momentum rate sum_i m_i a_i vanishes for random states
    /// of two materials (Newton's third law of the discrete equations), in 3D, and so does
    /// the total energy rate, also with the larger-h pair kernel and the thermal
    /// conductivity.
    #[test]
    fn momentum_rate_sums_to_zero() {
        let mut seeds = Vec::new();
        let mut s = 12345u64;
        let mut rnd = || {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (s >> 11) as f64 / (1u64 << 53) as f64
        };
        for _ in 0..300 {
            seeds.push(Seed::<3> {
                x: [rnd(), rnd(), rnd()],
                v: [rnd() - 0.5, rnd() - 0.5, rnd() - 0.5],
                m: 0.5 + rnd(),
                rho: 1.0 + rnd(),
                e: 1.0 + rnd(),
                h: 0.1 + 0.1 * rnd(),
                mat: (rnd() < 0.3) as u16,
                t_burn: f64::INFINITY,
            });
        }
        let mut p = Particles::from_seeds(&seeds, &[]);
        for i in 0..p.len() {
            p.p[i] = 1.0 + rnd();
            p.c[i] = 1.0 + rnd();
        }
        let mean = PairKernel::Mean;
        let hmax = p.h.iter().cloned().fold(0.0, f64::max);
        let grid = Grid::build(&p.x, 2.0 * hmax);
        let mut nl = NeighbourList::default();
        nl.rebuild(&grid, &p.x, &p.h, p.n_real);
        for (momentum, energy, pair_kernel, conductivity) in [
            (MomentumForm::Paper, EnergyForm::Paper, mean, 0.0),
            (MomentumForm::Paper, EnergyForm::OwnPressure, mean, 0.0),
            (MomentumForm::Symmetric, EnergyForm::Paper, mean, 0.0),
            (MomentumForm::Symmetric, EnergyForm::OwnPressure, mean, 0.0),
            // the chamber scheme: mixed forms, larger-h kernel, thermal conductivity
            (
                MomentumForm::Mixed,
                EnergyForm::OwnPressure,
                PairKernel::MaxH,
                1.0,
            ),
            (MomentumForm::Paper, EnergyForm::Paper, mean, 1.0),
        ] {
            for density in [DensityMode::Continuity, DensityMode::GasNumber] {
                if density == DensityMode::GasNumber && momentum != MomentumForm::Mixed {
                    continue;
                }
                let prm = SchemeParams {
                    momentum,
                    energy,
                    pair_kernel,
                    conductivity,
                    density,
                    gas_mask: 0b01,
                    ..Default::default()
                };
                let mut out = Vec::new();
                compute_rates(&p, &nl, &prm, None, &mut Vec::new(), &mut out);
                let mut tot = [0.0; 3];
                let mut scale = 0.0;
                let mut power = 0.0; // d/dt of total energy: sum m (v.a + de)
                for i in 0..p.n_real {
                    for k in 0..3 {
                        tot[k] += p.m[i] * out[i].dv[k];
                        scale += (p.m[i] * out[i].dv[k]).abs();
                    }
                    power += p.m[i] * (dot(&p.v[i], &out[i].dv) + out[i].de);
                }
                assert!(tot.iter().all(|t| t.abs() < 1e-12 * scale), "{tot:?}");
                assert!(power.abs() < 1e-12 * scale, "energy rate {power}");
            }
        }
    }

    /// [`DensityMode::GasNumber`] on a 2D lattice of a gas beside a liquid whose particles
    /// are 1000 times heavier, at random pressures and velocities: every particle's
    /// pressure work is exactly `p_i/rho_i^2 Drho_i/Dt` of its own density rate, the gas
    /// rate is the time derivative of its number density `m_i sum_j W_ij` (checked by
    /// moving the particles a small step and summing again) and the liquid rate is the
    /// mixed continuity form.
    #[test]
    fn gas_number_forms_are_thermodynamically_consistent() {
        let dx = 0.01;
        let mut s = 777u64;
        let mut rnd = || {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (s >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut seeds = Vec::new();
        for i in 0..12 {
            for j in 0..12 {
                let liquid = i < 6;
                let rho = if liquid { 1000.0 } else { 1.0 };
                seeds.push(Seed::<2> {
                    x: [
                        i as f64 * dx + 0.1 * dx * rnd(),
                        j as f64 * dx + 0.1 * dx * rnd(),
                    ],
                    v: [rnd() - 0.5, rnd() - 0.5],
                    m: rho * dx * dx,
                    rho: rho * (0.9 + 0.2 * rnd()),
                    e: 1.0e5,
                    h: 1.3 * dx * (1.0 + 0.2 * rnd()),
                    mat: liquid as u16,
                    t_burn: f64::INFINITY,
                });
            }
        }
        let mut p = Particles::from_seeds(&seeds, &[]);
        for i in 0..p.len() {
            p.p[i] = 1.0e5 * (1.0 + rnd());
            p.c[i] = 300.0;
        }
        let grid = Grid::build(&p.x, 2.0 * 1.3 * 1.2 * dx);
        let mut nl = NeighbourList::default();
        nl.rebuild(&grid, &p.x, &p.h, p.n_real);
        let prm = SchemeParams {
            alpha: 0.0,
            beta: 0.0,
            density: DensityMode::GasNumber,
            continuity: ContinuityForm::Mixed,
            momentum: MomentumForm::Mixed,
            energy: EnergyForm::OwnPressure,
            pair_kernel: PairKernel::MaxH,
            gas_mask: 0b01,
            ..Default::default()
        };
        let mut out = Vec::new();
        compute_rates(&p, &nl, &prm, None, &mut Vec::new(), &mut out);
        let dt = 1.0e-9;
        let mut moved = p.clone();
        for i in 0..moved.len() {
            for k in 0..2 {
                moved.x[i][k] += dt * p.v[i][k];
            }
        }
        let (mut plus, mut minus) = (moved.clone(), moved);
        for i in 0..p.len() {
            for k in 0..2 {
                minus.x[i][k] -= 2.0 * dt * p.v[i][k];
            }
        }
        number_density(&mut plus, &nl, PairKernel::MaxH);
        number_density(&mut minus, &nl, PairKernel::MaxH);
        for i in 0..p.n_real {
            let pdv = p.p[i] / (p.rho[i] * p.rho[i]) * out[i].drho;
            assert!(
                (out[i].de - pdv).abs() <= 1e-12 * pdv.abs().max(1e-300),
                "{i}: {} {pdv}",
                out[i].de
            );
            if p.mat[i] == 0 {
                let fd = (plus.rho[i] - minus.rho[i]) / (2.0 * dt);
                assert!(
                    (out[i].drho - fd).abs() < 1e-6 * out[i].drho.abs() + 1e-3,
                    "{i}: {} {fd}",
                    out[i].drho
                );
            }
        }
    }

    /// A particle of 16 lattice volumes (h four times the lattice's) beside a lattice
    /// particle: with the larger-h pair kernel its volume weight `V_j W_ij` is at most
    /// `V_j W(0, h_j)` (analytic: 16 x 0.4547 / (4 x 1.3)^2 = 0.27), with the mean kernel
    /// it exceeds one (the light particle would count the big one as more than its whole
    /// neighbourhood).
    #[test]
    fn larger_h_pair_kernel_bounds_the_volume_weight_of_a_big_neighbour() {
        let dx = 0.01;
        let (h_small, h_big, v_big) = (1.3 * dx, 4.0 * 1.3 * dx, 16.0 * dx * dx);
        let bound = v_big * kernel::w::<2>(0.0, h_big);
        assert!((bound - 16.0 * 10.0 / (7.0 * std::f64::consts::PI) / 27.04).abs() < 1e-12);
        let mut worst_max: f64 = 0.0;
        let mut worst_mean: f64 = 0.0;
        for k in 0..=40 {
            let r = k as f64 * 0.1 * dx;
            worst_max = worst_max.max(v_big * pair_w::<2>(r, h_small, h_big, PairKernel::MaxH));
            worst_mean = worst_mean.max(v_big * pair_w::<2>(r, h_small, h_big, PairKernel::Mean));
        }
        assert!(
            worst_max <= bound * (1.0 + 1e-12) && bound < 0.3,
            "{worst_max}"
        );
        assert!(worst_mean > 1.0, "{worst_mean}");
        // the gradient is that of the one kernel, symmetric in i and j
        for k in 1..40 {
            let r = k as f64 * 0.1 * dx;
            let g = pair_grad::<2>(r, 1.0 / h_small, h_small, h_big, PairKernel::MaxH);
            let g2 = pair_grad::<2>(r, 1.0 / h_big, h_big, h_small, PairKernel::MaxH);
            let fd = (kernel::w::<2>(r + 1e-7, h_big) - kernel::w::<2>(r - 1e-7, h_big)) / 2e-7 / r;
            assert!((g - g2).abs() <= 1e-12 * g.abs() && (g - fd).abs() < 1e-5 * g.abs().max(1.0));
        }
    }

    /// Thermal conductivity between two particles at rest of one material: the hotter one
    /// loses exactly what the colder one gains, at the rate of Price (2008) eq. (28)
    /// computed by hand; none between two materials, none when switched off.
    #[test]
    fn conductivity_moves_heat_from_hot_to_cold_and_conserves_it() {
        let seed = |x: f64, e: f64, mat: u16| Seed::<2> {
            x: [x, 0.0],
            v: [0.0; 2],
            m: 2.0e-4,
            rho: 2.0,
            e,
            h: 0.01,
            mat,
            t_burn: f64::INFINITY,
        };
        for (mat_b, alpha) in [(0u16, 1.0), (1, 1.0), (0, 0.0)] {
            let mut p =
                Particles::from_seeds(&[seed(0.0, 3.0e5, 0), seed(0.012, 1.0e5, mat_b)], &[]);
            p.p = vec![0.4 * 2.0 * 3.0e5, 0.4 * 2.0 * 1.0e5];
            p.c = vec![300.0, 200.0];
            let grid = Grid::build(&p.x, 0.02);
            let mut nl = NeighbourList::default();
            nl.rebuild(&grid, &p.x, &p.h, p.n_real);
            let prm = SchemeParams {
                conductivity: alpha,
                energy: EnergyForm::OwnPressure,
                ..Default::default()
            };
            let mut out = Vec::new();
            compute_rates(&p, &nl, &prm, None, &mut Vec::new(), &mut out);
            if mat_b == 0 && alpha > 0.0 {
                let r = 0.012;
                let vsig = ((p.p[0] - p.p[1]) / 2.0).sqrt();
                let expect = 2.0e-4 * vsig * 2.0e5 / 2.0 * r * kernel::grad_factor::<2>(r, 0.01);
                assert!(out[0].de < 0.0 && (out[0].de - expect).abs() < 1e-12 * expect.abs());
                assert!((out[0].de + out[1].de).abs() < 1e-12 * out[0].de.abs());
            } else {
                assert_eq!((out[0].de, out[1].de), (0.0, 0.0));
            }
        }
    }
}
