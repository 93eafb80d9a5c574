//! `slitflow sweep --emit slurm`: a sweep's manifest as Slurm job arrays, one task per job.
//!
//! `run.slurm` is an array with a task per case; each task replaces itself by its case's
//! `slitflow run` (`slitflow sweep --out OUT --task N`), which writes its log and checkpoints
//! into the case's folder. Slurm sends SIGTERM five minutes before the time limit
//! (`--signal=B:TERM@300`): the run then writes a checkpoint and stops, and a requeued or
//! resubmitted task resumes it; a task whose case is done ends at once. When tanks are to be
//! settled, `settle.slurm` does that first and `submit.sh` makes the runs wait for it.

use super::sweep::{Manifest, MANIFEST};
use crate::error::Error;
use crate::output::write_atomically;
use std::path::Path;

/// One job array of `tasks` tasks named `name`, each running `slitflow sweep --out OUT
/// <flag> N`.
fn array(name: &str, tasks: usize, exe: &Path, out: &Path, flag: &str) -> String {
    format!(
        "#!/bin/bash\n\
         # slitflow sweep: one task per {name} job of {out}/{MANIFEST}\n\
         # (written by slitflow sweep --emit slurm; edit the limits to your cluster).\n\
         #SBATCH --job-name=slitflow-{name}\n\
         #SBATCH --array=0-{last}\n\
         #SBATCH --cpus-per-task=1\n\
         #SBATCH --mem-per-cpu=2G\n\
         #SBATCH --time=04:00:00\n\
         #SBATCH --requeue\n\
         #SBATCH --signal=B:TERM@300\n\
         #SBATCH --output={out}/slurm/{name}-%A_%a.out\n\
         exec {exe} sweep --out {out} {flag} \"$SLURM_ARRAY_TASK_ID\"\n",
        last = tasks - 1,
        out = out.display(),
        exe = exe.display(),
    )
}

/// Writes `out/manifest.json`, `out/run.slurm`, `out/settle.slurm` (when tanks are to be
/// settled) and `out/submit.sh`, which submits them in order. Returns the files written.
pub fn emit(manifest: &Manifest, out: &Path) -> Result<Vec<String>, Error> {
    let exe = std::env::current_exe().map_err(|e| Error::io("slitflow executable", e))?;
    let out = std::path::absolute(out).map_err(|e| Error::io(out, e))?;
    manifest.write(&out)?;
    let slurm = out.join("slurm");
    std::fs::create_dir_all(&slurm).map_err(|e| Error::io(&slurm, e))?;
    let mut written = vec![MANIFEST.to_owned()];
    let mut submit = String::from("#!/bin/bash\n# Submits the sweep's job arrays.\nset -euo pipefail\ncd \"$(dirname \"$0\")\"\n");
    if !manifest.settles.is_empty() {
        let text = array(
            "settle",
            manifest.settles.len(),
            &exe,
            &out,
            "--settle-task",
        );
        write_atomically(&out.join("settle.slurm"), text.as_bytes())?;
        written.push("settle.slurm".into());
        submit.push_str("settle=$(sbatch --parsable settle.slurm)\n");
        submit.push_str("sbatch --dependency=afterok:\"$settle\" run.slurm\n");
    } else {
        submit.push_str("sbatch run.slurm\n");
    }
    let text = array("run", manifest.runs.len(), &exe, &out, "--task");
    write_atomically(&out.join("run.slurm"), text.as_bytes())?;
    written.push("run.slurm".into());
    let path = out.join("submit.sh");
    write_atomically(&path, submit.as_bytes())?;
    use std::os::unix::fs::PermissionsExt;
    std::fs::set_permissions(&path, std::fs::Permissions::from_mode(0o755))
        .map_err(|e| Error::io(&path, e))?;
    written.push("submit.sh".into());
    Ok(written)
}
