//! Measure: what is read off a running or finished simulation.
//!
//! Owns the equilibrium (settling) test ([`equilibrium`]) and the comparison of a run with
//! its reference: exact solutions and empirical laws ([`verify`]).
//!
//! May use: physics, engine, [`crate::exact`] and [`crate::vector`]. Never setup, output,
//! job or the command line.

pub mod equilibrium;
pub mod verify;
