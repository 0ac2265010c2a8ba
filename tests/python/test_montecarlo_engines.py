"""The study's two engines against each other and against the fmpy driver: the compiled loop
(cosim/montecarlo/compiled_loop.py) must give the fmpy loop's per-run figures to 1e-12, and in
fact gives the driver's rows bit for bit (the same FMU calls with the same values; only the
caller differs). Also: a reused pair (fmi2Reset) gives what fresh instances give, and a run's
FMU log holds that run's messages only. In one process, no cluster. Needs the packaged FMUs."""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
import pytest

REPO = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO))

pytest.importorskip("numba")

from cosim.driver import Rows, Wiring, InstancePair, plan_run, read_descriptions, run  # noqa: E402
from cosim.fmu import FmuLog, load_unit  # noqa: E402
from cosim.montecarlo.compiled_loop import CompiledLoop  # noqa: E402
from cosim.montecarlo.worker import WorkerFmus  # noqa: E402
from cosim.scenario import apply_set, builtin_scenario, resolve, with_default_experiment  # noqa: E402

#: Scenarios that complete, stop at a communication point (|xi| >= 1 after a too large step),
#: stop in a plant step, or are refused at initialization; one with a shorter last step.
CASES = {
    "completes": ["stop_time=0.2", "plant.m2=1.3", "controller.k1[1]=4.0"],
    "uneven last step": ["stop_time=0.0123", "step_size=1e-3"],
    "constraint reached": ["stop_time=0.5", "step_size=6e-3", "plant.q0[1]=0.2"],
    "refused at initialization": ["stop_time=0.05", "plant.q0[2]=1.6"],
    "case 2 start": ["stop_time=0.1", "plant.q0=[-0.1, 0.1, -0.1]", "controller.a_o=[0.005, 0.01, 0.008]"],
}


def same_figures(a: dict, b: dict) -> bool:
    """Equal, NaN (no window) equal to NaN."""
    return list(a) == list(b) and all(a[k] == b[k] or (math.isnan(a[k]) and math.isnan(b[k])) for k in a)


def scenario(sets):
    sc = builtin_scenario("case1")
    for s in sets:
        sc = apply_set(sc, s)
    return sc


@pytest.fixture(scope="module")
def engines(plant_fmu, controller_fmu):
    return {e: WorkerFmus(str(plant_fmu), str(controller_fmu), e) for e in ("compiled", "fmpy")}


@pytest.mark.parametrize("case", CASES)
def test_compiled_figures_equal_the_fmpy_loops(engines, case):
    sc = scenario(CASES[case])
    a, b = engines["compiled"].closed_loop(sc), engines["fmpy"].closed_loop(sc)
    assert (a.completed, a.t_end, a.message) == (b.completed, b.t_end, b.message)
    assert list(a.figures) == list(b.figures)
    for name in a.figures:
        x, y = a.figures[name], b.figures[name]
        # The tolerance; the two give equal numbers (same calls, same values).
        assert (math.isnan(x) and math.isnan(y)) or abs(x - y) <= 1e-12 * max(1.0, abs(y)), (name, x, y)


@pytest.mark.parametrize("case", ["completes", "constraint reached"])
def test_compiled_rows_equal_the_drivers_bit_for_bit(plant_fmu, controller_fmu, case):
    sc = with_default_experiment(scenario(CASES[case]), read_descriptions(plant_fmu, controller_fmu))
    ref = run(plant_fmu, controller_fmu, sc, record_every=1, progress=False)
    plant, ctrl = load_unit(plant_fmu, "plant"), load_unit(controller_fmu, "controller")
    wiring = Wiring(plant, ctrl)
    plan = plan_run(sc, record_every=1, fine_until=0.0)
    rows = Rows(plan)
    settings = resolve(sc, read_descriptions(plant_fmu, controller_fmu))
    with InstancePair(plant, ctrl, settings, plan.stop_time, FmuLog()) as pair:
        end = CompiledLoop(plant, ctrl, wiring)(pair, rows, plan)
        pair.failed_unit = end.failure.unit if end.failure else None
    assert end.steps_done == ref.steps_done
    assert (end.failure is None) == ref.ok
    if end.failure is not None:
        assert (end.failure.unit, end.failure.call, end.failure.t) == (ref.failed_unit, ref.failed_call,
                                                                      ref.failed_time)
    cols = rows.columns(end.rows)
    assert list(cols) == list(ref.columns)
    for name in cols:
        assert np.array_equal(cols[name], ref[name]), name


def test_reused_pairs_equal_fresh_instances_and_keep_their_own_log(engines, plant_fmu, controller_fmu):
    """A pair that ran a failing run, then is reset, gives a completed run's figures exactly as
    the first run on it did; the failure's message is in its own run only."""
    fmus = engines["compiled"]
    ok = scenario(CASES["completes"])
    first = fmus.closed_loop(ok)
    failed = fmus.closed_loop(scenario(CASES["constraint reached"]))
    again = fmus.closed_loop(ok)
    assert not failed.completed and "outside its constraint" in failed.message
    assert again.completed and again.message == "" and same_figures(again.figures, first.figures)
    fresh = WorkerFmus(str(plant_fmu), str(controller_fmu), "compiled").closed_loop(ok)
    assert same_figures(fresh.figures, first.figures)
