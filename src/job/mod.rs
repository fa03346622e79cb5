//! Jobs: the programs built on the library: one run of a case ([`run`], its end-of-run
//! files and summary in [`outputs`]), parameter sweeps ([`sweep`]), convergence studies
//! ([`converge`]), design optimisation ([`optimise`]), the paper's
//! reproduction ([`paper`]), throughput benchmarks ([`bench`]), stop requests by signal
//! ([`interrupt`]), checkpoints with resumed runs ([`checkpoint`]) and the progress
//! lines of the runs of a sweep ([`status`]).
//!
//! May use every other part of the library. Talks to the terminal only through the
//! command line's callbacks ([`observer`]).

pub mod bench;
pub mod checkpoint;
pub mod converge;
pub mod interrupt;
pub mod observer;
pub mod optimise;
pub mod outputs;
pub mod paper;
pub mod run;
pub mod status;
pub mod sweep;
