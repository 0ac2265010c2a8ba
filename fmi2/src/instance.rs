//! One FMU instance, in safe Rust: lifecycle, time bookkeeping, set rules by causality,
//! variability and state, value rules, lazy outputs behind a dirty flag, transactional steps and
//! FMU states. The C boundary (`ffi`) has already checked pointers and turned arrays into slices.
//!
//! Two kinds of fmi2Error (docs/interface.md, "Runtime rules"): a [`Fault::Refused`] call
//! changes nothing; a [`Fault::Failed`] computation leaves the committed values as they were and
//! puts the instance in the Error state.

use std::ffi::{c_void, CString};

use fmu_runtime::fmu_state;
use fmu_runtime::time_rule::{check_experiment, check_step};
pub(crate) use fmu_runtime::{refused, Fault};
use model_description::fmi2::Fmi2Scalar;
use model_description::{
    first_violation, BaseType, Causality, FmuModel, Phase, Value, Variability, Variable,
};
use serde::{Deserialize, Serialize};

use crate::logger::{Category, Logger};
use crate::state::{Function, State};
use crate::status::Status;
use crate::values::BaseKind;

pub(crate) type Outcome = Result<Status, Fault>;

/// Everything an FMU state captures: the whole instance except its identity, logger and the
/// FMU states it holds.
#[derive(Clone, Serialize, Deserialize)]
#[serde(bound = "M: FmuModel")]
pub(crate) struct Core<M> {
    /// The calling-sequence state (SetFMUstate returns to the state the FMU state was taken in).
    state: State,
    time: f64,
    start_time: f64,
    stop_time: Option<f64>,
    /// Outputs are out of date with the inputs, parameters or state.
    dirty: bool,
    model: M,
}

impl<M: FmuModel> Core<M> {
    fn fresh() -> Self {
        Core {
            state: State::Instantiated,
            time: 0.0,
            start_time: 0.0,
            stop_time: None,
            dirty: true,
            model: M::default(),
        }
    }
}

/// An instance as the master holds it (behind `fmi2Component`).
#[repr(C)]
pub(crate) struct Instance<M: FmuModel> {
    /// First field, so that the model of a live instance can be checked before anything else is
    /// read (a test process may link several models): [`Self::tag`].
    tag: usize,
    logger: Logger,
    guid: &'static str,
    /// Copied at fmi2Instantiate; these FMUs read no resources.
    #[allow(dead_code)]
    resource_location: Option<CString>,
    /// fmi2Instantiate's `visible`; there is nothing to show.
    #[allow(dead_code)]
    visible: bool,
    core: Core<M>,
    /// Every FMU state handed out and not yet freed. The master's `fmi2FMUstate` is the address
    /// of the boxed value, checked against this list before it is used.
    fmu_states: Vec<Box<Core<M>>>,
}

impl<M: FmuModel> Instance<M> {
    /// Identifies a live instance of model `M` in this process: the address of its table (each
    /// model has its own) mixed with a constant.
    pub(crate) fn tag() -> usize {
        (M::table() as *const _ as usize) ^ 0x4649_3252_5349_4e53
    }

    pub(crate) fn new(
        logger: Logger,
        guid: &'static str,
        resource_location: Option<CString>,
        visible: bool,
    ) -> Self {
        Instance {
            tag: Self::tag(),
            logger,
            guid,
            resource_location,
            visible,
            core: Core::fresh(),
            fmu_states: Vec::new(),
        }
    }

    /// The tag of the instance at `this`.
    ///
    /// # Safety
    /// `this` points to a live instance of some model (only the first field is read).
    pub(crate) unsafe fn read_tag(this: *const Self) -> usize {
        // SAFETY: the caller's contract; `tag` is the first field of this `repr(C)` struct.
        unsafe { std::ptr::addr_of!((*this).tag).read() }
    }

    /// Logs the end of the instance, just before it is freed.
    pub(crate) fn retire(&self) {
        self.event(|| "fmi2FreeInstance: instance freed".to_owned());
    }

    pub(crate) fn logger(&self) -> &Logger {
        &self.logger
    }

    pub(crate) fn state(&self) -> State {
        self.core.state
    }

    pub(crate) fn time(&self) -> f64 {
        self.core.time
    }

    fn event(&self, message: impl FnOnce() -> String) {
        if self.logger.enabled(Category::Events) {
            self.logger.emit(Status::Ok, Category::Events, &message());
        }
    }

    pub(crate) fn warning(&self, status: Status, message: impl FnOnce() -> String) {
        if self.logger.enabled(Category::StatusWarning) {
            self.logger
                .emit(status, Category::StatusWarning, &message());
        }
    }

    /// Runs one call: the state check of the table, then `body`; logs the outcome.
    pub(crate) fn enter(
        &mut self,
        function: Function,
        body: impl FnOnce(&mut Self) -> Outcome,
    ) -> Status {
        let state = self.core.state;
        if !function.allowed_in(state) {
            self.logger.error(&illegal_call_message(function, state));
            return Status::Error;
        }
        let status = match body(self) {
            Ok(status) => status,
            Err(Fault::Refused(message)) => {
                self.logger.error(&format!("{function}: {message}"));
                Status::Error
            }
            Err(Fault::Failed(message)) => {
                self.core.state = State::Error;
                // The model's message is one or more sentences; the runtime adds its own.
                let message = message.trim_end_matches(['.', ' ']);
                self.logger.error(&format!(
                    "{function}: {message}. The instance is now in the Error state (only fmi2Get*, \
                     FMU states, fmi2Reset and fmi2FreeInstance are accepted)."
                ));
                Status::Error
            }
        };
        if self.logger.enabled(Category::All) {
            self.logger.emit(
                Status::Ok,
                Category::All,
                &format!(
                    "{function} -> {} (state {})",
                    status.name(),
                    self.core.state
                ),
            );
        }
        status
    }

    /// Marks the instance Fatal after a panic (only fmi2FreeInstance is accepted afterwards).
    pub(crate) fn poison(&mut self, function: Function, panic_message: &str) {
        self.core.state = State::Fatal;
        self.logger.emit(
            Status::Fatal,
            Category::StatusError,
            &format!(
                "{function}: panic in the FMU: {panic_message}; the instance is unusable, only \
                 fmi2FreeInstance is accepted"
            ),
        );
    }

    // ---- lifecycle -------------------------------------------------------------------------

    pub(crate) fn setup_experiment(&mut self, start_time: f64, stop_time: Option<f64>) -> Outcome {
        check_experiment(start_time, stop_time).map_err(Fault::Refused)?;
        self.core.start_time = start_time;
        self.core.time = start_time;
        self.core.stop_time = stop_time;
        self.event(|| match stop_time {
            Some(stop) => {
                format!("fmi2SetupExperiment: startTime = {start_time}, stopTime = {stop}")
            }
            None => format!("fmi2SetupExperiment: startTime = {start_time}, no stop time"),
        });
        Ok(Status::Ok)
    }

    pub(crate) fn enter_initialization_mode(&mut self) -> Outcome {
        self.core.state = State::InitializationMode;
        self.core.dirty = true;
        self.event(|| "fmi2EnterInitializationMode: initialization mode".to_owned());
        Ok(Status::Ok)
    }

    pub(crate) fn exit_initialization_mode(&mut self) -> Outcome {
        let mut next = self.core.model.clone();
        if let Err(error) = next.exit_initialization(self.core.start_time) {
            return refused(format!(
                "the parameters were refused, the instance stays in InitializationMode: {error}"
            ));
        }
        self.core.model = next;
        self.core.dirty = true;
        self.core.state = State::StepComplete;
        self.event(|| {
            format!(
                "fmi2ExitInitializationMode: initialized at t = {}",
                self.core.time
            )
        });
        Ok(Status::Ok)
    }

    pub(crate) fn terminate(&mut self) -> Outcome {
        self.core.state = State::Terminated;
        self.event(|| format!("fmi2Terminate: terminated at t = {}", self.core.time));
        Ok(Status::Ok)
    }

    /// Back to a fresh instance (start values, no time, no error); categories and FMU states
    /// are kept.
    pub(crate) fn reset(&mut self) -> Outcome {
        self.core = Core::fresh();
        self.event(|| "fmi2Reset: back to the start values, state Instantiated".to_owned());
        Ok(Status::Ok)
    }

    /// fmi2SetDebugLogging: `categories` is `None` for "all" (nCategories = 0).
    pub(crate) fn set_debug_logging(&mut self, on: bool, categories: Option<[bool; 4]>) -> Outcome {
        match categories {
            None => self.logger.set_all(on),
            Some(chosen) => {
                for category in Category::ALL {
                    if chosen[category as usize] {
                        self.logger.set(category, on);
                    }
                }
            }
        }
        Ok(Status::Ok)
    }

    // ---- values ----------------------------------------------------------------------------

    /// The variable, its element and its FMI 2.0 scalar behind value reference `vr`.
    fn lookup(
        &self,
        base: BaseType,
        vr: u32,
    ) -> Result<(&'static Variable<M>, &'static Fmi2Scalar), Fault> {
        let table = M::table();
        match table.fmi2().lookup(base, vr) {
            Some(scalar) => Ok((&table.variables()[scalar.variable], scalar)),
            None => refused(format!(
                "value reference {vr} is not a{} {base:?} variable of {}",
                if base == BaseType::Integer { "n" } else { "" },
                table.info.model_identifier
            )),
        }
    }

    /// Brings the outputs up to date, on a copy; a failure is a failed computation. In the
    /// Error state (and the never-entered StepFailed/StepCanceled) the last good outputs stay.
    fn refresh_outputs(&mut self) -> Result<(), Fault> {
        if !self.core.dirty {
            return Ok(());
        }
        let phase = match self.core.state {
            State::InitializationMode => Phase::Initialization,
            State::StepComplete | State::Terminated => Phase::Stepping,
            _ => return Ok(()),
        };
        let mut next = self.core.model.clone();
        match next.update_outputs(self.core.time, phase) {
            Ok(()) => {
                self.core.model = next;
                self.core.dirty = false;
                Ok(())
            }
            Err(error) => Err(Fault::Failed(format!(
                "computing the outputs at t = {} failed: {error}",
                self.core.time
            ))),
        }
    }

    /// fmi2Get*: every value reference is checked before anything is computed or written.
    pub(crate) fn get_values<K: BaseKind>(&mut self, vrs: &[u32], values: &mut [K::C]) -> Outcome {
        let mut reads_output = false;
        for &vr in vrs {
            reads_output |= self.lookup(K::BASE, vr)?.0.causality.is_output();
        }
        if reads_output {
            self.refresh_outputs()?;
        }
        for (&vr, value) in vrs.iter().zip(values.iter_mut()) {
            let (variable, scalar) = self.lookup(K::BASE, vr)?;
            if let Some(read) = K::read(&variable.value, &self.core.model, scalar.element) {
                *value = read;
            }
        }
        Ok(Status::Ok)
    }

    /// May `variable` be set now (FMI 2.0 section 4.2.4, fmi2Set* conditions)?
    fn check_settable(&self, variable: &Variable<M>, name: &str) -> Result<(), Fault> {
        match variable.causality {
            Causality::Output(_) => refused(format!(
                "{name} is an output: outputs are computed by the FMU and cannot be set"
            )),
            _ if !variable.value.has_setter() => refused(format!("{name} cannot be set")),
            Causality::Input => Ok(()),
            Causality::Parameter => match self.core.state {
                State::Instantiated | State::InitializationMode => Ok(()),
                _ if variable.variability == Variability::Tunable => Ok(()),
                state => refused(format!(
                    "{name} is a fixed parameter: it can be set only before \
                     fmi2ExitInitializationMode, not in state {state}"
                )),
            },
        }
    }

    /// fmi2Set*: every (value reference, value) is checked first; a refused call sets nothing.
    pub(crate) fn set_values<K: BaseKind>(&mut self, vrs: &[u32], values: &[K::C]) -> Outcome {
        for (&vr, &value) in vrs.iter().zip(values) {
            let (variable, scalar) = self.lookup(K::BASE, vr)?;
            self.check_settable(variable, &scalar.name)?;
            if let Err(rule) = K::check(variable, scalar.element, &scalar.name, value) {
                return refused(format!("{} = {value} refused: {rule}", scalar.name));
            }
        }
        for (&vr, &value) in vrs.iter().zip(values) {
            let (variable, scalar) = self.lookup(K::BASE, vr)?;
            K::write(&variable.value, &mut self.core.model, scalar.element, value);
        }
        if !vrs.is_empty() {
            self.core.dirty = true;
        }
        Ok(Status::Ok)
    }

    // ---- stepping --------------------------------------------------------------------------

    /// fmi2DoStep: the time rule, then the step on a copy, committed on success.
    pub(crate) fn do_step(&mut self, point: f64, step: f64) -> Outcome {
        let time = self.core.time;
        let end = check_step(time, self.core.stop_time, point, step).map_err(Fault::Refused)?;
        let mut next = self.core.model.clone();
        if self.core.dirty {
            if let Err(error) = next.update_outputs(time, Phase::Stepping) {
                return Err(Fault::Failed(format!(
                    "computing the outputs at t = {time} before the step failed: {error}"
                )));
            }
        }
        if let Err(error) = next.do_step(point, step) {
            return Err(Fault::Failed(format!(
                "the step from t = {point} with h = {step} failed: {error}"
            )));
        }
        self.core.model = next;
        self.core.time = end;
        self.core.dirty = true;
        Ok(Status::Ok)
    }

    // ---- FMU states ------------------------------------------------------------------------

    /// Position of a handed-out FMU state, found by address only (nothing is dereferenced).
    fn find_fmu_state(&self, handle: *mut c_void) -> Option<usize> {
        self.fmu_states
            .iter()
            .position(|state| std::ptr::eq(&**state as *const Core<M> as *const c_void, handle))
    }

    fn owned_fmu_state(&self, handle: *mut c_void) -> Result<usize, Fault> {
        if handle.is_null() {
            return refused("the FMU state is NULL");
        }
        match self.find_fmu_state(handle) {
            Some(position) => Ok(position),
            None => refused(format!(
                "{handle:p} is not an FMU state of this instance (never handed out by it, or freed)"
            )),
        }
    }

    /// Stores `core` as an FMU state: overwrites `existing` when it is one of ours, else a new
    /// one. A non-NULL `existing` that is not ours is refused.
    fn store_fmu_state(
        &mut self,
        existing: *mut c_void,
        core: Core<M>,
    ) -> Result<*mut c_void, Fault> {
        if existing.is_null() {
            let mut boxed = Box::new(core);
            let handle = &mut *boxed as *mut Core<M> as *mut c_void;
            self.fmu_states.push(boxed);
            return Ok(handle);
        }
        let position = self.owned_fmu_state(existing)?;
        *self.fmu_states[position] = core;
        Ok(existing)
    }

    /// fmi2GetFMUstate.
    pub(crate) fn get_fmu_state(&mut self, existing: *mut c_void) -> Result<*mut c_void, Fault> {
        let handle = self.store_fmu_state(existing, self.core.clone())?;
        self.event(|| {
            format!(
                "fmi2GetFMUstate: state {handle:p} at t = {}",
                self.core.time
            )
        });
        Ok(handle)
    }

    /// fmi2SetFMUstate: the instance becomes the FMU state, its calling-sequence state included.
    pub(crate) fn set_fmu_state(&mut self, handle: *mut c_void) -> Outcome {
        let position = self.owned_fmu_state(handle)?;
        self.core = (*self.fmu_states[position]).clone();
        self.event(|| {
            format!(
                "fmi2SetFMUstate: state {handle:p}, t = {}, state {}",
                self.core.time, self.core.state
            )
        });
        Ok(Status::Ok)
    }

    /// fmi2FreeFMUstate: NULL is ignored (FMI 2.0).
    pub(crate) fn free_fmu_state(&mut self, handle: *mut c_void) -> Outcome {
        if handle.is_null() {
            return Ok(Status::Ok);
        }
        let position = self.owned_fmu_state(handle)?;
        drop(self.fmu_states.swap_remove(position));
        self.event(|| format!("fmi2FreeFMUstate: state {handle:p} freed"));
        Ok(Status::Ok)
    }

    /// The serialized form of a handed-out FMU state.
    pub(crate) fn serialize_fmu_state(&self, handle: *mut c_void) -> Result<Vec<u8>, Fault> {
        let position = self.owned_fmu_state(handle)?;
        let core = &*self.fmu_states[position];
        let payload = match serde_json::to_vec(core) {
            Ok(payload) => payload,
            Err(error) => return refused(format!("the FMU state cannot be serialized: {error}")),
        };
        // JSON writes a non-finite number as `null`, which does not read back: reading the
        // payload back is what proves it holds only finite values.
        match serde_json::from_slice::<Core<M>>(&payload) {
            Ok(back) => self.validate(&back)?,
            Err(error) => {
                return refused(format!(
                    "the FMU state holds a value JSON cannot carry (a NaN or an infinity?): {error}"
                ))
            }
        }
        Ok(fmu_state::encode(
            fmu_state::FMI2,
            fmu_state::FORMAT_VERSION,
            self.guid,
            &payload,
        ))
    }

    /// fmi2DeSerializeFMUstate: a blob of this FMU becomes an FMU state (`existing` overwritten
    /// when it is one of ours). Anything else is refused, and nothing changes.
    pub(crate) fn deserialize_fmu_state(
        &mut self,
        blob: &[u8],
        existing: *mut c_void,
    ) -> Result<*mut c_void, Fault> {
        if !existing.is_null() {
            self.owned_fmu_state(existing)?;
        }
        let payload = match fmu_state::decode(blob, fmu_state::FMI2, self.guid) {
            Ok(payload) => payload,
            Err(message) => return refused(message),
        };
        let core: Core<M> = match serde_json::from_slice(payload) {
            Ok(core) => core,
            Err(error) => {
                return refused(format!("the serialized FMU state does not decode: {error}"))
            }
        };
        self.validate(&core)?;
        let handle = self.store_fmu_state(existing, core)?;
        self.event(|| format!("fmi2DeSerializeFMUstate: state {handle:p}"));
        Ok(handle)
    }

    /// What any FMU state of this FMU satisfies: a state GetFMUstate is allowed in, finite
    /// times, every Real finite, and every settable value within its rule or range.
    fn validate(&self, core: &Core<M>) -> Result<(), Fault> {
        if !Function::GetFMUstate.allowed_in(core.state) {
            return refused(format!(
                "the FMU state is in state {}, where none is taken",
                core.state
            ));
        }
        let times = [("time", core.time), ("startTime", core.start_time)];
        for (name, value) in times
            .into_iter()
            .chain(core.stop_time.map(|stop| ("stopTime", stop)))
        {
            if !value.is_finite() {
                return refused(format!("the FMU state has {name} = {value}"));
            }
        }
        if let Some(broken) = first_violation(M::table(), &core.model) {
            return refused(format!(
                "the FMU state has {} = {}, which {}",
                broken.variable, broken.value, broken.rule
            ));
        }
        for variable in M::table().variables() {
            let Value::Real { access, .. } = &variable.value else {
                continue;
            };
            for element in 0..variable.elements() {
                let value = (access.get)(&core.model, element);
                if !value.is_finite() {
                    return refused(format!(
                        "the FMU state has {} = {value}, which must be finite",
                        variable.element_name(element)
                    ));
                }
            }
        }
        Ok(())
    }
}

/// "fmi2X: illegal call in state Y", with why when it helps.
pub(crate) fn illegal_call_message(function: Function, state: State) -> String {
    let why = match (function, state) {
        (Function::CancelStep, _) => {
            "; fmi2DoStep always completes before it returns, so there is never a step to cancel"
        }
        (_, State::Fatal) => {
            "; a panic made the instance unusable, only fmi2FreeInstance is accepted"
        }
        (_, State::Error) => {
            "; after a failed computation only fmi2Get*, FMU states, fmi2Reset and \
             fmi2FreeInstance are accepted"
        }
        _ => "",
    };
    format!("{function}: illegal call in state {state}{why}")
}
