//! `cargo bench`: full SPH steps on 2D lattices of 1e4 and 1e5 particles and a 3D lattice
//! of 27 000, then the first steps of every built-in case; prints particle-steps/s, pair
//! interactions/s, time by phase and memory per particle (with the thread and core counts).

fn main() {
    let quick = std::env::args().any(|a| a == "--quick");
    let steps = if quick { 3 } else { 20 };
    print!(
        "{}",
        blastsph::job::bench::lattice_bench(&[10_000, 100_000], &[27_000], steps)
    );
    match blastsph::job::bench::case_bench(if quick { 2 } else { 10 }) {
        Ok(rows) => print!(
            "\n{}",
            blastsph::job::bench::case_table(&rows, rayon::current_num_threads())
        ),
        Err(e) => eprintln!("built-in cases not timed: {e}"),
    }
}
