//! Bad scenario input gives a clear error naming the file, the field path and the reason
//! (engine issue: one test per kind of bad input).

use crate::common;

use slitflow::scenario::{parse_str, ScenarioError, COLUMN_COLLAPSE};

/// The default scenario with `from` replaced by `to`, parsed; it must fail.
fn error(from: &str, to: &str) -> ScenarioError {
    assert!(
        COLUMN_COLLAPSE.contains(from),
        "the default scenario has no `{from}`"
    );
    let text = COLUMN_COLLAPSE.replacen(from, to, 1);
    parse_str(&text, "bad.toml").expect_err("the scenario should be refused")
}

fn assert_error(e: &ScenarioError, field: &str, reason_part: &str) {
    assert_eq!(e.file, "bad.toml");
    assert_eq!(e.field, field, "{e}");
    assert!(
        e.reason.contains(reason_part),
        "reason `{}` lacks `{reason_part}`",
        e.reason
    );
    let shown = e.to_string();
    assert!(
        shown.contains("bad.toml") && shown.contains(field),
        "{shown}"
    );
}

#[test]
fn the_default_scenario_is_valid() {
    parse_str(COLUMN_COLLAPSE, "default").unwrap();
}

#[test]
fn missing_field_is_named() {
    let e = error("dt = 1e-5", "");
    assert_error(&e, "simulation.dt", "missing field");
}

#[test]
fn unknown_field_is_named() {
    let e = error("seed = 7", "seed = 7\nsead = 8");
    assert_error(&e, "simulation.sead", "unknown field");
}

#[test]
fn unknown_field_in_a_wall_is_named() {
    let e = error("remove_at = 0.4", "remove_at = 0.4\ncolour = 3");
    assert!(e.field.starts_with("walls[4]"), "{e}");
    assert!(e.reason.contains("unknown field"), "{e}");
}

#[test]
fn negative_radius_is_refused() {
    let text = format!(
        "{COLUMN_COLLAPSE}\n[[bodies]]\nradius = -0.01\nposition = [1.0, 0.1, 0.1]\nmaterial = \"grain\"\n"
    );
    let e = parse_str(&text, "bad.toml").unwrap_err();
    assert_error(&e, "bodies[0].radius", "must be positive");
}

#[test]
fn zero_time_step_is_refused() {
    assert_error(
        &error("dt = 1e-5", "dt = 0.0"),
        "simulation.dt",
        "must be positive",
    );
}

#[test]
fn negative_time_step_is_refused() {
    assert_error(
        &error("dt = 1e-5", "dt = -1e-5"),
        "simulation.dt",
        "must be positive",
    );
}

#[test]
fn alpha_below_one_is_refused() {
    let e = error("alphas = [1.0, 1.5, 2.0]", "alphas = [1.0, 0.8]");
    assert_error(&e, "lattices[0].alphas[1]", "alpha must lie in [1, 2]");
}

#[test]
fn unknown_material_is_refused() {
    let e = error("material = \"channel\"", "material = \"gravel\"");
    assert_error(&e, "walls[0].material", "unknown material `gravel`");
}

#[test]
fn wrong_type_is_named() {
    let e = error("duration = 1.5", "duration = \"long\"");
    assert_eq!(e.field, "simulation.duration", "{e}");
}

#[test]
fn missing_pair_coefficients_are_refused() {
    let e = error(
        "materials = [\"grain\", \"channel\"]",
        "materials = [\"channel\", \"channel\"]",
    );
    assert_error(
        &e,
        "interactions",
        "no [[interactions]] entry for materials `grain` and `channel`",
    );
}

#[test]
fn a_scenario_without_bodies_is_refused() {
    let e = error("count = [6, 8, 14]", "count = [6, 0, 14]");
    assert_error(&e, "lattices[0].count[1]", "at least 1");
}

#[test]
fn malformed_toml_is_refused_with_the_file_name() {
    let e = parse_str("[simulation\ndt = 1", "bad.toml").unwrap_err();
    assert_eq!(e.file, "bad.toml");
    assert!(e.field.is_empty());
}

/// The quick flume scenario with `from` replaced by `to`, parsed; it must fail.
fn flume_error(from: &str, to: &str) -> ScenarioError {
    let quick = slitflow::scenario::DEFAULT_SCENARIO;
    assert!(quick.contains(from), "the quick flume has no `{from}`");
    parse_str(&quick.replacen(from, to, 1), "bad.toml").expect_err("the scenario should be refused")
}

#[test]
fn the_quick_flume_is_valid() {
    parse_str(slitflow::scenario::DEFAULT_SCENARIO, "quick").unwrap();
}

#[test]
fn dam_spacing_given_twice_is_refused() {
    let e = flume_error("b_over_dmax = 3.0", "b_over_dmax = 3.0\nb = 0.09");
    assert_error(&e, "flume.dam", "exactly one of `b`");
}

#[test]
fn slits_wider_than_the_channel_are_refused() {
    let e = flume_error("b_over_dmax = 3.0", "b_over_dmax = 6.0");
    assert_error(&e, "flume.dam", "no room for three posts");
}

#[test]
fn dam_off_the_flume_is_refused() {
    let e = flume_error("distance = 0.5 ", "distance = 2.0 ");
    assert_error(&e, "flume.dam.distance", "outside the flumes");
}

#[test]
fn tank_longer_than_its_flume_is_refused() {
    let e = flume_error("tank = { length = 0.3,", "tank = { length = 1.3,");
    assert_error(&e, "flume.tank.length", "shorter than the upstream flume");
}

#[test]
fn assembly_that_cannot_fill_the_tank_is_refused() {
    let e = flume_error("count = 1000", "count = 10");
    assert_error(&e, "assembly.count", "cannot fill");
}

#[test]
fn assembly_without_a_flume_is_refused() {
    let text = format!("{COLUMN_COLLAPSE}\n[assembly]\ncount = 10\nmaterial = \"grain\"\n");
    let e = parse_str(&text, "bad.toml").unwrap_err();
    assert_error(&e, "assembly", "poured into a [flume]");
}

#[test]
fn unknown_bed_material_is_refused() {
    let e = flume_error("[flume]\n", "[flume]\nbed_material = \"ice\"\n");
    assert_error(&e, "flume.bed_material", "unknown material `ice`");
}

/// Regression: `scenarios/quick/a1-b7.toml` asked for two slits of 0.21 m in a 0.3 m channel
/// and was refused by `sweep`; every shipped scenario must load.
#[test]
fn every_shipped_scenario_is_valid() {
    let files = common::toml_files(std::path::Path::new("scenarios"));
    assert!(files.len() >= 26, "{files:?}");
    for f in files {
        let text = std::fs::read_to_string(&f).unwrap();
        if let Err(e) = parse_str(&text, &f.display().to_string()) {
            panic!("{e}");
        }
    }
}
