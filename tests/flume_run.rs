//! End to end on the quick flume (scenarios/quick/a1-b3.toml): one settled tank released
//! against a closed dam taller than the flow, past no dam, and through slits; and the two
//! engines released from it agree in their statistics (`tolerances-flume.toml`).
//!
//! Regression pinned here: a grain bouncing off a closed dam touches it for under one
//! measurement interval, so the front's arrival is read within `arrival_gap` of the face.

use crate::common;

use slitflow::checkpoint::Checkpoint;
use slitflow::compare::{compare, Row, ToleranceKind, Tolerances, FLUME_TOLERANCES};
use slitflow::plot::{plot, Columns, SIZE};
use slitflow::run::{self, RunOptions};
use slitflow::scenario::{self, EngineKind, Scenario};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, OnceLock};

const QUICK: &str = include_str!("../scenarios/quick/a1-b3.toml");

/// The quick case with `overrides`, released for 2 s ([t] = 7.3): past the impact and the
/// pile-up, most of the way to rest.
fn quick(overrides: &[&str]) -> Scenario {
    let mut all = vec!["simulation.duration=2.0"];
    all.extend_from_slice(overrides);
    let all: Vec<String> = all.iter().map(|s| s.to_string()).collect();
    let text = scenario::with_overrides(QUICK, "quick", &all).unwrap();
    scenario::parse_str(&text, "quick").unwrap()
}

/// The release of `s` from the settled `tank` (settled now when `None`), writing its files
/// and its recording into `out` when given.
fn release(s: &Scenario, tank: Option<&Path>, out: Option<&Path>) -> slitflow::output::Summary {
    let mut s = s.clone();
    s.assembly.as_mut().unwrap().settled = tank.map(|t| t.display().to_string());
    let options = RunOptions {
        base_dir: ".".into(),
        out_dir: out.map(Path::to_path_buf),
        record: out.is_some(),
        ..RunOptions::default()
    };
    run::run(&s, "quick", &options).unwrap().summary
}

/// The mass fraction upstream of the dam's face at the end of the run of `scenario` (summary
/// `summary`, files in `out`), asserting that every such grain still moves faster than 0.1 m/s.
fn moving_upstream_of_the_section(
    scenario: &Scenario,
    summary: &slitflow::output::Summary,
    out: &Path,
) -> f64 {
    let flume = slitflow::flume::Flume::new(&scenario.flume_spec().unwrap());
    let face = summary.flume.as_ref().unwrap().dam.as_ref().unwrap().face_s;
    let text = std::fs::read_to_string(out.join("bodies.csv")).unwrap();
    let mut rows = text.lines().filter(|l| !l.starts_with('#'));
    let header: Vec<&str> = rows.next().unwrap().split(',').collect();
    let column = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let (x, v, m) = (column("x_m"), column("vx_m_s"), column("mass_kg"));
    let (mut upstream, mut total) = (0.0, 0.0);
    for row in rows {
        let f: Vec<f64> = row.split(',').map(|c| c.parse().unwrap()).collect();
        let vec = |i: usize| slitflow::math::Vec3::new(f[i], f[i + 1], f[i + 2]);
        total += f[m];
        if flume.locate(&vec(x)).s < face {
            let speed = vec(v).norm();
            assert!(speed > 0.1, "body {} stopped upstream: {speed} m/s", f[0]);
            upstream += f[m];
        }
    }
    upstream / total
}

/// A folder of this test process.
fn folder(name: &str) -> common::Scratch {
    common::scratch(&format!("flume-{name}"))
}

/// The quick case's tank, settled once for every test of this file.
///
/// Regression pinned here: the file gives back the bodies to the bit (serde_json parses
/// floats exactly only with `float_roundtrip`; without it a run that settled its tank and a
/// run that read it differed in the last digit, and so in everything after).
fn tank() -> &'static Path {
    static TANK: OnceLock<(common::Scratch, PathBuf)> = OnceLock::new();
    &TANK
        .get_or_init(|| {
            let dir = folder("tank");
            let tank = dir.join("tank.json");
            let s = quick(&[]);
            let settled = run::settle(&s, "quick", &RunOptions::default()).unwrap();
            assert_eq!(settled.bodies.len(), 1000);
            settled.write(&tank).unwrap();
            let read = slitflow::assembly::SettledTank::read(&tank, &s).unwrap();
            assert_eq!(
                read.bodies, settled.bodies,
                "the settled tank round-trips to the bit"
            );
            (dir, tank)
        })
        .1
}

#[test]
fn settled_tank_is_reused_and_trapping_follows_the_dam() {
    let dir = folder("dams");
    let tank = tank();

    let closed_out = dir.join("closed");
    let closed = release(
        &quick(&["flume.dam.b_over_dmax=0.0", "flume.dam.height=1.0"]),
        Some(tank),
        Some(&closed_out),
    );
    // Without a dam, on a smooth bed steeper than its friction angle (tan 10 deg), no grain
    // can stop above the measuring section. (Roughness spheres even of 1 mm radius hold a
    // 20 mm grain on 30 deg: the contact normal leans 35 deg from the bed's.)
    let open_scenario = quick(&[
        "flume.dam.built=false",
        "flume.downstream.angle_deg=20.0",
        "flume.roughness.flume_radius=0.0",
    ]);
    let open_out = dir.join("open");
    let open = release(&open_scenario, None, Some(&open_out));
    let out = dir.join("slits");
    let slits = release(
        &quick(&["flume.dam.b_over_dmax=3.0"]),
        Some(tank),
        Some(&out),
    );
    for (name, s) in [("closed", &closed), ("no dam", &open), ("slits", &slits)] {
        let f = s.flume.as_ref().unwrap();
        let t = f.trapping.unwrap();
        eprintln!(
            "{name}: stop {} T {:.4} through {:.4} over {:.4} closure {:.2e} front {:?}",
            s.stop_reason,
            t.trapping_efficiency,
            t.passed_through_slits,
            t.overtopped,
            s.energy.max_abs_closure_error,
            f.front
        );
        assert!(
            s.energy.max_abs_closure_error < 0.01,
            "{name}: energy closure {}",
            s.energy.max_abs_closure_error
        );
        assert!(
            (t.trapping_efficiency + t.passed_through_slits + t.overtopped - 1.0).abs() < 1e-12
        );
        assert!(f.front.is_some(), "{name}: the front reached the dam");
    }
    let t = |s: &slitflow::output::Summary| s.flume.as_ref().unwrap().trapping.unwrap();
    assert_eq!(
        t(&closed).trapping_efficiency,
        1.0,
        "a closed dam taller than the flow keeps all"
    );
    // The run ends at its duration, not at rest: a grain may still be on its way. Since the
    // tank is numbered along the curve, one is in the air 0.7 m above the bed, upstream of
    // the section, at the end: at t = 0.74 s and 0.76 s, where the flow meets the plain, two
    // fast grains struck it in turn and it flew back up the slope at 6.3 m/s (the energy
    // came from the flow: `no_contact_alone_adds_energy_in_a_release`). None has stopped
    // there, and the upstream mass is that of the grains still moving.
    let upstream = moving_upstream_of_the_section(&open_scenario, &open, &open_out);
    assert!(
        (t(&open).trapping_efficiency - upstream).abs() < 1e-12,
        "without a dam every grain passes or is still moving: T {} against {upstream}",
        t(&open).trapping_efficiency
    );
    assert!(upstream < 0.01, "{upstream} of the mass upstream");
    let ts = t(&slits);
    assert!(
        ts.trapping_efficiency > 0.05 && ts.trapping_efficiency < 0.95,
        "slits keep part: {ts:?}"
    );
    assert!(ts.passed_through_slits > 0.0);
    let c = closed.flume.as_ref().unwrap();
    assert!(c.dam_force_peak_n.unwrap() > 0.0);
    // The dam acts only on what reaches it: up to the front's passage at the gauge's upstream
    // end (0.15 m before the face) the two releases are the same to the bit. Not up to the
    // front's arrival: grains ahead of the front (the front is the leading 0.5 % of the
    // mass) reach the dam first, pass the slits or bounce off the closed wall, and the two
    // flows part there. Measured over four numberings of the same tank
    // (`detection.renumber_interval` 0.03-0.06 s): they parted with the front 0.05-0.11 m
    // from the face, and the arrivals at the two dams differed by 0 to 0.059 in [t].
    let gauge_start = c.front_method.gauge_window_s_m.0;
    let front_rows = |out: &Path| {
        let f = Columns::read(&out.join("front.csv")).unwrap();
        let (t, s) = (f.column("t_star").unwrap(), f.column("front_s_m").unwrap());
        let at_gauge = s.iter().position(|&s| s >= gauge_start).unwrap();
        (t[at_gauge], s[..=at_gauge].to_vec())
    };
    let ((tg, closed_front), (tg_slits, slits_front)) = (front_rows(&closed_out), front_rows(&out));
    assert_eq!(
        (tg, &closed_front),
        (tg_slits, &slits_front),
        "the front reaches the gauge at s = {gauge_start} m at the same [t] along the same path"
    );
    for s in [&closed, &slits] {
        let arrival = s.flume.as_ref().unwrap().front.unwrap().arrival_t_star;
        assert!(
            arrival > tg,
            "the front reaches the dam at [t] = {arrival}, after the gauge at {tg}"
        );
    }
    files_of_a_flume_run(&out, &slits);
    recording_of_a_flume_run(&out);
}

/// The recording of the slit case holds the dam, the roughness and the flume's scalars as
/// its CSV files have them, on the [t] timeline too; its figures are drawn.
fn recording_of_a_flume_run(out: &Path) {
    let rec = common::recording::read(&out.join("recording.rrd"));
    assert_eq!(rec.application_id, "slitflow-flume");
    for path in ["/world/dam", "/world/roughness", "/world/walls", "/legend"] {
        assert!(rec.chunks.contains_key(path), "{path} is recorded");
    }
    let front = Columns::read(&out.join("front.csv")).unwrap();
    let trapping: Vec<f64> = rec
        .scalars("/flume/trapping_efficiency")
        .iter()
        .map(|r| r.1)
        .collect();
    assert_eq!(trapping, front.column("trapping_efficiency").unwrap());
    let force = Columns::read(&out.join("dam_force.csv")).unwrap();
    for post in 0..3 {
        let logged: Vec<f64> = rec
            .scalars(&format!("/dam/post_{post}_n"))
            .iter()
            .map(|r| r.1)
            .collect();
        assert_eq!(logged, force.column(&format!("post_{post}_n")).unwrap());
    }
    let t_star = rec.chunks["/world/particles"]
        .iter()
        .any(|c| c.timelines().contains_key(&"t_star".into()));
    assert!(t_star, "frames carry [t]");

    let figures = plot(&[out.to_path_buf()], &out.join("plots")).unwrap();
    let names: Vec<String> = figures
        .iter()
        .map(|f| f.file_name().unwrap().to_string_lossy().into_owned())
        .collect();
    for name in [
        "slits-energy.png",
        "slits-front.svg",
        "slits-dam-force.png",
        "trapping.png",
    ] {
        assert!(names.iter().any(|n| n == name), "{name} among {names:?}");
    }
    for png in figures.iter().filter(|f| f.extension().unwrap() == "png") {
        assert_eq!(common::png_size(png), SIZE, "{}", png.display());
    }
}

/// The files of the slit case: provenance at the head of every CSV, the time series of the
/// front and the dam force, [t] beside seconds, portions in the final state, and the report.
fn files_of_a_flume_run(out: &Path, summary: &slitflow::output::Summary) {
    let f = summary.flume.as_ref().unwrap();
    for name in ["energy.csv", "front.csv", "dam_force.csv", "bodies.csv"] {
        let text = std::fs::read_to_string(out.join(name)).unwrap();
        assert!(
            text.starts_with("# slitflow "),
            "{name} carries the provenance"
        );
        let header = text.lines().find(|l| !l.starts_with('#')).unwrap();
        let rows = text.lines().filter(|l| !l.starts_with('#')).count() - 1;
        match name {
            "energy.csv" => assert!(header.ends_with(",t_star")),
            "front.csv" | "dam_force.csv" => {
                assert!(header.starts_with("time_s,t_star"));
                // One row every millisecond of the 2 s release, and the final state.
                assert!(rows >= 2000, "{name}: {rows} rows");
            }
            _ => {
                assert!(header.ends_with(",portion"));
                let mut count = [0; 6];
                for l in text.lines().filter(|l| !l.starts_with('#')).skip(1) {
                    count[l.rsplit(',').next().unwrap().parse::<usize>().unwrap()] += 1;
                }
                assert_eq!(
                    count,
                    [0, 200, 200, 200, 200, 200],
                    "five portions of equal count"
                );
            }
        }
    }
    let force = std::fs::read_to_string(out.join("dam_force.csv")).unwrap();
    let peak = force
        .lines()
        .filter(|l| !l.starts_with('#'))
        .skip(1)
        .map(|l| l.rsplit(',').next().unwrap().parse::<f64>().unwrap())
        .fold(0.0, f64::max);
    assert_eq!(
        Some(peak),
        f.dam_force_peak_n,
        "the summary's peak is the series' peak"
    );
    assert_eq!(f.post_force_peak_n.len(), 3);
    let passed = f.portions_passed.as_ref().unwrap();
    assert!(
        passed[0] > passed[4],
        "the front portion passes more than the tail: {passed:?}"
    );
    let rows = slitflow::study::table::read_runs(&[out.to_path_buf()]).unwrap();
    let report = slitflow::study::report::report(&rows);
    assert!(
        report.contains("front velocity at the dam") && report.contains("trapping efficiency"),
        "{report}"
    );
}

/// A release stopped by a signal (the flag its handler raises) just after a checkpoint at
/// 0.7 s, past the cut into portions ([t] = 1.4) and before the front reaches the dam, then
/// resumed from that checkpoint, measures what the release that never stopped measures, to
/// the bit: the front, its arrival and the gauge, the crossings, the force on the posts, the
/// portions and the energy.
#[test]
fn a_release_stopped_and_resumed_measures_the_same() {
    let mut s = quick(&["simulation.duration=1.5", "output.checkpoint_interval=0.7"]);
    s.assembly.as_mut().unwrap().settled = Some(tank().display().to_string());
    let options = |out: &Path| RunOptions {
        base_dir: ".".into(),
        out_dir: Some(out.to_path_buf()),
        ..RunOptions::default()
    };
    let full = folder("unstopped");
    run::run(&s, "quick", &options(&full)).unwrap();

    let part = folder("stopped");
    let stop = Arc::new(AtomicUsize::new(0));
    let raise = {
        let (stop, first) = (stop.clone(), part.join("checkpoint-a.bin"));
        std::thread::spawn(move || {
            while !first.exists() {
                std::thread::sleep(std::time::Duration::from_millis(2));
            }
            stop.store(2, Ordering::Relaxed);
        })
    };
    let stopped = run::run(
        &s,
        "quick",
        &RunOptions {
            stop: Some(stop),
            ..options(&part)
        },
    );
    raise.join().unwrap();
    assert!(
        matches!(
            stopped,
            Err(slitflow::error::Error::Interrupted { signal: 2, .. })
        ),
        "stopped by the flag"
    );
    let (checkpoint, _) = Checkpoint::newest(&part).unwrap().unwrap();
    let monitor = checkpoint.monitor.as_ref().unwrap();
    assert!(
        monitor.portions().is_some(),
        "the portions are cut before the checkpoint"
    );
    let resumed = run::run(
        &s,
        "quick",
        &RunOptions {
            resume: Some(checkpoint),
            ..options(&part)
        },
    )
    .unwrap();
    assert!(
        resumed.summary.flume.as_ref().unwrap().front.is_some(),
        "the front arrives after it"
    );
    assert_eq!(
        common::summary_without_wall_clock(&part),
        common::summary_without_wall_clock(&full)
    );
    for f in ["bodies.csv", "energy.csv", "front.csv", "dam_force.csv"] {
        assert!(
            std::fs::read(part.join(f)).unwrap() == std::fs::read(full.join(f)).unwrap(),
            "{f} differs from the unstopped release's"
        );
    }
}

/// The two engines released from one tank agree in their statistics: the means of three
/// releases each (renumbered every 0.02, 0.05 and 0.1 s: the same flow to the roundings,
/// then three members of its chaotic ensemble) differ by less than the limits of
/// `tolerances-flume.toml`, which are for two single runs, over sqrt(3).
#[test]
fn quick_flume_statistics_agree_between_engines() {
    let dir = folder("engines");
    let table = Tolerances::parse(FLUME_TOLERANCES, "tolerances-flume.toml").unwrap();
    let intervals = [0.02, 0.05, 0.1];
    let runs: Vec<Vec<Row>> = intervals
        .iter()
        .map(|&interval| {
            let mut s = quick(&[]);
            s.detection.renumber_interval = interval;
            let (a, b) = (
                dir.join(format!("rapier-{interval}")),
                dir.join(format!("core-{interval}")),
            );
            release(&s, Some(tank()), Some(&a));
            s.simulation.engine = EngineKind::Core;
            release(&s, Some(tank()), Some(&b));
            compare(&a, &b, &table).unwrap()
        })
        .collect();
    let names = |rows: &[Row]| rows.iter().map(|r| r.quantity.clone()).collect::<Vec<_>>();
    assert!(runs.iter().all(|rows| names(rows) == names(&runs[0])));
    assert!(runs[0].iter().any(|r| r.quantity == "trapping_efficiency"));
    let n = intervals.len() as f64;
    for (k, r) in runs[0].iter().enumerate() {
        let mean = |side: fn(&Row) -> f64| runs.iter().map(|rows| side(&rows[k])).sum::<f64>() / n;
        let (rapier, core) = (mean(|r| r.a), mean(|r| r.b));
        let limit = r.tolerance.tolerance / n.sqrt();
        let scale = match r.tolerance.kind {
            ToleranceKind::Absolute => 1.0,
            ToleranceKind::Relative => rapier.abs().max(core.abs()),
        };
        assert!(
            (rapier - core).abs() <= limit * scale,
            "{}: mean {rapier} (Rapier) against {core} (core), limit {limit}",
            r.quantity
        );
    }
}

/// The grid (the custom core's search) and parry's tree (the Rapier engine's) propose the
/// same candidates in a running flume, and the grid, searched on all threads, the same pairs
/// in the same order on one thread and on two.
#[test]
fn both_searches_find_the_same_candidates_in_a_running_flume_on_any_thread_count() {
    let s = quick(&[]);
    let tank = slitflow::assembly::SettledTank::read(tank(), &s).unwrap();
    let l = run::layout(&s, Some(&tank)).unwrap();
    let mut sim = slitflow::simulation::Simulation::with_layout(&s, l.templates, l.walls);
    for _ in 0..40_000 {
        sim.advance().unwrap();
    }
    let present: Vec<bool> = sim.walls.iter().map(|w| w.is_present(sim.time())).collect();
    let skin = s.detection.skin;
    let sorted = |mut c: slitflow::detection::Candidates| {
        c.sphere_pairs.sort_unstable();
        c.wall_pairs.sort_unstable();
        c
    };
    let scope = slitflow::detection::Scope::All;
    let bvh = sorted(slitflow::detection::BvhSearch::default().find(
        &sim.spheres,
        &sim.walls,
        &present,
        skin,
        scope,
    ));
    let grid_on = |threads| {
        slitflow::parallel::with_threads(threads, || {
            slitflow::detection::GridSearch::default().find(
                &sim.spheres,
                &sim.walls,
                &present,
                skin,
                scope,
            )
        })
        .unwrap()
    };
    let (one, two) = (grid_on(1), grid_on(2));
    assert_eq!(one.sphere_pairs, two.sphere_pairs, "grid, 1 and 2 threads");
    assert_eq!(one.wall_pairs, two.wall_pairs, "grid, 1 and 2 threads");
    let grid = sorted(two);
    assert!(
        bvh.wall_pairs.len() > 300,
        "{} sphere-wall candidates",
        bvh.wall_pairs.len()
    );
    assert_eq!(bvh.sphere_pairs, grid.sphere_pairs);
    assert_eq!(bvh.wall_pairs, grid.wall_pairs);
}

/// `slitflow bench --scenario` on a flume times its release from the settled tank, as `run`
/// starts it: after the timed steps (with or without an untimed lead) its contacts and
/// candidates are the run's after as many steps.
///
/// Regression pinned here: it timed the pour into the tank instead (a loose column behind
/// the closed gate, with a handful of contacts), not the state the paper's cases run in.
#[test]
fn bench_of_a_flume_times_the_release_of_its_settled_tank() {
    let s = quick(&[]);
    let steps = 300;
    let duration = steps as f64 * s.simulation.dt;
    let ran = release(
        &quick(&[&format!("simulation.duration={duration}")]),
        Some(tank()),
        None,
    );
    assert_eq!(ran.steps, steps);
    assert!(ran.contacts > 1000, "{} contacts", ran.contacts);
    let mut s = s;
    s.assembly.as_mut().unwrap().settled = Some(tank().display().to_string());
    for (timed, after) in [(steps, None), (steps / 3, Some(duration * 2.0 / 3.0))] {
        let b = slitflow::bench::run(&s, "quick", Path::new("."), timed, after).unwrap();
        assert_eq!((b.settle_steps, b.steps), (steps - timed, timed));
        assert_eq!(
            (b.contacts, b.candidates),
            (ran.contacts, ran.candidate_pairs),
            "bench after {after:?} s"
        );
    }
    s.assembly.as_mut().unwrap().settled = Some("no/such/tank.json".into());
    let e = slitflow::bench::run(&s, "quick", Path::new("."), 10, None).unwrap_err();
    assert!(
        e.to_string()
            .contains("assembly.settled: ./no/such/tank.json does not exist"),
        "{e}"
    );
}

#[test]
fn every_touching_pair_is_a_candidate_at_every_step() {
    let s = quick(&[]);
    let tank = slitflow::assembly::SettledTank::read(tank(), &s).unwrap();
    for engine in [EngineKind::Rapier, EngineKind::Core] {
        let mut s = s.clone();
        s.simulation.engine = engine;
        let l = run::layout(&s, Some(&tank)).unwrap();
        let mut sim = slitflow::simulation::Simulation::with_layout(&s, l.templates, l.walls);
        for step in 0..60_000 {
            sim.evaluate();
            if step % 10 == 0 {
                let present: Vec<bool> =
                    sim.walls.iter().map(|w| w.is_present(sim.time())).collect();
                let touching = slitflow::detection::GridSearch::default().find(
                    &sim.spheres,
                    &sim.walls,
                    &present,
                    0.0,
                    slitflow::detection::Scope::All,
                );
                for p in &touching.sphere_pairs {
                    assert!(
                        sim.sphere_contacts.pairs.binary_search(p).is_ok(),
                        "{engine:?} step {step}: pair {p:?} touches but is no candidate"
                    );
                }
                for p in &touching.wall_pairs {
                    assert!(sim.wall_contacts.pairs.binary_search(p).is_ok(), "{engine:?} step {step}: sphere-wall {p:?} touches but is no candidate ({:?})", sim.walls[p.1 as usize].shape);
                }
            }
            sim.advance().unwrap();
        }
    }
}

/// Regression pinned here: at the end of the no-dam release one grain was in the air 0.7 m
/// above the bed with more energy than any grain had at the start (seen after fac9bb0). It
/// had it from the flow, through collisions of many grains at once: over that whole release
/// (2 s) this audit found 128,531 contacts of two grains alone and 66,147 of a grain with
/// walls alone, and none of them gained energy. A contact of two grains that touch nothing
/// else, or of a grain that touches only walls, can only lose energy (REFERENCE.md section 1:
/// the spring stores it, the dashpot and friction take it away).
#[test]
fn no_contact_alone_adds_energy_in_a_release() {
    let s = quick(&[]);
    let tank = slitflow::assembly::SettledTank::read(tank(), &s).unwrap();
    let l = run::layout(&s, Some(&tank)).unwrap();
    let mut sim = slitflow::simulation::Simulation::with_layout(&s, l.templates, l.walls);
    let mut audit = Audit::new(&mut sim);
    for _ in 0..100_000 {
        sim.advance().unwrap();
        audit.observe(&mut sim);
    }
    eprintln!(
        "walls alone {:?}, pairs alone {:?}",
        audit.walls, audit.pairs
    );
    for (name, (count, gain)) in [("walls", audit.walls), ("pairs", audit.pairs)] {
        assert!(count > 10_000, "{count} contacts of {name} alone");
        assert!(
            gain < 1e-9,
            "a contact of {name} alone gained {gain:.3e} of its energy"
        );
    }
}

/// What a body is in, for [`Audit`].
#[derive(Debug, Clone, Copy, PartialEq)]
enum Episode {
    /// Touching nothing.
    Free,
    /// Touching walls only, since a step before which its energy was the value, J.
    Walls(f64),
    /// Touching only the body given, which touches only it, since a step before which the
    /// pair's energy was the value, J.
    Pair(usize, f64),
    /// Anything else, until it touches nothing again.
    Crowd,
}

/// The energy of each contact of a body with walls alone, or of two bodies alone, from the
/// step before it began to the step after it ended: counts of those contacts and the largest
/// gain over the energy before. Bodies are followed in the scenario's numbering (the
/// simulation renumbers its own).
struct Audit {
    episode: Vec<Episode>,
    energy: Vec<f64>,
    walls: (usize, f64),
    pairs: (usize, f64),
}

impl Audit {
    fn new(sim: &mut slitflow::simulation::Simulation) -> Self {
        Self {
            episode: vec![Episode::Free; sim.bodies.len()],
            energy: Self::energies(sim),
            walls: (0, f64::NEG_INFINITY),
            pairs: (0, f64::NEG_INFINITY),
        }
    }

    /// Each body's kinetic energy (at the instant of the positions) and m g z, J, in the
    /// scenario's numbering.
    fn energies(sim: &mut slitflow::simulation::Simulation) -> Vec<f64> {
        sim.evaluate();
        let b = &sim.bodies;
        let own: Vec<f64> = (0..b.len())
            .map(|i| {
                b.kinetic_energy_of(i, &sim.gravity, sim.dt)
                    - b.mass[i] * sim.gravity.dot(&b.position[i])
            })
            .collect();
        sim.numbering().in_scenario_order(&own)
    }

    fn observe(&mut self, sim: &mut slitflow::simulation::Simulation) {
        let now = Self::energies(sim);
        let (sp, t) = (&sim.spheres, sim.time());
        let body = |s: usize| sim.numbering().scenario_body(sp.body[s] as usize);
        // For each body: how many bodies it touches, and one of them.
        let mut bodies = vec![(0, 0); now.len()];
        let mut walls = vec![false; now.len()];
        for &(a, b) in &sim.sphere_contacts.pairs {
            let (a, b) = (a as usize, b as usize);
            if (sp.position[a] - sp.position[b]).norm() < sp.radius[a] + sp.radius[b] {
                let (a, b) = (body(a), body(b));
                bodies[a] = (bodies[a].0 + 1, b);
                bodies[b] = (bodies[b].0 + 1, a);
            }
        }
        for &(a, w) in &sim.wall_contacts.pairs {
            let (a, wall) = (a as usize, &sim.walls[w as usize]);
            if wall.is_present(t) && wall.contact(&sp.position[a], sp.radius[a]).is_some() {
                walls[body(a)] = true;
            }
        }
        let alone_with = |i: usize| (!walls[i] && bodies[i].0 == 1).then_some(bodies[i].1);
        let free = |i: usize| bodies[i].0 == 0 && !walls[i];
        let gain = |tally: &mut (usize, f64), before: f64, after: f64| {
            tally.0 += 1;
            tally.1 = tally.1.max((after - before) / before.abs());
        };
        for i in 0..now.len() {
            let before = self.episode[i];
            self.episode[i] = match (bodies[i].0 == 0, walls[i], alone_with(i)) {
                (true, false, _) => {
                    match before {
                        Episode::Walls(e) => gain(&mut self.walls, e, now[i]),
                        Episode::Pair(j, e) if j > i && free(j) => {
                            gain(&mut self.pairs, e, now[i] + now[j])
                        }
                        _ => {}
                    }
                    Episode::Free
                }
                (true, true, _) => match before {
                    Episode::Free => Episode::Walls(self.energy[i]),
                    Episode::Walls(_) => before,
                    _ => Episode::Crowd,
                },
                (false, _, Some(j)) if alone_with(j) == Some(i) => {
                    match (before, self.episode[j]) {
                        (Episode::Free, Episode::Free) => {
                            Episode::Pair(j, self.energy[i] + self.energy[j])
                        }
                        (Episode::Free, Episode::Pair(k, e)) if k == i => Episode::Pair(j, e),
                        (Episode::Pair(k, _), _) if k == j => before,
                        _ => Episode::Crowd,
                    }
                }
                _ => Episode::Crowd,
            };
        }
        self.energy = now;
    }
}
