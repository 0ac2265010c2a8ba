//! The controller keeps the promise of `FmuModel::TRANSACTIONAL`: `update_outputs` and
//! `do_step` leave the model unchanged whenever they return `Err`, so the runtime may call them
//! in place. Checked on the failures the controller knows (targeted) and on random models, many
//! of which fail.

use controller_fmu::ControllerFmu;
use controller_model::{AdaptationMethod, Vec3};
use model_description::{FmuModel, Phase};
use proptest::prelude::*;

/// Every bit of the model, NaN included (`PartialEq` would call NaN unequal to itself).
fn bits(model: &ControllerFmu) -> String {
    format!("{model:?}")
}

/// Runs `call` on a copy: when it fails, the copy must be bit-equal to the original.
fn unchanged_on_failure(
    model: &ControllerFmu,
    call: impl FnOnce(&mut ControllerFmu) -> bool,
) -> bool {
    let mut copy = *model;
    let failed = !call(&mut copy);
    if failed {
        assert_eq!(bits(&copy), bits(model), "a failed call changed the model");
    }
    failed
}

fn initialized() -> ControllerFmu {
    let mut model = ControllerFmu::default();
    assert!(model.exit_initialization(0.0).is_ok());
    model
}

#[test]
fn the_controller_promises_it() {
    const { assert!(ControllerFmu::TRANSACTIONAL) };
}

#[test]
fn targeted_failures_change_nothing() {
    let outputs = |time: f64, phase: Phase| {
        move |m: &mut ControllerFmu| m.update_outputs(time, phase).is_ok()
    };
    // A joint outside its bounds, at the start and later; with inputs set and never set.
    for measured in [false, true] {
        let mut outside = initialized();
        outside.measurement.q = Vec3::new(5.0, 0.0, 0.0);
        outside.measured = measured;
        assert!(unchanged_on_failure(
            &outside,
            outputs(0.0, Phase::Stepping)
        ));
        assert!(unchanged_on_failure(
            &outside,
            outputs(1.0, Phase::Stepping)
        ));
        assert!(unchanged_on_failure(
            &outside,
            outputs(0.0, Phase::Initialization)
        ));
    }
    // A non-finite measurement.
    let mut nan = initialized();
    nan.measurement.qd[2] = f64::NAN;
    assert!(unchanged_on_failure(&nan, outputs(0.5, Phase::Stepping)));
    // Initial weights whose norm is not representable.
    let mut weights = ControllerFmu::default();
    weights.params.w1_0 = 1e308;
    assert!(unchanged_on_failure(
        &weights,
        outputs(0.0, Phase::Initialization)
    ));
    // Bounds that do not enclose an external reference.
    let mut bounds = initialized();
    bounds.params.external_reference = true;
    bounds.external.k_upper = Vec3::repeat(-1.0);
    assert!(unchanged_on_failure(&bounds, outputs(0.0, Phase::Stepping)));
    // The adaptive states overflow over a step (Euler with huge gains).
    let mut overflow = initialized();
    overflow.params.adaptation = AdaptationMethod::ExplicitEuler;
    overflow.params.gamma1 = 1e300;
    overflow.params.sigma1 = 1e300;
    overflow.measurement.q = Vec3::new(-1.8, 0.8, -0.6);
    assert!(overflow.update_outputs(0.0, Phase::Stepping).is_ok());
    assert!(unchanged_on_failure(&overflow, |m| m
        .do_step(0.0, 1e-4)
        .is_ok()));
}

#[test]
fn the_hold_factors_follow_the_step_size_and_the_gains() {
    // Bit-equal to the uncached law whatever the sequence of step sizes and tuned gains.
    let mut cached = initialized();
    cached.measurement.q = Vec3::new(-1.8, 0.8, -0.6);
    for (k, (h, gamma1)) in [
        (1e-4, 100.0),
        (1e-4, 100.0),
        (2e-4, 100.0),
        (2e-4, 50.0),
        (1e-4, 50.0),
    ]
    .into_iter()
    .enumerate()
    {
        let time = k as f64 * 1e-4;
        cached.params.gamma1 = gamma1;
        assert!(cached.update_outputs(time, Phase::Stepping).is_ok());
        let expected = controller_model::advance_adaptation(
            &cached.params,
            &cached.adaptive,
            &cached.output,
            h,
        );
        assert!(cached.do_step(time, h).is_ok());
        assert_eq!(
            format!("{:?}", cached.adaptive),
            format!("{expected:?}"),
            "step {k}"
        );
    }
}

fn extreme() -> impl Strategy<Value = f64> {
    prop_oneof![
        -3.0..3.0,
        -1e6..1e6,
        Just(0.0),
        Just(f64::INFINITY),
        Just(f64::NAN),
        Just(1e308),
        Just(1e-300),
    ]
}

fn vec3() -> impl Strategy<Value = Vec3> {
    (extreme(), extreme(), extreme()).prop_map(|(a, b, c)| Vec3::new(a, b, c))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(3000))]

    /// Random measurements, gains, weights and steps: whenever an output refresh or a step
    /// fails, the model is exactly as before.
    #[test]
    fn random_failures_change_nothing(
        q in vec3(), qd in vec3(), i in vec3(), kn in vec3(), k1 in vec3(),
        gamma1 in extreme(), sigma1 in extreme(), w1_0 in extreme(),
        euler in any::<bool>(), measured in any::<bool>(),
        time in prop_oneof![Just(0.0), 0.0..10.0],
        h in prop_oneof![Just(1e-4), 1e-6..1.0, Just(1e300)],
    ) {
        let mut model = initialized();
        model.measurement.q = q;
        model.measurement.qd = qd;
        model.measurement.i = i;
        model.measured = measured;
        model.params.kn = kn;
        model.params.k1 = k1;
        model.params.gamma1 = gamma1;
        model.params.sigma1 = sigma1;
        model.params.w1_0 = w1_0;
        if euler {
            model.params.adaptation = AdaptationMethod::ExplicitEuler;
        }
        unchanged_on_failure(&model, |m| m.update_outputs(time, Phase::Initialization).is_ok());
        let refreshed = unchanged_on_failure(&model, |m| m.update_outputs(time, Phase::Stepping).is_ok());
        if !refreshed {
            let mut stepped = model;
            if stepped.update_outputs(time, Phase::Stepping).is_ok() {
                unchanged_on_failure(&stepped, |m| m.do_step(time, h).is_ok());
            }
        }
    }
}
