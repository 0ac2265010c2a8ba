"""cosim.probe.check_with_fmus: the FMUs themselves judge a scenario's values on throw-away
instances (what the Monte-Carlo work will ask of every range's ends), and the FMU log of each
run holds that run's messages only. Needs the packaged FMUs."""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest

REPO = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO))

from cosim.driver import run  # noqa: E402
from cosim.probe import check_with_fmus  # noqa: E402
from cosim.scenario import ScenarioError, apply_set, builtin_scenario  # noqa: E402

SHORT = "stop_time=0.01"


def scenario(*sets: str):
    sc = builtin_scenario("case1")
    for s in (SHORT, *sets):
        sc = apply_set(sc, s)
    return sc


@pytest.mark.parametrize("assignment, unit, call, says", [
    ("plant.m2=-1", "plant", "fmi2SetReal(m2=-1.0)", "m2 = -1 refused: must be > 0"),
    ("controller.a_o[1]=0", "controller", "fmi2SetReal(a_o[1]=0.0)", "a_o[1] = 0 refused"),
    ("controller.adaptation_method=7", "controller", "fmi2SetInteger(adaptation_method=7)", "adaptation_method = 7"),
    ("plant.q0[2]=1.6", "plant", "fmi2SetReal(q0[2]=1.6)", "q0[2] = 1.6"),
    ("plant.q0[1]=1.0", "controller", "fmi2GetReal(every output)", "joint 1 is outside its constraint at t = 0 s"),
])
def test_refusal_names_unit_call_and_message(plant_fmu, controller_fmu, assignment, unit, call, says):
    check = check_with_fmus(plant_fmu, controller_fmu, scenario(assignment))
    assert not check.ok
    assert (check.failure.unit, check.failure.call) == (unit, call)
    assert says in check.message and says in "".join(r.message for r in check.log)
    # the run stops at the same place, with the same words
    r = run(plant_fmu, controller_fmu, scenario(assignment), progress=False)
    assert not r.ok and r.failed_unit == unit and len(r.time) == 0 and says in r.message


def test_accepted_scenario_gives_the_first_row(plant_fmu, controller_fmu):
    """The outputs the check reads at t = 0 are the values of a run's first row (the same
    exchange, on other instances)."""
    sc = scenario("controller.k1[1]=30", "plant.enable_dr=false")
    check = check_with_fmus(plant_fmu, controller_fmu, sc)
    assert check.ok, check.message
    r = run(plant_fmu, controller_fmu, sc, progress=False)
    assert r.ok
    for j in (1, 2, 3):
        assert check.outputs["plant"][f"q[{j}]"] == r[f"q{j}"][0]
        assert check.outputs["controller"][f"U[{j}]"] == r[f"U{j}"][0]
        assert check.outputs["controller"][f"xi[{j}]"] == r[f"xi{j}"][0]
    assert all(np.isfinite(v) for unit in check.outputs.values() for v in unit.values())


def test_names_and_types_refused_before_any_instance(plant_fmu, controller_fmu):
    with pytest.raises(ScenarioError, match=r"k1\[7\]"):
        check_with_fmus(plant_fmu, controller_fmu, scenario("controller.k1[7]=3"))


def test_each_run_keeps_its_own_log(plant_fmu, controller_fmu):
    refused = run(plant_fmu, controller_fmu, scenario("plant.m2=-1"), progress=False)
    clean = run(plant_fmu, controller_fmu, scenario(), progress=False)
    stopped = run(plant_fmu, controller_fmu, scenario("plant.q0[1]=1.0"), progress=False)
    assert [r.instance for r in refused.log] == ["plant"] and "m2" in refused.log[0].message
    assert clean.ok and clean.log == []
    assert all("m2" not in r.message for r in stopped.log)
    assert any("joint 1" in r.message for r in stopped.log)
    check = check_with_fmus(plant_fmu, controller_fmu, scenario("plant.m2=-1"))
    assert len(check.log) == 1 and len(refused.log) == 1  # the check's message did not land in the run's log
