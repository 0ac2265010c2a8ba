//! Unload safety of the shipped FMI 3.0 binaries (`binaries/x86_64-linux/<id>.so` of
//! `target/fmu/fmi3`): 1 000 load/step/unload cycles from short- and long-lived threads, and the
//! NODELETE flag (why: `system_tests::unload`).
//!
//! Each cycle loads both libraries (`dlopen`), instantiates both FMUs, runs a few steps of the
//! closed loop of docs/fmi3.md (`system_tests::loop_fmi3`: 1 000 cycles with Event Mode, then
//! 1 000 in Step Mode only, so that both ways an FMI 3.0 master drives the controller go through
//! the unload), frees both instances and unloads both libraries (`dlclose`); every
//! status must be fmi3OK and every value exchanged bit-equal to the same steps of a fresh pair
//! driven the same way.

use std::path::PathBuf;
use std::sync::atomic::{AtomicUsize, Ordering};

use fmi3_conformance::{Api, Subject};
use system_tests::loop_fmi3::Fmi3Loop;
use system_tests::packaged_fmi3::{packaged_token, shared_library};
use system_tests::unload::{assert_nodelete, cycles_from_short_and_long_lived_threads};

const STEPS: usize = 5;
/// Values exchanged per step: q, qd, I (9) and U (3).
const VALUES_PER_STEP: usize = 12;

/// The extracted shared library and the instantiationToken of each FMU.
struct Packaged {
    plant: (PathBuf, String),
    controller: (PathBuf, String),
}

fn load(packaged: &(PathBuf, String), plant: bool) -> Result<Subject, String> {
    let (path, token) = packaged;
    let api = Api::load_workspace_fmu(path)?;
    Ok(if plant {
        Subject::from_table(api, token.clone(), plant_fmu::table())
    } else {
        Subject::from_table(api, token.clone(), controller_fmu::table())
    })
}

/// One cycle: load, instantiate, step, free, unload. Returns the bits of every value exchanged.
fn cycle(packaged: &Packaged, event_mode: bool) -> Result<Vec<u64>, String> {
    let plant = load(&packaged.plant, true)?;
    let controller = load(&packaged.controller, false)?;
    let mut closed_loop = Fmi3Loop::new(&plant, &controller, None, event_mode)?;
    for step in 0..STEPS {
        closed_loop
            .step()
            .map_err(|e| format!("step {step} (event mode: {event_mode}): {e}"))?;
    }
    let trace = std::mem::take(&mut closed_loop.trace);
    // Both instances freed, then the last handles of both libraries: dlclose.
    drop(closed_loop);
    drop((plant, controller));
    Ok(trace)
}

#[test]
fn fmi3_load_step_unload_cycles_from_short_and_long_lived_threads() -> Result<(), String> {
    let packaged = Packaged {
        plant: (shared_library("fmu_plant")?, packaged_token("fmu_plant")?),
        controller: (
            shared_library("fmu_controller")?,
            packaged_token("fmu_controller")?,
        ),
    };
    for event_mode in [true, false] {
        // Every cycle of this round drives the controller the same way, so each has the bits of
        // the round's reference.
        let cycles = AtomicUsize::new(0);
        cycles_from_short_and_long_lived_threads(
            &|| {
                cycles.fetch_add(1, Ordering::Relaxed);
                cycle(&packaged, event_mode)
            },
            STEPS * VALUES_PER_STEP,
        )?;
        assert!(cycles.into_inner() > system_tests::unload::CYCLES);
    }
    Ok(())
}

/// `readelf -d` of each shipped FMI 3.0 binary shows NODELETE among its FLAGS_1.
#[test]
fn shipped_fmi3_binaries_are_marked_nodelete() -> Result<(), String> {
    for id in ["fmu_plant", "fmu_controller"] {
        assert_nodelete(&shared_library(id)?)?;
    }
    Ok(())
}
