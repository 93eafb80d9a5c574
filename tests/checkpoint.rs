//! Runs that survive (`slitflow run` with checkpoints): killed with SIGKILL and resumed, or
//! stopped with SIGTERM and started again, a run ends with the same bits as one that never
//! stopped, and its recording loses no frame; a damaged checkpoint gives way to the older
//! one; a checkpoint of another scenario is refused; a settling killed in its clump phase
//! and started again writes the same tank.

use crate::common;

use common::summary_without_wall_clock;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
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

fn folder(name: &str) -> common::Scratch {
    common::scratch(&format!("ckpt-{name}"))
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
    static REFERENCE: OnceLock<common::Scratch> = OnceLock::new();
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
    let mut child = run_into(&part, &[]).spawn().unwrap();
    // Killed (SIGKILL) once the second slot has been written: both slots hold a checkpoint.
    stop_when(&mut child, &part.join("checkpoint-b.bin"), |c| {
        c.kill().unwrap()
    });
    child.wait().unwrap();
    assert!(!part.join("summary.json").exists(), "killed before the end");

    // A copy whose newest checkpoint is cut short: the older one is taken instead.
    let damaged = folder("damaged");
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
            .args(["run", "--quiet", "--threads", "2", "--resume"])
            .arg(dir);
        let out = finished(resume.output().unwrap());
        let log = String::from_utf8_lossy(&out.stderr);
        assert!(log.contains("resumed at step"), "{log}");
        if dir == &damaged {
            assert!(log.contains("skipping a damaged checkpoint"), "{log}");
        } else {
            assert_no_frame_lost(dir, &log);
        }
        assert_same_outputs(dir, full);
    }
}

/// The recording cut short by the kill still reads, up to its last whole message, and with
/// the resumed run's `recording-<step>.rrd` it holds a frame at every 0.01 s (1000 steps)
/// from the start to the end: the recording is flushed before each checkpoint.
fn assert_no_frame_lost(dir: &Path, log: &str) {
    let resumed: i64 = log
        .split("resumed at step ")
        .nth(1)
        .and_then(|t| t.split_whitespace().next())
        .and_then(|n| n.parse().ok())
        .unwrap_or_else(|| panic!("no step in {log}"));
    let killed = common::recording::read(&dir.join("recording.rrd")).frames();
    let after = common::recording::read(&dir.join(format!("recording-{resumed}.rrd"))).frames();
    let before: std::collections::BTreeSet<i64> = killed.iter().map(|f| f.0).collect();
    for step in (0..resumed).step_by(1000) {
        assert!(
            before.contains(&step),
            "the killed recording lacks step {step}, before its checkpoint at {resumed}"
        );
    }
    assert!(after.first().is_some_and(|f| f.0 >= resumed));
    let steps: std::collections::BTreeSet<i64> = killed.iter().chain(&after).map(|f| f.0).collect();
    for step in (0..=100_000).step_by(1000) {
        assert!(steps.contains(&step), "no frame at step {step}");
    }
}

#[test]
fn sigterm_stops_with_a_checkpoint_and_the_outputs_so_far() {
    let full = reference();
    let part = folder("sigterm");
    let mut child = run_into(&part, &["--profile"])
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    stop_when(&mut child, &part.join("checkpoint-a.bin"), |c| {
        sigterm(c, 1)
    });
    let stopped = stopped_by_sigterm(&part, child);
    assert!(stopped["steps"].as_u64().unwrap() < 100_000);
    for f in ["bodies.csv", "energy.csv", "recording.rrd"] {
        assert!(part.join(f).exists(), "{f} written when stopped");
    }
    // The same command again resumes, and the run ends as if never stopped.
    let again = finished(run_into(&part, &[]).output().unwrap());
    let log = String::from_utf8_lossy(&again.stderr);
    assert!(log.contains("resuming"), "{log}");
    assert_same_outputs(&part, full);
    // Regression: the half-width paper case resumed at step 531,555 of 734,000 reported
    // 7.1e6 particle-steps/s, every step over the last process's time; the rate counts the
    // steps of its own process.
    let resumed: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(part.join("summary.json")).unwrap()).unwrap();
    let f = |k: &str| resumed[k].as_f64().unwrap();
    let taken = f("particle_steps_per_second") * f("wall_time_s") / f("bodies");
    let expected = f("steps") - stopped["steps"].as_f64().unwrap();
    assert!(
        (taken - expected).abs() < 1e-6 * expected,
        "the rate counts {taken} steps, the process took {expected}"
    );
    assert!(!part.join("checkpoint-a.bin").exists());
    assert!(!part.join("checkpoint-b.bin").exists());
}

#[test]
fn sigterm_sent_twice_at_once_as_timeout_does_still_stops_with_a_checkpoint() {
    // Regression: runs timed under `timeout -s TERM` sometimes ended at once with no
    // checkpoint and no `--profile`, as a second signal does: `timeout` signals the process,
    // then its process group, and the second copy, handled apart from the first, ended it.
    let part = folder("sigterm-twice");
    let mut child = run_into(&part, &["--profile"])
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    stop_when(&mut child, &part.join("checkpoint-a.bin"), |c| {
        sigterm(c, 2)
    });
    let stopped = stopped_by_sigterm(&part, child);
    let reason = stopped["stop_reason"].as_str().unwrap();
    let written = reason
        .split("checkpoint ")
        .nth(1)
        .and_then(|rest| rest.split(": ").next())
        .map(Path::new);
    assert!(
        written.is_some_and(Path::exists),
        "no checkpoint named: {reason}"
    );
}

/// Sends SIGTERM to `child` `times` times, one `kill` after the other.
fn sigterm(child: &Child, times: usize) {
    let pid = child.id().to_string();
    for _ in 0..times {
        assert!(Command::new("kill")
            .args(["-TERM", &pid])
            .status()
            .unwrap()
            .success());
    }
}

/// The summary of the run into `part` that `child` ran (with `--profile`, its standard error
/// piped) until SIGTERM stopped it, after checking that it stopped as a signal asks: exit
/// code 128 + 15, its stage times and the host's state printed, the signal named as the stop
/// reason.
fn stopped_by_sigterm(part: &Path, child: Child) -> serde_json::Value {
    let out = child.wait_with_output().unwrap();
    assert_eq!(out.status.code(), Some(128 + 15), "exit code 128 + SIGTERM");
    // Regression: the full-width paper case stopped by SIGTERM after 1 h 54 min printed no
    // `--profile`, the failure returning before the print; the stopped run reports its stages.
    let log = String::from_utf8_lossy(&out.stderr);
    let forces = log
        .lines()
        .skip_while(|l| *l != "stage times:")
        .find_map(|l| l.trim().strip_prefix("forces"))
        .and_then(|rest| rest.split_whitespace().next()?.parse::<f64>().ok());
    assert!(forces.is_some_and(|s| s > 0.0), "no stage times: {log}");
    assert!(
        log.lines().any(|l| l.starts_with("host: ")),
        "no host's state: {log}"
    );
    let stopped = summary_without_wall_clock(part);
    let reason = stopped["stop_reason"].as_str().unwrap();
    assert!(reason.starts_with("interrupted by signal 15"), "{reason}");
    stopped
}

/// `slitflow settle` of the quick column as a mixture of spheres and alpha = 1.5 clumps
/// (two phases: spheres, then clumps in their place) of 400 bodies, settled to E_k / E_p
/// under 1e-4 (about 0.9 s, 10 s of wall time), with a checkpoint every 0.05 s, into `tank`.
fn settle_into(tank: &Path) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_slitflow"));
    c.args([
        "settle",
        concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/scenarios/quick/column-a1.toml"
        ),
        "--quiet",
        "--threads",
        "1",
        "--set",
        "assembly.alphas=[1.0, 1.5]",
        "--set",
        "assembly.count=400",
        "--set",
        "column.height=0.075",
        "--set",
        "assembly.settle.threshold=1e-4",
        "--set",
        "output.checkpoint_interval=0.05",
        "--out",
    ])
    .arg(tank);
    c
}

#[test]
fn a_settling_killed_in_its_clump_phase_and_resumed_settles_the_same_tank() {
    let dir = folder("settle");
    let whole = dir.join("whole.json");
    finished(settle_into(&whole).output().unwrap());

    // Killed once a checkpoint of the second phase (clumps) has been written: the phase is
    // announced on stderr, and a checkpoint written after that is of that phase.
    let cut = dir.join("cut.json");
    let slots = dir.join("cut.checkpoints");
    let mut child = settle_into(&cut)
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let stderr = child.stderr.take().unwrap();
    let announced = std::thread::spawn(move || {
        use std::io::BufRead;
        std::io::BufReader::new(stderr)
            .lines()
            .map_while(Result::ok)
            .any(|l| l.contains("with its clumps in place of the spheres"))
    });
    while !announced.is_finished() {
        assert!(
            child.try_wait().unwrap().is_none(),
            "ended before its clump phase"
        );
        std::thread::sleep(Duration::from_millis(5));
    }
    assert!(announced.join().unwrap(), "no clump phase announced");
    let modified = |slot: &str| {
        std::fs::metadata(slots.join(slot))
            .and_then(|m| m.modified())
            .ok()
    };
    let before = (modified("checkpoint-a.bin"), modified("checkpoint-b.bin"));
    let start = Instant::now();
    while (modified("checkpoint-a.bin"), modified("checkpoint-b.bin")) == before {
        assert!(
            child.try_wait().unwrap().is_none(),
            "ended before a clump checkpoint"
        );
        assert!(start.elapsed() < Duration::from_secs(120));
        std::thread::sleep(Duration::from_millis(5));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    assert!(!cut.exists(), "killed before the tank was written");

    let again = finished(settle_into(&cut).output().unwrap());
    let log = String::from_utf8_lossy(&again.stderr);
    assert!(log.contains("resumed at step"), "{log}");
    assert!(
        !log.contains("as spheres first"),
        "the sphere phase ran again: {log}"
    );
    assert!(
        std::fs::read(&cut).unwrap() == std::fs::read(&whole).unwrap(),
        "the resumed settling wrote another tank"
    );
    assert!(
        !slots.exists(),
        "a finished settling leaves its checkpoints"
    );
}
