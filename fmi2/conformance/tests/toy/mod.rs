//! A toy FMU model for the runtime's tests: the first-order system y' = −a·y + u, integrated
//! with `substeps` RK4 steps per communication step.
//!
//! Parameters: `a` (fixed, > 0), `y0` (fixed), `y_max` (fixed, > 0; ExitInitializationMode
//! refuses |y0| > y_max), `k` (tunable, ≥ 0), `offset` (tunable, |offset| < 5), `substeps`
//! (fixed Integer 1..=100), `use_input` (fixed Boolean), `fault` (tunable Integer 0..=5: 1 the
//! next step fails, 2 it panics, 3 computing the outputs fails, 4 it panics, 5
//! ExitInitializationMode panics). Input `u`. Outputs `y` (no feedthrough), `z = k·y + u +
//! offset` (feedthrough), `steps` (Integer), `positive` (Boolean).
#![allow(dead_code)]

use std::sync::atomic::{AtomicIsize, Ordering};

use fmi2::Status;
use fmi2_conformance::{Session, Subject};
use model_description::units::{ONE, PER_SECOND};
use model_description::{
    field, Access,
    Causality::{self, Input, Output, Parameter},
    DefaultExperiment, Dependencies, Dependency, FmuModel, ModelError, ModelInfo,
    OutputDependencies,
    PerElement::Same,
    Phase, Rule,
    Shape::Scalar,
    Standards::Both,
    Value,
    Variability::{Continuous, Discrete, Fixed, Tunable},
    Variable, VariableTable,
};
use serde::{Deserialize, Serialize};

/// Number of `Toy` values alive in the process (creation counted by `Live`, see below).
pub static LIVE_TOYS: AtomicIsize = AtomicIsize::new(0);

/// A field that counts the values holding it, so a test can prove that FreeInstance frees
/// every copy (FMU states included).
#[derive(Debug)]
pub struct Live(());

impl Live {
    fn new() -> Self {
        LIVE_TOYS.fetch_add(1, Ordering::SeqCst);
        Live(())
    }
}

impl Default for Live {
    fn default() -> Self {
        Live::new()
    }
}

impl Clone for Live {
    fn clone(&self) -> Self {
        Live::new()
    }
}

impl Drop for Live {
    fn drop(&mut self) {
        LIVE_TOYS.fetch_sub(1, Ordering::SeqCst);
    }
}

#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Toy {
    pub a: f64,
    pub y0: f64,
    pub y_max: f64,
    pub k: f64,
    pub offset: f64,
    pub substeps: i64,
    pub use_input: bool,
    pub fault: i64,
    pub u: f64,
    /// The state.
    pub y: f64,
    pub steps: i64,
    pub out_y: f64,
    pub out_z: f64,
    pub out_positive: bool,
    #[serde(skip)]
    pub live: Live,
}

impl Default for Toy {
    fn default() -> Self {
        Toy {
            a: 1.0,
            y0: 0.5,
            y_max: 10.0,
            k: 2.0,
            offset: 0.0,
            substeps: 4,
            use_input: true,
            fault: 0,
            u: 0.0,
            y: 0.5,
            steps: 0,
            out_y: 0.0,
            out_z: 0.0,
            out_positive: false,
            live: Live::new(),
        }
    }
}

static TABLE: VariableTable<Toy> = VariableTable::new(
    ModelInfo {
        model_identifier: "toy",
        model_name: "toy",
        description: "y' = -a y + u",
        author: "fmi2 tests",
        version: "0.1.0",
        reference: "a first-order system for the runtime's tests",
        default_experiment: DefaultExperiment {
            start_time: 0.0,
            stop_time: 10.0,
            step_size: 0.01,
        },
        event_mode: false,
        directional_derivatives: false,
        terminals: &[],
    },
    Toy::default,
    &VARIABLES,
);

/// Outputs of the state only.
const STATE: Causality = Output(OutputDependencies {
    stepping: Dependencies::Nothing,
    initial: Dependencies::On(&[Dependency::Whole("y0")]),
});

static VARIABLES: [Variable<Toy>; 13] = [
    Variable {
        name: "a",
        description: "rate",
        shape: Scalar,
        causality: Parameter,
        variability: Fixed,
        value: Value::real(Same(PER_SECOND), Same(Rule::Positive), field!(a)),
        standards: Both,
    },
    Variable {
        name: "y0",
        description: "initial y",
        shape: Scalar,
        causality: Parameter,
        variability: Fixed,
        value: Value::real(Same(ONE), Same(Rule::Finite), field!(y0)),
        standards: Both,
    },
    Variable {
        name: "y_max",
        description: "bound of y0",
        shape: Scalar,
        causality: Parameter,
        variability: Fixed,
        value: Value::real(Same(ONE), Same(Rule::Positive), field!(y_max)),
        standards: Both,
    },
    Variable {
        name: "k",
        description: "gain",
        shape: Scalar,
        causality: Parameter,
        variability: Tunable,
        value: Value::real(Same(ONE), Same(Rule::NonNegative), field!(k)),
        standards: Both,
    },
    Variable {
        name: "offset",
        description: "offset",
        shape: Scalar,
        causality: Parameter,
        variability: Tunable,
        value: Value::real(
            Same(ONE),
            Same(Rule::AbsBelow {
                bound: 5.0,
                bound_text: "5",
                reason: "",
            }),
            field!(offset),
        ),
        standards: Both,
    },
    Variable {
        name: "u",
        description: "input",
        shape: Scalar,
        causality: Input,
        variability: Continuous,
        value: Value::real(Same(ONE), Same(Rule::Finite), field!(u)),
        standards: Both,
    },
    Variable {
        name: "y",
        description: "state",
        shape: Scalar,
        causality: STATE,
        variability: Continuous,
        value: Value::real(Same(ONE), Same(Rule::Finite), Access::read(|m, _| m.out_y)),
        standards: Both,
    },
    Variable {
        name: "z",
        description: "k y + u + offset",
        shape: Scalar,
        causality: Output(OutputDependencies {
            stepping: Dependencies::AllInputs,
            initial: Dependencies::On(&[
                Dependency::Whole("u"),
                Dependency::Whole("y0"),
                Dependency::Whole("k"),
                Dependency::Whole("offset"),
            ]),
        }),
        variability: Continuous,
        value: Value::real(Same(ONE), Same(Rule::Finite), Access::read(|m, _| m.out_z)),
        standards: Both,
    },
    Variable {
        name: "substeps",
        description: "RK4 steps per step",
        shape: Scalar,
        causality: Parameter,
        variability: Fixed,
        value: Value::Integer {
            min: 1,
            max: 100,
            access: field!(substeps),
        },
        standards: Both,
    },
    Variable {
        name: "fault",
        description: "fault to inject",
        shape: Scalar,
        causality: Parameter,
        variability: Tunable,
        value: Value::Integer {
            min: 0,
            max: 5,
            access: field!(fault),
        },
        standards: Both,
    },
    Variable {
        name: "steps",
        description: "steps taken",
        shape: Scalar,
        causality: STATE,
        variability: Discrete,
        value: Value::Integer {
            min: i32::MIN as i64,
            max: i32::MAX as i64,
            access: Access::read(|m, _| m.steps),
        },
        standards: Both,
    },
    Variable {
        name: "use_input",
        description: "apply u",
        shape: Scalar,
        causality: Parameter,
        variability: Fixed,
        value: Value::Boolean {
            access: field!(use_input),
        },
        standards: Both,
    },
    Variable {
        name: "positive",
        description: "y > 0",
        shape: Scalar,
        causality: STATE,
        variability: Discrete,
        value: Value::Boolean {
            access: Access::read(|m, _| m.out_positive),
        },
        standards: Both,
    },
];

impl Toy {
    fn input(&self) -> f64 {
        if self.use_input {
            self.u
        } else {
            0.0
        }
    }

    fn rate(&self, y: f64) -> f64 {
        -self.a * y + self.input()
    }
}

impl FmuModel for Toy {
    fn table() -> &'static VariableTable<Self> {
        &TABLE
    }

    fn exit_initialization(&mut self, _start_time: f64) -> Result<(), ModelError> {
        if self.fault == 5 {
            panic!("toy panic in exit_initialization (fault = 5)");
        }
        if self.y0.abs() > self.y_max {
            return Err(ModelError::new(format!(
                "y0 = {} must satisfy |y0| <= y_max = {}",
                self.y0, self.y_max
            )));
        }
        self.y = self.y0;
        Ok(())
    }

    fn update_outputs(&mut self, _time: f64, phase: Phase) -> Result<(), ModelError> {
        match self.fault {
            3 => return Err(ModelError::new("toy outputs fail at 100% (fault = 3)")),
            4 => panic!("toy panic in update_outputs (fault = 4)"),
            _ => {}
        }
        let y = match phase {
            Phase::Initialization => self.y0,
            Phase::Stepping => self.y,
        };
        self.out_y = y;
        self.out_z = self.k * y + self.input() + self.offset;
        self.out_positive = y > 0.0;
        Ok(())
    }

    fn do_step(&mut self, _time: f64, step: f64) -> Result<(), ModelError> {
        match self.fault {
            1 => {
                return Err(ModelError::new(
                    "toy step fails at 100% of its steps (fault = 1)",
                ))
            }
            2 => panic!("toy panic in do_step (fault = 2)"),
            _ => {}
        }
        let n = self.substeps.max(1);
        let h = step / n as f64;
        let mut y = self.y;
        for _ in 0..n {
            let k1 = self.rate(y);
            let k2 = self.rate(y + 0.5 * h * k1);
            let k3 = self.rate(y + 0.5 * h * k2);
            let k4 = self.rate(y + h * k3);
            y += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
        }
        self.y = y;
        self.steps += 1;
        Ok(())
    }
}

/// The value reference of a toy variable.
pub fn vr(name: &str) -> u32 {
    Toy::table()
        .fmi2()
        .find(name)
        .map(|(_, scalar)| scalar.value_reference)
        .unwrap_or(u32::MAX)
}

fn set_fault(session: &mut Session<'_>, fault: i32) -> Status {
    session.set_integers(&[vr("fault")], &[fault])
}

/// Provoker: the next step fails (fault = 1).
pub fn fail_a_step(session: &mut Session<'_>) -> Result<(), String> {
    if set_fault(session, 1) != Status::Ok {
        return Err("cannot set fault".into());
    }
    match session.step() {
        Status::Error => Ok(()),
        other => Err(format!("the failing step returned {}", other.name())),
    }
}

/// Provoker: the next step panics (fault = 2).
pub fn panic_in_a_step(session: &mut Session<'_>) -> Result<(), String> {
    if set_fault(session, 2) != Status::Ok {
        return Err("cannot set fault".into());
    }
    match session.step() {
        Status::Fatal => Ok(()),
        other => Err(format!("the panicking step returned {}", other.name())),
    }
}

/// The toy as a conformance subject, with both provokers.
pub fn subject(api: fmi2_conformance::Api) -> Subject {
    let mut subject = Subject::from_table(api, fmi2::guid::<Toy>(), Toy::table());
    subject.provoke_failure = Some(fail_a_step);
    subject.provoke_panic = Some(panic_in_a_step);
    subject
}
