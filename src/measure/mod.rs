//! Measure: what is read off a running or finished simulation.
//!
//! Owns the pressure gauges: sampling, peaks and arrivals ([`gauges`]); the equilibrium
//! (settling) test and its wiring to a run ([`equilibrium`]); the comparison of a run with
//! its reference: exact solutions and empirical laws ([`verify`]); material mixing and the mass
//! resolution at interfaces ([`mixing`]); and the typed summary of
//! a run, `summary.json` ([`summary`]); the discretisation error of a quantity from runs
//! at three resolutions ([`convergence`]); the pressure on wall segments from the walls'
//! forces ([`wall_loads`]).
//!
//! May use: physics, engine, [`crate::exact`] and [`crate::vector`]. Never setup, output,
//! job or the command line.

pub mod convergence;
pub mod equilibrium;
pub mod gauges;
pub mod mixing;
pub mod summary;
pub mod verify;
pub mod wall_loads;
