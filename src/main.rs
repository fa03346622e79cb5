//! `blastsph` command-line program (the subcommands are in `src/cli/`).

mod cli;

fn main() {
    cli::main();
}
