//! The C boundary of FMI 3.0: one generic function per function of `fmi3Functions.h` that does
//! something, called by the shims that [`export_fmu!`](crate::export_fmu) emits (compiled once
//! per model, not once per symbol).
//!
//! Every function with an instance argument goes through [`guard`] (the shared entry of
//! `fmu_runtime`): a handle that is not a live instance of this library (NULL, freed, foreign,
//! made up) → `fmi3Error`, nothing read; then, inside `catch_unwind`, the state check of
//! [`crate::state::TABLE`], then the arguments (NULL only with a zero length; `nValues` equal
//! to the elements the value references name), then the safe logic of `instance.rs`.
//!
//! Booleans from C: an `fmi3Boolean` *array* (fmi3SetBoolean's values) is read as bytes and
//! anything but 0 or 1 is refused; a scalar `fmi3Boolean` argument follows the C ABI.

mod export;

use std::ffi::{c_char, CStr};
use std::ptr;

pub use fmi_sys::fmi3 as sys;
pub use fmi_sys::fmi3::{
    fmi3Binary, fmi3Boolean, fmi3Byte, fmi3Clock, fmi3ClockUpdateCallback, fmi3DependencyKind,
    fmi3FMUState, fmi3Float32, fmi3Float64, fmi3Instance, fmi3InstanceEnvironment, fmi3Int16,
    fmi3Int32, fmi3Int64, fmi3Int8, fmi3IntermediateUpdateCallback, fmi3IntervalQualifier,
    fmi3LockPreemptionCallback, fmi3LogMessageCallback, fmi3Status, fmi3String, fmi3UInt16,
    fmi3UInt32, fmi3UInt64, fmi3UInt8, fmi3UnlockPreemptionCallback, fmi3ValueReference,
};
use fmu_runtime::c_args::{input, out_param, output};
use fmu_runtime::entry;
use fmu_runtime::guard::{guarded, install_hook};
use fmu_runtime::log::Category;
use fmu_runtime::registry;
use fmu_runtime::ValueKind;
use model_description::FmuModel;

use crate::guid::instantiation_token;
use crate::instance::{refused, Instance, Outcome};
use crate::logger::{log_without_instance, Logger};
use crate::state::Function;
use crate::status::Status;
use crate::values::{Boolean, Float64, Int64};

/// Runs `body` on the instance behind `instance`: registry and model check, `catch_unwind`,
/// state check (`fmu_runtime::entry::call`).
///
/// # Safety
/// `instance` is not used by another thread during the call (FMI 3.0).
pub(crate) unsafe fn guard<M: FmuModel>(
    instance: fmi3Instance,
    function: Function,
    body: impl FnOnce(&mut Instance<M>) -> Outcome,
) -> fmi3Status {
    // SAFETY: forwarded from the caller.
    unsafe { entry::call::<Instance<M>>(instance as usize, function, body) }.to_c()
}

/// A C string argument as text, NULL as `None`.
///
/// # Safety
/// A non-NULL `text` is NUL-terminated (FMI contract).
unsafe fn text<'a>(text: fmi3String) -> Option<&'a CStr> {
    // SAFETY: the caller's contract.
    (!text.is_null()).then(|| unsafe { CStr::from_ptr(text) })
}

// ---- common functions ----------------------------------------------------------------------

/// fmi3GetVersion: `"3.0"`.
pub fn get_version() -> *const c_char {
    c"3.0".as_ptr()
}

/// fmi3SetDebugLogging.
///
/// # Safety
/// The FMI 3.0 contract of fmi3SetDebugLogging.
pub unsafe fn set_debug_logging<M: FmuModel>(
    instance: fmi3Instance,
    logging_on: fmi3Boolean,
    n_categories: usize,
    categories: *const fmi3String,
) -> fmi3Status {
    let body = |instance: &mut Instance<M>| {
        let chosen = if n_categories == 0 {
            None
        } else {
            // SAFETY: `categories` holds `n_categories` pointers (FMI contract).
            let names = unsafe { input(categories, n_categories, "categories")? };
            let mut chosen = [false; 4];
            for (i, &name) in names.iter().enumerate() {
                // SAFETY: a non-NULL category is a NUL-terminated string (FMI contract).
                let Some(name) = (unsafe { text(name) }) else {
                    return refused(format!("categories[{i}] is NULL"));
                };
                match Category::from_name(name.to_bytes()) {
                    Some(category) => chosen[category as usize] = true,
                    None => return refused(Category::unknown(name.to_bytes())),
                }
            }
            Some(chosen)
        };
        instance.set_debug_logging(logging_on, chosen)
    };
    // SAFETY: forwarded from the caller.
    unsafe { guard::<M>(instance, Function::SetDebugLogging, body) }
}

/// fmi3InstantiateModelExchange and fmi3InstantiateScheduledExecution: NULL, logged.
///
/// # Safety
/// The FMI 3.0 contract of those functions (strings NUL-terminated or NULL).
pub unsafe fn refuse_instantiation<M: FmuModel>(
    function: Function,
    instance_name: fmi3String,
    instance_environment: fmi3InstanceEnvironment,
    log_message: fmi3LogMessageCallback,
) -> fmi3Instance {
    let _ = guarded(|| {
        let message = format!(
            "{function}: {} implements Co-Simulation only (modelDescription.xml has a \
             <CoSimulation> element and no other): instantiate it with \
             fmi3InstantiateCoSimulation",
            M::table().info.model_identifier
        );
        // SAFETY: the master's callback and instanceName (NULL or NUL-terminated).
        unsafe { log_without_instance(log_message, instance_environment, instance_name, &message) };
    });
    ptr::null_mut()
}

/// fmi3InstantiateCoSimulation: NULL for every refusal, logged when there is a callback.
///
/// # Safety
/// The FMI 3.0 contract: every non-NULL string is NUL-terminated.
#[allow(clippy::too_many_arguments)] // the C signature of fmi3InstantiateCoSimulation
pub unsafe fn instantiate_co_simulation<M: FmuModel>(
    instance_name: fmi3String,
    instantiation_token_given: fmi3String,
    _resource_path: fmi3String,
    _visible: fmi3Boolean,
    logging_on: fmi3Boolean,
    event_mode_used: fmi3Boolean,
    _early_return_allowed: fmi3Boolean,
    instance_environment: fmi3InstanceEnvironment,
    log_message: fmi3LogMessageCallback,
) -> fmi3Instance {
    install_hook();
    let result = guarded(|| {
        let refuse = |message: &str| {
            let message = format!("fmi3InstantiateCoSimulation: {message}");
            // SAFETY: the master's callback and instanceName (NULL or NUL-terminated).
            unsafe {
                log_without_instance(log_message, instance_environment, instance_name, &message)
            };
            ptr::null_mut()
        };
        // SAFETY: a non-NULL string is NUL-terminated (FMI contract); it is copied.
        let Some(name) = (unsafe { text(instance_name) }) else {
            return refuse("instanceName is NULL");
        };
        let name = name.to_string_lossy().into_owned();
        if name.trim().is_empty() {
            return refuse(
                "instanceName is empty or white space only (FMI 3.0: it must have at least one \
                 character that is not a white space)",
            );
        }
        let expected = instantiation_token::<M>();
        // SAFETY: as above.
        let Some(given) = (unsafe { text(instantiation_token_given) }) else {
            return refuse(&format!(
                "instantiationToken is NULL; this FMU's token is {expected}"
            ));
        };
        if given.to_bytes() != expected.as_bytes() {
            return refuse(&format!(
                "instantiationToken {} does not match this FMU's token {expected} \
                 (modelDescription.xml and binary of different builds?)",
                given.to_string_lossy()
            ));
        }
        let info = &M::table().info;
        if event_mode_used && !info.event_mode {
            return refuse(&format!(
                "eventModeUsed = true, but {} has no Event Mode (hasEventMode = false in \
                 modelDescription.xml; FMI 3.0 section 2.3: the FMU must then raise an error): \
                 instantiate it with eventModeUsed = false",
                info.model_identifier
            ));
        }
        let logger = Logger::new(log_message, instance_environment, &name, logging_on);
        let instance = Instance::<M>::new(logger, expected, event_mode_used);
        if instance.logger().enabled(Category::Events) {
            instance.logger().emit(
                Status::Ok,
                Category::Events,
                &format!(
                    "fmi3InstantiateCoSimulation: instance \"{name}\" of {} (token {expected}, \
                     eventModeUsed = {event_mode_used})",
                    info.model_identifier
                ),
            );
        }
        match entry::register(instance) {
            Some(handle) => handle as fmi3Instance,
            None => refuse(&format!(
                "{} instances of this FMU are alive in this process already: free some with \
                 fmi3FreeInstance first",
                registry::CAPACITY
            )),
        }
    });
    result.unwrap_or_else(|panic| {
        let message = format!("fmi3InstantiateCoSimulation: panic in the FMU: {panic}");
        let _ = guarded(|| {
            // SAFETY: as above.
            unsafe {
                log_without_instance(log_message, instance_environment, instance_name, &message)
            };
        });
        ptr::null_mut()
    })
}

/// fmi3FreeInstance: frees the instance and every FMU state it handed out. NULL is ignored.
///
/// # Safety
/// `instance` is NULL or a handle of this library; it is not used afterwards.
pub unsafe fn free_instance<M: FmuModel>(instance: fmi3Instance) {
    let may_free = |instance: &Instance<M>| {
        instance.retire();
        true
    };
    // SAFETY: forwarded from the caller.
    unsafe { entry::free::<Instance<M>>(instance as usize, may_free) }
}

/// fmi3EnterInitializationMode (`tolerance` is not used: the models have their own).
///
/// # Safety
/// The FMI 3.0 contract (a live handle).
pub unsafe fn enter_initialization_mode<M: FmuModel>(
    instance: fmi3Instance,
    _tolerance_defined: fmi3Boolean,
    _tolerance: fmi3Float64,
    start_time: fmi3Float64,
    stop_time_defined: fmi3Boolean,
    stop_time: fmi3Float64,
) -> fmi3Status {
    let stop = stop_time_defined.then_some(stop_time);
    let body = |instance: &mut Instance<M>| instance.enter_initialization_mode(start_time, stop);
    // SAFETY: forwarded from the caller.
    unsafe { guard::<M>(instance, Function::EnterInitializationMode, body) }
}

/// A function without arguments besides the instance: fmi3ExitInitializationMode,
/// fmi3EnterEventMode, fmi3EnterStepMode, fmi3Terminate, fmi3Reset.
///
/// # Safety
/// The FMI 3.0 contract (a live handle).
pub unsafe fn simple<M: FmuModel>(instance: fmi3Instance, function: Function) -> fmi3Status {
    let body = |instance: &mut Instance<M>| match function {
        Function::ExitInitializationMode => instance.exit_initialization_mode(),
        Function::EnterEventMode => instance.enter_event_mode(),
        Function::EnterStepMode => instance.enter_step_mode(),
        Function::Terminate => instance.terminate(),
        Function::Reset => instance.reset(),
        other => refused(unsupported_reason(other)),
    };
    // SAFETY: forwarded from the caller.
    unsafe { guard::<M>(instance, function, body) }
}

// ---- get / set -----------------------------------------------------------------------------

/// fmi3GetFloat64: `time` (value reference 0) gives the instance's time.
///
/// # Safety
/// The FMI 3.0 contract: `vrs` holds `n_vrs` and `values` `n_values` elements (NULL allowed
/// with a length of 0).
pub unsafe fn get_float64<M: FmuModel>(
    instance: fmi3Instance,
    vrs: *const fmi3ValueReference,
    n_vrs: usize,
    values: *mut fmi3Float64,
    n_values: usize,
) -> fmi3Status {
    // SAFETY: forwarded from the caller.
    unsafe {
        get::<M, Float64>(
            instance,
            Function::GetFloat64,
            vrs,
            n_vrs,
            values,
            n_values,
            "Float64",
            |t| t,
        )
    }
}

/// fmi3GetInt64 (integers and enumerations).
///
/// # Safety
/// As [`get_float64`].
pub unsafe fn get_int64<M: FmuModel>(
    instance: fmi3Instance,
    vrs: *const fmi3ValueReference,
    n_vrs: usize,
    values: *mut fmi3Int64,
    n_values: usize,
) -> fmi3Status {
    // SAFETY: forwarded from the caller.
    unsafe {
        get::<M, Int64>(
            instance,
            Function::GetInt64,
            vrs,
            n_vrs,
            values,
            n_values,
            "Int64",
            |_| 0,
        )
    }
}

/// fmi3GetBoolean: writes true or false.
///
/// # Safety
/// As [`get_float64`].
pub unsafe fn get_boolean<M: FmuModel>(
    instance: fmi3Instance,
    vrs: *const fmi3ValueReference,
    n_vrs: usize,
    values: *mut fmi3Boolean,
    n_values: usize,
) -> fmi3Status {
    // A C `bool` is one byte; 0 and 1 are the only values written.
    let bytes = values.cast::<u8>();
    // SAFETY: forwarded from the caller.
    unsafe {
        get::<M, Boolean>(
            instance,
            Function::GetBoolean,
            vrs,
            n_vrs,
            bytes,
            n_values,
            "Boolean",
            |_| 0,
        )
    }
}

/// fmi3SetFloat64: NaN, infinities and rule violations refused, naming the variable.
///
/// # Safety
/// As [`get_float64`].
pub unsafe fn set_float64<M: FmuModel>(
    instance: fmi3Instance,
    vrs: *const fmi3ValueReference,
    n_vrs: usize,
    values: *const fmi3Float64,
    n_values: usize,
) -> fmi3Status {
    // SAFETY: forwarded from the caller.
    unsafe {
        set::<M, Float64>(
            instance,
            Function::SetFloat64,
            vrs,
            n_vrs,
            values,
            n_values,
            "Float64",
        )
    }
}

/// fmi3SetInt64 (integers and enumerations).
///
/// # Safety
/// As [`get_float64`].
pub unsafe fn set_int64<M: FmuModel>(
    instance: fmi3Instance,
    vrs: *const fmi3ValueReference,
    n_vrs: usize,
    values: *const fmi3Int64,
    n_values: usize,
) -> fmi3Status {
    // SAFETY: forwarded from the caller.
    unsafe {
        set::<M, Int64>(
            instance,
            Function::SetInt64,
            vrs,
            n_vrs,
            values,
            n_values,
            "Int64",
        )
    }
}

/// fmi3SetBoolean: each value read as its byte; anything but 0 or 1 refused.
///
/// # Safety
/// As [`get_float64`].
pub unsafe fn set_boolean<M: FmuModel>(
    instance: fmi3Instance,
    vrs: *const fmi3ValueReference,
    n_vrs: usize,
    values: *const fmi3Boolean,
    n_values: usize,
) -> fmi3Status {
    let bytes = values.cast::<u8>();
    // SAFETY: forwarded from the caller.
    unsafe {
        set::<M, Boolean>(
            instance,
            Function::SetBoolean,
            vrs,
            n_vrs,
            bytes,
            n_values,
            "Boolean",
        )
    }
}

/// fmi3Get{Float64,Int64,Boolean}: the arrays checked, then [`Instance::get_values`].
///
/// # Safety
/// As [`get_float64`].
#[allow(clippy::too_many_arguments)] // the C arguments, the function and the type
unsafe fn get<M: FmuModel, K: ValueKind>(
    instance: fmi3Instance,
    function: Function,
    vrs: *const fmi3ValueReference,
    n_vrs: usize,
    values: *mut K::C,
    n_values: usize,
    type_name: &'static str,
    time_value: fn(f64) -> K::C,
) -> fmi3Status {
    let body = |instance: &mut Instance<M>| {
        // SAFETY: the arrays hold `n_vrs` and `n_values` elements (caller's contract).
        let (vrs, values) = unsafe {
            let vrs = input(vrs, n_vrs, "valueReferences")?;
            (vrs, output(values, n_values, "values", vrs)?)
        };
        instance.get_values::<K>(vrs, values, type_name, time_value)
    };
    // SAFETY: forwarded from the caller.
    unsafe { guard::<M>(instance, function, body) }
}

/// fmi3Set{Float64,Int64,Boolean}: the arrays checked, then [`Instance::set_values`].
///
/// # Safety
/// As [`get_float64`].
unsafe fn set<M: FmuModel, K: ValueKind>(
    instance: fmi3Instance,
    function: Function,
    vrs: *const fmi3ValueReference,
    n_vrs: usize,
    values: *const K::C,
    n_values: usize,
    type_name: &'static str,
) -> fmi3Status {
    let body = |instance: &mut Instance<M>| {
        // SAFETY: the arrays hold `n_vrs` and `n_values` elements (caller's contract).
        let (vrs, values) = unsafe {
            (
                input(vrs, n_vrs, "valueReferences")?,
                input(values, n_values, "values")?,
            )
        };
        instance.set_values::<K>(vrs, values, type_name)
    };
    // SAFETY: forwarded from the caller.
    unsafe { guard::<M>(instance, function, body) }
}

/// fmi3Get/Set of a type this FMU has no variable of (Float32, Int8 … UInt64 but Int64,
/// String, Binary, Clock): refused when it names value references, fmi3OK (and nothing
/// written) when it names none.
///
/// # Safety
/// `vrs` holds `n_vrs` elements (NULL allowed when `n_vrs` is 0); the value arrays are not read.
pub unsafe fn absent_type<M: FmuModel>(
    instance: fmi3Instance,
    function: Function,
    vrs: *const fmi3ValueReference,
    n_vrs: usize,
    n_values: usize,
) -> fmi3Status {
    let body =
        |_: &mut Instance<M>| {
            // SAFETY: `vrs` holds `n_vrs` elements (caller's contract).
            let vrs = unsafe { input(vrs, n_vrs, "valueReferences")? };
            let type_name = function
                .name()
                .trim_start_matches("fmi3Get")
                .trim_start_matches("fmi3Set");
            let id = M::table().info.model_identifier;
            match vrs.first() {
                Some(vr) => refused(format!(
                "value reference {vr} is not a{} {type_name} variable of {id} (it has none: its \
                 variables are Float64, Int64 and Boolean)",
                if type_name.starts_with(['I', 'U']) { "n" } else { "" }
            )),
                None if n_values != 0 => refused(format!(
                    "nValues = {n_values}, but no value reference names a value"
                )),
                None => Ok(Status::Ok),
            }
        };
    // SAFETY: forwarded from the caller.
    unsafe { guard::<M>(instance, function, body) }
}

// ---- FMU states ----------------------------------------------------------------------------

/// fmi3GetFMUState: a new FMU state when `*state` is NULL, else `*state` (one of this
/// instance's) overwritten.
///
/// # Safety
/// The FMI 3.0 contract: `state` points to a writable `fmi3FMUState`.
pub unsafe fn get_fmu_state<M: FmuModel>(
    instance: fmi3Instance,
    state: *mut fmi3FMUState,
) -> fmi3Status {
    let body = |instance: &mut Instance<M>| {
        // SAFETY: `state` is writable (caller's contract).
        let slot = unsafe { out_param(state, "FMUState")? };
        *slot = instance.get_fmu_state(*slot)?;
        Ok(Status::Ok)
    };
    // SAFETY: forwarded from the caller.
    unsafe { guard::<M>(instance, Function::GetFMUState, body) }
}

/// fmi3SetFMUState: the instance takes the FMU state's calling-sequence state too.
///
/// # Safety
/// The FMI 3.0 contract (a live handle). `state` is only compared, never dereferenced, unless
/// this instance handed it out.
pub unsafe fn set_fmu_state<M: FmuModel>(
    instance: fmi3Instance,
    state: fmi3FMUState,
) -> fmi3Status {
    // SAFETY: forwarded from the caller.
    unsafe { guard::<M>(instance, Function::SetFMUState, |i| i.set_fmu_state(state)) }
}

/// fmi3FreeFMUState: `*state` freed and set to NULL; `*state == NULL` is ignored.
///
/// # Safety
/// The FMI 3.0 contract: `state` points to a writable `fmi3FMUState`.
pub unsafe fn free_fmu_state<M: FmuModel>(
    instance: fmi3Instance,
    state: *mut fmi3FMUState,
) -> fmi3Status {
    let body = |instance: &mut Instance<M>| {
        // SAFETY: `state` is writable (caller's contract).
        let slot = unsafe { out_param(state, "FMUState")? };
        instance.free_fmu_state(*slot)?;
        *slot = ptr::null_mut();
        Ok(Status::Ok)
    };
    // SAFETY: forwarded from the caller.
    unsafe { guard::<M>(instance, Function::FreeFMUState, body) }
}

/// fmi3SerializedFMUStateSize.
///
/// # Safety
/// The FMI 3.0 contract: `size` points to a writable `size_t`.
pub unsafe fn serialized_fmu_state_size<M: FmuModel>(
    instance: fmi3Instance,
    state: fmi3FMUState,
    size: *mut usize,
) -> fmi3Status {
    let body = |instance: &mut Instance<M>| {
        // SAFETY: `size` is writable (caller's contract).
        let size = unsafe { out_param(size, "size")? };
        *size = instance.serialize_fmu_state(state)?.len();
        Ok(Status::Ok)
    };
    // SAFETY: forwarded from the caller.
    unsafe { guard::<M>(instance, Function::SerializedFMUStateSize, body) }
}

/// fmi3SerializeFMUState: `size` must be what fmi3SerializedFMUStateSize returned.
///
/// # Safety
/// The FMI 3.0 contract: `serialized_state` holds `size` writable bytes.
pub unsafe fn serialize_fmu_state<M: FmuModel>(
    instance: fmi3Instance,
    state: fmi3FMUState,
    serialized_state: *mut fmi3Byte,
    size: usize,
) -> fmi3Status {
    let body = |instance: &mut Instance<M>| {
        let blob = instance.serialize_fmu_state(state)?;
        if size != blob.len() {
            return refused(format!(
                "size = {size}, but fmi3SerializedFMUStateSize of this FMU state is {}",
                blob.len()
            ));
        }
        // SAFETY: `serialized_state` holds `size` writable bytes (caller's contract).
        let bytes = unsafe { output(serialized_state, size, "serializedState", &[])? };
        bytes.copy_from_slice(&blob);
        Ok(Status::Ok)
    };
    // SAFETY: forwarded from the caller.
    unsafe { guard::<M>(instance, Function::SerializeFMUState, body) }
}

/// fmi3DeserializeFMUState: a corrupt, truncated, foreign, other-standard or other-version blob
/// is refused and nothing changes.
///
/// # Safety
/// The FMI 3.0 contract: `serialized_state` holds `size` bytes, `state` points to a writable
/// `fmi3FMUState`.
pub unsafe fn deserialize_fmu_state<M: FmuModel>(
    instance: fmi3Instance,
    serialized_state: *const fmi3Byte,
    size: usize,
    state: *mut fmi3FMUState,
) -> fmi3Status {
    let body = |instance: &mut Instance<M>| {
        // SAFETY: the caller's contract, as documented above.
        let (blob, slot) = unsafe {
            (
                input(serialized_state, size, "serializedState")?,
                out_param(state, "FMUState")?,
            )
        };
        *slot = instance.deserialize_fmu_state(blob, *slot)?;
        Ok(Status::Ok)
    };
    // SAFETY: forwarded from the caller.
    unsafe { guard::<M>(instance, Function::DeserializeFMUState, body) }
}

// ---- Event Mode and Step Mode --------------------------------------------------------------

/// fmi3UpdateDiscreteStates: nothing to update (no discrete states, no clocks), no next event.
///
/// # Safety
/// The FMI 3.0 contract: every argument points to a writable value.
pub unsafe fn update_discrete_states<M: FmuModel>(
    instance: fmi3Instance,
    discrete_states_need_update: *mut fmi3Boolean,
    terminate_simulation: *mut fmi3Boolean,
    nominals_changed: *mut fmi3Boolean,
    values_changed: *mut fmi3Boolean,
    next_event_time_defined: *mut fmi3Boolean,
    next_event_time: *mut fmi3Float64,
) -> fmi3Status {
    let body = |_: &mut Instance<M>| {
        // SAFETY: each points to a writable value (caller's contract); all checked first.
        let flags = unsafe {
            [
                out_param(discrete_states_need_update, "discreteStatesNeedUpdate")?,
                out_param(terminate_simulation, "terminateSimulation")?,
                out_param(nominals_changed, "nominalsOfContinuousStatesChanged")?,
                out_param(values_changed, "valuesOfContinuousStatesChanged")?,
                out_param(next_event_time_defined, "nextEventTimeDefined")?,
            ]
        };
        // SAFETY: as above.
        let time = unsafe { out_param(next_event_time, "nextEventTime")? };
        for flag in flags {
            *flag = false;
        }
        *time = 0.0;
        Ok(Status::Ok)
    };
    // SAFETY: forwarded from the caller.
    unsafe { guard::<M>(instance, Function::UpdateDiscreteStates, body) }
}

/// fmi3DoStep: never returns early, never asks for event handling or termination;
/// `lastSuccessfulTime` is the time reached (the time before the step when it fails).
///
/// # Safety
/// The FMI 3.0 contract: the four out-parameters point to writable values.
#[allow(clippy::too_many_arguments)] // the C signature of fmi3DoStep
pub unsafe fn do_step<M: FmuModel>(
    instance: fmi3Instance,
    current_communication_point: fmi3Float64,
    communication_step_size: fmi3Float64,
    _no_set_fmu_state_prior_to_current_point: fmi3Boolean,
    event_handling_needed: *mut fmi3Boolean,
    terminate_simulation: *mut fmi3Boolean,
    early_return: *mut fmi3Boolean,
    last_successful_time: *mut fmi3Float64,
) -> fmi3Status {
    let body = |instance: &mut Instance<M>| {
        // SAFETY: each points to a writable value (caller's contract); all checked first.
        let (event, terminate, early, last) = unsafe {
            (
                out_param(event_handling_needed, "eventHandlingNeeded")?,
                out_param(terminate_simulation, "terminateSimulation")?,
                out_param(early_return, "earlyReturn")?,
                out_param(last_successful_time, "lastSuccessfulTime")?,
            )
        };
        *event = false;
        *terminate = false;
        *early = false;
        *last = instance.time();
        *last = instance.do_step(current_communication_point, communication_step_size)?;
        Ok(Status::Ok)
    };
    // SAFETY: forwarded from the caller.
    unsafe { guard::<M>(instance, Function::DoStep, body) }
}

// ---- what these FMUs do not support --------------------------------------------------------

/// Why `function` is refused: the capability flag or the interface type that excludes it.
pub fn unsupported_reason(function: Function) -> &'static str {
    use Function as F;
    match function {
        F::GetNumberOfVariableDependencies | F::GetVariableDependencies => {
            "providesPerElementDependencies is false in modelDescription.xml: the dependencies \
             are those of <ModelStructure>, per array variable"
        }
        F::GetDirectionalDerivative => {
            "providesDirectionalDerivatives is false in modelDescription.xml: this FMU provides \
             no directional derivatives"
        }
        F::GetAdjointDerivative => {
            "providesAdjointDerivatives is false in modelDescription.xml: this FMU provides no \
             adjoint derivatives"
        }
        F::EnterConfigurationMode | F::ExitConfigurationMode => {
            "this FMU has no structural parameters, so there is no Configuration Mode"
        }
        F::GetIntervalDecimal
        | F::GetIntervalFraction
        | F::GetShiftDecimal
        | F::GetShiftFraction
        | F::SetIntervalDecimal
        | F::SetIntervalFraction
        | F::SetShiftDecimal
        | F::SetShiftFraction => "this FMU has no clocks",
        F::EvaluateDiscreteStates => {
            "providesEvaluateDiscreteStates is false in modelDescription.xml"
        }
        F::GetOutputDerivatives => {
            "maxOutputDerivativeOrder is 0 in modelDescription.xml: this FMU provides no \
             output derivatives"
        }
        _ => {
            "this function belongs to Model Exchange or Scheduled Execution, and this FMU \
             implements Co-Simulation only"
        }
    }
}

/// A function this FMU does not support: the state check of the table first (a call in a
/// state the table forbids is an illegal call), then fmi3Error naming why.
///
/// # Safety
/// The FMI 3.0 contract (a live handle); no other argument is read.
pub unsafe fn unsupported<M: FmuModel>(instance: fmi3Instance, function: Function) -> fmi3Status {
    let body = |_: &mut Instance<M>| refused(unsupported_reason(function));
    // SAFETY: forwarded from the caller.
    unsafe { guard::<M>(instance, function, body) }
}
