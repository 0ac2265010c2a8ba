//! The parameter and initial-state rules of docs/interface.md, "Bad input" (m2, m3, L2, R, La,
//! Ke, KN > 0; m1, L1, g ≥ 0; abs(q0[2]) < π/2 − 1e-6; rtol in [1e-14, 1e-2]; atol,
//! max_substep > 0), as the plant's table and ExitInitializationMode apply them: reported with
//! the FMU name, the value and the rule.

use model_description::{FmuModel, ModelError, ParameterError};
use plant_fmu::PlantFmu;
use plant_model::{IntegratorSettings, PlantParams, PlantState, Vec3};

/// What ExitInitializationMode says of these parameters.
fn validate(p: &PlantParams) -> Result<(), ParameterError> {
    exit_with(PlantFmu {
        params: *p,
        ..PlantFmu::default()
    })
}

/// What ExitInitializationMode says of this initial state.
fn validate_initial_state(x0: &PlantState) -> Result<(), ParameterError> {
    exit_with(PlantFmu {
        initial: *x0,
        ..PlantFmu::default()
    })
}

fn exit_with(mut fmu: PlantFmu) -> Result<(), ParameterError> {
    match fmu.exit_initialization(0.0) {
        Ok(()) => Ok(()),
        Err(ModelError::Parameter(error)) => Err(error),
        Err(other) => panic!("a parameter rule gave a non-parameter error: {other}"),
    }
}

fn expect_error(p: &PlantParams, name: &str, value: f64, rule_part: &str) {
    let Err(error) = validate(p) else {
        panic!("{name} = {value} accepted");
    };
    assert_eq!(error.variable, name);
    assert!(
        error.value.to_bits() == value.to_bits(),
        "{name}: reported value {}, set {value}",
        error.value
    );
    assert!(
        error.rule.contains(rule_part),
        "{name}: rule {:?}",
        error.rule
    );
    let message = error.to_string();
    assert!(
        message.contains(name)
            && message.contains(&format!("{value}"))
            && message.contains(&error.rule),
        "message {message:?} must name variable, value and rule"
    );
}

#[test]
fn defaults_are_the_paper_values_and_valid() {
    let p = PlantParams::default();
    assert_eq!(validate(&p), Ok(()));
    assert_eq!(
        (p.m1, p.m2, p.m3, p.l1, p.l2, p.g),
        (2.0, 1.0, 0.2, 0.35, 0.32, 9.81)
    );
    assert_eq!(p.r, Vec3::repeat(1.6));
    assert_eq!(p.la, Vec3::repeat(0.0048));
    assert_eq!(p.ke, Vec3::repeat(0.19));
    assert_eq!(p.kn, Vec3::repeat(30.0));
    assert!(p.enable_dr && p.enable_da && p.enable_f);
}

#[test]
fn positive_parameters_reject_zero_negative_and_non_finite() {
    let base = PlantParams::default();
    type Setter = fn(&mut PlantParams, f64);
    let scalars: [(&str, Setter); 3] = [
        ("m2", |p, v| p.m2 = v),
        ("m3", |p, v| p.m3 = v),
        ("L2", |p, v| p.l2 = v),
    ];
    for (name, set) in scalars {
        for value in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            let mut p = base;
            set(&mut p, value);
            expect_error(&p, name, value, "> 0");
        }
    }
    type FieldAccess = fn(&mut PlantParams) -> &mut Vec3;
    let vectors: [(&str, FieldAccess); 4] = [
        ("R", |p| &mut p.r),
        ("La", |p| &mut p.la),
        ("Ke", |p| &mut p.ke),
        ("KN", |p| &mut p.kn),
    ];
    for (prefix, field) in vectors {
        for joint in 0..3 {
            for value in [0.0, -0.5, f64::NAN] {
                let mut p = base;
                field(&mut p)[joint] = value;
                expect_error(&p, &format!("{prefix}[{}]", joint + 1), value, "> 0");
            }
        }
    }
}

#[test]
fn non_negative_parameters_accept_zero_and_reject_negative() {
    let base = PlantParams::default();
    type Setter = fn(&mut PlantParams, f64);
    let scalars: [(&str, Setter); 3] = [
        ("m1", |p, v| p.m1 = v),
        ("L1", |p, v| p.l1 = v),
        ("g", |p, v| p.g = v),
    ];
    for (name, set) in scalars {
        let mut p = base;
        set(&mut p, 0.0);
        assert_eq!(validate(&p), Ok(()), "{name} = 0 must be accepted");
        set(&mut p, -0.1);
        expect_error(&p, name, -0.1, ">= 0");
        set(&mut p, f64::NEG_INFINITY);
        expect_error(&p, name, f64::NEG_INFINITY, ">= 0");
    }
}

#[test]
fn integrator_settings_have_rules() {
    let base = PlantParams::default();
    let cases: [(&str, IntegratorSettings, f64); 5] = [
        (
            "rtol",
            IntegratorSettings {
                rtol: 0.0,
                ..base.integrator
            },
            0.0,
        ),
        (
            "rtol",
            IntegratorSettings {
                rtol: 1e-16,
                ..base.integrator
            },
            1e-16,
        ),
        (
            "rtol",
            IntegratorSettings {
                rtol: 0.5,
                ..base.integrator
            },
            0.5,
        ),
        (
            "atol",
            IntegratorSettings {
                atol: -1e-9,
                ..base.integrator
            },
            -1e-9,
        ),
        (
            "max_substep",
            IntegratorSettings {
                max_substep: f64::NAN,
                ..base.integrator
            },
            f64::NAN,
        ),
    ];
    for (name, settings, value) in cases {
        let p = PlantParams {
            integrator: settings,
            ..base
        };
        let rule = if name == "rtol" {
            "[1e-14, 1e-2]"
        } else {
            "> 0"
        };
        expect_error(&p, name, value, rule);
    }
}

#[test]
fn initial_state_rules() {
    let good = PlantState {
        q: Vec3::new(-1.8, 0.8, -0.6),
        qd: Vec3::zeros(),
        i: Vec3::repeat(0.1),
    };
    assert_eq!(validate_initial_state(&good), Ok(()));
    for q2 in [1.6, -1.6, std::f64::consts::FRAC_PI_2] {
        let mut x = good;
        x.q[1] = q2;
        let Err(e) = validate_initial_state(&x) else {
            panic!("q0[2] = {q2} accepted");
        };
        assert_eq!((e.variable.as_str(), e.value), ("q0[2]", q2));
        let message = e.to_string();
        assert!(
            message.contains("q0[2]") && message.contains("pi/2"),
            "{message}"
        );
    }
    let mut x = good;
    x.i[2] = f64::NAN;
    assert_eq!(
        validate_initial_state(&x).map_err(|e| e.variable),
        Err("I0[3]".to_owned())
    );
    let mut x = good;
    x.qd[0] = f64::INFINITY;
    assert_eq!(
        validate_initial_state(&x).map_err(|e| e.variable),
        Err("qd0[1]".to_owned())
    );
}

/// Parameters and states go through serde unchanged (the FMU state blob and parameter sets use
/// it; float_roundtrip keeps every bit).
#[test]
fn serde_round_trip_is_exact() {
    let p = PlantParams {
        m3: 0.1 + 0.2,
        enable_da: false,
        ..PlantParams::default()
    };
    let json = serde_json::to_string(&p).map_err(|e| e.to_string());
    let back: Result<PlantParams, String> =
        json.and_then(|j| serde_json::from_str(&j).map_err(|e| e.to_string()));
    assert_eq!(back, Ok(p));
    let x = PlantState {
        q: Vec3::new(-1.8, 0.8, 1.0 / 3.0),
        qd: Vec3::new(1e-300, -0.0, 7.0),
        i: Vec3::repeat(std::f64::consts::PI),
    };
    let back: Result<PlantState, String> = serde_json::to_string(&x)
        .map_err(|e| e.to_string())
        .and_then(|j| serde_json::from_str(&j).map_err(|e| e.to_string()));
    assert_eq!(
        back.map(|b| b.to_vector().map(f64::to_bits)),
        Ok(x.to_vector().map(f64::to_bits))
    );
}
