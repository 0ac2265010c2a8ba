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


# ---- what `cargo fmu` puts into each FMI 3.0 archive -------------------------------------------

TERMINALS_ENTRY = "terminalsAndIcons/terminalsAndIcons.xml"


def _entries(model_identifier: str) -> dict[str, bytes]:
    with zipfile.ZipFile(require_fmi3_fmu(model_identifier)) as archive:
        return {name: archive.read(name) for name in archive.namelist()}


@pytest.mark.parametrize("model_identifier", FMU_IDS)
def test_archive_holds_exactly_the_fmi_3_layout(model_identifier: str) -> None:
    """FMI 3.0 section 2.5: the description, the binary under the x86_64-linux platform tuple,
    the documentation with its licenses, and the terminals file (committed, as the description)."""
    entries = _entries(model_identifier)
    assert sorted(entries) == sorted(["modelDescription.xml", f"binaries/x86_64-linux/{model_identifier}.so",
                                      "documentation/index.html", "documentation/licenses/license.txt",
                                      TERMINALS_ENTRY])
    committed = (REPO_ROOT / model_identifier / "fmi3" / "terminalsAndIcons.xml").read_bytes()
    assert entries[TERMINALS_ENTRY] == committed
    token = read_model_description(str(require_fmi3_fmu(model_identifier))).instantiationToken
    assert token in entries["documentation/index.html"].decode()
    licenses = entries["documentation/licenses/license.txt"].decode()
    assert licenses.startswith(f"Licenses of binaries/x86_64-linux/{model_identifier}.so")
    assert f"{model_identifier}_fmi3 0.1.0: MIT OR Apache-2.0" in licenses and "\nfmi3 0.1.0" in licenses
    assert "fmi2 0.1.0" not in licenses, "the FMI 2.0 runtime is not linked into an FMI 3.0 binary"


@pytest.mark.parametrize("model_identifier", FMU_IDS)
def test_binary_is_stripped_and_marked_nodelete(model_identifier: str, tmp_path: Path) -> None:
    """The shipped FMI 3.0 binary is stripped (no symbol table, a debug link) and stays mapped
    after dlclose (NODELETE: docs/interface.md, unloading), as the FMI 2.0 ones."""
    import subprocess

    so = tmp_path / f"{model_identifier}.so"
    so.write_bytes(_entries(model_identifier)[f"binaries/x86_64-linux/{model_identifier}.so"])
    dynamic = subprocess.run(["readelf", "-d", "-W", str(so)], capture_output=True, text=True, check=True).stdout
    flags_1 = next((ln for ln in dynamic.splitlines() if "(FLAGS_1)" in ln), "no FLAGS_1")
    assert "NODELETE" in flags_1.split(), flags_1
    sections = subprocess.run(["readelf", "-S", "-W", str(so)], capture_output=True, text=True, check=True).stdout
    assert ".symtab" not in sections and ".debug_info" not in sections and ".gnu_debuglink" in sections


def _terminals_schema():
    from lxml import etree
    import fmpy

    schema_dir = Path(fmpy.__file__).parent / "schema" / "fmi3"
    return etree.XMLSchema(etree.parse(str(schema_dir / "fmi3TerminalsAndIcons.xsd")))


@pytest.mark.parametrize("model_identifier", FMU_IDS)
def test_terminals_file_is_valid_against_the_fmi_3_schema(model_identifier: str) -> None:
    """Checked with the FMI 3.0 schema fmpy ships (fmi3TerminalsAndIcons.xsd and its includes)."""
    from lxml import etree

    schema = _terminals_schema()
    document = etree.fromstring(_entries(model_identifier)[TERMINALS_ENTRY])
    assert schema.validate(document), schema.error_log


def test_terminals_schema_check_can_fail() -> None:
    """The verdict above means something: a terminal without its required name is refused."""
    from lxml import etree

    schema = _terminals_schema()
    text = _entries("fmu_plant")[TERMINALS_ENTRY].decode().replace('name="measurements" ', "", 1)
    assert not schema.validate(etree.fromstring(text.encode()))


def _terminals(model_identifier: str) -> dict[str, tuple[str, str, list[tuple[str, str, str]]]]:
    """name -> (matchingRule, terminalKind, [(memberName, variableName, variableKind)])."""
    import xml.etree.ElementTree as ET

    root = ET.fromstring(_entries(model_identifier)[TERMINALS_ENTRY])
    return {t.get("name"): (t.get("matchingRule"), t.get("terminalKind"),
                            [(m.get("memberName"), m.get("variableName"), m.get("variableKind"))
                             for m in t.findall("TerminalMemberVariable")])
            for t in root.find("Terminals").findall("Terminal")}


def test_terminals_of_the_two_fmus_match_member_by_member() -> None:
    """A tool that connects terminals by the plug rule (FMI 3.0 section 2.4.9.3) connects every
    member of the plant's terminal to the same member of the controller's: same terminal names,
    rules and kinds, the same member names, and each member an output on one side and an input
    on the other, of the same shape."""
    plant, controller = _terminals("fmu_plant"), _terminals("fmu_controller")
    assert sorted(plant) == sorted(controller) == ["measurements", "voltages"]
    variables = {ident: {v.name: v for v in read_model_description(str(require_fmi3_fmu(ident))).modelVariables}
                 for ident in FMU_IDS}
    for name in plant:
        (rule_p, kind_p, members_p), (rule_c, kind_c, members_c) = plant[name], controller[name]
        assert rule_p == rule_c == "plug" and kind_p == kind_c
        assert sorted(m[0] for m in members_p) == sorted(m[0] for m in members_c)
        by_member = {m[0]: m for m in members_c}
        for member, var_p, var_kind in members_p:
            var_c = by_member[member][1]
            assert var_kind == by_member[member][2] == "signal"
            vp, vc = variables["fmu_plant"][var_p], variables["fmu_controller"][var_c]
            assert {vp.causality, vc.causality} == {"input", "output"}, (name, member)
            assert [d.start for d in vp.dimensions] == [d.start for d in vc.dimensions] == [3]
