//! Runs that survive (`slitflow run` with checkpoints): killed with SIGKILL and resumed, or
//! stopped with SIGTERM and started again, a run ends with the same bits as one that never
//! stopped; a damaged checkpoint gives way to the older one; a checkpoint of another
//! scenario is refused.

mod common;

use common::summary_without_wall_clock;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output};
use std::sync::OnceLock;
use std::time::{Duration, Instant};

const SCENARIO: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/scenarios/column-collapse.toml"
);

/// The box collapse for 1 s (100,000 steps, a few seconds of wall time) with a checkpoint
/// every 0.05 s.
const SETS: [&str; 4] = [
    "--set",
    "simulation.duration=1.0",
    "--set",
    "output.checkpoint_interval=0.05",
];

/// `slitflow run` of the box collapse into `out`, with `more` arguments.
fn run_into(out: &Path, more: &[&str]) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_slitflow"));
    c.args(["run", SCENARIO, "--quiet", "--threads", "1", "--out"])
        .arg(out)
        .args(SETS)
        .args(more);
    c
}

fn folder(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("slitflow-ckpt-{}-{name}", std::process::id()));
    std::fs::remove_dir_all(&dir).ok();
    dir
}

fn finished(out: Output) -> Output {
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

/// Waits until `file` exists (the child still running), then `stop`s the child.
fn stop_when(child: &mut Child, file: &Path, stop: impl FnOnce(&mut Child)) {
    let start = Instant::now();
    while !file.exists() {
        assert!(
            child.try_wait().unwrap().is_none(),
            "the run ended before {}",
            file.display()
        );
        assert!(start.elapsed() < Duration::from_secs(120));
        std::thread::sleep(Duration::from_millis(5));
    }
    stop(child);
}

/// `dir`'s outputs equal `reference`'s to the bit (the wall-clock fields aside).
fn assert_same_outputs(dir: &Path, reference: &Path) {
    assert_eq!(
        summary_without_wall_clock(dir),
        summary_without_wall_clock(reference),
        "{}",
        dir.display()
    );
    for f in ["bodies.csv", "energy.csv"] {
        assert!(
            std::fs::read(dir.join(f)).unwrap() == std::fs::read(reference.join(f)).unwrap(),
            "{} differs from the uninterrupted run's",
            dir.join(f).display()
        );
    }
}

/// The run that never stopped, once for both tests.
fn reference() -> &'static Path {
    static REFERENCE: OnceLock<PathBuf> = OnceLock::new();
    REFERENCE.get_or_init(|| {
        let out = folder("reference");
        finished(run_into(&out, &["--no-record"]).output().unwrap());
        assert!(
            !out.join("checkpoint-a.bin").exists(),
            "a finished run leaves no checkpoint"
        );
        out
    })
}

#[test]
fn a_run_killed_and_resumed_ends_with_the_same_bits() {
    let full = reference();
    let part = folder("killed");
    let mut child = run_into(&part, &["--no-record"]).spawn().unwrap();
    // Killed (SIGKILL) once the second slot has been written: both slots hold a checkpoint.
    stop_when(&mut child, &part.join("checkpoint-b.bin"), |c| {
        c.kill().unwrap()
    });
    child.wait().unwrap();
    assert!(!part.join("summary.json").exists(), "killed before the end");

    // A copy whose newest checkpoint is cut short: the older one is taken instead.
    let damaged = folder("damaged");
    std::fs::create_dir_all(&damaged).unwrap();
    let mut newest = (0, PathBuf::new());
    for slot in ["checkpoint-a.bin", "checkpoint-b.bin"] {
        std::fs::copy(part.join(slot), damaged.join(slot)).unwrap();
        let modified = std::fs::metadata(part.join(slot))
            .unwrap()
            .modified()
            .unwrap();
        let age = modified
            .duration_since(std::time::UNIX_EPOCH)
            .unwrap()
            .as_nanos();
        if age > newest.0 {
            newest = (age, damaged.join(slot));
        }
    }
    let bytes = std::fs::read(&newest.1).unwrap();
    std::fs::write(&newest.1, &bytes[..bytes.len() / 2]).unwrap();

    // Another scenario into the killed run's folder is refused, and changes nothing.
    let other = Command::new(env!("CARGO_BIN_EXE_slitflow"))
        .args(["run", SCENARIO, "--quiet", "--no-record", "--out"])
        .arg(&part)
        .args(["--set", "simulation.duration=0.5"])
        .output()
        .unwrap();
    assert_eq!(other.status.code(), Some(2));
    let why = String::from_utf8_lossy(&other.stderr);
    assert!(why.contains("another scenario"), "{why}");

    for dir in [&part, &damaged] {
        let mut resume = Command::new(env!("CARGO_BIN_EXE_slitflow"));
        resume
            .args([
                "run",
                "--quiet",
                "--no-record",
                "--threads",
                "2",
                "--resume",
            ])
            .arg(dir);
        let out = finished(resume.output().unwrap());
        let log = String::from_utf8_lossy(&out.stderr);
        assert!(log.contains("resumed at step"), "{log}");
        if dir == &damaged {
            assert!(log.contains("skipping a damaged checkpoint"), "{log}");
        }
        assert_same_outputs(dir, full);
    }
}

#[test]
fn sigterm_stops_with_a_checkpoint_and_the_outputs_so_far() {
    let full = reference();
    let part = folder("sigterm");
    let mut child = run_into(&part, &[]).spawn().unwrap();
    stop_when(&mut child, &part.join("checkpoint-a.bin"), |c| {
        let pid = c.id().to_string();
        assert!(Command::new("kill")
            .args(["-TERM", &pid])
            .status()
            .unwrap()
            .success());
    });
    let status = child.wait().unwrap();
    assert_eq!(status.code(), Some(128 + 15), "exit code 128 + SIGTERM");
    let stopped = summary_without_wall_clock(&part);
    let reason = stopped["stop_reason"].as_str().unwrap();
    assert!(reason.starts_with("interrupted by signal 15"), "{reason}");
    assert!(stopped["steps"].as_u64().unwrap() < 100_000);
    for f in ["bodies.csv", "energy.csv", "recording.rrd"] {
        assert!(part.join(f).exists(), "{f} written when stopped");
    }
    // The same command again resumes, and the run ends as if never stopped.
    let again = finished(run_into(&part, &[]).output().unwrap());
    let log = String::from_utf8_lossy(&again.stderr);
    assert!(log.contains("resuming"), "{log}");
    assert_same_outputs(&part, full);
    assert!(!part.join("checkpoint-a.bin").exists());
    assert!(!part.join("checkpoint-b.bin").exists());
}
