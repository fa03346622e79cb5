//! Exact and similarity solutions used to verify the SPH blast code.
//!
//! * [`riemann`]: exact Riemann solver for the Euler equations (Toro 2009, ch. 4), one
//!   ideal gas or a stiffened gas (Saurel & Abgrall 1999) of its own on each side (water
//!   against air); used for the Sod and Liu & Liu shock tubes.
//! * [`sedov`]: Sedov-Taylor point-blast similarity solution in planar,
//!   cylindrical and spherical geometry, integrated numerically from the
//!   similarity ODEs.
//! * [`taylor`]: planar Chapman-Jouguet detonation followed by the Taylor
//!   rarefaction, for a rigid wall or a free end at the initiation plane.
//!
//! Everything here is plain `std` and independent of the rest of the crate: a leaf that
//! measure and the tests compare against.

pub mod riemann;
pub mod sedov;
pub mod taylor;
