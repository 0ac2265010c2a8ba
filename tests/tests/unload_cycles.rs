//! Unload safety of the shipped binaries (`binaries/linux64/<id>.so` of `target/fmu`): a host may
//! load an FMU, use it and unload it, over and over, from threads that outlive the unload and
//! from threads that exit right after it.
//!
//! Rust registers thread-local destructors with glibc's `__cxa_thread_atexit_impl` where glibc
//! has it (2.18 and later), which keeps the library mapped until those threads have exited. On
//! glibc 2.17, the oldest the binaries are built for, Rust falls back to pthread-key
//! destructors, and a thread that called into the FMU and exits after the host unloaded it runs
//! code that is gone (rust-lang/rust#91979). The binaries are therefore linked with
//! `-z nodelete` (their build.rs): `dlclose` leaves them mapped. A glibc with
//! `__cxa_thread_atexit_impl` cannot show the crash, so beside the cycles the flag itself is
//! checked.
//!
//! Each cycle loads both libraries (`dlopen`), instantiates both FMUs, runs a few steps of the
//! closed loop of docs/interface.md, frees both instances and unloads both libraries
//! (`dlclose`); every status must be fmi2OK and every value exchanged bit-equal to the same
//! steps of a fresh pair (the same binary given the same inputs computes the same bits, so no
//! tolerance applies).
#![allow(clippy::expect_used)] // test helpers: a failed expectation is the test failure

use std::path::{Path, PathBuf};
use std::process::Command;
use std::thread;

use fmi2::{State, Status};
use fmi2_conformance::{expect, Api, Session, Subject};
use model_description::BaseType;
use system_tests::packaged::shared_library;

/// Load/step/unload cycles: half in threads that exit right after their one cycle, half in
/// threads that run many cycles.
const CYCLES: usize = 1000;
const LONG_LIVED_THREADS: usize = 2;
/// Short-lived threads alive at once.
const SHORT_LIVED_BATCH: usize = 2;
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

fn check(trace: Result<Vec<u64>, String>, reference: &[u64], what: &str) -> Result<(), String> {
    let trace = trace.map_err(|e| format!("{what}: {e}"))?;
    if trace != reference {
        let at = trace
            .iter()
            .zip(reference)
            .position(|(a, b)| a != b)
            .unwrap_or(trace.len().min(reference.len()));
        return Err(format!(
            "{what}: value {at} of the exchange differs from a fresh pair's ({:?} vs {:?})",
            trace.get(at).map(|b| f64::from_bits(*b)),
            reference.get(at).map(|b| f64::from_bits(*b))
        ));
    }
    Ok(())
}

#[test]
fn load_step_unload_cycles_from_short_and_long_lived_threads() -> Result<(), String> {
    let libraries = Libraries {
        plant: shared_library("fmu_plant")?,
        controller: shared_library("fmu_controller")?,
    };
    let reference = cycle(&libraries)?;
    assert_eq!(reference.len(), STEPS * 12);
    let short_lived = CYCLES / 2;
    let per_long_lived = (CYCLES - short_lived) / LONG_LIVED_THREADS;

    thread::scope(|scope| -> Result<(), String> {
        let long_lived: Vec<_> = (0..LONG_LIVED_THREADS)
            .map(|index| {
                let (libraries, reference) = (&libraries, &reference);
                scope.spawn(move || -> Result<(), String> {
                    for n in 0..per_long_lived {
                        let what = format!("long-lived thread {index}, cycle {n}");
                        check(cycle(libraries), reference, &what)?;
                    }
                    Ok(())
                })
            })
            .collect();
        for batch in 0..short_lived / SHORT_LIVED_BATCH {
            let threads: Vec<_> = (0..SHORT_LIVED_BATCH)
                .map(|index| {
                    let (libraries, reference) = (&libraries, &reference);
                    scope.spawn(move || {
                        let what = format!("short-lived thread {index} of batch {batch}");
                        check(cycle(libraries), reference, &what)
                    })
                })
                .collect();
            for thread in threads {
                thread
                    .join()
                    .map_err(|_| "a short-lived thread panicked")??;
            }
        }
        for thread in long_lived {
            thread
                .join()
                .map_err(|_| "a long-lived thread panicked")??;
        }
        Ok(())
    })
}

/// `readelf -d` of each shipped binary shows NODELETE among its FLAGS_1.
#[test]
fn shipped_binaries_are_marked_nodelete() -> Result<(), String> {
    for id in ["fmu_plant", "fmu_controller"] {
        let path = shared_library(id)?;
        let output = Command::new("readelf")
            .args(["-d", "-W"])
            .arg(&path)
            .output()
            .map_err(|e| format!("cannot run readelf (binutils): {e}"))?;
        let dynamic = String::from_utf8_lossy(&output.stdout);
        let flags_1 = dynamic
            .lines()
            .find(|line| line.contains("(FLAGS_1)"))
            .unwrap_or("no FLAGS_1 entry");
        assert!(
            flags_1.split_whitespace().any(|word| word == "NODELETE"),
            "{id}: {flags_1}"
        );
    }
    Ok(())
}
