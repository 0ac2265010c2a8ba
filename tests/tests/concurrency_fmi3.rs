//! Concurrency of the shipped FMI 3.0 FMUs: many instances stepped in parallel threads give
//! bit-identical results to the same runs one after the other.
//!
//! 8 threads, each running 2 closed loops of case 1 over 0.2 s (h = 1e-4, 2000 steps)
//! interleaved step by step: 16 plant and 16 controller instances alive at once, in one process,
//! from the two `.so` files of `target/fmu/fmi3`. Each loop starts from its own plant position
//! (q0[1] = −1.8 + 0.01 k), so that instances that shared or mixed up any state would show it;
//! the even loops run with Event Mode, the odd ones in Step Mode only (docs/fmi3.md, "The
//! closed loop"). Every value exchanged after every step is compared bit for bit.
#![allow(clippy::expect_used)] // test helpers: a failed expectation is the test failure

use std::sync::Barrier;

use fmi3_conformance::Subject;
use system_tests::loop_fmi3::Fmi3Loop;
use system_tests::packaged_fmi3::subject;

const THREADS: usize = 8;
const LOOPS_PER_THREAD: usize = 2;
const STEPS: usize = 2000;

/// Runs the loops `first..first + count` interleaved step by step; their traces.
fn run_loops(
    plant: &Subject,
    controller: &Subject,
    first: usize,
    count: usize,
    start: Option<&Barrier>,
) -> Result<Vec<Vec<u64>>, String> {
    let mut loops: Vec<Fmi3Loop<'_>> = (first..first + count)
        .map(|k| Fmi3Loop::new(plant, controller, Some(-1.8 + 0.01 * k as f64), k % 2 == 0))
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
fn fmi3_instances_in_parallel_threads_give_the_serial_results_bit_for_bit() {
    let plant = subject("fmu_plant").expect("packaged FMI 3.0 plant");
    let controller = subject("fmu_controller").expect("packaged FMI 3.0 controller");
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
        "{total} FMI 3.0 closed loops of case 1 over {} s ({} instances, half with Event Mode) \
         in {THREADS} threads: bit-identical to the serial runs ({} values each)",
        STEPS as f64 * 1e-4,
        2 * total,
        STEPS * 12
    );
}
