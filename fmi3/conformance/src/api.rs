//! The 75 FMI 3.0 functions of an FMU under test, linked in or loaded from a shared library.

use std::ffi::OsStr;
use std::fmt::Display;
use std::sync::Arc;

use fmi_sys::fmi3 as sys;

/// The function type inside an fmi-sys `Option<fn>` typedef.
pub trait Inner {
    type F;
}

impl<T> Inner for Option<T> {
    type F = T;
}

/// The function pointer type of an fmi-sys typedef: `Of<fmi3DoStepTYPE>`.
pub type Of<T> = <T as Inner>::F;

/// Calls `$callback!` with the list of every function of `fmi3Functions.h`, in its order, as
/// `field: C name: fmi-sys typedef`: the one list the struct, the loader and
/// [`linked_api!`](crate::linked_api) are made from.
#[doc(hidden)]
#[macro_export]
macro_rules! for_each_fmi3_function {
    ($($callback:tt)*) => {
        $($callback)*! {
            get_version: fmi3GetVersion: fmi3GetVersionTYPE,
            set_debug_logging: fmi3SetDebugLogging: fmi3SetDebugLoggingTYPE,
            instantiate_model_exchange: fmi3InstantiateModelExchange: fmi3InstantiateModelExchangeTYPE,
            instantiate_co_simulation: fmi3InstantiateCoSimulation: fmi3InstantiateCoSimulationTYPE,
            instantiate_scheduled_execution: fmi3InstantiateScheduledExecution: fmi3InstantiateScheduledExecutionTYPE,
            free_instance: fmi3FreeInstance: fmi3FreeInstanceTYPE,
            enter_initialization_mode: fmi3EnterInitializationMode: fmi3EnterInitializationModeTYPE,
            exit_initialization_mode: fmi3ExitInitializationMode: fmi3ExitInitializationModeTYPE,
            enter_event_mode: fmi3EnterEventMode: fmi3EnterEventModeTYPE,
            terminate: fmi3Terminate: fmi3TerminateTYPE,
            reset: fmi3Reset: fmi3ResetTYPE,
            get_float32: fmi3GetFloat32: fmi3GetFloat32TYPE,
            get_float64: fmi3GetFloat64: fmi3GetFloat64TYPE,
            get_int8: fmi3GetInt8: fmi3GetInt8TYPE,
            get_uint8: fmi3GetUInt8: fmi3GetUInt8TYPE,
            get_int16: fmi3GetInt16: fmi3GetInt16TYPE,
            get_uint16: fmi3GetUInt16: fmi3GetUInt16TYPE,
            get_int32: fmi3GetInt32: fmi3GetInt32TYPE,
            get_uint32: fmi3GetUInt32: fmi3GetUInt32TYPE,
            get_int64: fmi3GetInt64: fmi3GetInt64TYPE,
            get_uint64: fmi3GetUInt64: fmi3GetUInt64TYPE,
            get_boolean: fmi3GetBoolean: fmi3GetBooleanTYPE,
            get_string: fmi3GetString: fmi3GetStringTYPE,
            get_binary: fmi3GetBinary: fmi3GetBinaryTYPE,
            get_clock: fmi3GetClock: fmi3GetClockTYPE,
            set_float32: fmi3SetFloat32: fmi3SetFloat32TYPE,
            set_float64: fmi3SetFloat64: fmi3SetFloat64TYPE,
            set_int8: fmi3SetInt8: fmi3SetInt8TYPE,
            set_uint8: fmi3SetUInt8: fmi3SetUInt8TYPE,
            set_int16: fmi3SetInt16: fmi3SetInt16TYPE,
            set_uint16: fmi3SetUInt16: fmi3SetUInt16TYPE,
            set_int32: fmi3SetInt32: fmi3SetInt32TYPE,
            set_uint32: fmi3SetUInt32: fmi3SetUInt32TYPE,
            set_int64: fmi3SetInt64: fmi3SetInt64TYPE,
            set_uint64: fmi3SetUInt64: fmi3SetUInt64TYPE,
            set_boolean: fmi3SetBoolean: fmi3SetBooleanTYPE,
            set_string: fmi3SetString: fmi3SetStringTYPE,
            set_binary: fmi3SetBinary: fmi3SetBinaryTYPE,
            set_clock: fmi3SetClock: fmi3SetClockTYPE,
            get_number_of_variable_dependencies: fmi3GetNumberOfVariableDependencies: fmi3GetNumberOfVariableDependenciesTYPE,
            get_variable_dependencies: fmi3GetVariableDependencies: fmi3GetVariableDependenciesTYPE,
            get_fmu_state: fmi3GetFMUState: fmi3GetFMUStateTYPE,
            set_fmu_state: fmi3SetFMUState: fmi3SetFMUStateTYPE,
            free_fmu_state: fmi3FreeFMUState: fmi3FreeFMUStateTYPE,
            serialized_fmu_state_size: fmi3SerializedFMUStateSize: fmi3SerializedFMUStateSizeTYPE,
            serialize_fmu_state: fmi3SerializeFMUState: fmi3SerializeFMUStateTYPE,
            deserialize_fmu_state: fmi3DeserializeFMUState: fmi3DeserializeFMUStateTYPE,
            get_directional_derivative: fmi3GetDirectionalDerivative: fmi3GetDirectionalDerivativeTYPE,
            get_adjoint_derivative: fmi3GetAdjointDerivative: fmi3GetAdjointDerivativeTYPE,
            enter_configuration_mode: fmi3EnterConfigurationMode: fmi3EnterConfigurationModeTYPE,
            exit_configuration_mode: fmi3ExitConfigurationMode: fmi3ExitConfigurationModeTYPE,
            get_interval_decimal: fmi3GetIntervalDecimal: fmi3GetIntervalDecimalTYPE,
            get_interval_fraction: fmi3GetIntervalFraction: fmi3GetIntervalFractionTYPE,
            get_shift_decimal: fmi3GetShiftDecimal: fmi3GetShiftDecimalTYPE,
            get_shift_fraction: fmi3GetShiftFraction: fmi3GetShiftFractionTYPE,
            set_interval_decimal: fmi3SetIntervalDecimal: fmi3SetIntervalDecimalTYPE,
            set_interval_fraction: fmi3SetIntervalFraction: fmi3SetIntervalFractionTYPE,
            set_shift_decimal: fmi3SetShiftDecimal: fmi3SetShiftDecimalTYPE,
            set_shift_fraction: fmi3SetShiftFraction: fmi3SetShiftFractionTYPE,
            evaluate_discrete_states: fmi3EvaluateDiscreteStates: fmi3EvaluateDiscreteStatesTYPE,
            update_discrete_states: fmi3UpdateDiscreteStates: fmi3UpdateDiscreteStatesTYPE,
            enter_continuous_time_mode: fmi3EnterContinuousTimeMode: fmi3EnterContinuousTimeModeTYPE,
            completed_integrator_step: fmi3CompletedIntegratorStep: fmi3CompletedIntegratorStepTYPE,
            set_time: fmi3SetTime: fmi3SetTimeTYPE,
            set_continuous_states: fmi3SetContinuousStates: fmi3SetContinuousStatesTYPE,
            get_continuous_state_derivatives: fmi3GetContinuousStateDerivatives: fmi3GetContinuousStateDerivativesTYPE,
            get_event_indicators: fmi3GetEventIndicators: fmi3GetEventIndicatorsTYPE,
            get_continuous_states: fmi3GetContinuousStates: fmi3GetContinuousStatesTYPE,
            get_nominals_of_continuous_states: fmi3GetNominalsOfContinuousStates: fmi3GetNominalsOfContinuousStatesTYPE,
            get_number_of_event_indicators: fmi3GetNumberOfEventIndicators: fmi3GetNumberOfEventIndicatorsTYPE,
            get_number_of_continuous_states: fmi3GetNumberOfContinuousStates: fmi3GetNumberOfContinuousStatesTYPE,
            enter_step_mode: fmi3EnterStepMode: fmi3EnterStepModeTYPE,
            get_output_derivatives: fmi3GetOutputDerivatives: fmi3GetOutputDerivativesTYPE,
            do_step: fmi3DoStep: fmi3DoStepTYPE,
            activate_model_partition: fmi3ActivateModelPartition: fmi3ActivateModelPartitionTYPE,
        }
    };
}

macro_rules! define_symbols {
    ($($field:ident: $name:ident: $typedef:ident,)*) => {
        /// Every FMI 3.0 function, typed by the fmi-sys typedefs.
        #[derive(Clone, Copy)]
        pub struct Symbols {
            $(pub $field: Of<sys::$typedef>,)*
        }

        /// The C names, in the header's order (the order of `fmi3::state::TABLE`).
        pub const NAMES: [&str; 75] = [$(stringify!($name),)*];

        fn load_symbols(binding: &sys::Fmi3Binding) -> Result<Symbols, String> {
            Ok(Symbols {
                $($field: symbol(&binding.$name, stringify!($name))?,)*
            })
        }
    };
}

for_each_fmi3_function!(define_symbols);

/// The functions, and the library they come from (kept loaded as long as any clone lives).
#[derive(Clone)]
pub struct Api {
    symbols: Symbols,
    library: Option<Arc<sys::Fmi3Binding>>,
}

impl std::ops::Deref for Api {
    type Target = Symbols;
    fn deref(&self) -> &Symbols {
        &self.symbols
    }
}

fn symbol<T: Copy, E: Display>(found: &Result<T, E>, name: &str) -> Result<T, String> {
    match found {
        Ok(function) => Ok(*function),
        Err(error) => Err(format!("{name} is not exported: {error}")),
    }
}

impl Api {
    /// Functions linked into this binary (see [`linked_api!`](crate::linked_api)).
    pub fn linked(symbols: Symbols) -> Api {
        Api {
            symbols,
            library: None,
        }
    }

    /// Safe entry for callers outside this crate (the system tests), which keep no `unsafe`
    /// of their own: loads a binary packaged from this workspace, checking first that it
    /// exports `fmi3GetVersion` and answers "3.0".
    pub fn load_workspace_fmu(path: impl AsRef<OsStr>) -> Result<Api, String> {
        // SAFETY: the system tests pass only the binaries built from this workspace's FMI 3.0
        // cdylibs, which export the 75 functions with their C signatures (checked at compile
        // time by `fmi3::export_fmu!`).
        let api = unsafe { Api::load(path) }?;
        // SAFETY: fmi3GetVersion takes no arguments and returns a static C string.
        let version = unsafe { std::ffi::CStr::from_ptr((api.get_version)()) };
        if version.to_bytes() != b"3.0" {
            return Err(format!("fmi3GetVersion returned {version:?}, not \"3.0\""));
        }
        Ok(api)
    }

    /// Loads an FMU binary (`binaries/x86_64-linux/<id>.so`, or any cdylib exporting the FMI 3.0
    /// symbols) with `dlopen` (local symbols, so several FMUs load side by side). Every one of
    /// the 75 functions must be exported (FMI 3.0.1 makes that mandatory).
    ///
    /// # Safety
    /// Loading runs the library's initializers and trusts its exports to have the FMI 3.0 C
    /// signatures: only load FMU binaries.
    pub unsafe fn load(path: impl AsRef<OsStr>) -> Result<Api, String> {
        let path = path.as_ref();
        // SAFETY: the caller vouches that `path` is an FMU binary.
        let binding = unsafe { sys::Fmi3Binding::new(path) }
            .map_err(|error| format!("cannot load {}: {error}", path.to_string_lossy()))?;
        let symbols = load_symbols(&binding)?;
        Ok(Api {
            symbols,
            library: Some(Arc::new(binding)),
        })
    }

    /// Whether the functions come from a loaded library.
    pub fn is_loaded(&self) -> bool {
        self.library.is_some()
    }
}

/// Builds [`Symbols`] from functions in scope (used by [`linked_api!`](crate::linked_api)).
#[doc(hidden)]
#[macro_export]
macro_rules! symbols_in_scope {
    ($($field:ident: $name:ident: $typedef:ident,)*) => {
        $crate::Symbols { $($field: $name,)* }
    };
}

/// The [`Api`] of the FMI 3.0 symbols that [`fmi3::export_fmu!`] defined in the calling crate
/// (invoke it where those functions are in scope, e.g. at the crate root).
#[macro_export]
macro_rules! linked_api {
    () => {
        $crate::Api::linked($crate::for_each_fmi3_function!($crate::symbols_in_scope))
    };
}

#[cfg(test)]
mod tests {
    use super::NAMES;

    #[test]
    fn the_list_is_the_table_of_the_runtime() {
        for (name, row) in NAMES.iter().zip(fmi3::state::TABLE.iter()) {
            assert_eq!(*name, row.name);
        }
    }
}
