//! Jobs: the programs built on the library: one run of a case ([`run`]), parameter
//! sweeps ([`sweep`]), the paper's reproduction ([`paper`]) and throughput benchmarks
//! ([`bench`]).
//!
//! May use every other part of the library. Talks to the terminal only through the
//! command line's callbacks.

pub mod bench;
pub mod paper;
pub mod run;
pub mod sweep;
