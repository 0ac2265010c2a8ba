//! The plant keeps the promise of `FmuModel::TRANSACTIONAL`: `update_outputs` and `do_step`
//! leave the model unchanged whenever they return `Err`, so the runtime may call them in place.
//! Checked on the failures the plant knows (targeted) and on random models, many of which fail.

use model_description::{FmuModel, Phase};
use plant_fmu::PlantFmu;
use plant_model::{Vec3, Q2_LIMIT};
use proptest::prelude::*;

/// Every bit of the model, NaN included (`PartialEq` would call NaN unequal to itself).
fn bits(model: &PlantFmu) -> String {
    format!("{model:?}")
}

/// Runs `call` on a copy: when it fails, the copy must be bit-equal to the original.
fn unchanged_on_failure(model: &PlantFmu, call: impl FnOnce(&mut PlantFmu) -> bool) -> bool {
    let mut copy = *model;
    let failed = !call(&mut copy);
    if failed {
        assert_eq!(bits(&copy), bits(model), "a failed call changed the model");
    }
    failed
}

fn initialized() -> PlantFmu {
    let mut model = PlantFmu::default();
    assert!(model.exit_initialization(0.0).is_ok());
    model
}

#[test]
fn the_plant_promises_it() {
    const { assert!(PlantFmu::TRANSACTIONAL) };
}

#[test]
fn targeted_failures_change_nothing() {
    let step = |time: f64, h: f64| move |m: &mut PlantFmu| m.do_step(time, h).is_ok();
    // |q2| at the singularity of M.
    let mut singular = initialized();
    singular.state.q[1] = Q2_LIMIT;
    assert!(unchanged_on_failure(&singular, step(0.0, 1e-4)));
    // Heading for it fast.
    let mut heading = initialized();
    heading.state.q[1] = Q2_LIMIT - 1e-9;
    heading.state.qd[1] = 100.0;
    assert!(unchanged_on_failure(&heading, step(0.0, 1e-4)));
    // A non-finite input, a non-finite state.
    let mut input = initialized();
    input.inputs.u[2] = f64::INFINITY;
    assert!(unchanged_on_failure(&input, step(0.0, 1e-4)));
    let mut state = initialized();
    state.state.i[0] = f64::NAN;
    assert!(unchanged_on_failure(&state, step(0.0, 1e-4)));
    // A step longer than the sub-step budget covers.
    let mut budget = initialized();
    budget.params.integrator.max_substep = 5e-324;
    assert!(unchanged_on_failure(&budget, step(0.0, 1e-4)));
    // Bad steps.
    for (time, h) in [
        (0.0, -1e-4),
        (0.0, f64::NAN),
        (f64::NAN, 1e-4),
        (1e17, 1e-4),
    ] {
        assert!(unchanged_on_failure(&initialized(), step(time, h)));
    }
    // The torque K_N I overflows after the step.
    let mut torque = initialized();
    torque.params.kn = Vec3::repeat(1e308);
    torque.state.i = Vec3::repeat(1.0);
    assert!(unchanged_on_failure(&torque, step(0.0, 1e-4)));
    // Outputs in initialization: the initial torque overflows.
    let mut initial = PlantFmu::default();
    initial.params.kn[1] = 1e300;
    initial.initial.i[1] = 1e10;
    assert!(unchanged_on_failure(&initial, |m| m
        .update_outputs(0.0, Phase::Initialization)
        .is_ok()));
}

fn extreme() -> impl Strategy<Value = f64> {
    prop_oneof![
        -2.0..2.0,
        -1e6..1e6,
        Just(0.0),
        Just(f64::INFINITY),
        Just(f64::NAN),
        Just(1e308),
        Just(-1e-320),
    ]
}

fn vec3() -> impl Strategy<Value = Vec3> {
    (extreme(), extreme(), extreme()).prop_map(|(a, b, c)| Vec3::new(a, b, c))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(3000))]

    /// Random states, inputs, torque constants and steps: whenever a step or an output refresh
    /// fails, the model is exactly as before.
    #[test]
    fn random_failures_change_nothing(
        q in vec3(), qd in vec3(), i in vec3(), u in vec3(), f_ext in vec3(), kn in vec3(),
        time in prop_oneof![Just(0.0), 0.0..10.0, Just(1e17)],
        h in prop_oneof![Just(1e-4), 1e-6..1e-2, Just(0.0), Just(-1e-4), Just(f64::NAN)],
        max_substep in prop_oneof![Just(1e-3), Just(1e-12), Just(5e-324)],
    ) {
        let mut model = initialized();
        model.state.q = q;
        model.state.qd = qd;
        model.state.i = i;
        model.inputs.u = u;
        model.inputs.f_ext = f_ext;
        model.params.kn = kn;
        model.params.integrator.max_substep = max_substep;
        model.initial = model.state;
        unchanged_on_failure(&model, |m| m.do_step(time, h).is_ok());
        unchanged_on_failure(&model, |m| m.update_outputs(time, Phase::Initialization).is_ok());
        unchanged_on_failure(&model, |m| m.update_outputs(time, Phase::Stepping).is_ok());
    }
}
