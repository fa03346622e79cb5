//! blastsph: smoothed particle hydrodynamics for explosions and their mitigation by water,
//! after Liu, Liu & Lam, "Investigations into water mitigation using a meshless particle
//! method", Shock Waves 12 (2002). SI units everywhere.
//!
//! Data flow of one step (owned by [`integrate::Simulation`]): EOS -> ghosts
//! ([`boundary`]) -> grid ([`neighbors`]) -> smoothing-length correction ([`smoothing`]) ->
//! pair rates ([`sph`]) -> leapfrog update ([`integrate`]). One source for 1D, 2D and 3D:
//! everything is generic over the dimension `D`.

// `!(x > 0.0)` is used on purpose: it also rejects NaN. Index loops over `0..D` are the
// clearest form for small fixed-size vectors.
#![allow(clippy::neg_cmp_op_on_partial_ord, clippy::needless_range_loop)]

pub mod analysis;
pub mod bench;
pub mod boundary;
pub mod case;
pub mod chamber;
pub mod detonation;
pub mod eos;
pub mod figures;
pub mod integrate;
pub mod kernel;
pub mod material;
pub mod neighbors;
pub mod output;
pub mod paper;
pub mod particles;
pub mod plot;
pub mod refine;
pub mod run;
pub mod smoothing;
pub mod sph;
pub mod study;
pub mod vector;
pub mod verify;
