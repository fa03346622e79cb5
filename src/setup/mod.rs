//! Setup: from a case file to a ready [`crate::engine::integrate::Simulation`].
//!
//! Owns the built-in case registry, the TOML case schema, `--set` overrides, validation
//! with errors that name the file, line and key, particle layouts and shapes, and the
//! confined-chamber generator ([`chamber`]).
//!
//! May use: physics, engine and [`crate::vector`]. Never measure, output, job or the
//! command line.

pub mod case;
pub mod chamber;
