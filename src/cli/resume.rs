//! Where `slitflow run` starts: afresh, or from the newest checkpoint of its output folder
//! (`crate::checkpoint`); and the signals that stop it with a checkpoint.

use crate::checkpoint::Checkpoint;
use crate::error::Error;
use crate::output::Provenance;
use crate::scenario::Scenario;
use signal_hook::consts::{SIGINT, SIGTERM};
use signal_hook::iterator::Signals;
use std::path::Path;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Arc;
use std::time::Instant;

/// The newest checkpoint of `dir` (for `--resume DIR`) and the provenance of its run.
pub(super) fn resumed(dir: &Path) -> Result<(Checkpoint, Provenance), Error> {
    let (c, path) = Checkpoint::newest(dir)?
        .ok_or_else(|| Error::Usage(format!("{}: no checkpoint to resume from", dir.display())))?;
    let provenance = c
        .origin
        .provenance()
        .map_err(|e| Error::Checkpoint(format!("{}: {e}", path.display())))?;
    Ok((c, provenance))
}

/// The checkpoint a run of `scenario` into `out` continues from: the newest one there when
/// it is of the same scenario (every default filled in); none with `restart`, which removes
/// them. A checkpoint of another scenario is refused, so no run is overwritten by mistake.
pub(super) fn checkpoint_for(
    scenario: &Scenario,
    out: &Path,
    restart: bool,
) -> Result<Option<Checkpoint>, Error> {
    if restart {
        Checkpoint::remove_all(out)?;
        return Ok(None);
    }
    match Checkpoint::newest(out)? {
        Some((c, _)) if c.origin.ran(scenario) => {
            eprintln!(
                "slitflow: {} holds a checkpoint of this scenario at step {}: resuming (--restart \
                 starts over)",
                out.display(),
                c.state.step
            );
            Ok(Some(c))
        }
        Some((_, path)) => Err(Error::Usage(format!(
            "{}: a checkpoint of another scenario; `slitflow run --resume {}` continues that \
             run, --restart starts this one over (and removes it), or choose another --out",
            path.display(),
            out.display()
        ))),
        None => Ok(None),
    }
}

/// How long after the first signal another one still counts as the same delivery, s.
/// `timeout` sends its signal to the process and then to its process group, so the process
/// receives it twice, microseconds apart.
const SAME_DELIVERY: f64 = 0.5;

/// A flag that the first SIGINT or SIGTERM sets to its number, so the run stops at the next
/// step with a checkpoint; another one later than [`SAME_DELIVERY`] ends the process at once
/// (exit code 128 + its number), one sooner is the same delivery again and changes nothing.
/// The signals are taken by a thread of their own, which reads the clock.
pub(super) fn stop_on_signals() -> Result<Arc<AtomicUsize>, Error> {
    let stop = Arc::new(AtomicUsize::new(0));
    let mut signals = Signals::new([SIGINT, SIGTERM])
        .map_err(|e| Error::Usage(format!("signal handlers: {e}")))?;
    let flag = stop.clone();
    std::thread::spawn(move || {
        let mut first: Option<Instant> = None;
        for signal in signals.forever() {
            match first {
                None => {
                    first = Some(Instant::now());
                    flag.store(signal as usize, Ordering::SeqCst);
                }
                Some(t) if t.elapsed().as_secs_f64() > SAME_DELIVERY => {
                    signal_hook::low_level::exit(128 + signal)
                }
                Some(_) => {}
            }
        }
    });
    Ok(stop)
}
