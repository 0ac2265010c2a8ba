//! docs/fmi3.md, "The closed loop": an FMI 3.0 closed loop gives the FMI 2.0 closed loop's
//! values bit for bit, through the shipped binaries of both standards (same model code, same
//! operations): with Event Mode against the FMI 2.0 Gauss–Seidel loop, in Step Mode only
//! against the FMI 2.0 Jacobi loop. Every value exchanged over 2000 steps (0.2 s of case 1's
//! start at h = 1e-4) is compared.
#![allow(clippy::expect_used)] // test helpers: a failed expectation is the test failure

use fmi2::{State, Status};
use fmi2_conformance::{expect, Session, Subject};
use model_description::BaseType;
use system_tests::loop_fmi3::Fmi3Loop;

const STEPS: usize = 2000;

fn vrs(s: &Subject, bases: &[&str]) -> Vec<u32> {
    bases
        .iter()
        .flat_map(|base| (1..=3).map(move |i| format!("{base}[{i}]")))
        .map(|name| {
            s.variables
                .iter()
                .find(|v| v.name == name && v.base == BaseType::Real)
                .map(|v| v.vr)
                .unwrap_or_else(|| panic!("no Real {name} in {}", s.model_identifier))
        })
        .collect()
}

/// The FMI 2.0 loop: Gauss–Seidel (controller first) or Jacobi (step both, then exchange).
fn fmi2_loop(jacobi: bool) -> Vec<u64> {
    let plant = system_tests::packaged::subject("fmu_plant").expect("FMI 2.0 plant");
    let controller = system_tests::packaged::subject("fmu_controller").expect("FMI 2.0 controller");
    let (y_p, y_c) = (
        vrs(&plant, &["q", "qd", "I"]),
        vrs(&controller, &["q", "qd", "I"]),
    );
    let (u_c, u_p) = (vrs(&controller, &["U"]), vrs(&plant, &["U"]));
    let mut p = Session::in_state(&plant, State::StepComplete).expect("plant");
    let mut c = Session::in_state(&controller, State::StepComplete).expect("controller");
    let mut trace = Vec::with_capacity(STEPS * 12);
    let exchange = |p: &mut Session<'_>, c: &mut Session<'_>| -> (Vec<f64>, Vec<f64>) {
        let y = p.get_reals(&y_p).expect("plant fmi2GetReal");
        expect(c.set_reals(&y_c, &y), Status::Ok, "controller fmi2SetReal").expect("set");
        let u = c.get_reals(&u_c).expect("controller fmi2GetReal(U)");
        expect(p.set_reals(&u_p, &u), Status::Ok, "plant fmi2SetReal(U)").expect("set");
        (y, u)
    };
    let (mut y, mut u) = if jacobi {
        exchange(&mut p, &mut c)
    } else {
        (Vec::new(), Vec::new())
    };
    for _ in 0..STEPS {
        if !jacobi {
            (y, u) = exchange(&mut p, &mut c);
        }
        trace.extend(y.iter().chain(&u).map(|v| v.to_bits()));
        expect(c.step(), Status::Ok, "controller fmi2DoStep").expect("step");
        expect(p.step(), Status::Ok, "plant fmi2DoStep").expect("step");
        if jacobi {
            u = c.get_reals(&u_c).expect("controller fmi2GetReal(U)");
            y = p.get_reals(&y_p).expect("plant fmi2GetReal");
            expect(p.set_reals(&u_p, &u), Status::Ok, "plant fmi2SetReal(U)").expect("set");
            expect(c.set_reals(&y_c, &y), Status::Ok, "controller fmi2SetReal").expect("set");
        }
    }
    trace
}

fn fmi3_loop(event_mode: bool) -> Vec<u64> {
    let plant = system_tests::packaged_fmi3::subject("fmu_plant").expect("FMI 3.0 plant");
    let controller =
        system_tests::packaged_fmi3::subject("fmu_controller").expect("FMI 3.0 controller");
    let mut closed = Fmi3Loop::new(&plant, &controller, None, event_mode).expect("FMI 3.0 loop");
    for _ in 0..STEPS {
        closed.step().expect("FMI 3.0 loop step");
    }
    closed.trace
}

fn compare(fmi3: &[u64], fmi2: &[u64], what: &str) {
    assert_eq!(fmi3.len(), STEPS * 12);
    assert_eq!(fmi2.len(), STEPS * 12);
    if let Some(first) = fmi3.iter().zip(fmi2).position(|(a, b)| a != b) {
        panic!(
            "{what}: the FMI 3.0 loop first differs at step {}, value {} (y[0..9], U[9..12]): \
             {} vs FMI 2.0 {}",
            first / 12,
            first % 12,
            f64::from_bits(fmi3[first]),
            f64::from_bits(fmi2[first])
        );
    }
}

#[test]
fn event_mode_loop_gives_the_fmi2_gauss_seidel_loop_bit_for_bit() {
    compare(&fmi3_loop(true), &fmi2_loop(false), "with Event Mode");
}

#[test]
fn step_mode_loop_gives_the_fmi2_jacobi_loop_bit_for_bit() {
    compare(&fmi3_loop(false), &fmi2_loop(true), "in Step Mode");
}
