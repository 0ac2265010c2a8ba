//! The C boundary: one generic function per FMI 2.0 function, called by the shims that
//! [`export_fmu!`](crate::export_fmu) emits (compiled once per model, not once per symbol).
//!
//! Every function with an instance argument goes through `guard`: a handle that is not a live
//! instance of this library (NULL, freed, foreign, made up; checked in the registry of
//! `fmu_runtime` without reading what it points to) → `fmi2Error`; then, inside
//! `catch_unwind`, the state check of [`crate::state::TABLE`], then the arguments (NULL only
//! with a zero length), then the safe logic of `instance.rs`. A panic becomes `fmi2Fatal`, a log
//! line, and a poisoned instance that accepts only fmi2FreeInstance.
//!
//! Booleans from C: a `fmi2Boolean` *value* of a variable (fmi2SetBoolean) must be fmi2True (1)
//! or fmi2False (0); anything else is refused naming the variable (it is almost always a wrong
//! array or an uninitialized value). A `fmi2Boolean` *flag* argument (`visible`, `loggingOn`,
//! `toleranceDefined`, `stopTimeDefined`, `noSetFMUStatePriorToCurrentPoint`) follows the C
//! convention the FMI headers imply (`fmi2Boolean` is `int`): nonzero is true.

mod export;

use std::ffi::{c_char, CStr};
use std::ptr;

use fmi_sys::fmi2 as sys;
pub use fmi_sys::fmi2::{
    fmi2Boolean, fmi2Byte, fmi2CallbackFunctions, fmi2Component, fmi2FMUstate, fmi2Integer,
    fmi2Real, fmi2Status, fmi2StatusKind, fmi2String, fmi2Type, fmi2ValueReference,
};
use fmu_runtime::c_args::{input, out_param, output};
use fmu_runtime::entry;
use fmu_runtime::guard::{guarded, install_hook};
use fmu_runtime::registry;
use model_description::FmuModel;

use crate::guid::guid;
use crate::instance::{refused, Instance, Outcome};
use crate::logger::{log_without_instance, Category, Logger};
use crate::state::Function;
use crate::status::Status;
use crate::values::{Boolean, Integer};
use fmu_runtime::ValueKind;

// ---- helpers -------------------------------------------------------------------------------

/// Runs `body` on the instance behind `c`: registry and model check, `catch_unwind`, state
/// check (`fmu_runtime::entry::call`).
///
/// # Safety
/// `c` is not used by another thread during the call (FMI 2.0).
pub(crate) unsafe fn guard<M: FmuModel>(
    c: fmi2Component,
    function: Function,
    body: impl FnOnce(&mut Instance<M>) -> Outcome,
) -> fmi2Status {
    // SAFETY: forwarded from the caller.
    unsafe { entry::call::<Instance<M>>(c as usize, function, body) }.to_c()
}

/// Refuses any String value reference: these FMUs have no String variable.
fn no_strings<M: FmuModel>(vrs: &[u32]) -> Outcome {
    match vrs.first() {
        None => Ok(Status::Ok),
        Some(vr) => refused(format!(
            "value reference {vr} is not a String variable of {} (it has none)",
            M::table().info.model_identifier
        )),
    }
}

// ---- common functions ----------------------------------------------------------------------

/// fmi2GetTypesPlatform: `"default"`.
pub fn get_types_platform() -> *const c_char {
    sys::fmi2TypesPlatform.as_ptr().cast()
}

/// fmi2GetVersion: `"2.0"`.
pub fn get_version() -> *const c_char {
    sys::fmi2Version.as_ptr().cast()
}

/// fmi2SetDebugLogging.
///
/// # Safety
/// The FMI 2.0 contract of fmi2SetDebugLogging.
pub unsafe fn set_debug_logging<M: FmuModel>(
    c: fmi2Component,
    logging_on: fmi2Boolean,
    n_categories: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    let body = |instance: &mut Instance<M>| {
        let chosen = if n_categories == 0 {
            None
        } else {
            // SAFETY: `categories` holds `n_categories` pointers (FMI contract).
            let names = unsafe { input(categories, n_categories, "categories")? };
            let mut chosen = [false; 4];
            for (i, &name) in names.iter().enumerate() {
                if name.is_null() {
                    return refused(format!("categories[{i}] is NULL"));
                }
                // SAFETY: a non-NULL category is a NUL-terminated string (FMI contract).
                let name = unsafe { CStr::from_ptr(name) }.to_bytes();
                match Category::from_name(name) {
                    Some(category) => chosen[category as usize] = true,
                    None => return refused(Category::unknown(name)),
                }
            }
            Some(chosen)
        };
        instance.set_debug_logging(logging_on != 0, chosen)
    };
    // SAFETY: forwarded from the caller.
    unsafe { guard::<M>(c, Function::SetDebugLogging, body) }
}

/// fmi2Instantiate: NULL for every refusal, logged when there is a logger.
///
/// # Safety
/// The FMI 2.0 contract of fmi2Instantiate: every non-NULL string is NUL-terminated, a
/// non-NULL `functions` points to a valid `fmi2CallbackFunctions`.
pub unsafe fn instantiate<M: FmuModel>(
    instance_name: fmi2String,
    fmu_type: fmi2Type,
    fmu_guid: fmi2String,
    fmu_resource_location: fmi2String,
    functions: *const fmi2CallbackFunctions,
    visible: fmi2Boolean,
    logging_on: fmi2Boolean,
) -> fmi2Component {
    if functions.is_null() || !functions.is_aligned() {
        // No logger to tell.
        return ptr::null_mut();
    }
    // SAFETY: non-NULL and aligned; the struct is valid by the FMI contract. Copied out.
    let callbacks = unsafe { *functions };
    let Some(logger) = callbacks.logger else {
        return ptr::null_mut();
    };
    let environment = callbacks.componentEnvironment;
    install_hook();
    let result = guarded(|| {
        let refuse = |message: &str| {
            let message = format!("fmi2Instantiate: {message}");
            // SAFETY: the master's logger and instanceName (NULL or NUL-terminated).
            unsafe { log_without_instance(logger, environment, instance_name, &message) };
            ptr::null_mut()
        };
        if instance_name.is_null() {
            return refuse("instanceName is NULL");
        }
        // SAFETY: non-NULL strings are NUL-terminated (FMI contract); each is copied.
        let name = unsafe { CStr::from_ptr(instance_name) };
        if fmu_type != sys::fmi2Type_fmi2CoSimulation {
            return refuse(&format!(
                "fmuType = {fmu_type} refused: this FMU implements Co-Simulation only \
                 (fmi2CoSimulation = {})",
                sys::fmi2Type_fmi2CoSimulation
            ));
        }
        let expected = guid::<M>();
        if fmu_guid.is_null() {
            return refuse(&format!("fmuGUID is NULL; this FMU's GUID is {expected}"));
        }
        // SAFETY: as above.
        let given = unsafe { CStr::from_ptr(fmu_guid) };
        if given.to_bytes() != expected.as_bytes() {
            return refuse(&format!(
                "fmuGUID {} does not match this FMU's GUID {expected} (modelDescription.xml and \
                 binary of different builds?)",
                given.to_string_lossy()
            ));
        }
        let resource_location = if fmu_resource_location.is_null() {
            None
        } else {
            // SAFETY: as above.
            Some(unsafe { CStr::from_ptr(fmu_resource_location) }.to_owned())
        };
        let logger = Logger::new(logger, environment, name, logging_on != 0);
        let instance = Instance::<M>::new(logger, expected, resource_location, visible != 0);
        if instance.logger().enabled(Category::Events) {
            instance.logger().emit(
                Status::Ok,
                Category::Events,
                &format!(
                    "fmi2Instantiate: instance \"{}\" of {} (GUID {expected})",
                    name.to_string_lossy(),
                    M::table().info.model_identifier
                ),
            );
        }
        match entry::register(instance) {
            Some(handle) => handle as fmi2Component,
            None => refuse(&format!(
                "{} instances of this FMU are alive in this process already: free some with \
                 fmi2FreeInstance first",
                registry::CAPACITY
            )),
        }
    });
    match result {
        Ok(handle) => handle,
        Err(panic) => {
            let message = format!("fmi2Instantiate: panic in the FMU: {panic}");
            let _ = guarded(|| {
                // SAFETY: as above.
                unsafe { log_without_instance(logger, environment, instance_name, &message) };
            });
            ptr::null_mut()
        }
    }
}

/// fmi2FreeInstance: frees the instance and every FMU state it handed out. NULL is ignored.
///
/// # Safety
/// `c` is NULL or a live handle of this library; it is not used afterwards.
pub unsafe fn free_instance<M: FmuModel>(c: fmi2Component) {
    let may_free = |instance: &Instance<M>| {
        let state = instance.state();
        if !Function::FreeInstance.allowed_in(state) {
            instance
                .logger()
                .error(&crate::instance::illegal_call_message(
                    Function::FreeInstance,
                    state,
                ));
            return false;
        }
        instance.retire();
        true
    };
    // SAFETY: forwarded from the caller.
    unsafe { entry::free::<Instance<M>>(c as usize, may_free) }
}

/// fmi2SetupExperiment (`tolerance` is not used: the models have their own tolerances).
///
/// # Safety
/// The FMI 2.0 contract (a live handle).
pub unsafe fn setup_experiment<M: FmuModel>(
    c: fmi2Component,
    _tolerance_defined: fmi2Boolean,
    _tolerance: fmi2Real,
    start_time: fmi2Real,
    stop_time_defined: fmi2Boolean,
    stop_time: fmi2Real,
) -> fmi2Status {
    let stop = (stop_time_defined != 0).then_some(stop_time);
    let body = |instance: &mut Instance<M>| instance.setup_experiment(start_time, stop);
    // SAFETY: forwarded from the caller.
    unsafe { guard::<M>(c, Function::SetupExperiment, body) }
}

/// fmi2EnterInitializationMode.
///
/// # Safety
/// The FMI 2.0 contract (a live handle).
pub unsafe fn enter_initialization_mode<M: FmuModel>(c: fmi2Component) -> fmi2Status {
    let body = |instance: &mut Instance<M>| instance.enter_initialization_mode();
    // SAFETY: forwarded from the caller.
    unsafe { guard::<M>(c, Function::EnterInitializationMode, body) }
}

/// fmi2ExitInitializationMode.
///
/// # Safety
/// The FMI 2.0 contract (a live handle).
pub unsafe fn exit_initialization_mode<M: FmuModel>(c: fmi2Component) -> fmi2Status {
    let body = |instance: &mut Instance<M>| instance.exit_initialization_mode();
    // SAFETY: forwarded from the caller.
    unsafe { guard::<M>(c, Function::ExitInitializationMode, body) }
}

/// fmi2Terminate.
///
/// # Safety
/// The FMI 2.0 contract (a live handle).
pub unsafe fn terminate<M: FmuModel>(c: fmi2Component) -> fmi2Status {
    // SAFETY: forwarded from the caller.
    unsafe { guard::<M>(c, Function::Terminate, |instance| instance.terminate()) }
}

/// fmi2Reset.
///
/// # Safety
/// The FMI 2.0 contract (a live handle).
pub unsafe fn reset<M: FmuModel>(c: fmi2Component) -> fmi2Status {
    // SAFETY: forwarded from the caller.
    unsafe { guard::<M>(c, Function::Reset, |instance| instance.reset()) }
}

// ---- get / set -----------------------------------------------------------------------------

/// fmi2Get{Real,Integer,Boolean}: the arrays checked, then [`Instance::get_values`].
///
/// # Safety
/// The FMI 2.0 contract: `vr` and `value` hold `nvr` elements (NULL allowed when `nvr` is 0).
pub(crate) unsafe fn get_values<M: FmuModel, K: ValueKind>(
    c: fmi2Component,
    function: Function,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut K::C,
) -> fmi2Status {
    let body = |instance: &mut Instance<M>| {
        // SAFETY: the arrays hold `nvr` elements (caller's contract).
        let (vrs, values) = unsafe {
            let vrs = input(vr, nvr, "vr")?;
            (vrs, output(value, nvr, "value", vrs)?)
        };
        instance.get_values::<K>(vrs, values)
    };
    // SAFETY: forwarded from the caller.
    unsafe { guard::<M>(c, function, body) }
}

/// fmi2Set{Real,Integer,Boolean}: the arrays checked, then [`Instance::set_values`] (NaN,
/// infinities and rule violations refused, naming the variable).
///
/// # Safety
/// As [`get_values`].
pub(crate) unsafe fn set_values<M: FmuModel, K: ValueKind>(
    c: fmi2Component,
    function: Function,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const K::C,
) -> fmi2Status {
    let body = |instance: &mut Instance<M>| {
        // SAFETY: the arrays hold `nvr` elements (caller's contract).
        let (vrs, values) = unsafe { (input(vr, nvr, "vr")?, input(value, nvr, "value")?) };
        instance.set_values::<K>(vrs, values)
    };
    // SAFETY: forwarded from the caller.
    unsafe { guard::<M>(c, function, body) }
}

/// fmi2GetReal.
///
/// # Safety
/// As [`get_values`].
pub unsafe fn get_real<M: FmuModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Real,
) -> fmi2Status {
    let body = |instance: &mut Instance<M>| {
        // SAFETY: the arrays hold `nvr` elements (caller's contract).
        let (vrs, values) = unsafe {
            let vrs = input(vr, nvr, "vr")?;
            (vrs, output(value, nvr, "value", vrs)?)
        };
        instance.get_reals(vrs, values)
    };
    // SAFETY: forwarded from the caller.
    unsafe { guard::<M>(c, Function::GetReal, body) }
}

/// fmi2GetInteger.
///
/// # Safety
/// As [`get_values`].
pub unsafe fn get_integer<M: FmuModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Integer,
) -> fmi2Status {
    // SAFETY: forwarded from the caller.
    unsafe { get_values::<M, Integer>(c, Function::GetInteger, vr, nvr, value) }
}

/// fmi2GetBoolean: writes fmi2True (1) or fmi2False (0).
///
/// # Safety
/// As [`get_values`].
pub unsafe fn get_boolean<M: FmuModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    // SAFETY: forwarded from the caller.
    unsafe { get_values::<M, Boolean>(c, Function::GetBoolean, vr, nvr, value) }
}

/// fmi2GetString: these FMUs have no String variable, so only `nvr = 0` succeeds.
///
/// # Safety
/// As [`get_real`].
pub unsafe fn get_string<M: FmuModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2String,
) -> fmi2Status {
    let body = |_: &mut Instance<M>| {
        // SAFETY: the arrays hold `nvr` elements (caller's contract).
        let vrs = unsafe {
            let vrs = input(vr, nvr, "vr")?;
            output(value, nvr, "value", vrs)?;
            vrs
        };
        no_strings::<M>(vrs)
    };
    // SAFETY: forwarded from the caller.
    unsafe { guard::<M>(c, Function::GetString, body) }
}

/// fmi2SetReal.
///
/// # Safety
/// As [`get_values`].
pub unsafe fn set_real<M: FmuModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Real,
) -> fmi2Status {
    let body = |instance: &mut Instance<M>| {
        // SAFETY: the arrays hold `nvr` elements (caller's contract).
        let (vrs, values) = unsafe { (input(vr, nvr, "vr")?, input(value, nvr, "value")?) };
        instance.set_reals(vrs, values)
    };
    // SAFETY: forwarded from the caller.
    unsafe { guard::<M>(c, Function::SetReal, body) }
}

/// fmi2SetInteger.
///
/// # Safety
/// As [`get_values`].
pub unsafe fn set_integer<M: FmuModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Integer,
) -> fmi2Status {
    // SAFETY: forwarded from the caller.
    unsafe { set_values::<M, Integer>(c, Function::SetInteger, vr, nvr, value) }
}

/// fmi2SetBoolean.
///
/// # Safety
/// As [`get_values`].
pub unsafe fn set_boolean<M: FmuModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Boolean,
) -> fmi2Status {
    // SAFETY: forwarded from the caller.
    unsafe { set_values::<M, Boolean>(c, Function::SetBoolean, vr, nvr, value) }
}

/// fmi2SetString: only `nvr = 0` succeeds.
///
/// # Safety
/// As [`get_real`].
pub unsafe fn set_string<M: FmuModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2String,
) -> fmi2Status {
    let body = |_: &mut Instance<M>| {
        // SAFETY: the arrays hold `nvr` elements (caller's contract).
        let vrs = unsafe {
            input(value, nvr, "value")?;
            input(vr, nvr, "vr")?
        };
        no_strings::<M>(vrs)
    };
    // SAFETY: forwarded from the caller.
    unsafe { guard::<M>(c, Function::SetString, body) }
}

// ---- FMU states ----------------------------------------------------------------------------

/// fmi2GetFMUstate: a new FMU state when `*state` is NULL, else `*state` (one of this
/// instance's) overwritten.
///
/// # Safety
/// The FMI 2.0 contract: `state` points to a writable `fmi2FMUstate`.
pub unsafe fn get_fmu_state<M: FmuModel>(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    let body = |instance: &mut Instance<M>| {
        // SAFETY: `state` is writable (caller's contract).
        let slot = unsafe { out_param(state, "FMUstate")? };
        *slot = instance.get_fmu_state(*slot)?;
        Ok(Status::Ok)
    };
    // SAFETY: forwarded from the caller.
    unsafe { guard::<M>(c, Function::GetFMUstate, body) }
}

/// fmi2SetFMUstate: accepted in every state of its table row (Instantiated through Error);
/// the instance takes the FMU state's calling-sequence state too.
///
/// # Safety
/// The FMI 2.0 contract (a live handle). `state` is only compared, never dereferenced, unless
/// this instance handed it out.
pub unsafe fn set_fmu_state<M: FmuModel>(c: fmi2Component, state: fmi2FMUstate) -> fmi2Status {
    // SAFETY: forwarded from the caller.
    unsafe {
        guard::<M>(c, Function::SetFMUstate, |instance| {
            instance.set_fmu_state(state)
        })
    }
}

/// fmi2FreeFMUstate: `*state` freed and set to NULL; `*state == NULL` is ignored.
///
/// # Safety
/// The FMI 2.0 contract: `state` points to a writable `fmi2FMUstate`.
pub unsafe fn free_fmu_state<M: FmuModel>(
    c: fmi2Component,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    let body = |instance: &mut Instance<M>| {
        // SAFETY: `state` is writable (caller's contract).
        let slot = unsafe { out_param(state, "FMUstate")? };
        instance.free_fmu_state(*slot)?;
        *slot = ptr::null_mut();
        Ok(Status::Ok)
    };
    // SAFETY: forwarded from the caller.
    unsafe { guard::<M>(c, Function::FreeFMUstate, body) }
}

/// fmi2SerializedFMUstateSize.
///
/// # Safety
/// The FMI 2.0 contract: `size` points to a writable `size_t`.
pub unsafe fn serialized_fmu_state_size<M: FmuModel>(
    c: fmi2Component,
    state: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    let body = |instance: &mut Instance<M>| {
        // SAFETY: `size` is writable (caller's contract).
        let size = unsafe { out_param(size, "size")? };
        *size = instance.serialize_fmu_state(state)?.len();
        Ok(Status::Ok)
    };
    // SAFETY: forwarded from the caller.
    unsafe { guard::<M>(c, Function::SerializedFMUstateSize, body) }
}

/// fmi2SerializeFMUstate: `size` must be what fmi2SerializedFMUstateSize returned.
///
/// # Safety
/// The FMI 2.0 contract: `serialized_state` holds `size` writable bytes.
pub unsafe fn serialize_fmu_state<M: FmuModel>(
    c: fmi2Component,
    state: fmi2FMUstate,
    serialized_state: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    let body = |instance: &mut Instance<M>| {
        let blob = instance.serialize_fmu_state(state)?;
        if size != blob.len() {
            return refused(format!(
                "size = {size}, but fmi2SerializedFMUstateSize of this FMU state is {}",
                blob.len()
            ));
        }
        // SAFETY: `serialized_state` holds `size` writable bytes (caller's contract).
        let bytes = unsafe { output(serialized_state.cast::<u8>(), size, "serializedState", &[])? };
        bytes.copy_from_slice(&blob);
        Ok(Status::Ok)
    };
    // SAFETY: forwarded from the caller.
    unsafe { guard::<M>(c, Function::SerializeFMUstate, body) }
}

/// fmi2DeSerializeFMUstate: a corrupt, truncated, foreign or other-version blob is refused
/// and nothing changes.
///
/// # Safety
/// The FMI 2.0 contract: `serialized_state` holds `size` bytes, `state` points to a writable
/// `fmi2FMUstate`.
pub unsafe fn deserialize_fmu_state<M: FmuModel>(
    c: fmi2Component,
    serialized_state: *const fmi2Byte,
    size: usize,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    let body = |instance: &mut Instance<M>| {
        // SAFETY: the caller's contract, as documented above.
        let (blob, slot) = unsafe {
            (
                input(serialized_state.cast::<u8>(), size, "serializedState")?,
                out_param(state, "FMUstate")?,
            )
        };
        *slot = instance.deserialize_fmu_state(blob, *slot)?;
        Ok(Status::Ok)
    };
    // SAFETY: forwarded from the caller.
    unsafe { guard::<M>(c, Function::DeSerializeFMUstate, body) }
}

/// fmi2GetDirectionalDerivative: not provided.
///
/// # Safety
/// The FMI 2.0 contract (a live handle); the arrays are not read.
pub unsafe fn get_directional_derivative<M: FmuModel>(c: fmi2Component) -> fmi2Status {
    let body = |_: &mut Instance<M>| {
        refused(
            "providesDirectionalDerivative is false in modelDescription.xml: this FMU \
                 provides no directional derivatives",
        )
    };
    // SAFETY: forwarded from the caller.
    unsafe { guard::<M>(c, Function::GetDirectionalDerivative, body) }
}

// ---- Co-Simulation -------------------------------------------------------------------------

/// fmi2SetRealInputDerivatives: not supported.
///
/// # Safety
/// The FMI 2.0 contract (a live handle); the arrays are not read.
pub unsafe fn set_real_input_derivatives<M: FmuModel>(c: fmi2Component) -> fmi2Status {
    let body = |_: &mut Instance<M>| {
        refused(
            "canInterpolateInputs is false in modelDescription.xml: this FMU holds its \
                 inputs constant over a step and takes no input derivatives",
        )
    };
    // SAFETY: forwarded from the caller.
    unsafe { guard::<M>(c, Function::SetRealInputDerivatives, body) }
}

/// fmi2GetRealOutputDerivatives: not supported.
///
/// # Safety
/// The FMI 2.0 contract (a live handle); the arrays are not read.
pub unsafe fn get_real_output_derivatives<M: FmuModel>(c: fmi2Component) -> fmi2Status {
    let body = |_: &mut Instance<M>| {
        refused(
            "maxOutputDerivativeOrder is 0 in modelDescription.xml: this FMU provides no \
                 output derivatives",
        )
    };
    // SAFETY: forwarded from the caller.
    unsafe { guard::<M>(c, Function::GetRealOutputDerivatives, body) }
}

/// fmi2DoStep (`noSetFMUStatePriorToCurrentPoint` is not used).
///
/// # Safety
/// The FMI 2.0 contract (a live handle).
pub unsafe fn do_step<M: FmuModel>(
    c: fmi2Component,
    current_communication_point: fmi2Real,
    communication_step_size: fmi2Real,
    _no_set_fmu_state_prior_to_current_point: fmi2Boolean,
) -> fmi2Status {
    let body = |instance: &mut Instance<M>| {
        instance.do_step(current_communication_point, communication_step_size)
    };
    // SAFETY: forwarded from the caller.
    unsafe { guard::<M>(c, Function::DoStep, body) }
}

/// fmi2CancelStep: its table row allows only StepInProgress, which is never entered, so the
/// state check always refuses it.
///
/// # Safety
/// The FMI 2.0 contract (a live handle).
pub unsafe fn cancel_step<M: FmuModel>(c: fmi2Component) -> fmi2Status {
    let body = |_: &mut Instance<M>| refused("no asynchronous step is in progress");
    // SAFETY: forwarded from the caller.
    unsafe { guard::<M>(c, Function::CancelStep, body) }
}

fn status_kind_name(kind: fmi2StatusKind) -> String {
    match kind {
        sys::fmi2StatusKind_fmi2DoStepStatus => "fmi2DoStepStatus".to_owned(),
        sys::fmi2StatusKind_fmi2PendingStatus => "fmi2PendingStatus".to_owned(),
        sys::fmi2StatusKind_fmi2LastSuccessfulTime => "fmi2LastSuccessfulTime".to_owned(),
        sys::fmi2StatusKind_fmi2Terminated => "fmi2Terminated".to_owned(),
        other => format!("{other} (no fmi2StatusKind)"),
    }
}

fn wrong_kind(kind: fmi2StatusKind, expected: &str) -> Outcome {
    refused(format!(
        "status kind {} is not asked with this function (it answers {expected})",
        status_kind_name(kind)
    ))
}

/// fmi2GetStatus(fmi2DoStepStatus): fmi2Discard, since no step ever returned fmi2Pending.
///
/// # Safety
/// The FMI 2.0 contract: `value` is writable.
pub unsafe fn get_status<M: FmuModel>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2Status,
) -> fmi2Status {
    let body = |instance: &mut Instance<M>| {
        // SAFETY: `value` is writable (caller's contract).
        unsafe { out_param(value, "value")? };
        if kind != sys::fmi2StatusKind_fmi2DoStepStatus {
            return wrong_kind(kind, "fmi2DoStepStatus");
        }
        instance.warning(Status::Discard, || {
            "fmi2GetStatus: fmi2DoStepStatus is defined only after fmi2DoStep returned \
                 fmi2Pending, and this FMU always completes a step before returning"
                .to_owned()
        });
        Ok(Status::Discard)
    };
    // SAFETY: forwarded from the caller.
    unsafe { guard::<M>(c, Function::GetStatus, body) }
}

/// fmi2GetRealStatus(fmi2LastSuccessfulTime): the instance's time.
///
/// # Safety
/// The FMI 2.0 contract: `value` is writable.
pub unsafe fn get_real_status<M: FmuModel>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2Real,
) -> fmi2Status {
    let body = |instance: &mut Instance<M>| {
        // SAFETY: `value` is writable (caller's contract).
        let value = unsafe { out_param(value, "value")? };
        if kind != sys::fmi2StatusKind_fmi2LastSuccessfulTime {
            return wrong_kind(kind, "fmi2LastSuccessfulTime");
        }
        *value = instance.time();
        Ok(Status::Ok)
    };
    // SAFETY: forwarded from the caller.
    unsafe { guard::<M>(c, Function::GetRealStatus, body) }
}

/// fmi2GetIntegerStatus: FMI 2.0 defines no Integer status kind.
///
/// # Safety
/// The FMI 2.0 contract: `value` is writable.
pub unsafe fn get_integer_status<M: FmuModel>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2Integer,
) -> fmi2Status {
    let body = |_: &mut Instance<M>| {
        // SAFETY: `value` is writable (caller's contract).
        unsafe { out_param(value, "value")? };
        refused(format!(
            "status kind {}: FMI 2.0 defines no Integer status",
            status_kind_name(kind)
        ))
    };
    // SAFETY: forwarded from the caller.
    unsafe { guard::<M>(c, Function::GetIntegerStatus, body) }
}

/// fmi2GetBooleanStatus(fmi2Terminated): fmi2False (the FMU never asks to stop).
///
/// # Safety
/// The FMI 2.0 contract: `value` is writable.
pub unsafe fn get_boolean_status<M: FmuModel>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    let body = |_: &mut Instance<M>| {
        // SAFETY: `value` is writable (caller's contract).
        let value = unsafe { out_param(value, "value")? };
        if kind != sys::fmi2StatusKind_fmi2Terminated {
            return wrong_kind(kind, "fmi2Terminated");
        }
        *value = sys::fmi2False as fmi2Boolean;
        Ok(Status::Ok)
    };
    // SAFETY: forwarded from the caller.
    unsafe { guard::<M>(c, Function::GetBooleanStatus, body) }
}

/// fmi2GetStringStatus(fmi2PendingStatus): fmi2Discard, since no step is ever pending.
///
/// # Safety
/// The FMI 2.0 contract: `value` is writable.
pub unsafe fn get_string_status<M: FmuModel>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2String,
) -> fmi2Status {
    let body = |instance: &mut Instance<M>| {
        // SAFETY: `value` is writable (caller's contract).
        unsafe { out_param(value, "value")? };
        if kind != sys::fmi2StatusKind_fmi2PendingStatus {
            return wrong_kind(kind, "fmi2PendingStatus");
        }
        instance.warning(Status::Discard, || {
            "fmi2GetStringStatus: no asynchronous step is pending".to_owned()
        });
        Ok(Status::Discard)
    };
    // SAFETY: forwarded from the caller.
    unsafe { guard::<M>(c, Function::GetStringStatus, body) }
}
