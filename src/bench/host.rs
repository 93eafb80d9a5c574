//! The state of the host while a benchmark is timed, printed beside its figure so that a
//! reader can tell a slow host from slow code (the brief: quote the machine state with every
//! speed). The virtual machines this was written on share their caches, memory and cores
//! with other tenants, and the same binary has run the same case 1.7 times slower from one
//! hour to the next (`bench/HISTORY.md`); what had slowed then was the memory, not the CPU.
//!
//! Three readings: the time of a dependent random read in a buffer larger than a core's L2
//! and smaller than the L3 the cores share, before the run and after its timed steps (near
//! the L3's latency, some tens of ns, the L3 still serves this process; near 100 ns or more,
//! the reads go to memory); the CPU time the hypervisor took from this machine (steal); and
//! the CPU time other processes on it used, both as fractions of all its CPUs' time over the
//! timed steps (Linux `/proc/stat` and `/proc/self/stat`).

use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use serde::Serialize;
use std::time::Instant;

/// Size of the buffer the read latency is probed in, bytes: more than a core's L2 (1 or 2
/// MiB on current x86 servers), less than the L3 the cores share (32 MiB here).
pub const PROBE_BYTES: usize = 4 << 20;

/// Reads timed per probe.
const PROBE_READS: usize = 1 << 20;

/// What the host did while the steps were timed.
#[derive(Debug, Clone, Serialize)]
pub struct HostState {
    /// The CPU's model name (`/proc/cpuinfo`), `None` where the system does not tell.
    pub cpu_model: Option<String>,
    /// Logical CPUs this process may run on.
    pub cpus: usize,
    /// Time of one dependent random read in a buffer of [`PROBE_BYTES`], before the
    /// benchmark's run and after its timed steps, ns.
    pub read_latency_ns: [f64; 2],
    /// The same read timed once a minute during a run's steps, ns (`slitflow run
    /// --profile`, and each progress line of a run that logs them; none for a benchmark).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub read_latency_minutes_ns: Vec<f64>,
    /// CPU time the hypervisor took from this machine over the timed steps (steal), as a
    /// fraction of all its CPUs' time; `None` without `/proc/stat`.
    pub steal_fraction: Option<f64>,
    /// CPU time other processes used over the timed steps, as a fraction of all the machine's
    /// CPUs' time; `None` without `/proc/stat` and `/proc/self/stat`.
    pub others_fraction: Option<f64>,
}

impl std::fmt::Display for HostState {
    /// One line: the CPU, the read latency before and after the run, steal and the others' use.
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        let [before, after] = self.read_latency_ns;
        write!(
            f,
            "host: {} ({} CPU{}); a random read in {} MiB took {before:.1} ns before the run \
             and {after:.1} ns after its timed steps",
            self.cpu_model.as_deref().unwrap_or("CPU not known"),
            self.cpus,
            if self.cpus == 1 { "" } else { "s" },
            PROBE_BYTES >> 20,
        )?;
        if let Some((low, middle, high)) = spread(&self.read_latency_minutes_ns) {
            write!(
                f,
                "; once a minute during them: median {middle:.1} ns, from {low:.1} to \
                 {high:.1} ns ({} probes)",
                self.read_latency_minutes_ns.len()
            )?;
        }
        match self.steal_fraction.zip(self.others_fraction) {
            Some((steal, others)) => write!(
                f,
                "; over them the hypervisor took {:.1} % of the CPUs' time, other processes \
                 used {:.1} %",
                100.0 * steal,
                100.0 * others
            ),
            None => write!(
                f,
                "; steal and other processes' use not known (no /proc/stat)"
            ),
        }
    }
}

/// A watch on the host: started at the start of a benchmark or of a profiled run
/// (`slitflow run --profile`), before the run holds any memory (so that the probe's buffer
/// does not raise the peak memory the benchmark reports), marked when the timed steps start
/// (at once for a run: its steps are all timed) and stopped when they end.
pub struct HostWatch {
    latency_before: f64,
    times: Option<(CpuTimes, u64)>,
}

impl HostWatch {
    /// Probes the read latency.
    pub fn start() -> Self {
        Self {
            latency_before: probe(),
            times: None,
        }
    }

    /// Notes the CPU times: the timed steps start.
    pub fn mark(&mut self) {
        self.times = cpu_times();
    }

    /// Notes the CPU times, then probes the read latency again.
    pub fn stop(&self) -> HostState {
        let fractions = self.times.zip(cpu_times()).map(|((m0, own0), (m1, own1))| {
            let total = m1.total.saturating_sub(m0.total).max(1) as f64;
            let busy = m1.busy.saturating_sub(m0.busy);
            let own = own1.saturating_sub(own0);
            (
                m1.steal.saturating_sub(m0.steal) as f64 / total,
                busy.saturating_sub(own) as f64 / total,
            )
        });
        HostState {
            cpu_model: cpu_model(),
            cpus: std::thread::available_parallelism().map_or(1, |n| n.get()),
            read_latency_ns: [self.latency_before, probe()],
            read_latency_minutes_ns: Vec::new(),
            steal_fraction: fractions.map(|f| f.0),
            others_fraction: fractions.map(|f| f.1),
        }
    }
}

impl HostState {
    /// The state with the read latencies `minutes` (ns) probed once a minute during the steps.
    pub fn with_minutes(self, minutes: &[f64]) -> Self {
        Self {
            read_latency_minutes_ns: minutes.to_vec(),
            ..self
        }
    }
}

/// The smallest, the median and the largest of `values`; `None` when there is none.
fn spread(values: &[f64]) -> Option<(f64, f64, f64)> {
    let mut v = values.to_vec();
    v.sort_by(f64::total_cmp);
    let (first, last) = (*v.first()?, *v.last()?);
    let half = v.len() / 2;
    let median = if v.len() % 2 == 1 {
        v[half]
    } else {
        0.5 * (v[half - 1] + v[half])
    };
    Some((first, median, last))
}

/// The time of one dependent random read in [`PROBE_BYTES`] ([`read_latency`]), ns.
pub fn probe() -> f64 {
    read_latency(PROBE_BYTES, PROBE_READS)
}

/// Time of one read whose place is the value read before, `reads` of them through a buffer
/// of `bytes` holding one random cycle through all its entries (Sattolo's shuffle, a fixed
/// seed), ns. Each read waits for the last, so this is the latency of wherever the buffer
/// lives: a cache that holds it, or memory.
pub fn read_latency(bytes: usize, reads: usize) -> f64 {
    let n = (bytes / std::mem::size_of::<u32>()).max(2);
    let mut next: Vec<u32> = (0..n as u32).collect();
    let mut rng = Pcg64::seed_from_u64(1);
    for i in (1..n).rev() {
        next.swap(i, rng.random_range(0..i));
    }
    let start = Instant::now();
    let mut k = 0;
    for _ in 0..reads {
        k = next[k as usize];
    }
    let elapsed = start.elapsed();
    std::hint::black_box(k);
    elapsed.as_secs_f64() * 1e9 / reads as f64
}

/// The machine's CPU time from the `cpu` line of `/proc/stat`, clock ticks.
#[derive(Debug, Clone, Copy, PartialEq)]
struct CpuTimes {
    /// user, nice, system, irq and softirq (guest time is counted in user).
    busy: u64,
    /// Taken by the hypervisor.
    steal: u64,
    /// The eight fields from user to steal, idle included: all CPUs' time.
    total: u64,
}

impl CpuTimes {
    /// Reads the `cpu` line of the text of `/proc/stat`.
    fn parse(stat: &str) -> Option<Self> {
        let line = stat.lines().find(|l| l.starts_with("cpu "))?;
        let t: Vec<u64> = line
            .split_whitespace()
            .skip(1)
            .take(8)
            .map(|x| x.parse().ok())
            .collect::<Option<_>>()?;
        let [user, nice, system, _idle, _iowait, irq, softirq, steal] = t[..] else {
            return None;
        };
        Some(Self {
            busy: user + nice + system + irq + softirq,
            steal,
            total: t.iter().sum(),
        })
    }
}

/// The CPU time this process has used, user and system, clock ticks: fields 14 and 15 of
/// the text of `/proc/self/stat`, counted after the command name, which is in parentheses
/// and may hold spaces and parentheses of its own.
fn own_ticks(stat: &str) -> Option<u64> {
    let fields: Vec<&str> = stat[stat.rfind(')')? + 1..].split_whitespace().collect();
    let tick = |i: usize| fields.get(i)?.parse::<u64>().ok();
    Some(tick(11)? + tick(12)?)
}

/// The machine's CPU times and this process's, now.
fn cpu_times() -> Option<(CpuTimes, u64)> {
    let machine = CpuTimes::parse(&std::fs::read_to_string("/proc/stat").ok()?)?;
    let own = own_ticks(&std::fs::read_to_string("/proc/self/stat").ok()?)?;
    Some((machine, own))
}

/// The first `model name` of `/proc/cpuinfo`.
fn cpu_model() -> Option<String> {
    let info = std::fs::read_to_string("/proc/cpuinfo").ok()?;
    let line = info.lines().find(|l| l.starts_with("model name"))?;
    Some(line.split_once(':')?.1.trim().to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_cpu_line_gives_busy_steal_and_all_ticks() {
        let stat = "cpu  100 2 30 400 5 6 7 80 9 0\ncpu0 50 1 15 200 2 3 3 40 4 0\nintr 1\n";
        let t = CpuTimes::parse(stat).unwrap();
        assert_eq!(t.busy, 100 + 2 + 30 + 6 + 7);
        assert_eq!(t.steal, 80);
        assert_eq!(t.total, 100 + 2 + 30 + 400 + 5 + 6 + 7 + 80);
        assert_eq!(CpuTimes::parse("cpu  1 2 3\n"), None, "too few fields");
    }

    #[test]
    fn own_ticks_are_counted_after_a_command_name_with_spaces_and_parentheses() {
        let stat = "4242 (a (b) c) S 1 4242 4242 0 -1 4194560 100 0 0 0 731 42 0 0 20 0 3";
        assert_eq!(own_ticks(stat), Some(731 + 42));
        assert_eq!(own_ticks("4242 (short) S 1 2"), None);
    }

    #[test]
    fn the_spread_of_the_minutes_probes_has_the_median_of_odd_and_even_counts() {
        assert_eq!(spread(&[]), None);
        assert_eq!(spread(&[30.0, 10.0, 20.0]), Some((10.0, 20.0, 30.0)));
        assert_eq!(spread(&[40.0, 10.0, 30.0, 20.0]), Some((10.0, 25.0, 40.0)));
    }

    #[test]
    fn the_line_gives_the_minutes_probes_only_when_there_are_some() {
        let state = HostState {
            cpu_model: Some("a CPU".into()),
            cpus: 2,
            read_latency_ns: [14.0, 15.0],
            read_latency_minutes_ns: Vec::new(),
            steal_fraction: Some(0.001),
            others_fraction: Some(0.0),
        };
        assert!(!state.to_string().contains("once a minute"), "{state}");
        let state = state.with_minutes(&[16.0, 120.0, 14.5]);
        assert!(
            state.to_string().contains(
                "once a minute during them: median 16.0 ns, from 14.5 to 120.0 ns (3 probes)"
            ),
            "{state}"
        );
    }

    #[test]
    fn a_read_from_a_buffer_far_larger_than_the_caches_waits_longer_than_one_from_l1() {
        let l1 = read_latency(16 << 10, 1 << 20);
        let memory = read_latency(64 << 20, 1 << 18);
        assert!(l1 > 0.0 && memory.is_finite(), "{l1} {memory} ns");
        assert!(
            memory > 3.0 * l1,
            "16 KiB: {l1:.1} ns, 64 MiB: {memory:.1} ns"
        );
    }
}
