//! The shipped binaries of the packaged FMUs as subjects of `fmi2_conformance`, for the
//! robustness tests (fuzzing, concurrency) and the memory harness: `binaries/linux64/<id>.so`
//! taken out of `target/fmu/<id>.fmu`, loaded with `dlopen`, described by the FMU's own variable
//! table.

use std::io::Read;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

use fmi2_conformance::{Api, Subject};

use crate::master::fmu_path;

/// The two FMUs.
pub const MODEL_IDENTIFIERS: [&str; 2] = ["fmu_plant", "fmu_controller"];

/// Extracts `binaries/linux64/<id>.so` of `target/fmu/<id>.fmu` to `target/robustness/<id>.so`
/// (written to a name of its own, unique per process and call, and renamed, so that a library
/// already loaded from that path, by another thread or process, keeps its own complete file).
pub fn shared_library(model_identifier: &str) -> Result<PathBuf, String> {
    let fmu = fmu_path(model_identifier)?;
    let file = std::fs::File::open(&fmu).map_err(|e| format!("{}: {e}", fmu.display()))?;
    let mut archive =
        zip::ZipArchive::new(file).map_err(|e| format!("{} is not a zip: {e}", fmu.display()))?;
    let name = format!("binaries/linux64/{model_identifier}.so");
    let mut entry = archive
        .by_name(&name)
        .map_err(|e| format!("{} has no {name}: {e}", fmu.display()))?;
    let mut bytes = Vec::new();
    entry
        .read_to_end(&mut bytes)
        .map_err(|e| format!("reading {name}: {e}"))?;
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../target/robustness");
    std::fs::create_dir_all(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let path = dir.join(format!("{model_identifier}.so"));
    static CALLS: AtomicUsize = AtomicUsize::new(0);
    let partial = dir.join(format!(
        "{model_identifier}.so.{}.{}",
        std::process::id(),
        CALLS.fetch_add(1, Ordering::Relaxed)
    ));
    std::fs::write(&partial, bytes).map_err(|e| format!("{}: {e}", partial.display()))?;
    std::fs::rename(&partial, &path).map_err(|e| format!("{}: {e}", path.display()))?;
    Ok(path)
}

/// The packaged FMU `model_identifier` (`fmu_plant` or `fmu_controller`) as a conformance
/// subject: its shipped `.so`, its GUID and its variable table.
pub fn subject(model_identifier: &str) -> Result<Subject, String> {
    let api = Api::load_workspace_fmu(shared_library(model_identifier)?)?;
    match model_identifier {
        "fmu_plant" => Ok(Subject::from_table(
            api,
            fmi2::guid::<plant_fmu::PlantFmu>(),
            plant_fmu::table(),
        )),
        "fmu_controller" => Ok(Subject::from_table(
            api,
            fmi2::guid::<controller_fmu::ControllerFmu>(),
            controller_fmu::table(),
        )),
        other => Err(format!("no FMU {other} in this workspace")),
    }
}
