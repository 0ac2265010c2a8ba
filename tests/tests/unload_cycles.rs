//! Unload safety of the shipped FMI 2.0 binaries (`binaries/linux64/<id>.so` of `target/fmu`):
//! 1 000 load/step/unload cycles from short- and long-lived threads, and the NODELETE flag
//! (why: `system_tests::unload`).
//!
//! Each cycle loads both libraries (`dlopen`), instantiates both FMUs, runs a few steps of the
//! closed loop of docs/interface.md, frees both instances and unloads both libraries
//! (`dlclose`); every status must be fmi2OK and every value exchanged bit-equal to the same
//! steps of a fresh pair.
#![allow(clippy::expect_used)] // test helpers: a failed expectation is the test failure

use std::path::{Path, PathBuf};

use fmi2::{State, Status};
use fmi2_conformance::{expect, Api, Session, Subject};
use model_description::BaseType;
use system_tests::packaged::shared_library;
use system_tests::unload::{assert_nodelete, cycles_from_short_and_long_lived_threads};

const STEPS: usize = 5;

/// The extracted shared libraries of both FMUs.
struct Libraries {
    plant: PathBuf,
    controller: PathBuf,
}

fn joints(base: &str) -> Vec<String> {
    (1..=3).map(|i| format!("{base}[{i}]")).collect()
}

fn vrs(subject: &Subject, names: &[String]) -> Result<Vec<u32>, String> {
    names
        .iter()
        .map(|name| {
            subject
                .variables
                .iter()
                .find(|v| &v.name == name && v.base == BaseType::Real)
                .map(|v| v.vr)
                .ok_or_else(|| format!("no Real {name} in {}", subject.model_identifier))
        })
        .collect()
}

fn load(path: &Path, plant: bool) -> Result<Subject, String> {
    let api = Api::load_workspace_fmu(path)?;
    Ok(if plant {
        Subject::from_table(api, fmi2::guid::<plant_fmu::PlantFmu>(), plant_fmu::table())
    } else {
        Subject::from_table(
            api,
            fmi2::guid::<controller_fmu::ControllerFmu>(),
            controller_fmu::table(),
        )
    })
}

/// One cycle: load, instantiate, step, free, unload. Returns the bits of every value exchanged.
fn cycle(libraries: &Libraries) -> Result<Vec<u64>, String> {
    let plant = load(&libraries.plant, true)?;
    let controller = load(&libraries.controller, false)?;
    let measured: Vec<String> = ["q", "qd", "I"].iter().flat_map(|b| joints(b)).collect();
    let (y_plant, y_controller) = (vrs(&plant, &measured)?, vrs(&controller, &measured)?);
    let (u_controller, u_plant) = (vrs(&controller, &joints("U"))?, vrs(&plant, &joints("U"))?);
    let mut trace = Vec::with_capacity(STEPS * 12);
    let mut p = Session::in_state(&plant, State::StepComplete)?;
    let mut c = Session::in_state(&controller, State::StepComplete)?;
    for step in 0..STEPS {
        let at = |what: &str| format!("step {step}: {what}");
        let y = p
            .get_reals(&y_plant)
            .map_err(|s| at(&format!("plant fmi2GetReal: {}", s.name())))?;
        expect(
            c.set_reals(&y_controller, &y),
            Status::Ok,
            &at("controller fmi2SetReal"),
        )?;
        let u = c
            .get_reals(&u_controller)
            .map_err(|s| at(&format!("controller fmi2GetReal: {}", s.name())))?;
        expect(
            p.set_reals(&u_plant, &u),
            Status::Ok,
            &at("plant fmi2SetReal"),
        )?;
        expect(p.step(), Status::Ok, &at("plant fmi2DoStep"))?;
        expect(c.step(), Status::Ok, &at("controller fmi2DoStep"))?;
        trace.extend(y.iter().chain(&u).map(|v| v.to_bits()));
    }
    p.free();
    c.free();
    drop((p, c));
    // The last handles of both libraries: dlclose.
    drop((plant, controller));
    Ok(trace)
}

#[test]
fn load_step_unload_cycles_from_short_and_long_lived_threads() -> Result<(), String> {
    let libraries = Libraries {
        plant: shared_library("fmu_plant")?,
        controller: shared_library("fmu_controller")?,
    };
    cycles_from_short_and_long_lived_threads(&|| cycle(&libraries), STEPS * 12)
}

/// `readelf -d` of each shipped binary shows NODELETE among its FLAGS_1.
#[test]
fn shipped_binaries_are_marked_nodelete() -> Result<(), String> {
    for id in ["fmu_plant", "fmu_controller"] {
        assert_nodelete(&shared_library(id)?)?;
    }
    Ok(())
}
