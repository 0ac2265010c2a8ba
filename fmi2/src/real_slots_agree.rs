//! fmi2SetReal's fast path decides as the general one: for every Real scalar of both shipped
//! tables, in every state where fmi2SetReal may be called, and for values on both sides of every
//! rule, [`model_description::fmi2::RealSlot::accepts`] is `true` exactly when
//! [`fmu_runtime::engine::Core::check_set`] accepts the value; and a slot reads and writes the
//! element the general accessors do.

use std::f64::consts::FRAC_PI_2;

use fmu_runtime::engine::{Core, Mode, SetSinceStep};
use model_description::{FmuModel, Value};

use crate::state::State;
use crate::values::Real;

/// Values around every rule of the tables (0, signs, both sides of the |q0[2]| < pi/2 - 1e-6
/// bound, small and large magnitudes) and the non-finite ones.
const PROBES: [f64; 16] = [
    0.0,
    -0.0,
    1e-300,
    -1e-300,
    0.5,
    -0.5,
    1.0,
    -1.0,
    FRAC_PI_2 - 2e-6,
    -(FRAC_PI_2 - 5e-7),
    2.0,
    1e300,
    -1e300,
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
];

fn agree<M: FmuModel + Clone>() {
    let table = M::table();
    let view = table.fmi2();
    let slots = table.fmi2_reals();
    let reals: Vec<_> = view
        .scalars()
        .iter()
        .filter(|s| s.base_type == model_description::BaseType::Real)
        .collect();
    assert_eq!(slots.len(), reals.len(), "one slot per Real scalar");
    for state in [
        State::Instantiated,
        State::InitializationMode,
        State::StepComplete,
    ] {
        let core = Core {
            state,
            time: 0.0,
            start_time: 0.0,
            stop_time: None,
            dirty: true,
            set_since_step: SetSinceStep::Nothing,
            model: (table.default_instance)(),
        };
        for scalar in &reals {
            let slot = &slots[scalar.value_reference as usize];
            let variable = &table.variables()[scalar.variable];
            assert_eq!(slot.element, scalar.element, "{}", scalar.name);
            let start = match &variable.value {
                Value::Real { access, .. } => (access.get)(&core.model, scalar.element),
                _ => panic!("{} is not a Real", scalar.name),
            };
            assert_eq!(
                (slot.get)(&core.model, slot.element).to_bits(),
                start.to_bits(),
                "{}",
                scalar.name
            );
            for value in PROBES.into_iter().chain([start, start * 1.5, -start]) {
                let general = core
                    .check_set::<Real>(variable, scalar.element, value, || scalar.name.clone())
                    .is_ok();
                let fast = slot.accepts(value, state.accepts_fixed_parameters());
                assert_eq!(fast, general, "{} = {value} in {state}", scalar.name);
            }
        }
    }
}

#[test]
fn the_plants_real_slots_decide_as_check_set() {
    agree::<plant_fmu::PlantFmu>();
}

#[test]
fn the_controllers_real_slots_decide_as_check_set() {
    agree::<controller_fmu::ControllerFmu>();
}
