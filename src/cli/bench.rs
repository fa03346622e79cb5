//! `blastsph bench`: the lattice throughput table.

/// Measures and prints the lattice benchmark.
pub fn bench(n: &[usize], steps: usize) -> anyhow::Result<()> {
    print!("{}", blastsph::job::bench::lattice_bench(n, steps));
    Ok(())
}
