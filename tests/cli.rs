//! The command line from the outside: exit codes, outputs and messages.

use std::path::Path;
use std::process::Command;

/// The binary with `args`, to be run.
fn command(args: &[&str]) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_slitflow"));
    c.args(args);
    c
}

fn slitflow(args: &[&str]) -> std::process::Output {
    command(args).output().expect("the binary runs")
}

fn temp(name: &str) -> crate::common::Scratch {
    crate::common::scratch(&format!("cli-{name}"))
}

/// The revision of the tree as the build script reads it: HEAD, `-dirty` when the binary's
/// sources (`SLITFLOW_REVISION_SOURCES`) differ from it, `unknown` outside a git checkout.
fn tree_revision() -> String {
    let git = |args: &[&str]| {
        Command::new("git")
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .args(args)
            .output()
            .ok()
            .filter(|o| o.status.success())
            .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_owned())
    };
    let Some(head) = git(&["rev-parse", "HEAD"]) else {
        return "unknown".into();
    };
    let mut status = vec!["status", "--porcelain", "--untracked-files=no", "--"];
    status.extend(env!("SLITFLOW_REVISION_SOURCES").split(' '));
    match git(&status) {
        Some(s) if !s.is_empty() => format!("{head}-dirty"),
        _ => head,
    }
}

/// The default scenario shortened to `duration` s, written to a file in `dir`.
fn short_scenario(dir: &Path, duration: &str) -> String {
    let text = slitflow::scenario::COLUMN_COLLAPSE
        .replace("duration = 1.5", &format!("duration = {duration}"));
    let path = dir.join("short.toml");
    std::fs::write(&path, text).unwrap();
    path.display().to_string()
}

#[test]
fn run_writes_a_summary_with_provenance_and_energy() {
    let dir = temp("run");
    let scenario = short_scenario(&dir, "0.02");
    let out = dir.join("out");
    let o = slitflow(&["run", &scenario, "--out", out.to_str().unwrap(), "--quiet"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    for key in [
        "provenance",
        "steps",
        "sim_time_s",
        "bodies",
        "energy",
        "wall_time_s",
        "particle_steps_per_second",
    ] {
        assert!(summary.get(key).is_some(), "summary.json lacks `{key}`");
    }
    for key in [
        "potential",
        "kinetic",
        "elastic",
        "damping_pp",
        "damping_pc",
        "friction_pp",
        "friction_pc",
        "closure_error",
    ] {
        assert!(summary["energy"][key].is_f64(), "energy lacks `{key}`");
    }
    let p = &summary["provenance"];
    assert_eq!(p["slitflow_version"], env!("CARGO_PKG_VERSION"));
    // Regression: a binary built after an edit that git's index had not seen was stamped
    // clean, and one built after that edit was undone stayed `-dirty`: the build script
    // reran only when the index or HEAD moved.
    assert_eq!(p["git_revision"], tree_revision());
    assert_eq!(p["seed"], 7);
    assert_eq!(p["scenario"]["simulation"]["duration"], 0.02);
    assert_eq!(
        p["scenario"]["detection"]["skin"], 0.003,
        "defaults are written out"
    );
    assert_eq!(summary["steps"], 2000);
    assert_eq!(summary["bodies"], 672);
    let csv = std::fs::read_to_string(out.join("energy.csv")).unwrap();
    assert!(csv.starts_with("# slitflow"));
    assert_eq!(csv.lines().filter(|l| !l.starts_with('#')).count(), 1 + 3);
    let bodies = std::fs::read_to_string(out.join("bodies.csv")).unwrap();
    assert_eq!(
        bodies.lines().filter(|l| !l.starts_with('#')).count(),
        1 + 672
    );
}

#[test]
fn check_prints_the_scenario_with_defaults() {
    let dir = temp("check");
    let scenario = short_scenario(&dir, "0.02");
    let o = slitflow(&["check", &scenario]);
    assert!(o.status.success());
    let printed = String::from_utf8(o.stdout).unwrap();
    let reparsed = slitflow::scenario::parse_str(&printed, "printed").unwrap();
    assert_eq!(reparsed.detection.skin, 0.003);
    assert!(printed.contains("max_dt_over_tc"));
    assert!(String::from_utf8_lossy(&o.stderr).contains("dt / t_c"));
}

/// `slitflow bench | head -1` used to panic ("failed printing to stdout: Broken pipe") once
/// `head` had gone: a report to a reader who left is dropped and the command goes on.
#[test]
fn a_closed_standard_output_is_no_panic() {
    let dir = temp("closed-stdout");
    let scenario = short_scenario(&dir, "0.02");
    let (reader, writer) = std::io::pipe().unwrap();
    drop(reader);
    let o = command(&["check", &scenario])
        .stdout(writer)
        .output()
        .expect("the binary runs");
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{err}");
    assert!(!err.contains("panicked"), "{err}");
    assert!(err.contains("valid"), "it went on after the report: {err}");
}

#[test]
fn bad_scenario_exits_with_2_and_names_the_field() {
    let dir = temp("bad");
    let path = dir.join("bad.toml");
    std::fs::write(
        &path,
        slitflow::scenario::COLUMN_COLLAPSE.replace("dt = 1e-5", "dt = -1.0"),
    )
    .unwrap();
    let o = slitflow(&[
        "run",
        path.to_str().unwrap(),
        "--out",
        dir.join("o").to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("bad.toml") && err.contains("simulation.dt"),
        "{err}"
    );
    assert!(!err.contains("panicked"), "{err}");
}

#[test]
fn a_time_step_above_a_fifth_of_the_contact_is_refused() {
    let dir = temp("dt");
    let path = dir.join("dt.toml");
    std::fs::write(
        &path,
        slitflow::scenario::COLUMN_COLLAPSE.replace("dt = 1e-5", "dt = 5e-5"),
    )
    .unwrap();
    let o = slitflow(&["check", path.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("allow_large_dt") && err.contains("t_c"),
        "{err}"
    );
    let allowed = slitflow::scenario::COLUMN_COLLAPSE
        .replace("dt = 1e-5", "dt = 5e-5")
        .replace("seed = 7", "seed = 7\nallow_large_dt = true");
    std::fs::write(&path, allowed).unwrap();
    assert!(slitflow(&["check", path.to_str().unwrap()])
        .status
        .success());
}

#[test]
fn bench_prints_json() {
    let dir = temp("bench");
    let scenario = short_scenario(&dir, "0.02");
    let text = std::fs::read_to_string(&scenario)
        .unwrap()
        .replace("remove_at = 0.4", "remove_at = 0.15");
    std::fs::write(&scenario, text).unwrap();
    let o = slitflow(&["bench", "--json", "--steps", "200", "--scenario", &scenario]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let r: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(r["particle_steps_per_second"].as_f64().unwrap() > 0.0);
    assert_eq!(r["threads"], 1);
    assert_eq!(r["steps"], 200);
    assert_eq!(r["settle_steps"], 15000);
    assert!(r["contacts"].as_u64().unwrap() > 0);
    let host = &r["host"];
    assert!(host["cpus"].as_u64().unwrap() >= 1, "{host}");
    let latency = host["read_latency_ns"].as_array().unwrap();
    assert_eq!(latency.len(), 2, "{host}");
    assert!(latency.iter().all(|t| t.as_f64().unwrap() > 0.0), "{host}");
    let steal = host["steal_fraction"].as_f64().unwrap();
    let others = host["others_fraction"].as_f64().unwrap();
    assert!(
        (0.0..=1.0).contains(&steal) && (0.0..=1.0).contains(&others),
        "{host}"
    );
    let lead = |after: &str| {
        slitflow(&[
            "bench",
            "--json",
            "--steps",
            "10",
            "--scenario",
            &scenario,
            "--after",
            after,
        ])
    };
    let o = lead("0.05");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let r: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(r["settle_steps"], 5000);
    let o = lead("-0.1");
    assert_eq!(o.status.code(), Some(2));
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(e.contains("--after -0.1: the untimed lead must be"), "{e}");
}

/// Runs `scenario` into `out` with extra arguments.
fn run_into(scenario: &str, out: &Path, extra: &[&str]) {
    let mut args = vec!["run", scenario, "--out", out.to_str().unwrap(), "--quiet"];
    args.extend_from_slice(extra);
    let o = slitflow(&args);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

#[test]
fn compare_accepts_the_two_engines_and_refuses_another_assembly() {
    let dir = temp("compare");
    let scenario = short_scenario(&dir, "0.05");
    let (a, b, c) = (dir.join("a"), dir.join("b"), dir.join("c"));
    run_into(&scenario, &a, &[]);
    run_into(&scenario, &b, &["--engine", "core"]);
    let core: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(b.join("summary.json")).unwrap()).unwrap();
    assert_eq!(
        core["provenance"]["scenario"]["simulation"]["engine"],
        "core"
    );
    let o = slitflow(&["compare", a.to_str().unwrap(), b.to_str().unwrap()]);
    let table = String::from_utf8_lossy(&o.stdout);
    assert_eq!(o.status.code(), Some(0), "{table}");
    assert!(
        table.contains("energy.potential") && table.contains("agrees"),
        "{table}"
    );

    let other = std::fs::read_to_string(&scenario)
        .unwrap()
        .replace("seed = 7", "seed = 8");
    let other_path = dir.join("other.toml");
    std::fs::write(&other_path, other).unwrap();
    run_into(other_path.to_str().unwrap(), &c, &[]);
    let o = slitflow(&["compare", a.to_str().unwrap(), c.to_str().unwrap()]);
    let table = String::from_utf8_lossy(&o.stdout);
    assert_eq!(o.status.code(), Some(1), "{table}");
    assert!(
        table.contains("total_mass_kg") && table.contains("DIFFERS"),
        "{table}"
    );

    // A series quantity, with a table given on the command line.
    let tolerances = dir.join("tol.toml");
    std::fs::write(
        &tolerances,
        "[[quantities]]\nquantity = \"series.potential_j\"\nkind = \"absolute\"\ntolerance = 1e-9\n",
    )
    .unwrap();
    let args = |x: &Path| {
        [
            "compare",
            a.to_str().unwrap(),
            x.to_str().unwrap(),
            "--tolerances",
            tolerances.to_str().unwrap(),
        ]
        .map(str::to_owned)
    };
    assert_eq!(
        slitflow(&args(&b).each_ref().map(String::as_str))
            .status
            .code(),
        Some(0)
    );
    assert_eq!(
        slitflow(&args(&c).each_ref().map(String::as_str))
            .status
            .code(),
        Some(1)
    );

    let o = slitflow(&[
        "compare",
        a.to_str().unwrap(),
        dir.join("missing").to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("summary.json"));
}

/// A scenario of two spheres (no gravity) with the second's `x` and `velocity`.
fn two_spheres(dir: &Path, x: f64, velocity: f64) -> String {
    let text = format!(
        "[simulation]\ndt = 1e-5\nduration = 0.01\ngravity = [0.0, 0.0, 0.0]\n\
         [[materials]]\nname = \"grain\"\nyoungs_modulus = 1e8\npoisson_ratio = 0.25\ndensity = 2650\n\
         [[interactions]]\nmaterials = [\"grain\", \"grain\"]\nfriction = 0.5\ndamping = 0.01\n\
         [[bodies]]\nradius = 0.01\nposition = [0.0, 0.0, 0.0]\nmaterial = \"grain\"\n\
         [[bodies]]\nradius = 0.01\nposition = [{x}, 0.0, 0.0]\nvelocity = [{velocity}, 0.0, 0.0]\nmaterial = \"grain\"\n"
    );
    let path = dir.join("two.toml");
    std::fs::write(&path, text).unwrap();
    path.display().to_string()
}

/// Runs `scenario` into a folder of `dir` expecting it to go unstable: exit code 1; returns
/// the error message and the summary it still wrote.
fn run_unstable(dir: &Path, scenario: &str) -> (String, serde_json::Value) {
    let out = dir.join("out");
    let o = slitflow(&["run", scenario, "--out", out.to_str().unwrap(), "--quiet"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(out.join("bodies.csv").exists() && out.join("energy.csv").exists());
    let summary = std::fs::read_to_string(out.join("summary.json")).unwrap();
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    assert!(!err.contains("panicked"), "{err}");
    (err, serde_json::from_str(&summary).unwrap())
}

/// Two spheres that start 0.1 mm apart and close at 10 m/s press about 0.1 of their radius
/// into each other, past a `guards.max_overlap` of 0.05 some steps after they touch. (Bodies
/// that start overlapped are refused as bad input, see `tests/broken/`.)
#[test]
fn an_overlap_too_deep_stops_the_run_and_keeps_its_outputs() {
    let dir = temp("overlap");
    let path = two_spheres(&dir, 0.0201, -10.0);
    let text = std::fs::read_to_string(&path).unwrap();
    std::fs::write(&path, text + "[guards]\nmax_overlap = 0.05\n").unwrap();
    let (err, summary) = run_unstable(&dir, &path);
    assert!(err.contains("body 0") && err.contains("body 1"), "{err}");
    assert!(err.contains("guards.max_overlap"), "{err}");
    let step: u64 = summary["steps"].as_u64().unwrap();
    assert!(
        (2..100).contains(&step),
        "stopped at step {step}, not while the spheres pressed together: {err}"
    );
    assert!(err.contains(&format!("step {step}")), "{err}");
    assert!(summary["stop_reason"].as_str().unwrap().contains("overlap"));
}

#[test]
fn a_body_too_fast_stops_the_run() {
    let dir = temp("speed");
    let path = two_spheres(&dir, 0.5, 250.0);
    let text = std::fs::read_to_string(&path).unwrap();
    std::fs::write(&path, text + "[guards]\nmax_speed = 100.0\n").unwrap();
    let (err, summary) = run_unstable(&dir, &path);
    assert!(
        err.contains("step 1") && err.contains("body 1") && err.contains("max_speed"),
        "{err}"
    );
    assert!(summary["stop_reason"].as_str().unwrap().contains("speed"));
    assert_eq!(summary["steps"], 1);
}

#[test]
fn set_overrides_a_field_validates_it_and_is_recorded() {
    let dir = temp("set");
    let scenario = short_scenario(&dir, "0.02");
    let out = dir.join("out");
    run_into(
        &scenario,
        &out,
        &[
            "--set",
            "simulation.duration=0.01",
            "--set",
            "detection.skin=0.002",
        ],
    );
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["steps"], 1000);
    let p = &summary["provenance"];
    assert_eq!(p["scenario"]["detection"]["skin"], 0.002);
    assert_eq!(p["overrides"][0], "simulation.duration=0.01");
    assert!(std::fs::read_to_string(out.join("energy.csv"))
        .unwrap()
        .contains("detection.skin=0.002"));

    let o = slitflow(&[
        "check",
        &scenario,
        "--set",
        "simulation.engine=core",
        "--set",
        "walls[4].remove_at=0.1",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let printed =
        slitflow::scenario::parse_str(&String::from_utf8(o.stdout).unwrap(), "printed").unwrap();
    assert_eq!(
        printed.simulation.engine,
        slitflow::scenario::EngineKind::Core
    );
    assert_eq!(printed.walls[4].remove_at(), Some(0.1));

    for (set, field) in [
        ("simulation.dt=-1.0", "simulation.dt"),
        ("simulation.sead=3", "simulation.sead"),
        ("walls[9].remove_at=1.0", "walls[9].remove_at"),
        ("simulation.dt", "simulation.dt"),
    ] {
        let o = slitflow(&["check", &scenario, "--set", set]);
        assert_eq!(o.status.code(), Some(2), "{set}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(
            err.contains(field) && err.contains("short.toml"),
            "{set}: {err}"
        );
    }
}

#[test]
fn sweep_runs_every_case_and_tabulates_them() {
    let dir = temp("sweep");
    let cases = dir.join("cases");
    std::fs::create_dir_all(&cases).unwrap();
    let text = slitflow::scenario::COLUMN_COLLAPSE.replace("duration = 1.5", "duration = 0.01");
    std::fs::write(cases.join("one.toml"), &text).unwrap();
    std::fs::write(cases.join("two.toml"), text.replace("seed = 7", "seed = 8")).unwrap();
    let out = dir.join("out");
    let sweep = || {
        slitflow(&[
            "sweep",
            cases.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--jobs",
            "2",
        ])
    };

    // A bad file stops the sweep before anything runs, naming the file and the field.
    std::fs::write(
        cases.join("bad.toml"),
        text.replace("dt = 1e-5", "dt = -1.0"),
    )
    .unwrap();
    let o = sweep();
    assert_eq!(o.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(
        stderr.contains("bad.toml") && stderr.contains("simulation.dt"),
        "{stderr}"
    );
    assert!(!out.join("one").exists());
    std::fs::remove_file(cases.join("bad.toml")).unwrap();

    // A case that goes unstable fails the sweep, and its summary still lands in the table.
    let fast = text.replace("[output]", "[guards]\nmax_speed = 1e-6\n\n[output]");
    std::fs::write(cases.join("unstable.toml"), fast).unwrap();
    let o = sweep();
    assert_eq!(o.status.code(), Some(1), "a failed case fails the sweep");
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(
        stderr.contains("failed:") && stderr.contains("unstable.toml"),
        "{stderr}"
    );
    let log = std::fs::read_to_string(out.join("unstable.log")).unwrap();
    assert!(log.contains("max_speed"), "{log}");
    let table = std::fs::read_to_string(out.join("sweep.csv")).unwrap();
    let lines: Vec<&str> = table.lines().collect();
    assert_eq!(lines.len(), 4, "a header and the three cases:\n{table}");
    assert!(lines[0].starts_with("run,assembly,model,b_over_dmax,stop_reason"));
    assert!(lines[1].contains("one") && lines[1].contains("completed"));
    assert!(lines[2].contains("two") && lines[2].contains("completed"));
    assert!(lines[3].contains("unstable") && lines[3].contains("max_speed"));
    let report = slitflow(&["report", out.to_str().unwrap()]);
    assert!(report.status.success());
    assert!(String::from_utf8_lossy(&report.stdout).contains("not a flume run"));
    let fit = slitflow(&["fit", out.to_str().unwrap()]);
    assert_eq!(fit.status.code(), Some(2), "no flume runs to fit");
}

#[test]
fn sweep_on_a_cluster_emits_job_arrays_runs_tasks_and_reports_status() {
    let dir = temp("slurm");
    let cases = dir.join("cases");
    std::fs::create_dir_all(&cases).unwrap();
    let text = slitflow::scenario::COLUMN_COLLAPSE.replace("duration = 1.5", "duration = 0.01");
    std::fs::write(cases.join("one.toml"), &text).unwrap();
    std::fs::write(cases.join("two.toml"), text.replace("seed = 7", "seed = 8")).unwrap();
    let out = dir.join("cluster");
    let out_s = out.to_str().unwrap();
    let o = slitflow(&[
        "sweep",
        cases.to_str().unwrap(),
        "--out",
        out_s,
        "--emit",
        "slurm",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let script = std::fs::read_to_string(out.join("run.slurm")).unwrap();
    for line in [
        "#SBATCH --array=0-1",
        "#SBATCH --requeue",
        "#SBATCH --signal=B:TERM@300",
        "--task \"$SLURM_ARRAY_TASK_ID\"",
    ] {
        assert!(script.contains(line), "{line} missing from\n{script}");
    }
    assert!(
        !out.join("settle.slurm").exists(),
        "no shared tank to settle"
    );
    let submit = std::fs::read_to_string(out.join("submit.sh")).unwrap();
    assert!(submit.contains("sbatch run.slurm"), "{submit}");
    assert!(!out.join("one").exists(), "emitting runs nothing");

    let status = || {
        let o = slitflow(&["sweep", "--status", out_s]);
        assert!(o.status.success());
        String::from_utf8_lossy(&o.stdout).into_owned()
    };
    let line = |table: &str, case: &str| {
        table
            .lines()
            .find(|l| l.ends_with(&format!("{case}.toml")))
            .unwrap_or_else(|| panic!("{case} missing from\n{table}"))
            .to_owned()
    };
    let before = status();
    assert!(line(&before, "one").starts_with("missing"), "{before}");
    assert!(line(&before, "two").starts_with("missing"), "{before}");

    // Task 1 is the second case (files sorted): it runs, into its folder and log.
    let o = slitflow(&["sweep", "--out", out_s, "--task", "1"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let summary = out.join("two").join("summary.json");
    assert!(summary.exists());
    let log = std::fs::read_to_string(out.join("two.log")).unwrap();
    assert!(log.contains("wrote"), "{log}");
    let after = status();
    assert!(line(&after, "one").starts_with("missing"), "{after}");
    assert!(
        line(&after, "two").starts_with("done (completed)"),
        "{after}"
    );

    // Run again (a requeued or resubmitted task), a done case ends at once.
    let written = std::fs::metadata(&summary).unwrap().modified().unwrap();
    let o = slitflow(&["sweep", "--out", out_s, "--task", "1"]);
    assert!(o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("is done"));
    assert_eq!(
        std::fs::metadata(&summary).unwrap().modified().unwrap(),
        written
    );

    let o = slitflow(&["sweep", "--out", out_s, "--task", "2"]);
    assert_eq!(o.status.code(), Some(2), "no task 2 in a sweep of two");
}
