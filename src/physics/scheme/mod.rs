//! The SPH scheme as one unit: its options, their consistency check, the density
//! estimators and the pair terms. Two schemes: the default Riemann scheme (`riemann.rs`,
//! docs/multimaterial.md section 7) and the paper's, the pair terms of eq. (17) with
//! Monaghan's artificial viscosity, eqs. (14)-(16), gathered per particle (each particle
//! sums over its own neighbours, so the result is the same whatever the number of
//! threads).
//!
//! | file          | what                                                                 |
//! |---------------|----------------------------------------------------------------------|
//! | `mod.rs`      | [`SchemeParams`] (the case's `[scheme]` table), its [`SchemeParams::check`], the interface the time loop calls ([`SchemeParams::rates`], [`SchemeParams::density_plan`]) |
//! | `options.rs`  | the option enums with the equations they select, the pair kernel     |
//! | `geometry.rs` | quasi-1D geometry and its factors ([`Geometry`], [`GeoFactors`])     |
//! | `density.rs`  | the kernel-sum density estimators and the [`DensityPlan`]            |
//! | `rates.rs`    | the paper's pair loop: viscosity, pressure terms, energy, continuity rate |
//! | `riemann.rs`  | the Riemann scheme: interface states, reconstruction, its pair loop  |
//!
//! # The interface
//!
//! The time loop (`crate::engine::integrate`) asks the scheme two things and decides
//! nothing about the options itself:
//! - [`SchemeParams::density_plan`]: how the density is updated in this evaluation and
//!   step (which estimator, whether the continuity density is integrated, whether it is
//!   re-initialised or bounded), as a [`DensityPlan`] that it follows;
//! - [`SchemeParams::rates`]: the rates [`Rates`] of every real particle at the current
//!   state (with the ghosts of the boundaries and the neighbour lists built).
//!
//! # Adding a scheme
//!
//! A new scheme is one new file, say `hllc.rs`, with a `compute_rates` of the same
//! signature as [`riemann::compute_rates`] (and, if it has its own density estimate, its
//! kernel sums), declared here with `mod hllc;`, and one registration: a variant of
//! [`SchemeKind`] in `options.rs` and its arm in [`SchemeParams::rates`] (and, if needed, in
//! [`SchemeParams::density_plan`] and [`SchemeParams::check`]). The engine does not change.

mod density;
mod geometry;
mod options;
pub mod rates;
pub mod riemann;
#[cfg(test)]
mod tests;

/// The burn model is the detonation's ([`crate::physics::detonation`]); a scheme option.
pub use crate::physics::detonation::UnburntModel;
pub use density::{apply_floor, number_density, summation_density, DensityMaterials, DensityPlan};
pub use geometry::{GeoFactors, Geometry};
pub use options::{pair_grad, pair_w, DensityMode, Limiter, SchemeKind};
pub use rates::{artificial_viscosity, compute_rates, Rates};

use crate::engine::neighbors::NeighbourList;
use crate::engine::particles::Particles;
use serde::{Deserialize, Serialize};

/// Parameters of the pair physics.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SchemeParams {
    /// The pair interaction: the paper's (artificial viscosity) or the Riemann solver's.
    pub kind: SchemeKind,
    /// Riemann scheme: the limiter of the reconstruction of `p` and `u` along each pair.
    pub limiter: Limiter,
    /// Riemann scheme: slope `s` of the shock impedance `rho (c + s max(0, u_L - u_R))`
    /// (Dukowicz 1985; `(gamma + 1)/2` = 1.2 for air, about 1.9 for water's Hugoniot).
    pub shock_slope: f64,
    /// `alpha_Pi` of eq. (14).
    pub alpha: f64,
    /// `beta_Pi` of eq. (14).
    pub beta: f64,
    /// `varphi = eta h_ij` of eq. (15); paper 0.1.
    pub eta: f64,
    /// How the density is obtained; unset: [`SchemeParams::density`]'s default for the
    /// scheme.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub density: Option<DensityMode>,
    /// Model of unreacted explosive ahead of the detonation front.
    pub unburnt: UnburntModel,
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
    /// coefficients, which options belong to which scheme, and what quasi-1D geometry
    /// supports.
    pub fn check(&self, geometry: Geometry) -> Result<(), SchemeError> {
        let err = |key: &'static str, message: String| Err(SchemeError { key, message });
        if !(self.alpha >= 0.0 && self.beta >= 0.0 && self.eta > 0.0) {
            return err("scheme", "expected alpha >= 0, beta >= 0, eta > 0".into());
        }
        if !(self.shock_slope >= 0.0 && self.shock_slope.is_finite()) {
            return err("scheme.shock_slope", "expected a finite number >= 0".into());
        }
        let d = SchemeParams::default();
        match self.kind {
            SchemeKind::Riemann => {
                // the options of the paper's scheme alone: set with the Riemann scheme they
                // would be ignored, so they are refused
                for (key, unchanged) in [
                    ("scheme.alpha", self.alpha == d.alpha),
                    ("scheme.beta", self.beta == d.beta),
                    ("scheme.eta", self.eta == d.eta),
                ] {
                    if !unchanged {
                        return err(
                            key,
                            format!(
                                "{key} belongs to the paper's scheme (kind = \"paper\"); the \
                                 Riemann scheme takes limiter, shock_slope, density and unburnt"
                            ),
                        );
                    }
                }
                if self.density() == DensityMode::Summation {
                    return err(
                        "scheme.density",
                        "kind = \"riemann\" takes density = \"gas_number\" (the default: the \
                         number density among gas particles of alike mass) or \"continuity\" \
                         (integrated, with the summation floor)"
                            .into(),
                    );
                }
            }
            SchemeKind::Paper => {
                for (key, unchanged) in [
                    ("scheme.limiter", self.limiter == d.limiter),
                    ("scheme.shock_slope", self.shock_slope == d.shock_slope),
                ] {
                    if !unchanged {
                        return err(
                            key,
                            format!(
                                "{key} belongs to the Riemann scheme (kind = \"riemann\"); the \
                                 paper's scheme takes alpha, beta, eta, density and unburnt"
                            ),
                        );
                    }
                }
                if self.density() == DensityMode::GasNumber {
                    return err(
                        "scheme.density",
                        "kind = \"paper\" takes density = \"continuity\" (eq. 17a, the \
                         default) or \"summation\" (eq. 9 over the particle's own material)"
                            .into(),
                    );
                }
            }
        }
        if geometry != Geometry::Planar && self.density() == DensityMode::Summation {
            return err(
                "scheme.density",
                "quasi-1D geometry needs an integrated density (\"continuity\"; the Riemann \
                 scheme also takes \"gas_number\")"
                    .into(),
            );
        }
        Ok(())
    }

    /// Whether material `mat` is marked a gas in [`SchemeParams::gas_mask`].
    #[inline(always)]
    pub fn is_gas(&self, mat: u16) -> bool {
        mat < 64 && self.gas_mask >> mat & 1 == 1
    }
}

impl Default for SchemeParams {
    fn default() -> Self {
        SchemeParams {
            kind: SchemeKind::Riemann,
            limiter: Limiter::VanLeer,
            shock_slope: 1.5,
            alpha: 1.0,
            beta: 1.0,
            eta: 0.1,
            density: None,
            unburnt: UnburntModel::Ramp,
            gas_mask: 0,
        }
    }
}

impl SchemeParams {
    /// The density estimator: the case's `density`, or the scheme's own default: the
    /// continuity equation (17a) for the paper's scheme, the gas number density
    /// ([`DensityMode::GasNumber`]) for the Riemann scheme.
    pub fn density(&self) -> DensityMode {
        self.density.unwrap_or(match self.kind {
            SchemeKind::Paper => DensityMode::Continuity,
            SchemeKind::Riemann => DensityMode::GasNumber,
        })
    }

    /// How the density is updated at an evaluation and in the closing kick that follows
    /// it: the one place that reads [`SchemeParams::density`] for the time loop.
    pub fn density_plan(&self) -> DensityPlan {
        match (self.kind, self.density()) {
            (SchemeKind::Riemann, d) => DensityPlan::Floor {
                gas_number: d == DensityMode::GasNumber,
            },
            (SchemeKind::Paper, DensityMode::Summation) => DensityPlan::Sum,
            (SchemeKind::Paper, _) => DensityPlan::Continuity,
        }
    }

    /// The rates of eq. (17) of every real particle over its neighbour list (ghosts
    /// built): the scheme's entry point for the time loop (see the module doc).
    /// `density_targets` are the density plan's targets of this evaluation (`(rho, true)`
    /// for a particle that took its number density; may be empty).
    pub fn rates<const D: usize>(
        &self,
        p: &Particles<D>,
        nl: &NeighbourList,
        geo: Option<&GeoFactors>,
        density_targets: &[(f64, bool)],
        scratch: &mut Vec<f64>,
        out: &mut Vec<Rates<D>>,
    ) {
        match self.kind {
            SchemeKind::Paper => rates::compute_rates(p, nl, self, geo, scratch, out),
            SchemeKind::Riemann => {
                riemann::compute_rates(p, nl, self, geo, density_targets, scratch, out)
            }
        }
    }

    /// The coefficients `(alpha, beta)` of the signal speed in the CFL condition (19):
    /// the viscosity's for the paper's scheme; for the Riemann scheme no linear term and
    /// the shock impedance's slope (at least 1) for the approach speed of a pair.
    pub fn signal_coefficients(&self) -> (f64, f64) {
        match self.kind {
            SchemeKind::Paper => (self.alpha, self.beta),
            SchemeKind::Riemann => (0.0, self.shock_slope.max(1.0)),
        }
    }
}
