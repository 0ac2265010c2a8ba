//! Concurrency: many instances of both shipped FMUs stepped in
//! parallel threads give bit-identical results to the same runs one after the other.
//!
//! 8 threads, each running 2 closed loops of case 1 over 0.2 s (h = 1e-4, 2000 steps)
//! interleaved step by step: 16 plant and 16 controller instances alive at once, in one process,
//! from the two `.so` files of `target/fmu`. Each loop starts from its own plant position
//! (q0[1] = −1.8 + 0.01 k), so that instances that shared or mixed up any state would show it.
//! Every value exchanged and every plant output after every step is compared bit for bit.
#![allow(clippy::expect_used)] // test helpers: a failed expectation is the test failure

use std::sync::Barrier;

use fmi2::{State, Status};
use fmi2_conformance::{expect, Session, Subject};
use model_description::BaseType;
use system_tests::packaged::subject;

const THREADS: usize = 8;
const LOOPS_PER_THREAD: usize = 2;
const STEPS: usize = 2000;

fn vrs(s: &Subject, names: &[String]) -> Vec<u32> {
    names
        .iter()
        .map(|name| {
            s.variables
                .iter()
                .find(|v| &v.name == name && v.base == BaseType::Real)
                .map(|v| v.vr)
                .unwrap_or_else(|| panic!("no Real {name} in {}", s.model_identifier))
        })
        .collect()
}

fn joints(base: &str) -> Vec<String> {
    (1..=3).map(|i| format!("{base}[{i}]")).collect()
}

/// One closed loop of docs/interface.md "The closed loop", stepped by [`ClosedLoop::step`].
struct ClosedLoop<'s> {
    plant: Session<'s>,
    controller: Session<'s>,
    measurements: (Vec<u32>, Vec<u32>),
    voltages: (Vec<u32>, Vec<u32>),
    trace: Vec<u64>,
}

impl<'s> ClosedLoop<'s> {
    fn new(plant: &'s Subject, controller: &'s Subject, k: usize) -> Result<Self, String> {
        let measured: Vec<String> = ["q", "qd", "I"].iter().flat_map(|b| joints(b)).collect();
        let mut p = Session::in_state(plant, State::InitializationMode)?;
        let q0 = vrs(plant, &["q0[1]".to_owned()]);
        expect(
            p.set_reals(&q0, &[-1.8 + 0.01 * k as f64]),
            Status::Ok,
            "q0[1]",
        )?;
        expect(
            p.exit_initialization(),
            Status::Ok,
            "plant fmi2ExitInitializationMode",
        )?;
        let c = Session::in_state(controller, State::StepComplete)?;
        Ok(ClosedLoop {
            measurements: (vrs(plant, &measured), vrs(controller, &measured)),
            voltages: (vrs(controller, &joints("U")), vrs(plant, &joints("U"))),
            plant: p,
            controller: c,
            trace: Vec::with_capacity(STEPS * 12),
        })
    }

    fn step(&mut self) -> Result<(), String> {
        let y = self
            .plant
            .get_reals(&self.measurements.0)
            .map_err(|s| format!("plant fmi2GetReal: {}", s.name()))?;
        expect(
            self.controller.set_reals(&self.measurements.1, &y),
            Status::Ok,
            "controller fmi2SetReal",
        )?;
        let u = self
            .controller
            .get_reals(&self.voltages.0)
            .map_err(|s| format!("controller fmi2GetReal(U): {}", s.name()))?;
        expect(
            self.plant.set_reals(&self.voltages.1, &u),
            Status::Ok,
            "plant fmi2SetReal(U)",
        )?;
        expect(self.plant.step(), Status::Ok, "plant fmi2DoStep")?;
        expect(self.controller.step(), Status::Ok, "controller fmi2DoStep")?;
        self.trace.extend(y.iter().chain(&u).map(|v| v.to_bits()));
        Ok(())
    }
}

/// Runs the loops `first..first + count` interleaved step by step; their traces.
fn run_loops(
    plant: &Subject,
    controller: &Subject,
    first: usize,
    count: usize,
    start: Option<&Barrier>,
) -> Result<Vec<Vec<u64>>, String> {
    let mut loops: Vec<ClosedLoop<'_>> = (first..first + count)
        .map(|k| ClosedLoop::new(plant, controller, k))
        .collect::<Result<_, _>>()?;
    if let Some(barrier) = start {
        barrier.wait();
    }
    for _ in 0..STEPS {
        for closed_loop in &mut loops {
            closed_loop.step()?;
        }
    }
    Ok(loops.into_iter().map(|l| l.trace).collect())
}

#[test]
fn instances_in_parallel_threads_give_the_serial_results_bit_for_bit() {
    let plant = subject("fmu_plant").expect("packaged plant (run `cargo fmu`)");
    let controller = subject("fmu_controller").expect("packaged controller (run `cargo fmu`)");
    let total = THREADS * LOOPS_PER_THREAD;

    let serial: Vec<Vec<u64>> = (0..total)
        .map(|k| run_loops(&plant, &controller, k, 1, None).map(|mut t| t.remove(0)))
        .collect::<Result<_, _>>()
        .expect("serial runs");
    for pair in serial.windows(2) {
        assert_ne!(
            pair[0], pair[1],
            "two loops gave the same trace: the check is void"
        );
    }

    let barrier = Barrier::new(THREADS);
    let parallel: Vec<Vec<u64>> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..THREADS)
            .map(|t| {
                let (plant, controller, barrier) = (&plant, &controller, &barrier);
                scope.spawn(move || {
                    run_loops(
                        plant,
                        controller,
                        t * LOOPS_PER_THREAD,
                        LOOPS_PER_THREAD,
                        Some(barrier),
                    )
                })
            })
            .collect();
        handles
            .into_iter()
            .flat_map(|handle| handle.join().expect("thread").expect("parallel run"))
            .collect()
    });
    assert_eq!(parallel.len(), total);
    for (k, (alone, threaded)) in serial.iter().zip(&parallel).enumerate() {
        assert_eq!(alone.len(), STEPS * 12);
        assert!(
            alone == threaded,
            "closed loop {k} in a thread differs from its serial run"
        );
    }
    println!(
        "{total} closed loops of case 1 over {} s ({} instances) in {THREADS} threads: bit-identical \
         to the serial runs ({} values each)",
        STEPS as f64 * 1e-4,
        2 * total,
        STEPS * 12
    );
}
