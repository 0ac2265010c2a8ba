"""Just enough of an FMI 3.0 ``modelDescription.xml`` for a master: array variables, their value
references and shapes, and the per-element view that scenarios are read against.

A scenario names elements the FMI 2.0 way (``k1[1]``, ``q0`` as three elements; one reading of
a scenario for every master, ``cosim.scenario``). FMI 3.0 gives a per-joint quantity as one
array variable (``k1``, ``<Dimension start="3"/>``, row-major), so :class:`ModelDescription3` is
an FMI 2.0-style :class:`~cosim.modeldesc.ModelDescription` whose ``variables`` are the
elements, named ``name[i]`` (``name[i,j]`` for a matrix) with FMI 2.0 base types (Float64 ->
Real, Boolean -> Boolean, Int64 and Enumeration -> Integer), plus the array variables
themselves and the map from an element's name to (variable, flat index). Read with the
standard library straight from the ``.fmu`` zip, before anything is extracted or loaded.
"""

from __future__ import annotations

import itertools
import math
import xml.etree.ElementTree as ET
import zipfile
from dataclasses import dataclass, field
from pathlib import Path

from .modeldesc import FmuFileError, ModelDescription, ScalarVariable

#: FMI 3.0 variable elements this driver sets or gets, and the FMI 2.0 base type of an element.
BASE_TYPES = {"Float64": "Real", "Boolean": "Boolean", "Int64": "Integer", "Enumeration": "Integer"}


@dataclass(frozen=True)
class Fmi3Variable:
    """One FMI 3.0 variable (a scalar when ``shape`` is empty)."""

    name: str
    value_reference: int
    type: str  # "Float64" | "Boolean" | "Int64" | "Enumeration"
    causality: str
    variability: str
    shape: tuple[int, ...] = ()
    start: tuple[float | int | bool, ...] | None = None  # every element, row-major
    unit: str | None = None
    description: str = ""

    @property
    def size(self) -> int:
        return math.prod(self.shape)

    def element_names(self) -> list[str]:
        """The FMI 2.0 structured names of the elements, in row-major order."""
        if not self.shape:
            return [self.name]
        return [f"{self.name}[{','.join(str(i + 1) for i in index)}]"
                for index in itertools.product(*(range(n) for n in self.shape))]


@dataclass
class ModelDescription3(ModelDescription):
    """An FMI 3.0 description: ``variables`` holds the elements (see the module docstring);
    ``guid`` is the instantiation token."""

    arrays: dict[str, Fmi3Variable] = field(default_factory=dict)
    #: element name -> (variable name, flat row-major index)
    elements: dict[str, tuple[str, int]] = field(default_factory=dict)
    has_event_mode: bool = False

    def variable_of(self, element: str) -> tuple[Fmi3Variable, int]:
        """The variable holding ``element`` and the element's index in it."""
        try:
            name, index = self.elements[element]
        except KeyError:
            raise KeyError(f"{self.model_identifier}: no variable element named {element!r}") from None
        return self.arrays[name], index


def _parse_starts(type_name: str, text: str | None, name: str) -> tuple | None:
    if text is None:
        return None
    words = text.split()
    if type_name == "Float64":
        return tuple(float(w) for w in words)
    if type_name == "Boolean":
        values = []
        for w in words:
            if w not in ("true", "false", "1", "0"):
                raise ValueError(f"{name}: Boolean start value {w!r} is not true or false")
            values.append(w in ("true", "1"))
        return tuple(values)
    return tuple(int(w) for w in words)


def _shape(sv: ET.Element, name: str) -> tuple[int, ...]:
    dims = []
    for dim in sv.findall("Dimension"):
        if dim.get("start") is None:
            raise ValueError(f"{name}: an array dimension given by a structural parameter "
                             f"(valueReference {dim.get('valueReference')}) is not supported by this driver")
        n = int(dim.get("start"))
        if n < 1:
            raise ValueError(f"{name}: array dimension {n} must be at least 1")
        dims.append(n)
    return tuple(dims)


def parse_model_description3(xml_bytes: bytes) -> ModelDescription3:
    """Parse the bytes of an FMI 3.0 ``modelDescription.xml``."""
    root = ET.fromstring(xml_bytes)
    version = root.get("fmiVersion", "")
    if not version.startswith("3."):
        raise ValueError(f"fmiVersion is {version!r}, not 3.0: this is not an FMI 3.0 description")
    cs = root.find("CoSimulation")
    if cs is None:
        raise ValueError("modelDescription.xml has no <CoSimulation> element: not a Co-Simulation FMU")
    md = ModelDescription3(
        model_identifier=cs.get("modelIdentifier", ""),
        guid=root.get("instantiationToken", ""),
        fmi_version=version,
        has_event_mode=cs.get("hasEventMode", "false") == "true",
    )
    de = root.find("DefaultExperiment")
    if de is not None:
        md.default_start = float(de.get("startTime")) if de.get("startTime") else None
        md.default_stop = float(de.get("stopTime")) if de.get("stopTime") else None
        md.default_step = float(de.get("stepSize")) if de.get("stepSize") else None
    mv = root.find("ModelVariables")
    for sv in mv if mv is not None else []:
        if sv.tag not in BASE_TYPES:
            continue  # types this driver never sets or gets (Float32, String, Clock, ...)
        name = sv.get("name", "")
        shape = _shape(sv, name)
        var = Fmi3Variable(
            name=name,
            value_reference=int(sv.get("valueReference", "-1")),
            type=sv.tag,
            causality=sv.get("causality", "local"),
            variability=sv.get("variability", "discrete" if sv.tag != "Float64" else "continuous"),
            shape=shape,
            start=_parse_starts(sv.tag, sv.get("start"), name),
            unit=sv.get("unit"),
            description=sv.get("description", ""),
        )
        if var.start is not None and len(var.start) != var.size:
            raise ValueError(f"{name}: {len(var.start)} start values for {var.size} elements")
        md.arrays[name] = var
        for index, element in enumerate(var.element_names()):
            md.elements[element] = (name, index)
            md.variables[element] = ScalarVariable(
                name=element,
                value_reference=var.value_reference,
                type=BASE_TYPES[var.type],
                causality=var.causality,
                variability=var.variability,
                start=var.start[index] if var.start is not None else None,
                unit=var.unit,
                description=var.description,
            )
    return md


def read_model_description3(path: str | Path) -> ModelDescription3:
    """Read from an FMI 3.0 ``.fmu`` (zip), an extracted FMU folder or a bare ``.xml`` file.

    FileNotFoundError if there is no such file; FmuFileError naming the file and what is wrong
    with it otherwise (an FMI 2.0 FMU included)."""
    path = Path(path)
    try:
        if path.is_dir():
            data = (path / "modelDescription.xml").read_bytes()
        elif path.suffix.lower() == ".xml":
            data = path.read_bytes()
        else:
            with zipfile.ZipFile(path) as zf:
                data = zf.read("modelDescription.xml")
        return parse_model_description3(data)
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
