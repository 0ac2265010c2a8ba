//! One FMU instance, in safe Rust: lifecycle, time bookkeeping, set rules by causality,
//! variability and state, value rules, lazy outputs behind a dirty flag, transactional steps and
//! FMU states. The C boundary (`ffi`) has already checked pointers and turned arrays into slices.
//!
//! Two kinds of fmi2Error (docs/interface.md, "Runtime rules"): a [`Fault::Refused`] call
//! changes nothing; a [`Fault::Failed`] computation leaves the committed values as they were and
//! puts the instance in the Error state.

use std::ffi::{c_void, CString};

use fmu_runtime::engine::{Core as EngineCore, Mode, ValueKind};

use crate::values::Real;
use fmu_runtime::fmu_state;
use fmu_runtime::log::Category;
use fmu_runtime::FmuStates;
pub(crate) use fmu_runtime::{refused, Fault};
use model_description::fmi2::Fmi2Scalar;
use model_description::{BaseType, FmuModel, Phase, Variable};

use crate::logger::Logger;
use crate::state::{Function, State};
use crate::status::Status;

pub(crate) type Outcome = Result<Status, Fault>;

/// Everything an FMU state captures (the shared engine's core with the FMI 2.0 state).
type Core<M> = EngineCore<M, State>;

impl Mode for State {
    fn output_phase(self) -> Option<Phase> {
        match self {
            State::InitializationMode => Some(Phase::Initialization),
            State::StepComplete | State::Terminated => Some(Phase::Stepping),
            _ => None,
        }
    }

    fn accepts_fixed_parameters(self) -> bool {
        matches!(self, State::Instantiated | State::InitializationMode)
    }

    fn holds_fmu_state(self) -> bool {
        Function::GetFMUstate.allowed_in(self)
    }

    const EXIT_INITIALIZATION: &'static str = "fmi2ExitInitializationMode";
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
    fmu_states: FmuStates<M, State>,
}

impl<M: FmuModel> fmu_runtime::entry::Entry for Instance<M> {
    type Function = Function;
    type Status = Status;
    const NO_INSTANCE: Status = Status::Error;
    const FATAL: Status = Status::Fatal;

    fn expected_tag() -> usize {
        Self::tag()
    }

    unsafe fn tag_at(this: *const Self) -> usize {
        // SAFETY: forwarded from the caller.
        unsafe { Self::read_tag(this) }
    }

    fn enter(&mut self, function: Function, body: impl FnOnce(&mut Self) -> Outcome) -> Status {
        Instance::enter(self, function, body)
    }

    fn poison(&mut self, function: Function, panic_message: &str) {
        Instance::poison(self, function, panic_message);
    }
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
            core: Core::fresh(State::Instantiated),
            fmu_states: FmuStates::default(),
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
        self.core.set_experiment(start_time, stop_time)?;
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
        if let Err(error) = self.core.exit_initialization() {
            return refused(format!(
                "the parameters were refused, the instance stays in InitializationMode: {error}"
            ));
        }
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
        self.core = Core::fresh(State::Instantiated);
        self.event(|| "fmi2Reset: back to the start values, state Instantiated".to_owned());
        Ok(Status::Ok)
    }

    /// fmi2SetDebugLogging: `categories` is `None` for "all" (nCategories = 0).
    pub(crate) fn set_debug_logging(&mut self, on: bool, categories: Option<[bool; 4]>) -> Outcome {
        self.logger.set(on, categories);
        Ok(Status::Ok)
    }

    // ---- values ----------------------------------------------------------------------------

    /// The variable, its element and its FMI 2.0 scalar behind value reference `vr`.
    #[inline]
    fn lookup(
        &self,
        base: BaseType,
        vr: u32,
    ) -> Result<(&'static Variable<M>, &'static Fmi2Scalar), Fault> {
        let table = M::table();
        match table.fmi2().lookup(base, vr) {
            Some(scalar) => Ok((&table.variables()[scalar.variable], scalar)),
            None => Err(unknown_reference(base, vr, table.info.model_identifier)),
        }
    }

    /// fmi2Get*: every value reference is checked before anything is computed or written.
    pub(crate) fn get_values<K: ValueKind>(&mut self, vrs: &[u32], values: &mut [K::C]) -> Outcome {
        let mut reads_output = false;
        for &vr in vrs {
            reads_output |= self.lookup(K::BASE, vr)?.0.causality.is_output();
        }
        if reads_output {
            self.core.refresh_outputs()?;
        }
        for (&vr, value) in vrs.iter().zip(values.iter_mut()) {
            let (variable, scalar) = self.lookup(K::BASE, vr)?;
            if let Some(read) = self.core.read::<K>(variable, scalar.element) {
                *value = read;
            }
        }
        Ok(Status::Ok)
    }

    /// fmi2GetReal through the table's Real slots (one record per value reference); an unknown
    /// value reference goes to [`Instance::get_values`], which words the refusal. The same reads
    /// as `get_values::<Real>`.
    pub(crate) fn get_reals(&mut self, vrs: &[u32], values: &mut [f64]) -> Outcome {
        let slots = M::table().fmi2_reals();
        let mut reads_output = false;
        for &vr in vrs {
            match slots.get(vr as usize) {
                Some(slot) => reads_output |= slot.causality.is_output(),
                None => return self.get_values::<Real>(vrs, values),
            }
        }
        if reads_output {
            self.core.refresh_outputs()?;
        }
        for (&vr, value) in vrs.iter().zip(values.iter_mut()) {
            if let Some(slot) = slots.get(vr as usize) {
                *value = (slot.get)(&self.core.model, slot.element);
            }
        }
        Ok(Status::Ok)
    }

    /// fmi2SetReal through the table's Real slots: every value accepted first (the slot's
    /// settable rule and element rule, as [`EngineCore::check_set`] decides), then written. A
    /// call with anything refused goes to [`Instance::set_values`], which refuses it with its
    /// words and sets nothing.
    pub(crate) fn set_reals(&mut self, vrs: &[u32], values: &[f64]) -> Outcome {
        let slots = M::table().fmi2_reals();
        let fixed_parameters_accepted = self.core.state.accepts_fixed_parameters();
        let accepted = vrs.iter().zip(values).all(|(&vr, &value)| {
            slots
                .get(vr as usize)
                .is_some_and(|slot| slot.accepts(value, fixed_parameters_accepted))
        });
        if !accepted {
            return self.set_values::<Real>(vrs, values);
        }
        for (&vr, &value) in vrs.iter().zip(values) {
            if let Some(slot) = slots.get(vr as usize) {
                if let Some(set) = slot.set {
                    self.core
                        .write_with(set, slot.element, value, slot.causality);
                }
            }
        }
        Ok(Status::Ok)
    }

    /// fmi2Set*: every (value reference, value) is checked first; a refused call sets nothing.
    pub(crate) fn set_values<K: ValueKind>(&mut self, vrs: &[u32], values: &[K::C]) -> Outcome {
        for (&vr, &value) in vrs.iter().zip(values) {
            let (variable, scalar) = self.lookup(K::BASE, vr)?;
            self.core
                .check_set::<K>(variable, scalar.element, value, || scalar.name.clone())?;
        }
        for (&vr, &value) in vrs.iter().zip(values) {
            let (variable, scalar) = self.lookup(K::BASE, vr)?;
            self.core.write::<K>(variable, scalar.element, value);
        }
        Ok(Status::Ok)
    }

    // ---- stepping --------------------------------------------------------------------------

    /// fmi2DoStep: the time rule, then the step on a copy, committed on success.
    pub(crate) fn do_step(&mut self, point: f64, step: f64) -> Outcome {
        self.core.step(point, step)?;
        Ok(Status::Ok)
    }

    // ---- FMU states ------------------------------------------------------------------------

    /// fmi2GetFMUstate.
    pub(crate) fn get_fmu_state(&mut self, existing: *mut c_void) -> Result<*mut c_void, Fault> {
        let handle = self.fmu_states.store(existing, self.core.clone())?;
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
        self.core = self.fmu_states.get(handle)?;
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
        self.fmu_states.free(handle)?;
        if !handle.is_null() {
            self.event(|| format!("fmi2FreeFMUstate: state {handle:p} freed"));
        }
        Ok(Status::Ok)
    }

    /// The serialized form of a handed-out FMU state.
    pub(crate) fn serialize_fmu_state(&self, handle: *mut c_void) -> Result<Vec<u8>, Fault> {
        self.fmu_states
            .serialize(handle, fmu_state::FMI2, self.guid)
    }

    /// fmi2DeSerializeFMUstate: a blob of this FMU becomes an FMU state (`existing` overwritten
    /// when it is one of ours). Anything else is refused, and nothing changes.
    pub(crate) fn deserialize_fmu_state(
        &mut self,
        blob: &[u8],
        existing: *mut c_void,
    ) -> Result<*mut c_void, Fault> {
        let handle =
            self.fmu_states
                .deserialize(blob, existing, fmu_state::FMI2, self.guid, |_| Ok(()))?;
        self.event(|| format!("fmi2DeSerializeFMUstate: state {handle:p}"));
        Ok(handle)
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

/// The refusal of a value reference that names no variable of `base`.
#[cold]
fn unknown_reference(base: BaseType, vr: u32, model_identifier: &str) -> Fault {
    Fault::Refused(format!(
        "value reference {vr} is not a{} {base:?} variable of {model_identifier}",
        if base == BaseType::Integer { "n" } else { "" },
    ))
}
