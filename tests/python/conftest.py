"""Fixtures shared by the Python tests: where the packaged FMUs are.

`cargo fmu` writes target/fmu/<id>.fmu (override the folder with FMU_DIR). A unit whose .fmu
does not exist yet is skipped only while its table is not wired into the packager (no committed
<id>/modelDescription.xml); once it is, a missing .fmu is a failure: run `cargo fmu`.
"""

from __future__ import annotations

import os
from pathlib import Path

import pytest

REPO_ROOT = Path(__file__).resolve().parents[2]
FMU_IDS = ("fmu_plant", "fmu_controller")


@pytest.fixture(scope="session")
def repo_root() -> Path:
    return REPO_ROOT


@pytest.fixture(scope="session")
def fmu_dir() -> Path:
    return Path(os.environ.get("FMU_DIR", REPO_ROOT / "target" / "fmu"))


def require_fmu(fmu_dir: Path, model_identifier: str) -> Path:
    """The path of <model_identifier>.fmu; skips (not yet wired) or fails (not built) without it."""
    path = fmu_dir / f"{model_identifier}.fmu"
    if path.is_file():
        return path
    committed = REPO_ROOT / model_identifier / "modelDescription.xml"
    if committed.is_file():
        pytest.fail(f"{path} is missing although {committed.relative_to(REPO_ROOT)} is committed: run `cargo fmu`")
    pytest.skip(f"{path} does not exist yet: the {model_identifier} table is not wired into `cargo fmu`")


@pytest.fixture(scope="session")
def plant_fmu(fmu_dir: Path) -> Path:
    return require_fmu(fmu_dir, "fmu_plant")


@pytest.fixture(scope="session")
def controller_fmu(fmu_dir: Path) -> Path:
    return require_fmu(fmu_dir, "fmu_controller")


# ---- FMI 3.0 ---------------------------------------------------------------------------------------
# The FMI 3.0 FMUs of both units are packaged into target/fmu/fmi3/<id>.fmu (override the folder
# with FMU3_DIR), from the committed <id>/fmi3/modelDescription.xml.

def fmi3_fmu_dir() -> Path:
    return Path(os.environ.get("FMU3_DIR", REPO_ROOT / "target" / "fmu" / "fmi3"))


def require_fmi3_fmu(model_identifier: str) -> Path:
    """The path of fmi3/<model_identifier>.fmu; skips (no FMI 3 description yet) or fails (not built)."""
    path = fmi3_fmu_dir() / f"{model_identifier}.fmu"
    if path.is_file():
        return path
    committed = REPO_ROOT / model_identifier / "fmi3" / "modelDescription.xml"
    if committed.is_file():
        pytest.fail(f"{path} is missing although {committed.relative_to(REPO_ROOT)} is committed: build with "
                    "`cargo build --release -p fmu_plant_fmi3 -p fmu_controller_fmi3` and package the FMI 3 FMUs")
    pytest.skip(f"{path} does not exist: {model_identifier} has no FMI 3.0 description yet")


@pytest.fixture(scope="session")
def plant_fmu3() -> Path:
    return require_fmi3_fmu("fmu_plant")


@pytest.fixture(scope="session")
def controller_fmu3() -> Path:
    return require_fmi3_fmu("fmu_controller")
