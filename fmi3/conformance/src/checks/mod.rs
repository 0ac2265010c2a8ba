//! The checks of the suite. Each takes the subject, creates its own instances, and returns
//! `Err` with what went wrong (and the FMU's log when it helps).
//!
//! FMI 3.0 ends a run at every fmi3Error: after a refusal the instance is Terminated (only
//! fmi3Get*, FMU states, fmi3SetDebugLogging, fmi3Reset and fmi3FreeInstance accepted), so a
//! check that provokes one refusal after another brings the instance back in between with an
//! FMU state taken before ([`Restorer`]) or uses a new instance.

mod arguments;
mod calling_sequence;
mod event_mode;
mod failures;
mod fmu_states;
mod harness;
mod instances;
mod logging;
mod time;
mod value_references;
mod values;

pub use calling_sequence::{expected_when_allowed, state_after, unsupported};
pub use harness::reachable;
pub use instances::foreign_instance_handles_refused;

use crate::Check;
#[cfg(doc)]
use harness::Restorer;

/// Every check, by name.
pub const CHECKS: &[(&str, Check)] = &[
    ("version", instances::version),
    ("instantiate_refusals", instances::instantiate_refusals),
    (
        "illegal_calls_from_the_table",
        calling_sequence::illegal_calls_from_the_table,
    ),
    (
        "allowed_calls_from_the_table",
        calling_sequence::allowed_calls_from_the_table,
    ),
    (
        "null_and_foreign_instances",
        arguments::null_and_foreign_instances,
    ),
    ("null_arguments", arguments::null_arguments),
    (
        "empty_arrays_with_null_pointers",
        arguments::empty_arrays_with_null_pointers,
    ),
    (
        "value_counts_match_the_elements",
        value_references::value_counts_match_the_elements,
    ),
    (
        "unknown_value_references",
        value_references::unknown_value_references,
    ),
    (
        "time_is_value_reference_0",
        values::time_is_value_reference_0,
    ),
    (
        "absent_types_refused",
        value_references::absent_types_refused,
    ),
    (
        "non_finite_values_refused",
        values::non_finite_values_refused,
    ),
    ("value_rules", values::value_rules),
    (
        "set_rules_by_causality_and_variability",
        values::set_rules_by_causality_and_variability,
    ),
    (
        "reset_restores_a_fresh_instance",
        instances::reset_restores_a_fresh_instance,
    ),
    ("fmu_state_round_trip", fmu_states::fmu_state_round_trip),
    (
        "fmu_state_overwrite_and_free",
        fmu_states::fmu_state_overwrite_and_free,
    ),
    (
        "serialized_state_round_trip",
        fmu_states::serialized_state_round_trip,
    ),
    (
        "bad_serialized_states_refused",
        fmu_states::bad_serialized_states_refused,
    ),
    (
        "foreign_fmu_state_pointers_refused",
        fmu_states::foreign_fmu_state_pointers_refused,
    ),
    (
        "get_after_set_in_step_mode",
        values::get_after_set_in_step_mode,
    ),
    (
        "get_after_set_survives_fmu_states",
        values::get_after_set_survives_fmu_states,
    ),
    ("event_mode_feedthrough", event_mode::event_mode_feedthrough),
    (
        "enter_event_mode_needs_event_mode_used",
        event_mode::enter_event_mode_needs_event_mode_used,
    ),
    (
        "fmu_state_keeps_the_instantiation_promise",
        fmu_states::fmu_state_keeps_the_instantiation_promise,
    ),
    (
        "two_instances_interleaved",
        instances::two_instances_interleaved,
    ),
    ("instances_in_threads", instances::instances_in_threads),
    ("do_step_time_rule", time::do_step_time_rule),
    (
        "enter_initialization_mode_experiment_rule",
        time::enter_initialization_mode_experiment_rule,
    ),
    ("debug_logging", logging::debug_logging),
    (
        "hash_escaping_and_no_printf",
        logging::hash_escaping_and_no_printf,
    ),
    (
        "unsupported_functions_name_their_flag",
        calling_sequence::unsupported_functions_name_their_flag,
    ),
    (
        "outputs_after_a_refusal_are_those_of_the_current_state",
        failures::outputs_after_a_refusal_are_those_of_the_current_state,
    ),
    (
        "failed_computation_terminates_keeping_the_last_good_values",
        failures::failed_computation_terminates_keeping_the_last_good_values,
    ),
    (
        "panic_is_fatal_and_contained",
        failures::panic_is_fatal_and_contained,
    ),
];
