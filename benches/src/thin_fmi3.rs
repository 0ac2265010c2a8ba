//! The compiled master of `BENCHMARKS.md` (b) on the FMI 3.0 FMUs: both units over the thin
//! importer of the FMI 3.0 conformance suite ([`fmi3_conformance::thin`]), in the two closed
//! loops of docs/fmi3.md ("The closed loop"), exactly as `system_tests::loop_fmi3::Fmi3Loop`
//! runs them:
//!
//! - [`Exchange::EventMode`] (the controller instantiated with eventModeUsed): at each
//!   communication point read the plant's q, qd, I; fmi3EnterEventMode on the controller (at t0
//!   it is there already); set its inputs; read U; fmi3UpdateDiscreteStates; fmi3EnterStepMode;
//!   set the plant's U; step both. The FMI 2.0 Gauss–Seidel loop, value for value;
//! - [`Exchange::StepMode`] (Step Mode only): step both, then exchange, so that the U held over
//!   [t_k, t_k+1] comes from the measurements of t_k-1 (the FMI 2.0 Jacobi loop). Its first U is
//!   read in Initialization Mode with the plant's initial measurements set.

use std::collections::BTreeMap;
use std::path::Path;

use fmi3_conformance::thin::Instance;
use fmi3_conformance::Subject;
use model_description::VariableTable;
use system_tests::scenario::{assignments, ScalarValue, Scenario};

/// How the controller's output is exchanged.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Exchange {
    /// Through Event Mode at every communication point (Gauss–Seidel).
    EventMode,
    /// In Step Mode only, after both steps (Jacobi).
    StepMode,
}

/// The packaged FMI 3.0 FMU `target/fmu/fmi3/<id>.fmu`, or the one of `dir` (`dir/<id>.fmu`),
/// as a subject: its shipped `binaries/x86_64-linux/<id>.so`, its instantiationToken and the
/// variable table of this workspace's FMU of that identifier.
pub fn fmi3_subject(model_identifier: &str, dir: Option<&Path>) -> Result<Subject, String> {
    match dir {
        Some(dir) => system_tests::packaged_fmi3::subject_of(
            &dir.join(format!("{model_identifier}.fmu")),
            model_identifier,
        ),
        None => system_tests::packaged_fmi3::subject(model_identifier),
    }
}

/// Sets a scenario section on `instance` (in Initialization Mode): the scalars [`assignments`]
/// reads from `entries` through the unit's variable `table` (FMI 2.0 names such as `q0[2]`),
/// gathered per FMI 3.0 variable, which is set whole: an array's other elements keep their
/// start values (the instance is fresh).
pub fn apply_section_fmi3<M>(
    instance: &mut Instance<'_>,
    table: &VariableTable<M>,
    entries: &BTreeMap<String, toml::Value>,
) -> Result<(), String> {
    let subject = instance.subject();
    let mut reals: BTreeMap<u32, Vec<f64>> = BTreeMap::new();
    for assignment in assignments(table, entries)? {
        let name = table.variables()[assignment.variable].name;
        let variable = subject
            .named(name)
            .ok_or_else(|| format!("{}: no variable {name}", subject.model_identifier))?;
        let vr = variable.vr;
        match (assignment.value, variable.elements()) {
            (ScalarValue::Real(x), _) => {
                let values = reals.entry(vr).or_insert_with(|| variable.start.clone());
                let element = assignment.element;
                let slot = values.get_mut(element).ok_or_else(|| {
                    let id = &subject.model_identifier;
                    format!("{id}: {name} has no element {}", element + 1)
                })?;
                *slot = x;
            }
            (ScalarValue::Integer(i), 1) => instance.set_int64(&[vr], &[i])?,
            (ScalarValue::Boolean(b), 1) => instance.set_boolean(&[vr], &[b])?,
            (value, n) => {
                return Err(format!(
                    "{}: {} = {value:?} is an element of an array of {n} Int64 or Boolean \
                     values, which this master does not set",
                    subject.model_identifier, assignment.name
                ))
            }
        }
    }
    for (vr, values) in reals {
        instance.set_float64(&[vr], &values)?;
    }
    Ok(())
}

/// The value reference of variable `name` of `subject`.
fn vr(subject: &Subject, name: &str) -> Result<u32, String> {
    subject
        .named(name)
        .map(|v| v.vr)
        .ok_or_else(|| format!("{} has no {name}", subject.model_identifier))
}

/// Both units initialized, with the value references and buffers of the exchange.
pub struct ThinLoopFmi3<'a> {
    pub plant: Instance<'a>,
    pub controller: Instance<'a>,
    pub exchange: Exchange,
    /// q, qd, I of the plant (outputs) and of the controller (inputs): three arrays each.
    plant_outputs: [u32; 3],
    controller_inputs: [u32; 3],
    controller_u: [u32; 1],
    plant_u: [u32; 1],
    /// The controller is in Event Mode (only at t0, after initialization with Event Mode).
    controller_in_event_mode: bool,
    pub measurements: [f64; 9],
    pub u: [f64; 3],
}

impl<'a> ThinLoopFmi3<'a> {
    /// Instantiates, parameterizes (scenario sections) and initializes both units.
    pub fn new(
        plant: &'a Subject,
        controller: &'a Subject,
        scenario: &Scenario,
        stop_time: f64,
        exchange: Exchange,
    ) -> Result<Self, String> {
        let event_mode = exchange == Exchange::EventMode;
        let names = ["q", "qd", "I"];
        let plant_outputs = [
            vr(plant, names[0])?,
            vr(plant, names[1])?,
            vr(plant, names[2])?,
        ];
        let controller_inputs = [
            vr(controller, names[0])?,
            vr(controller, names[1])?,
            vr(controller, names[2])?,
        ];
        let controller_u = [vr(controller, "U")?];
        let plant_u = [vr(plant, "U")?];
        let mut p = Instance::instantiate(plant, "plant", false)?;
        let mut c = Instance::instantiate(controller, "controller", event_mode)?;
        let (mut measurements, mut u) = ([0.0; 9], [0.0; 3]);
        p.enter_initialization(0.0, Some(stop_time))?;
        apply_section_fmi3(&mut p, plant_fmu::table(), &scenario.plant)?;
        c.enter_initialization(0.0, Some(stop_time))?;
        apply_section_fmi3(&mut c, controller_fmu::table(), &scenario.controller)?;
        if !event_mode {
            // The first U of a Jacobi master: the controller's output at t0 for the plant's
            // initial measurements, read in Initialization Mode.
            p.get_float64(&plant_outputs, &mut measurements)?;
            c.set_float64(&controller_inputs, &measurements)?;
            c.get_float64(&controller_u, &mut u)?;
        }
        p.exit_initialization()?;
        c.exit_initialization()?;
        if !event_mode {
            // The initial exchange of a Jacobi master: read, then set.
            p.get_float64(&plant_outputs, &mut measurements)?;
            c.set_float64(&controller_inputs, &measurements)?;
            p.set_float64(&plant_u, &u)?;
        }
        Ok(ThinLoopFmi3 {
            plant: p,
            controller: c,
            exchange,
            plant_outputs,
            controller_inputs,
            controller_u,
            plant_u,
            controller_in_event_mode: event_mode,
            measurements,
            u,
        })
    }

    /// One communication step from `time`.
    #[inline]
    pub fn step(&mut self, time: f64, h: f64) -> Result<(), String> {
        match self.exchange {
            Exchange::EventMode => {
                self.plant
                    .get_float64(&self.plant_outputs, &mut self.measurements)?;
                if !self.controller_in_event_mode {
                    self.controller.enter_event_mode()?;
                }
                self.controller
                    .set_float64(&self.controller_inputs, &self.measurements)?;
                self.controller
                    .get_float64(&self.controller_u, &mut self.u)?;
                self.controller.update_discrete_states()?;
                self.controller.enter_step_mode()?;
                self.controller_in_event_mode = false;
                self.plant.set_float64(&self.plant_u, &self.u)?;
                self.plant.do_step(time, h)?;
                self.controller.do_step(time, h)
            }
            Exchange::StepMode => {
                // The inputs of this step were set after the previous one (or at t0).
                self.controller.do_step(time, h)?;
                self.plant.do_step(time, h)?;
                // Read both, then set both: U computed from the old measurements.
                self.controller
                    .get_float64(&self.controller_u, &mut self.u)?;
                self.plant
                    .get_float64(&self.plant_outputs, &mut self.measurements)?;
                self.plant.set_float64(&self.plant_u, &self.u)?;
                self.controller
                    .set_float64(&self.controller_inputs, &self.measurements)
            }
        }
    }

    /// `steps` communication steps from t = 0 (t_k = k h); then the final measurement (read
    /// after the last step already in Step Mode).
    pub fn run(&mut self, steps: usize, h: f64) -> Result<(), String> {
        for k in 0..steps {
            self.step(k as f64 * h, h)?;
        }
        match self.exchange {
            Exchange::EventMode => self
                .plant
                .get_float64(&self.plant_outputs, &mut self.measurements),
            Exchange::StepMode => Ok(()),
        }
    }

    /// q as last read.
    pub fn q(&self) -> [f64; 3] {
        [
            self.measurements[0],
            self.measurements[1],
            self.measurements[2],
        ]
    }
}
