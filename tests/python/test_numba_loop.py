"""The numba closed loop of the benchmarks (benches/python/numba_loop.py, BENCHMARKS.md row (f))
against the Rust monolithic sampled loop: the same hold, integrator and controller, so case 1
must agree to 1e-6 in q at every recorded point (the same operations give round-off only, far
below it).

The reference is the Rust loop's own CSV::

    cargo run --profile test-opt -p system_tests --bin closed_loop -- \
        --scenario scenarios/case1.toml --mode sampled --record-every 10 --out FILE
"""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

REPO = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO / "benches" / "python"))

numba = pytest.importorskip("numba", reason="numba is installed by `bash scripts/setup.sh test` (requirements-bench.txt)")
import numba_loop  # noqa: E402

TOLERANCE_Q = 1e-6
RECORD_EVERY = 10


@pytest.fixture(scope="module")
def rust_sampled(tmp_path_factory) -> dict[str, np.ndarray]:
    cargo = shutil.which("cargo")
    if cargo is None:
        pytest.fail("cargo is needed to run the Rust sampled loop")
    out = tmp_path_factory.mktemp("numba") / "case1_sampled.csv"
    subprocess.run(
        [cargo, "run", "--profile", "test-opt", "--quiet", "-p", "system_tests", "--bin", "closed_loop", "--",
         "--scenario", "scenarios/case1.toml", "--mode", "sampled",
         "--record-every", str(RECORD_EVERY), "--out", str(out)],
        cwd=REPO, check=True,
    )
    data = np.genfromtxt(out, delimiter=",", names=True)
    return {name: data[name] for name in data.dtype.names}


def test_numba_loop_matches_the_rust_sampled_loop_in_q(rust_sampled):
    times, q, _wall = numba_loop.simulate(stop_time=10.0, h=1e-4, record_every=RECORD_EVERY)
    assert len(times) == len(rust_sampled["time"]) == 10_001
    np.testing.assert_array_equal(times, rust_sampled["time"])
    for j in range(3):
        diff = np.abs(q[:, j] - rust_sampled[f"q{j + 1}"])
        worst = int(np.argmax(diff))
        assert diff[worst] <= TOLERANCE_Q, (
            f"q{j + 1}: numba loop differs from the Rust sampled loop by {diff[worst]:.3e} "
            f"at t = {times[worst]:g} s (tolerance {TOLERANCE_Q:g})"
        )


def test_numba_loop_reports_a_failure_instead_of_running_on():
    """h = 1e-2 leaves the constraint set in case 1 at t = 0.02 s, exactly where the Rust loop
    stops (joint 3 below its bound):
    the loop must stop with the controller named, not return garbage."""
    with pytest.raises(RuntimeError, match=r"the controller failed at step 2 \(t = 0.02 s\)"):
        numba_loop.simulate(stop_time=10.0, h=1e-2)
