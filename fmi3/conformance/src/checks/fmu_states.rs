//! FMU states: round trips, overwriting and freeing, serialized states and bad or foreign ones,
//! and the instantiation's promise (eventModeUsed) kept across fmi3SetFMUState.

use std::ptr;

use fmi_sys::fmi3 as sys;

use super::harness::{collect, ensure, refused, Restorer};
use crate::session::{expect, Session};
use crate::Subject;
use fmi3::state::State;
use fmi3::status::Status;
use fmu_runtime::fmu_state;

/// Get a state, step, set it back, step again: bit-equal; a state restores the
/// calling-sequence state it was taken in (Initialization Mode, Event Mode, Terminated).
pub(super) fn fmu_state_round_trip(subject: &Subject) -> Result<(), String> {
    let mut session = Session::in_state(subject, State::StepMode)?;
    session.run(subject.steps / 2, 0)?;
    let taken_at = session.time;
    let before = session.snapshot()?;
    let state = session.take_fmu_state()?;
    let first = session.run(subject.steps, 1)?;
    expect(session.set_fmu_state(state), Status::Ok, "fmi3SetFMUState")?;
    session.time = taken_at;
    ensure!(
        session.snapshot()? == before,
        "fmi3SetFMUState did not restore every value"
    );
    let second = session.run(subject.steps, 1)?;
    ensure!(
        first == second,
        "the run after fmi3SetFMUState differs from the first run"
    );
    let mut states = vec![
        (State::InitializationMode, false),
        (State::Terminated, false),
    ];
    if subject.event_mode {
        states.push((State::EventMode, true));
    }
    for (state, event_mode_used) in states {
        let mut early = Session::in_state_with(subject, state, event_mode_used)?;
        let taken = early.take_fmu_state()?;
        expect(early.reset(), Status::Ok, "fmi3Reset")?;
        early.drive_to(State::StepMode)?;
        early.run(2, 0)?;
        expect(
            early.set_fmu_state(taken),
            Status::Ok,
            &format!("fmi3SetFMUState of a {state} state"),
        )?;
        let reported = early.reported_state()?;
        ensure!(
            reported == state,
            "restored a {state} state, now in {reported}"
        );
    }
    Ok(())
}

/// fmi3GetFMUState with a non-NULL *state overwrites it; fmi3FreeFMUState frees and NULLs it;
/// a freed state is refused afterwards; fmi3FreeInstance frees the states never freed.
pub(super) fn fmu_state_overwrite_and_free(subject: &Subject) -> Result<(), String> {
    let mut session = Session::in_state(subject, State::StepMode)?;
    let mut state = session.take_fmu_state()?;
    let original = state;
    session.run(3, 0)?;
    let later = session.time;
    expect(
        session.get_fmu_state(&mut state),
        Status::Ok,
        "fmi3GetFMUState over an existing state",
    )?;
    ensure!(
        state == original,
        "fmi3GetFMUState over an existing state returned another pointer"
    );
    session.run(2, 0)?;
    expect(session.set_fmu_state(state), Status::Ok, "fmi3SetFMUState")?;
    ensure!(
        session.get_float64(&[0]).ok() == Some(vec![later]),
        "the overwritten state does not hold the later time"
    );
    expect(
        session.free_fmu_state(&mut state),
        Status::Ok,
        "fmi3FreeFMUState",
    )?;
    ensure!(
        state.is_null(),
        "fmi3FreeFMUState did not set *state to NULL"
    );
    session.log.clear();
    let got = session.set_fmu_state(original);
    refused(
        &mut session,
        got,
        "fmi3SetFMUState",
        &["not an FMU state of this instance"],
        "fmi3SetFMUState of a freed state",
    )?;
    let mut stale_slot = original;
    ensure!(
        session.free_fmu_state(&mut stale_slot) == Status::Error && stale_slot == original,
        "fmi3FreeFMUState of a freed state was accepted"
    );
    expect(session.reset(), Status::Ok, "fmi3Reset")?;
    session.drive_to(State::StepMode)?;
    for _ in 0..3 {
        session.take_fmu_state()?;
    }
    session.free();
    Ok(())
}

/// Serialize, deserialize, set: bit-equal runs, in another instance too; serializing is
/// deterministic; deserializing over an existing state overwrites it.
pub(super) fn serialized_state_round_trip(subject: &Subject) -> Result<(), String> {
    let mut session = Session::in_state(subject, State::StepMode)?;
    session.run(subject.steps / 2, 0)?;
    let taken_at = session.time;
    let state = session.take_fmu_state()?;
    let blob = session.serialize(state)?;
    ensure!(
        session.serialize(state)? == blob,
        "serializing the same state twice differs"
    );
    let first = session.run(subject.steps, 1)?;

    let mut other = Session::in_state(subject, State::Instantiated)?;
    let mut restored = ptr::null_mut();
    expect(
        other.deserialize(&blob, &mut restored),
        Status::Ok,
        "fmi3DeserializeFMUState",
    )?;
    ensure!(
        !restored.is_null(),
        "fmi3DeserializeFMUState returned fmi3OK and NULL"
    );
    ensure!(
        other.serialize(restored)? == blob,
        "deserialize + serialize changes the blob"
    );
    expect(
        other.set_fmu_state(restored),
        Status::Ok,
        "fmi3SetFMUState of a deserialized state",
    )?;
    other.time = taken_at;
    let second = other.run(subject.steps, 1)?;
    ensure!(
        first == second,
        "the run from the deserialized state differs"
    );

    let mut slot = session.take_fmu_state()?;
    let kept = slot;
    expect(
        session.deserialize(&blob, &mut slot),
        Status::Ok,
        "fmi3DeserializeFMUState over a state",
    )?;
    ensure!(
        slot == kept,
        "fmi3DeserializeFMUState over a state returned another pointer"
    );
    expect(session.set_fmu_state(slot), Status::Ok, "fmi3SetFMUState")?;
    ensure!(
        session.get_float64(&[0]).ok() == Some(vec![taken_at]),
        "the state deserialized over another does not hold its time"
    );
    Ok(())
}

/// A corrupted byte anywhere, a truncated or padded blob, a foreign token, another format
/// version, the FMI 2.0 blob of the same state, a payload that does not decode: refused and
/// logged, no state written, the existing state and the values unchanged; the instance is
/// Terminated, and its own FMU state brings it back.
pub(super) fn bad_serialized_states_refused(subject: &Subject) -> Result<(), String> {
    let mut session = Session::in_state(subject, State::StepMode)?;
    session.run(3, 0)?;
    let state = session.take_fmu_state()?;
    let blob = session.serialize(state)?;
    let before = session.snapshot()?;
    let mut failures = Vec::new();

    let mut bad_blobs: Vec<(String, Vec<u8>)> = Vec::new();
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
    let encode = |standard, version, identity: &str, payload: &[u8]| {
        fmu_state::encode(standard, version, identity, payload)
    };
    bad_blobs.push((
        "a foreign instantiationToken".into(),
        encode(
            fmu_state::FMI3,
            fmu_state::FORMAT_VERSION,
            "{00000000-0000-0000-0000-000000000000}",
            &payload,
        ),
    ));
    bad_blobs.push((
        "another format version".into(),
        encode(
            fmu_state::FMI3,
            fmu_state::FORMAT_VERSION + 1,
            &subject.token,
            &payload,
        ),
    ));
    bad_blobs.push((
        "the same state written as an FMI 2.0 blob".into(),
        encode(
            fmu_state::FMI2,
            fmu_state::FORMAT_VERSION,
            &subject.token,
            &payload,
        ),
    ));
    bad_blobs.push((
        "an empty payload".into(),
        encode(
            fmu_state::FMI3,
            fmu_state::FORMAT_VERSION,
            &subject.token,
            b"{}",
        ),
    ));
    let good = encode(
        fmu_state::FMI3,
        fmu_state::FORMAT_VERSION,
        &subject.token,
        &payload,
    );
    ensure!(
        good == blob,
        "the suite's encoder disagrees with the FMU's serializer"
    );
    let mut check = ptr::null_mut();
    expect(
        session.deserialize(&good, &mut check),
        Status::Ok,
        "fmi3DeserializeFMUState of a valid blob",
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
        if !session.log.has_error_of("fmi3DeserializeFMUState") {
            failures.push(format!("{what}: refused without a log line"));
        }
        let kept = existing;
        if session.deserialize(bad, &mut existing) != Status::Error || existing != kept {
            failures.push(format!(
                "{what}: over an existing state, not refused or pointer changed"
            ));
        }
    }
    match session.reported_state() {
        Ok(State::TerminatedByError) => {}
        other => failures.push(format!("after the refusals the instance is in {other:?}")),
    }
    ensure!(
        session.serialize(existing)? == existing_before,
        "a refused fmi3DeserializeFMUState changed the existing state"
    );
    ensure!(
        session.snapshot()? == before,
        "a refused fmi3DeserializeFMUState changed the instance"
    );
    expect(
        session.set_fmu_state(state),
        Status::Ok,
        "fmi3SetFMUState after the refusals",
    )?;
    if let Err(error) = expect(session.step(), Status::Ok, "fmi3DoStep after the refusals") {
        failures.push(error);
    }
    collect(failures)
}

/// FMU state pointers that this instance did not hand out are refused without being used.
pub(super) fn foreign_fmu_state_pointers_refused(subject: &Subject) -> Result<(), String> {
    let mut a = Session::in_state(subject, State::StepMode)?;
    let mut b = Session::in_state(subject, State::StepMode)?;
    let b_restorer = Restorer::take(&mut b)?;
    let a_state = a.take_fmu_state()?;
    let mut on_stack = [0u64; 8];
    let fake: sys::fmi3FMUState = on_stack.as_mut_ptr().cast();
    let mut failures = Vec::new();
    for (what, pointer) in [
        ("another instance's state", a_state),
        ("a stack address", fake),
    ] {
        b.log.clear();
        let got = b.set_fmu_state(pointer);
        if let Err(error) = refused(
            &mut b,
            got,
            "fmi3SetFMUState",
            &["not an FMU state of this instance"],
            &format!("fmi3SetFMUState of {what}"),
        ) {
            failures.push(error);
        }
        let mut slot = pointer;
        if b.free_fmu_state(&mut slot) != Status::Error || slot != pointer {
            failures.push(format!("fmi3FreeFMUState accepted {what}"));
        }
        let mut slot = pointer;
        if b.get_fmu_state(&mut slot) != Status::Error || slot != pointer {
            failures.push(format!("fmi3GetFMUState overwrote {what}"));
        }
        if b.serialized_size(pointer) != Err(Status::Error) {
            failures.push(format!("fmi3SerializedFMUStateSize accepted {what}"));
        }
        let mut slot = pointer;
        let blob = a.serialize(a_state)?;
        if b.deserialize(&blob, &mut slot) != Status::Error || slot != pointer {
            failures.push(format!("fmi3DeserializeFMUState over {what} was accepted"));
        }
        b_restorer.restore(&mut b)?;
    }
    ensure!(on_stack == [0; 8], "a foreign pointer was written through");
    expect(
        a.set_fmu_state(a_state),
        Status::Ok,
        "fmi3SetFMUState of the instance's own state",
    )?;
    collect(failures)
}

/// An instance instantiated with eventModeUsed = false never enters Event Mode, whatever FMU
/// state it is given: a state taken in Event Mode (by an instance with eventModeUsed) is
/// refused by fmi3SetFMUState, or leaves the instance out of Event Mode.
pub(super) fn fmu_state_keeps_the_instantiation_promise(subject: &Subject) -> Result<(), String> {
    if !subject.event_mode {
        return Ok(());
    }
    let mut with = Session::in_state(subject, State::EventMode)?;
    let state = with.take_fmu_state()?;
    let blob = with.serialize(state)?;
    let mut without = Session::in_state(subject, State::StepMode)?;
    let mut restored = ptr::null_mut();
    let got = without.deserialize(&blob, &mut restored);
    if got != Status::Ok {
        return Ok(());
    }
    let got = without.set_fmu_state(restored);
    if got != Status::Ok {
        return Ok(());
    }
    match without.reported_state()? {
        State::EventMode => Err(
            "an instance instantiated with eventModeUsed = false is in Event Mode after \
             fmi3SetFMUState of a state taken in Event Mode by another instance (FMI 3.0 \
             section 4.2: without eventModeUsed, Event Mode must not be entered)"
                .into(),
        ),
        _ => Ok(()),
    }
}
