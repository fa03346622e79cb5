//! Jobs: the programs built on the library: one run of a case ([`run`], its end-of-run
//! files and summary in [`outputs`]), parameter sweeps ([`sweep`]), the paper's
//! reproduction ([`paper`]), throughput benchmarks ([`bench`]) and stop requests by
//! signal ([`interrupt`]).
//!
//! May use every other part of the library. Talks to the terminal only through the
//! command line's callbacks ([`observer`]).

pub mod bench;
pub mod interrupt;
pub mod observer;
pub mod outputs;
pub mod paper;
pub mod run;
pub mod sweep;
