//! FMU states: get, set, free, serialize and deserialize, and the pointers and blobs that must
//! be refused.

use std::ptr;

use fmi_sys::fmi2 as sys;

use super::harness::{collect, ensure};
use crate::session::{expect, status, Session};
use crate::Subject;
use fmi2::state::State;
use fmi2::status::Status;
use fmu_runtime::fmu_state;

/// Get a state, step, set it back, step again: bit-equal.
pub(super) fn fmu_state_round_trip(subject: &Subject) -> Result<(), String> {
    let mut session = Session::in_state(subject, State::StepComplete)?;
    session.run(subject.steps / 2, 0)?;
    let taken_at = session.time;
    let before = session.snapshot()?;
    let state = session.take_fmu_state()?;
    let first = session.run(subject.steps, 1)?;
    expect(session.set_fmu_state(state), Status::Ok, "fmi2SetFMUstate")?;
    session.time = taken_at;
    ensure!(
        session.snapshot()? == before,
        "fmi2SetFMUstate did not restore every value"
    );
    let second = session.run(subject.steps, 1)?;
    ensure!(
        first == second,
        "the run after fmi2SetFMUstate differs from the first run"
    );
    // An FMU state taken in InitializationMode brings the instance back there.
    let mut early = Session::in_state(subject, State::InitializationMode)?;
    let initial = early.take_fmu_state()?;
    expect(
        early.exit_initialization(),
        Status::Ok,
        "fmi2ExitInitializationMode",
    )?;
    early.run(2, 0)?;
    expect(
        early.set_fmu_state(initial),
        Status::Ok,
        "fmi2SetFMUstate of an InitializationMode state",
    )?;
    let reported = early.reported_state()?;
    ensure!(
        reported == "InitializationMode",
        "restored an InitializationMode state, now in {reported}"
    );
    Ok(())
}

/// fmi2GetFMUstate with a non-NULL *state overwrites it; fmi2FreeFMUstate frees and NULLs it;
/// a freed state is refused afterwards.
pub(super) fn fmu_state_overwrite_and_free(subject: &Subject) -> Result<(), String> {
    let mut session = Session::in_state(subject, State::StepComplete)?;
    let mut state = session.take_fmu_state()?;
    let original = state;
    session.run(3, 0)?;
    let later = session.time;
    expect(
        session.get_fmu_state(&mut state),
        Status::Ok,
        "fmi2GetFMUstate over an existing state",
    )?;
    ensure!(
        state == original,
        "fmi2GetFMUstate over an existing state returned another pointer"
    );
    session.run(2, 0)?;
    expect(session.set_fmu_state(state), Status::Ok, "fmi2SetFMUstate")?;
    ensure!(
        session.last_successful_time()?.to_bits() == later.to_bits(),
        "the overwritten state does not hold the later time"
    );
    expect(
        session.free_fmu_state(&mut state),
        Status::Ok,
        "fmi2FreeFMUstate",
    )?;
    ensure!(
        state.is_null(),
        "fmi2FreeFMUstate did not set *state to NULL"
    );
    let stale = original;
    session.log.clear();
    ensure!(
        session.set_fmu_state(stale) == Status::Error,
        "fmi2SetFMUstate of a freed state was accepted"
    );
    let mut stale_slot = stale;
    ensure!(
        session.free_fmu_state(&mut stale_slot) == Status::Error,
        "fmi2FreeFMUstate of a freed state was accepted"
    );
    // States never freed by the master are freed by fmi2FreeInstance (no leak, no crash).
    for _ in 0..3 {
        session.take_fmu_state()?;
    }
    session.free();
    Ok(())
}

/// Serialize, deserialize, set: bit-equal runs; serializing is deterministic.
pub(super) fn serialized_state_round_trip(subject: &Subject) -> Result<(), String> {
    let mut session = Session::in_state(subject, State::StepComplete)?;
    session.run(subject.steps / 2, 0)?;
    let taken_at = session.time;
    let state = session.take_fmu_state()?;
    let blob = session.serialize(state)?;
    ensure!(
        session.serialize(state)? == blob,
        "serializing the same state twice differs"
    );
    let first = session.run(subject.steps, 1)?;

    // Into another instance of the same FMU, through a new FMU state.
    let mut other = Session::in_state(subject, State::Instantiated)?;
    let mut restored = ptr::null_mut();
    expect(
        other.deserialize(&blob, &mut restored),
        Status::Ok,
        "fmi2DeSerializeFMUstate",
    )?;
    ensure!(
        !restored.is_null(),
        "fmi2DeSerializeFMUstate returned fmi2OK and NULL"
    );
    ensure!(
        other.serialize(restored)? == blob,
        "deserialize + serialize changes the blob"
    );
    expect(
        other.set_fmu_state(restored),
        Status::Ok,
        "fmi2SetFMUstate of a deserialized state",
    )?;
    other.time = taken_at;
    let second = other.run(subject.steps, 1)?;
    ensure!(
        first == second,
        "the run from the deserialized state differs"
    );

    // Deserializing over an existing state of ours overwrites it.
    let mut slot = session.take_fmu_state()?;
    let kept = slot;
    expect(
        session.deserialize(&blob, &mut slot),
        Status::Ok,
        "fmi2DeSerializeFMUstate over a state",
    )?;
    ensure!(
        slot == kept,
        "fmi2DeSerializeFMUstate over a state returned another pointer"
    );
    expect(session.set_fmu_state(slot), Status::Ok, "fmi2SetFMUstate")?;
    ensure!(
        session.last_successful_time()?.to_bits() == taken_at.to_bits(),
        "the state deserialized over another does not hold its time"
    );
    Ok(())
}

/// A corrupted byte anywhere, a truncated or padded blob, a foreign GUID, another format
/// version, a payload that does not decode: refused, and nothing changes.
pub(super) fn bad_serialized_states_refused(subject: &Subject) -> Result<(), String> {
    let mut session = Session::in_state(subject, State::StepComplete)?;
    session.run(3, 0)?;
    let state = session.take_fmu_state()?;
    let blob = session.serialize(state)?;
    let before = session.snapshot()?;
    let mut failures = Vec::new();

    let mut bad_blobs: Vec<(String, Vec<u8>)> = Vec::new();
    // Every byte for small blobs; an even sample of 4096 positions for large ones.
    let stride = (blob.len() / 4096).max(1);
    for i in (0..blob.len()).step_by(stride) {
        let mut bad = blob.clone();
        bad[i] ^= 0x20;
        bad_blobs.push((format!("byte {i} flipped"), bad));
    }
    for len in (0..blob.len()).step_by(stride).chain([blob.len() - 1]) {
        bad_blobs.push((format!("truncated to {len} bytes"), blob[..len].to_vec()));
    }
    let mut padded = blob.clone();
    padded.push(0);
    bad_blobs.push(("padded by one byte".into(), padded));
    let parts = fmu_state::parse(&blob)?;
    let payload = parts.payload.to_vec();
    bad_blobs.push((
        "a foreign GUID".into(),
        fmu_state::encode(
            fmu_state::FMI2,
            fmu_state::FORMAT_VERSION,
            "{00000000-0000-0000-0000-000000000000}",
            &payload,
        ),
    ));
    bad_blobs.push((
        "another format version".into(),
        fmu_state::encode(
            fmu_state::FMI2,
            fmu_state::FORMAT_VERSION + 1,
            &subject.guid,
            &payload,
        ),
    ));
    bad_blobs.push((
        "the same state written as an FMI 3.0 blob".into(),
        fmu_state::encode(
            fmu_state::FMI3,
            fmu_state::FORMAT_VERSION,
            &subject.guid,
            &payload,
        ),
    ));
    bad_blobs.push((
        "an empty payload".into(),
        fmu_state::encode(
            fmu_state::FMI2,
            fmu_state::FORMAT_VERSION,
            &subject.guid,
            b"{}",
        ),
    ));
    // Sanity: the re-encoder writes what the FMU accepts.
    let mut check = ptr::null_mut();
    let good = fmu_state::encode(
        fmu_state::FMI2,
        fmu_state::FORMAT_VERSION,
        &subject.guid,
        &payload,
    );
    ensure!(
        good == blob,
        "the suite's encoder disagrees with the FMU's serializer"
    );
    expect(
        session.deserialize(&good, &mut check),
        Status::Ok,
        "fmi2DeSerializeFMUstate of a valid blob",
    )?;

    let mut existing = session.take_fmu_state()?;
    let existing_before = session.serialize(existing)?;
    for (what, bad) in &bad_blobs {
        let mut fresh_slot = ptr::null_mut();
        session.log.clear();
        let got = session.deserialize(bad, &mut fresh_slot);
        if got != Status::Error || !fresh_slot.is_null() {
            failures.push(format!("{what}: {} (state {fresh_slot:p})", got.name()));
        }
        if session.log.entries().is_empty() {
            failures.push(format!("{what}: refused without a log line"));
        }
        let kept = existing;
        if session.deserialize(bad, &mut existing) != Status::Error || existing != kept {
            failures.push(format!(
                "{what}: over an existing state, not refused or pointer changed"
            ));
        }
    }
    ensure!(
        session.serialize(existing)? == existing_before,
        "a refused fmi2DeSerializeFMUstate changed the existing state"
    );
    ensure!(
        session.snapshot()? == before,
        "a refused fmi2DeSerializeFMUstate changed the instance"
    );
    if let Err(error) = expect(session.step(), Status::Ok, "fmi2DoStep after the refusals") {
        failures.push(error);
    }
    collect(failures)
}

/// FMU state pointers that this instance did not hand out are refused without being used.
pub(super) fn foreign_fmu_state_pointers_refused(subject: &Subject) -> Result<(), String> {
    let mut a = Session::in_state(subject, State::StepComplete)?;
    let mut b = Session::in_state(subject, State::StepComplete)?;
    let a_state = a.take_fmu_state()?;
    let mut on_stack = [0u64; 8];
    let fake: sys::fmi2FMUstate = on_stack.as_mut_ptr().cast();
    let mut failures = Vec::new();
    for (what, pointer) in [
        ("another instance's state", a_state),
        ("a stack address", fake),
    ] {
        if b.set_fmu_state(pointer) != Status::Error {
            failures.push(format!("fmi2SetFMUstate accepted {what}"));
        }
        let mut slot = pointer;
        if b.free_fmu_state(&mut slot) != Status::Error || slot != pointer {
            failures.push(format!("fmi2FreeFMUstate accepted {what}"));
        }
        let mut slot = pointer;
        if b.get_fmu_state(&mut slot) != Status::Error || slot != pointer {
            failures.push(format!("fmi2GetFMUstate overwrote {what}"));
        }
        let mut size = 0;
        // SAFETY: a live handle and a writable size; the pointer is only passed on.
        let got =
            status(unsafe { (subject.api.serialized_fmu_state_size)(b.c, pointer, &mut size) });
        if got != Status::Error {
            failures.push(format!("fmi2SerializedFMUstateSize accepted {what}"));
        }
    }
    ensure!(on_stack == [0; 8], "a foreign pointer was written through");
    // A's state is untouched and still A's.
    expect(
        a.set_fmu_state(a_state),
        Status::Ok,
        "fmi2SetFMUstate of the instance's own state",
    )?;
    collect(failures)
}
