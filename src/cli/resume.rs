//! Where `slitflow run` starts: afresh, or from the newest checkpoint of its output folder
//! (`crate::checkpoint`); and the signals that stop it with a checkpoint.

use crate::checkpoint::Checkpoint;
use crate::error::Error;
use crate::output::Provenance;
use crate::scenario::Scenario;
use signal_hook::consts::{SIGINT, SIGTERM};
use std::path::Path;
use std::sync::atomic::{AtomicBool, AtomicUsize};
use std::sync::Arc;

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

/// A flag that the first SIGINT or SIGTERM sets to its number, so the run stops at the next
/// step with a checkpoint; a second one ends the process at once.
pub(super) fn stop_on_signals() -> Result<Arc<AtomicUsize>, Error> {
    let stop = Arc::new(AtomicUsize::new(0));
    let twice = Arc::new(AtomicBool::new(false));
    for signal in [SIGINT, SIGTERM] {
        let register = || -> std::io::Result<()> {
            signal_hook::flag::register_conditional_shutdown(signal, 128 + signal, twice.clone())?;
            signal_hook::flag::register(signal, twice.clone())?;
            signal_hook::flag::register_usize(signal, stop.clone(), signal as usize)?;
            Ok(())
        };
        register().map_err(|e| Error::Usage(format!("signal handlers: {e}")))?;
    }
    Ok(stop)
}
