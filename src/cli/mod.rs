//! The command line: the clap definitions and one module per subcommand or group
//! ([`run`]: `run`; [`cases`]: `cases`, `show`, `check`; [`plot`]; [`sweep`]; [`paper`];
//! [`bench`]), with the terminal reporter of the jobs ([`progress`]). The only code that
//! touches the terminal.

mod bench;
mod cases;
mod converge;
mod optimise;
mod paper;
mod plot;
mod progress;
mod run;
mod sweep;

use clap::{Parser, Subcommand};
use std::path::PathBuf;

#[derive(Parser)]
#[command(
    name = "blastsph",
    version,
    about = "SPH for explosions and water mitigation (Liu, Liu & Lam 2002)"
)]
struct Cli {
    /// Number of worker threads (default: all cores).
    #[arg(long, global = true)]
    threads: Option<usize>,
    #[command(subcommand)]
    cmd: Cmd,
}

#[derive(Subcommand)]
enum Cmd {
    /// Run a built-in case by name or a case file.
    Run {
        /// Built-in case name (see `blastsph cases`) or path to a TOML case file.
        case: String,
        /// Override a case value, e.g. `--set particles.n=1600` (repeatable).
        #[arg(long = "set", value_name = "KEY=VALUE")]
        set: Vec<String>,
        /// Output folder (default runs/CASE).
        #[arg(long)]
        out: Option<PathBuf>,
        /// No progress output.
        #[arg(long)]
        quiet: bool,
        /// Do not write ParaView snapshots.
        #[arg(long)]
        no_snapshots: bool,
        /// Do not draw the PNG figures.
        #[arg(long)]
        no_plots: bool,
        /// Write a checkpoint (checkpoint.bin, for `blastsph resume`) every this many
        /// seconds of wall time (0: never; a signal always writes one).
        #[arg(long, default_value_t = blastsph::job::checkpoint::DEFAULT_EVERY_S, value_name = "SECONDS")]
        checkpoint_every: f64,
        /// Replace an earlier run's files in the output folder (only those its manifest
        /// `blastsph-manifest.txt` names); without it a used folder is refused.
        #[arg(long)]
        overwrite: bool,
    },
    /// Continue an interrupted run from the checkpoint in its output folder, into the
    /// same folder.
    Resume {
        /// The interrupted run's output folder (holding checkpoint.bin).
        dir: PathBuf,
        /// No progress output.
        #[arg(long)]
        quiet: bool,
    },
    /// Draw the PNG figures of a finished run from its output folder.
    Plot { dir: PathBuf },
    /// List the built-in cases.
    Cases,
    /// Print a built-in case file (to copy and edit).
    Show { case: String },
    /// Check a case file without running it.
    Check {
        case: String,
        #[arg(long = "set", value_name = "KEY=VALUE")]
        set: Vec<String>,
    },
    /// Run a case over a list or range of values of one key (in parallel) and tabulate
    /// every measured quantity, normalised to a reference run.
    ///
    /// Example: `blastsph sweep chamber-contact --param chamber.water=0.4,0.8,1.0,1.4,1.8
    /// --reference chamber.water=0`
    Sweep(sweep::SweepArgs),
    /// Run a case at three or more resolutions and report, for every measured quantity,
    /// the values, the observed order of convergence, the Richardson-extrapolated value and
    /// the grid convergence index (converge.md, converge.csv, converge.png).
    ///
    /// Example: `blastsph converge chamber-air --param chamber.cells=25,50,100`
    Converge(converge::ConvergeArgs),
    /// Find the values of one or two keys within bounds that minimise a measured quantity
    /// (Brent's method, Nelder-Mead; every run cached), with the path and the optimum
    /// (optimise.md, optimise.csv, optimise.png).
    ///
    /// Example: `blastsph optimise chamber-contact --param chamber.water=0.4:2
    /// --minimise equilibrium_p --set chamber.cells=50`
    Optimise(optimise::OptimiseArgs),
    /// Reproduce the paper's studies (sections 5 and 7) and write a report folder with
    /// report.md and the figures.
    Paper {
        /// Output folder (default runs/paper).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Overrides of every chamber run, e.g. `--set chamber.cells=50` (repeatable).
        #[arg(long = "set", value_name = "KEY=VALUE")]
        set: Vec<String>,
        /// Quick look: 50 x 50 chamber particles instead of the paper's 100 x 100.
        #[arg(long)]
        quick: bool,
        /// Only the chamber studies (section 7).
        #[arg(long)]
        chamber_only: bool,
        /// Runs at a time (default: one per core).
        #[arg(long)]
        jobs: Option<usize>,
        /// Replace an earlier run's files in the output folder (only those its manifest
        /// `blastsph-manifest.txt` names); without it a used folder is refused.
        #[arg(long)]
        overwrite: bool,
    },
    /// Measure throughput on 2D and 3D lattices and on the built-in cases (particle-steps/s, pair
    /// interactions/s, time by phase, memory per particle).
    Bench {
        /// Particle counts of the 2D lattices.
        #[arg(long, value_delimiter = ',', default_values_t = vec![10_000usize, 100_000])]
        n: Vec<usize>,
        /// Particle counts of the 3D lattices (none: `--n3 0`).
        #[arg(long, value_delimiter = ',', default_values_t = vec![27_000usize])]
        n3: Vec<usize>,
        /// Steps per measurement.
        #[arg(long, default_value_t = 20)]
        steps: usize,
        /// Steps to time of every built-in case (0: lattices only).
        #[arg(long, default_value_t = 10)]
        case_steps: usize,
    },
}

/// Parses the command line, sets the worker threads and runs the subcommand. Exit codes:
/// 2 when the threads cannot be set, 130 / 143 when SIGINT / SIGTERM stopped it (after
/// the records so far were written), 1 on any other error (printed as `error: ...`).
pub fn main() {
    // Rust ignores SIGPIPE, so that printing into a closed pipe (`blastsph cases | head`)
    // panics; a command-line tool is expected to end quietly instead
    #[cfg(unix)]
    // SAFETY: sets the disposition of three signals before any thread starts; the handler
    // only touches atomics and calls `_exit`, both async-signal-safe
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
        let handler = on_stop_signal as extern "C" fn(libc::c_int) as libc::sighandler_t;
        libc::signal(libc::SIGINT, handler);
        libc::signal(libc::SIGTERM, handler);
    }
    let cli = Cli::parse();
    // The whole command runs on a worker of the pool, so that the parallel loops of every
    // step start there and do not hand each loop to the pool from outside and wait for it
    // (measured with one thread, chamber-air 50 x 50: 10 % of the run in the kernel's
    // wake-ups before). The workers get a main thread's stack.
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(cli.threads.unwrap_or(0))
        .stack_size(64 << 20)
        .build();
    let pool = match pool {
        Ok(p) => p,
        Err(e) => {
            eprintln!("error: cannot set {:?} threads: {e}", cli.threads);
            std::process::exit(2);
        }
    };
    let result = pool.install(|| dispatch(cli.cmd));
    if let Err(e) = &result {
        eprintln!("error: {e:#}");
    }
    if let Some(sig) = blastsph::job::interrupt::requested() {
        // stopped by a signal after writing what it had: 128 + the signal, as a shell does
        std::process::exit(128 + sig);
    }
    if result.is_err() {
        std::process::exit(1);
    }
}

/// SIGINT / SIGTERM: the first asks the run to stop after its step and write its records
/// ([`blastsph::job::interrupt`]); a second exits at once.
#[cfg(unix)]
extern "C" fn on_stop_signal(sig: libc::c_int) {
    if blastsph::job::interrupt::request(sig) {
        // SAFETY: `_exit` is async-signal-safe
        unsafe { libc::_exit(128 + sig) };
    }
}

fn dispatch(cmd: Cmd) -> anyhow::Result<()> {
    match cmd {
        Cmd::Cases => cases::list(),
        Cmd::Show { case } => cases::show(&case),
        Cmd::Check { case, set } => cases::check(&case, &set),
        Cmd::Plot { dir } => plot::plot(&dir),
        Cmd::Run {
            case,
            set,
            out,
            quiet,
            no_snapshots,
            no_plots,
            checkpoint_every,
            overwrite,
        } => run::run(
            &case,
            &set,
            out,
            run::Flags {
                quiet,
                snapshots: !no_snapshots,
                plots: !no_plots,
                overwrite,
                checkpoint_every,
            },
        ),
        Cmd::Resume { dir, quiet } => run::resume(&dir, quiet),
        Cmd::Bench {
            n,
            n3,
            steps,
            case_steps,
        } => bench::bench(&n, &n3, steps, case_steps),
        Cmd::Paper {
            out,
            set,
            quick,
            chamber_only,
            jobs,
            overwrite,
        } => paper::paper(out, set, quick, chamber_only, jobs, overwrite),
        Cmd::Sweep(args) => sweep::sweep(&args),
        Cmd::Converge(args) => converge::converge(&args),
        Cmd::Optimise(args) => optimise::optimise(&args),
    }
}
