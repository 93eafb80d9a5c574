//! The recording of a run (`recording.rrd`), read back with rerun's decoder, and the figures
//! of `slitflow plot`: what they show is what the run computed.

use crate::common;

use common::{column, png_size, recording, scenario};
use slitflow::plot::{plot, Columns, SIZE};
use slitflow::run::{run, RunOptions};

#[test]
fn recording_holds_the_frames_scalars_and_geometry_of_the_run() {
    let dir = common::scratch("recording");
    let mut s = scenario(&column(0.6, 0.2));
    s.output.record_interval = 0.01;
    let outcome = run(
        &s,
        "scenarios/column.toml",
        &RunOptions {
            out_dir: Some(dir.to_path_buf()),
            record: true,
            ..RunOptions::default()
        },
    )
    .unwrap();
    let sim = &outcome.simulation;
    let rec = recording::read(&dir.join("recording.rrd"));
    assert_eq!(rec.application_id, "slitflow-box");
    assert_eq!(rec.recording_id, "column seed 11");
    assert!(
        rec.blueprint_messages > 0,
        "the layout comes with the recording"
    );
    // The box's walls are planes, drawn as the polygons where they cut the scene's bounds.
    for path in [
        "/world",
        "/world/walls/planes",
        "/world/particles",
        "/provenance",
    ] {
        assert!(rec.has_static(path), "{path} is logged as static");
    }

    // A frame every 1000 steps of the 20,000, and the final state.
    let frames = rec.frames();
    let steps: Vec<i64> = frames.iter().map(|f| f.0).collect();
    assert_eq!(steps, (0..=20).map(|k| k * 1000).collect::<Vec<_>>());
    let last = &frames.last().unwrap().1;
    let spheres = sim.scenario_spheres();
    assert_eq!(last.len(), spheres.len(), "a point per sphere");
    // In the scenario's numbering, whatever the simulation's own.
    for (p, q) in last.iter().zip(&spheres.position) {
        assert_eq!(
            *p,
            [q.x as f32, q.y as f32, q.z as f32],
            "the last frame is the final state"
        );
    }

    // The gate (wall 0) stands until the first frame after 0.15 s.
    assert!(rec.chunks.contains_key("/world/gate/0/planes"));
    let cleared = rec.rows::<rerun::components::ClearIsRecursive>(
        "/world/gate/0",
        rerun::Clear::descriptor_is_recursive().component,
    );
    assert_eq!(cleared.iter().map(|r| r.0).collect::<Vec<_>>(), [15_000]);

    // Every energy scalar is the CSV's term over E_0, at the CSV's steps.
    let csv = Columns::read(&dir.join("energy.csv")).unwrap();
    let e0 = outcome.summary.e0_j;
    let csv_steps = csv.column("step").unwrap();
    for (term, column) in [
        ("kinetic", "kinetic_j"),
        ("potential", "potential_j"),
        ("damping_pp", "damping_pp_j"),
        ("friction_pc", "friction_pc_j"),
    ] {
        let logged = rec.scalars(&format!("/energy/{term}"));
        let expected: Vec<(i64, f64)> = csv_steps
            .iter()
            .zip(csv.column(column).unwrap())
            .map(|(&n, e)| (n as i64, e / e0))
            .collect();
        assert_eq!(logged, expected, "{term}");
    }

    // The figure of the run: its energy evolution, as PNG and SVG.
    let figures = plot(&[dir.to_path_buf()], &dir.join("plots")).unwrap();
    assert_eq!(figures.len(), 2, "{figures:?}");
    let png = figures
        .iter()
        .find(|f| f.extension().unwrap() == "png")
        .unwrap();
    assert_eq!(png_size(png), SIZE);
    let svg = std::fs::read_to_string(
        figures
            .iter()
            .find(|f| f.extension().unwrap() == "svg")
            .unwrap(),
    )
    .unwrap();
    assert!(svg.contains("<svg") && svg.contains("E_k kinetic") && svg.contains("energy / E_0"));
}

#[test]
fn a_run_without_record_writes_no_recording() {
    let dir = common::scratch("no-recording");
    let mut s = scenario(&column(0.31, 0.001));
    s.output.record_interval = 1e-4;
    common::run_into(&s, &dir);
    assert!(dir.join("summary.json").is_file());
    assert!(!dir.join("recording.rrd").exists());
}
