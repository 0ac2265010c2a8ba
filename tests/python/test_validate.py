"""fmpy's independent validator on the packaged FMUs, and the layout of each archive."""

from __future__ import annotations

import zipfile
from pathlib import Path

import pytest
from fmpy import read_model_description
from fmpy.validation import validate_fmu

from conftest import FMU_IDS, REPO_ROOT, require_fmu


@pytest.mark.parametrize("model_identifier", FMU_IDS)
def test_fmpy_validate_reports_no_problems(fmu_dir: Path, model_identifier: str) -> None:
    path = require_fmu(fmu_dir, model_identifier)
    assert validate_fmu(str(path)) == []


@pytest.mark.parametrize("model_identifier", FMU_IDS)
def test_archive_holds_the_committed_description_binary_and_documentation(
    fmu_dir: Path, model_identifier: str
) -> None:
    path = require_fmu(fmu_dir, model_identifier)
    with zipfile.ZipFile(path) as archive:
        names = sorted(archive.namelist())
        assert names == sorted(
            [
                "modelDescription.xml",
                f"binaries/linux64/{model_identifier}.so",
                "documentation/index.html",
                "documentation/licenses/license.txt",
            ]
        )
        packaged = archive.read("modelDescription.xml").decode("utf-8")
        documentation = archive.read("documentation/index.html").decode("utf-8")
    committed = (REPO_ROOT / model_identifier / "modelDescription.xml").read_text(encoding="utf-8")
    assert packaged == committed, "the packaged description is not the committed one: run `cargo fmu`"

    description = read_model_description(str(path))
    assert description.fmiVersion == "2.0"
    assert description.coSimulation is not None
    assert description.coSimulation.modelIdentifier == model_identifier
    assert description.guid in documentation
    for variable in description.modelVariables:
        assert f"<code>{variable.name}</code>" in documentation, variable.name


@pytest.mark.parametrize("model_identifier", FMU_IDS)
def test_every_real_has_a_defined_unit_and_outputs_have_no_start(fmu_dir: Path, model_identifier: str) -> None:
    description = read_model_description(str(require_fmu(fmu_dir, model_identifier)))
    units = {unit.name for unit in description.unitDefinitions}
    for variable in description.modelVariables:
        if variable.type == "Real":
            assert variable.unit in units, variable.name
        if variable.causality == "output":
            assert variable.start is None, variable.name
        else:
            assert variable.start is not None, variable.name
