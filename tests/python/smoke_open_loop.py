"""Open-loop run of the plant FMU for 0.1 s with fmpy (part of scripts/main.sh, not a test).

With U = 0 the arm is open-loop unstable (docs/interface.md "Plant"), so the run is kept short. Prints
the final joint positions and fails when a value is not finite.

    .venv/bin/python tests/python/smoke_open_loop.py [target/fmu/fmu_plant.fmu]
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

from fmpy import simulate_fmu

REPO_ROOT = Path(__file__).resolve().parents[2]
STOP_TIME = 0.1  # s
STEP_SIZE = 1e-4  # s, the DefaultExperiment step
OUTPUTS = ["q[1]", "q[2]", "q[3]", "qd[1]", "qd[2]", "qd[3]", "I[1]", "I[2]", "I[3]"]


def main(argv: list[str]) -> int:
    path = Path(argv[1]) if len(argv) > 1 else REPO_ROOT / "target" / "fmu" / "fmu_plant.fmu"
    if not path.is_file():
        print(f"smoke_open_loop: {path} not found: run `cargo fmu`", file=sys.stderr)
        return 2
    result = simulate_fmu(
        str(path),
        fmi_type="CoSimulation",
        start_time=0.0,
        stop_time=STOP_TIME,
        step_size=STEP_SIZE,
        output_interval=STEP_SIZE,
        output=OUTPUTS,
    )
    final = result[-1]
    print(f"smoke_open_loop: plant, U = 0, t = {final['time']:.4f} s, {len(result)} samples")
    for name in OUTPUTS:
        print(f"  {name:6s} = {final[name]: .9e}")
    bad = [name for name in OUTPUTS if not math.isfinite(float(final[name]))]
    if bad or not math.isclose(float(final["time"]), STOP_TIME, rel_tol=0.0, abs_tol=1e-9):
        print(f"smoke_open_loop: bad final sample (non-finite: {bad})", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
