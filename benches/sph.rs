//! `cargo bench`: neighbour search and full SPH steps on 2D lattices of 1e4 and 1e5
//! particles; prints particle-steps/s and pair interactions/s (with the core count).

fn main() {
    let steps = if std::env::args().any(|a| a == "--quick") {
        3
    } else {
        20
    };
    print!(
        "{}",
        blastsph::job::bench::lattice_bench(&[10_000, 100_000], steps)
    );
}
