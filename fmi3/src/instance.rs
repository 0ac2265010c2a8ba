//! One FMI 3.0 instance, in safe Rust: the calling-sequence state of FMI 3.0 around the shared
//! engine of `fmu_runtime` (experiment, lazy outputs, set rules, value rules, the transactional
//! step, FMU states). The C boundary (`ffi`) has already checked pointers and turned arrays into
//! slices.
//!
//! FMI 3.0 has no Error state: any fmi3Error returned in the super state FMU State Setable
//! moves the instance to Terminated (docs/fmi3.md, "Runtime rules"). The messages keep the
//! split of docs/interface.md: a refused call changed nothing, a failed computation kept the
//! last good values; both say that fmi3Reset or fmi3SetFMUState bring the instance back.

use std::ffi::c_void;

use smallvec::SmallVec;

use fmu_runtime::engine::{Core as EngineCore, Mode, SetSinceStep, ValueKind};
use fmu_runtime::fmu_state;
use fmu_runtime::log::Category;
use fmu_runtime::FmuStates;
pub(crate) use fmu_runtime::{refused, Fault};
use model_description::fmi3::Fmi3Reference;
use model_description::{FmuModel, Phase, Variable};

use crate::logger::Logger;
use crate::state::{Function, State};
use crate::status::Status;

pub(crate) type Outcome = Result<Status, Fault>;

/// Everything an FMU state captures (the shared engine's core with the FMI 3.0 state).
type Core<M> = EngineCore<M, State>;

impl Mode for State {
    fn output_phase(self) -> Option<Phase> {
        match self {
            State::InitializationMode => Some(Phase::Initialization),
            State::EventMode | State::StepMode | State::Terminated => Some(Phase::Stepping),
            _ => None,
        }
    }

    fn accepts_fixed_parameters(self) -> bool {
        matches!(self, State::Instantiated | State::InitializationMode)
    }

    fn holds_fmu_state(self) -> bool {
        // FMU State Setable minus the modes these FMUs never enter (no structural parameters,
        // clocks or intermediate updates): a state in one of them can only be forged.
        Function::GetFMUState.allowed_in(self)
            && !matches!(
                self,
                State::ConfigurationMode
                    | State::IntermediateUpdateMode
                    | State::ReconfigurationMode
            )
    }

    const EXIT_INITIALIZATION: &'static str = "fmi3ExitInitializationMode";
}

/// How many value references of one Get or Set call are resolved without an allocation.
const TARGETS_INLINE: usize = 16;

/// The targets of a call's value references, in order; calls of up to [`TARGETS_INLINE`]
/// references (every call of a closed loop) need no allocation.
type Targets<M> = SmallVec<[Target<M>; TARGETS_INLINE]>;

/// What a value reference of a Get or Set names: `time`, or one variable of the table.
#[derive(Clone, Copy)]
enum Target<M: 'static> {
    Time,
    Variable(&'static Variable<M>),
}

impl<M> Target<M> {
    fn elements(&self) -> usize {
        match self {
            Target::Time => 1,
            Target::Variable(variable) => variable.elements(),
        }
    }
}

/// An instance as the master holds it (behind `fmi3Instance`).
#[repr(C)]
pub(crate) struct Instance<M: FmuModel> {
    /// First field, so that the model of a live instance can be checked before anything else is
    /// read (a test process may link several models): [`Self::tag`].
    tag: usize,
    logger: Logger,
    token: &'static str,
    /// fmi3InstantiateCoSimulation's `eventModeUsed`: the master will enter Event Mode.
    event_mode_used: bool,
    core: Core<M>,
    /// Every FMU state handed out and not yet freed.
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
        (M::table() as *const _ as usize) ^ 0x4649_3352_5349_4e53
    }

    pub(crate) fn new(logger: Logger, token: &'static str, event_mode_used: bool) -> Self {
        Instance {
            tag: Self::tag(),
            logger,
            token,
            event_mode_used,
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

    pub(crate) fn logger(&self) -> &Logger {
        &self.logger
    }

    /// Logs the end of the instance, just before it is freed.
    pub(crate) fn retire(&self) {
        self.event(|| "fmi3FreeInstance: instance freed".to_owned());
    }

    fn event(&self, message: impl FnOnce() -> String) {
        if self.logger.enabled(Category::Events) {
            self.logger.emit(Status::Ok, Category::Events, &message());
        }
    }

    /// Runs one call: the state check of the table, then `body`; logs the outcome. Every
    /// fmi3Error moves an instance of the super state FMU State Setable to Terminated.
    pub(crate) fn enter(
        &mut self,
        function: Function,
        body: impl FnOnce(&mut Self) -> Outcome,
    ) -> Status {
        let state = self.core.state;
        let status = if !function.allowed_in(state) {
            let message = illegal_call_message(function, state, self.event_mode_used);
            self.refuse(&message)
        } else {
            match body(self) {
                Ok(status) => status,
                Err(Fault::Refused(message)) => self.refuse(&format!("{function}: {message}")),
                Err(Fault::Failed(message)) => self.fail(
                    &format!("{function}: {}", message.trim_end_matches(['.', ' '])),
                    "the outputs keep their last good values",
                ),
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

    /// A refused call: it changed nothing, so the outputs Terminated keeps are those of the
    /// instance as it is (brought up to date first where they were out of date; a failure
    /// there keeps the last good ones), then [`Instance::fail`].
    fn refuse(&mut self, message: &str) -> Status {
        if self.core.state.is_setable() && self.core.state != State::TerminatedByError {
            let _ = self.core.refresh_outputs();
        }
        self.fail(message, "nothing was changed")
    }

    /// An fmi3Error: logged (always), and the instance Terminated if it was in the super
    /// state FMU State Setable (and not Terminated by an error already, whose own message says
    /// so).
    fn fail(&mut self, message: &str, kept: &str) -> Status {
        let ending = if self.core.state.is_setable() && self.core.state != State::TerminatedByError
        {
            self.core.state = State::TerminatedByError;
            format!(
                ". The instance is now Terminated ({kept}; FMI 3.0 ends a run at every \
                 fmi3Error): fmi3Get*, FMU states, fmi3Reset and fmi3FreeInstance are accepted, \
                 and fmi3Reset or fmi3SetFMUState bring it back."
            )
        } else {
            String::new()
        };
        self.logger.error(&format!("{message}{ending}"));
        Status::Error
    }

    /// Marks the instance Fatal after a panic (only fmi3FreeInstance is accepted afterwards).
    pub(crate) fn poison(&mut self, function: Function, panic_message: &str) {
        self.core.state = State::Fatal;
        self.logger.emit(
            Status::Fatal,
            Category::StatusError,
            &format!(
                "{function}: panic in the FMU: {panic_message}; the instance is unusable, only \
                 fmi3FreeInstance is accepted"
            ),
        );
    }

    // ---- lifecycle -------------------------------------------------------------------------

    /// fmi3EnterInitializationMode: the experiment's times (finite, stop ≥ start), then
    /// Initialization Mode.
    pub(crate) fn enter_initialization_mode(
        &mut self,
        start_time: f64,
        stop_time: Option<f64>,
    ) -> Outcome {
        self.core.set_experiment(start_time, stop_time)?;
        self.core.state = State::InitializationMode;
        self.core.dirty = true;
        self.event(|| match stop_time {
            Some(stop) => {
                format!("fmi3EnterInitializationMode: startTime = {start_time}, stopTime = {stop}")
            }
            None => {
                format!("fmi3EnterInitializationMode: startTime = {start_time}, no stop time")
            }
        });
        Ok(Status::Ok)
    }

    /// fmi3ExitInitializationMode: to Event Mode when the master uses it, else Step Mode.
    pub(crate) fn exit_initialization_mode(&mut self) -> Outcome {
        if let Err(error) = self.core.exit_initialization() {
            return refused(format!("the parameters were refused: {error}"));
        }
        self.core.state = if self.event_mode_used {
            State::EventMode
        } else {
            State::StepMode
        };
        self.core.set_since_step = SetSinceStep::Nothing;
        self.event(|| {
            format!(
                "fmi3ExitInitializationMode: initialized at t = {}, state {}",
                self.core.time, self.core.state
            )
        });
        Ok(Status::Ok)
    }

    /// fmi3EnterEventMode: only for a master that said it uses Event Mode.
    pub(crate) fn enter_event_mode(&mut self) -> Outcome {
        if !self.event_mode_used {
            return refused(
                "the instance was instantiated with eventModeUsed = false, so Event Mode must \
                 not be entered (FMI 3.0, section 4.2); instantiate with eventModeUsed = true \
                 to use the controller's direct feedthrough",
            );
        }
        self.core.state = State::EventMode;
        Ok(Status::Ok)
    }

    /// fmi3EnterStepMode.
    /// fmi3EnterStepMode: what was set in Event Mode was evaluated there, so a Get after it is
    /// accepted in Step Mode.
    pub(crate) fn enter_step_mode(&mut self) -> Outcome {
        self.core.state = State::StepMode;
        self.core.set_since_step = SetSinceStep::Nothing;
        Ok(Status::Ok)
    }

    pub(crate) fn terminate(&mut self) -> Outcome {
        self.core.state = State::Terminated;
        self.event(|| format!("fmi3Terminate: terminated at t = {}", self.core.time));
        Ok(Status::Ok)
    }

    /// Back to a fresh instance (start values, no time); categories, the instantiation
    /// arguments and FMU states are kept.
    pub(crate) fn reset(&mut self) -> Outcome {
        self.core = Core::fresh(State::Instantiated);
        self.event(|| "fmi3Reset: back to the start values, state Instantiated".to_owned());
        Ok(Status::Ok)
    }

    /// fmi3SetDebugLogging: `categories` is `None` for "all" (nCategories = 0).
    pub(crate) fn set_debug_logging(&mut self, on: bool, categories: Option<[bool; 4]>) -> Outcome {
        self.logger.set(on, categories);
        Ok(Status::Ok)
    }

    // ---- values ----------------------------------------------------------------------------

    /// The target of `vr` for a Get or Set of kind `K`, or why it names none.
    fn target<K: ValueKind>(&self, vr: u32, type_name: &str) -> Result<Target<M>, Fault> {
        let table = M::table();
        let id = table.info.model_identifier;
        let a = article(type_name);
        match table.fmi3().lookup(vr) {
            Some(Fmi3Reference::Time) if type_name == "Float64" => Ok(Target::Time),
            Some(Fmi3Reference::Variable(position)) => {
                let variable = &table.variables()[position];
                if variable.base_type() == K::BASE && kind_name(variable) == type_name {
                    Ok(Target::Variable(variable))
                } else {
                    refused(format!(
                        "value reference {vr} is not {a} {type_name} variable of {id} ({} is {} \
                         {})",
                        variable.name,
                        article(kind_name(variable)),
                        kind_name(variable)
                    ))
                }
            }
            Some(Fmi3Reference::Time) => refused(format!(
                "value reference {vr} is not {a} {type_name} variable of {id} (time is a Float64)"
            )),
            None => refused(format!("value reference {vr} is not a variable of {id}")),
        }
    }

    /// Every value reference resolved, and `nValues` equal to the elements they name.
    fn targets<K: ValueKind>(
        &self,
        vrs: &[u32],
        n_values: usize,
        type_name: &str,
    ) -> Result<Targets<M>, Fault> {
        let targets = vrs
            .iter()
            .map(|&vr| self.target::<K>(vr, type_name))
            .collect::<Result<Targets<M>, _>>()?;
        let elements: usize = targets.iter().map(Target::elements).sum();
        if elements != n_values {
            return refused(format!(
                "nValues = {n_values}, but the {} value references name {elements} values \
                 (an array variable counts all its elements)",
                vrs.len()
            ));
        }
        Ok(targets)
    }

    /// fmi3Get{Float64,Int64,Boolean}: every value reference and the count checked before
    /// anything is computed or written.
    pub(crate) fn get_values<K: ValueKind>(
        &mut self,
        vrs: &[u32],
        values: &mut [K::C],
        type_name: &str,
        time_value: impl Fn(f64) -> K::C,
    ) -> Outcome {
        let targets = self.targets::<K>(vrs, values.len(), type_name)?;
        self.check_get_after_set(&targets, type_name)?;
        if targets
            .iter()
            .any(|target| matches!(target, Target::Variable(v) if v.causality.is_output()))
        {
            self.core.refresh_outputs()?;
        }
        let mut slots = values.iter_mut();
        for target in &targets {
            match target {
                Target::Time => {
                    if let Some(slot) = slots.next() {
                        *slot = time_value(self.core.time);
                    }
                }
                Target::Variable(variable) => {
                    for element in 0..variable.elements() {
                        if let (Some(slot), Some(read)) =
                            (slots.next(), self.core.read::<K>(variable, element))
                        {
                            *slot = read;
                        }
                    }
                }
            }
        }
        Ok(Status::Ok)
    }

    /// A Get after a Set in Step Mode is refused where its values could be other than those of
    /// the last communication point: always after a parameter was set, and after inputs were set
    /// when an output read may depend on them directly. Outputs without direct feedthrough (the
    /// plant's) are the state's, whatever the inputs, so reading them is unambiguous, and
    /// masters that read every output after setting the inputs (a container FMU's
    /// initialization) can run the plant.
    fn check_get_after_set(&self, targets: &[Target<M>], type_name: &str) -> Result<(), Fault> {
        if self.core.state != State::StepMode {
            return Ok(());
        }
        let feedthrough = || {
            targets
                .iter()
                .any(|target| matches!(target, Target::Variable(v) if v.causality.feeds_through()))
        };
        let advice = match self.core.set_since_step {
            SetSinceStep::Nothing => return Ok(()),
            SetSinceStep::Inputs if !feedthrough() => return Ok(()),
            SetSinceStep::Inputs if M::table().info.event_mode => {
                "for the direct feedthrough of U on q, qd, I use Event Mode: instantiate with \
                 eventModeUsed = true, fmi3EnterEventMode, set the inputs, get U, \
                 fmi3UpdateDiscreteStates, fmi3EnterStepMode (docs/fmi3.md)"
            }
            SetSinceStep::Inputs | SetSinceStep::Parameters => {
                "read the values before setting, or after the next fmi3DoStep"
            }
        };
        refused(format!(
            "a Get after a Set in Step Mode without fmi3DoStep in between is not allowed \
             (FMI 3.0, section 4.2.1: in Step Mode fmi3Get does not evaluate the model) when the \
             values read could depend on what was set: {advice}; or read {type_name} values \
             before setting"
        ))
    }

    /// fmi3Set{Float64,Int64,Boolean}: every value checked first; a refused call sets nothing.
    pub(crate) fn set_values<K: ValueKind>(
        &mut self,
        vrs: &[u32],
        values: &[K::C],
        type_name: &str,
    ) -> Outcome {
        let targets = self.targets::<K>(vrs, values.len(), type_name)?;
        let mut given = values.iter();
        for target in &targets {
            match target {
                Target::Time => {
                    return refused(
                        "time is the independent variable: it cannot be set (FMI 3.0, section \
                         2.4.7); the time of an instance changes only with fmi3DoStep",
                    )
                }
                Target::Variable(variable) => {
                    for element in 0..variable.elements() {
                        if let Some(&value) = given.next() {
                            self.core.check_set::<K>(variable, element, value, || {
                                variable.element_name(element)
                            })?;
                        }
                    }
                }
            }
        }
        let mut given = values.iter();
        for target in &targets {
            if let Target::Variable(variable) = target {
                for element in 0..variable.elements() {
                    if let Some(&value) = given.next() {
                        self.core.write::<K>(variable, element, value);
                    }
                }
            }
        }
        Ok(Status::Ok)
    }

    // ---- stepping --------------------------------------------------------------------------

    /// fmi3DoStep: the time rule, then the step on a copy, committed on success; returns the
    /// time reached.
    pub(crate) fn do_step(&mut self, point: f64, step: f64) -> Result<f64, Fault> {
        self.core.step(point, step)?;
        Ok(self.core.time)
    }

    /// The instance's time (`lastSuccessfulTime` of a failed step).
    pub(crate) fn time(&self) -> f64 {
        self.core.time
    }

    // ---- FMU states ------------------------------------------------------------------------

    /// fmi3GetFMUState.
    pub(crate) fn get_fmu_state(&mut self, existing: *mut c_void) -> Result<*mut c_void, Fault> {
        // The state holds the outputs of the instance as it is (as a refusal keeps them); a
        // failed computation keeps the last good ones, as Terminated would.
        let _ = self.core.refresh_outputs();
        let handle = self.fmu_states.store(existing, self.core.clone())?;
        self.event(|| {
            format!(
                "fmi3GetFMUState: state {handle:p} at t = {}",
                self.core.time
            )
        });
        Ok(handle)
    }

    /// fmi3SetFMUState: the instance becomes the FMU state, its calling-sequence state included.
    pub(crate) fn set_fmu_state(&mut self, handle: *mut c_void) -> Outcome {
        let core = self.fmu_states.get(handle)?;
        enterable(core.state, self.event_mode_used)?;
        self.core = core;
        self.event(|| {
            format!(
                "fmi3SetFMUState: state {handle:p}, t = {}, state {}",
                self.core.time, self.core.state
            )
        });
        Ok(Status::Ok)
    }

    /// fmi3FreeFMUState: NULL is ignored.
    pub(crate) fn free_fmu_state(&mut self, handle: *mut c_void) -> Outcome {
        self.fmu_states.free(handle)?;
        if !handle.is_null() {
            self.event(|| format!("fmi3FreeFMUState: state {handle:p} freed"));
        }
        Ok(Status::Ok)
    }

    /// The serialized form of a handed-out FMU state.
    pub(crate) fn serialize_fmu_state(&self, handle: *mut c_void) -> Result<Vec<u8>, Fault> {
        self.fmu_states
            .serialize(handle, fmu_state::FMI3, self.token)
    }

    /// fmi3DeserializeFMUState: a blob of this FMU becomes an FMU state (`existing` overwritten
    /// when it is one of ours). Anything else is refused, and nothing changes.
    pub(crate) fn deserialize_fmu_state(
        &mut self,
        blob: &[u8],
        existing: *mut c_void,
    ) -> Result<*mut c_void, Fault> {
        let event_mode_used = self.event_mode_used;
        let handle =
            self.fmu_states
                .deserialize(blob, existing, fmu_state::FMI3, self.token, |core| {
                    enterable(core.state, event_mode_used)
                })?;
        self.event(|| format!("fmi3DeserializeFMUState: state {handle:p}"));
        Ok(handle)
    }
}

/// Refuses an FMU state in Event Mode for an instance that never enters it (the plant, or a
/// controller instantiated with eventModeUsed = false).
fn enterable(state: State, event_mode_used: bool) -> Result<(), Fault> {
    if state == State::EventMode && !event_mode_used {
        return refused(
            "the FMU state is in state EventMode, which this instance never enters (it was \
             instantiated with eventModeUsed = false, or the FMU has no Event Mode): take FMU \
             states from an instance instantiated as this one was"
                .to_owned(),
        );
    }
    Ok(())
}

/// The FMI 3.0 type name of a variable, as its Get/Set functions are named.
fn kind_name<M>(variable: &Variable<M>) -> &'static str {
    match &variable.value {
        model_description::Value::Real { .. } => "Float64",
        model_description::Value::Boolean { .. } => "Boolean",
        model_description::Value::Integer { .. } | model_description::Value::Enumeration { .. } => {
            "Int64"
        }
    }
}

fn article(type_name: &str) -> &'static str {
    if type_name.starts_with(['I', 'U']) {
        "an"
    } else {
        "a"
    }
}

/// "fmi3X: illegal call in state Y", with why when it helps.
pub(crate) fn illegal_call_message(function: Function, state: State, event_mode: bool) -> String {
    let why = match (function, state) {
        (Function::DoStep, State::EventMode) => {
            "; leave Event Mode with fmi3EnterStepMode first".to_owned()
        }
        (Function::EnterStepMode | Function::UpdateDiscreteStates, State::StepMode) => {
            if event_mode {
                "; enter Event Mode with fmi3EnterEventMode first".to_owned()
            } else {
                "; this instance was instantiated with eventModeUsed = false and never enters \
                 Event Mode"
                    .to_owned()
            }
        }
        (_, State::Fatal) => {
            "; a panic made the instance unusable, only fmi3FreeInstance is accepted".to_owned()
        }
        (_, State::TerminatedByError) => {
            "; an fmi3Error terminated the run: fmi3Reset or fmi3SetFMUState bring the instance \
             back"
                .to_owned()
        }
        _ if function.row().allowed == crate::state::States::NONE => {
            "; it belongs to Model Exchange or Scheduled Execution, and this FMU implements \
             Co-Simulation only"
                .to_owned()
        }
        _ => String::new(),
    };
    format!("{function}: illegal call in state {state}{why}")
}
