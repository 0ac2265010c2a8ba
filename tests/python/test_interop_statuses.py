"""Which FMU statuses each master honours, measured by injection (docs/masters.md, "statuses").

The tracing shim (fmu_tracer.c) stands in for the plant's binary and makes its fmi2DoStep
return a status from t = 5 ms on without calling the real step (for 5 calls, then it forwards
again, so a master that retries the same step gets through). Each probe runs the master in a
child process (a master that loops for ever cannot hang the suite) over 10 ms and reads from the
trace what the master did next. The full table (every master, Warning to Fatal) is in
docs/masters.md; these pin the behaviour users rely on, including Ecos ignoring statuses.
"""

from __future__ import annotations

from pathlib import Path

import pytest

import interop_tools as it

ERROR, DISCARD = 3, 2


@pytest.fixture(scope="module")
def probe(plant_fmu: Path, controller_fmu: Path, tmp_path_factory):
    work = tmp_path_factory.mktemp("status_probes")

    def run(master: str, status: int) -> it.StatusProbe:
        return it.status_probe(master, plant_fmu, controller_fmu, status, work)

    return run


@pytest.mark.parametrize("master", ["driver", "libcosim", "container", "fmpy"])
def test_master_stops_at_fmi2Error_and_says_so(probe, master: str) -> None:
    p = probe(master, ERROR)
    assert p.calls_after == 1 and not p.advanced, p  # no step after the failed one
    assert p.reported and not p.completed, p


def test_libcosim_stops_at_fmi2Discard(probe) -> None:
    p = probe("libcosim", DISCARD)
    assert p.calls_after == 1 and p.reported, p
    assert "Step not complete" in p.message, p


def test_fmpy_retries_the_same_step_after_fmi2Discard(probe) -> None:
    """fmpy.simulate_fmu on Discard asks fmi2GetBooleanStatus(fmi2Terminated); when the FMU
    says no, it repeats the same fmi2DoStep (it has no smaller step to try)."""
    p = probe("fmpy", DISCARD)
    assert p.retried_same_step == it.INJECT_COUNT + 1, p  # 5 injected + the one that got through
    assert p.advanced, p


def test_ecos_ignores_fmi2Error(probe) -> None:
    """The known Ecos quirk: every status is ignored; the run 'completes' and says nothing
    (the FMU's message is visible only at Ecos log level debug)."""
    p = probe("ecos", ERROR)
    assert p.advanced and p.calls_after > 1, p
    assert p.completed and not p.reported, p
