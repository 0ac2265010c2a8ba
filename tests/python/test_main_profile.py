"""The main job needs only what `bash scripts/setup.sh main` installs (requirements.txt): the
driver must run both standards' case studies, figures and claims included, with every package
of the other profiles unimportable, and `montecarlo` must then say what to install instead of a
traceback. Needs the packaged FMUs."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import pytest

from conftest import REPO_ROOT

#: The packages of requirements-test/-bench/-interop/-montecarlo.txt, as imported.
OTHER_PROFILES = ["pytest", "scipy", "numba", "pythonfmu", "pyinstrument", "libcosimpy", "ecospy",
                  "fmu_manipulation_toolbox", "dask", "distributed", "pyarrow", "tqdm"]

BLOCKED_RUN = """
import importlib.abc, runpy, sys
blocked = set(sys.argv[1].split(","))
class Blocker(importlib.abc.MetaPathFinder):
    def find_spec(self, name, path, target=None):
        if name.split(".")[0] in blocked:
            raise ImportError(f"{name} is not installed by the main profile", name=name.split(".")[0])
sys.meta_path.insert(0, Blocker())
sys.argv = ["cosim"] + sys.argv[2:]
runpy.run_module("cosim", run_name="__main__", alter_sys=True)
"""


def run_blocked(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-c", BLOCKED_RUN, ",".join(OTHER_PROFILES), *args],
                          cwd=REPO_ROOT, capture_output=True, text=True, timeout=600)


def requirement_names(path: Path) -> set[str]:
    return {re.split(r"[=<>~ ]", line.strip())[0].lower() for line in path.read_text().splitlines()
            if line.strip() and not line.startswith("#")}


def test_the_blocked_packages_are_exactly_those_outside_the_main_profile() -> None:
    """The list above is the other profiles' packages (import names), none of the main one's."""
    main = requirement_names(REPO_ROOT / "requirements.txt")
    assert main == {"fmpy", "numpy", "matplotlib", "cargo-zigbuild", "ziglang"}
    others = set().union(*(requirement_names(REPO_ROOT / f"requirements-{p}.txt")
                           for p in ("test", "bench", "interop", "montecarlo")))
    assert {n.replace("-", "_") for n in others} == set(OTHER_PROFILES)


@pytest.mark.parametrize("fmi", ["2", "3"])
def test_the_main_job_runs_without_the_other_profiles(tmp_path: Path, fmi: str) -> None:
    p = run_blocked("run", "--case", "all", "--stop-time", "0.05", "--fmi", fmi, "--out", str(tmp_path), "--quiet")
    assert p.returncode == 0, p.stdout[-2000:] + p.stderr[-2000:]
    for case in ("case1", "case2"):
        assert any((tmp_path / case).glob("*.png")) and any((tmp_path / case).glob("*.csv"))
    assert (tmp_path / "claims.json").exists() and (tmp_path / "claims.md").exists()


def test_montecarlo_without_its_profile_says_what_to_install(tmp_path: Path) -> None:
    p = run_blocked("montecarlo", "--runs", "2", "--out", str(tmp_path))
    assert p.returncode == 2, p.stdout + p.stderr
    assert "Traceback" not in p.stderr
    assert "bash scripts/setup.sh montecarlo" in p.stderr and "missing: distributed" in p.stderr
