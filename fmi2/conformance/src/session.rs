//! One instance of the FMU under test, driven like a master would, with its own log recorder.

use std::ffi::{c_void, CString};
use std::ptr;

use fmi_sys::fmi2 as sys;
use model_description::{BaseType, Causality};

use super::recorder::LogRecorder;
use super::{Subject, VariableInfo};
use fmi2::state::{Function, State};
use fmi2::status::Status;

/// A returned `fmi2Status` as a [`Status`] (a value outside the enum reads as `Fatal`, which no
/// check expects, so it fails the check).
pub fn status(raw: sys::fmi2Status) -> Status {
    Status::from_c(raw).unwrap_or(Status::Fatal)
}

/// `Err` naming `what` unless `got` is `want`.
pub fn expect(got: Status, want: Status, what: &str) -> Result<(), String> {
    if got == want {
        Ok(())
    } else {
        Err(format!(
            "{what}: expected {}, got {}",
            want.name(),
            got.name()
        ))
    }
}

/// A live instance of the subject's FMU. Freed on drop.
pub struct Session<'s> {
    pub subject: &'s Subject,
    /// The instance handle (NULL once freed).
    pub c: sys::fmi2Component,
    pub log: LogRecorder,
    /// The master's time: where the next fmi2DoStep starts.
    pub time: f64,
    pub name: CString,
}

impl<'s> Session<'s> {
    /// Instantiates with logging off, as instance "conformance".
    pub fn new(subject: &'s Subject) -> Result<Self, String> {
        Self::named(subject, "conformance", false)
    }

    /// Instantiates with the given name and loggingOn.
    pub fn named(subject: &'s Subject, name: &str, logging_on: bool) -> Result<Self, String> {
        let log = LogRecorder::new();
        let name = CString::new(name).map_err(|e| e.to_string())?;
        let guid = CString::new(subject.guid.as_str()).map_err(|e| e.to_string())?;
        // SAFETY: valid NUL-terminated strings and callbacks that outlive the instance (the
        // recorder is owned by the session, which frees the instance first).
        let c = unsafe {
            (subject.api.instantiate)(
                name.as_ptr(),
                sys::fmi2Type_fmi2CoSimulation,
                guid.as_ptr(),
                c"file:///tmp".as_ptr(),
                log.callbacks(),
                0,
                i32::from(logging_on),
            )
        };
        if c.is_null() {
            return Err(format!(
                "fmi2Instantiate returned NULL; log:\n{}",
                log.dump()
            ));
        }
        Ok(Session {
            subject,
            c,
            log,
            time: 0.0,
            name,
        })
    }

    /// A fresh instance driven to `state` (Error and Fatal through the subject's provokers).
    pub fn in_state(subject: &'s Subject, state: State) -> Result<Self, String> {
        let mut session = Session::new(subject)?;
        session.drive_to(state)?;
        Ok(session)
    }

    /// From Instantiated to `state`, the normal way.
    pub fn drive_to(&mut self, state: State) -> Result<(), String> {
        if state == State::Instantiated {
            return Ok(());
        }
        expect(self.setup(0.0, None), Status::Ok, "fmi2SetupExperiment")?;
        expect(
            self.enter_initialization(),
            Status::Ok,
            "fmi2EnterInitializationMode",
        )?;
        if state == State::InitializationMode {
            return Ok(());
        }
        expect(
            self.exit_initialization(),
            Status::Ok,
            "fmi2ExitInitializationMode",
        )?;
        match state {
            State::StepComplete => Ok(()),
            State::Terminated => expect(self.terminate(), Status::Ok, "fmi2Terminate"),
            State::Error => match self.subject.provoke_failure {
                Some(provoke) => provoke(self),
                None => Err("the subject has no way to provoke a failed computation".into()),
            },
            State::Fatal => match self.subject.provoke_panic {
                Some(provoke) => provoke(self),
                None => Err("the subject has no way to provoke a panic".into()),
            },
            other => Err(format!("state {other} cannot be reached")),
        }
    }

    /// fmi2FreeInstance (once).
    pub fn free(&mut self) {
        if !self.c.is_null() {
            // SAFETY: a live handle, not used afterwards (set to NULL).
            unsafe { (self.subject.api.free_instance)(self.c) };
            self.c = ptr::null_mut();
        }
    }

    pub fn setup(&mut self, start: f64, stop: Option<f64>) -> Status {
        self.time = start;
        // SAFETY: a live handle.
        status(unsafe {
            (self.subject.api.setup_experiment)(
                self.c,
                0,
                0.0,
                start,
                i32::from(stop.is_some()),
                stop.unwrap_or(0.0),
            )
        })
    }

    pub fn enter_initialization(&mut self) -> Status {
        // SAFETY: a live handle.
        status(unsafe { (self.subject.api.enter_initialization_mode)(self.c) })
    }

    pub fn exit_initialization(&mut self) -> Status {
        // SAFETY: a live handle.
        status(unsafe { (self.subject.api.exit_initialization_mode)(self.c) })
    }

    pub fn terminate(&mut self) -> Status {
        // SAFETY: a live handle.
        status(unsafe { (self.subject.api.terminate)(self.c) })
    }

    pub fn reset(&mut self) -> Status {
        // SAFETY: a live handle.
        status(unsafe { (self.subject.api.reset)(self.c) })
    }

    /// fmi2DoStep(time, h); on fmi2OK the master's time becomes time + h.
    pub fn step_by(&mut self, h: f64) -> Status {
        // SAFETY: a live handle.
        let result = status(unsafe { (self.subject.api.do_step)(self.c, self.time, h, 0) });
        if result == Status::Ok {
            self.time += h;
        }
        result
    }

    /// One step of the subject's step size.
    pub fn step(&mut self) -> Status {
        self.step_by(self.subject.step_size)
    }

    /// fmi2DoStep with explicit arguments (the master's time is not changed).
    pub fn do_step(&mut self, point: f64, h: f64) -> Status {
        // SAFETY: a live handle.
        status(unsafe { (self.subject.api.do_step)(self.c, point, h, 0) })
    }

    /// fmi2GetRealStatus(fmi2LastSuccessfulTime).
    pub fn last_successful_time(&self) -> Result<f64, String> {
        let mut time = f64::NAN;
        // SAFETY: a live handle and a writable double.
        let result = status(unsafe {
            (self.subject.api.get_real_status)(
                self.c,
                sys::fmi2StatusKind_fmi2LastSuccessfulTime,
                &mut time,
            )
        });
        expect(
            result,
            Status::Ok,
            "fmi2GetRealStatus(fmi2LastSuccessfulTime)",
        )?;
        Ok(time)
    }

    pub fn get_reals(&self, vrs: &[u32]) -> Result<Vec<f64>, Status> {
        let mut values = vec![f64::NAN; vrs.len()];
        // SAFETY: arrays of vrs.len() elements.
        let result = status(unsafe {
            (self.subject.api.get_real)(self.c, vrs.as_ptr(), vrs.len(), values.as_mut_ptr())
        });
        if result == Status::Ok {
            Ok(values)
        } else {
            Err(result)
        }
    }

    pub fn get_integers(&self, vrs: &[u32]) -> Result<Vec<i32>, Status> {
        let mut values = vec![i32::MIN; vrs.len()];
        // SAFETY: arrays of vrs.len() elements.
        let result = status(unsafe {
            (self.subject.api.get_integer)(self.c, vrs.as_ptr(), vrs.len(), values.as_mut_ptr())
        });
        if result == Status::Ok {
            Ok(values)
        } else {
            Err(result)
        }
    }

    pub fn get_booleans(&self, vrs: &[u32]) -> Result<Vec<i32>, Status> {
        let mut values = vec![-1; vrs.len()];
        // SAFETY: arrays of vrs.len() elements.
        let result = status(unsafe {
            (self.subject.api.get_boolean)(self.c, vrs.as_ptr(), vrs.len(), values.as_mut_ptr())
        });
        if result == Status::Ok {
            Ok(values)
        } else {
            Err(result)
        }
    }

    pub fn set_reals(&mut self, vrs: &[u32], values: &[f64]) -> Status {
        let n = vrs.len().min(values.len());
        // SAFETY: arrays of n elements.
        status(unsafe { (self.subject.api.set_real)(self.c, vrs.as_ptr(), n, values.as_ptr()) })
    }

    pub fn set_integers(&mut self, vrs: &[u32], values: &[i32]) -> Status {
        let n = vrs.len().min(values.len());
        // SAFETY: arrays of n elements.
        status(unsafe { (self.subject.api.set_integer)(self.c, vrs.as_ptr(), n, values.as_ptr()) })
    }

    pub fn set_booleans(&mut self, vrs: &[u32], values: &[i32]) -> Status {
        let n = vrs.len().min(values.len());
        // SAFETY: arrays of n elements.
        status(unsafe { (self.subject.api.set_boolean)(self.c, vrs.as_ptr(), n, values.as_ptr()) })
    }

    /// Sets one variable to a value given as f64 (rounded for Integer, nonzero for Boolean).
    pub fn set_value(&mut self, variable: &VariableInfo, value: f64) -> Status {
        match variable.base {
            BaseType::Real => self.set_reals(&[variable.vr], &[value]),
            BaseType::Integer => self.set_integers(&[variable.vr], &[value as i32]),
            BaseType::Boolean => self.set_booleans(&[variable.vr], &[i32::from(value != 0.0)]),
        }
    }

    /// One variable's value as f64 bits (Integer and Boolean converted exactly).
    pub fn get_value(&self, variable: &VariableInfo) -> Result<f64, Status> {
        Ok(match variable.base {
            BaseType::Real => self.get_reals(&[variable.vr])?[0],
            BaseType::Integer => f64::from(self.get_integers(&[variable.vr])?[0]),
            BaseType::Boolean => f64::from(self.get_booleans(&[variable.vr])?[0]),
        })
    }

    /// Every variable's value as bits, in table order: what two runs are compared by.
    pub fn snapshot(&self) -> Result<Vec<u64>, String> {
        let mut bits = Vec::with_capacity(self.subject.variables.len() + 1);
        bits.push(self.time.to_bits());
        for base in [BaseType::Real, BaseType::Integer, BaseType::Boolean] {
            let vrs = self.subject.vrs(base, |_| true);
            match base {
                BaseType::Real => bits.extend(
                    self.get_reals(&vrs)
                        .map_err(|s| self.failed("fmi2GetReal", s))?
                        .iter()
                        .map(|v| v.to_bits()),
                ),
                BaseType::Integer => bits.extend(
                    self.get_integers(&vrs)
                        .map_err(|s| self.failed("fmi2GetInteger", s))?
                        .iter()
                        .map(|&v| v as u64),
                ),
                BaseType::Boolean => bits.extend(
                    self.get_booleans(&vrs)
                        .map_err(|s| self.failed("fmi2GetBoolean", s))?
                        .iter()
                        .map(|&v| v as u64),
                ),
            }
        }
        Ok(bits)
    }

    fn failed(&self, what: &str, result: Status) -> String {
        format!(
            "{what} returned {}; log:\n{}",
            result.name(),
            self.log.dump()
        )
    }

    /// Sets the Real inputs for step `k` of input schedule `variant`: start values plus small,
    /// distinct offsets (1e-3 units), so that instances with different schedules differ.
    pub fn apply_inputs(&mut self, k: usize, variant: usize) -> Result<(), String> {
        let inputs: Vec<(u32, f64)> = self
            .subject
            .variables
            .iter()
            .filter(|v| v.base == BaseType::Real && v.causality == Causality::Input && v.settable)
            .enumerate()
            .map(|(j, v)| {
                (
                    v.vr,
                    v.start + 1e-3 * ((k + 2 * j + 3 * variant) % 5) as f64,
                )
            })
            .collect();
        let vrs: Vec<u32> = inputs.iter().map(|(vr, _)| *vr).collect();
        let values: Vec<f64> = inputs.iter().map(|(_, value)| *value).collect();
        expect(
            self.set_reals(&vrs, &values),
            Status::Ok,
            "fmi2SetReal of the inputs",
        )
        .map_err(|e| format!("{e}; log:\n{}", self.log.dump()))
    }

    /// `steps` steps under input schedule `variant`, with a snapshot after each.
    pub fn run(&mut self, steps: usize, variant: usize) -> Result<Vec<Vec<u64>>, String> {
        let mut trace = Vec::with_capacity(steps);
        for k in 0..steps {
            self.apply_inputs(k, variant)?;
            let result = self.step();
            if result != Status::Ok {
                return Err(self.failed(&format!("fmi2DoStep at t = {}", self.time), result));
            }
            trace.push(self.snapshot()?);
        }
        Ok(trace)
    }

    /// fmi2GetFMUstate into `*state`.
    pub fn get_fmu_state(&mut self, state: &mut sys::fmi2FMUstate) -> Status {
        // SAFETY: a live handle and a writable slot.
        status(unsafe { (self.subject.api.get_fmu_state)(self.c, state) })
    }

    /// A new FMU state.
    pub fn take_fmu_state(&mut self) -> Result<sys::fmi2FMUstate, String> {
        let mut state = ptr::null_mut();
        expect(
            self.get_fmu_state(&mut state),
            Status::Ok,
            "fmi2GetFMUstate",
        )?;
        if state.is_null() {
            return Err("fmi2GetFMUstate returned fmi2OK and a NULL state".into());
        }
        Ok(state)
    }

    // The pointer goes to the FMU under test, whose part is to validate it (what the suite
    // checks); it is never dereferenced here.
    #[allow(clippy::not_unsafe_ptr_arg_deref)]
    pub fn set_fmu_state(&mut self, state: sys::fmi2FMUstate) -> Status {
        // SAFETY: a live handle; the state pointer is only passed on.
        status(unsafe { (self.subject.api.set_fmu_state)(self.c, state) })
    }

    pub fn free_fmu_state(&mut self, state: &mut sys::fmi2FMUstate) -> Status {
        // SAFETY: a live handle and a writable slot.
        status(unsafe { (self.subject.api.free_fmu_state)(self.c, state) })
    }

    /// fmi2SerializedFMUstateSize + fmi2SerializeFMUstate.
    //
    // The pointer goes to the FMU under test, whose part is to validate it (what the suite
    // checks); it is never dereferenced here.
    #[allow(clippy::not_unsafe_ptr_arg_deref)]
    pub fn serialize(&mut self, state: sys::fmi2FMUstate) -> Result<Vec<u8>, String> {
        let mut size = 0usize;
        // SAFETY: a live handle and a writable size.
        let result = status(unsafe {
            (self.subject.api.serialized_fmu_state_size)(self.c, state, &mut size)
        });
        expect(result, Status::Ok, "fmi2SerializedFMUstateSize")?;
        let mut blob = vec![0u8; size];
        // SAFETY: a buffer of `size` bytes.
        let result = status(unsafe {
            (self.subject.api.serialize_fmu_state)(self.c, state, blob.as_mut_ptr().cast(), size)
        });
        expect(result, Status::Ok, "fmi2SerializeFMUstate")?;
        Ok(blob)
    }

    /// fmi2DeSerializeFMUstate into `*state`.
    pub fn deserialize(&mut self, blob: &[u8], state: &mut sys::fmi2FMUstate) -> Status {
        // SAFETY: a live handle, `blob.len()` readable bytes, a writable slot.
        status(unsafe {
            (self.subject.api.deserialize_fmu_state)(
                self.c,
                blob.as_ptr().cast(),
                blob.len(),
                state,
            )
        })
    }

    /// fmi2SetDebugLogging with the given category names (`None`: nCategories = 0).
    pub fn set_debug_logging(&mut self, on: bool, categories: Option<&[&str]>) -> Status {
        match categories {
            None => {
                // SAFETY: a live handle; no category array.
                status(unsafe {
                    (self.subject.api.set_debug_logging)(self.c, i32::from(on), 0, ptr::null())
                })
            }
            Some(names) => {
                let owned: Vec<CString> = names
                    .iter()
                    .map(|name| CString::new(*name).unwrap_or_default())
                    .collect();
                let pointers: Vec<*const std::ffi::c_char> =
                    owned.iter().map(|name| name.as_ptr()).collect();
                // SAFETY: a live handle and `pointers.len()` valid strings.
                status(unsafe {
                    (self.subject.api.set_debug_logging)(
                        self.c,
                        i32::from(on),
                        pointers.len(),
                        pointers.as_ptr(),
                    )
                })
            }
        }
    }

    /// The state the FMU reports in an illegal-call message for `probe`, a function the table
    /// forbids in every state but few: "probe: illegal call in state X".
    pub fn reported_state(&mut self) -> Result<String, String> {
        self.log.clear();
        // fmi2CancelStep is illegal in every state this runtime enters; its message names the state.
        // SAFETY: a live handle.
        let result = status(unsafe { (self.subject.api.cancel_step)(self.c) });
        expect(result, Status::Error, "fmi2CancelStep (probe)")?;
        let entries = self.log.take();
        for entry in entries {
            if let Some(rest) = entry.text().split("illegal call in state ").nth(1) {
                let state: String = rest.chars().take_while(|c| c.is_alphanumeric()).collect();
                return Ok(state);
            }
        }
        Err("fmi2CancelStep logged no \"illegal call in state\" line".into())
    }

    /// The raw handle, for calls the session has no method for.
    pub fn handle(&self) -> *mut c_void {
        self.c
    }

    /// fmi2SerializedFMUstateSize alone: the size, or the status of a refusal.
    //
    // The pointer goes to the FMU under test, whose part is to validate it; it is never
    // dereferenced here.
    #[allow(clippy::not_unsafe_ptr_arg_deref)]
    pub fn serialized_size(&mut self, state: sys::fmi2FMUstate) -> Result<usize, Status> {
        let mut size = 0usize;
        // SAFETY: a live handle and a writable size; the state pointer is only passed on.
        let result = status(unsafe {
            (self.subject.api.serialized_fmu_state_size)(self.c, state, &mut size)
        });
        if result == Status::Ok {
            Ok(size)
        } else {
            Err(result)
        }
    }

    /// fmi2SerializeFMUstate alone, into a buffer of `size` bytes (any size: a wrong one must be
    /// refused).
    #[allow(clippy::not_unsafe_ptr_arg_deref)]
    pub fn serialize_with_size(
        &mut self,
        state: sys::fmi2FMUstate,
        size: usize,
    ) -> Result<Vec<u8>, Status> {
        let mut blob = vec![0u8; size];
        // SAFETY: a live handle and a buffer of `size` writable bytes; the state pointer is only
        // passed on.
        let result = status(unsafe {
            (self.subject.api.serialize_fmu_state)(self.c, state, blob.as_mut_ptr().cast(), size)
        });
        if result == Status::Ok {
            Ok(blob)
        } else {
            Err(result)
        }
    }

    /// Calls `function` on this instance the way a careless master might: every length argument
    /// is `n`, and pointer argument `i` (counted from 0 in the C signature, without the
    /// instance and the FMU-state values, which are always NULL) is NULL when bit `i` of `nulls` is set, else
    /// a scratch array of `n` elements (zeros: value reference 0, 0.0, fmi2False; "logAll" for
    /// categories; writable for out-parameters). Status functions ask their own status kind,
    /// fmi2DoStep steps from the session's time by the subject's step size. `None` for the
    /// functions without an instance or without a status (fmi2FreeInstance).
    ///
    /// For FMUs of this runtime only: its C boundary checks every pointer before use, and
    /// refusing NULL with a positive length is what such a call tests.
    pub fn call_with_nulls(&mut self, function: Function, n: usize, nulls: u8) -> Option<Status> {
        fn pick<T>(nulls: u8, bit: u8, scratch: &mut [T]) -> *mut T {
            if nulls & (1 << bit) != 0 {
                ptr::null_mut()
            } else {
                scratch.as_mut_ptr()
            }
        }
        let api = self.subject.api.clone();
        let c = self.c;
        let len = n.max(1);
        let mut vrs = vec![0u32; len];
        let mut reals = vec![0.0f64; len];
        let mut ints = vec![0i32; len];
        let mut bytes = vec![0u8; len];
        let mut strings: Vec<sys::fmi2String> = vec![c"logAll".as_ptr(); len];
        let mut vrs2 = vec![0u32; len];
        let mut reals2 = vec![0.0f64; len];
        let mut slot: sys::fmi2FMUstate = ptr::null_mut();
        let mut size = 0usize;
        let mut st: sys::fmi2Status = 0;
        let mut real = 0.0f64;
        let mut int = 0i32;
        let mut string: sys::fmi2String = ptr::null();
        let time = self.time;
        let h = self.subject.step_size;
        let slot_ptr = |nulls: u8, slot: &mut sys::fmi2FMUstate| {
            if nulls & 1 != 0 {
                ptr::null_mut()
            } else {
                slot as *mut sys::fmi2FMUstate
            }
        };
        // SAFETY: every pointer passed is NULL or points to a live scratch buffer of at least
        // `n` elements of the argument's type (writable for out-parameters, one element for the
        // single out-parameters), so that a length of `n` never reaches past a buffer; string
        // arrays hold valid NUL-terminated strings; `c` is the session's live handle. A NULL
        // with a positive length is refused by this runtime before any dereference (the
        // function's contract as documented in `fmi2::ffi`), which is what the call tests.
        let result = unsafe {
            match function {
                Function::GetTypesPlatform | Function::GetVersion | Function::Instantiate => {
                    return None
                }
                Function::FreeInstance => {
                    self.free();
                    return None;
                }
                Function::SetDebugLogging => {
                    (api.set_debug_logging)(c, 1, n, pick(nulls, 0, &mut strings))
                }
                Function::SetupExperiment => (api.setup_experiment)(c, 0, 0.0, time, 0, 0.0),
                Function::EnterInitializationMode => (api.enter_initialization_mode)(c),
                Function::ExitInitializationMode => (api.exit_initialization_mode)(c),
                Function::Terminate => (api.terminate)(c),
                Function::Reset => (api.reset)(c),
                Function::GetReal => {
                    (api.get_real)(c, pick(nulls, 0, &mut vrs), n, pick(nulls, 1, &mut reals))
                }
                Function::GetInteger => {
                    (api.get_integer)(c, pick(nulls, 0, &mut vrs), n, pick(nulls, 1, &mut ints))
                }
                Function::GetBoolean => {
                    (api.get_boolean)(c, pick(nulls, 0, &mut vrs), n, pick(nulls, 1, &mut ints))
                }
                Function::GetString => {
                    (api.get_string)(c, pick(nulls, 0, &mut vrs), n, pick(nulls, 1, &mut strings))
                }
                Function::SetReal => {
                    (api.set_real)(c, pick(nulls, 0, &mut vrs), n, pick(nulls, 1, &mut reals))
                }
                Function::SetInteger => {
                    (api.set_integer)(c, pick(nulls, 0, &mut vrs), n, pick(nulls, 1, &mut ints))
                }
                Function::SetBoolean => {
                    (api.set_boolean)(c, pick(nulls, 0, &mut vrs), n, pick(nulls, 1, &mut ints))
                }
                Function::SetString => {
                    (api.set_string)(c, pick(nulls, 0, &mut vrs), n, pick(nulls, 1, &mut strings))
                }
                Function::GetFMUstate => (api.get_fmu_state)(c, slot_ptr(nulls, &mut slot)),
                Function::SetFMUstate => (api.set_fmu_state)(c, ptr::null_mut()),
                Function::FreeFMUstate => (api.free_fmu_state)(c, slot_ptr(nulls, &mut slot)),
                Function::SerializedFMUstateSize => (api.serialized_fmu_state_size)(
                    c,
                    ptr::null_mut(),
                    pick(nulls, 0, std::slice::from_mut(&mut size)),
                ),
                Function::SerializeFMUstate => (api.serialize_fmu_state)(
                    c,
                    ptr::null_mut(),
                    pick(nulls, 0, &mut bytes).cast(),
                    n,
                ),
                Function::DeSerializeFMUstate => (api.deserialize_fmu_state)(
                    c,
                    pick(nulls, 0, &mut bytes).cast_const().cast(),
                    n,
                    if nulls & 2 != 0 {
                        ptr::null_mut()
                    } else {
                        &mut slot
                    },
                ),
                Function::GetDirectionalDerivative => (api.get_directional_derivative)(
                    c,
                    pick(nulls, 0, &mut vrs),
                    n,
                    pick(nulls, 1, &mut vrs2),
                    n,
                    pick(nulls, 2, &mut reals),
                    pick(nulls, 3, &mut reals2),
                ),
                Function::SetRealInputDerivatives => (api.set_real_input_derivatives)(
                    c,
                    pick(nulls, 0, &mut vrs),
                    n,
                    pick(nulls, 1, &mut ints),
                    pick(nulls, 2, &mut reals),
                ),
                Function::GetRealOutputDerivatives => (api.get_real_output_derivatives)(
                    c,
                    pick(nulls, 0, &mut vrs),
                    n,
                    pick(nulls, 1, &mut ints),
                    pick(nulls, 2, &mut reals),
                ),
                Function::DoStep => (api.do_step)(c, time, h, 0),
                Function::CancelStep => (api.cancel_step)(c),
                Function::GetStatus => (api.get_status)(
                    c,
                    sys::fmi2StatusKind_fmi2DoStepStatus,
                    pick(nulls, 0, std::slice::from_mut(&mut st)),
                ),
                Function::GetRealStatus => (api.get_real_status)(
                    c,
                    sys::fmi2StatusKind_fmi2LastSuccessfulTime,
                    pick(nulls, 0, std::slice::from_mut(&mut real)),
                ),
                Function::GetIntegerStatus => (api.get_integer_status)(
                    c,
                    sys::fmi2StatusKind_fmi2DoStepStatus,
                    pick(nulls, 0, std::slice::from_mut(&mut int)),
                ),
                Function::GetBooleanStatus => (api.get_boolean_status)(
                    c,
                    sys::fmi2StatusKind_fmi2Terminated,
                    pick(nulls, 0, std::slice::from_mut(&mut int)),
                ),
                Function::GetStringStatus => (api.get_string_status)(
                    c,
                    sys::fmi2StatusKind_fmi2PendingStatus,
                    pick(nulls, 0, std::slice::from_mut(&mut string)),
                ),
            }
        };
        // An FMU state handed out here (fmi2GetFMUstate into the scratch slot) is freed with the
        // instance.
        Some(status(result))
    }

    /// fmi2GetStatus / fmi2GetRealStatus / fmi2GetIntegerStatus / fmi2GetBooleanStatus /
    /// fmi2GetStringStatus with any `kind` (also values that are no fmi2StatusKind), into a
    /// writable out-parameter. `None` for any other function.
    pub fn status_query(
        &mut self,
        function: Function,
        kind: sys::fmi2StatusKind,
    ) -> Option<Status> {
        let api = &self.subject.api;
        let c = self.c;
        let mut st: sys::fmi2Status = 0;
        let mut real = 0.0f64;
        let mut int = 0i32;
        let mut string: sys::fmi2String = ptr::null();
        // SAFETY: a live handle and a writable out-parameter of the function's type.
        let result = unsafe {
            match function {
                Function::GetStatus => (api.get_status)(c, kind, &mut st),
                Function::GetRealStatus => (api.get_real_status)(c, kind, &mut real),
                Function::GetIntegerStatus => (api.get_integer_status)(c, kind, &mut int),
                Function::GetBooleanStatus => (api.get_boolean_status)(c, kind, &mut int),
                Function::GetStringStatus => (api.get_string_status)(c, kind, &mut string),
                _ => return None,
            }
        };
        Some(status(result))
    }
}

impl Drop for Session<'_> {
    fn drop(&mut self) {
        self.free();
    }
}
