//! `blastsph bench`: the lattice throughput table (2D and 3D) and the built-in cases' table.

/// Measures and prints the lattice benchmark (2D lattices of about `n` particles, 3D ones
/// of about `n3`), then (unless `case_steps` is 0) times every
/// built-in case for `case_steps` steps.
pub fn bench(n: &[usize], n3: &[usize], steps: usize, case_steps: usize) -> anyhow::Result<()> {
    if let Some(bad) = n.iter().find(|&&k| k < 16) {
        anyhow::bail!("--n {bad}: expected at least 16 particles per lattice");
    }
    // `--n3 0` asks for no 3D lattice
    let n3: Vec<usize> = n3.iter().copied().filter(|&k| k > 0).collect();
    if let Some(bad) = n3.iter().find(|&&k| k < 27) {
        anyhow::bail!("--n3 {bad}: expected at least 27 particles per 3D lattice (or 0 for none)");
    }
    if steps == 0 {
        anyhow::bail!("--steps 0: expected at least one step");
    }
    print!("{}", blastsph::job::bench::lattice_bench(n, &n3, steps));
    if case_steps > 0 {
        let rows = blastsph::job::bench::case_bench(case_steps)?;
        println!();
        print!(
            "{}",
            blastsph::job::bench::case_table(&rows, rayon::current_num_threads())
        );
    }
    Ok(())
}
