//! Option enums of the scheme, each with the equations it selects: the density estimator,
//! the forms of the continuity, momentum and energy equations, the pair kernel and the
//! model of unreacted explosive. They are read from the case file's `[scheme]` table
//! (snake-case names) into [`super::SchemeParams`].

use crate::physics::kernel;
use serde::{Deserialize, Serialize};

/// Which pair interaction the scheme uses (docs/multimaterial.md).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum SchemeKind {
    /// The paper's scheme, section 4: eq. (17) with Monaghan's artificial viscosity,
    /// eqs. (14)-(16), in the forms chosen by the other options.
    Paper,
    /// The default: pairs exchange momentum and energy through the interface state of an
    /// acoustic Riemann solver with a limited reconstruction (`super::riemann`).
    #[default]
    Riemann,
}

/// Slope limiter of the Riemann scheme's reconstruction (Toro 2009, section 13.8).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Limiter {
    /// No reconstruction: first order, the solver's full dissipation on every pair.
    None,
    /// Minmod: the smaller slope of the two when they agree in sign, else zero.
    Minmod,
    /// Van Leer: the harmonic mean of the two slopes when they agree in sign, else zero.
    #[default]
    VanLeer,
}

/// How the density is obtained.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DensityMode {
    /// Integrate the continuity equation, eq. (17a) (default; keeps interfaces sharp).
    Continuity,
    /// Summation density, eq. (9) with f = rho, over neighbours of the same material only
    /// (summing over all materials smears 1000:1 interfaces; docs/pitfalls.md).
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
    /// With `kind = "riemann"`: the number density only for a gas particle whose
    /// neighbours are all gases, none 4 times lighter and none 4 times heavier at less than
    /// half its volume (`density::MASS_MATCH`); the Riemann scheme's continuity density with
    /// its summation floor elsewhere.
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
    /// beside TNT no longer receives a rate 1630 times too big (docs/pitfalls.md).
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
