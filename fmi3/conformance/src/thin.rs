//! A thin importer of FMI 3.0 FMUs, for masters that measure the FMUs (the benchmarks of
//! `fmu_benches`): an instance of a [`Subject`] whose exported C functions are called through
//! the plain function pointers of its [`Api`], with nothing in between (no per-call allocation,
//! no status translation beyond `!= fmi3OK`), so that what is measured is the FMU's own cost
//! plus one indirect call. Its callers keep no `unsafe` of their own: every `unsafe` block is
//! here.
//!
//! Messages go to the suite's `fmi3LogMessageCallback` ([`LogRecorder`]); a failed call reports
//! what the FMU logged.

use std::ffi::CString;
use std::ptr;

use fmi3::status::Status;
use fmi_sys::fmi3 as sys;

use crate::{LogRecorder, Subject, Symbols};

/// Set to echo everything each instance logged when it is freed (not only with a failed call).
pub const ECHO_LOG_VARIABLE: &str = "FMU_BENCHES_ECHO_LOG";

/// One instance (Co-Simulation, not visible, logging off, no early return, no intermediate
/// variables). The hot calls are `#[inline]` and allocate nothing.
pub struct Instance<'s> {
    /// Copied out of the [`Api`](crate::Api) so that a call loads its pointer from the instance
    /// itself.
    functions: Symbols,
    instance: sys::fmi3Instance,
    subject: &'s Subject,
    name: String,
    /// In Event Mode or Step Mode, where fmi3Terminate is allowed before fmi3FreeInstance
    /// (initialization left, no call refused since: an fmi3Error ends in Terminated).
    running: bool,
    /// Outlives `instance` (freed in `drop` before the fields are).
    log: LogRecorder,
}

impl<'s> Instance<'s> {
    /// fmi3InstantiateCoSimulation of `subject` as `name`, with eventModeUsed as given and the
    /// subject's instantiationToken.
    pub fn instantiate(
        subject: &'s Subject,
        name: &str,
        event_mode_used: bool,
    ) -> Result<Self, String> {
        let c_name = CString::new(name).map_err(|e| e.to_string())?;
        let token = CString::new(subject.token.as_str()).map_err(|e| e.to_string())?;
        let log = LogRecorder::new();
        // SAFETY: valid NUL-terminated strings, no intermediate variables (NULL, 0), and a
        // callback whose environment outlives the instance (the recorder is owned by the
        // instance, which frees the FMU's instance first). resourcePath is NULL: the importer
        // has no resources folder to offer (these FMUs ship none).
        let instance = unsafe {
            (subject.api.instantiate_co_simulation)(
                c_name.as_ptr(),
                token.as_ptr(),
                ptr::null(),
                false,
                false,
                event_mode_used,
                false,
                ptr::null(),
                0,
                log.environment(),
                log.callback(),
                None,
            )
        };
        if instance.is_null() {
            return Err(format!(
                "{}: fmi3InstantiateCoSimulation failed{}",
                subject.model_identifier,
                logged(&log)
            ));
        }
        Ok(Instance {
            functions: *subject.api,
            instance,
            subject,
            name: name.to_owned(),
            running: false,
            log,
        })
    }

    /// The FMU this is an instance of.
    pub fn subject(&self) -> &'s Subject {
        self.subject
    }

    /// `Err` naming the call, its status and what the FMU logged, when `status` is neither
    /// fmi3OK nor fmi3Warning.
    #[cold]
    fn failed(&mut self, call: &str, status: sys::fmi3Status) -> Result<(), String> {
        if status <= sys::fmi3Status_fmi3Warning {
            return Ok(());
        }
        self.running = false;
        let status = Status::from_c(status)
            .map_or_else(|| format!("status {status}"), |s| s.name().to_owned());
        Err(format!(
            "[{}] {call} returned {status}{}",
            self.name,
            logged(&self.log)
        ))
    }

    #[inline]
    fn check(&mut self, call: &str, status: sys::fmi3Status) -> Result<(), String> {
        if status == sys::fmi3Status_fmi3OK {
            Ok(())
        } else {
            self.failed(call, status)
        }
    }

    /// fmi3EnterInitializationMode (no tolerance, `start`, the stop time when given).
    pub fn enter_initialization(&mut self, start: f64, stop: Option<f64>) -> Result<(), String> {
        // SAFETY: a live instance of this library.
        let status = unsafe {
            (self.functions.enter_initialization_mode)(
                self.instance,
                false,
                0.0,
                start,
                stop.is_some(),
                stop.unwrap_or(0.0),
            )
        };
        self.check("fmi3EnterInitializationMode", status)
    }

    /// fmi3ExitInitializationMode: to Event Mode with eventModeUsed, else to Step Mode.
    pub fn exit_initialization(&mut self) -> Result<(), String> {
        // SAFETY: a live instance of this library.
        let status = unsafe { (self.functions.exit_initialization_mode)(self.instance) };
        self.check("fmi3ExitInitializationMode", status)?;
        self.running = true;
        Ok(())
    }

    /// fmi3SetFloat64 of `vrs` (nValueReferences = `vrs.len()`) with `values` (nValues =
    /// `values.len()`, an array taking all its elements).
    #[inline]
    pub fn set_float64(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), String> {
        // SAFETY: both arrays hold the numbers of elements passed with them.
        let status = unsafe {
            (self.functions.set_float64)(
                self.instance,
                vrs.as_ptr(),
                vrs.len(),
                values.as_ptr(),
                values.len(),
            )
        };
        self.check("fmi3SetFloat64", status)
    }

    /// fmi3GetFloat64 of `vrs` into `values` (nValues = `values.len()`).
    #[inline]
    pub fn get_float64(&mut self, vrs: &[u32], values: &mut [f64]) -> Result<(), String> {
        // SAFETY: both arrays hold the numbers of elements passed with them.
        let status = unsafe {
            (self.functions.get_float64)(
                self.instance,
                vrs.as_ptr(),
                vrs.len(),
                values.as_mut_ptr(),
                values.len(),
            )
        };
        self.check("fmi3GetFloat64", status)
    }

    /// fmi3SetInt64 (Int64 and Enumeration variables).
    pub fn set_int64(&mut self, vrs: &[u32], values: &[i64]) -> Result<(), String> {
        // SAFETY: both arrays hold the numbers of elements passed with them.
        let status = unsafe {
            (self.functions.set_int64)(
                self.instance,
                vrs.as_ptr(),
                vrs.len(),
                values.as_ptr(),
                values.len(),
            )
        };
        self.check("fmi3SetInt64", status)
    }

    /// fmi3SetBoolean.
    pub fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> Result<(), String> {
        // SAFETY: both arrays hold the numbers of elements passed with them (a Rust bool is the
        // fmi3Boolean of fmi-sys).
        let status = unsafe {
            (self.functions.set_boolean)(
                self.instance,
                vrs.as_ptr(),
                vrs.len(),
                values.as_ptr(),
                values.len(),
            )
        };
        self.check("fmi3SetBoolean", status)
    }

    /// fmi3EnterEventMode (from Step Mode, with eventModeUsed).
    #[inline]
    pub fn enter_event_mode(&mut self) -> Result<(), String> {
        // SAFETY: a live instance of this library.
        let status = unsafe { (self.functions.enter_event_mode)(self.instance) };
        self.check("fmi3EnterEventMode", status)
    }

    /// fmi3UpdateDiscreteStates, once: `Err` also when the FMU asks for another event iteration
    /// (discreteStatesNeedUpdate) or for termination, which the masters of these FMUs (no
    /// discrete states, no clocks) never have to handle.
    #[inline]
    pub fn update_discrete_states(&mut self) -> Result<(), String> {
        // The flags are read as the bytes the FMU wrote (never as a Rust bool unchecked).
        let mut flags = [0u8; 5];
        let mut next_event_time = 0.0;
        let [need_update, terminate, nominals, values, next_defined] = &mut flags;
        // SAFETY: a live instance and six writable out-parameters, the five flags as bytes of
        // the size of an fmi3Boolean.
        let status = unsafe {
            (self.functions.update_discrete_states)(
                self.instance,
                ptr::from_mut(need_update).cast(),
                ptr::from_mut(terminate).cast(),
                ptr::from_mut(nominals).cast(),
                ptr::from_mut(values).cast(),
                ptr::from_mut(next_defined).cast(),
                &mut next_event_time,
            )
        };
        self.check("fmi3UpdateDiscreteStates", status)?;
        if flags[0] != 0 || flags[1] != 0 {
            return Err(self.unexpected(
                "fmi3UpdateDiscreteStates",
                "asked for another event iteration or for termination",
            ));
        }
        Ok(())
    }

    /// fmi3EnterStepMode (from Event Mode).
    #[inline]
    pub fn enter_step_mode(&mut self) -> Result<(), String> {
        // SAFETY: a live instance of this library.
        let status = unsafe { (self.functions.enter_step_mode)(self.instance) };
        self.check("fmi3EnterStepMode", status)
    }

    /// fmi3DoStep(time, h, noSetFMUStatePriorToCurrentPoint = true): `Err` also when the FMU
    /// returned early (not allowed: earlyReturnAllowed is false) or asks for termination.
    /// eventHandlingNeeded is not reported: the masters of these FMUs enter Event Mode at every
    /// communication point, or do not use it.
    #[inline]
    pub fn do_step(&mut self, time: f64, h: f64) -> Result<(), String> {
        let mut flags = [0u8; 3];
        let mut last_successful_time = 0.0;
        let [event, terminate, early] = &mut flags;
        // SAFETY: a live instance and four writable out-parameters, the three flags as bytes of
        // the size of an fmi3Boolean.
        let status = unsafe {
            (self.functions.do_step)(
                self.instance,
                time,
                h,
                true,
                ptr::from_mut(event).cast(),
                ptr::from_mut(terminate).cast(),
                ptr::from_mut(early).cast(),
                &mut last_successful_time,
            )
        };
        self.check("fmi3DoStep", status)?;
        if flags[1] != 0 || flags[2] != 0 {
            return Err(self.unexpected("fmi3DoStep", "returned early or asked for termination"));
        }
        Ok(())
    }

    #[cold]
    fn unexpected(&self, call: &str, what: &str) -> String {
        format!(
            "[{}] {call} {what}, which this master does not handle{}",
            self.name,
            logged(&self.log)
        )
    }
}

impl Drop for Instance<'_> {
    fn drop(&mut self) {
        if self.running {
            // SAFETY: a live instance in Event Mode or Step Mode.
            unsafe { (self.functions.terminate)(self.instance) };
        }
        // SAFETY: a live instance, freed exactly once.
        unsafe { (self.functions.free_instance)(self.instance) };
        if std::env::var_os(ECHO_LOG_VARIABLE).is_some() {
            for line in self.log.dump().lines() {
                eprintln!("[{}] {line}", self.name);
            }
        }
    }
}

/// What `log` recorded, as the tail of an error message ("" when nothing).
fn logged(log: &LogRecorder) -> String {
    let dump = log.dump();
    if dump.is_empty() {
        dump
    } else {
        format!("; the FMU logged:\n{dump}")
    }
}
