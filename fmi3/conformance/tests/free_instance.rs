//! fmi3FreeInstance frees the instance and every FMU state it handed out: counted by the toy's
//! `Live` field (a test binary of its own, so that no other test creates toys meanwhile).
#![allow(clippy::unwrap_used, clippy::expect_used)]

mod toy;

use std::sync::atomic::Ordering;

use fmi3::{State, Status};
use fmi3_conformance::Session;

fmi3::export_fmu!(toy::Toy);

#[test]
fn free_instance_frees_every_copy_of_the_model() {
    let subject = toy::subject(fmi3_conformance::linked_api!());
    let live = || toy::LIVE_TOYS.load(Ordering::SeqCst);
    let before = live();
    let mut session = Session::in_state(&subject, State::StepMode).unwrap();
    assert_eq!(live(), before + 1, "one model per instance");
    for _ in 0..5 {
        session.take_fmu_state().unwrap();
    }
    let blob = {
        let state = session.take_fmu_state().unwrap();
        session.serialize(state).unwrap()
    };
    let mut restored = std::ptr::null_mut();
    assert_eq!(session.deserialize(&blob, &mut restored), Status::Ok);
    assert_eq!(live(), before + 8, "one more per FMU state");
    session.run(3, 0).unwrap();
    assert_eq!(session.reset(), Status::Ok);
    assert_eq!(
        live(),
        before + 8,
        "fmi3Reset replaces the model, keeps the FMU states"
    );
    session.free();
    assert_eq!(live(), before, "fmi3FreeInstance left models alive");
}
