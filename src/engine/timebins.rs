//! Individual time steps: hierarchical power-of-two bins (Gadget-2, Springel 2005; SWIFT),
//! with the neighbour limiter of Saitoh & Makino (2009); docs/equations.md section 6.
//!
//! Time runs in *cycles*. A cycle starts when every particle is synchronised (its rates
//! evaluated at the same time `t`): with `dt_i` the stable step of particle `i` and
//! `2^levels` ticks per cycle, the cycle is `dt_top = dt_min 2^k`, the longest such step
//! not above `max_i dt_i`, the caller's `limit` and `2^(levels-2) dt_min` (the limit cuts
//! it if it is shorter), so that the finest particles take exactly their own step.
//! Particle `i` takes the longest step `dt_top / 2^b_i <= dt_i`, `b_i` its *bin* (0 the
//! longest). Two levels below the finest bin of the start stay free for particles whose
//! step shrinks within the cycle.
//! A particle's step starts and ends on multiples of its step in ticks, so the bins nest
//! and the cycle ends with every particle synchronised again.
//!
//! Each substep goes to the next tick at which a step ends: every particle drifts, the
//! ones whose step ends there (the *active* ones) are evaluated and kicked, and take a new
//! bin: at most one level longer than the last, on a tick that the new step divides, and
//! (the limiter) at most 4 times the step of any neighbour. A neighbour sleeping on a
//! step more than 4 times longer than an active particle's new one is woken: its step is
//! cut to end at the next tick of the allowed bin, its opening half kick and the drift it
//! made since are corrected to the shorter step, so that a blast front never reaches a
//! particle on a long step.
//!
//! This module keeps the bookkeeping (bins, step ends in ticks, the limiter); the time
//! loop that kicks, drifts and evaluates is [`crate::engine::integrate`].

/// The bin bookkeeping of individual time steps for the real particles.
#[derive(Debug, Clone, Default)]
pub struct TimeBins {
    /// Levels below the longest step (`2^levels` ticks per cycle; 0: one global step).
    pub levels: u32,
    /// Length of one tick, s.
    tick: f64,
    /// Time at the start of the cycle, s.
    t_cycle: f64,
    /// Ticks since the start of the cycle.
    now: u64,
    /// Whether a cycle is under way (false: every particle is synchronised).
    running: bool,
    /// Bin of each real particle (0: the whole cycle).
    bin: Vec<u32>,
    /// Start and end tick of each real particle's current step.
    start: Vec<u64>,
    end: Vec<u64>,
    /// Whether each real particle's step ends at the current tick.
    active: Vec<bool>,
    /// Particles whose stable step fell below one tick within a cycle (they took a tick).
    pub under_resolved: u64,
    /// Particles woken by the limiter.
    pub woken: u64,
    /// The limiter's largest bin difference between neighbours (2: a factor of 4).
    gap: u32,
}

/// The bin of a particle whose stable step is `dt` in a cycle of `dt_top`: the smallest
/// `b <= max_bin` with `dt_top / 2^b <= dt` (`max_bin` when none is).
pub fn bin_for(dt: f64, dt_top: f64, max_bin: u32) -> u32 {
    let mut b = 0;
    let mut step = dt_top;
    while b < max_bin && step > dt {
        step *= 0.5;
        b += 1;
    }
    b
}

impl TimeBins {
    /// Ticks per cycle.
    fn cycle(&self) -> u64 {
        1u64 << self.levels
    }

    /// Length of a step of bin `b`, ticks.
    fn len(&self, b: u32) -> u64 {
        self.cycle() >> b
    }

    /// Whether every particle is synchronised (no cycle under way).
    pub fn synchronised(&self) -> bool {
        !self.running
    }

    /// The active mask of the current tick (meaningful while a cycle runs).
    pub fn active(&self) -> &[bool] {
        &self.active
    }

    /// Bin of real particle `i`.
    pub fn bin(&self, i: usize) -> u32 {
        self.bin[i]
    }

    /// Length of the current step of particle `i`, s.
    pub fn step_of(&self, i: usize) -> f64 {
        (self.end[i] - self.start[i]) as f64 * self.tick
    }

    /// Time since the start of particle `i`'s current step at tick `at`, s.
    pub fn elapsed(&self, i: usize, at: u64) -> f64 {
        (at - self.start[i]) as f64 * self.tick
    }

    /// Starts a cycle at time `t` for the stable steps `dt` of the real particles, no
    /// longer than `limit` (s). `neighbours(i)` lists the real neighbours of particle `i`
    /// (ghosts mapped to their sources). Returns the cycle's length, s.
    pub fn start_cycle<I: Iterator<Item = usize>>(
        &mut self,
        t: f64,
        dt: &[f64],
        limit: f64,
        neighbours: impl Fn(usize) -> I,
    ) -> f64 {
        let n = dt.len();
        let dt_min = dt.iter().cloned().fold(f64::INFINITY, f64::min);
        let dt_max = dt.iter().cloned().fold(0.0, f64::max);
        let spread = (1u64 << self.levels.saturating_sub(2)) as f64;
        // the finest particles step with exactly their own stable step: the cycle is
        // dt_min times a power of two (the limit may cut it)
        let mut dt_top = dt_min;
        while 2.0 * dt_top <= dt_max.min(limit) && dt_top < spread * dt_min {
            dt_top *= 2.0;
        }
        let dt_top = dt_top.min(limit);
        self.tick = dt_top / self.cycle() as f64;
        self.t_cycle = t;
        self.now = 0;
        self.running = true;
        let top_bin = self.levels.saturating_sub(2);
        self.gap = 2;
        let gap = self.gap as usize;
        self.bin.clear();
        self.bin
            .extend(dt.iter().map(|&d| bin_for(d, dt_top, top_bin)));
        // the limiter: no particle's step above 4 times a neighbour's, propagated from
        // the finest bin down (a particle is lowered only by one in a finer bin)
        let mut buckets: Vec<Vec<usize>> = vec![Vec::new(); self.levels as usize + 1];
        for (i, &b) in self.bin.iter().enumerate() {
            buckets[b as usize].push(i);
        }
        for b in (gap + 1..=self.levels as usize).rev() {
            let mut k = 0;
            while k < buckets[b].len() {
                let i = buckets[b][k];
                k += 1;
                if self.bin[i] as usize != b {
                    continue;
                }
                for j in neighbours(i) {
                    if (self.bin[j] as usize) + gap < b {
                        self.bin[j] = (b - gap) as u32;
                        buckets[b - gap].push(j);
                    }
                }
            }
        }
        self.start.clear();
        self.start.resize(n, 0);
        self.end.clear();
        let cycle = self.cycle();
        self.end.extend(self.bin.iter().map(|&b| cycle >> b));
        self.active.clear();
        self.active.resize(n, true);
        dt_top
    }

    /// Advances to the next tick at which a step ends, marks the particles whose step
    /// ends there as active, and returns `(ticks moved, the new time in s)`.
    pub fn next_tick(&mut self) -> (u64, f64) {
        let next = self.end.iter().copied().min().unwrap_or(self.cycle());
        let moved = next - self.now;
        self.now = next;
        for (a, &e) in self.active.iter_mut().zip(&self.end) {
            *a = e == next;
        }
        (moved, self.t_cycle + next as f64 * self.tick)
    }

    /// Takes the active mask out (to pass it while the simulation is borrowed); put it
    /// back with [`TimeBins::restore_active`].
    pub fn take_active(&mut self) -> Vec<bool> {
        std::mem::take(&mut self.active)
    }

    /// Puts back the mask of [`TimeBins::take_active`].
    pub fn restore_active(&mut self, active: Vec<bool>) {
        self.active = active;
    }

    /// The current tick.
    pub fn now(&self) -> u64 {
        self.now
    }

    /// Length of one tick, s.
    pub fn tick(&self) -> f64 {
        self.tick
    }

    /// After the active particles have been evaluated and kicked at the current tick:
    /// ends the cycle if it is over (every particle active), else gives each active
    /// particle its new bin from its stable step `dt(i)` (s) with the limiter, and wakes
    /// the neighbours that sleep too long. `neighbours(i)` as in
    /// [`TimeBins::start_cycle`]. Returns the woken particles with their step shortened
    /// by `cut` seconds (`step_of` before minus after); the caller corrects their kicks.
    pub fn rebin<I: Iterator<Item = usize>>(
        &mut self,
        dt: impl Fn(usize) -> f64,
        neighbours: impl Fn(usize) -> I,
        woken: &mut Vec<(usize, f64)>,
    ) {
        woken.clear();
        if self.now == self.cycle() {
            self.running = false;
            return;
        }
        let now = self.now;
        let n = self.bin.len();
        let dt_top = self.tick * self.cycle() as f64;
        // the bin each active particle's own step asks for: at most one level longer,
        // and on a tick its step divides
        for i in 0..n {
            if !self.active[i] {
                continue;
            }
            let d = dt(i);
            if d < self.tick {
                self.under_resolved += 1;
            }
            let mut b = bin_for(d, dt_top, self.levels).max(self.bin[i].saturating_sub(1));
            while !now.is_multiple_of(self.len(b)) {
                b += 1;
            }
            self.bin[i] = b;
        }
        // the limiter: at most 4 times the step of any neighbour
        for i in 0..n {
            if !self.active[i] {
                continue;
            }
            let finest = neighbours(i).map(|j| self.bin[j]).max().unwrap_or(0);
            self.bin[i] = self.bin[i].max(finest.saturating_sub(self.gap));
        }
        // open the active particles' steps, then wake the sleepers beside them
        for i in 0..n {
            if self.active[i] {
                self.start[i] = now;
                self.end[i] = now + self.len(self.bin[i]);
            }
        }
        for i in 0..n {
            if !self.active[i] {
                continue;
            }
            let b = self.bin[i];
            if b <= self.gap {
                continue;
            }
            for j in neighbours(i) {
                if self.active[j] || self.bin[j] + self.gap >= b {
                    continue;
                }
                let nb = b - self.gap;
                let l = self.len(nb);
                let e = (now / l + 1) * l;
                self.bin[j] = nb;
                if e < self.end[j] {
                    woken.push((j, (self.end[j] - e) as f64 * self.tick));
                    self.end[j] = e;
                    self.woken += 1;
                }
            }
        }
        // a particle woken twice is corrected once, by its whole cut
        woken.sort_by_key(|w| w.0);
        woken.dedup_by(|a, b| {
            if a.0 == b.0 {
                b.1 += a.1;
                true
            } else {
                false
            }
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bin_is_the_longest_power_of_two_step_within_the_stable_step() {
        assert_eq!(bin_for(1.0, 1.0, 5), 0);
        assert_eq!(bin_for(0.99, 1.0, 5), 1);
        assert_eq!(bin_for(0.5, 1.0, 5), 1);
        assert_eq!(bin_for(0.3, 1.0, 5), 2);
        assert_eq!(bin_for(1e-9, 1.0, 5), 5);
        for k in 0..200 {
            let dt = 10f64.powf(-3.0 * k as f64 / 200.0);
            let b = bin_for(dt, 1.0, 30);
            let step = 0.5f64.powi(b as i32);
            assert!(step <= dt && 2.0 * step > dt, "{dt} {b}");
        }
    }

    /// A chain of particles, each the neighbour of the next: one fine particle at one
    /// end, the rest coarse. The limiter leaves no neighbour pair more than two bins
    /// apart, and the cycle ends with every particle synchronised.
    #[test]
    fn limiter_keeps_neighbours_within_a_factor_of_four_and_cycles_close() {
        let n = 12;
        let nb = |i: usize| {
            let lo = i.saturating_sub(1);
            let hi = (i + 1).min(n - 1);
            (lo..=hi).filter(move |&j| j != i)
        };
        let mut dt = vec![1.0; n];
        dt[0] = 1.0 / 256.0;
        let mut tb = TimeBins {
            levels: 12,
            ..Default::default()
        };
        let top = tb.start_cycle(0.0, &dt, f64::INFINITY, nb);
        assert_eq!(top, 1.0);
        assert_eq!(tb.bin(0), 8);
        for i in 1..n {
            assert!(tb.bin(i - 1) <= tb.bin(i) + 2, "{i}: {:?}", tb.bin);
            assert!(tb.bin(i) <= tb.bin(i - 1) + 2);
        }
        // the bins far from the fine particle stay coarse
        assert_eq!(tb.bin(n - 1), 0);
        let mut woken = Vec::new();
        let mut ticks = 0;
        let mut substeps = 0;
        while !tb.synchronised() {
            let (moved, _) = tb.next_tick();
            ticks += moved;
            substeps += 1;
            // every step ends on a multiple of its own length
            for i in 0..n {
                if tb.active[i] {
                    let l = tb.end[i] - tb.start[i];
                    assert_eq!(tb.end[i] % l, 0);
                }
            }
            tb.rebin(|i| dt[i], nb, &mut woken);
        }
        assert_eq!(ticks, 1 << 12);
        assert_eq!(substeps, 256);
    }

    /// A particle whose step collapses mid-cycle wakes its sleeping neighbour: the
    /// neighbour's step is cut to end within 4 of the new step.
    #[test]
    fn a_shrinking_step_wakes_the_sleeping_neighbour() {
        let nb = |i: usize| std::iter::once(1 - i);
        let mut tb = TimeBins {
            levels: 10,
            ..Default::default()
        };
        tb.start_cycle(0.0, &[0.25, 1.0], f64::INFINITY, nb);
        assert_eq!((tb.bin(0), tb.bin(1)), (2, 0));
        let (moved, t) = tb.next_tick();
        assert_eq!(moved, 256);
        assert_eq!(t, 0.25);
        // particle 0 now needs 1/64: particle 1 must end no later than 4/64 after now
        let mut woken = Vec::new();
        tb.rebin(|i| if i == 0 { 1.0 / 64.0 } else { 1.0 }, nb, &mut woken);
        assert_eq!(tb.bin(0), 6);
        assert_eq!(tb.bin(1), 4);
        assert_eq!(woken.len(), 1);
        assert_eq!(woken[0].0, 1);
        // its step was 1 (ends at 1024 ticks), now ends at 256 + 64 ticks
        assert!((woken[0].1 - (1024.0 - 320.0) / 1024.0).abs() < 1e-15);
        assert!((tb.step_of(1) - 320.0 / 1024.0).abs() < 1e-15);
    }
}
