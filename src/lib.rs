//! blastsph: smoothed particle hydrodynamics for explosions and their mitigation by water,
//! after Liu, Liu & Lam, "Investigations into water mitigation using a meshless particle
//! method", Shock Waves 12 (2002). SI units everywhere.
//!
//! The parts, from the bottom up (each folder's module doc says what it owns and may use):
//!
//! * [`vector`]: fixed-size vector helpers, a leaf;
//! * [`physics`]: kernel, equations of state, materials, detonation, the SPH scheme;
//! * [`engine`]: particle arrays, neighbour search, boundaries, smoothing length,
//!   refinement and the one time loop ([`engine::integrate::Simulation`]);
//! * [`setup`]: case files, validation, layouts, the chamber generator;
//! * [`exact`]: exact and similarity solutions (Riemann, Sedov, Taylor wave), a leaf;
//! * [`measure`]: gauges, the equilibrium test, comparison with references and the typed
//!   run summary;
//! * [`output`]: files, ParaView, plots;
//! * [`job`]: a run, sweeps, the paper's reproduction, benchmarks.
//!
//! The command line (`src/main.rs`, `src/cli/`) is the only code that touches the terminal.
//!
//! Data flow of one step (owned by [`engine::integrate::Simulation`]): EOS -> ghosts
//! ([`engine::boundary`]) -> grid ([`engine::neighbors`]) -> smoothing-length correction
//! ([`engine::smoothing`]) -> pair rates ([`physics::scheme`]) -> leapfrog update. One
//! source for 1D, 2D and 3D: everything is generic over the dimension `D`.

// `!(x > 0.0)` is used on purpose: it also rejects NaN. Index loops over `0..D` are the
// clearest form for small fixed-size vectors.
#![allow(clippy::neg_cmp_op_on_partial_ord, clippy::needless_range_loop)]

pub mod engine;
pub mod exact;
pub mod job;
pub mod measure;
pub mod output;
pub mod physics;
pub mod setup;
pub mod vector;
