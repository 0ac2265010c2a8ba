//! The runtime conformance suite of `fmi2` (every illegal call sequence of the FMI 2.0 state
//! table, NULLs, unknown value references, NaN, FMU states, Reset, threads, ...) against the
//! shipped binaries: `binaries/linux64/<id>.so` taken out of `target/fmu/<id>.fmu`.
#![allow(clippy::expect_used)] // test helpers: a failed expectation is the test failure

use std::io::Read;
use std::path::PathBuf;

use fmi2::Status;
use fmi2_conformance::{run_all, Api, Session, Subject};
use model_description::BaseType;
use system_tests::master::fmu_path;

/// Extracts the FMU's shared library into a fresh folder under target/ and returns its path.
fn shared_library(model_identifier: &str) -> PathBuf {
    let fmu = fmu_path(model_identifier).expect("packaged FMU");
    let mut archive = zip::ZipArchive::new(std::fs::File::open(&fmu).expect("open .fmu"))
        .expect("an .fmu is a zip");
    let mut entry = archive
        .by_name(&format!("binaries/linux64/{model_identifier}.so"))
        .expect("binaries/linux64/<id>.so in the FMU");
    let mut bytes = Vec::new();
    entry.read_to_end(&mut bytes).expect("read .so");
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../target/conformance")
        .join(format!("{model_identifier}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("scratch folder");
    let path = dir.join(format!("{model_identifier}.so"));
    std::fs::write(&path, bytes).expect("write .so");
    path
}

fn real_vr(subject: &Subject, name: &str) -> u32 {
    subject
        .variables
        .iter()
        .find(|v| v.name == name && v.base == BaseType::Real)
        .map(|v| v.vr)
        .unwrap_or_else(|| panic!("no Real {name}"))
}

/// Controller: a measured joint 2 far outside its bounds, then the outputs are computed:
/// |ξ| ≥ 1, a failed computation.
fn controller_out_of_bounds(session: &mut Session<'_>) -> Result<(), String> {
    let q2 = real_vr(session.subject, "q[2]");
    let u1 = real_vr(session.subject, "U[1]");
    if session.set_reals(&[q2], &[5.0]) != Status::Ok {
        return Err("setting q[2] was refused".into());
    }
    match session.get_reals(&[u1]) {
        Err(Status::Error) => Ok(()),
        other => Err(format!("GetReal(U) with q[2] out of bounds gave {other:?}")),
    }
}

/// Plant: a huge held voltage over a long step drives q2 to π/2, where M is singular.
fn plant_singular(session: &mut Session<'_>) -> Result<(), String> {
    let u2 = real_vr(session.subject, "U[2]");
    if session.set_reals(&[u2], &[1e6]) != Status::Ok {
        return Err("setting U[2] was refused".into());
    }
    match session.step_by(1.0) {
        Status::Error => Ok(()),
        other => Err(format!("a 1e6 V step gave {other:?}")),
    }
}

fn check(model_identifier: &str, guid: String, table_subject: impl FnOnce(Api, String) -> Subject) {
    let library = shared_library(model_identifier);
    let api = Api::load_workspace_fmu(&library).expect("load the FMU's .so");
    let subject = table_subject(api, guid);
    if let Err(failures) = run_all(&subject) {
        panic!("{model_identifier}: conformance failures:\n{failures}");
    }
}

#[test]
fn plant_binary_passes_the_conformance_suite() {
    check(
        "fmu_plant",
        fmi2::guid::<plant_fmu::PlantFmu>().to_owned(),
        |api, guid| {
            let mut subject = Subject::from_table(api, guid, plant_fmu::table());
            subject.provoke_failure = Some(plant_singular);
            subject
        },
    );
}

#[test]
fn controller_binary_passes_the_conformance_suite() {
    check(
        "fmu_controller",
        fmi2::guid::<controller_fmu::ControllerFmu>().to_owned(),
        |api, guid| {
            let mut subject = Subject::from_table(api, guid, controller_fmu::table());
            subject.provoke_failure = Some(controller_out_of_bounds);
            subject
        },
    );
}
