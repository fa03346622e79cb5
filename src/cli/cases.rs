//! `blastsph cases`, `show` and `check`: the built-in cases and case files.

use anyhow::bail;
use blastsph::setup::builtin::BUILTIN;
use blastsph::setup::case::CaseSource;

/// Lists the built-in cases with their descriptions.
pub fn list() -> anyhow::Result<()> {
    for (name, text) in BUILTIN {
        let desc = toml::from_str::<toml::Table>(text)
            .ok()
            .and_then(|t| {
                t.get("description")
                    .and_then(|d| d.as_str().map(String::from))
            })
            .unwrap_or_default();
        println!("{name:<16} {desc}");
    }
    Ok(())
}

/// Prints a built-in case file.
pub fn show(case: &str) -> anyhow::Result<()> {
    let Some((_, text)) = BUILTIN.iter().find(|(n, _)| *n == case) else {
        bail!("no built-in case `{case}` (see `blastsph cases`)");
    };
    print!("{text}");
    Ok(())
}

/// Parses and builds a case without running it.
pub fn check(case: &str, set: &[String]) -> anyhow::Result<()> {
    let src = CaseSource::resolve(case)?;
    let c = src.parse(set)?;
    let n = match c.dimension {
        1 => src.build::<1>(&c)?.sim.particles.n_real,
        2 => src.build::<2>(&c)?.sim.particles.n_real,
        _ => src.build::<3>(&c)?.sim.particles.n_real,
    };
    println!("{}: ok ({}D, {n} particles)", src.file, c.dimension);
    Ok(())
}
