//! [`export_fmu!`](crate::export_fmu): the FMI 3.0 symbols of one FMU.

/// Defines every function of `fmi3Functions.h` (75 `#[no_mangle] extern "C"` symbols) for the
/// model type `$model: model_description::FmuModel`. Invoke it once, at the root of the FMU's
/// cdylib crate:
///
/// ```ignore
/// fmi3::export_fmu!(plant_fmu::PlantFmu);
/// ```
///
/// Each shim only forwards to a generic function of [`fmi3::ffi`](crate::ffi); a `const` item
/// checks each shim's signature against the `fmi-sys` typedef (`fmi3DoStepTYPE`, ...) at
/// compile time. The expansion allows `unsafe_code` item by item, so the calling crate may keep
/// `unsafe_code = "deny"`. The shims are generated from the header's signatures, one per
/// function, in its order.
#[macro_export]
macro_rules! export_fmu {
    ($model:ty) => {
        /// FMI 3.0 fmi3GetVersion.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub extern "C" fn fmi3GetVersion() -> *const ::std::ffi::c_char {
            $crate::ffi::get_version()
        }

        /// FMI 3.0 fmi3SetDebugLogging.
        ///
        /// # Safety
        /// The FMI 3.0 contract of this function.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi3SetDebugLogging(
            instance: $crate::ffi::fmi3Instance,
            loggingOn: $crate::ffi::fmi3Boolean,
            nCategories: usize,
            categories: *const $crate::ffi::fmi3String,
        ) -> $crate::ffi::fmi3Status {
            // SAFETY: the master keeps the FMI 3.0 contract, which is the callee's contract.
            unsafe {
                $crate::ffi::set_debug_logging::<$model>(
                    instance,
                    loggingOn,
                    nCategories,
                    categories,
                )
            }
        }

        /// FMI 3.0 fmi3InstantiateModelExchange.
        ///
        /// # Safety
        /// The FMI 3.0 contract of this function.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi3InstantiateModelExchange(
            instanceName: $crate::ffi::fmi3String,
            _instantiationToken: $crate::ffi::fmi3String,
            _resourcePath: $crate::ffi::fmi3String,
            _visible: $crate::ffi::fmi3Boolean,
            _loggingOn: $crate::ffi::fmi3Boolean,
            instanceEnvironment: $crate::ffi::fmi3InstanceEnvironment,
            logMessage: $crate::ffi::fmi3LogMessageCallback,
        ) -> $crate::ffi::fmi3Instance {
            // SAFETY: the master keeps the FMI 3.0 contract, which is the callee's contract.
            unsafe {
                $crate::ffi::refuse_instantiation::<$model>(
                    $crate::state::Function::InstantiateModelExchange,
                    instanceName,
                    instanceEnvironment,
                    logMessage,
                )
            }
        }

        /// FMI 3.0 fmi3InstantiateCoSimulation.
        ///
        /// # Safety
        /// The FMI 3.0 contract of this function.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi3InstantiateCoSimulation(
            instanceName: $crate::ffi::fmi3String,
            instantiationToken: $crate::ffi::fmi3String,
            resourcePath: $crate::ffi::fmi3String,
            visible: $crate::ffi::fmi3Boolean,
            loggingOn: $crate::ffi::fmi3Boolean,
            eventModeUsed: $crate::ffi::fmi3Boolean,
            earlyReturnAllowed: $crate::ffi::fmi3Boolean,
            _requiredIntermediateVariables: *const $crate::ffi::fmi3ValueReference,
            _nRequiredIntermediateVariables: usize,
            instanceEnvironment: $crate::ffi::fmi3InstanceEnvironment,
            logMessage: $crate::ffi::fmi3LogMessageCallback,
            _intermediateUpdate: $crate::ffi::fmi3IntermediateUpdateCallback,
        ) -> $crate::ffi::fmi3Instance {
            // SAFETY: the master keeps the FMI 3.0 contract, which is the callee's contract.
            unsafe {
                $crate::ffi::instantiate_co_simulation::<$model>(
                    instanceName,
                    instantiationToken,
                    resourcePath,
                    visible,
                    loggingOn,
                    eventModeUsed,
                    earlyReturnAllowed,
                    instanceEnvironment,
                    logMessage,
                )
            }
        }

        /// FMI 3.0 fmi3InstantiateScheduledExecution.
        ///
        /// # Safety
        /// The FMI 3.0 contract of this function.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi3InstantiateScheduledExecution(
            instanceName: $crate::ffi::fmi3String,
            _instantiationToken: $crate::ffi::fmi3String,
            _resourcePath: $crate::ffi::fmi3String,
            _visible: $crate::ffi::fmi3Boolean,
            _loggingOn: $crate::ffi::fmi3Boolean,
            instanceEnvironment: $crate::ffi::fmi3InstanceEnvironment,
            logMessage: $crate::ffi::fmi3LogMessageCallback,
            _clockUpdate: $crate::ffi::fmi3ClockUpdateCallback,
            _lockPreemption: $crate::ffi::fmi3LockPreemptionCallback,
            _unlockPreemption: $crate::ffi::fmi3UnlockPreemptionCallback,
        ) -> $crate::ffi::fmi3Instance {
            // SAFETY: the master keeps the FMI 3.0 contract, which is the callee's contract.
            unsafe {
                $crate::ffi::refuse_instantiation::<$model>(
                    $crate::state::Function::InstantiateScheduledExecution,
                    instanceName,
                    instanceEnvironment,
                    logMessage,
                )
            }
        }

        /// FMI 3.0 fmi3FreeInstance.
        ///
        /// # Safety
        /// The FMI 3.0 contract of this function.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi3FreeInstance(instance: $crate::ffi::fmi3Instance) {
            // SAFETY: the master keeps the FMI 3.0 contract, which is the callee's contract.
            unsafe { $crate::ffi::free_instance::<$model>(instance) }
        }

        /// FMI 3.0 fmi3EnterInitializationMode.
        ///
        /// # Safety
        /// The FMI 3.0 contract of this function.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi3EnterInitializationMode(
            instance: $crate::ffi::fmi3Instance,
            toleranceDefined: $crate::ffi::fmi3Boolean,
            tolerance: $crate::ffi::fmi3Float64,
            startTime: $crate::ffi::fmi3Float64,
            stopTimeDefined: $crate::ffi::fmi3Boolean,
            stopTime: $crate::ffi::fmi3Float64,
        ) -> $crate::ffi::fmi3Status {
            // SAFETY: the master keeps the FMI 3.0 contract, which is the callee's contract.
            unsafe {
                $crate::ffi::enter_initialization_mode::<$model>(
                    instance,
                    toleranceDefined,
                    tolerance,
                    startTime,
                    stopTimeDefined,
                    stopTime,
                )
            }
        }

        /// FMI 3.0 fmi3ExitInitializationMode.
        ///
        /// # Safety
        /// The FMI 3.0 contract of this function.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi3ExitInitializationMode(
            instance: $crate::ffi::fmi3Instance,
        ) -> $crate::ffi::fmi3Status {
            // SAFETY: the master keeps the FMI 3.0 contract, which is the callee's contract.
            unsafe {
                $crate::ffi::simple::<$model>(
                    instance,
                    $crate::state::Function::ExitInitializationMode,
                )
            }
        }

        /// FMI 3.0 fmi3EnterEventMode.
        ///
        /// # Safety
        /// The FMI 3.0 contract of this function.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi3EnterEventMode(
            instance: $crate::ffi::fmi3Instance,
        ) -> $crate::ffi::fmi3Status {
            // SAFETY: the master keeps the FMI 3.0 contract, which is the callee's contract.
            unsafe {
                $crate::ffi::simple::<$model>(instance, $crate::state::Function::EnterEventMode)
            }
        }

        /// FMI 3.0 fmi3Terminate.
        ///
        /// # Safety
        /// The FMI 3.0 contract of this function.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi3Terminate(
            instance: $crate::ffi::fmi3Instance,
        ) -> $crate::ffi::fmi3Status {
            // SAFETY: the master keeps the FMI 3.0 contract, which is the callee's contract.
            unsafe { $crate::ffi::simple::<$model>(instance, $crate::state::Function::Terminate) }
        }

        /// FMI 3.0 fmi3Reset.
        ///
        /// # Safety
        /// The FMI 3.0 contract of this function.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi3Reset(
            instance: $crate::ffi::fmi3Instance,
        ) -> $crate::ffi::fmi3Status {
            // SAFETY: the master keeps the FMI 3.0 contract, which is the callee's contract.
            unsafe { $crate::ffi::simple::<$model>(instance, $crate::state::Function::Reset) }
        }

        /// FMI 3.0 fmi3GetFloat32.
        ///
        /// # Safety
        /// The FMI 3.0 contract of this function.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi3GetFloat32(
            instance: $crate::ffi::fmi3Instance,
            valueReferences: *const $crate::ffi::fmi3ValueReference,
            nValueReferences: usize,
            _values: *mut $crate::ffi::fmi3Float32,
            nValues: usize,
        ) -> $crate::ffi::fmi3Status {
            // SAFETY: the master keeps the FMI 3.0 contract, which is the callee's contract.
            unsafe {
                $crate::ffi::absent_type::<$model>(
                    instance,
                    $crate::state::Function::GetFloat32,
                    valueReferences,
                    nValueReferences,
                    nValues,
                )
            }
        }

        /// FMI 3.0 fmi3GetFloat64.
        ///
        /// # Safety
        /// The FMI 3.0 contract of this function.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi3GetFloat64(
            instance: $crate::ffi::fmi3Instance,
            valueReferences: *const $crate::ffi::fmi3ValueReference,
            nValueReferences: usize,
            values: *mut $crate::ffi::fmi3Float64,
            nValues: usize,
        ) -> $crate::ffi::fmi3Status {
            // SAFETY: the master keeps the FMI 3.0 contract, which is the callee's contract.
            unsafe {
                $crate::ffi::get_float64::<$model>(
                    instance,
                    valueReferences,
                    nValueReferences,
                    values,
                    nValues,
                )
            }
        }

        /// FMI 3.0 fmi3GetInt8.
        ///
        /// # Safety
        /// The FMI 3.0 contract of this function.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi3GetInt8(
            instance: $crate::ffi::fmi3Instance,
            valueReferences: *const $crate::ffi::fmi3ValueReference,
            nValueReferences: usize,
            _values: *mut $crate::ffi::fmi3Int8,
            nValues: usize,
        ) -> $crate::ffi::fmi3Status {
            // SAFETY: the master keeps the FMI 3.0 contract, which is the callee's contract.
            unsafe {
                $crate::ffi::absent_type::<$model>(
                    instance,
                    $crate::state::Function::GetInt8,
                    valueReferences,
                    nValueReferences,
                    nValues,
                )
            }
        }

        /// FMI 3.0 fmi3GetUInt8.
        ///
        /// # Safety
        /// The FMI 3.0 contract of this function.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi3GetUInt8(
            instance: $crate::ffi::fmi3Instance,
            valueReferences: *const $crate::ffi::fmi3ValueReference,
            nValueReferences: usize,
            _values: *mut $crate::ffi::fmi3UInt8,
            nValues: usize,
        ) -> $crate::ffi::fmi3Status {
            // SAFETY: the master keeps the FMI 3.0 contract, which is the callee's contract.
            unsafe {
                $crate::ffi::absent_type::<$model>(
                    instance,
                    $crate::state::Function::GetUInt8,
                    valueReferences,
                    nValueReferences,
                    nValues,
                )
            }
        }

        /// FMI 3.0 fmi3GetInt16.
        ///
        /// # Safety
        /// The FMI 3.0 contract of this function.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi3GetInt16(
            instance: $crate::ffi::fmi3Instance,
            valueReferences: *const $crate::ffi::fmi3ValueReference,
            nValueReferences: usize,
            _values: *mut $crate::ffi::fmi3Int16,
            nValues: usize,
        ) -> $crate::ffi::fmi3Status {
            // SAFETY: the master keeps the FMI 3.0 contract, which is the callee's contract.
            unsafe {
                $crate::ffi::absent_type::<$model>(
                    instance,
                    $crate::state::Function::GetInt16,
                    valueReferences,
                    nValueReferences,
                    nValues,
                )
            }
        }

        /// FMI 3.0 fmi3GetUInt16.
        ///
        /// # Safety
        /// The FMI 3.0 contract of this function.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi3GetUInt16(
            instance: $crate::ffi::fmi3Instance,
            valueReferences: *const $crate::ffi::fmi3ValueReference,
            nValueReferences: usize,
            _values: *mut $crate::ffi::fmi3UInt16,
            nValues: usize,
        ) -> $crate::ffi::fmi3Status {
            // SAFETY: the master keeps the FMI 3.0 contract, which is the callee's contract.
            unsafe {
                $crate::ffi::absent_type::<$model>(
                    instance,
                    $crate::state::Function::GetUInt16,
                    valueReferences,
                    nValueReferences,
                    nValues,
                )
            }
        }

        /// FMI 3.0 fmi3GetInt32.
        ///
        /// # Safety
        /// The FMI 3.0 contract of this function.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi3GetInt32(
            instance: $crate::ffi::fmi3Instance,
            valueReferences: *const $crate::ffi::fmi3ValueReference,
            nValueReferences: usize,
            _values: *mut $crate::ffi::fmi3Int32,
            nValues: usize,
        ) -> $crate::ffi::fmi3Status {
            // SAFETY: the master keeps the FMI 3.0 contract, which is the callee's contract.
            unsafe {
                $crate::ffi::absent_type::<$model>(
                    instance,
                    $crate::state::Function::GetInt32,
                    valueReferences,
                    nValueReferences,
                    nValues,
                )
            }
        }

        /// FMI 3.0 fmi3GetUInt32.
        ///
        /// # Safety
        /// The FMI 3.0 contract of this function.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi3GetUInt32(
            instance: $crate::ffi::fmi3Instance,
            valueReferences: *const $crate::ffi::fmi3ValueReference,
            nValueReferences: usize,
            _values: *mut $crate::ffi::fmi3UInt32,
            nValues: usize,
        ) -> $crate::ffi::fmi3Status {
            // SAFETY: the master keeps the FMI 3.0 contract, which is the callee's contract.
            unsafe {
                $crate::ffi::absent_type::<$model>(
                    instance,
                    $crate::state::Function::GetUInt32,
                    valueReferences,
                    nValueReferences,
                    nValues,
                )
            }
        }

        /// FMI 3.0 fmi3GetInt64.
        ///
        /// # Safety
        /// The FMI 3.0 contract of this function.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi3GetInt64(
            instance: $crate::ffi::fmi3Instance,
            valueReferences: *const $crate::ffi::fmi3ValueReference,
            nValueReferences: usize,
            values: *mut $crate::ffi::fmi3Int64,
            nValues: usize,
        ) -> $crate::ffi::fmi3Status {
            // SAFETY: the master keeps the FMI 3.0 contract, which is the callee's contract.
            unsafe {
                $crate::ffi::get_int64::<$model>(
                    instance,
                    valueReferences,
                    nValueReferences,
                    values,
                    nValues,
                )
            }
        }

        /// FMI 3.0 fmi3GetUInt64.
        ///
        /// # Safety
        /// The FMI 3.0 contract of this function.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi3GetUInt64(
            instance: $crate::ffi::fmi3Instance,
            valueReferences: *const $crate::ffi::fmi3ValueReference,
            nValueReferences: usize,
            _values: *mut $crate::ffi::fmi3UInt64,
            nValues: usize,
        ) -> $crate::ffi::fmi3Status {
            // SAFETY: the master keeps the FMI 3.0 contract, which is the callee's contract.
            unsafe {
                $crate::ffi::absent_type::<$model>(
                    instance,
                    $crate::state::Function::GetUInt64,
                    valueReferences,
                    nValueReferences,
                    nValues,
                )
            }
        }

        /// FMI 3.0 fmi3GetBoolean.
        ///
        /// # Safety
        /// The FMI 3.0 contract of this function.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi3GetBoolean(
            instance: $crate::ffi::fmi3Instance,
            valueReferences: *const $crate::ffi::fmi3ValueReference,
            nValueReferences: usize,
            values: *mut $crate::ffi::fmi3Boolean,
            nValues: usize,
        ) -> $crate::ffi::fmi3Status {
            // SAFETY: the master keeps the FMI 3.0 contract, which is the callee's contract.
            unsafe {
                $crate::ffi::get_boolean::<$model>(
                    instance,
                    valueReferences,
                    nValueReferences,
                    values,
                    nValues,
                )
            }
        }

        /// FMI 3.0 fmi3GetString.
        ///
        /// # Safety
        /// The FMI 3.0 contract of this function.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi3GetString(
            instance: $crate::ffi::fmi3Instance,
            valueReferences: *const $crate::ffi::fmi3ValueReference,
            nValueReferences: usize,
            _values: *mut $crate::ffi::fmi3String,
            nValues: usize,
        ) -> $crate::ffi::fmi3Status {
            // SAFETY: the master keeps the FMI 3.0 contract, which is the callee's contract.
            unsafe {
                $crate::ffi::absent_type::<$model>(
                    instance,
                    $crate::state::Function::GetString,
                    valueReferences,
                    nValueReferences,
                    nValues,
                )
            }
        }

        /// FMI 3.0 fmi3GetBinary.
        ///
        /// # Safety
        /// The FMI 3.0 contract of this function.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi3GetBinary(
            instance: $crate::ffi::fmi3Instance,
            valueReferences: *const $crate::ffi::fmi3ValueReference,
            nValueReferences: usize,
            _valueSizes: *mut usize,
            _values: *mut $crate::ffi::fmi3Binary,
            nValues: usize,
        ) -> $crate::ffi::fmi3Status {
            // SAFETY: the master keeps the FMI 3.0 contract, which is the callee's contract.
            unsafe {
                $crate::ffi::absent_type::<$model>(
                    instance,
                    $crate::state::Function::GetBinary,
                    valueReferences,
                    nValueReferences,
                    nValues,
                )
            }
        }

        /// FMI 3.0 fmi3GetClock.
        ///
        /// # Safety
        /// The FMI 3.0 contract of this function.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi3GetClock(
            instance: $crate::ffi::fmi3Instance,
            valueReferences: *const $crate::ffi::fmi3ValueReference,
            nValueReferences: usize,
            _values: *mut $crate::ffi::fmi3Clock,
        ) -> $crate::ffi::fmi3Status {
            // SAFETY: the master keeps the FMI 3.0 contract, which is the callee's contract.
            unsafe {
                $crate::ffi::absent_type::<$model>(
                    instance,
                    $crate::state::Function::GetClock,
                    valueReferences,
                    nValueReferences,
                    nValueReferences,
                )
            }
        }

        /// FMI 3.0 fmi3SetFloat32.
        ///
        /// # Safety
        /// The FMI 3.0 contract of this function.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi3SetFloat32(
            instance: $crate::ffi::fmi3Instance,
            valueReferences: *const $crate::ffi::fmi3ValueReference,
            nValueReferences: usize,
            _values: *const $crate::ffi::fmi3Float32,
            nValues: usize,
        ) -> $crate::ffi::fmi3Status {
            // SAFETY: the master keeps the FMI 3.0 contract, which is the callee's contract.
            unsafe {
                $crate::ffi::absent_type::<$model>(
                    instance,
                    $crate::state::Function::SetFloat32,
                    valueReferences,
                    nValueReferences,
                    nValues,
                )
            }
        }

        /// FMI 3.0 fmi3SetFloat64.
        ///
        /// # Safety
        /// The FMI 3.0 contract of this function.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi3SetFloat64(
            instance: $crate::ffi::fmi3Instance,
            valueReferences: *const $crate::ffi::fmi3ValueReference,
            nValueReferences: usize,
            values: *const $crate::ffi::fmi3Float64,
            nValues: usize,
        ) -> $crate::ffi::fmi3Status {
            // SAFETY: the master keeps the FMI 3.0 contract, which is the callee's contract.
            unsafe {
                $crate::ffi::set_float64::<$model>(
                    instance,
                    valueReferences,
                    nValueReferences,
                    values,
                    nValues,
                )
            }
        }

        /// FMI 3.0 fmi3SetInt8.
        ///
        /// # Safety
        /// The FMI 3.0 contract of this function.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi3SetInt8(
            instance: $crate::ffi::fmi3Instance,
            valueReferences: *const $crate::ffi::fmi3ValueReference,
            nValueReferences: usize,
            _values: *const $crate::ffi::fmi3Int8,
            nValues: usize,
        ) -> $crate::ffi::fmi3Status {
            // SAFETY: the master keeps the FMI 3.0 contract, which is the callee's contract.
            unsafe {
                $crate::ffi::absent_type::<$model>(
                    instance,
                    $crate::state::Function::SetInt8,
                    valueReferences,
                    nValueReferences,
                    nValues,
                )
            }
        }

        /// FMI 3.0 fmi3SetUInt8.
        ///
        /// # Safety
        /// The FMI 3.0 contract of this function.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi3SetUInt8(
            instance: $crate::ffi::fmi3Instance,
            valueReferences: *const $crate::ffi::fmi3ValueReference,
            nValueReferences: usize,
            _values: *const $crate::ffi::fmi3UInt8,
            nValues: usize,
        ) -> $crate::ffi::fmi3Status {
            // SAFETY: the master keeps the FMI 3.0 contract, which is the callee's contract.
            unsafe {
                $crate::ffi::absent_type::<$model>(
                    instance,
                    $crate::state::Function::SetUInt8,
                    valueReferences,
                    nValueReferences,
                    nValues,
                )
            }
        }

        /// FMI 3.0 fmi3SetInt16.
        ///
        /// # Safety
        /// The FMI 3.0 contract of this function.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi3SetInt16(
            instance: $crate::ffi::fmi3Instance,
            valueReferences: *const $crate::ffi::fmi3ValueReference,
            nValueReferences: usize,
            _values: *const $crate::ffi::fmi3Int16,
            nValues: usize,
        ) -> $crate::ffi::fmi3Status {
            // SAFETY: the master keeps the FMI 3.0 contract, which is the callee's contract.
            unsafe {
                $crate::ffi::absent_type::<$model>(
                    instance,
                    $crate::state::Function::SetInt16,
                    valueReferences,
                    nValueReferences,
                    nValues,
                )
            }
        }

        /// FMI 3.0 fmi3SetUInt16.
        ///
        /// # Safety
        /// The FMI 3.0 contract of this function.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi3SetUInt16(
            instance: $crate::ffi::fmi3Instance,
            valueReferences: *const $crate::ffi::fmi3ValueReference,
            nValueReferences: usize,
            _values: *const $crate::ffi::fmi3UInt16,
            nValues: usize,
        ) -> $crate::ffi::fmi3Status {
            // SAFETY: the master keeps the FMI 3.0 contract, which is the callee's contract.
            unsafe {
                $crate::ffi::absent_type::<$model>(
                    instance,
                    $crate::state::Function::SetUInt16,
                    valueReferences,
                    nValueReferences,
                    nValues,
                )
            }
        }

        /// FMI 3.0 fmi3SetInt32.
        ///
        /// # Safety
        /// The FMI 3.0 contract of this function.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi3SetInt32(
            instance: $crate::ffi::fmi3Instance,
            valueReferences: *const $crate::ffi::fmi3ValueReference,
            nValueReferences: usize,
            _values: *const $crate::ffi::fmi3Int32,
            nValues: usize,
        ) -> $crate::ffi::fmi3Status {
            // SAFETY: the master keeps the FMI 3.0 contract, which is the callee's contract.
            unsafe {
                $crate::ffi::absent_type::<$model>(
                    instance,
                    $crate::state::Function::SetInt32,
                    valueReferences,
                    nValueReferences,
                    nValues,
                )
            }
        }

        /// FMI 3.0 fmi3SetUInt32.
        ///
        /// # Safety
        /// The FMI 3.0 contract of this function.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi3SetUInt32(
            instance: $crate::ffi::fmi3Instance,
            valueReferences: *const $crate::ffi::fmi3ValueReference,
            nValueReferences: usize,
            _values: *const $crate::ffi::fmi3UInt32,
            nValues: usize,
        ) -> $crate::ffi::fmi3Status {
            // SAFETY: the master keeps the FMI 3.0 contract, which is the callee's contract.
            unsafe {
                $crate::ffi::absent_type::<$model>(
                    instance,
                    $crate::state::Function::SetUInt32,
                    valueReferences,
                    nValueReferences,
                    nValues,
                )
            }
        }

        /// FMI 3.0 fmi3SetInt64.
        ///
        /// # Safety
        /// The FMI 3.0 contract of this function.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi3SetInt64(
            instance: $crate::ffi::fmi3Instance,
            valueReferences: *const $crate::ffi::fmi3ValueReference,
            nValueReferences: usize,
            values: *const $crate::ffi::fmi3Int64,
            nValues: usize,
        ) -> $crate::ffi::fmi3Status {
            // SAFETY: the master keeps the FMI 3.0 contract, which is the callee's contract.
            unsafe {
                $crate::ffi::set_int64::<$model>(
                    instance,
                    valueReferences,
                    nValueReferences,
                    values,
                    nValues,
                )
            }
        }

        /// FMI 3.0 fmi3SetUInt64.
        ///
        /// # Safety
        /// The FMI 3.0 contract of this function.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi3SetUInt64(
            instance: $crate::ffi::fmi3Instance,
            valueReferences: *const $crate::ffi::fmi3ValueReference,
            nValueReferences: usize,
            _values: *const $crate::ffi::fmi3UInt64,
            nValues: usize,
        ) -> $crate::ffi::fmi3Status {
            // SAFETY: the master keeps the FMI 3.0 contract, which is the callee's contract.
            unsafe {
                $crate::ffi::absent_type::<$model>(
                    instance,
                    $crate::state::Function::SetUInt64,
                    valueReferences,
                    nValueReferences,
                    nValues,
                )
            }
        }

        /// FMI 3.0 fmi3SetBoolean.
        ///
        /// # Safety
        /// The FMI 3.0 contract of this function.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi3SetBoolean(
            instance: $crate::ffi::fmi3Instance,
            valueReferences: *const $crate::ffi::fmi3ValueReference,
            nValueReferences: usize,
            values: *const $crate::ffi::fmi3Boolean,
            nValues: usize,
        ) -> $crate::ffi::fmi3Status {
            // SAFETY: the master keeps the FMI 3.0 contract, which is the callee's contract.
            unsafe {
                $crate::ffi::set_boolean::<$model>(
                    instance,
                    valueReferences,
                    nValueReferences,
                    values,
                    nValues,
                )
            }
        }

        /// FMI 3.0 fmi3SetString.
        ///
        /// # Safety
        /// The FMI 3.0 contract of this function.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi3SetString(
            instance: $crate::ffi::fmi3Instance,
            valueReferences: *const $crate::ffi::fmi3ValueReference,
            nValueReferences: usize,
            _values: *const $crate::ffi::fmi3String,
            nValues: usize,
        ) -> $crate::ffi::fmi3Status {
            // SAFETY: the master keeps the FMI 3.0 contract, which is the callee's contract.
            unsafe {
                $crate::ffi::absent_type::<$model>(
                    instance,
                    $crate::state::Function::SetString,
                    valueReferences,
                    nValueReferences,
                    nValues,
                )
            }
        }

        /// FMI 3.0 fmi3SetBinary.
        ///
        /// # Safety
        /// The FMI 3.0 contract of this function.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi3SetBinary(
            instance: $crate::ffi::fmi3Instance,
            valueReferences: *const $crate::ffi::fmi3ValueReference,
            nValueReferences: usize,
            _valueSizes: *const usize,
            _values: *const $crate::ffi::fmi3Binary,
            nValues: usize,
        ) -> $crate::ffi::fmi3Status {
            // SAFETY: the master keeps the FMI 3.0 contract, which is the callee's contract.
            unsafe {
                $crate::ffi::absent_type::<$model>(
                    instance,
                    $crate::state::Function::SetBinary,
                    valueReferences,
                    nValueReferences,
                    nValues,
                )
            }
        }

        /// FMI 3.0 fmi3SetClock.
        ///
        /// # Safety
        /// The FMI 3.0 contract of this function.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi3SetClock(
            instance: $crate::ffi::fmi3Instance,
            valueReferences: *const $crate::ffi::fmi3ValueReference,
            nValueReferences: usize,
            _values: *const $crate::ffi::fmi3Clock,
        ) -> $crate::ffi::fmi3Status {
            // SAFETY: the master keeps the FMI 3.0 contract, which is the callee's contract.
            unsafe {
                $crate::ffi::absent_type::<$model>(
                    instance,
                    $crate::state::Function::SetClock,
                    valueReferences,
                    nValueReferences,
                    nValueReferences,
                )
            }
        }

        /// FMI 3.0 fmi3GetNumberOfVariableDependencies.
        ///
        /// # Safety
        /// The FMI 3.0 contract of this function.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi3GetNumberOfVariableDependencies(
            instance: $crate::ffi::fmi3Instance,
            _valueReference: $crate::ffi::fmi3ValueReference,
            _nDependencies: *mut usize,
        ) -> $crate::ffi::fmi3Status {
            // SAFETY: the master keeps the FMI 3.0 contract, which is the callee's contract.
            unsafe {
                $crate::ffi::unsupported::<$model>(
                    instance,
                    $crate::state::Function::GetNumberOfVariableDependencies,
                )
            }
        }

        /// FMI 3.0 fmi3GetVariableDependencies.
        ///
        /// # Safety
        /// The FMI 3.0 contract of this function.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi3GetVariableDependencies(
            instance: $crate::ffi::fmi3Instance,
            _dependent: $crate::ffi::fmi3ValueReference,
            _elementIndicesOfDependent: *mut usize,
            _independents: *mut $crate::ffi::fmi3ValueReference,
            _elementIndicesOfIndependents: *mut usize,
            _dependencyKinds: *mut $crate::ffi::fmi3DependencyKind,
            _nDependencies: usize,
        ) -> $crate::ffi::fmi3Status {
            // SAFETY: the master keeps the FMI 3.0 contract, which is the callee's contract.
            unsafe {
                $crate::ffi::unsupported::<$model>(
                    instance,
                    $crate::state::Function::GetVariableDependencies,
                )
            }
        }

        /// FMI 3.0 fmi3GetFMUState.
        ///
        /// # Safety
        /// The FMI 3.0 contract of this function.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi3GetFMUState(
            instance: $crate::ffi::fmi3Instance,
            FMUState: *mut $crate::ffi::fmi3FMUState,
        ) -> $crate::ffi::fmi3Status {
            // SAFETY: the master keeps the FMI 3.0 contract, which is the callee's contract.
            unsafe { $crate::ffi::get_fmu_state::<$model>(instance, FMUState) }
        }

        /// FMI 3.0 fmi3SetFMUState.
        ///
        /// # Safety
        /// The FMI 3.0 contract of this function.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi3SetFMUState(
            instance: $crate::ffi::fmi3Instance,
            FMUState: $crate::ffi::fmi3FMUState,
        ) -> $crate::ffi::fmi3Status {
            // SAFETY: the master keeps the FMI 3.0 contract, which is the callee's contract.
            unsafe { $crate::ffi::set_fmu_state::<$model>(instance, FMUState) }
        }

        /// FMI 3.0 fmi3FreeFMUState.
        ///
        /// # Safety
        /// The FMI 3.0 contract of this function.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi3FreeFMUState(
            instance: $crate::ffi::fmi3Instance,
            FMUState: *mut $crate::ffi::fmi3FMUState,
        ) -> $crate::ffi::fmi3Status {
            // SAFETY: the master keeps the FMI 3.0 contract, which is the callee's contract.
            unsafe { $crate::ffi::free_fmu_state::<$model>(instance, FMUState) }
        }

        /// FMI 3.0 fmi3SerializedFMUStateSize.
        ///
        /// # Safety
        /// The FMI 3.0 contract of this function.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi3SerializedFMUStateSize(
            instance: $crate::ffi::fmi3Instance,
            FMUState: $crate::ffi::fmi3FMUState,
            size: *mut usize,
        ) -> $crate::ffi::fmi3Status {
            // SAFETY: the master keeps the FMI 3.0 contract, which is the callee's contract.
            unsafe { $crate::ffi::serialized_fmu_state_size::<$model>(instance, FMUState, size) }
        }

        /// FMI 3.0 fmi3SerializeFMUState.
        ///
        /// # Safety
        /// The FMI 3.0 contract of this function.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi3SerializeFMUState(
            instance: $crate::ffi::fmi3Instance,
            FMUState: $crate::ffi::fmi3FMUState,
            serializedState: *mut $crate::ffi::fmi3Byte,
            size: usize,
        ) -> $crate::ffi::fmi3Status {
            // SAFETY: the master keeps the FMI 3.0 contract, which is the callee's contract.
            unsafe {
                $crate::ffi::serialize_fmu_state::<$model>(
                    instance,
                    FMUState,
                    serializedState,
                    size,
                )
            }
        }

        /// FMI 3.0 fmi3DeserializeFMUState.
        ///
        /// # Safety
        /// The FMI 3.0 contract of this function.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi3DeserializeFMUState(
            instance: $crate::ffi::fmi3Instance,
            serializedState: *const $crate::ffi::fmi3Byte,
            size: usize,
            FMUState: *mut $crate::ffi::fmi3FMUState,
        ) -> $crate::ffi::fmi3Status {
            // SAFETY: the master keeps the FMI 3.0 contract, which is the callee's contract.
            unsafe {
                $crate::ffi::deserialize_fmu_state::<$model>(
                    instance,
                    serializedState,
                    size,
                    FMUState,
                )
            }
        }

        /// FMI 3.0 fmi3GetDirectionalDerivative.
        ///
        /// # Safety
        /// The FMI 3.0 contract of this function.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi3GetDirectionalDerivative(
            instance: $crate::ffi::fmi3Instance,
            _unknowns: *const $crate::ffi::fmi3ValueReference,
            _nUnknowns: usize,
            _knowns: *const $crate::ffi::fmi3ValueReference,
            _nKnowns: usize,
            _seed: *const $crate::ffi::fmi3Float64,
            _nSeed: usize,
            _sensitivity: *mut $crate::ffi::fmi3Float64,
            _nSensitivity: usize,
        ) -> $crate::ffi::fmi3Status {
            // SAFETY: the master keeps the FMI 3.0 contract, which is the callee's contract.
            unsafe {
                $crate::ffi::unsupported::<$model>(
                    instance,
                    $crate::state::Function::GetDirectionalDerivative,
                )
            }
        }

        /// FMI 3.0 fmi3GetAdjointDerivative.
        ///
        /// # Safety
        /// The FMI 3.0 contract of this function.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi3GetAdjointDerivative(
            instance: $crate::ffi::fmi3Instance,
            _unknowns: *const $crate::ffi::fmi3ValueReference,
            _nUnknowns: usize,
            _knowns: *const $crate::ffi::fmi3ValueReference,
            _nKnowns: usize,
            _seed: *const $crate::ffi::fmi3Float64,
            _nSeed: usize,
            _sensitivity: *mut $crate::ffi::fmi3Float64,
            _nSensitivity: usize,
        ) -> $crate::ffi::fmi3Status {
            // SAFETY: the master keeps the FMI 3.0 contract, which is the callee's contract.
            unsafe {
                $crate::ffi::unsupported::<$model>(
                    instance,
                    $crate::state::Function::GetAdjointDerivative,
                )
            }
        }

        /// FMI 3.0 fmi3EnterConfigurationMode.
        ///
        /// # Safety
        /// The FMI 3.0 contract of this function.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi3EnterConfigurationMode(
            instance: $crate::ffi::fmi3Instance,
        ) -> $crate::ffi::fmi3Status {
            // SAFETY: the master keeps the FMI 3.0 contract, which is the callee's contract.
            unsafe {
                $crate::ffi::unsupported::<$model>(
                    instance,
                    $crate::state::Function::EnterConfigurationMode,
                )
            }
        }

        /// FMI 3.0 fmi3ExitConfigurationMode.
        ///
        /// # Safety
        /// The FMI 3.0 contract of this function.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi3ExitConfigurationMode(
            instance: $crate::ffi::fmi3Instance,
        ) -> $crate::ffi::fmi3Status {
            // SAFETY: the master keeps the FMI 3.0 contract, which is the callee's contract.
            unsafe {
                $crate::ffi::unsupported::<$model>(
                    instance,
                    $crate::state::Function::ExitConfigurationMode,
                )
            }
        }

        /// FMI 3.0 fmi3GetIntervalDecimal.
        ///
        /// # Safety
        /// The FMI 3.0 contract of this function.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi3GetIntervalDecimal(
            instance: $crate::ffi::fmi3Instance,
            _valueReferences: *const $crate::ffi::fmi3ValueReference,
            _nValueReferences: usize,
            _intervals: *mut $crate::ffi::fmi3Float64,
            _qualifiers: *mut $crate::ffi::fmi3IntervalQualifier,
        ) -> $crate::ffi::fmi3Status {
            // SAFETY: the master keeps the FMI 3.0 contract, which is the callee's contract.
            unsafe {
                $crate::ffi::unsupported::<$model>(
                    instance,
                    $crate::state::Function::GetIntervalDecimal,
                )
            }
        }

        /// FMI 3.0 fmi3GetIntervalFraction.
        ///
        /// # Safety
        /// The FMI 3.0 contract of this function.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi3GetIntervalFraction(
            instance: $crate::ffi::fmi3Instance,
            _valueReferences: *const $crate::ffi::fmi3ValueReference,
            _nValueReferences: usize,
            _counters: *mut $crate::ffi::fmi3UInt64,
            _resolutions: *mut $crate::ffi::fmi3UInt64,
            _qualifiers: *mut $crate::ffi::fmi3IntervalQualifier,
        ) -> $crate::ffi::fmi3Status {
            // SAFETY: the master keeps the FMI 3.0 contract, which is the callee's contract.
            unsafe {
                $crate::ffi::unsupported::<$model>(
                    instance,
                    $crate::state::Function::GetIntervalFraction,
                )
            }
        }

        /// FMI 3.0 fmi3GetShiftDecimal.
        ///
        /// # Safety
        /// The FMI 3.0 contract of this function.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi3GetShiftDecimal(
            instance: $crate::ffi::fmi3Instance,
            _valueReferences: *const $crate::ffi::fmi3ValueReference,
            _nValueReferences: usize,
            _shifts: *mut $crate::ffi::fmi3Float64,
        ) -> $crate::ffi::fmi3Status {
            // SAFETY: the master keeps the FMI 3.0 contract, which is the callee's contract.
            unsafe {
                $crate::ffi::unsupported::<$model>(
                    instance,
                    $crate::state::Function::GetShiftDecimal,
                )
            }
        }

        /// FMI 3.0 fmi3GetShiftFraction.
        ///
        /// # Safety
        /// The FMI 3.0 contract of this function.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi3GetShiftFraction(
            instance: $crate::ffi::fmi3Instance,
            _valueReferences: *const $crate::ffi::fmi3ValueReference,
            _nValueReferences: usize,
            _counters: *mut $crate::ffi::fmi3UInt64,
            _resolutions: *mut $crate::ffi::fmi3UInt64,
        ) -> $crate::ffi::fmi3Status {
            // SAFETY: the master keeps the FMI 3.0 contract, which is the callee's contract.
            unsafe {
                $crate::ffi::unsupported::<$model>(
                    instance,
                    $crate::state::Function::GetShiftFraction,
                )
            }
        }

        /// FMI 3.0 fmi3SetIntervalDecimal.
        ///
        /// # Safety
        /// The FMI 3.0 contract of this function.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi3SetIntervalDecimal(
            instance: $crate::ffi::fmi3Instance,
            _valueReferences: *const $crate::ffi::fmi3ValueReference,
            _nValueReferences: usize,
            _intervals: *const $crate::ffi::fmi3Float64,
        ) -> $crate::ffi::fmi3Status {
            // SAFETY: the master keeps the FMI 3.0 contract, which is the callee's contract.
            unsafe {
                $crate::ffi::unsupported::<$model>(
                    instance,
                    $crate::state::Function::SetIntervalDecimal,
                )
            }
        }

        /// FMI 3.0 fmi3SetIntervalFraction.
        ///
        /// # Safety
        /// The FMI 3.0 contract of this function.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi3SetIntervalFraction(
            instance: $crate::ffi::fmi3Instance,
            _valueReferences: *const $crate::ffi::fmi3ValueReference,
            _nValueReferences: usize,
            _counters: *const $crate::ffi::fmi3UInt64,
            _resolutions: *const $crate::ffi::fmi3UInt64,
        ) -> $crate::ffi::fmi3Status {
            // SAFETY: the master keeps the FMI 3.0 contract, which is the callee's contract.
            unsafe {
                $crate::ffi::unsupported::<$model>(
                    instance,
                    $crate::state::Function::SetIntervalFraction,
                )
            }
        }

        /// FMI 3.0 fmi3SetShiftDecimal.
        ///
        /// # Safety
        /// The FMI 3.0 contract of this function.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi3SetShiftDecimal(
            instance: $crate::ffi::fmi3Instance,
            _valueReferences: *const $crate::ffi::fmi3ValueReference,
            _nValueReferences: usize,
            _shifts: *const $crate::ffi::fmi3Float64,
        ) -> $crate::ffi::fmi3Status {
            // SAFETY: the master keeps the FMI 3.0 contract, which is the callee's contract.
            unsafe {
                $crate::ffi::unsupported::<$model>(
                    instance,
                    $crate::state::Function::SetShiftDecimal,
                )
            }
        }

        /// FMI 3.0 fmi3SetShiftFraction.
        ///
        /// # Safety
        /// The FMI 3.0 contract of this function.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi3SetShiftFraction(
            instance: $crate::ffi::fmi3Instance,
            _valueReferences: *const $crate::ffi::fmi3ValueReference,
            _nValueReferences: usize,
            _counters: *const $crate::ffi::fmi3UInt64,
            _resolutions: *const $crate::ffi::fmi3UInt64,
        ) -> $crate::ffi::fmi3Status {
            // SAFETY: the master keeps the FMI 3.0 contract, which is the callee's contract.
            unsafe {
                $crate::ffi::unsupported::<$model>(
                    instance,
                    $crate::state::Function::SetShiftFraction,
                )
            }
        }

        /// FMI 3.0 fmi3EvaluateDiscreteStates.
        ///
        /// # Safety
        /// The FMI 3.0 contract of this function.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi3EvaluateDiscreteStates(
            instance: $crate::ffi::fmi3Instance,
        ) -> $crate::ffi::fmi3Status {
            // SAFETY: the master keeps the FMI 3.0 contract, which is the callee's contract.
            unsafe {
                $crate::ffi::unsupported::<$model>(
                    instance,
                    $crate::state::Function::EvaluateDiscreteStates,
                )
            }
        }

        /// FMI 3.0 fmi3UpdateDiscreteStates.
        ///
        /// # Safety
        /// The FMI 3.0 contract of this function.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi3UpdateDiscreteStates(
            instance: $crate::ffi::fmi3Instance,
            discreteStatesNeedUpdate: *mut $crate::ffi::fmi3Boolean,
            terminateSimulation: *mut $crate::ffi::fmi3Boolean,
            nominalsOfContinuousStatesChanged: *mut $crate::ffi::fmi3Boolean,
            valuesOfContinuousStatesChanged: *mut $crate::ffi::fmi3Boolean,
            nextEventTimeDefined: *mut $crate::ffi::fmi3Boolean,
            nextEventTime: *mut $crate::ffi::fmi3Float64,
        ) -> $crate::ffi::fmi3Status {
            // SAFETY: the master keeps the FMI 3.0 contract, which is the callee's contract.
            unsafe {
                $crate::ffi::update_discrete_states::<$model>(
                    instance,
                    discreteStatesNeedUpdate,
                    terminateSimulation,
                    nominalsOfContinuousStatesChanged,
                    valuesOfContinuousStatesChanged,
                    nextEventTimeDefined,
                    nextEventTime,
                )
            }
        }

        /// FMI 3.0 fmi3EnterContinuousTimeMode.
        ///
        /// # Safety
        /// The FMI 3.0 contract of this function.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi3EnterContinuousTimeMode(
            instance: $crate::ffi::fmi3Instance,
        ) -> $crate::ffi::fmi3Status {
            // SAFETY: the master keeps the FMI 3.0 contract, which is the callee's contract.
            unsafe {
                $crate::ffi::unsupported::<$model>(
                    instance,
                    $crate::state::Function::EnterContinuousTimeMode,
                )
            }
        }

        /// FMI 3.0 fmi3CompletedIntegratorStep.
        ///
        /// # Safety
        /// The FMI 3.0 contract of this function.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi3CompletedIntegratorStep(
            instance: $crate::ffi::fmi3Instance,
            _noSetFMUStatePriorToCurrentPoint: $crate::ffi::fmi3Boolean,
            _enterEventMode: *mut $crate::ffi::fmi3Boolean,
            _terminateSimulation: *mut $crate::ffi::fmi3Boolean,
        ) -> $crate::ffi::fmi3Status {
            // SAFETY: the master keeps the FMI 3.0 contract, which is the callee's contract.
            unsafe {
                $crate::ffi::unsupported::<$model>(
                    instance,
                    $crate::state::Function::CompletedIntegratorStep,
                )
            }
        }

        /// FMI 3.0 fmi3SetTime.
        ///
        /// # Safety
        /// The FMI 3.0 contract of this function.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi3SetTime(
            instance: $crate::ffi::fmi3Instance,
            _time: $crate::ffi::fmi3Float64,
        ) -> $crate::ffi::fmi3Status {
            // SAFETY: the master keeps the FMI 3.0 contract, which is the callee's contract.
            unsafe {
                $crate::ffi::unsupported::<$model>(instance, $crate::state::Function::SetTime)
            }
        }

        /// FMI 3.0 fmi3SetContinuousStates.
        ///
        /// # Safety
        /// The FMI 3.0 contract of this function.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi3SetContinuousStates(
            instance: $crate::ffi::fmi3Instance,
            _continuousStates: *const $crate::ffi::fmi3Float64,
            _nContinuousStates: usize,
        ) -> $crate::ffi::fmi3Status {
            // SAFETY: the master keeps the FMI 3.0 contract, which is the callee's contract.
            unsafe {
                $crate::ffi::unsupported::<$model>(
                    instance,
                    $crate::state::Function::SetContinuousStates,
                )
            }
        }

        /// FMI 3.0 fmi3GetContinuousStateDerivatives.
        ///
        /// # Safety
        /// The FMI 3.0 contract of this function.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi3GetContinuousStateDerivatives(
            instance: $crate::ffi::fmi3Instance,
            _derivatives: *mut $crate::ffi::fmi3Float64,
            _nContinuousStates: usize,
        ) -> $crate::ffi::fmi3Status {
            // SAFETY: the master keeps the FMI 3.0 contract, which is the callee's contract.
            unsafe {
                $crate::ffi::unsupported::<$model>(
                    instance,
                    $crate::state::Function::GetContinuousStateDerivatives,
                )
            }
        }

        /// FMI 3.0 fmi3GetEventIndicators.
        ///
        /// # Safety
        /// The FMI 3.0 contract of this function.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi3GetEventIndicators(
            instance: $crate::ffi::fmi3Instance,
            _eventIndicators: *mut $crate::ffi::fmi3Float64,
            _nEventIndicators: usize,
        ) -> $crate::ffi::fmi3Status {
            // SAFETY: the master keeps the FMI 3.0 contract, which is the callee's contract.
            unsafe {
                $crate::ffi::unsupported::<$model>(
                    instance,
                    $crate::state::Function::GetEventIndicators,
                )
            }
        }

        /// FMI 3.0 fmi3GetContinuousStates.
        ///
        /// # Safety
        /// The FMI 3.0 contract of this function.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi3GetContinuousStates(
            instance: $crate::ffi::fmi3Instance,
            _continuousStates: *mut $crate::ffi::fmi3Float64,
            _nContinuousStates: usize,
        ) -> $crate::ffi::fmi3Status {
            // SAFETY: the master keeps the FMI 3.0 contract, which is the callee's contract.
            unsafe {
                $crate::ffi::unsupported::<$model>(
                    instance,
                    $crate::state::Function::GetContinuousStates,
                )
            }
        }

        /// FMI 3.0 fmi3GetNominalsOfContinuousStates.
        ///
        /// # Safety
        /// The FMI 3.0 contract of this function.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi3GetNominalsOfContinuousStates(
            instance: $crate::ffi::fmi3Instance,
            _nominals: *mut $crate::ffi::fmi3Float64,
            _nContinuousStates: usize,
        ) -> $crate::ffi::fmi3Status {
            // SAFETY: the master keeps the FMI 3.0 contract, which is the callee's contract.
            unsafe {
                $crate::ffi::unsupported::<$model>(
                    instance,
                    $crate::state::Function::GetNominalsOfContinuousStates,
                )
            }
        }

        /// FMI 3.0 fmi3GetNumberOfEventIndicators.
        ///
        /// # Safety
        /// The FMI 3.0 contract of this function.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi3GetNumberOfEventIndicators(
            instance: $crate::ffi::fmi3Instance,
            _nEventIndicators: *mut usize,
        ) -> $crate::ffi::fmi3Status {
            // SAFETY: the master keeps the FMI 3.0 contract, which is the callee's contract.
            unsafe {
                $crate::ffi::unsupported::<$model>(
                    instance,
                    $crate::state::Function::GetNumberOfEventIndicators,
                )
            }
        }

        /// FMI 3.0 fmi3GetNumberOfContinuousStates.
        ///
        /// # Safety
        /// The FMI 3.0 contract of this function.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi3GetNumberOfContinuousStates(
            instance: $crate::ffi::fmi3Instance,
            _nContinuousStates: *mut usize,
        ) -> $crate::ffi::fmi3Status {
            // SAFETY: the master keeps the FMI 3.0 contract, which is the callee's contract.
            unsafe {
                $crate::ffi::unsupported::<$model>(
                    instance,
                    $crate::state::Function::GetNumberOfContinuousStates,
                )
            }
        }

        /// FMI 3.0 fmi3EnterStepMode.
        ///
        /// # Safety
        /// The FMI 3.0 contract of this function.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi3EnterStepMode(
            instance: $crate::ffi::fmi3Instance,
        ) -> $crate::ffi::fmi3Status {
            // SAFETY: the master keeps the FMI 3.0 contract, which is the callee's contract.
            unsafe {
                $crate::ffi::simple::<$model>(instance, $crate::state::Function::EnterStepMode)
            }
        }

        /// FMI 3.0 fmi3GetOutputDerivatives.
        ///
        /// # Safety
        /// The FMI 3.0 contract of this function.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi3GetOutputDerivatives(
            instance: $crate::ffi::fmi3Instance,
            _valueReferences: *const $crate::ffi::fmi3ValueReference,
            _nValueReferences: usize,
            _orders: *const $crate::ffi::fmi3Int32,
            _values: *mut $crate::ffi::fmi3Float64,
            _nValues: usize,
        ) -> $crate::ffi::fmi3Status {
            // SAFETY: the master keeps the FMI 3.0 contract, which is the callee's contract.
            unsafe {
                $crate::ffi::unsupported::<$model>(
                    instance,
                    $crate::state::Function::GetOutputDerivatives,
                )
            }
        }

        /// FMI 3.0 fmi3DoStep.
        ///
        /// # Safety
        /// The FMI 3.0 contract of this function.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi3DoStep(
            instance: $crate::ffi::fmi3Instance,
            currentCommunicationPoint: $crate::ffi::fmi3Float64,
            communicationStepSize: $crate::ffi::fmi3Float64,
            noSetFMUStatePriorToCurrentPoint: $crate::ffi::fmi3Boolean,
            eventHandlingNeeded: *mut $crate::ffi::fmi3Boolean,
            terminateSimulation: *mut $crate::ffi::fmi3Boolean,
            earlyReturn: *mut $crate::ffi::fmi3Boolean,
            lastSuccessfulTime: *mut $crate::ffi::fmi3Float64,
        ) -> $crate::ffi::fmi3Status {
            // SAFETY: the master keeps the FMI 3.0 contract, which is the callee's contract.
            unsafe {
                $crate::ffi::do_step::<$model>(
                    instance,
                    currentCommunicationPoint,
                    communicationStepSize,
                    noSetFMUStatePriorToCurrentPoint,
                    eventHandlingNeeded,
                    terminateSimulation,
                    earlyReturn,
                    lastSuccessfulTime,
                )
            }
        }

        /// FMI 3.0 fmi3ActivateModelPartition.
        ///
        /// # Safety
        /// The FMI 3.0 contract of this function.
        #[allow(unsafe_code, non_snake_case)]
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi3ActivateModelPartition(
            instance: $crate::ffi::fmi3Instance,
            _clockReference: $crate::ffi::fmi3ValueReference,
            _activationTime: $crate::ffi::fmi3Float64,
        ) -> $crate::ffi::fmi3Status {
            // SAFETY: the master keeps the FMI 3.0 contract, which is the callee's contract.
            unsafe {
                $crate::ffi::unsupported::<$model>(
                    instance,
                    $crate::state::Function::ActivateModelPartition,
                )
            }
        }

        // Each shim has exactly the signature of its fmi-sys typedef.
        #[allow(unsafe_code)]
        const _: () = {
            let _: $crate::ffi::sys::fmi3GetVersionTYPE = Some(fmi3GetVersion);
            let _: $crate::ffi::sys::fmi3SetDebugLoggingTYPE = Some(fmi3SetDebugLogging);
            let _: $crate::ffi::sys::fmi3InstantiateModelExchangeTYPE =
                Some(fmi3InstantiateModelExchange);
            let _: $crate::ffi::sys::fmi3InstantiateCoSimulationTYPE =
                Some(fmi3InstantiateCoSimulation);
            let _: $crate::ffi::sys::fmi3InstantiateScheduledExecutionTYPE =
                Some(fmi3InstantiateScheduledExecution);
            let _: $crate::ffi::sys::fmi3FreeInstanceTYPE = Some(fmi3FreeInstance);
            let _: $crate::ffi::sys::fmi3EnterInitializationModeTYPE =
                Some(fmi3EnterInitializationMode);
            let _: $crate::ffi::sys::fmi3ExitInitializationModeTYPE =
                Some(fmi3ExitInitializationMode);
            let _: $crate::ffi::sys::fmi3EnterEventModeTYPE = Some(fmi3EnterEventMode);
            let _: $crate::ffi::sys::fmi3TerminateTYPE = Some(fmi3Terminate);
            let _: $crate::ffi::sys::fmi3ResetTYPE = Some(fmi3Reset);
            let _: $crate::ffi::sys::fmi3GetFloat32TYPE = Some(fmi3GetFloat32);
            let _: $crate::ffi::sys::fmi3GetFloat64TYPE = Some(fmi3GetFloat64);
            let _: $crate::ffi::sys::fmi3GetInt8TYPE = Some(fmi3GetInt8);
            let _: $crate::ffi::sys::fmi3GetUInt8TYPE = Some(fmi3GetUInt8);
            let _: $crate::ffi::sys::fmi3GetInt16TYPE = Some(fmi3GetInt16);
            let _: $crate::ffi::sys::fmi3GetUInt16TYPE = Some(fmi3GetUInt16);
            let _: $crate::ffi::sys::fmi3GetInt32TYPE = Some(fmi3GetInt32);
            let _: $crate::ffi::sys::fmi3GetUInt32TYPE = Some(fmi3GetUInt32);
            let _: $crate::ffi::sys::fmi3GetInt64TYPE = Some(fmi3GetInt64);
            let _: $crate::ffi::sys::fmi3GetUInt64TYPE = Some(fmi3GetUInt64);
            let _: $crate::ffi::sys::fmi3GetBooleanTYPE = Some(fmi3GetBoolean);
            let _: $crate::ffi::sys::fmi3GetStringTYPE = Some(fmi3GetString);
            let _: $crate::ffi::sys::fmi3GetBinaryTYPE = Some(fmi3GetBinary);
            let _: $crate::ffi::sys::fmi3GetClockTYPE = Some(fmi3GetClock);
            let _: $crate::ffi::sys::fmi3SetFloat32TYPE = Some(fmi3SetFloat32);
            let _: $crate::ffi::sys::fmi3SetFloat64TYPE = Some(fmi3SetFloat64);
            let _: $crate::ffi::sys::fmi3SetInt8TYPE = Some(fmi3SetInt8);
            let _: $crate::ffi::sys::fmi3SetUInt8TYPE = Some(fmi3SetUInt8);
            let _: $crate::ffi::sys::fmi3SetInt16TYPE = Some(fmi3SetInt16);
            let _: $crate::ffi::sys::fmi3SetUInt16TYPE = Some(fmi3SetUInt16);
            let _: $crate::ffi::sys::fmi3SetInt32TYPE = Some(fmi3SetInt32);
            let _: $crate::ffi::sys::fmi3SetUInt32TYPE = Some(fmi3SetUInt32);
            let _: $crate::ffi::sys::fmi3SetInt64TYPE = Some(fmi3SetInt64);
            let _: $crate::ffi::sys::fmi3SetUInt64TYPE = Some(fmi3SetUInt64);
            let _: $crate::ffi::sys::fmi3SetBooleanTYPE = Some(fmi3SetBoolean);
            let _: $crate::ffi::sys::fmi3SetStringTYPE = Some(fmi3SetString);
            let _: $crate::ffi::sys::fmi3SetBinaryTYPE = Some(fmi3SetBinary);
            let _: $crate::ffi::sys::fmi3SetClockTYPE = Some(fmi3SetClock);
            let _: $crate::ffi::sys::fmi3GetNumberOfVariableDependenciesTYPE =
                Some(fmi3GetNumberOfVariableDependencies);
            let _: $crate::ffi::sys::fmi3GetVariableDependenciesTYPE =
                Some(fmi3GetVariableDependencies);
            let _: $crate::ffi::sys::fmi3GetFMUStateTYPE = Some(fmi3GetFMUState);
            let _: $crate::ffi::sys::fmi3SetFMUStateTYPE = Some(fmi3SetFMUState);
            let _: $crate::ffi::sys::fmi3FreeFMUStateTYPE = Some(fmi3FreeFMUState);
            let _: $crate::ffi::sys::fmi3SerializedFMUStateSizeTYPE =
                Some(fmi3SerializedFMUStateSize);
            let _: $crate::ffi::sys::fmi3SerializeFMUStateTYPE = Some(fmi3SerializeFMUState);
            let _: $crate::ffi::sys::fmi3DeserializeFMUStateTYPE = Some(fmi3DeserializeFMUState);
            let _: $crate::ffi::sys::fmi3GetDirectionalDerivativeTYPE =
                Some(fmi3GetDirectionalDerivative);
            let _: $crate::ffi::sys::fmi3GetAdjointDerivativeTYPE = Some(fmi3GetAdjointDerivative);
            let _: $crate::ffi::sys::fmi3EnterConfigurationModeTYPE =
                Some(fmi3EnterConfigurationMode);
            let _: $crate::ffi::sys::fmi3ExitConfigurationModeTYPE =
                Some(fmi3ExitConfigurationMode);
            let _: $crate::ffi::sys::fmi3GetIntervalDecimalTYPE = Some(fmi3GetIntervalDecimal);
            let _: $crate::ffi::sys::fmi3GetIntervalFractionTYPE = Some(fmi3GetIntervalFraction);
            let _: $crate::ffi::sys::fmi3GetShiftDecimalTYPE = Some(fmi3GetShiftDecimal);
            let _: $crate::ffi::sys::fmi3GetShiftFractionTYPE = Some(fmi3GetShiftFraction);
            let _: $crate::ffi::sys::fmi3SetIntervalDecimalTYPE = Some(fmi3SetIntervalDecimal);
            let _: $crate::ffi::sys::fmi3SetIntervalFractionTYPE = Some(fmi3SetIntervalFraction);
            let _: $crate::ffi::sys::fmi3SetShiftDecimalTYPE = Some(fmi3SetShiftDecimal);
            let _: $crate::ffi::sys::fmi3SetShiftFractionTYPE = Some(fmi3SetShiftFraction);
            let _: $crate::ffi::sys::fmi3EvaluateDiscreteStatesTYPE =
                Some(fmi3EvaluateDiscreteStates);
            let _: $crate::ffi::sys::fmi3UpdateDiscreteStatesTYPE = Some(fmi3UpdateDiscreteStates);
            let _: $crate::ffi::sys::fmi3EnterContinuousTimeModeTYPE =
                Some(fmi3EnterContinuousTimeMode);
            let _: $crate::ffi::sys::fmi3CompletedIntegratorStepTYPE =
                Some(fmi3CompletedIntegratorStep);
            let _: $crate::ffi::sys::fmi3SetTimeTYPE = Some(fmi3SetTime);
            let _: $crate::ffi::sys::fmi3SetContinuousStatesTYPE = Some(fmi3SetContinuousStates);
            let _: $crate::ffi::sys::fmi3GetContinuousStateDerivativesTYPE =
                Some(fmi3GetContinuousStateDerivatives);
            let _: $crate::ffi::sys::fmi3GetEventIndicatorsTYPE = Some(fmi3GetEventIndicators);
            let _: $crate::ffi::sys::fmi3GetContinuousStatesTYPE = Some(fmi3GetContinuousStates);
            let _: $crate::ffi::sys::fmi3GetNominalsOfContinuousStatesTYPE =
                Some(fmi3GetNominalsOfContinuousStates);
            let _: $crate::ffi::sys::fmi3GetNumberOfEventIndicatorsTYPE =
                Some(fmi3GetNumberOfEventIndicators);
            let _: $crate::ffi::sys::fmi3GetNumberOfContinuousStatesTYPE =
                Some(fmi3GetNumberOfContinuousStates);
            let _: $crate::ffi::sys::fmi3EnterStepModeTYPE = Some(fmi3EnterStepMode);
            let _: $crate::ffi::sys::fmi3GetOutputDerivativesTYPE = Some(fmi3GetOutputDerivatives);
            let _: $crate::ffi::sys::fmi3DoStepTYPE = Some(fmi3DoStep);
            let _: $crate::ffi::sys::fmi3ActivateModelPartitionTYPE =
                Some(fmi3ActivateModelPartition);
        };
    };
}
