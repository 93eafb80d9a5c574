//! The corpus of broken scenario files in `tests/broken/` (issue 7): each is refused by
//! `slitflow check` and `slitflow run` with exit code 2 and a message naming the file, the
//! field and the reason its header promises (`# expect-field:`, `# expect-reason:`), never
//! a panic. A seeded mutation test then throws thousands of damaged variants of every
//! shipped and broken scenario at the parser: each must parse or be refused, never panic,
//! and one that parses must print back (as `slitflow check` does) to the same scenario.

use crate::common::{scratch, toml_files};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use std::path::Path;
use std::process::Command;

/// The value of the header line `# {key}: value` of `text`.
fn header<'a>(text: &'a str, key: &str) -> Option<&'a str> {
    let prefix = format!("# {key}: ");
    text.lines()
        .take_while(|l| l.starts_with('#'))
        .find_map(|l| l.strip_prefix(prefix.as_str()))
}

#[test]
fn every_broken_file_is_refused_with_its_field_and_reason() {
    let files = toml_files(Path::new("tests/broken"));
    assert!(files.len() >= 25, "the corpus has shrunk: {files:?}");
    let out = scratch("broken");
    for f in &files {
        let text = std::fs::read_to_string(f).unwrap();
        let field = header(&text, "expect-field")
            .unwrap_or_else(|| panic!("{} has no `# expect-field:` line", f.display()));
        let reason = header(&text, "expect-reason").unwrap_or("");
        let name = f.display().to_string();
        for args in [
            vec!["check", name.as_str()],
            vec![
                "run",
                name.as_str(),
                "--out",
                out.to_str().unwrap(),
                "--quiet",
            ],
        ] {
            let o = Command::new(env!("CARGO_BIN_EXE_slitflow"))
                .args(&args)
                .output()
                .unwrap();
            let err = String::from_utf8_lossy(&o.stderr);
            assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
            assert!(!err.contains("panicked"), "{args:?}: {err}");
            assert!(
                err.contains(name.as_str()),
                "{args:?} does not name the file: {err}"
            );
            if !field.is_empty() {
                assert!(
                    err.contains(&format!("field `{field}")),
                    "{args:?} does not name `{field}`: {err}"
                );
            }
            assert!(err.contains(reason), "{args:?} lacks `{reason}`: {err}");
        }
        assert!(
            !out.join("summary.json").exists(),
            "{name}: a refused scenario wrote outputs"
        );
    }
}

/// Values a number or string of a scenario is replaced by.
const ODD_VALUES: &[&str] = &[
    "0",
    "-0.0",
    "-1",
    "1e308",
    "1e400",
    "-1e-320",
    "nan",
    "inf",
    "-inf",
    "0.5",
    "2",
    "4294967296",
    "99999999999999999999",
    "\"x\"",
    "\"\"",
    "[]",
    "[1.0]",
    "{}",
    "true",
    "[nan, 0.0, 0.0]",
    "[0.0, 0.0, 0.0]",
    "[1e9, 1e9, 1e9]",
];

/// Characters dropped into a scenario at random.
const ODD_CHARS: &[char] = &[
    '[', ']', '{', '}', '=', '"', '\'', ',', '.', '#', '\n', '\\', ' ', '0', '-', 'e', 'é',
    '\u{0}', '\u{feff}',
];

/// `text` with one random change: a value replaced by an odd one, a line deleted,
/// duplicated or swapped with another, a character inserted, or the text cut short.
fn mutate(text: &str, rng: &mut Pcg64) -> String {
    let mut lines: Vec<String> = text.lines().map(str::to_owned).collect();
    if lines.is_empty() {
        return "=".into();
    }
    let n = lines.len();
    let k = rng.random_range(0..n);
    match rng.random_range(0..6) {
        0 => {
            if let Some(eq) = lines[k].find('=') {
                let odd = ODD_VALUES[rng.random_range(0..ODD_VALUES.len())];
                lines[k] = format!("{} {odd}", &lines[k][..=eq]);
            }
        }
        1 => {
            lines.remove(k);
        }
        2 => {
            let copy = lines[k].clone();
            lines.insert(k, copy);
        }
        3 => lines.swap(k, rng.random_range(0..n)),
        4 => {
            let line = &mut lines[k];
            let at = line
                .char_indices()
                .map(|(i, _)| i)
                .nth(rng.random_range(0..=line.chars().count()))
                .unwrap_or(line.len());
            line.insert(at, ODD_CHARS[rng.random_range(0..ODD_CHARS.len())]);
        }
        _ => lines.truncate(k),
    }
    lines.join("\n")
}

#[test]
fn damaged_scenarios_are_parsed_or_refused_never_a_panic() {
    let mut files = toml_files(Path::new("scenarios"));
    files.extend(toml_files(Path::new("tests/broken")));
    let mut rng = Pcg64::seed_from_u64(20261214);
    let (mut refused, mut accepted) = (0, 0);
    for f in &files {
        let text = std::fs::read_to_string(f).unwrap();
        let name = f.display().to_string();
        for _ in 0..300 {
            let mut damaged = mutate(&text, &mut rng);
            for _ in 0..rng.random_range(0..3) {
                damaged = mutate(&damaged, &mut rng);
            }
            let parsed =
                std::panic::catch_unwind(|| slitflow::scenario::parse_str(&damaged, &name))
                    .unwrap_or_else(|_| {
                        panic!("the parser panicked on a variant of {name}:\n{damaged}")
                    });
            match parsed {
                Ok(s) => {
                    // What `slitflow check` prints reads back as the same scenario.
                    let printed = toml::to_string_pretty(&s).unwrap();
                    let again = slitflow::scenario::parse_str(&printed, "printed")
                        .unwrap_or_else(|e| panic!("{e}\nprinted from a variant of {name}"));
                    assert_eq!(again, s, "printing changed a variant of {name}");
                    accepted += 1;
                }
                Err(e) => {
                    assert_eq!(e.file, name);
                    assert!(!e.reason.is_empty(), "an empty reason for:\n{damaged}");
                    refused += 1;
                }
            }
        }
    }
    // Both outcomes occur, so the mutations reach past the TOML syntax into validation.
    assert!(
        refused > 2000 && accepted > 600,
        "refused {refused}, accepted {accepted}"
    );
}
