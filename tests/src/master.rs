//! A compiled FMI master over the packaged FMUs (`target/fmu/*.fmu`), built on the `fmi` crate's
//! importer: what is tested is what users get. It runs the closed loop of docs/interface.md "The
//! closed loop" (Gauss–Seidel, controller first) or, as an option, the Jacobi ordering of
//! masters that exchange values after stepping both units (U then reaches the plant one step
//! late).

use std::path::{Path, PathBuf};

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};
use fmi::fmi2::schema::ScalarVariableElement;
use fmi::traits::FmiImport;

use crate::scenario::{assignments, Assignment, ScalarValue, Scenario};

/// Where `cargo fmu` writes the FMUs.
pub fn fmu_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../target/fmu")
}

/// The path of a packaged FMU, or an error saying to run `cargo fmu`.
pub fn fmu_path(model_identifier: &str) -> Result<PathBuf, String> {
    let path = fmu_dir().join(format!("{model_identifier}.fmu"));
    if path.exists() {
        Ok(path)
    } else {
        Err(format!(
            "{} does not exist: run `cargo fmu` first",
            path.display()
        ))
    }
}

/// How values are exchanged at each communication point.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Ordering {
    /// Read the plant, set the controller, read U, set the plant, then step both (docs/interface.md).
    GaussSeidel,
    /// Step both, then exchange: the plant receives U(t_k − h) over [t_k, t_k + h].
    Jacobi,
}

/// One loaded FMU.
pub struct Unit {
    pub import: Fmi2Import,
}

impl Unit {
    pub fn load(model_identifier: &str) -> Result<Self, String> {
        let path = fmu_path(model_identifier)?;
        let import: Fmi2Import = fmi::import::from_path(&path)
            .map_err(|e| format!("cannot load {}: {e}", path.display()))?;
        Ok(Unit { import })
    }

    /// Value references of Real variables by name.
    pub fn real_references(&self, names: &[String]) -> Result<Vec<u32>, String> {
        names
            .iter()
            .map(|name| {
                let variable = self
                    .import
                    .model_description()
                    .model_variable_by_name(name)
                    .map_err(|e| format!("{name}: {e}"))?;
                match variable.elem {
                    ScalarVariableElement::Real(_) => Ok(variable.value_reference),
                    _ => Err(format!("{name} is not a Real")),
                }
            })
            .collect()
    }

    /// Instantiated with loggingOn = false: the FMUs then log only what they refuse or fail
    /// (always logged), not every call (which would cost more than the model itself).
    pub fn instantiate(&self, name: &str) -> Result<InstanceCS, String> {
        self.import
            .instantiate_cs(name, false, false)
            .map_err(|e| format!("fmi2Instantiate({name}): {e}"))
    }

    /// Sets a scenario section's parameters ([`crate::scenario::assignments`]) on `instance`,
    /// each by the value reference the packaged description gives its name.
    pub fn apply(
        &self,
        instance: &mut InstanceCS,
        assignments: &[Assignment],
    ) -> Result<(), String> {
        for assignment in assignments {
            let name = &assignment.name;
            let variable = self
                .import
                .model_description()
                .model_variable_by_name(name)
                .map_err(|e| format!("{name}: {e}"))?;
            let vr = [variable.value_reference];
            let status = match (&variable.elem, assignment.value) {
                (ScalarVariableElement::Real(_), ScalarValue::Real(x)) => {
                    instance.set_real(&vr, &[x])
                }
                (ScalarVariableElement::Integer(_), ScalarValue::Integer(i)) => {
                    let value = i32::try_from(i).map_err(|e| format!("{name}: {e}"))?;
                    instance.set_integer(&vr, &[value])
                }
                (ScalarVariableElement::Boolean(_), ScalarValue::Boolean(b)) => {
                    instance.set_boolean(&vr, &[i32::from(b)])
                }
                (_, value) => {
                    return Err(format!(
                        "{name}: the packaged description disagrees with the table on the type of \
                         {value:?}"
                    ))
                }
            };
            status.map_err(|e| format!("setting {name}: {e}"))?;
        }
        Ok(())
    }
}

/// The names of a per-joint variable: `q[1] q[2] q[3]`.
pub fn per_joint(base: &str) -> Vec<String> {
    (1..=3).map(|i| format!("{base}[{i}]")).collect()
}

/// The plant outputs the controller measures, in the order of the controller's inputs:
/// q, q̇, I per joint.
pub fn measured() -> Vec<String> {
    ["q", "qd", "I"].iter().flat_map(|b| per_joint(b)).collect()
}

/// The result of a co-simulation: q at every recorded point, U held over the following step.
#[derive(Clone, Debug, Default)]
pub struct Trajectory {
    pub time: Vec<f64>,
    pub q: Vec<[f64; 3]>,
    pub u_sat: Vec<[f64; 3]>,
    pub failure: Option<String>,
}

/// Both units instantiated, parameterized and initialized, ready to step.
pub struct ClosedLoop {
    pub plant: InstanceCS,
    pub controller: InstanceCS,
    plant_outputs: Vec<u32>,
    controller_inputs: Vec<u32>,
    controller_u: Vec<u32>,
    plant_u: Vec<u32>,
    measurements: [f64; 9],
    u: [f64; 3],
}

impl ClosedLoop {
    pub fn new(
        plant: &Unit,
        controller: &Unit,
        scenario: &Scenario,
        stop_time: f64,
    ) -> Result<Self, String> {
        let mut p = plant.instantiate("plant")?;
        let mut c = controller.instantiate("controller")?;
        let measured = measured();
        let plant_assignments = assignments(plant_fmu::table(), &scenario.plant)?;
        let controller_assignments = assignments(controller_fmu::table(), &scenario.controller)?;
        for (unit, instance, entries) in [
            (plant, &mut p, &plant_assignments),
            (controller, &mut c, &controller_assignments),
        ] {
            instance
                .setup_experiment(None, 0.0, Some(stop_time))
                .map_err(|e| format!("fmi2SetupExperiment: {e}"))?;
            instance
                .enter_initialization_mode()
                .map_err(|e| format!("fmi2EnterInitializationMode: {e}"))?;
            unit.apply(instance, entries)?;
            instance
                .exit_initialization_mode()
                .map_err(|e| format!("fmi2ExitInitializationMode: {e}"))?;
        }
        Ok(ClosedLoop {
            plant: p,
            controller: c,
            plant_outputs: plant.real_references(&measured)?,
            controller_inputs: controller.real_references(&measured)?,
            controller_u: controller.real_references(&per_joint("U"))?,
            plant_u: plant.real_references(&per_joint("U"))?,
            measurements: [0.0; 9],
            u: [0.0; 3],
        })
    }

    /// Plant outputs to controller inputs.
    pub fn measure(&mut self) -> Result<(), String> {
        self.plant
            .get_real(&self.plant_outputs, &mut self.measurements)
            .map_err(|e| format!("plant fmi2GetReal: {e}"))?;
        self.controller
            .set_real(&self.controller_inputs, &self.measurements)
            .map_err(|e| format!("controller fmi2SetReal: {e}"))?;
        Ok(())
    }

    /// Controller U to plant U.
    pub fn actuate(&mut self) -> Result<(), String> {
        self.controller
            .get_real(&self.controller_u, &mut self.u)
            .map_err(|e| format!("controller fmi2GetReal(U): {e}"))?;
        self.plant
            .set_real(&self.plant_u, &self.u)
            .map_err(|e| format!("plant fmi2SetReal(U): {e}"))?;
        Ok(())
    }

    pub fn step_both(&mut self, time: f64, h: f64) -> Result<(), String> {
        self.controller
            .do_step(time, h, true)
            .map_err(|e| format!("controller fmi2DoStep at t = {time}: {e}"))?;
        self.plant
            .do_step(time, h, true)
            .map_err(|e| format!("plant fmi2DoStep at t = {time}: {e}"))?;
        Ok(())
    }

    /// q and the U that is (or will be) held over the next step.
    pub fn latest(&self) -> ([f64; 3], [f64; 3]) {
        (
            [
                self.measurements[0],
                self.measurements[1],
                self.measurements[2],
            ],
            self.u,
        )
    }
}

/// Runs a scenario through both FMUs at communication step `h`, recording every
/// `record_every` steps.
pub fn run_cosimulation(
    plant: &Unit,
    controller: &Unit,
    scenario: &Scenario,
    h: f64,
    ordering: Ordering,
    record_every: usize,
) -> Trajectory {
    let mut trajectory = Trajectory::default();
    let mut run = || -> Result<(), String> {
        let mut lp = ClosedLoop::new(plant, controller, scenario, scenario.stop_time)?;
        let steps = (scenario.stop_time / h).round() as usize;
        if ordering == Ordering::Jacobi {
            // Initial exchange at t0, as a Jacobi master does before its first step.
            lp.measure()?;
            lp.actuate()?;
        }
        for k in 0..steps {
            let time = k as f64 * h;
            if ordering == Ordering::GaussSeidel {
                lp.measure()?;
                lp.actuate()?;
            }
            if k % record_every.max(1) == 0 {
                let (q, u) = lp.latest();
                trajectory.time.push(time);
                trajectory.q.push(q);
                trajectory.u_sat.push(u);
            }
            lp.step_both(time, h)?;
            if ordering == Ordering::Jacobi {
                // Read both, then set both: U computed from the old measurements.
                lp.controller
                    .get_real(&lp.controller_u, &mut lp.u)
                    .map_err(|e| format!("controller fmi2GetReal(U): {e}"))?;
                lp.plant
                    .get_real(&lp.plant_outputs, &mut lp.measurements)
                    .map_err(|e| format!("plant fmi2GetReal: {e}"))?;
                lp.plant
                    .set_real(&lp.plant_u, &lp.u)
                    .map_err(|e| format!("plant fmi2SetReal(U): {e}"))?;
                lp.controller
                    .set_real(&lp.controller_inputs, &lp.measurements)
                    .map_err(|e| format!("controller fmi2SetReal: {e}"))?;
            }
        }
        // The end point: outputs only.
        if ordering == Ordering::GaussSeidel {
            lp.measure()?;
            lp.actuate()?;
        }
        let (q, u) = lp.latest();
        trajectory.time.push(steps as f64 * h);
        trajectory.q.push(q);
        trajectory.u_sat.push(u);
        Ok(())
    };
    if let Err(message) = run() {
        trajectory.failure = Some(message);
    }
    trajectory
}
