//! Engine: particle state and the one time loop.
//!
//! Owns the structure-of-arrays particle state ([`particles`]), the O(N) cell-grid
//! neighbour search ([`neighbors`]), boundaries (symmetry planes, rigid walls with their
//! two kinds of virtual particles: [`boundary`]), the adaptive smoothing length
//! ([`smoothing`]) and the leapfrog integrator
//! ([`integrate`]), which is the only place that advances time, with its step control
//! ([`step_control`]), its quasi-1D bookkeeping ([`geometry`]), the particles' order in
//! memory ([`ordering`]) and the splitting of gas that outgrows the layout's resolution
//! ([`refine`]).
//!
//! May use: [`crate::physics`] and [`crate::vector`]. Never setup, measure, output, job or
//! the command line; it reports nothing to the terminal.

pub mod boundary;
pub mod geometry;
pub mod integrate;
pub mod neighbors;
pub mod ordering;
pub mod particles;
pub mod refine;
pub mod smoothing;
pub mod step_control;
pub mod timebins;
pub mod timing;
