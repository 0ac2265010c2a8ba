"""The independent checkers, run as a user runs them: ``fmpy validate`` and
``fmutool -input <fmu> -check`` (fmu-manipulation-toolbox) report no problem for either FMU."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from conftest import FMU_IDS, require_fmu


def _tool(name: str) -> str:
    exe = Path(sys.executable).with_name(name)
    if not exe.exists():
        pytest.fail(f"{exe} is missing: run `bash scripts/setup.sh test` (requirements-interop.txt)")
    return str(exe)


@pytest.mark.parametrize("model_identifier", FMU_IDS)
def test_fmpy_validate_cli_reports_no_problem(fmu_dir: Path, model_identifier: str) -> None:
    fmu = require_fmu(fmu_dir, model_identifier)
    p = subprocess.run([_tool("fmpy"), "validate", str(fmu)], capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stdout + p.stderr
    assert p.stdout.strip() == "No problems found.", p.stdout + p.stderr


@pytest.mark.parametrize("model_identifier", FMU_IDS)
def test_fmutool_check_reports_no_problem(fmu_dir: Path, model_identifier: str) -> None:
    fmu = require_fmu(fmu_dir, model_identifier)
    p = subprocess.run([_tool("fmutool"), "-input", str(fmu), "-check"], capture_output=True, text=True, timeout=120)
    out = p.stdout + p.stderr
    assert p.returncode == 0, out  # fmutool exits non-zero (7 for 13 errors, ...) when it found any
    assert "This FMU seems to be compliant with FMI-2.0." in out, out
    assert "No semantic error against the FMI-2 standard." in out, out
    problems = [ln for ln in out.splitlines() if ln.startswith(("ERROR", "WARNING"))]
    assert problems == [], out
