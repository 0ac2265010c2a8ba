//! [`export_fmu!`](crate::export_fmu): the FMI 2.0 symbols of one FMU.

/// Defines every FMI 2.0 common and Co-Simulation function (34 `#[no_mangle] extern "C"`
/// symbols) for the model type `$model: fmi2::FmuModel`. Invoke it once, at the root of the
/// FMU's cdylib crate:
///
/// ```ignore
/// fmi2::export_fmu!(plant_model::fmu::PlantFmu);
/// ```
///
/// Each shim only forwards to the generic function of [`fmi2::ffi`](crate::ffi) of the same
/// name; a `const` item checks each shim's signature against the `fmi-sys` typedef
/// (`fmi2DoStepTYPE`, ...) at compile time. The expansion allows `unsafe_code` item by item, so
/// the calling crate may keep `unsafe_code = "deny"`.
#[macro_export]
macro_rules! export_fmu {
    ($model:ty) => {
        /// FMI 2.0 fmi2GetTypesPlatform.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub extern "C" fn fmi2GetTypesPlatform() -> *const ::std::ffi::c_char {
            $crate::ffi::get_types_platform()
        }

        /// FMI 2.0 fmi2GetVersion.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub extern "C" fn fmi2GetVersion() -> *const ::std::ffi::c_char {
            $crate::ffi::get_version()
        }

        /// FMI 2.0 fmi2SetDebugLogging.
        ///
        /// # Safety
        /// The FMI 2.0 contract of this function.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2SetDebugLogging(
            c: $crate::ffi::fmi2Component,
            loggingOn: $crate::ffi::fmi2Boolean,
            nCategories: usize,
            categories: *const $crate::ffi::fmi2String,
        ) -> $crate::ffi::fmi2Status {
            // SAFETY: the master keeps the FMI 2.0 contract, which is the callee's contract.
            unsafe {
                $crate::ffi::set_debug_logging::<$model>(c, loggingOn, nCategories, categories)
            }
        }

        /// FMI 2.0 fmi2Instantiate.
        ///
        /// # Safety
        /// The FMI 2.0 contract of this function.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2Instantiate(
            instanceName: $crate::ffi::fmi2String,
            fmuType: $crate::ffi::fmi2Type,
            fmuGUID: $crate::ffi::fmi2String,
            fmuResourceLocation: $crate::ffi::fmi2String,
            functions: *const $crate::ffi::fmi2CallbackFunctions,
            visible: $crate::ffi::fmi2Boolean,
            loggingOn: $crate::ffi::fmi2Boolean,
        ) -> $crate::ffi::fmi2Component {
            // SAFETY: the master keeps the FMI 2.0 contract, which is the callee's contract.
            unsafe {
                $crate::ffi::instantiate::<$model>(
                    instanceName,
                    fmuType,
                    fmuGUID,
                    fmuResourceLocation,
                    functions,
                    visible,
                    loggingOn,
                )
            }
        }

        /// FMI 2.0 fmi2FreeInstance.
        ///
        /// # Safety
        /// The FMI 2.0 contract of this function.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2FreeInstance(c: $crate::ffi::fmi2Component) {
            // SAFETY: the master keeps the FMI 2.0 contract, which is the callee's contract.
            unsafe { $crate::ffi::free_instance::<$model>(c) }
        }

        /// FMI 2.0 fmi2SetupExperiment.
        ///
        /// # Safety
        /// The FMI 2.0 contract of this function.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2SetupExperiment(
            c: $crate::ffi::fmi2Component,
            toleranceDefined: $crate::ffi::fmi2Boolean,
            tolerance: $crate::ffi::fmi2Real,
            startTime: $crate::ffi::fmi2Real,
            stopTimeDefined: $crate::ffi::fmi2Boolean,
            stopTime: $crate::ffi::fmi2Real,
        ) -> $crate::ffi::fmi2Status {
            // SAFETY: the master keeps the FMI 2.0 contract, which is the callee's contract.
            unsafe {
                $crate::ffi::setup_experiment::<$model>(
                    c,
                    toleranceDefined,
                    tolerance,
                    startTime,
                    stopTimeDefined,
                    stopTime,
                )
            }
        }

        /// FMI 2.0 fmi2EnterInitializationMode.
        ///
        /// # Safety
        /// The FMI 2.0 contract of this function.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2EnterInitializationMode(
            c: $crate::ffi::fmi2Component,
        ) -> $crate::ffi::fmi2Status {
            // SAFETY: the master keeps the FMI 2.0 contract, which is the callee's contract.
            unsafe { $crate::ffi::enter_initialization_mode::<$model>(c) }
        }

        /// FMI 2.0 fmi2ExitInitializationMode.
        ///
        /// # Safety
        /// The FMI 2.0 contract of this function.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2ExitInitializationMode(
            c: $crate::ffi::fmi2Component,
        ) -> $crate::ffi::fmi2Status {
            // SAFETY: the master keeps the FMI 2.0 contract, which is the callee's contract.
            unsafe { $crate::ffi::exit_initialization_mode::<$model>(c) }
        }

        /// FMI 2.0 fmi2Terminate.
        ///
        /// # Safety
        /// The FMI 2.0 contract of this function.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2Terminate(
            c: $crate::ffi::fmi2Component,
        ) -> $crate::ffi::fmi2Status {
            // SAFETY: the master keeps the FMI 2.0 contract, which is the callee's contract.
            unsafe { $crate::ffi::terminate::<$model>(c) }
        }

        /// FMI 2.0 fmi2Reset.
        ///
        /// # Safety
        /// The FMI 2.0 contract of this function.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2Reset(
            c: $crate::ffi::fmi2Component,
        ) -> $crate::ffi::fmi2Status {
            // SAFETY: the master keeps the FMI 2.0 contract, which is the callee's contract.
            unsafe { $crate::ffi::reset::<$model>(c) }
        }

        $crate::__fmi2_get_set! { $model,
            fmi2GetReal get_real *mut $crate::ffi::fmi2Real,
            fmi2GetInteger get_integer *mut $crate::ffi::fmi2Integer,
            fmi2GetBoolean get_boolean *mut $crate::ffi::fmi2Boolean,
            fmi2GetString get_string *mut $crate::ffi::fmi2String,
            fmi2SetReal set_real *const $crate::ffi::fmi2Real,
            fmi2SetInteger set_integer *const $crate::ffi::fmi2Integer,
            fmi2SetBoolean set_boolean *const $crate::ffi::fmi2Boolean,
            fmi2SetString set_string *const $crate::ffi::fmi2String,
        }

        /// FMI 2.0 fmi2GetFMUstate.
        ///
        /// # Safety
        /// The FMI 2.0 contract of this function.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2GetFMUstate(
            c: $crate::ffi::fmi2Component,
            FMUstate: *mut $crate::ffi::fmi2FMUstate,
        ) -> $crate::ffi::fmi2Status {
            // SAFETY: the master keeps the FMI 2.0 contract, which is the callee's contract.
            unsafe { $crate::ffi::get_fmu_state::<$model>(c, FMUstate) }
        }

        /// FMI 2.0 fmi2SetFMUstate.
        ///
        /// # Safety
        /// The FMI 2.0 contract of this function.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2SetFMUstate(
            c: $crate::ffi::fmi2Component,
            FMUstate: $crate::ffi::fmi2FMUstate,
        ) -> $crate::ffi::fmi2Status {
            // SAFETY: the master keeps the FMI 2.0 contract, which is the callee's contract.
            unsafe { $crate::ffi::set_fmu_state::<$model>(c, FMUstate) }
        }

        /// FMI 2.0 fmi2FreeFMUstate.
        ///
        /// # Safety
        /// The FMI 2.0 contract of this function.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2FreeFMUstate(
            c: $crate::ffi::fmi2Component,
            FMUstate: *mut $crate::ffi::fmi2FMUstate,
        ) -> $crate::ffi::fmi2Status {
            // SAFETY: the master keeps the FMI 2.0 contract, which is the callee's contract.
            unsafe { $crate::ffi::free_fmu_state::<$model>(c, FMUstate) }
        }

        /// FMI 2.0 fmi2SerializedFMUstateSize.
        ///
        /// # Safety
        /// The FMI 2.0 contract of this function.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
            c: $crate::ffi::fmi2Component,
            FMUstate: $crate::ffi::fmi2FMUstate,
            size: *mut usize,
        ) -> $crate::ffi::fmi2Status {
            // SAFETY: the master keeps the FMI 2.0 contract, which is the callee's contract.
            unsafe { $crate::ffi::serialized_fmu_state_size::<$model>(c, FMUstate, size) }
        }

        /// FMI 2.0 fmi2SerializeFMUstate.
        ///
        /// # Safety
        /// The FMI 2.0 contract of this function.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2SerializeFMUstate(
            c: $crate::ffi::fmi2Component,
            FMUstate: $crate::ffi::fmi2FMUstate,
            serializedState: *mut $crate::ffi::fmi2Byte,
            size: usize,
        ) -> $crate::ffi::fmi2Status {
            // SAFETY: the master keeps the FMI 2.0 contract, which is the callee's contract.
            unsafe {
                $crate::ffi::serialize_fmu_state::<$model>(c, FMUstate, serializedState, size)
            }
        }

        /// FMI 2.0 fmi2DeSerializeFMUstate.
        ///
        /// # Safety
        /// The FMI 2.0 contract of this function.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
            c: $crate::ffi::fmi2Component,
            serializedState: *const $crate::ffi::fmi2Byte,
            size: usize,
            FMUstate: *mut $crate::ffi::fmi2FMUstate,
        ) -> $crate::ffi::fmi2Status {
            // SAFETY: the master keeps the FMI 2.0 contract, which is the callee's contract.
            unsafe {
                $crate::ffi::deserialize_fmu_state::<$model>(c, serializedState, size, FMUstate)
            }
        }

        /// FMI 2.0 fmi2GetDirectionalDerivative (not provided: fmi2Error).
        ///
        /// # Safety
        /// The FMI 2.0 contract of this function.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
            c: $crate::ffi::fmi2Component,
            _vUnknown_ref: *const $crate::ffi::fmi2ValueReference,
            _nUnknown: usize,
            _vKnown_ref: *const $crate::ffi::fmi2ValueReference,
            _nKnown: usize,
            _dvKnown: *const $crate::ffi::fmi2Real,
            _dvUnknown: *mut $crate::ffi::fmi2Real,
        ) -> $crate::ffi::fmi2Status {
            // SAFETY: the master keeps the FMI 2.0 contract, which is the callee's contract.
            unsafe { $crate::ffi::get_directional_derivative::<$model>(c) }
        }

        /// FMI 2.0 fmi2SetRealInputDerivatives (not supported: fmi2Error).
        ///
        /// # Safety
        /// The FMI 2.0 contract of this function.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
            c: $crate::ffi::fmi2Component,
            _vr: *const $crate::ffi::fmi2ValueReference,
            _nvr: usize,
            _order: *const $crate::ffi::fmi2Integer,
            _value: *const $crate::ffi::fmi2Real,
        ) -> $crate::ffi::fmi2Status {
            // SAFETY: the master keeps the FMI 2.0 contract, which is the callee's contract.
            unsafe { $crate::ffi::set_real_input_derivatives::<$model>(c) }
        }

        /// FMI 2.0 fmi2GetRealOutputDerivatives (not supported: fmi2Error).
        ///
        /// # Safety
        /// The FMI 2.0 contract of this function.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
            c: $crate::ffi::fmi2Component,
            _vr: *const $crate::ffi::fmi2ValueReference,
            _nvr: usize,
            _order: *const $crate::ffi::fmi2Integer,
            _value: *mut $crate::ffi::fmi2Real,
        ) -> $crate::ffi::fmi2Status {
            // SAFETY: the master keeps the FMI 2.0 contract, which is the callee's contract.
            unsafe { $crate::ffi::get_real_output_derivatives::<$model>(c) }
        }

        /// FMI 2.0 fmi2DoStep.
        ///
        /// # Safety
        /// The FMI 2.0 contract of this function.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2DoStep(
            c: $crate::ffi::fmi2Component,
            currentCommunicationPoint: $crate::ffi::fmi2Real,
            communicationStepSize: $crate::ffi::fmi2Real,
            noSetFMUStatePriorToCurrentPoint: $crate::ffi::fmi2Boolean,
        ) -> $crate::ffi::fmi2Status {
            // SAFETY: the master keeps the FMI 2.0 contract, which is the callee's contract.
            unsafe {
                $crate::ffi::do_step::<$model>(
                    c,
                    currentCommunicationPoint,
                    communicationStepSize,
                    noSetFMUStatePriorToCurrentPoint,
                )
            }
        }

        /// FMI 2.0 fmi2CancelStep (never a step to cancel: fmi2Error).
        ///
        /// # Safety
        /// The FMI 2.0 contract of this function.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi2CancelStep(
            c: $crate::ffi::fmi2Component,
        ) -> $crate::ffi::fmi2Status {
            // SAFETY: the master keeps the FMI 2.0 contract, which is the callee's contract.
            unsafe { $crate::ffi::cancel_step::<$model>(c) }
        }

        $crate::__fmi2_status! { $model,
            fmi2GetStatus get_status $crate::ffi::fmi2Status,
            fmi2GetRealStatus get_real_status $crate::ffi::fmi2Real,
            fmi2GetIntegerStatus get_integer_status $crate::ffi::fmi2Integer,
            fmi2GetBooleanStatus get_boolean_status $crate::ffi::fmi2Boolean,
            fmi2GetStringStatus get_string_status $crate::ffi::fmi2String,
        }

        // Every signature, checked against the FMI 2.0 typedefs of fmi-sys.
        const _: () = {
            use $crate::fmi_sys::fmi2 as sys;
            let _: sys::fmi2GetTypesPlatformTYPE = Some(fmi2GetTypesPlatform);
            let _: sys::fmi2GetVersionTYPE = Some(fmi2GetVersion);
            let _: sys::fmi2SetDebugLoggingTYPE = Some(fmi2SetDebugLogging);
            let _: sys::fmi2InstantiateTYPE = Some(fmi2Instantiate);
            let _: sys::fmi2FreeInstanceTYPE = Some(fmi2FreeInstance);
            let _: sys::fmi2SetupExperimentTYPE = Some(fmi2SetupExperiment);
            let _: sys::fmi2EnterInitializationModeTYPE = Some(fmi2EnterInitializationMode);
            let _: sys::fmi2ExitInitializationModeTYPE = Some(fmi2ExitInitializationMode);
            let _: sys::fmi2TerminateTYPE = Some(fmi2Terminate);
            let _: sys::fmi2ResetTYPE = Some(fmi2Reset);
            let _: sys::fmi2GetRealTYPE = Some(fmi2GetReal);
            let _: sys::fmi2GetIntegerTYPE = Some(fmi2GetInteger);
            let _: sys::fmi2GetBooleanTYPE = Some(fmi2GetBoolean);
            let _: sys::fmi2GetStringTYPE = Some(fmi2GetString);
            let _: sys::fmi2SetRealTYPE = Some(fmi2SetReal);
            let _: sys::fmi2SetIntegerTYPE = Some(fmi2SetInteger);
            let _: sys::fmi2SetBooleanTYPE = Some(fmi2SetBoolean);
            let _: sys::fmi2SetStringTYPE = Some(fmi2SetString);
            let _: sys::fmi2GetFMUstateTYPE = Some(fmi2GetFMUstate);
            let _: sys::fmi2SetFMUstateTYPE = Some(fmi2SetFMUstate);
            let _: sys::fmi2FreeFMUstateTYPE = Some(fmi2FreeFMUstate);
            let _: sys::fmi2SerializedFMUstateSizeTYPE = Some(fmi2SerializedFMUstateSize);
            let _: sys::fmi2SerializeFMUstateTYPE = Some(fmi2SerializeFMUstate);
            let _: sys::fmi2DeSerializeFMUstateTYPE = Some(fmi2DeSerializeFMUstate);
            let _: sys::fmi2GetDirectionalDerivativeTYPE = Some(fmi2GetDirectionalDerivative);
            let _: sys::fmi2SetRealInputDerivativesTYPE = Some(fmi2SetRealInputDerivatives);
            let _: sys::fmi2GetRealOutputDerivativesTYPE = Some(fmi2GetRealOutputDerivatives);
            let _: sys::fmi2DoStepTYPE = Some(fmi2DoStep);
            let _: sys::fmi2CancelStepTYPE = Some(fmi2CancelStep);
            let _: sys::fmi2GetStatusTYPE = Some(fmi2GetStatus);
            let _: sys::fmi2GetRealStatusTYPE = Some(fmi2GetRealStatus);
            let _: sys::fmi2GetIntegerStatusTYPE = Some(fmi2GetIntegerStatus);
            let _: sys::fmi2GetBooleanStatusTYPE = Some(fmi2GetBooleanStatus);
            let _: sys::fmi2GetStringStatusTYPE = Some(fmi2GetStringStatus);
        };
    };
}

/// The eight fmi2Get*/fmi2Set* shims (same shape: component, vr array, nvr, value array).
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi2_get_set {
    ($model:ty, $($name:ident $callee:ident $value:ty,)*) => {
        $(
            /// FMI 2.0 get/set by value reference.
            ///
            /// # Safety
            /// The FMI 2.0 contract of this function.
            #[allow(unsafe_code, non_snake_case)]
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn $name(
                c: $crate::ffi::fmi2Component,
                vr: *const $crate::ffi::fmi2ValueReference,
                nvr: usize,
                value: $value,
            ) -> $crate::ffi::fmi2Status {
                // SAFETY: the master keeps the FMI 2.0 contract, which is the callee's contract.
                unsafe { $crate::ffi::$callee::<$model>(c, vr, nvr, value) }
            }
        )*
    };
}

/// The five fmi2Get*Status shims.
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi2_status {
    ($model:ty, $($name:ident $callee:ident $value:ty,)*) => {
        $(
            /// FMI 2.0 status of the slave.
            ///
            /// # Safety
            /// The FMI 2.0 contract of this function.
            #[allow(unsafe_code, non_snake_case)]
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn $name(
                c: $crate::ffi::fmi2Component,
                s: $crate::ffi::fmi2StatusKind,
                value: *mut $value,
            ) -> $crate::ffi::fmi2Status {
                // SAFETY: the master keeps the FMI 2.0 contract, which is the callee's contract.
                unsafe { $crate::ffi::$callee::<$model>(c, s, value) }
            }
        )*
    };
}
