//! The 34 FMI 2.0 functions of an FMU under test, linked in or loaded from a shared library.

use std::ffi::OsStr;
use std::fmt::Display;
use std::sync::Arc;

use fmi_sys::fmi2 as sys;

/// An fmi-sys function typedef, which is an `Option` of the function pointer (NULL allowed).
pub trait OptionalFunction {
    /// The function pointer itself.
    type Function;
}

impl<T> OptionalFunction for Option<T> {
    type Function = T;
}

/// The function pointer of an fmi-sys typedef, known to be present:
/// `FunctionOf<fmi2DoStepTYPE>`.
pub type FunctionOf<T> = <T as OptionalFunction>::Function;

/// Every FMI 2.0 common and Co-Simulation function, typed by the fmi-sys typedefs.
#[derive(Clone, Copy)]
pub struct Symbols {
    pub get_types_platform: FunctionOf<sys::fmi2GetTypesPlatformTYPE>,
    pub get_version: FunctionOf<sys::fmi2GetVersionTYPE>,
    pub set_debug_logging: FunctionOf<sys::fmi2SetDebugLoggingTYPE>,
    pub instantiate: FunctionOf<sys::fmi2InstantiateTYPE>,
    pub free_instance: FunctionOf<sys::fmi2FreeInstanceTYPE>,
    pub setup_experiment: FunctionOf<sys::fmi2SetupExperimentTYPE>,
    pub enter_initialization_mode: FunctionOf<sys::fmi2EnterInitializationModeTYPE>,
    pub exit_initialization_mode: FunctionOf<sys::fmi2ExitInitializationModeTYPE>,
    pub terminate: FunctionOf<sys::fmi2TerminateTYPE>,
    pub reset: FunctionOf<sys::fmi2ResetTYPE>,
    pub get_real: FunctionOf<sys::fmi2GetRealTYPE>,
    pub get_integer: FunctionOf<sys::fmi2GetIntegerTYPE>,
    pub get_boolean: FunctionOf<sys::fmi2GetBooleanTYPE>,
    pub get_string: FunctionOf<sys::fmi2GetStringTYPE>,
    pub set_real: FunctionOf<sys::fmi2SetRealTYPE>,
    pub set_integer: FunctionOf<sys::fmi2SetIntegerTYPE>,
    pub set_boolean: FunctionOf<sys::fmi2SetBooleanTYPE>,
    pub set_string: FunctionOf<sys::fmi2SetStringTYPE>,
    pub get_fmu_state: FunctionOf<sys::fmi2GetFMUstateTYPE>,
    pub set_fmu_state: FunctionOf<sys::fmi2SetFMUstateTYPE>,
    pub free_fmu_state: FunctionOf<sys::fmi2FreeFMUstateTYPE>,
    pub serialized_fmu_state_size: FunctionOf<sys::fmi2SerializedFMUstateSizeTYPE>,
    pub serialize_fmu_state: FunctionOf<sys::fmi2SerializeFMUstateTYPE>,
    pub deserialize_fmu_state: FunctionOf<sys::fmi2DeSerializeFMUstateTYPE>,
    pub get_directional_derivative: FunctionOf<sys::fmi2GetDirectionalDerivativeTYPE>,
    pub set_real_input_derivatives: FunctionOf<sys::fmi2SetRealInputDerivativesTYPE>,
    pub get_real_output_derivatives: FunctionOf<sys::fmi2GetRealOutputDerivativesTYPE>,
    pub do_step: FunctionOf<sys::fmi2DoStepTYPE>,
    pub cancel_step: FunctionOf<sys::fmi2CancelStepTYPE>,
    pub get_status: FunctionOf<sys::fmi2GetStatusTYPE>,
    pub get_real_status: FunctionOf<sys::fmi2GetRealStatusTYPE>,
    pub get_integer_status: FunctionOf<sys::fmi2GetIntegerStatusTYPE>,
    pub get_boolean_status: FunctionOf<sys::fmi2GetBooleanStatusTYPE>,
    pub get_string_status: FunctionOf<sys::fmi2GetStringStatusTYPE>,
}

/// The functions, and the library they come from (kept loaded as long as any clone lives).
#[derive(Clone)]
pub struct Api {
    symbols: Symbols,
    library: Option<Arc<sys::Fmi2Binding>>,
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
    /// of their own: loads a binary that `cargo fmu` packaged from this workspace, checking
    /// first that it exports `fmi2GetVersion` and answers "2.0".
    pub fn load_workspace_fmu(path: impl AsRef<OsStr>) -> Result<Api, String> {
        // SAFETY: the system tests pass only the binaries `cargo fmu` built from this
        // workspace's cdylibs, which export the FMI 2.0 functions with their C signatures
        // (checked at compile time by `export_fmu!`).
        let api = unsafe { Api::load(path) }?;
        // SAFETY: fmi2GetVersion takes no arguments and returns a static C string.
        let version = unsafe { std::ffi::CStr::from_ptr((api.get_version)()) };
        if version.to_bytes() != b"2.0" {
            return Err(format!("fmi2GetVersion returned {version:?}, not \"2.0\""));
        }
        Ok(api)
    }

    /// Loads an FMU binary (`binaries/linux64/<id>.so`, or any cdylib exporting the FMI 2.0
    /// symbols) with `dlopen` (local symbols, so several FMUs load side by side).
    ///
    /// # Safety
    /// Loading runs the library's initializers and trusts its exports to have the FMI 2.0 C
    /// signatures: only load FMU binaries.
    pub unsafe fn load(path: impl AsRef<OsStr>) -> Result<Api, String> {
        let path = path.as_ref();
        // SAFETY: the caller vouches that `path` is an FMU binary.
        let binding = unsafe { sys::Fmi2Binding::new(path) }
            .map_err(|error| format!("cannot load {}: {error}", path.to_string_lossy()))?;
        let b = &binding;
        let symbols = Symbols {
            get_types_platform: symbol(&b.fmi2GetTypesPlatform, "fmi2GetTypesPlatform")?,
            get_version: symbol(&b.fmi2GetVersion, "fmi2GetVersion")?,
            set_debug_logging: symbol(&b.fmi2SetDebugLogging, "fmi2SetDebugLogging")?,
            instantiate: symbol(&b.fmi2Instantiate, "fmi2Instantiate")?,
            free_instance: symbol(&b.fmi2FreeInstance, "fmi2FreeInstance")?,
            setup_experiment: symbol(&b.fmi2SetupExperiment, "fmi2SetupExperiment")?,
            enter_initialization_mode: symbol(
                &b.fmi2EnterInitializationMode,
                "fmi2EnterInitializationMode",
            )?,
            exit_initialization_mode: symbol(
                &b.fmi2ExitInitializationMode,
                "fmi2ExitInitializationMode",
            )?,
            terminate: symbol(&b.fmi2Terminate, "fmi2Terminate")?,
            reset: symbol(&b.fmi2Reset, "fmi2Reset")?,
            get_real: symbol(&b.fmi2GetReal, "fmi2GetReal")?,
            get_integer: symbol(&b.fmi2GetInteger, "fmi2GetInteger")?,
            get_boolean: symbol(&b.fmi2GetBoolean, "fmi2GetBoolean")?,
            get_string: symbol(&b.fmi2GetString, "fmi2GetString")?,
            set_real: symbol(&b.fmi2SetReal, "fmi2SetReal")?,
            set_integer: symbol(&b.fmi2SetInteger, "fmi2SetInteger")?,
            set_boolean: symbol(&b.fmi2SetBoolean, "fmi2SetBoolean")?,
            set_string: symbol(&b.fmi2SetString, "fmi2SetString")?,
            get_fmu_state: symbol(&b.fmi2GetFMUstate, "fmi2GetFMUstate")?,
            set_fmu_state: symbol(&b.fmi2SetFMUstate, "fmi2SetFMUstate")?,
            free_fmu_state: symbol(&b.fmi2FreeFMUstate, "fmi2FreeFMUstate")?,
            serialized_fmu_state_size: symbol(
                &b.fmi2SerializedFMUstateSize,
                "fmi2SerializedFMUstateSize",
            )?,
            serialize_fmu_state: symbol(&b.fmi2SerializeFMUstate, "fmi2SerializeFMUstate")?,
            deserialize_fmu_state: symbol(&b.fmi2DeSerializeFMUstate, "fmi2DeSerializeFMUstate")?,
            get_directional_derivative: symbol(
                &b.fmi2GetDirectionalDerivative,
                "fmi2GetDirectionalDerivative",
            )?,
            set_real_input_derivatives: symbol(
                &b.fmi2SetRealInputDerivatives,
                "fmi2SetRealInputDerivatives",
            )?,
            get_real_output_derivatives: symbol(
                &b.fmi2GetRealOutputDerivatives,
                "fmi2GetRealOutputDerivatives",
            )?,
            do_step: symbol(&b.fmi2DoStep, "fmi2DoStep")?,
            cancel_step: symbol(&b.fmi2CancelStep, "fmi2CancelStep")?,
            get_status: symbol(&b.fmi2GetStatus, "fmi2GetStatus")?,
            get_real_status: symbol(&b.fmi2GetRealStatus, "fmi2GetRealStatus")?,
            get_integer_status: symbol(&b.fmi2GetIntegerStatus, "fmi2GetIntegerStatus")?,
            get_boolean_status: symbol(&b.fmi2GetBooleanStatus, "fmi2GetBooleanStatus")?,
            get_string_status: symbol(&b.fmi2GetStringStatus, "fmi2GetStringStatus")?,
        };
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

/// The [`Api`] of the FMI symbols that [`fmi2::export_fmu!`] defined in the
/// calling crate (invoke it where those functions are in scope, e.g. at the crate root).
#[macro_export]
macro_rules! linked_api {
    () => {
        $crate::Api::linked($crate::Symbols {
            get_types_platform: fmi2GetTypesPlatform,
            get_version: fmi2GetVersion,
            set_debug_logging: fmi2SetDebugLogging,
            instantiate: fmi2Instantiate,
            free_instance: fmi2FreeInstance,
            setup_experiment: fmi2SetupExperiment,
            enter_initialization_mode: fmi2EnterInitializationMode,
            exit_initialization_mode: fmi2ExitInitializationMode,
            terminate: fmi2Terminate,
            reset: fmi2Reset,
            get_real: fmi2GetReal,
            get_integer: fmi2GetInteger,
            get_boolean: fmi2GetBoolean,
            get_string: fmi2GetString,
            set_real: fmi2SetReal,
            set_integer: fmi2SetInteger,
            set_boolean: fmi2SetBoolean,
            set_string: fmi2SetString,
            get_fmu_state: fmi2GetFMUstate,
            set_fmu_state: fmi2SetFMUstate,
            free_fmu_state: fmi2FreeFMUstate,
            serialized_fmu_state_size: fmi2SerializedFMUstateSize,
            serialize_fmu_state: fmi2SerializeFMUstate,
            deserialize_fmu_state: fmi2DeSerializeFMUstate,
            get_directional_derivative: fmi2GetDirectionalDerivative,
            set_real_input_derivatives: fmi2SetRealInputDerivatives,
            get_real_output_derivatives: fmi2GetRealOutputDerivatives,
            do_step: fmi2DoStep,
            cancel_step: fmi2CancelStep,
            get_status: fmi2GetStatus,
            get_real_status: fmi2GetRealStatus,
            get_integer_status: fmi2GetIntegerStatus,
            get_boolean_status: fmi2GetBooleanStatus,
            get_string_status: fmi2GetStringStatus,
        })
    };
}
