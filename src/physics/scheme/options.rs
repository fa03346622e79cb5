//! Option enums of the scheme, each with the equations it selects: the pair interaction,
//! the Riemann scheme's limiter and the density estimator, and the pair kernel. They are
//! read from the case file's `[scheme]` table (snake-case names) into
//! [`super::SchemeParams`].
//!
//! The forms of the continuity, momentum and energy equations, the larger-h pair kernel,
//! the thermal conductivity and the hybrid and number densities that the chamber needed
//! before the Riemann scheme (2026-12-15) were removed on 2026-12-21 (issue 13): the paper's
//! scheme keeps its own forms, eq. (17), and the default needs none of them
//! (docs/multimaterial.md records what each gave).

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
    /// Integrate the continuity equation, eq. (17a) (keeps interfaces sharp); the paper's
    /// scheme's default. With the Riemann scheme: its continuity rate, with the summation
    /// floor of [`super::DensityPlan::Floor`].
    Continuity,
    /// The paper's scheme only: summation density, eq. (9) with f = rho, over neighbours of
    /// the same material only (summing over all materials smears 1000:1 interfaces;
    /// docs/pitfalls.md). Planar geometry only.
    Summation,
    /// The Riemann scheme only (its default): the number density `rho_i = m_i sum_j W_ij`
    /// (Hu & Adams 2006, J. Comput. Phys. 213) for a gas particle whose neighbours are all
    /// gases, none 4 times lighter and none 4 times heavier at less than half its volume
    /// (`density::MASS_MATCH`); the Riemann scheme's continuity density with its summation
    /// floor elsewhere. Among particles of alike mass the number density tiles the space
    /// whatever the particles' history: an expanding, nearly empty products core cannot
    /// run to zero density while its particles still fill the kernel.
    GasNumber,
}

impl DensityMode {
    /// Whether the density is a kernel sum over the positions (not integrated in time).
    pub fn is_summation(self) -> bool {
        matches!(self, DensityMode::Summation)
    }
}

/// The pair kernel `W_ij = (W(r, h_i) + W(r, h_j))/2` (Hernquist & Katz 1989), m^-D:
/// symmetric in `i` and `j`, so that momentum and energy stay conserved pair by pair.
#[inline(always)]
pub fn pair_w<const D: usize>(r: f64, hi: f64, hj: f64) -> f64 {
    0.5 * (kernel::w::<D>(r, hi) + kernel::w::<D>(r, hj))
}

/// The pair kernel's `(1/r) dW_ij/dr` (so that `grad_i W_ij = x_ij g`), `ihi = 1/h_i`.
#[inline(always)]
pub fn pair_grad<const D: usize>(r: f64, ihi: f64, hj: f64) -> f64 {
    0.5 * (kernel::grad_factor_ih::<D>(r, ihi) + kernel::grad_factor_ih::<D>(r, 1.0 / hj))
}
