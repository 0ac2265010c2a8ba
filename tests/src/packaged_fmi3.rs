//! The shipped FMI 3.0 binaries of the packaged FMUs as subjects of `fmi3_conformance`, for the
//! FMI 3.0 conformance, robustness and memory tests: `binaries/x86_64-linux/<id>.so` taken out
//! of `target/fmu/fmi3/<id>.fmu`, loaded with `dlopen`, described by the FMU's own variable
//! table, with the instantiationToken of the FMU's own modelDescription.xml.

use std::io::Read;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

use fmi3_conformance::{Api, Session, Subject};
use model_description::BaseType;

use crate::master::fmu_dir;

/// The two FMUs.
pub const MODEL_IDENTIFIERS: [&str; 2] = ["fmu_plant", "fmu_controller"];

/// Where the FMI 3.0 FMUs are packaged.
pub fn fmu_dir_fmi3() -> PathBuf {
    fmu_dir().join("fmi3")
}

/// The path of a packaged FMI 3.0 FMU, or an error saying how to make it.
pub fn fmu_path_fmi3(model_identifier: &str) -> Result<PathBuf, String> {
    let path = fmu_dir_fmi3().join(format!("{model_identifier}.fmu"));
    if path.exists() {
        Ok(path)
    } else {
        Err(format!(
            "{} does not exist: package the FMI 3.0 FMUs first",
            path.display()
        ))
    }
}

/// One file of a packaged FMI 3.0 FMU.
pub fn fmu_entry(model_identifier: &str, name: &str) -> Result<Vec<u8>, String> {
    archive_entry(&fmu_path_fmi3(model_identifier)?, name)
}

/// One file of the FMI 3.0 FMU archive `fmu`.
pub fn archive_entry(fmu: &Path, name: &str) -> Result<Vec<u8>, String> {
    let file = std::fs::File::open(fmu).map_err(|e| format!("{}: {e}", fmu.display()))?;
    let mut archive =
        zip::ZipArchive::new(file).map_err(|e| format!("{} is not a zip: {e}", fmu.display()))?;
    let mut entry = archive
        .by_name(name)
        .map_err(|e| format!("{} has no {name}: {e}", fmu.display()))?;
    let mut bytes = Vec::new();
    entry
        .read_to_end(&mut bytes)
        .map_err(|e| format!("reading {name}: {e}"))?;
    Ok(bytes)
}

/// Extracts `binaries/x86_64-linux/<id>.so` to `target/robustness/fmi3/<id>.so` (written to a
/// name of its own, unique per process and call, and renamed, so that a library already loaded
/// from that path, by another thread or process, keeps its own complete file).
pub fn shared_library(model_identifier: &str) -> Result<PathBuf, String> {
    shared_library_of(&fmu_path_fmi3(model_identifier)?, model_identifier)
}

/// [`shared_library`] of the FMU archive `fmu` (of model identifier `model_identifier`).
pub fn shared_library_of(fmu: &Path, model_identifier: &str) -> Result<PathBuf, String> {
    let bytes = archive_entry(fmu, &format!("binaries/x86_64-linux/{model_identifier}.so"))?;
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../target/robustness/fmi3");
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

/// The instantiationToken of the packaged FMU's modelDescription.xml.
pub fn packaged_token(model_identifier: &str) -> Result<String, String> {
    token_of(&fmu_path_fmi3(model_identifier)?)
}

/// The instantiationToken of the modelDescription.xml of the FMU archive `fmu`.
pub fn token_of(fmu: &Path) -> Result<String, String> {
    let xml = archive_entry(fmu, "modelDescription.xml")?;
    let xml = String::from_utf8(xml).map_err(|e| format!("modelDescription.xml: {e}"))?;
    let start = xml
        .find("instantiationToken=\"")
        .ok_or("modelDescription.xml has no instantiationToken")?
        + "instantiationToken=\"".len();
    let end = xml[start..]
        .find('"')
        .ok_or("unterminated instantiationToken")?;
    Ok(xml[start..start + end].to_owned())
}

/// The packaged FMI 3.0 FMU `model_identifier` as a conformance subject: its shipped `.so`,
/// the token of its description (checked against the one its table gives) and its variable
/// table.
pub fn subject(model_identifier: &str) -> Result<Subject, String> {
    subject_of(&fmu_path_fmi3(model_identifier)?, model_identifier)
}

/// [`subject`] of the FMU archive `fmu` (e.g. packaged elsewhere with `cargo fmu --out`), which
/// must be the FMU `model_identifier` of this workspace. One build of it per process: every
/// build is extracted to the same path, which the dynamic loader maps once.
pub fn subject_of(fmu: &Path, model_identifier: &str) -> Result<Subject, String> {
    let api = Api::load_workspace_fmu(shared_library_of(fmu, model_identifier)?)?;
    let token = token_of(fmu)?;
    let (expected, subject) = match model_identifier {
        "fmu_plant" => (
            fmi3::instantiation_token::<plant_fmu::PlantFmu>(),
            Subject::from_table(api, token.clone(), plant_fmu::table()),
        ),
        "fmu_controller" => (
            fmi3::instantiation_token::<controller_fmu::ControllerFmu>(),
            Subject::from_table(api, token.clone(), controller_fmu::table()),
        ),
        other => return Err(format!("no FMU {other} in this workspace")),
    };
    if token != expected {
        return Err(format!(
            "{model_identifier}: the packaged modelDescription.xml has instantiationToken \
             {token}, the table gives {expected} (the FMU was packaged from another build)"
        ));
    }
    Ok(subject)
}

/// Plant: a huge held voltage over a long step drives q2 to π/2, where M is singular: a failed
/// computation. The session is in Step Mode.
pub fn plant_singular(session: &mut Session<'_>) -> Result<(), String> {
    let u = session.subject.named("U").ok_or("the plant has no U")?.vr;
    if session.set_float64(&[u], &[0.0, 1e6, 0.0]) != fmi3::Status::Ok {
        return Err(format!(
            "setting U was refused; log:\n{}",
            session.log.dump()
        ));
    }
    match session.step_by(1.0) {
        fmi3::Status::Error => Ok(()),
        other => Err(format!("a 1e6 V step gave {}", other.name())),
    }
}

/// Controller: a measured joint 2 far outside its bounds, then a step, which brings the
/// outputs up to date first: |ξ| ≥ 1, a failed computation. The session is in Step Mode.
pub fn controller_out_of_bounds(session: &mut Session<'_>) -> Result<(), String> {
    let q = session
        .subject
        .named("q")
        .filter(|v| v.base == BaseType::Real)
        .ok_or("the controller has no q")?;
    let mut values = q.start.clone();
    values[1] = 5.0;
    let vr = q.vr;
    if session.set_float64(&[vr], &values) != fmi3::Status::Ok {
        return Err(format!(
            "setting q was refused; log:\n{}",
            session.log.dump()
        ));
    }
    match session.step() {
        fmi3::Status::Error => Ok(()),
        other => Err(format!(
            "fmi3DoStep with q[2] out of bounds gave {}",
            other.name()
        )),
    }
}

/// The subject with its failure provoker.
pub fn subject_with_provoker(model_identifier: &str) -> Result<Subject, String> {
    let mut subject = subject(model_identifier)?;
    subject.provoke_failure = Some(match model_identifier {
        "fmu_plant" => plant_singular,
        _ => controller_out_of_bounds,
    });
    Ok(subject)
}
