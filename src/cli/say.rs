//! The command line's reports on standard output.

use std::fmt;
use std::io::{ErrorKind, Write};

/// Writes `args` to standard output as `print!` does, except that a reader who has gone (a
/// closed pipe, as in `slitflow bench | head -1`) is not an error: the rest of the report is
/// dropped and the command goes on, since a run's results are its files. Any other failure to
/// write is said on standard error.
pub(super) fn write(args: fmt::Arguments) {
    if let Err(e) = std::io::stdout().lock().write_fmt(args) {
        if e.kind() != ErrorKind::BrokenPipe {
            eprintln!("slitflow: cannot write to standard output: {e}");
        }
    }
}

/// `print!` through [`write`].
macro_rules! say {
    ($($arg:tt)*) => {
        $crate::cli::say::write(format_args!($($arg)*))
    };
}

/// `println!` through [`write`].
macro_rules! sayln {
    ($($arg:tt)*) => {
        $crate::cli::say::write(format_args!("{}\n", format_args!($($arg)*)))
    };
}
