//! A toy FMU model for the FMI 3.0 runtime's tests: the first-order system y' = −a·y + u,
//! integrated with `substeps` RK4 (or explicit Euler) steps per communication step, with array
//! variables and Event Mode (its output `z` has direct feedthrough).
//!
//! Parameters: `a` (fixed, > 0), `y0` (fixed), `y_max` (fixed, > 0; ExitInitializationMode
//! refuses |y0| > y_max), `k` (tunable, ≥ 0), `offset` (tunable, |offset| < 5), `w` (tunable
//! array of 3: w[1] in [−10, 10], w[2] finite, w[3] ≥ 0), `mask` (tunable Boolean array of 3),
//! `substeps` (fixed Int64 1..=100), `method` (fixed Enumeration: rk4 = 0, euler = 1),
//! `use_input` (fixed Boolean), `fault` (tunable Int64 0..=5: 1 the next step fails, 2 it
//! panics, 3 computing the outputs fails, 4 it panics, 5 ExitInitializationMode panics). Inputs
//! `u` and `v` (array of 3). Outputs `y` (no feedthrough), `g` (array: g[i] = i·y, no
//! feedthrough), `z = k·y + u + offset + Σ mask[i]·w[i]·v[i]` (feedthrough), `steps` (Int64),
//! `positive` (Boolean).
#![allow(dead_code)]

use std::sync::atomic::{AtomicIsize, Ordering};

use fmi3::Status;
use fmi3_conformance::{Session, Subject};
use model_description::units::{ONE, PER_SECOND};
use model_description::{
    field, Access,
    Causality::{self, Input, Output, Parameter},
    DefaultExperiment, Dependencies, Dependency, EnumerationType, FmuModel, ModelError, ModelInfo,
    OutputDependencies,
    PerElement::{Joints, Same},
    Phase, Rule,
    Shape::{Joints as JOINTS, Scalar},
    Standards::Both,
    Value,
    Variability::{Continuous, Discrete, Fixed, Tunable},
    Variable, VariableTable,
};
use serde::{Deserialize, Serialize};

/// Number of `Toy` values alive in the process (creation counted by `Live`, see below).
pub static LIVE_TOYS: AtomicIsize = AtomicIsize::new(0);

/// A field that counts the values holding it, so a test can prove that fmi3FreeInstance frees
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
    pub w: [f64; 3],
    pub mask: [bool; 3],
    pub substeps: i64,
    pub method: i64,
    pub use_input: bool,
    pub fault: i64,
    pub u: f64,
    pub v: [f64; 3],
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
            w: [0.5, -0.25, 1.0],
            mask: [true, true, false],
            substeps: 4,
            method: 0,
            use_input: true,
            fault: 0,
            u: 0.0,
            v: [0.0; 3],
            y: 0.5,
            steps: 0,
            out_y: 0.0,
            out_z: 0.0,
            out_positive: false,
            live: Live::new(),
        }
    }
}

static METHOD: EnumerationType = EnumerationType {
    name: "Method",
    description: "the integrator of a step",
    items: &[
        ("rk4", 0, "classical Runge-Kutta"),
        ("euler", 1, "explicit Euler"),
    ],
};

static TABLE: VariableTable<Toy> = VariableTable::new(
    ModelInfo {
        model_identifier: "toy3",
        model_name: "toy3",
        description: "y' = -a y + u",
        author: "fmi3 tests",
        version: "0.1.0",
        reference: "a first-order system for the runtime's tests",
        default_experiment: DefaultExperiment {
            start_time: 0.0,
            stop_time: 10.0,
            step_size: 0.01,
        },
        event_mode: true,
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

static VARIABLES: [Variable<Toy>; 18] = [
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
        name: "w",
        description: "weights of v",
        shape: JOINTS,
        causality: Parameter,
        variability: Tunable,
        value: Value::real(
            Same(ONE),
            Joints([
                Rule::Within {
                    min: -10.0,
                    max: 10.0,
                },
                Rule::Finite,
                Rule::NonNegative,
            ]),
            field!(w[i]),
        ),
        standards: Both,
    },
    Variable {
        name: "mask",
        description: "which elements of v enter z",
        shape: JOINTS,
        causality: Parameter,
        variability: Tunable,
        value: Value::Boolean {
            access: field!(mask[i]),
        },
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
        name: "v",
        description: "input array",
        shape: JOINTS,
        causality: Input,
        variability: Continuous,
        value: Value::real(Same(ONE), Same(Rule::Finite), field!(v[i])),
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
        name: "g",
        description: "i y",
        shape: JOINTS,
        causality: STATE,
        variability: Continuous,
        value: Value::real(
            Same(ONE),
            Same(Rule::Finite),
            Access::read(|m, i| (i + 1) as f64 * m.out_y),
        ),
        standards: Both,
    },
    Variable {
        name: "z",
        description: "k y + u + offset + sum(mask w v)",
        shape: Scalar,
        causality: Output(OutputDependencies {
            stepping: Dependencies::AllInputs,
            initial: Dependencies::On(&[
                Dependency::Whole("u"),
                Dependency::Whole("v"),
                Dependency::Whole("y0"),
                Dependency::Whole("k"),
                Dependency::Whole("offset"),
                Dependency::Whole("w"),
                Dependency::Whole("mask"),
            ]),
        }),
        variability: Continuous,
        value: Value::real(Same(ONE), Same(Rule::Finite), Access::read(|m, _| m.out_z)),
        standards: Both,
    },
    Variable {
        name: "substeps",
        description: "integrator steps per step",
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
        name: "method",
        description: "the integrator",
        shape: Scalar,
        causality: Parameter,
        variability: Fixed,
        value: Value::Enumeration {
            declared_type: &METHOD,
            access: field!(method),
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
            min: i64::MIN,
            max: i64::MAX,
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

    /// Σ mask[i]·w[i]·v[i].
    pub fn weighted(&self) -> f64 {
        (0..3)
            .filter(|&i| self.mask[i])
            .map(|i| self.w[i] * self.v[i])
            .sum()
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
            3 => return Err(ModelError::new("toy outputs fail at 100% (fault = 3) #3#")),
            4 => panic!("toy panic in update_outputs (fault = 4)"),
            _ => {}
        }
        let y = match phase {
            Phase::Initialization => self.y0,
            Phase::Stepping => self.y,
        };
        self.out_y = y;
        self.out_z = self.k * y + self.input() + self.offset + self.weighted();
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
            y += if self.method == 1 {
                h * self.rate(y)
            } else {
                let k1 = self.rate(y);
                let k2 = self.rate(y + 0.5 * h * k1);
                let k3 = self.rate(y + 0.5 * h * k2);
                let k4 = self.rate(y + h * k3);
                h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
            };
        }
        // A model's part: a step whose result is not finite (a huge h) fails.
        if !y.is_finite() {
            return Err(ModelError::new(format!(
                "the step by h = {step} gives y = {y}: choose a smaller step"
            )));
        }
        self.y = y;
        self.steps += 1;
        Ok(())
    }
}

/// The FMI 3.0 value reference of a toy variable.
pub fn vr(name: &str) -> u32 {
    Toy::table()
        .find(name)
        .map(|(position, _)| Toy::table().fmi3().value_reference(position))
        .unwrap_or(u32::MAX)
}

fn set_fault(session: &mut Session<'_>, fault: i64) -> Status {
    session.set_int64(&[vr("fault")], &[fault])
}

/// Provoker: the next step fails (fault = 1).
pub fn fail_a_step(session: &mut Session<'_>) -> Result<(), String> {
    if set_fault(session, 1) != Status::Ok {
        return Err(format!("cannot set fault; log:\n{}", session.log.dump()));
    }
    match session.step() {
        Status::Error => Ok(()),
        other => Err(format!("the failing step returned {}", other.name())),
    }
}

/// Provoker: the next step panics (fault = 2).
pub fn panic_in_a_step(session: &mut Session<'_>) -> Result<(), String> {
    if set_fault(session, 2) != Status::Ok {
        return Err(format!("cannot set fault; log:\n{}", session.log.dump()));
    }
    match session.step() {
        Status::Fatal => Ok(()),
        other => Err(format!("the panicking step returned {}", other.name())),
    }
}

/// The toy as a conformance subject, with both provokers.
pub fn subject(api: fmi3_conformance::Api) -> Subject {
    let mut subject = Subject::from_table(api, fmi3::instantiation_token::<Toy>(), Toy::table());
    subject.provoke_failure = Some(fail_a_step);
    subject.provoke_panic = Some(panic_in_a_step);
    subject
}
