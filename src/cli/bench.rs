//! `blastsph bench`: the lattice throughput table and the built-in cases' table.

/// Measures and prints the lattice benchmark, then (unless `case_steps` is 0) times every
/// built-in case for `case_steps` steps.
pub fn bench(n: &[usize], steps: usize, case_steps: usize) -> anyhow::Result<()> {
    if let Some(bad) = n.iter().find(|&&k| k < 16) {
        anyhow::bail!("--n {bad}: expected at least 16 particles per lattice");
    }
    if steps == 0 {
        anyhow::bail!("--steps 0: expected at least one step");
    }
    print!("{}", blastsph::job::bench::lattice_bench(n, steps));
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
