"""The mock FMUs (tests/python/mocks) have the committed interface of the FMUs they stand in
for, variable for variable, in their description and in the C macros their models use."""

from __future__ import annotations

import re
import sys
import zipfile
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO))

from cosim.modeldesc import parse_model_description, read_model_description  # noqa: E402
from mocks import interface_header, mock_model_description  # noqa: E402

COMMITTED = {"plant": REPO / "fmu_plant" / "modelDescription.xml",
             "controller": REPO / "fmu_controller" / "modelDescription.xml"}


def _interface(md):
    return {n: (v.value_reference, v.type, v.causality, v.variability, v.start) for n, v in md.variables.items()}


@pytest.mark.parametrize("role", ["plant", "controller"])
def test_description_is_the_committed_interface(role):
    real = read_model_description(COMMITTED[role])
    mock = parse_model_description(mock_model_description(role).encode())
    assert _interface(mock) == _interface(real)
    assert mock.model_identifier == f"mock_{role}" and mock.guid != real.guid
    # start values a user relies on (review: the hand-kept mock had adaptation_method = 1)
    if role == "controller":
        assert mock.variables["adaptation_method"].start == real.variables["adaptation_method"].start == 0
        assert [mock.variables[f"u_M[{j}]"].start for j in (1, 2, 3)] == [30.0, 30.0, 20.0]
    else:
        assert {"rtol", "atol", "max_substep"} <= set(mock.variables)


@pytest.mark.parametrize("role", ["plant", "controller"])
def test_header_macros_match_the_description(role):
    real = read_model_description(COMMITTED[role])
    header = interface_header(role)
    macros = dict(re.findall(r"^#define VR_(\w+) (\d+)$", header, re.M))
    for name, v in real.variables.items():
        base = name.split("[")[0]
        index = int(name[len(base) + 1:-1]) if "[" in name else 1
        assert int(macros[base]) + index - 1 == v.value_reference, name
    starts = {(a, int(vr)): value for a, vr, value in re.findall(r"\(m\)->([rib])\[(\d+)\] = ([^;]+);", header)}
    array = {"Real": "r", "Integer": "i", "Boolean": "b"}
    for name, v in real.variables.items():
        if v.start is not None:
            assert float(starts[array[v.type], v.value_reference]) == float(v.start), name


def test_built_fmus_carry_the_description(tmp_path):
    import shutil

    if shutil.which("gcc") is None and shutil.which("cc") is None:
        pytest.skip("no C compiler for the mock FMUs")
    from mocks import build_mock_fmus

    for fmu, role in zip(build_mock_fmus(tmp_path, "trivial"), ("plant", "controller")):
        with zipfile.ZipFile(fmu) as zf:
            assert zf.read("modelDescription.xml").decode() == mock_model_description(role)
            assert f"binaries/linux64/mock_{role}.so" in zf.namelist()
