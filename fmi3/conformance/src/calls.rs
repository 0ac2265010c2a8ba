//! Any of the 75 functions called on a handle, with arguments chosen by the caller's intent:
//! benign ones (empty arrays, writable out-parameters, the given FMU state and blob), or NULL
//! pointers and scratch arrays with a chosen length (a careless master).

use std::ptr;

use fmi_sys::fmi3 as sys;

use super::session::{status, Session};
use super::Api;
use fmi3::state::Function;
use fmi3::status::Status;

/// What [`call_benign`] passes besides the handle.
#[derive(Clone, Copy)]
pub struct Benign<'a> {
    /// The communication point (fmi3DoStep), start time (fmi3EnterInitializationMode) and time
    /// (fmi3SetTime, fmi3ActivateModelPartition).
    pub time: f64,
    /// The step size of fmi3DoStep.
    pub step: f64,
    /// The FMU state of fmi3SetFMUState, fmi3FreeFMUState, fmi3SerializedFMUStateSize and
    /// fmi3SerializeFMUState.
    pub state: sys::fmi3FMUState,
    /// The blob of fmi3DeserializeFMUState (and the buffer size of fmi3SerializeFMUState).
    pub blob: &'a [u8],
}

/// Calls `function` on `c` with benign arguments. `None` for the functions without an instance
/// (fmi3GetVersion and the three instantiate functions) and without a status
/// (fmi3FreeInstance, which is called).
///
/// For FMUs of this runtime only: `c` and the FMU state are passed on to the FMU under test,
/// whose part is to validate them (what the suite checks; they are never dereferenced here).
#[allow(clippy::not_unsafe_ptr_arg_deref)]
pub fn call_benign(
    api: &Api,
    c: sys::fmi3Instance,
    function: Function,
    args: Benign<'_>,
) -> Option<Status> {
    use Function as F;
    let Benign {
        time,
        step,
        mut state,
        blob,
    } = args;
    let (mut b1, mut b2, mut b3, mut b4, mut b5) = (false, false, false, false, false);
    let mut real = 0.0f64;
    let mut size = 0usize;
    let mut new_state: sys::fmi3FMUState = ptr::null_mut();
    let mut buffer = vec![0u8; blob.len()];
    // SAFETY: every array passed has the length passed (0 with NULL), every out-parameter is a
    // writable local, and `c` is NULL or a live handle (the caller's part).
    let result = unsafe {
        match function {
            F::GetVersion
            | F::InstantiateModelExchange
            | F::InstantiateCoSimulation
            | F::InstantiateScheduledExecution => return None,
            F::FreeInstance => {
                (api.free_instance)(c);
                return None;
            }
            F::SetDebugLogging => (api.set_debug_logging)(c, false, 0, ptr::null()),
            F::EnterInitializationMode => {
                (api.enter_initialization_mode)(c, false, 0.0, time, false, 0.0)
            }
            F::ExitInitializationMode => (api.exit_initialization_mode)(c),
            F::EnterEventMode => (api.enter_event_mode)(c),
            F::Terminate => (api.terminate)(c),
            F::Reset => (api.reset)(c),
            F::GetFloat32 => (api.get_float32)(c, ptr::null(), 0, ptr::null_mut(), 0),
            F::GetFloat64 => (api.get_float64)(c, ptr::null(), 0, ptr::null_mut(), 0),
            F::GetInt8 => (api.get_int8)(c, ptr::null(), 0, ptr::null_mut(), 0),
            F::GetUInt8 => (api.get_uint8)(c, ptr::null(), 0, ptr::null_mut(), 0),
            F::GetInt16 => (api.get_int16)(c, ptr::null(), 0, ptr::null_mut(), 0),
            F::GetUInt16 => (api.get_uint16)(c, ptr::null(), 0, ptr::null_mut(), 0),
            F::GetInt32 => (api.get_int32)(c, ptr::null(), 0, ptr::null_mut(), 0),
            F::GetUInt32 => (api.get_uint32)(c, ptr::null(), 0, ptr::null_mut(), 0),
            F::GetInt64 => (api.get_int64)(c, ptr::null(), 0, ptr::null_mut(), 0),
            F::GetUInt64 => (api.get_uint64)(c, ptr::null(), 0, ptr::null_mut(), 0),
            F::GetBoolean => (api.get_boolean)(c, ptr::null(), 0, ptr::null_mut(), 0),
            F::GetString => (api.get_string)(c, ptr::null(), 0, ptr::null_mut(), 0),
            F::GetBinary => {
                (api.get_binary)(c, ptr::null(), 0, ptr::null_mut(), ptr::null_mut(), 0)
            }
            F::GetClock => (api.get_clock)(c, ptr::null(), 0, ptr::null_mut()),
            F::SetFloat32 => (api.set_float32)(c, ptr::null(), 0, ptr::null(), 0),
            F::SetFloat64 => (api.set_float64)(c, ptr::null(), 0, ptr::null(), 0),
            F::SetInt8 => (api.set_int8)(c, ptr::null(), 0, ptr::null(), 0),
            F::SetUInt8 => (api.set_uint8)(c, ptr::null(), 0, ptr::null(), 0),
            F::SetInt16 => (api.set_int16)(c, ptr::null(), 0, ptr::null(), 0),
            F::SetUInt16 => (api.set_uint16)(c, ptr::null(), 0, ptr::null(), 0),
            F::SetInt32 => (api.set_int32)(c, ptr::null(), 0, ptr::null(), 0),
            F::SetUInt32 => (api.set_uint32)(c, ptr::null(), 0, ptr::null(), 0),
            F::SetInt64 => (api.set_int64)(c, ptr::null(), 0, ptr::null(), 0),
            F::SetUInt64 => (api.set_uint64)(c, ptr::null(), 0, ptr::null(), 0),
            F::SetBoolean => (api.set_boolean)(c, ptr::null(), 0, ptr::null(), 0),
            F::SetString => (api.set_string)(c, ptr::null(), 0, ptr::null(), 0),
            F::SetBinary => (api.set_binary)(c, ptr::null(), 0, ptr::null(), ptr::null(), 0),
            F::SetClock => (api.set_clock)(c, ptr::null(), 0, ptr::null()),
            F::GetNumberOfVariableDependencies => {
                (api.get_number_of_variable_dependencies)(c, 1, &mut size)
            }
            F::GetVariableDependencies => (api.get_variable_dependencies)(
                c,
                1,
                ptr::null_mut(),
                ptr::null_mut(),
                ptr::null_mut(),
                ptr::null_mut(),
                0,
            ),
            F::GetFMUState => (api.get_fmu_state)(c, &mut new_state),
            F::SetFMUState => (api.set_fmu_state)(c, state),
            F::FreeFMUState => (api.free_fmu_state)(c, &mut state),
            F::SerializedFMUStateSize => (api.serialized_fmu_state_size)(c, state, &mut size),
            F::SerializeFMUState => {
                (api.serialize_fmu_state)(c, state, buffer.as_mut_ptr(), buffer.len())
            }
            F::DeserializeFMUState => {
                (api.deserialize_fmu_state)(c, blob.as_ptr(), blob.len(), &mut new_state)
            }
            F::GetDirectionalDerivative => (api.get_directional_derivative)(
                c,
                ptr::null(),
                0,
                ptr::null(),
                0,
                ptr::null(),
                0,
                ptr::null_mut(),
                0,
            ),
            F::GetAdjointDerivative => (api.get_adjoint_derivative)(
                c,
                ptr::null(),
                0,
                ptr::null(),
                0,
                ptr::null(),
                0,
                ptr::null_mut(),
                0,
            ),
            F::EnterConfigurationMode => (api.enter_configuration_mode)(c),
            F::ExitConfigurationMode => (api.exit_configuration_mode)(c),
            F::GetIntervalDecimal => {
                (api.get_interval_decimal)(c, ptr::null(), 0, ptr::null_mut(), ptr::null_mut())
            }
            F::GetIntervalFraction => (api.get_interval_fraction)(
                c,
                ptr::null(),
                0,
                ptr::null_mut(),
                ptr::null_mut(),
                ptr::null_mut(),
            ),
            F::GetShiftDecimal => (api.get_shift_decimal)(c, ptr::null(), 0, ptr::null_mut()),
            F::GetShiftFraction => {
                (api.get_shift_fraction)(c, ptr::null(), 0, ptr::null_mut(), ptr::null_mut())
            }
            F::SetIntervalDecimal => (api.set_interval_decimal)(c, ptr::null(), 0, ptr::null()),
            F::SetIntervalFraction => {
                (api.set_interval_fraction)(c, ptr::null(), 0, ptr::null(), ptr::null())
            }
            F::SetShiftDecimal => (api.set_shift_decimal)(c, ptr::null(), 0, ptr::null()),
            F::SetShiftFraction => {
                (api.set_shift_fraction)(c, ptr::null(), 0, ptr::null(), ptr::null())
            }
            F::EvaluateDiscreteStates => (api.evaluate_discrete_states)(c),
            F::UpdateDiscreteStates => (api.update_discrete_states)(
                c, &mut b1, &mut b2, &mut b3, &mut b4, &mut b5, &mut real,
            ),
            F::EnterContinuousTimeMode => (api.enter_continuous_time_mode)(c),
            F::CompletedIntegratorStep => {
                (api.completed_integrator_step)(c, true, &mut b1, &mut b2)
            }
            F::SetTime => (api.set_time)(c, time),
            F::SetContinuousStates => (api.set_continuous_states)(c, ptr::null(), 0),
            F::GetContinuousStateDerivatives => {
                (api.get_continuous_state_derivatives)(c, ptr::null_mut(), 0)
            }
            F::GetEventIndicators => (api.get_event_indicators)(c, ptr::null_mut(), 0),
            F::GetContinuousStates => (api.get_continuous_states)(c, ptr::null_mut(), 0),
            F::GetNominalsOfContinuousStates => {
                (api.get_nominals_of_continuous_states)(c, ptr::null_mut(), 0)
            }
            F::GetNumberOfEventIndicators => (api.get_number_of_event_indicators)(c, &mut size),
            F::GetNumberOfContinuousStates => (api.get_number_of_continuous_states)(c, &mut size),
            F::EnterStepMode => (api.enter_step_mode)(c),
            F::GetOutputDerivatives => {
                (api.get_output_derivatives)(c, ptr::null(), 0, ptr::null(), ptr::null_mut(), 0)
            }
            F::DoStep => (api.do_step)(c, time, step, false, &mut b1, &mut b2, &mut b3, &mut real),
            F::ActivateModelPartition => (api.activate_model_partition)(c, 0, time),
        }
    };
    // An FMU state handed out here (into `new_state`) is freed with the instance.
    Some(status(result))
}

impl Session<'_> {
    /// Calls `function` on this instance the way a careless master might: every length argument
    /// is `n`, and pointer argument `i` (counted from 0 in the C signature, without the instance
    /// and the FMU-state values, which are always NULL) is NULL when bit `i` of `nulls` is set,
    /// else a scratch array of `n` elements (zeros: value reference 0, 0.0, false; "logAll" for
    /// categories; writable for out-parameters). fmi3DoStep steps from the session's time by
    /// the subject's step size. `None` for the functions without an instance or without a
    /// status (fmi3FreeInstance is called).
    ///
    /// For FMUs of this runtime only: its C boundary checks every pointer before use, and
    /// refusing NULL with a positive length is what such a call tests.
    pub fn call_with_nulls(&mut self, function: Function, n: usize, nulls: u8) -> Option<Status> {
        use Function as F;
        fn pick<T>(nulls: u8, bit: u8, scratch: &mut [T]) -> *mut T {
            if nulls & (1 << bit) != 0 {
                ptr::null_mut()
            } else {
                scratch.as_mut_ptr()
            }
        }
        fn one<T>(nulls: u8, bit: u8, slot: &mut T) -> *mut T {
            if nulls & (1 << bit) != 0 {
                ptr::null_mut()
            } else {
                slot
            }
        }
        let api = self.subject.api.clone();
        let c = self.c;
        let len = n.max(1);
        let mut vrs = vec![0u32; len];
        let mut reals = vec![0.0f64; len];
        let mut reals2 = vec![0.0f64; len];
        let mut floats = vec![0.0f32; len];
        let mut bytes = vec![0u8; len];
        let mut i8s = vec![0i8; len];
        let mut i16s = vec![0i16; len];
        let mut u16s = vec![0u16; len];
        let mut i32s = vec![0i32; len];
        let mut u32s = vec![0u32; len];
        let mut i64s = vec![0i64; len];
        let mut u64s = vec![0u64; len];
        let mut u64s2 = vec![0u64; len];
        let mut sizes = vec![0usize; len];
        let mut sizes2 = vec![0usize; len];
        let mut kinds = vec![0 as sys::fmi3DependencyKind; len];
        let mut qualifiers = vec![0 as sys::fmi3IntervalQualifier; len];
        let mut strings: Vec<sys::fmi3String> = vec![c"logAll".as_ptr(); len];
        let mut binaries: Vec<sys::fmi3Binary> = vec![bytes.as_ptr(); len];
        let mut flags = [false; 6];
        let mut slot: sys::fmi3FMUState = ptr::null_mut();
        let mut size = 0usize;
        let mut real = 0.0f64;
        let time = self.time;
        let h = self.subject.step_size;
        let bools = |scratch: &mut [u8], bit: u8| pick(nulls, bit, scratch).cast::<bool>();
        // SAFETY: every pointer passed is NULL or points to a live scratch buffer of at least
        // `n` elements of the argument's type (writable for out-parameters, one element for the
        // single out-parameters), so that a length of `n` never reaches past a buffer; string
        // arrays hold valid NUL-terminated strings; Boolean arrays are bytes of 0; `c` is the
        // session's live handle. A NULL with a positive length is refused by this runtime before
        // any dereference (the contract documented in `fmi3::ffi`), which is what the call tests.
        let result = unsafe {
            match function {
                F::GetVersion
                | F::InstantiateModelExchange
                | F::InstantiateCoSimulation
                | F::InstantiateScheduledExecution => return None,
                F::FreeInstance => {
                    self.free();
                    return None;
                }
                F::SetDebugLogging => {
                    (api.set_debug_logging)(c, true, n, pick(nulls, 0, &mut strings))
                }
                F::EnterInitializationMode => {
                    (api.enter_initialization_mode)(c, false, 0.0, time, false, 0.0)
                }
                F::ExitInitializationMode => (api.exit_initialization_mode)(c),
                F::EnterEventMode => (api.enter_event_mode)(c),
                F::Terminate => (api.terminate)(c),
                F::Reset => (api.reset)(c),
                F::GetFloat32 => (api.get_float32)(
                    c,
                    pick(nulls, 0, &mut vrs),
                    n,
                    pick(nulls, 1, &mut floats),
                    n,
                ),
                F::GetFloat64 => (api.get_float64)(
                    c,
                    pick(nulls, 0, &mut vrs),
                    n,
                    pick(nulls, 1, &mut reals),
                    n,
                ),
                F::GetInt8 => {
                    (api.get_int8)(c, pick(nulls, 0, &mut vrs), n, pick(nulls, 1, &mut i8s), n)
                }
                F::GetUInt8 => (api.get_uint8)(
                    c,
                    pick(nulls, 0, &mut vrs),
                    n,
                    pick(nulls, 1, &mut bytes),
                    n,
                ),
                F::GetInt16 => {
                    (api.get_int16)(c, pick(nulls, 0, &mut vrs), n, pick(nulls, 1, &mut i16s), n)
                }
                F::GetUInt16 => {
                    (api.get_uint16)(c, pick(nulls, 0, &mut vrs), n, pick(nulls, 1, &mut u16s), n)
                }
                F::GetInt32 => {
                    (api.get_int32)(c, pick(nulls, 0, &mut vrs), n, pick(nulls, 1, &mut i32s), n)
                }
                F::GetUInt32 => {
                    (api.get_uint32)(c, pick(nulls, 0, &mut vrs), n, pick(nulls, 1, &mut u32s), n)
                }
                F::GetInt64 => {
                    (api.get_int64)(c, pick(nulls, 0, &mut vrs), n, pick(nulls, 1, &mut i64s), n)
                }
                F::GetUInt64 => {
                    (api.get_uint64)(c, pick(nulls, 0, &mut vrs), n, pick(nulls, 1, &mut u64s), n)
                }
                F::GetBoolean => {
                    (api.get_boolean)(c, pick(nulls, 0, &mut vrs), n, bools(&mut bytes, 1), n)
                }
                F::GetString => (api.get_string)(
                    c,
                    pick(nulls, 0, &mut vrs),
                    n,
                    pick(nulls, 1, &mut strings),
                    n,
                ),
                F::GetBinary => (api.get_binary)(
                    c,
                    pick(nulls, 0, &mut vrs),
                    n,
                    pick(nulls, 1, &mut sizes),
                    pick(nulls, 2, &mut binaries),
                    n,
                ),
                F::GetClock => {
                    (api.get_clock)(c, pick(nulls, 0, &mut vrs), n, bools(&mut bytes, 1))
                }
                F::SetFloat32 => (api.set_float32)(
                    c,
                    pick(nulls, 0, &mut vrs),
                    n,
                    pick(nulls, 1, &mut floats),
                    n,
                ),
                F::SetFloat64 => (api.set_float64)(
                    c,
                    pick(nulls, 0, &mut vrs),
                    n,
                    pick(nulls, 1, &mut reals),
                    n,
                ),
                F::SetInt8 => {
                    (api.set_int8)(c, pick(nulls, 0, &mut vrs), n, pick(nulls, 1, &mut i8s), n)
                }
                F::SetUInt8 => (api.set_uint8)(
                    c,
                    pick(nulls, 0, &mut vrs),
                    n,
                    pick(nulls, 1, &mut bytes),
                    n,
                ),
                F::SetInt16 => {
                    (api.set_int16)(c, pick(nulls, 0, &mut vrs), n, pick(nulls, 1, &mut i16s), n)
                }
                F::SetUInt16 => {
                    (api.set_uint16)(c, pick(nulls, 0, &mut vrs), n, pick(nulls, 1, &mut u16s), n)
                }
                F::SetInt32 => {
                    (api.set_int32)(c, pick(nulls, 0, &mut vrs), n, pick(nulls, 1, &mut i32s), n)
                }
                F::SetUInt32 => {
                    (api.set_uint32)(c, pick(nulls, 0, &mut vrs), n, pick(nulls, 1, &mut u32s), n)
                }
                F::SetInt64 => {
                    (api.set_int64)(c, pick(nulls, 0, &mut vrs), n, pick(nulls, 1, &mut i64s), n)
                }
                F::SetUInt64 => {
                    (api.set_uint64)(c, pick(nulls, 0, &mut vrs), n, pick(nulls, 1, &mut u64s), n)
                }
                F::SetBoolean => {
                    (api.set_boolean)(c, pick(nulls, 0, &mut vrs), n, bools(&mut bytes, 1), n)
                }
                F::SetString => (api.set_string)(
                    c,
                    pick(nulls, 0, &mut vrs),
                    n,
                    pick(nulls, 1, &mut strings),
                    n,
                ),
                F::SetBinary => (api.set_binary)(
                    c,
                    pick(nulls, 0, &mut vrs),
                    n,
                    pick(nulls, 1, &mut sizes),
                    pick(nulls, 2, &mut binaries),
                    n,
                ),
                F::SetClock => {
                    (api.set_clock)(c, pick(nulls, 0, &mut vrs), n, bools(&mut bytes, 1))
                }
                F::GetNumberOfVariableDependencies => {
                    (api.get_number_of_variable_dependencies)(c, 1, one(nulls, 0, &mut size))
                }
                F::GetVariableDependencies => (api.get_variable_dependencies)(
                    c,
                    1,
                    pick(nulls, 0, &mut sizes),
                    pick(nulls, 1, &mut vrs),
                    pick(nulls, 2, &mut sizes2),
                    pick(nulls, 3, &mut kinds),
                    n,
                ),
                F::GetFMUState => (api.get_fmu_state)(c, one(nulls, 0, &mut slot)),
                F::SetFMUState => (api.set_fmu_state)(c, ptr::null_mut()),
                F::FreeFMUState => (api.free_fmu_state)(c, one(nulls, 0, &mut slot)),
                F::SerializedFMUStateSize => {
                    (api.serialized_fmu_state_size)(c, ptr::null_mut(), one(nulls, 0, &mut size))
                }
                F::SerializeFMUState => {
                    (api.serialize_fmu_state)(c, ptr::null_mut(), pick(nulls, 0, &mut bytes), n)
                }
                F::DeserializeFMUState => (api.deserialize_fmu_state)(
                    c,
                    pick(nulls, 0, &mut bytes).cast_const(),
                    n,
                    one(nulls, 1, &mut slot),
                ),
                F::GetDirectionalDerivative => (api.get_directional_derivative)(
                    c,
                    pick(nulls, 0, &mut vrs),
                    n,
                    pick(nulls, 1, &mut u32s),
                    n,
                    pick(nulls, 2, &mut reals),
                    n,
                    pick(nulls, 3, &mut reals2),
                    n,
                ),
                F::GetAdjointDerivative => (api.get_adjoint_derivative)(
                    c,
                    pick(nulls, 0, &mut vrs),
                    n,
                    pick(nulls, 1, &mut u32s),
                    n,
                    pick(nulls, 2, &mut reals),
                    n,
                    pick(nulls, 3, &mut reals2),
                    n,
                ),
                F::EnterConfigurationMode => (api.enter_configuration_mode)(c),
                F::ExitConfigurationMode => (api.exit_configuration_mode)(c),
                F::GetIntervalDecimal => (api.get_interval_decimal)(
                    c,
                    pick(nulls, 0, &mut vrs),
                    n,
                    pick(nulls, 1, &mut reals),
                    pick(nulls, 2, &mut qualifiers),
                ),
                F::GetIntervalFraction => (api.get_interval_fraction)(
                    c,
                    pick(nulls, 0, &mut vrs),
                    n,
                    pick(nulls, 1, &mut u64s),
                    pick(nulls, 2, &mut u64s2),
                    pick(nulls, 3, &mut qualifiers),
                ),
                F::GetShiftDecimal => (api.get_shift_decimal)(
                    c,
                    pick(nulls, 0, &mut vrs),
                    n,
                    pick(nulls, 1, &mut reals),
                ),
                F::GetShiftFraction => (api.get_shift_fraction)(
                    c,
                    pick(nulls, 0, &mut vrs),
                    n,
                    pick(nulls, 1, &mut u64s),
                    pick(nulls, 2, &mut u64s2),
                ),
                F::SetIntervalDecimal => (api.set_interval_decimal)(
                    c,
                    pick(nulls, 0, &mut vrs),
                    n,
                    pick(nulls, 1, &mut reals),
                ),
                F::SetIntervalFraction => (api.set_interval_fraction)(
                    c,
                    pick(nulls, 0, &mut vrs),
                    n,
                    pick(nulls, 1, &mut u64s),
                    pick(nulls, 2, &mut u64s2),
                ),
                F::SetShiftDecimal => (api.set_shift_decimal)(
                    c,
                    pick(nulls, 0, &mut vrs),
                    n,
                    pick(nulls, 1, &mut reals),
                ),
                F::SetShiftFraction => (api.set_shift_fraction)(
                    c,
                    pick(nulls, 0, &mut vrs),
                    n,
                    pick(nulls, 1, &mut u64s),
                    pick(nulls, 2, &mut u64s2),
                ),
                F::EvaluateDiscreteStates => (api.evaluate_discrete_states)(c),
                F::UpdateDiscreteStates => {
                    let [a, b, d, e, f, _] = &mut flags;
                    (api.update_discrete_states)(
                        c,
                        one(nulls, 0, a),
                        one(nulls, 1, b),
                        one(nulls, 2, d),
                        one(nulls, 3, e),
                        one(nulls, 4, f),
                        one(nulls, 5, &mut real),
                    )
                }
                F::EnterContinuousTimeMode => (api.enter_continuous_time_mode)(c),
                F::CompletedIntegratorStep => {
                    let [a, b, ..] = &mut flags;
                    (api.completed_integrator_step)(c, true, one(nulls, 0, a), one(nulls, 1, b))
                }
                F::SetTime => (api.set_time)(c, time),
                F::SetContinuousStates => {
                    (api.set_continuous_states)(c, pick(nulls, 0, &mut reals), n)
                }
                F::GetContinuousStateDerivatives => {
                    (api.get_continuous_state_derivatives)(c, pick(nulls, 0, &mut reals), n)
                }
                F::GetEventIndicators => {
                    (api.get_event_indicators)(c, pick(nulls, 0, &mut reals), n)
                }
                F::GetContinuousStates => {
                    (api.get_continuous_states)(c, pick(nulls, 0, &mut reals), n)
                }
                F::GetNominalsOfContinuousStates => {
                    (api.get_nominals_of_continuous_states)(c, pick(nulls, 0, &mut reals), n)
                }
                F::GetNumberOfEventIndicators => {
                    (api.get_number_of_event_indicators)(c, one(nulls, 0, &mut size))
                }
                F::GetNumberOfContinuousStates => {
                    (api.get_number_of_continuous_states)(c, one(nulls, 0, &mut size))
                }
                F::EnterStepMode => (api.enter_step_mode)(c),
                F::GetOutputDerivatives => (api.get_output_derivatives)(
                    c,
                    pick(nulls, 0, &mut vrs),
                    n,
                    pick(nulls, 1, &mut i32s),
                    pick(nulls, 2, &mut reals),
                    n,
                ),
                F::DoStep => {
                    let [a, b, d, ..] = &mut flags;
                    (api.do_step)(
                        c,
                        time,
                        h,
                        false,
                        one(nulls, 0, a),
                        one(nulls, 1, b),
                        one(nulls, 2, d),
                        one(nulls, 3, &mut real),
                    )
                }
                F::ActivateModelPartition => (api.activate_model_partition)(c, 0, time),
            }
        };
        // An FMU state handed out here (into the scratch slot) is freed with the instance.
        Some(status(result))
    }
}
