"""Just enough of an FMI 2.0 ``modelDescription.xml`` for a master: names, types, value references.

Read with the standard library (xml.etree) straight from the ``.fmu`` zip or from a bare XML
file, so that a scenario can be checked against an FMU's parameters *before* anything is
extracted, loaded or instantiated.
"""

from __future__ import annotations

import re
import zipfile
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from pathlib import Path

#: The FMI 2.0 base types this project's FMUs use (String is not used).
BASE_TYPES = ("Real", "Integer", "Boolean")

_INDEXED = re.compile(r"^(?P<base>.+)\[(?P<index>\d+)\]$")


@dataclass(frozen=True)
class ScalarVariable:
    """One ``<ScalarVariable>``: what a master needs to set or get it."""

    name: str
    value_reference: int
    type: str  # "Real" | "Integer" | "Boolean"
    causality: str
    variability: str
    start: float | int | bool | None = None
    unit: str | None = None
    description: str = ""


@dataclass
class ModelDescription:
    """The parts of a model description the co-simulation driver uses."""

    model_identifier: str
    guid: str
    fmi_version: str
    variables: dict[str, ScalarVariable] = field(default_factory=dict)
    default_start: float | None = None
    default_stop: float | None = None
    default_step: float | None = None

    def parameters(self) -> dict[str, ScalarVariable]:
        """Variables with causality ``parameter`` (the ones a scenario may set)."""
        return {n: v for n, v in self.variables.items() if v.causality == "parameter"}

    def array_length(self, base: str) -> int:
        """Number of structured elements ``base[1]..base[n]`` (0 if ``base`` is not an array)."""
        n = 0
        while f"{base}[{n + 1}]" in self.variables:
            n += 1
        return n

    def vr(self, name: str) -> int:
        """Value reference of ``name``; KeyError naming the variable if it does not exist."""
        try:
            return self.variables[name].value_reference
        except KeyError:
            raise KeyError(f"{self.model_identifier}: no variable named {name!r}") from None


def _parse_start(type_name: str, text: str | None) -> float | int | bool | None:
    if text is None:
        return None
    if type_name == "Real":
        return float(text)
    if type_name == "Integer":
        return int(text)
    if type_name == "Boolean":
        return text.strip().lower() in ("true", "1")
    return None


def parse_model_description(xml_bytes: bytes) -> ModelDescription:
    """Parse the bytes of a ``modelDescription.xml``."""
    root = ET.fromstring(xml_bytes)
    cs = root.find("CoSimulation")
    if cs is None:
        raise ValueError("modelDescription.xml has no <CoSimulation> element: not a Co-Simulation FMU")
    md = ModelDescription(
        model_identifier=cs.get("modelIdentifier", ""),
        guid=root.get("guid", ""),
        fmi_version=root.get("fmiVersion", ""),
    )
    de = root.find("DefaultExperiment")
    if de is not None:
        md.default_start = float(de.get("startTime")) if de.get("startTime") else None
        md.default_stop = float(de.get("stopTime")) if de.get("stopTime") else None
        md.default_step = float(de.get("stepSize")) if de.get("stepSize") else None
    mv = root.find("ModelVariables")
    for sv in mv if mv is not None else []:
        type_el = next((child for child in sv if child.tag in BASE_TYPES), None)
        if type_el is None:
            continue  # String or unknown types: never set by this driver
        v = ScalarVariable(
            name=sv.get("name", ""),
            value_reference=int(sv.get("valueReference", "-1")),
            type=type_el.tag,
            causality=sv.get("causality", "local"),
            variability=sv.get("variability", "continuous"),
            start=_parse_start(type_el.tag, type_el.get("start")),
            unit=type_el.get("unit"),
            description=sv.get("description", ""),
        )
        md.variables[v.name] = v
    return md


class FmuFileError(ValueError):
    """An FMU file that cannot be used: not a zip, no readable description, no loadable binary."""


def read_model_description(path: str | Path) -> ModelDescription:
    """Read from an ``.fmu`` (zip), an extracted FMU directory, or a bare ``.xml`` file.

    FileNotFoundError if there is no such file; FmuFileError naming the file and what is wrong
    with it if it cannot be read as one of those."""
    path = Path(path)
    try:
        if path.is_dir():
            return parse_model_description((path / "modelDescription.xml").read_bytes())
        if path.suffix.lower() == ".xml":
            return parse_model_description(path.read_bytes())
        with zipfile.ZipFile(path) as zf:
            return parse_model_description(zf.read("modelDescription.xml"))
    except FileNotFoundError:
        if path.is_dir():
            raise FmuFileError(f"{path} is a folder without modelDescription.xml") from None
        raise
    except zipfile.BadZipFile:
        raise FmuFileError(f"{path} is not an FMU: not a zip archive") from None
    except KeyError:
        raise FmuFileError(f"{path} is not an FMU: the archive holds no modelDescription.xml") from None
    except ET.ParseError as e:
        raise FmuFileError(f"{path}: modelDescription.xml is not well-formed XML ({e})") from None
    except (ValueError, OSError) as e:
        raise FmuFileError(f"{path}: cannot read its model description: {e}") from None


def split_indexed(name: str) -> tuple[str, int | None]:
    """``'q0[2]'`` -> ``('q0', 2)``; ``'m2'`` -> ``('m2', None)``."""
    m = _INDEXED.match(name)
    if m:
        return m.group("base"), int(m.group("index"))
    return name, None
