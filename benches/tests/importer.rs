//! The benchmarks' importer (`fmi2_conformance::thin`) against the packaged FMUs (`cargo fmu`
//! first): what it reads from the archive agrees with the FMUs' own variable tables, a refused
//! call comes back as an error carrying the FMU's log line, and its closed loop (`ThinLoop`,
//! scenario sections applied by `apply_section`) steps bit-equal to the one of
//! `system_tests::master` on the `fmi` crate's importer, an independent implementation.
#![allow(clippy::expect_used)] // a failed expectation is the test failure

use controller_fmu::ControllerFmu;
use fmi2::FmuModel;
use fmi2_conformance::thin::{Fmu, Scalar};
use fmu_benches::{measured, packaged_fmu, per_joint, ThinLoop};
use plant_fmu::PlantFmu;
use system_tests::master::{ClosedLoop, Unit};
use system_tests::scenario::Scenario;

fn load(model_identifier: &str) -> Fmu {
    let path = packaged_fmu(model_identifier).expect("the packaged FMU (run `cargo fmu`)");
    Fmu::load(&path).expect("the importer loads it")
}

/// The value references the table gives `names`.
fn table_vrs<M>(table: &model_description::VariableTable<M>, names: &[String]) -> Vec<u32> {
    names
        .iter()
        .map(|name| {
            table
                .fmi2()
                .find(name)
                .map(|(_, scalar)| scalar.value_reference)
                .unwrap_or_else(|| panic!("{name} is not in the table"))
        })
        .collect()
}

#[test]
fn the_description_read_agrees_with_the_tables() {
    let plant = load("fmu_plant");
    let controller = load("fmu_controller");
    assert_eq!(plant.model_identifier, "fmu_plant");
    assert_eq!(controller.model_identifier, "fmu_controller");
    assert_eq!(plant.guid, fmi2::guid::<PlantFmu>());
    assert_eq!(controller.guid, fmi2::guid::<ControllerFmu>());
    for names in [measured(), per_joint("U")] {
        assert_eq!(
            plant.reals(&names).expect("plant Reals"),
            table_vrs(PlantFmu::table(), &names)
        );
        assert_eq!(
            controller.reals(&names).expect("controller Reals"),
            table_vrs(ControllerFmu::table(), &names)
        );
    }
    let not_real = plant.reals(&["no_such_variable".to_owned()]);
    assert!(not_real.is_err_and(|e| e.contains("no_such_variable")));
}

#[test]
fn a_refused_call_reports_the_fmus_log() {
    let plant = load("fmu_plant");
    let mut instance = plant.instantiate("early").expect("instantiate");
    // fmi2DoStep in Instantiated is an illegal call: fmi2Error, logged by the runtime.
    let error = instance
        .do_step(0.0, 1e-4)
        .expect_err("DoStep before initialization");
    assert!(
        error.contains("[early] fmi2DoStep returned fmi2Error")
            && error.contains("illegal call in state Instantiated"),
        "{error}"
    );
    // A value of the wrong type is refused before any call.
    let error = instance
        .set_by_name("q0[1]", Scalar::Boolean(true))
        .expect_err("a Boolean for a Real");
    assert!(error.contains("q0[1]"), "{error}");
    instance.enter_initialization(1.0).expect("initialization");
    instance
        .set_by_name("q0[1]", Scalar::Real(-1.0))
        .expect("a Real for a Real");
    instance.exit_initialization().expect("exit initialization");
    instance.do_step(0.0, 1e-4).expect("a step");
}

#[test]
fn the_thin_loop_steps_as_the_fmi_crate_master_does() {
    // Case 2 has entries in both sections, so apply_section is exercised; 2 000 steps of it.
    let scenario = Scenario::builtin("case2").expect("case 2");
    let (h, steps) = (scenario.step_size, 2_000);
    let stop_time = scenario.stop_time;
    let (plant, controller) = (load("fmu_plant"), load("fmu_controller"));
    let mut thin = ThinLoop::new(&plant, &controller, &scenario, stop_time).expect("thin loop");
    // The scenario applied: case 2 starts at its own q0, not at the FMU default (case 1's).
    thin.run(0, h).expect("the initial measurement");
    assert_eq!(thin.q(), [-0.1, 0.1, -0.1]);
    thin.run(steps, h).expect("thin loop runs");

    let plant_unit = Unit::load("fmu_plant").expect("plant");
    let controller_unit = Unit::load("fmu_controller").expect("controller");
    let mut reference =
        ClosedLoop::new(&plant_unit, &controller_unit, &scenario, stop_time).expect("master");
    for k in 0..steps {
        reference.measure().expect("measure");
        reference.actuate().expect("actuate");
        reference.step_both(k as f64 * h, h).expect("step");
    }
    reference.measure().expect("measure");
    // The same FMUs, calls, values and order: bit-equal, not merely close.
    let (q_reference, _) = reference.latest();
    assert_eq!(thin.q().map(f64::to_bits), q_reference.map(f64::to_bits));
}
