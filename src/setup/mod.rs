//! Setup: from a case file to a ready [`crate::engine::integrate::Simulation`].
//!
//! The files, in the order a case goes through them:
//!
//! * [`builtin`]: the registry of built-in cases (the files of `cases/`, embedded);
//! * [`case`]: [`CaseSource`], a case's text and origin, and the pipeline that reads,
//!   overrides, expands and validates it into a [`schema::Case`];
//! * [`schema`]: the serde structs of the case file, one per table (domain, time,
//!   particles, regions with their shape and layout, blast, gauges);
//! * [`overrides`]: `--set KEY=VALUE` on the case's TOML tree;
//! * [`chamber`]: the paper's confined chamber, a `[chamber]` table and the generator of
//!   its domain, regions and gauges (it uses the schema and layout only);
//! * [`validate`]: the checks, one function per table (the scheme's own check is
//!   [`crate::physics::scheme::SchemeParams::check`]);
//! * [`materials`]: the material table, built-ins overridden or extended by the case;
//! * [`layout`]: lattices, graded (stretched) grids and the region shapes' geometry;
//! * [`initial_state`]: a region's internal energy (from a pressure through the EOS) and
//!   the blast energy deposit;
//! * [`build`]: from a validated case to [`Built`], one function per stage (particles,
//!   boundary planes, simulation, snapshot times, gauges);
//! * [`error`]: [`error::CaseError`], naming the file, line and key.
//!
//! Dependencies between the files run one way: `chamber` uses `schema` (which defines
//! the `[chamber]` table, [`schema::ChamberSpec`], and uses no other setup file) and `layout`;
//! `validate` calls the chamber's check and generator; nothing in `chamber` uses
//! `validate` or `build`.
//!
//! May use: physics, engine and [`crate::vector`]; from measure only the tables the case
//! file holds (`[equilibrium]`, `[reference]`). Never output, job or the command line.

pub mod build;
pub mod builtin;
pub mod case;
pub mod chamber;
pub mod error;
pub mod initial_state;
pub mod layout;
pub mod materials;
pub mod memory;
pub mod overrides;
pub mod schema;
pub mod validate;

#[cfg(test)]
mod tests;

pub use build::Built;
pub use builtin::BUILTIN;
pub use case::CaseSource;
