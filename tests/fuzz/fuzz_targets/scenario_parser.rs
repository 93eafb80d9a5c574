//! Any text given to the scenario parser is either a valid scenario or refused with an error
//! naming the file and giving a reason; it never panics, and an accepted scenario prints back
//! (`slitflow check`) to one that parses to the same scenario.

#![no_main]

use libfuzzer_sys::fuzz_target;
use slitflow::scenario::parse_str;

fuzz_target!(|text: &str| {
    match parse_str(text, "fuzz.toml") {
        Ok(s) => {
            let printed = toml::to_string_pretty(&s).expect("a scenario serialises");
            let again = parse_str(&printed, "printed.toml").expect("a printed scenario parses");
            assert_eq!(again, s, "printing and parsing changed the scenario");
        }
        Err(e) => {
            assert_eq!(e.file, "fuzz.toml");
            assert!(!e.reason.is_empty());
        }
    }
});
