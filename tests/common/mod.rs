//! Shared helpers of the integration tests.

use slitflow::scenario::{parse_str, Scenario};
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// A fresh, empty folder for one test's files: `slitflow-<name>-<pid>` in the system's
/// temporary folder, emptied first if an earlier run left it. Every test runs in one process
/// (`tests/main.rs`), so only the name tells two tests' folders apart: a name asked for twice
/// panics. The folder goes when the [`Scratch`] does, unless the test is failing: then it is
/// kept, and named, for a look at what the test left. One held in a static (what several
/// tests of a file share) is never dropped and stays.
pub fn scratch(name: &str) -> Scratch {
    static TAKEN: Mutex<BTreeSet<String>> = Mutex::new(BTreeSet::new());
    let fresh = TAKEN.lock().unwrap().insert(name.to_string());
    assert!(fresh, "the scratch folder {name} is taken by another test");
    let dir = std::env::temp_dir().join(format!("slitflow-{name}-{}", std::process::id()));
    std::fs::remove_dir_all(&dir).ok();
    std::fs::create_dir_all(&dir).unwrap();
    Scratch(dir)
}

/// A test's scratch folder ([`scratch`]), removed when dropped by a test that passes.
#[derive(Debug, PartialEq)]
pub struct Scratch(PathBuf);

impl std::ops::Deref for Scratch {
    type Target = Path;

    fn deref(&self) -> &Path {
        &self.0
    }
}

impl AsRef<std::ffi::OsStr> for Scratch {
    fn as_ref(&self) -> &std::ffi::OsStr {
        self.0.as_os_str()
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        if std::thread::panicking() {
            eprintln!("kept the failing test's folder {}", self.0.display());
        } else {
            std::fs::remove_dir_all(&self.0).ok();
        }
    }
}

/// Materials of the paper (Table 1) and a pair table: `grain` against itself with friction
/// `mu_pp` and damping `beta`, against `wall` with `mu_pw` and the same damping.
pub fn paper_materials(mu_pp: f64, mu_pw: f64, beta: f64) -> String {
    format!(
        r#"
[[materials]]
name = "grain"
youngs_modulus = 1e8
poisson_ratio = 0.25
density = 2650

[[materials]]
name = "wall"
youngs_modulus = 1e8
poisson_ratio = 0.25
density = 2650

[[interactions]]
materials = ["grain", "grain"]
friction = {mu_pp}
damping = {beta}

[[interactions]]
materials = ["grain", "wall"]
friction = {mu_pw}
damping = {beta}
"#
    )
}

/// A `[[walls]]` plane through `point` with `normal` into the domain, made of `wall`.
pub fn plane(point: [f64; 3], normal: [f64; 3]) -> String {
    format!(
        "\n[[walls]]\nshape = \"plane\"\npoint = {point:?}\nnormal = {normal:?}\nmaterial = \"wall\"\n"
    )
}

/// Planes bounding the box [0, size] (open at the top), made of `wall`.
pub fn box_walls(size: [f64; 3]) -> String {
    let [x, y, _] = size;
    [
        plane([0.0, 0.0, 0.0], [0.0, 0.0, 1.0]),
        plane([0.0, 0.0, 0.0], [1.0, 0.0, 0.0]),
        plane([x, 0.0, 0.0], [-1.0, 0.0, 0.0]),
        plane([0.0, 0.0, 0.0], [0.0, 1.0, 0.0]),
        plane([0.0, y, 0.0], [0.0, -1.0, 0.0]),
    ]
    .concat()
}

/// The `.toml` files under `dir`, recursively, sorted.
pub fn toml_files(dir: &std::path::Path) -> Vec<std::path::PathBuf> {
    let mut files = Vec::new();
    let mut dirs = vec![dir.to_path_buf()];
    while let Some(d) = dirs.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                dirs.push(p);
            } else if p.extension().is_some_and(|x| x == "toml") {
                files.push(p);
            }
        }
    }
    files.sort();
    files
}

/// A scenario of one body (`body`, a `[[bodies]]` entry's fields) without gravity or walls,
/// with the paper's materials.
pub fn single_body(body: &str) -> Scenario {
    scenario(&format!(
        "[simulation]\ndt = 1e-5\nduration = 0.1\ngravity = [0.0, 0.0, 0.0]\n{}\n[[bodies]]\n{body}\nmaterial = \"grain\"\n",
        paper_materials(0.577, 0.0, 0.01)
    ))
}

/// 2000 bodies on a lattice 0.31 m x 0.31 m x 0.62 m in the box [0, `length`] x [0, 0.31],
/// held by a gate at x = 0.31 m that goes at 0.15 s (none when `length` is 0.31 m), run for
/// `duration` s.
pub fn column(length: f64, duration: f64) -> String {
    let gate = if length > 0.31 {
        "[[walls]]\nshape = \"plane\"\npoint = [0.31, 0.0, 0.0]\nnormal = [-1.0, 0.0, 0.0]\n\
         material = \"wall\"\nremove_at = 0.15\n"
    } else {
        ""
    };
    format!(
        r#"
[simulation]
dt = 1e-5
duration = {duration}
seed = 11

[output]
interval = 0.005

[[lattices]]
origin = [0.0155, 0.0155, 0.0155]
count = [10, 10, 20]
spacing = 0.031
diameter = [0.02, 0.03]
jitter = [0.0004, 0.0004, 0.0]
alphas = [1.0, 1.5]
material = "grain"
{gate}{walls}{materials}"#,
        walls = box_walls([length, 0.31, 1.0]),
        materials = paper_materials(0.577, 0.577, 0.01)
    )
}

/// Parses a scenario written in a test, failing the test with the error.
pub fn scenario(text: &str) -> Scenario {
    parse_str(text, "<test>").unwrap_or_else(|e| panic!("test scenario is invalid: {e}"))
}

/// Relative difference |a - b| / |b|.
pub fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

pub mod recording;

/// Width and height of a PNG file, px, from its header.
pub fn png_size(path: &std::path::Path) -> (u32, u32) {
    let bytes = std::fs::read(path).unwrap();
    assert_eq!(&bytes[1..4], b"PNG", "{} is a PNG file", path.display());
    let be = |k: usize| u32::from_be_bytes(bytes[k..k + 4].try_into().unwrap());
    (be(16), be(20))
}

/// The `summary.json` of the run in `dir` without its wall-clock fields (`wall_time_s`,
/// `particle_steps_per_second`): what two runs of one scenario must agree on to the bit.
pub fn summary_without_wall_clock(dir: &std::path::Path) -> serde_json::Value {
    let text = std::fs::read_to_string(dir.join("summary.json")).unwrap();
    let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
    let o = v.as_object_mut().unwrap();
    o.remove("wall_time_s");
    o.remove("particle_steps_per_second");
    v
}

/// Runs `s` (named `<test>` in messages) with its files written into `out`.
pub fn run_into(s: &Scenario, out: &std::path::Path) -> slitflow::run::RunOutcome {
    let options = slitflow::run::RunOptions {
        out_dir: Some(out.to_path_buf()),
        ..slitflow::run::RunOptions::default()
    };
    slitflow::run::run(s, "<test>", &options).unwrap()
}
