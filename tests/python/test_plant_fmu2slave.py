"""The plant FMU driven through fmpy's low-level FMU2Slave, as a Python master would, under the
held-input schedule of the plant crate's own open-loop test, against the same independent scipy
reference (fmu_plant/model/tests/reference/, DOP853 at rtol 1e-12 of the equations of docs/model.md).

The Rust-side test (fmu_plant/model/tests) compares plant_model::step with this reference; here
the packaged binary must reproduce it too, with the same tolerance: |dx| <= 1e-6 (1 + |x|) for
each of q, qd, I over 0.2 s, at h = 1e-4 and h = 1e-3.
"""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np
import pytest
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

from conftest import REPO_ROOT, require_fmu

REFERENCE = REPO_ROOT / "fmu_plant" / "model" / "tests" / "reference"
STATE = ["q1", "q2", "q3", "qd1", "qd2", "qd3", "I1", "I2", "I3"]
FMU_NAMES = ["q[1]", "q[2]", "q[3]", "qd[1]", "qd[2]", "qd[3]", "I[1]", "I[2]", "I[3]"]


def schedule(scenario: str) -> list[tuple[float, list[float], list[float]]]:
    rows = []
    with open(REFERENCE / "open_loop_inputs.csv", newline="") as fh:
        for row in csv.DictReader(fh):
            if row["scenario"] == scenario:
                rows.append((float(row["t_start"]),
                             [float(row[f"U{i}"]) for i in (1, 2, 3)],
                             [float(row[f"f_ext{i}"]) for i in (1, 2, 3)]))
    return sorted(rows)


@pytest.mark.parametrize("scenario", ["zero_fext", "fext"])
@pytest.mark.parametrize("h", [1e-4, 1e-3])
def test_fmu2slave_open_loop_matches_the_scipy_reference(fmu_dir: Path, tmp_path: Path,
                                                          scenario: str, h: float) -> None:
    fmu = require_fmu(fmu_dir, "fmu_plant")
    md = read_model_description(str(fmu))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    unzipped = extract(str(fmu), unzipdir=str(tmp_path / "plant"))
    slave = FMU2Slave(guid=md.guid, unzipDirectory=unzipped,
                      modelIdentifier=md.coSimulation.modelIdentifier, instanceName="plant")
    slave.instantiate(loggingOn=False)
    slave.setupExperiment(startTime=0.0, stopTime=0.2)
    slave.enterInitializationMode()
    slave.exitInitializationMode()
    reference = np.genfromtxt(REFERENCE / f"open_loop_{scenario}.csv", delimiter=",", names=True)
    segments = schedule(scenario)
    inputs = [vr[f"U[{i}]"] for i in (1, 2, 3)] + [vr[f"f_ext[{i}]"] for i in (1, 2, 3)]
    outputs = [vr[n] for n in FMU_NAMES]
    steps = round(0.2 / h)
    per_ms = round(1e-3 / h)
    worst = 0.0
    try:
        for k in range(steps + 1):
            t = k * h
            if k % per_ms == 0:
                got = np.array(slave.getReal(outputs))
                row = reference[round(t / 1e-3)]
                assert abs(row["time"] - t) < 1e-9
                want = np.array([row[name] for name in STATE])
                worst = max(worst, float(np.max(np.abs(got - want) / (1.0 + np.abs(want)))))
            if k == steps:
                break
            # The segment whose start is the latest at or before t (they change every 10 ms,
            # a multiple of both step sizes).
            _, u, f_ext = [s for s in segments if s[0] <= t + 1e-12][-1]
            slave.setReal(inputs, u + f_ext)
            slave.doStep(currentCommunicationPoint=t, communicationStepSize=h)
    finally:
        slave.terminate()
        slave.freeInstance()
    print(f"{scenario}, h = {h}: max |dx|/(1 + |x|) = {worst:.3e}")
    assert worst <= 1e-6
