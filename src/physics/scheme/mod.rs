//! The SPH scheme as one unit: its options, their consistency check, the density
//! estimators and the pair terms. The standard scheme is the paper's: the pair terms of
//! eq. (17) with Monaghan's artificial viscosity, eqs. (14)-(16), gathered per particle
//! (each particle sums over its own neighbours, so the result is the same whatever the
//! number of threads).
//!
//! | file          | what                                                                 |
//! |---------------|----------------------------------------------------------------------|
//! | `mod.rs`      | [`SchemeParams`] (the case's `[scheme]` table), its [`SchemeParams::check`], the interface the time loop calls ([`SchemeParams::rates`], [`SchemeParams::density_plan`]) |
//! | `options.rs`  | the option enums with the equations they select, the pair kernel     |
//! | `geometry.rs` | quasi-1D geometry and its factors ([`Geometry`], [`GeoFactors`])     |
//! | `density.rs`  | the kernel-sum density estimators and the [`DensityPlan`]            |
//! | `rates.rs`    | the pair loop: viscosity, pressure terms, energy, continuity rate    |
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
//! A new scheme (e.g. a Riemann-type multi-material scheme) is one new file, say
//! `riemann.rs`, with a `compute_rates` of the same signature as [`rates::compute_rates`]
//! (and, if it has its own density estimate, its kernel sums), declared here with
//! `mod riemann;`, and one registration: an option selecting it (a variant of an enum in
//! `options.rs`, read with `#[serde(default)]` so that existing case files keep their
//! meaning) and its arm in [`SchemeParams::rates`] (and, if needed, in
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
pub use density::{
    apply_hybrid, hybrid_targets, number_density, sum_density, summation_density, DensityMaterials,
    DensityPlan,
};
pub use geometry::{GeoFactors, Geometry};
pub use options::{
    pair_grad, pair_w, ContinuityForm, DensityMode, EnergyForm, Limiter, MomentumForm, PairKernel,
    SchemeKind,
};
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
    pub continuity: ContinuityForm,
    pub momentum: MomentumForm,
    pub energy: EnergyForm,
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
        if !(self.conductivity >= 0.0 && self.conductivity.is_finite()) {
            return err(
                "scheme.conductivity",
                format!("expected a coefficient >= 0, got {}", self.conductivity),
            );
        }
        if !(self.shock_slope >= 0.0 && self.shock_slope.is_finite()) {
            return err("scheme.shock_slope", "expected a finite number >= 0".into());
        }
        if self.kind == SchemeKind::Riemann {
            // the options of the paper's scheme alone: set with the Riemann scheme they
            // would be ignored, so they are refused
            let d = SchemeParams::default();
            for (key, unchanged) in [
                ("scheme.continuity", self.continuity == d.continuity),
                ("scheme.momentum", self.momentum == d.momentum),
                ("scheme.energy", self.energy == d.energy),
                ("scheme.alpha", self.alpha == d.alpha),
                ("scheme.beta", self.beta == d.beta),
                ("scheme.eta", self.eta == d.eta),
                ("scheme.conductivity", self.conductivity == d.conductivity),
            ] {
                if !unchanged {
                    return err(
                        key,
                        format!(
                            "{key} belongs to the paper's scheme (kind = \"paper\"); the \
                             Riemann scheme takes limiter, shock_slope, density, \
                             pair_kernel and unburnt"
                        ),
                    );
                }
            }
        }
        if self.kind == SchemeKind::Riemann
            && !matches!(
                self.density(),
                DensityMode::Continuity | DensityMode::GasNumber
            )
        {
            return err(
                "scheme.density",
                "kind = \"riemann\" takes density = \"continuity\" (integrated, with the \
                 summation floor) or \"gas_number\" (the number density among gas particles of alike mass)"
                    .into(),
            );
        }
        if geometry != Geometry::Planar {
            let riemann_number =
                self.kind == SchemeKind::Riemann && self.density() == DensityMode::GasNumber;
            if self.density() != DensityMode::Continuity && !riemann_number {
                return err(
                    "scheme.density",
                    "quasi-1D geometry needs the continuity density (the Riemann scheme also takes \"gas_number\")".into(),
                );
            }
            if self.momentum == MomentumForm::Volume {
                return err(
                    "scheme.momentum",
                    "quasi-1D geometry supports momentum = \"paper\" or \"symmetric\"".into(),
                );
            }
        }
        if self.density() == DensityMode::GasNumber && self.kind == SchemeKind::Paper {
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
            continuity: ContinuityForm::Paper,
            momentum: MomentumForm::Paper,
            energy: EnergyForm::Paper,
            unburnt: UnburntModel::Ramp,
            pair_kernel: PairKernel::Mean,
            conductivity: 0.0,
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
        if self.kind == SchemeKind::Riemann {
            return DensityPlan::Floor {
                gas_number: self.density() == DensityMode::GasNumber,
            };
        }
        match self.density() {
            DensityMode::Summation | DensityMode::Number => DensityPlan::Sum(self.density()),
            DensityMode::Hybrid => DensityPlan::Hybrid { gas_number: false },
            DensityMode::GasNumber => DensityPlan::Hybrid { gas_number: true },
            DensityMode::Continuity => DensityPlan::Continuity,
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
