//! One instance of the FMU under test, driven like a master would, with its own log recorder.

use std::ffi::{c_void, CString};
use std::ptr;

use fmi_sys::fmi3 as sys;
use model_description::{BaseType, Causality};

use super::recorder::LogRecorder;
use super::{Subject, VariableInfo};
use fmi3::state::State;
use fmi3::status::Status;
use fmu_runtime::fmu_state;

/// A returned `fmi3Status` as a [`Status`] (a value outside the enum reads as `Fatal`, which no
/// check expects, so it fails the check).
pub fn status(raw: sys::fmi3Status) -> Status {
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

/// What fmi3DoStep returned, its out-parameters included.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepResult {
    pub status: Status,
    pub event_handling_needed: bool,
    pub terminate_simulation: bool,
    pub early_return: bool,
    pub last_successful_time: f64,
}

/// A live instance of the subject's FMU. Freed on drop.
pub struct Session<'s> {
    pub subject: &'s Subject,
    /// The instance handle (NULL once freed).
    pub c: sys::fmi3Instance,
    pub log: LogRecorder,
    /// The master's time: where the next fmi3DoStep starts.
    pub time: f64,
    pub name: CString,
    /// fmi3InstantiateCoSimulation's eventModeUsed.
    pub event_mode_used: bool,
}

/// A byte buffer read as `fmi3Boolean`s: the FMU writes 0 or 1 into each byte, and the suite
/// never makes a Rust `bool` of a byte it has not checked.
fn bools(bytes: &[u8]) -> Result<Vec<bool>, String> {
    bytes
        .iter()
        .map(|&b| match b {
            0 => Ok(false),
            1 => Ok(true),
            other => Err(format!("an fmi3Boolean byte of {other}")),
        })
        .collect()
}

impl<'s> Session<'s> {
    /// Instantiates with logging off and eventModeUsed = false, as instance "conformance".
    pub fn new(subject: &'s Subject) -> Result<Self, String> {
        Self::named(subject, "conformance", false, false)
    }

    /// Instantiates with the given name, loggingOn and eventModeUsed.
    pub fn named(
        subject: &'s Subject,
        name: &str,
        logging_on: bool,
        event_mode_used: bool,
    ) -> Result<Self, String> {
        let log = LogRecorder::new();
        let name = CString::new(name).map_err(|e| e.to_string())?;
        let token = CString::new(subject.token.as_str()).map_err(|e| e.to_string())?;
        // SAFETY: valid NUL-terminated strings, no intermediate variables, and a callback whose
        // environment outlives the instance (the recorder is owned by the session, which frees
        // the instance first).
        let c = unsafe {
            (subject.api.instantiate_co_simulation)(
                name.as_ptr(),
                token.as_ptr(),
                c"/tmp/".as_ptr(),
                false,
                logging_on,
                event_mode_used,
                false,
                ptr::null(),
                0,
                log.environment(),
                log.callback(),
                None,
            )
        };
        if c.is_null() {
            return Err(format!(
                "fmi3InstantiateCoSimulation returned NULL; log:\n{}",
                log.dump()
            ));
        }
        Ok(Session {
            subject,
            c,
            log,
            time: 0.0,
            name,
            event_mode_used,
        })
    }

    /// A fresh instance driven to `state`: Event Mode with eventModeUsed = true, every other
    /// state with eventModeUsed = false (Terminated by an error and Fatal through the subject's
    /// provokers).
    pub fn in_state(subject: &'s Subject, state: State) -> Result<Self, String> {
        Self::in_state_with(subject, state, state == State::EventMode)
    }

    /// A fresh instance (eventModeUsed as given) driven to `state`.
    pub fn in_state_with(
        subject: &'s Subject,
        state: State,
        event_mode_used: bool,
    ) -> Result<Self, String> {
        let mut session = Session::named(subject, "conformance", false, event_mode_used)?;
        session.drive_to(state)?;
        Ok(session)
    }

    /// From Instantiated to `state`, the normal way.
    pub fn drive_to(&mut self, state: State) -> Result<(), String> {
        if state == State::Instantiated {
            return Ok(());
        }
        let checked = |s: &Self, got: Status, what: &str| {
            expect(got, Status::Ok, what).map_err(|e| format!("{e}; log:\n{}", s.log.dump()))
        };
        let got = self.enter_initialization(0.0, None);
        checked(self, got, "fmi3EnterInitializationMode")?;
        if state == State::InitializationMode {
            return Ok(());
        }
        let got = self.exit_initialization();
        checked(self, got, "fmi3ExitInitializationMode")?;
        let in_event_mode = self.event_mode_used;
        match state {
            State::EventMode if in_event_mode => Ok(()),
            State::EventMode => Err("Event Mode needs an instance with eventModeUsed".into()),
            State::StepMode if in_event_mode => {
                let got = self.enter_step_mode();
                checked(self, got, "fmi3EnterStepMode")
            }
            State::StepMode => Ok(()),
            State::Terminated => {
                if in_event_mode {
                    let got = self.enter_step_mode();
                    checked(self, got, "fmi3EnterStepMode")?;
                }
                let got = self.step();
                checked(self, got, "fmi3DoStep")?;
                let got = self.terminate();
                checked(self, got, "fmi3Terminate")
            }
            State::TerminatedByError => match self.subject.provoke_failure {
                Some(provoke) if !in_event_mode => provoke(self),
                Some(_) => Err("the provokers take an instance without Event Mode".into()),
                None => Err("the subject has no way to provoke a failed computation".into()),
            },
            State::Fatal => match self.subject.provoke_panic {
                Some(provoke) if !in_event_mode => provoke(self),
                Some(_) => Err("the provokers take an instance without Event Mode".into()),
                None => Err("the subject has no way to provoke a panic".into()),
            },
            other => Err(format!("state {other} cannot be reached")),
        }
    }

    /// fmi3FreeInstance (once).
    pub fn free(&mut self) {
        if !self.c.is_null() {
            // SAFETY: a live handle, not used afterwards (set to NULL).
            unsafe { (self.subject.api.free_instance)(self.c) };
            self.c = ptr::null_mut();
        }
    }

    /// fmi3EnterInitializationMode(no tolerance, start, stop); the master's time becomes
    /// `start` when it is accepted.
    pub fn enter_initialization(&mut self, start: f64, stop: Option<f64>) -> Status {
        let got = self.enter_initialization_with(false, 0.0, start, stop.is_some(), stop);
        if got == Status::Ok {
            self.time = start;
        }
        got
    }

    /// fmi3EnterInitializationMode with every argument given (the master's time unchanged).
    pub fn enter_initialization_with(
        &mut self,
        tolerance_defined: bool,
        tolerance: f64,
        start: f64,
        stop_defined: bool,
        stop: Option<f64>,
    ) -> Status {
        // SAFETY: a live handle.
        status(unsafe {
            (self.subject.api.enter_initialization_mode)(
                self.c,
                tolerance_defined,
                tolerance,
                start,
                stop_defined,
                stop.unwrap_or(f64::NAN),
            )
        })
    }

    pub fn exit_initialization(&mut self) -> Status {
        // SAFETY: a live handle.
        status(unsafe { (self.subject.api.exit_initialization_mode)(self.c) })
    }

    pub fn enter_event_mode(&mut self) -> Status {
        // SAFETY: a live handle.
        status(unsafe { (self.subject.api.enter_event_mode)(self.c) })
    }

    pub fn enter_step_mode(&mut self) -> Status {
        // SAFETY: a live handle.
        status(unsafe { (self.subject.api.enter_step_mode)(self.c) })
    }

    pub fn terminate(&mut self) -> Status {
        // SAFETY: a live handle.
        status(unsafe { (self.subject.api.terminate)(self.c) })
    }

    /// fmi3Reset; the master's time goes back to 0 when it is accepted.
    pub fn reset(&mut self) -> Status {
        // SAFETY: a live handle.
        let got = status(unsafe { (self.subject.api.reset)(self.c) });
        if got == Status::Ok {
            self.time = 0.0;
        }
        got
    }

    /// fmi3UpdateDiscreteStates: the status, the five flags (discreteStatesNeedUpdate,
    /// terminateSimulation, nominalsOfContinuousStatesChanged, valuesOfContinuousStatesChanged,
    /// nextEventTimeDefined) and nextEventTime.
    pub fn update_discrete_states(&mut self) -> (Status, [bool; 5], f64) {
        let mut flags = [true; 5];
        let mut next = f64::NAN;
        let [a, b, c, d, e] = &mut flags;
        // SAFETY: a live handle and six writable out-parameters.
        let got = status(unsafe {
            (self.subject.api.update_discrete_states)(self.c, a, b, c, d, e, &mut next)
        });
        (got, flags, next)
    }

    /// fmi3DoStep(point, h) with every out-parameter (the master's time is not changed).
    pub fn do_step(&mut self, point: f64, h: f64) -> StepResult {
        let (mut event, mut terminate, mut early) = (true, true, true);
        let mut last = f64::NAN;
        // SAFETY: a live handle and four writable out-parameters.
        let got = status(unsafe {
            (self.subject.api.do_step)(
                self.c,
                point,
                h,
                false,
                &mut event,
                &mut terminate,
                &mut early,
                &mut last,
            )
        });
        StepResult {
            status: got,
            event_handling_needed: event,
            terminate_simulation: terminate,
            early_return: early,
            last_successful_time: last,
        }
    }

    /// fmi3DoStep(time, h); on fmi3OK the master's time becomes time + h.
    pub fn step_by(&mut self, h: f64) -> Status {
        let result = self.do_step(self.time, h);
        if result.status == Status::Ok {
            self.time += h;
        }
        result.status
    }

    /// One step of the subject's step size.
    pub fn step(&mut self) -> Status {
        self.step_by(self.subject.step_size)
    }

    /// fmi3GetFloat64 of `vrs` with nValues = `n`.
    pub fn get_float64_n(&self, vrs: &[u32], n: usize) -> Result<Vec<f64>, Status> {
        let mut values = vec![f64::NAN; n];
        // SAFETY: arrays of vrs.len() and n elements.
        let result = status(unsafe {
            (self.subject.api.get_float64)(self.c, vrs.as_ptr(), vrs.len(), values.as_mut_ptr(), n)
        });
        if result == Status::Ok {
            Ok(values)
        } else {
            Err(result)
        }
    }

    /// fmi3GetFloat64 of `vrs`, nValues the elements they name.
    pub fn get_float64(&self, vrs: &[u32]) -> Result<Vec<f64>, Status> {
        self.get_float64_n(vrs, self.subject.elements_of(vrs))
    }

    /// fmi3GetInt64 of `vrs` with nValues = `n`.
    pub fn get_int64_n(&self, vrs: &[u32], n: usize) -> Result<Vec<i64>, Status> {
        let mut values = vec![i64::MIN; n];
        // SAFETY: arrays of vrs.len() and n elements.
        let result = status(unsafe {
            (self.subject.api.get_int64)(self.c, vrs.as_ptr(), vrs.len(), values.as_mut_ptr(), n)
        });
        if result == Status::Ok {
            Ok(values)
        } else {
            Err(result)
        }
    }

    pub fn get_int64(&self, vrs: &[u32]) -> Result<Vec<i64>, Status> {
        self.get_int64_n(vrs, self.subject.elements_of(vrs))
    }

    /// fmi3GetBoolean of `vrs` with nValues = `n`, as the bytes written (a refused call leaves
    /// 7 in each).
    pub fn get_boolean_bytes_n(&self, vrs: &[u32], n: usize) -> Result<Vec<u8>, Status> {
        let mut bytes = vec![7u8; n];
        // SAFETY: arrays of vrs.len() and n elements; the FMU writes whole bytes, read as bytes.
        let result = status(unsafe {
            (self.subject.api.get_boolean)(
                self.c,
                vrs.as_ptr(),
                vrs.len(),
                bytes.as_mut_ptr().cast(),
                n,
            )
        });
        if result == Status::Ok {
            Ok(bytes)
        } else {
            Err(result)
        }
    }

    /// fmi3GetBoolean of `vrs`; a byte that is not 0 or 1 reads as fmi3Fatal (no check expects
    /// it).
    pub fn get_boolean(&self, vrs: &[u32]) -> Result<Vec<bool>, Status> {
        let bytes = self.get_boolean_bytes_n(vrs, self.subject.elements_of(vrs))?;
        bools(&bytes).map_err(|_| Status::Fatal)
    }

    /// fmi3SetFloat64 of `vrs` with nValues = values.len().
    pub fn set_float64(&mut self, vrs: &[u32], values: &[f64]) -> Status {
        // SAFETY: arrays of their lengths.
        status(unsafe {
            (self.subject.api.set_float64)(
                self.c,
                vrs.as_ptr(),
                vrs.len(),
                values.as_ptr(),
                values.len(),
            )
        })
    }

    pub fn set_int64(&mut self, vrs: &[u32], values: &[i64]) -> Status {
        // SAFETY: arrays of their lengths.
        status(unsafe {
            (self.subject.api.set_int64)(
                self.c,
                vrs.as_ptr(),
                vrs.len(),
                values.as_ptr(),
                values.len(),
            )
        })
    }

    /// fmi3SetBoolean with each value given as the byte C passes (anything but 0 or 1 must be
    /// refused).
    pub fn set_boolean_bytes(&mut self, vrs: &[u32], bytes: &[u8]) -> Status {
        // SAFETY: arrays of their lengths; the FMU reads each value as its byte.
        status(unsafe {
            (self.subject.api.set_boolean)(
                self.c,
                vrs.as_ptr(),
                vrs.len(),
                bytes.as_ptr().cast(),
                bytes.len(),
            )
        })
    }

    /// Sets one variable, every element, to values given as f64 (truncated for Int64, nonzero
    /// for Boolean).
    pub fn set_value(&mut self, variable: &VariableInfo, values: &[f64]) -> Status {
        match variable.base {
            BaseType::Real => self.set_float64(&[variable.vr], values),
            BaseType::Integer => {
                let ints: Vec<i64> = values.iter().map(|&v| v as i64).collect();
                self.set_int64(&[variable.vr], &ints)
            }
            BaseType::Boolean => {
                let bytes: Vec<u8> = values.iter().map(|&v| u8::from(v != 0.0)).collect();
                self.set_boolean_bytes(&[variable.vr], &bytes)
            }
        }
    }

    /// One variable's elements as f64 (Int64 and Boolean converted; Int64 exact within 2^53).
    pub fn get_value(&self, variable: &VariableInfo) -> Result<Vec<f64>, Status> {
        Ok(match variable.base {
            BaseType::Real => self.get_float64(&[variable.vr])?,
            BaseType::Integer => self
                .get_int64(&[variable.vr])?
                .iter()
                .map(|&v| v as f64)
                .collect(),
            BaseType::Boolean => self
                .get_boolean(&[variable.vr])?
                .iter()
                .map(|&v| f64::from(u8::from(v)))
                .collect(),
        })
    }

    /// The time (value reference 0) and every variable's values as bits, in table order by
    /// type: what two runs are compared by.
    pub fn snapshot(&self) -> Result<Vec<u64>, String> {
        let mut bits = Vec::with_capacity(4 * self.subject.variables.len() + 1);
        let time = self
            .get_float64(&[0])
            .map_err(|s| self.failed("fmi3GetFloat64(time)", s))?;
        bits.extend(time.iter().map(|v| v.to_bits()));
        let reals = self.subject.vrs(BaseType::Real, |_| true);
        bits.extend(
            self.get_float64(&reals)
                .map_err(|s| self.failed("fmi3GetFloat64", s))?
                .iter()
                .map(|v| v.to_bits()),
        );
        let ints = self.subject.vrs(BaseType::Integer, |_| true);
        bits.extend(
            self.get_int64(&ints)
                .map_err(|s| self.failed("fmi3GetInt64", s))?
                .iter()
                .map(|&v| v as u64),
        );
        let booleans = self.subject.vrs(BaseType::Boolean, |_| true);
        bits.extend(
            self.get_boolean(&booleans)
                .map_err(|s| self.failed("fmi3GetBoolean", s))?
                .iter()
                .map(|&v| u64::from(v)),
        );
        Ok(bits)
    }

    /// A message for a call that returned `result`, with the log.
    pub fn failed(&self, what: &str, result: Status) -> String {
        format!(
            "{what} returned {}; log:\n{}",
            result.name(),
            self.log.dump()
        )
    }

    /// Sets every Float64 input for step `k` of input schedule `variant`: start values plus
    /// small, distinct offsets (1e-3 units per element), so that instances with different
    /// schedules differ.
    pub fn apply_inputs(&mut self, k: usize, variant: usize) -> Result<(), String> {
        let inputs = self.subject.select(BaseType::Real, |v| {
            v.causality == Causality::Input && v.settable
        });
        let vrs: Vec<u32> = inputs.iter().map(|v| v.vr).collect();
        let values: Vec<f64> = inputs
            .iter()
            .flat_map(|v| v.start.iter().copied())
            .enumerate()
            .map(|(j, start)| start + 1e-3 * ((k + 2 * j + 3 * variant) % 5) as f64)
            .collect();
        let got = self.set_float64(&vrs, &values);
        expect(got, Status::Ok, "fmi3SetFloat64 of the inputs")
            .map_err(|e| format!("{e}; log:\n{}", self.log.dump()))
    }

    /// `steps` steps under input schedule `variant` (inputs set, step, then read), with a
    /// snapshot after each.
    pub fn run(&mut self, steps: usize, variant: usize) -> Result<Vec<Vec<u64>>, String> {
        let mut trace = Vec::with_capacity(steps);
        for k in 0..steps {
            self.apply_inputs(k, variant)?;
            let result = self.step();
            if result != Status::Ok {
                return Err(self.failed(&format!("fmi3DoStep at t = {}", self.time), result));
            }
            trace.push(self.snapshot()?);
        }
        Ok(trace)
    }

    /// fmi3GetFMUState into `*state`.
    pub fn get_fmu_state(&mut self, state: &mut sys::fmi3FMUState) -> Status {
        // SAFETY: a live handle and a writable slot.
        status(unsafe { (self.subject.api.get_fmu_state)(self.c, state) })
    }

    /// A new FMU state.
    pub fn take_fmu_state(&mut self) -> Result<sys::fmi3FMUState, String> {
        let mut state = ptr::null_mut();
        let got = self.get_fmu_state(&mut state);
        expect(got, Status::Ok, "fmi3GetFMUState")
            .map_err(|e| format!("{e}; log:\n{}", self.log.dump()))?;
        if state.is_null() {
            return Err("fmi3GetFMUState returned fmi3OK and a NULL state".into());
        }
        Ok(state)
    }

    // The pointer goes to the FMU under test, whose part is to validate it (what the suite
    // checks); it is never dereferenced here.
    #[allow(clippy::not_unsafe_ptr_arg_deref)]
    pub fn set_fmu_state(&mut self, state: sys::fmi3FMUState) -> Status {
        // SAFETY: a live handle; the state pointer is only passed on.
        status(unsafe { (self.subject.api.set_fmu_state)(self.c, state) })
    }

    pub fn free_fmu_state(&mut self, state: &mut sys::fmi3FMUState) -> Status {
        // SAFETY: a live handle and a writable slot.
        status(unsafe { (self.subject.api.free_fmu_state)(self.c, state) })
    }

    /// fmi3SerializedFMUStateSize alone: the size, or the status of a refusal.
    #[allow(clippy::not_unsafe_ptr_arg_deref)]
    pub fn serialized_size(&mut self, state: sys::fmi3FMUState) -> Result<usize, Status> {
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

    /// fmi3SerializeFMUState alone, into a buffer of `size` bytes (any size: a wrong one must be
    /// refused).
    #[allow(clippy::not_unsafe_ptr_arg_deref)]
    pub fn serialize_with_size(
        &mut self,
        state: sys::fmi3FMUState,
        size: usize,
    ) -> Result<Vec<u8>, Status> {
        let mut blob = vec![0u8; size];
        // SAFETY: a live handle and a buffer of `size` writable bytes; the state pointer is only
        // passed on.
        let result = status(unsafe {
            (self.subject.api.serialize_fmu_state)(self.c, state, blob.as_mut_ptr(), size)
        });
        if result == Status::Ok {
            Ok(blob)
        } else {
            Err(result)
        }
    }

    /// fmi3SerializedFMUStateSize + fmi3SerializeFMUState.
    #[allow(clippy::not_unsafe_ptr_arg_deref)]
    pub fn serialize(&mut self, state: sys::fmi3FMUState) -> Result<Vec<u8>, String> {
        let size = self
            .serialized_size(state)
            .map_err(|s| self.failed("fmi3SerializedFMUStateSize", s))?;
        self.serialize_with_size(state, size)
            .map_err(|s| self.failed("fmi3SerializeFMUState", s))
    }

    /// fmi3DeserializeFMUState into `*state`.
    pub fn deserialize(&mut self, blob: &[u8], state: &mut sys::fmi3FMUState) -> Status {
        // SAFETY: a live handle, `blob.len()` readable bytes, a writable slot.
        status(unsafe {
            (self.subject.api.deserialize_fmu_state)(self.c, blob.as_ptr(), blob.len(), state)
        })
    }

    /// fmi3SetDebugLogging with the given category names (`None`: nCategories = 0).
    pub fn set_debug_logging(&mut self, on: bool, categories: Option<&[&str]>) -> Status {
        match categories {
            None => {
                // SAFETY: a live handle; no category array.
                status(unsafe { (self.subject.api.set_debug_logging)(self.c, on, 0, ptr::null()) })
            }
            Some(names) => {
                let owned: Vec<CString> = names
                    .iter()
                    .map(|name| CString::new(*name).unwrap_or_default())
                    .collect();
                let pointers: Vec<sys::fmi3String> =
                    owned.iter().map(|name| name.as_ptr()).collect();
                // SAFETY: a live handle and `pointers.len()` valid strings.
                status(unsafe {
                    (self.subject.api.set_debug_logging)(
                        self.c,
                        on,
                        pointers.len(),
                        pointers.as_ptr(),
                    )
                })
            }
        }
    }

    /// The state the instance is in, read without changing it: an FMU state is taken, its
    /// serialized form read (the runtime's blob holds the calling-sequence state it restores,
    /// `fmu_runtime::fmu_state`), and freed; what the probe logged is dropped. In Fatal,
    /// fmi3GetFMUState is an illegal call, whose message names the state.
    pub fn reported_state(&mut self) -> Result<State, String> {
        let kept = self.log.len();
        let result = self.probe_state();
        self.log.truncate(kept);
        result
    }

    fn probe_state(&mut self) -> Result<State, String> {
        let mut handle = ptr::null_mut();
        if self.get_fmu_state(&mut handle) != Status::Ok {
            let entries = self.log.entries();
            return entries
                .iter()
                .rev()
                .find_map(|e| {
                    e.body()
                        .strip_prefix("fmi3GetFMUState: illegal call in state ")
                        .map(|rest| rest.chars().take_while(|c| c.is_alphanumeric()).collect())
                })
                .and_then(|name: String| state_named(&name))
                .ok_or_else(|| {
                    format!(
                        "fmi3GetFMUState (state probe) failed without naming a state; log:\n{}",
                        self.log.dump()
                    )
                });
        }
        let blob = self.serialize(handle);
        let freed = self.free_fmu_state(&mut handle);
        let blob = blob?;
        expect(freed, Status::Ok, "fmi3FreeFMUState (state probe)")?;
        let parts = fmu_state::parse(&blob)?;
        let payload = std::str::from_utf8(parts.payload).map_err(|e| e.to_string())?;
        let name = payload
            .strip_prefix("{\"state\":\"")
            .and_then(|rest| rest.split('"').next())
            .ok_or_else(|| format!("the FMU state does not start with its state: {payload:.80}"))?;
        state_named(name).ok_or_else(|| format!("unknown state {name:?} in the FMU state"))
    }

    /// The raw handle, for calls the session has no method for.
    pub fn handle(&self) -> *mut c_void {
        self.c
    }
}

/// The state a serialized FMU state or a message names (serde's and the log's spellings).
pub fn state_named(name: &str) -> Option<State> {
    if name == "TerminatedByError" {
        return Some(State::TerminatedByError);
    }
    State::ALL.into_iter().find(|s| s.name() == name)
}

impl Drop for Session<'_> {
    fn drop(&mut self) {
        self.free();
    }
}
