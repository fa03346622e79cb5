//! Physics: what the equations say, independent of how particles are stored or stepped.
//!
//! Owns the smoothing kernel ([`kernel`]), the equations of state ([`eos`], one file per
//! EOS), the materials built from them ([`material`]), the programmed-burn detonation model
//! ([`detonation`]) and the SPH scheme: its options, their consistency check, the density
//! estimators and the pair terms ([`scheme`]).
//!
//! May use: [`crate::vector`], and the engine's particle arrays and neighbour list as plain
//! data (the scheme reads them; it never drives the time loop). Never setup, measure,
//! output, job or the command line. EOS files are leaves: they use nothing but the
//! [`eos::EquationOfState`] trait.

pub mod detonation;
pub mod eos;
pub mod kernel;
pub mod material;
pub mod scheme;
