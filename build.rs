//! Records the git revision of the source tree for the provenance of every output.

use std::process::Command;

/// What the binary is built from: the code, the files it embeds, the manifest, the locked
/// dependencies and this script. A change to any of them makes the revision `-dirty` and
/// reruns this script, so that the mark follows edits that git's index has not seen.
const SOURCES: [&str; 8] = [
    "src",
    "scenarios",
    "viz",
    "tolerances.toml",
    "tolerances-flume.toml",
    "Cargo.toml",
    "Cargo.lock",
    "build.rs",
];

fn main() {
    let git = |args: &[&str]| {
        Command::new("git")
            .args(args)
            .output()
            .ok()
            .filter(|o| o.status.success())
            .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_owned())
    };
    let revision = git(&["rev-parse", "HEAD"]).unwrap_or_else(|| "unknown".into());
    let status = [
        &["status", "--porcelain", "--untracked-files=no", "--"][..],
        &SOURCES,
    ]
    .concat();
    let dirty = git(&status).is_some_and(|s| !s.is_empty());
    let suffix = if dirty { "-dirty" } else { "" };
    println!("cargo:rustc-env=SLITFLOW_GIT_REVISION={revision}{suffix}");
    println!(
        "cargo:rustc-env=SLITFLOW_REVISION_SOURCES={}",
        SOURCES.join(" ")
    );
    for path in SOURCES {
        println!("cargo:rerun-if-changed={path}");
    }
    if let Some(dir) = git(&["rev-parse", "--git-dir"]) {
        println!("cargo:rerun-if-changed={dir}/HEAD");
        println!("cargo:rerun-if-changed={dir}/index");
        if let Some(r) = git(&["symbolic-ref", "-q", "HEAD"]) {
            println!("cargo:rerun-if-changed={dir}/{r}");
        }
    }
}
