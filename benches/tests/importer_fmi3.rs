//! The benchmarks' FMI 3.0 master (`fmu_benches::thin_fmi3`, on `fmi3_conformance::thin`)
//! against the packaged FMI 3.0 FMUs (`cargo fmu` first): in both exchanges it exchanges every
//! value bit-equal to `system_tests::loop_fmi3::Fmi3Loop` (the same loops on the conformance
//! suite's sessions, an independent implementation); with Event Mode and a scenario applied it
//! ends bit-equal to the FMI 2.0 thin loop on the FMI 2.0 binaries (docs/fmi3.md "The closed
//! loop": the same values, bit for bit); a refused call comes back as an error carrying the
//! FMU's log line.
#![allow(clippy::expect_used)] // a failed expectation is the test failure

use fmi3_conformance::thin::Instance;
use fmi3_conformance::Subject;
use fmu_benches::thin_fmi3::{fmi3_subject, Exchange, ThinLoopFmi3};
use fmu_benches::{packaged_fmu, ThinLoop};
use system_tests::loop_fmi3::Fmi3Loop;
use system_tests::scenario::Scenario;

/// 0.2 s of case 1 at h = 1e-4.
const STEPS: usize = 2_000;

fn subjects() -> (Subject, Subject) {
    (
        fmi3_subject("fmu_plant", None).expect("the packaged FMI 3.0 plant (run `cargo fmu`)"),
        fmi3_subject("fmu_controller", None).expect("the packaged FMI 3.0 controller"),
    )
}

/// The values the thin loop holds after a step (or after initialization), as in a trace of
/// `Fmi3Loop`: y (9) then U (3), as bits.
fn exchanged(thin: &ThinLoopFmi3<'_>) -> Vec<u64> {
    thin.measurements
        .iter()
        .chain(&thin.u)
        .map(|v| v.to_bits())
        .collect()
}

#[test]
fn the_thin_fmi3_loops_exchange_what_the_session_loops_do() {
    let (plant, controller) = subjects();
    let scenario = Scenario::builtin("case1").expect("case 1");
    let h = scenario.step_size;
    for exchange in [Exchange::EventMode, Exchange::StepMode] {
        let event_mode = exchange == Exchange::EventMode;
        let mut reference =
            Fmi3Loop::new(&plant, &controller, None, event_mode).expect("the session loop");
        for _ in 0..STEPS {
            reference.step().expect("a step of the session loop");
        }
        let trace: Vec<&[u64]> = reference.trace.chunks(12).collect();
        assert_eq!(trace.len(), STEPS);
        let mut thin = ThinLoopFmi3::new(&plant, &controller, &scenario, 1.0, exchange)
            .expect("the thin loop");
        // Jacobi: what step k exchanges is set before it (at t0, by initialization); with Event
        // Mode it is read during step k.
        if !event_mode {
            assert_eq!(exchanged(&thin), trace[0], "Step Mode, initial exchange");
        }
        // The sessions' time is the sum of the steps taken (Session::step_by), which the FMUs
        // integrate from: the thin loop is given the same communication points here (an ulp
        // from k h after a few steps).
        let mut time = 0.0;
        for k in 0..STEPS {
            thin.step(time, h).expect("a step of the thin loop");
            time += h;
            let expected = if event_mode {
                Some(trace[k])
            } else {
                trace.get(k + 1).copied()
            };
            if let Some(expected) = expected {
                assert_eq!(exchanged(&thin), expected, "{exchange:?}, step {k}");
            }
        }
    }
}

#[test]
fn the_event_mode_loop_ends_where_the_fmi2_thin_loop_does() {
    let (plant3, controller3) = subjects();
    let plant2 = fmi2_conformance::thin::Fmu::load(&packaged_fmu("fmu_plant").expect("plant"))
        .expect("the FMI 2.0 plant");
    let controller2 =
        fmi2_conformance::thin::Fmu::load(&packaged_fmu("fmu_controller").expect("controller"))
            .expect("the FMI 2.0 controller");
    // Case 2 sets arrays in both sections (q0; a_u, a_l, a_o); a Boolean and an Enumeration
    // are added so that every setter of apply_section_fmi3 is used.
    let case2 = Scenario::builtin("case2").expect("case 2");
    let mut scenario = case2.clone();
    scenario
        .plant
        .insert("enable_f".to_owned(), toml::Value::Boolean(false));
    scenario
        .controller
        .insert("adaptation_method".to_owned(), toml::Value::Integer(1));
    let (h, stop) = (scenario.step_size, scenario.stop_time);
    let run3 = |scenario: &Scenario| {
        let mut thin =
            ThinLoopFmi3::new(&plant3, &controller3, scenario, stop, Exchange::EventMode)
                .expect("FMI 3.0 thin loop");
        thin.run(0, h).expect("the initial measurement");
        let q_initial = thin.q();
        thin.run(STEPS, h).expect("FMI 3.0 thin loop runs");
        (q_initial, thin.q())
    };
    let (q_initial, q3) = run3(&scenario);
    // Case 2 applied: its q0, not the FMU default (case 1's).
    assert_eq!(q_initial, [-0.1, 0.1, -0.1]);
    let mut thin2 =
        ThinLoop::new(&plant2, &controller2, &scenario, stop).expect("FMI 2.0 thin loop");
    thin2.run(STEPS, h).expect("FMI 2.0 thin loop runs");
    // The same model code and the same values exchanged in the same order: bit-equal.
    assert_eq!(q3.map(f64::to_bits), thin2.q().map(f64::to_bits));
    // And the added Boolean and Enumeration were set: without them the loop ends elsewhere.
    let (_, q_case2) = run3(&case2);
    assert_ne!(
        q3, q_case2,
        "enable_f and adaptation_method changed nothing"
    );
}

#[test]
fn a_refused_fmi3_call_reports_the_fmus_log() {
    let (plant, _) = subjects();
    let mut instance = Instance::instantiate(&plant, "early", false).expect("instantiate");
    // fmi3DoStep in Instantiated is an illegal call: fmi3Error, logged by the runtime.
    let error = instance
        .do_step(0.0, 1e-4)
        .expect_err("DoStep before initialization");
    assert!(
        error.contains("[early] fmi3DoStep returned fmi3Error")
            && error.contains("the FMU logged:")
            && error.contains("illegal call in state Instantiated"),
        "{error}"
    );
    // A value reference that is not the plant's: refused by the FMU, its message returned.
    let mut instance = Instance::instantiate(&plant, "unknown", false).expect("instantiate");
    instance
        .enter_initialization(0.0, None)
        .expect("initialization");
    let unknown = plant.unknown_vr();
    let error = instance
        .set_float64(&[unknown], &[1.0])
        .expect_err("an unknown value reference");
    assert!(
        error.contains("[unknown] fmi3SetFloat64 returned fmi3Error")
            && error.contains(&format!("value reference {unknown} is not a variable")),
        "{error}"
    );
}
