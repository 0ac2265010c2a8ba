"""Scenario files: stop time, step size and the parameters that differ from the FMU defaults.

Format (TOML, read here with the standard library's ``tomllib`` and on the Rust side with
serde + the ``toml`` crate; see ``scenarios/README.md``)::

    name = "case2"
    description = "..."
    stop_time = 25.0
    step_size = 1e-4
    [plant]
    q0 = [-0.1, 0.1, -0.1]      # an array expands to q0[1], q0[2], q0[3]
    enable_dr = true            # Boolean parameter
    [controller]
    "k1[1]" = 30.0              # one element of an array: quoted structured name

Every name is checked against the ``parameter`` variables of the FMU's modelDescription.xml,
and every value against the variable's type (Real: a number, Integer: an integer, Boolean:
true/false; an array must have exactly as many elements as the FMU has ``name[i]``). All of
it happens before any FMU is extracted or instantiated: :func:`resolve` raises
:class:`ScenarioError` listing every problem, naming it, with close matches.
"""

from __future__ import annotations

import copy
import difflib
import json
import math
import tomllib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from .modeldesc import ModelDescription, ScalarVariable, split_indexed

#: The two units of the closed loop, as sections of a scenario file.
UNITS = ("plant", "controller")
#: Top-level keys of a scenario file and their Python types.
TOP_LEVEL = {"name": str, "description": str, "stop_time": float, "step_size": float}

#: Where the project's scenario files live (repo root / scenarios).
SCENARIO_DIR = Path(__file__).resolve().parent.parent / "scenarios"
BUILTIN_CASES = ("case1", "case2")

Value = float | int | bool | list


class ScenarioError(ValueError):
    """A scenario (file or --set) that cannot be applied; the message lists every problem."""


@dataclass
class Scenario:
    """What one run needs besides the FMUs. ``plant``/``controller`` hold entries as written
    (arrays not yet expanded), in order: a later entry overrides an earlier one. A stop time or
    step size that is None is the FMUs' (their DefaultExperiment, :func:`with_default_experiment`)."""

    name: str = "scenario"
    description: str = ""
    stop_time: float | None = None
    step_size: float | None = None
    plant: dict[str, Value] = field(default_factory=dict)
    controller: dict[str, Value] = field(default_factory=dict)
    source: str = "<defaults>"

    def section(self, unit: str) -> dict[str, Value]:
        return self.plant if unit == "plant" else self.controller


def _as_float(key: str, value: Any) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ScenarioError(f"{key}: expected a number, got {value!r}")
    x = float(value)
    if not math.isfinite(x) or x <= 0.0:
        raise ScenarioError(f"{key}: must be a finite number > 0, got {value!r}")
    return x


def _name_problem(name: str) -> str | None:
    """Why ``name`` cannot name a run (it becomes a folder and file name), or None."""
    if not name.strip():
        return "name: must not be empty"
    if name in (".", "..") or any(c in name for c in '/\\\0') or name != name.strip():
        return (f"name: {name!r} cannot be a folder name (no '/', '\\', leading or trailing spaces, "
                f"'.' or '..')")
    return None


def _step_exceeds_stop(sc: Scenario) -> bool:
    return sc.step_size is not None and sc.stop_time is not None and sc.step_size > sc.stop_time


def scenario_from_dict(data: dict[str, Any], source: str = "<dict>") -> Scenario:
    """Build a :class:`Scenario` from parsed TOML, refusing unknown keys and sections."""
    problems: list[str] = []
    sc = Scenario(source=source)
    for key, value in data.items():
        if key in UNITS:
            if not isinstance(value, dict):
                problems.append(f"[{key}] must be a table of parameter = value")
                continue
            sc.section(key).update(value)
        elif key in TOP_LEVEL:
            try:
                if TOP_LEVEL[key] is float:
                    setattr(sc, key, _as_float(key, value))
                elif not isinstance(value, str):
                    problems.append(f"{key}: expected a string, got {value!r}")
                elif key == "name" and _name_problem(value):
                    problems.append(_name_problem(value))
                else:
                    setattr(sc, key, value)
            except ScenarioError as e:
                problems.append(str(e))
        else:
            close = difflib.get_close_matches(key, [*TOP_LEVEL, *UNITS], n=3, cutoff=0.5)
            hint = f" (did you mean {', '.join(close)}?)" if close else ""
            problems.append(
                f"unknown top-level key {key!r}{hint}; allowed: {', '.join(TOP_LEVEL)}, "
                f"[plant], [controller]"
            )
    if "name" not in data and source not in ("<dict>", "<defaults>"):
        sc.name = Path(source).stem
    if _step_exceeds_stop(sc):
        problems.append(f"step_size {sc.step_size} is larger than stop_time {sc.stop_time}")
    if problems:
        raise ScenarioError(f"scenario {source}:\n  " + "\n  ".join(problems))
    return sc


def load_scenario(path: str | Path) -> Scenario:
    """Read a scenario TOML file."""
    path = Path(path)
    try:
        data = tomllib.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise ScenarioError(f"scenario file {path} not found") from None
    except IsADirectoryError:
        raise ScenarioError(f"scenario file {path} is a folder, not a TOML file") from None
    except OSError as e:
        raise ScenarioError(f"scenario file {path} cannot be read: {e.strerror or e}") from None
    except UnicodeDecodeError as e:
        raise ScenarioError(f"scenario file {path} is not UTF-8 text ({e.reason} at byte {e.start})") from None
    except tomllib.TOMLDecodeError as e:
        raise ScenarioError(f"scenario file {path} is not valid TOML: {e}") from None
    return scenario_from_dict(data, source=str(path))


def builtin_scenario(case: str) -> Scenario:
    """``case1`` or ``case2`` from the project's scenarios/ folder."""
    if case not in BUILTIN_CASES:
        raise ScenarioError(f"unknown case {case!r}; built-in cases: {', '.join(BUILTIN_CASES)}")
    return load_scenario(SCENARIO_DIR / f"{case}.toml")


def _parse_value(text: str) -> Any:
    """A ``--set`` value in TOML syntax: 30, 5e-5, true, [1, 2, 3], "text"."""
    try:
        return tomllib.loads(f"v = {text}")["v"]
    except tomllib.TOMLDecodeError:
        raise ScenarioError(
            f"value {text!r} is not a TOML value (write numbers like 30 or 5e-5, true/false, "
            f"or an array [a, b, c])"
        ) from None


def apply_set(scenario: Scenario, assignment: str) -> Scenario:
    """Return a copy of ``scenario`` with one ``--set KEY=VALUE`` applied.

    KEY is ``step_size``, ``stop_time``, ``name``, ``description``, or ``plant.NAME`` /
    ``controller.NAME`` where NAME is a structured name (``k1[1]``) or an array base (``k1``).
    """
    if "=" not in assignment:
        raise ScenarioError(f"--set {assignment!r}: expected KEY=VALUE")
    key, text = (s.strip() for s in assignment.split("=", 1))
    sc = copy.deepcopy(scenario)
    if key in TOP_LEVEL:
        if TOP_LEVEL[key] is str:
            if key == "name" and _name_problem(text):
                raise ScenarioError(f"--set {assignment!r}: {_name_problem(text)}")
            setattr(sc, key, text)
        else:
            setattr(sc, key, _as_float(f"--set {key}", _parse_value(text)))
        if _step_exceeds_stop(sc):
            raise ScenarioError(f"--set {assignment}: step_size {sc.step_size} > stop_time {sc.stop_time}")
        return sc
    unit, dot, name = key.partition(".")
    if not dot or unit not in UNITS or not name:
        raise ScenarioError(
            f"--set {assignment!r}: KEY must be one of {', '.join(TOP_LEVEL)} or "
            f"plant.NAME / controller.NAME (e.g. controller.k1[1]=30)"
        )
    section = sc.section(unit)
    section.pop(name, None)  # re-insert at the end: the command line overrides the file
    section[name] = _parse_value(text)
    return sc


def _show(value: Any) -> str:
    """A value as it is written in TOML (true, 1.0, [1, 2])."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, list):
        return "[" + ", ".join(_show(v) for v in value) + "]"
    return json.dumps(value) if isinstance(value, str) else repr(value)


def _type_problem(var: ScalarVariable, value: Any) -> str | None:
    """Why ``value`` cannot be given to ``var``, or None if it can."""
    if var.type == "Boolean":
        return None if isinstance(value, bool) else f"expected a Boolean (true/false), got {_show(value)}"
    if isinstance(value, bool):
        return f"expected {'an Integer' if var.type == 'Integer' else 'a Real (number)'}, got {_show(value)} (a Boolean)"
    if var.type == "Integer":
        return None if isinstance(value, int) else f"expected an Integer, got {_show(value)}"
    if var.type == "Real":
        if not isinstance(value, (int, float)):
            return f"expected a Real (number), got {_show(value)}"
        if not math.isfinite(float(value)):
            return f"expected a finite Real, got {_show(value)}"
        return None
    return f"type {var.type} cannot be set from a scenario"


def _close_matches(name: str, md: ModelDescription) -> str:
    params = md.parameters()
    bases = sorted({split_indexed(n)[0] for n in params})
    candidates = sorted(set(params) | set(bases))
    close = difflib.get_close_matches(name, candidates, n=4, cutoff=0.6)
    if not close:
        base = split_indexed(name)[0]
        close = [c for c in candidates if c.startswith(base[:2])][:4]
    return f"; close matches: {', '.join(close)}" if close else ""


def resolve(
    scenario: Scenario, descriptions: dict[str, ModelDescription]
) -> dict[str, list[tuple[ScalarVariable, Value]]]:
    """Expand arrays and check every entry against the FMUs' parameters and types.

    ``descriptions`` maps ``"plant"``/``"controller"`` to the unit's model description.
    Returns, per unit, the (variable, value) pairs to set, in order, a later one for the same
    variable replacing the earlier one. Raises :class:`ScenarioError` listing every problem.
    """
    problems: list[str] = []
    out: dict[str, list[tuple[ScalarVariable, Value]]] = {}
    for unit in UNITS:
        md = descriptions[unit]
        params = md.parameters()
        chosen: dict[str, tuple[ScalarVariable, Value]] = {}
        for name, value in scenario.section(unit).items():
            where = f"{unit}.{name}"
            if isinstance(value, list):
                n = md.array_length(name)
                if n == 0:
                    why = "is a scalar" if name in params else "is not an array parameter"
                    problems.append(
                        f"{where}: an array was given but {name!r} {why} of {md.model_identifier}"
                        + _close_matches(name, md)
                    )
                    continue
                if len(value) != n:
                    problems.append(f"{where}: array of length {len(value)}, {md.model_identifier} has {name}[1]..{name}[{n}] (length {n})")
                    continue
                items = [(f"{name}[{i + 1}]", v) for i, v in enumerate(value)]
            else:
                n = md.array_length(name)
                if n > 0 and name not in md.variables:
                    problems.append(
                        f"{where}: {name!r} is an array of {n} in {md.model_identifier}: give "
                        f"{name} = [{', '.join(['…'] * n)}] or \"{name}[i]\" = value"
                    )
                    continue
                items = [(name, value)]
            for scalar_name, v in items:
                var = md.variables.get(scalar_name)
                if var is None:
                    problems.append(
                        f"{unit}.{scalar_name}: no parameter named {scalar_name!r} in "
                        f"{md.model_identifier}'s modelDescription.xml" + _close_matches(scalar_name, md)
                    )
                    continue
                if var.causality != "parameter":
                    problems.append(
                        f"{unit}.{scalar_name}: {scalar_name!r} is an {var.causality} of "
                        f"{md.model_identifier}, not a parameter" + _close_matches(scalar_name, md)
                    )
                    continue
                why = _type_problem(var, v)
                if why:
                    problems.append(f"{unit}.{scalar_name} ({var.type}): {why}")
                    continue
                chosen.pop(scalar_name, None)
                chosen[scalar_name] = (var, float(v) if var.type == "Real" else v)
        out[unit] = list(chosen.values())
    if problems:
        raise ScenarioError(f"scenario {scenario.name!r} ({scenario.source}) refused:\n  " + "\n  ".join(problems))
    return out


def with_default_experiment(scenario: Scenario, descriptions: dict[str, ModelDescription]) -> Scenario:
    """``scenario`` with a stop time and step size: its own, or else the FMUs' DefaultExperiment
    (the two FMUs must agree). ScenarioError if neither gives one."""
    sc = copy.copy(scenario)
    for key, attribute, xml in (("stop_time", "default_stop", "stopTime"), ("step_size", "default_step", "stepSize")):
        if getattr(sc, key) is not None:
            continue
        declared = {unit: getattr(md, attribute) for unit, md in descriptions.items() if getattr(md, attribute)}
        if not declared:
            raise ScenarioError(f"scenario {sc.name!r} ({sc.source}) has no {key}, and neither FMU declares a "
                                f"DefaultExperiment {xml}: set {key}")
        if len(set(declared.values())) > 1:
            raise ScenarioError(f"scenario {sc.name!r} ({sc.source}) has no {key}, and the FMUs' DefaultExperiment "
                                f"{xml} differ (" + ", ".join(f"{u} {v:g}" for u, v in declared.items())
                                + f"): set {key}")
        setattr(sc, key, next(iter(declared.values())))
    if _step_exceeds_stop(sc):
        raise ScenarioError(f"scenario {sc.name!r} ({sc.source}): step_size {sc.step_size:g} s is larger than "
                            f"stop_time {sc.stop_time:g} s")
    return sc


def effective_parameters(
    resolved: dict[str, list[tuple[ScalarVariable, Value]]], descriptions: dict[str, ModelDescription]
) -> dict[str, dict[str, Value]]:
    """Every parameter of each unit with the value a run uses: start value, or the override."""
    eff: dict[str, dict[str, Value]] = {}
    for unit, md in descriptions.items():
        values = {n: v.start for n, v in md.parameters().items()}
        values.update({var.name: val for var, val in resolved.get(unit, [])})
        eff[unit] = values
    return eff


def scenario_to_toml(sc: Scenario) -> str:
    """Write a scenario back in the documented format (used to save what a run used)."""

    def fmt(v: Value) -> str:
        if isinstance(v, bool):
            return "true" if v else "false"
        if isinstance(v, list):
            return "[" + ", ".join(fmt(x) for x in v) + "]"
        if isinstance(v, float):
            return repr(v)
        return str(v)

    def key(k: str) -> str:
        return k if k.replace("_", "").isalnum() else f'"{k}"'

    lines = [f"name = {json.dumps(sc.name)}", f"description = {json.dumps(sc.description)}"]
    lines += [f"{key} = {getattr(sc, key)!r}" for key in ("stop_time", "step_size") if getattr(sc, key) is not None]
    for unit in UNITS:
        lines.append(f"\n[{unit}]")
        lines += [f"{key(k)} = {fmt(v)}" for k, v in sc.section(unit).items()]
    return "\n".join(lines) + "\n"
