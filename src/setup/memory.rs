//! The memory a case needs, estimated before anything is allocated, against what the
//! machine has: a case too large for it is refused with the estimate instead of aborting
//! on a failed allocation half-way through the set-up.

/// Bytes per real particle of a run in dimension `d` (state, neighbour lists, pair
/// scratch, the outputs), with a margin of about 20 % over the peak resident memory
/// measured on this project's benchmark machine (2026-12-21, three steps, one thread,
/// between two sizes: 1D Sod 100k -> 200k particles 668 B, 2D Sedov 40k -> 160k 1430 B,
/// 3D Sedov 27k -> 216k 3245 B).
pub fn bytes_per_particle(d: usize) -> u64 {
    match d {
        1 => 800,
        2 => 1700,
        _ => 3900,
    }
}

/// Memory of the program without particles (code, tables, the figures' font), bytes.
pub const BASE_BYTES: u64 = 64 << 20;

/// The estimated peak memory of a run of `particles` real particles in dimension `d`.
pub fn estimate(d: usize, particles: u64) -> u64 {
    BASE_BYTES + particles.saturating_mul(bytes_per_particle(d))
}

/// The memory this process may still use, bytes: the smaller of the machine's available
/// memory (`MemAvailable` of `/proc/meminfo`) and the address-space limit (`ulimit -v`),
/// where they can be read; `None` where neither can.
pub fn available() -> Option<u64> {
    let meminfo = std::fs::read_to_string("/proc/meminfo").ok().and_then(|s| {
        s.lines()
            .find(|l| l.starts_with("MemAvailable:"))
            .and_then(|l| l.split_whitespace().nth(1))
            .and_then(|kb| kb.parse::<u64>().ok())
            .map(|kb| kb * 1024)
    });
    [meminfo, address_limit()].into_iter().flatten().min()
}

/// The soft limit on the address space (`RLIMIT_AS`), bytes, when one is set.
#[cfg(unix)]
fn address_limit() -> Option<u64> {
    let mut r = libc::rlimit {
        rlim_cur: 0,
        rlim_max: 0,
    };
    // SAFETY: getrlimit writes into the struct it is given
    let ok = unsafe { libc::getrlimit(libc::RLIMIT_AS, &mut r) } == 0;
    // rlim_t is u64 on 64-bit Linux, not on every unix
    #[allow(clippy::unnecessary_cast)]
    let cur = r.rlim_cur as u64;
    (ok && r.rlim_cur != libc::RLIM_INFINITY).then_some(cur)
}

#[cfg(not(unix))]
fn address_limit() -> Option<u64> {
    None
}

/// `x` bytes in words (`1.2 GB`).
pub fn describe(x: u64) -> String {
    let x = x as f64;
    if x >= 1e9 {
        format!("{:.1} GB", x / 1e9)
    } else {
        format!("{:.0} MB", x / 1e6)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The estimate grows linearly with the particles; what is available is positive
    /// and below any plausible machine.
    #[test]
    fn estimate_is_linear_and_available_is_plausible() {
        for d in 1..=3 {
            let (a, b) = (estimate(d, 1_000_000), estimate(d, 2_000_000));
            assert_eq!(b - a, a - BASE_BYTES);
        }
        if let Some(m) = available() {
            assert!(m > 1 << 20 && m < 1 << 50, "{m}");
        }
    }
}
