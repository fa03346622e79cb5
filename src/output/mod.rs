//! Output: files written by a run and the figures drawn from them.
//!
//! Owns atomic file writing, the particle and gauge CSV files, JSON and ParaView (`.vtu` /
//! `.pvd`) files ([`files`]), the run's other tables: history, 1D profiles, snapshot index,
//! equilibrium, Cole peaks ([`csv`]), the plotting layer with its embedded font ([`plot`])
//! the figures of a run folder ([`figures`]) and the folder's ownership by its manifest
//! ([`folder`]).
//!
//! May use: engine particle state (to write it) and [`crate::vector`]. Never setup, job or
//! the command line; it prints nothing.

pub mod csv;
pub mod figures;
pub mod files;
pub mod folder;
pub mod plot;
