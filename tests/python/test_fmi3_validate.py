"""fmpy's independent validator on the packaged FMI 3.0 FMUs, and what each archive holds."""

from __future__ import annotations

import shutil
import zipfile
from pathlib import Path

import pytest
from fmpy import read_model_description
from fmpy.validation import validate_fmu

from conftest import FMU_IDS, REPO_ROOT, require_fmi3_fmu


@pytest.mark.parametrize("model_identifier", FMU_IDS)
def test_fmpy_validate_reports_no_problems(model_identifier: str) -> None:
    assert validate_fmu(str(require_fmi3_fmu(model_identifier))) == []


def test_the_validator_does_check_fmi_3_descriptions(tmp_path: Path) -> None:
    """The clean verdict above means something: the same validator on a copy of the plant whose
    description gives m2 the value reference of m1 reports it."""
    src = require_fmi3_fmu("fmu_plant")
    broken = tmp_path / "broken.fmu"
    with zipfile.ZipFile(src) as zin, zipfile.ZipFile(broken, "w") as zout:
        for item in zin.infolist():
            data = zin.read(item)
            if item.filename == "modelDescription.xml":
                text = data.decode()
                m1 = read_model_description(str(src)).modelVariables
                vr_m1 = next(v.valueReference for v in m1 if v.name == "m1")
                vr_m2 = next(v.valueReference for v in m1 if v.name == "m2")
                old = f'name="m2" valueReference="{vr_m2}"'
                assert old in text
                data = text.replace(old, f'name="m2" valueReference="{vr_m1}"').encode()
            zout.writestr(item, data)
    problems = validate_fmu(str(broken))
    assert any('"m2"' in p and "same value reference" in p for p in problems), problems


@pytest.mark.parametrize("model_identifier", FMU_IDS)
def test_archive_holds_the_committed_description_and_the_fmi_3_binary(model_identifier: str) -> None:
    path = require_fmi3_fmu(model_identifier)
    with zipfile.ZipFile(path) as archive:
        names = set(archive.namelist())
        packaged = archive.read("modelDescription.xml").decode("utf-8")
    assert {"modelDescription.xml", f"binaries/x86_64-linux/{model_identifier}.so"} <= names
    assert not any(n.startswith("binaries/linux64/") for n in names), "an FMI 2.0 platform folder in an FMI 3 FMU"
    committed = (REPO_ROOT / model_identifier / "fmi3" / "modelDescription.xml").read_text(encoding="utf-8")
    assert packaged == committed, "the packaged description is not the committed one: package the FMI 3 FMUs again"

    md = read_model_description(str(path))
    assert md.fmiVersion == "3.0"
    assert md.coSimulation is not None and md.modelExchange is None and md.scheduledExecution is None
    assert md.coSimulation.modelIdentifier == model_identifier
    assert md.coSimulation.hasEventMode is (model_identifier == "fmu_controller")  # the controller's feedthrough
    assert md.coSimulation.canGetAndSetFMUstate and md.coSimulation.canSerializeFMUstate  # fmpy's FMI 2 spelling
    independent = [v for v in md.modelVariables if v.causality == "independent"]
    assert [(v.name, v.valueReference, v.type) for v in independent] == [("time", 0, "Float64")]
    refs = [v.valueReference for v in md.modelVariables]
    assert len(refs) == len(set(refs)), "FMI 3.0 value references form one space across all types"


@pytest.mark.parametrize("model_identifier", FMU_IDS)
def test_fmpy_validate_command_line_says_no_problems(model_identifier: str) -> None:
    """What a user types (docs/masters.md): `fmpy validate <fmu>`."""
    import subprocess
    import sys

    exe = shutil.which("fmpy", path=str(Path(sys.executable).parent)) or shutil.which("fmpy")
    assert exe, "the fmpy command is not installed (requirements.txt)"
    p = subprocess.run([exe, "validate", str(require_fmi3_fmu(model_identifier))], capture_output=True, text=True)
    assert p.returncode == 0 and p.stdout.strip() == "No problems found.", p.stdout + p.stderr
