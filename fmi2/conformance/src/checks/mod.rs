//! The checks of the suite, by theme. Each takes the subject, creates its own instances, and
//! returns `Err` with what went wrong (and the FMU's log when it helps).

mod arguments;
mod calling_sequence;
mod failures;
mod fmu_states;
mod harness;
mod instances;
mod logging;
mod status_functions;
mod time;
mod values;

pub use instances::foreign_instance_handles_refused;

use crate::Check;

/// Every check, by name.
pub const CHECKS: &[(&str, Check)] = &[
    ("version_and_platform", instances::version_and_platform),
    ("instantiate_refusals", instances::instantiate_refusals),
    (
        "illegal_calls_from_the_table",
        calling_sequence::illegal_calls_from_the_table,
    ),
    (
        "allowed_calls_from_the_table",
        calling_sequence::allowed_calls_from_the_table,
    ),
    ("null_arguments", arguments::null_arguments),
    (
        "empty_arrays_with_null_pointers",
        arguments::empty_arrays_with_null_pointers,
    ),
    (
        "unknown_value_references",
        arguments::unknown_value_references,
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
    ("outputs_are_up_to_date", values::outputs_are_up_to_date),
    (
        "two_instances_interleaved",
        instances::two_instances_interleaved,
    ),
    ("instances_in_threads", instances::instances_in_threads),
    ("do_step_time_rule", time::do_step_time_rule),
    ("setup_experiment_rule", time::setup_experiment_rule),
    ("debug_logging", logging::debug_logging),
    (
        "percent_escaping_and_callback_arguments",
        logging::percent_escaping_and_callback_arguments,
    ),
    ("status_functions", status_functions::status_functions),
    (
        "unsupported_functions_name_their_flag",
        status_functions::unsupported_functions_name_their_flag,
    ),
    (
        "failed_computation_enters_error_state",
        failures::failed_computation_enters_error_state,
    ),
    (
        "panic_is_fatal_and_contained",
        failures::panic_is_fatal_and_contained,
    ),
];
