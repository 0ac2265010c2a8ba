"""Uncertainty files: which parameters of a base scenario are random, and how each run draws them.

Format (TOML; documented in ``scenarios/README.md``)::

    description = "..."                         # optional
    [plant]
    m2 = { relative = 0.2 }                     # uniform on [b - 0.2|b|, b + 0.2|b|], b = the base value
    KN = { relative = 0.2 }                     # an array base: every element, each drawn on its own
    "q0[2]" = { uniform = [-0.5, 0.5] }
    q0 = { inside_bounds = 0.9 }                # xi0,i uniform in (-0.9, 0.9), q0,i from the run's bounds
    enable_dr = { choice = [true, false] }      # one of the values, equally likely
    [controller]
    Gamma1 = { log_uniform = [10.0, 1000.0] }
    "k1[1]" = { normal = [3.0, 0.5], within = [2.0, 4.0] }   # truncated normal
    [experiment]
    step_size = { log_uniform = [1e-4, 1e-3] }
    stop_time = { uniform = [5.0, 10.0] }

Each run's values depend on (seed, run index) only: run r draws from its own generator,
``PCG64(SeedSequence(seed, spawn_key=(r,)))``, one uniform number per uncertain scalar in the
file's order (array elements in index order), each turned into the parameter's value by the
inverse of its distribution function. Adding runs or changing how many workers run them cannot
change a run's values.

Checks, before anything runs: the file's shape and every distribution's numbers here; names and
types against the model descriptions (:func:`resolve_uncertainty`); and the values at the two
ends of every range by the FMUs themselves (:mod:`cosim.montecarlo.precheck`).
"""

from __future__ import annotations

import copy
import math
import tomllib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ..modeldesc import ModelDescription, ScalarVariable, split_indexed
from ..scenario import ScenarioError, Scenario, Value, _close_matches, effective_parameters, resolve

#: The tables of an uncertainty file: the two units and the experiment.
SECTIONS = ("plant", "controller", "experiment")
EXPERIMENT_KEYS = ("step_size", "stop_time")
#: The distributions, with the shape of their value.
DISTRIBUTIONS = ("uniform", "log_uniform", "normal", "relative", "inside_bounds", "choice")
#: inside_bounds is defined for the initial positions only.
INSIDE_BOUNDS_BASE = "q0"


class UncertaintyError(ScenarioError):
    """An uncertainty file that cannot be used; the message lists every problem."""


@dataclass(frozen=True)
class Distribution:
    """One distribution as written in the file."""

    kind: str
    args: tuple[Any, ...]
    within: tuple[float, float] | None = None

    def describe(self) -> str:
        """As written in the file: ``uniform = [0.8, 1.2]``."""
        if self.kind == "normal":
            return f"normal = [{self.args[0]:g}, {self.args[1]:g}], within = [{self.within[0]:g}, {self.within[1]:g}]"
        if self.kind in ("uniform", "log_uniform"):
            return f"{self.kind} = [{self.args[0]:g}, {self.args[1]:g}]"
        if self.kind == "choice":
            return "choice = [" + ", ".join(_show(v) for v in self.args) + "]"
        return f"{self.kind} = {self.args[0]:g}"

    def to_dict(self) -> dict[str, Any]:
        if self.kind == "normal":
            return {"normal": list(self.args), "within": list(self.within)}
        if self.kind in ("uniform", "log_uniform", "choice"):
            return {self.kind: list(self.args)}
        return {self.kind: self.args[0]}


@dataclass(frozen=True)
class Uncertain:
    """One uncertain scalar: ``section`` (plant, controller, experiment), its scalar name, the
    key of the file it came from, its distribution, and its base value (after --set)."""

    section: str
    name: str
    key: str
    dist: Distribution
    base: Value
    type: str  # Real, Integer, Boolean

    @property
    def column(self) -> str:
        """Its column in runs.parquet: ``plant.q0[1]``, ``experiment.step_size``."""
        return f"{self.section}.{self.name}"


@dataclass
class UncertaintySpec:
    """A parsed uncertainty file (names not yet checked against the FMUs)."""

    source: str
    description: str = ""
    entries: dict[str, dict[str, Distribution]] = field(default_factory=dict)  # section -> key -> dist

    def to_dict(self) -> dict[str, Any]:
        return {"description": self.description,
                **{s: {k: d.to_dict() for k, d in self.entries.get(s, {}).items()} for s in SECTIONS}}


def _show(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    return repr(v)


def _number(x: Any) -> bool:
    return isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(float(x))


def _pair(where: str, kind: str, v: Any, problems: list[str]) -> tuple[float, float] | None:
    if not (isinstance(v, list) and len(v) == 2 and all(_number(x) for x in v)):
        problems.append(f"{where}: {kind} takes two finite numbers [low, high], got {v!r}")
        return None
    return float(v[0]), float(v[1])


def parse_distribution(where: str, value: Any, problems: list[str]) -> Distribution | None:
    """One ``{ kind = ... }`` inline table; None (with the problem appended) if it is not one."""
    if not isinstance(value, dict):
        problems.append(f"{where}: expected a distribution like {{ uniform = [low, high] }} or "
                        f"{{ relative = 0.2 }}, got {value!r}")
        return None
    kinds = [k for k in value if k in DISTRIBUTIONS]
    unknown = [k for k in value if k not in DISTRIBUTIONS and k != "within"]
    if unknown or len(kinds) != 1:
        problems.append(f"{where}: give exactly one of {', '.join(DISTRIBUTIONS)} (and `within` with normal), "
                        f"got {', '.join(value) or 'an empty table'}")
        return None
    kind = kinds[0]
    v = value[kind]
    if "within" in value and kind != "normal":
        problems.append(f"{where}: `within` belongs to normal only")
        return None
    if kind in ("uniform", "log_uniform"):
        p = _pair(where, kind, v, problems)
        if p is None:
            return None
        low, high = p
        if not low < high:
            problems.append(f"{where}: {kind} [{low:g}, {high:g}] needs low < high (a fixed value is a --set)")
            return None
        if kind == "log_uniform" and low <= 0:
            problems.append(f"{where}: log_uniform [{low:g}, {high:g}] needs 0 < low")
            return None
        return Distribution(kind, (low, high))
    if kind == "normal":
        p = _pair(where, "normal", v, problems)
        if p is None:
            return None
        mean, std = p
        if std <= 0:
            problems.append(f"{where}: normal [mean, std] needs std > 0, got std = {std:g}")
            return None
        if "within" not in value:
            problems.append(f"{where}: normal needs `within = [low, high]` (the truncation; it is also the range "
                            f"the FMUs are asked about)")
            return None
        w = _pair(where + " within", "within", value["within"], problems)
        if w is None:
            return None
        if not w[0] < w[1]:
            problems.append(f"{where}: within [{w[0]:g}, {w[1]:g}] needs low < high")
            return None
        if max((w[0] - mean) / std, (mean - w[1]) / std) > 30:
            problems.append(f"{where}: within [{w[0]:g}, {w[1]:g}] lies more than 30 std from the mean {mean:g}: "
                            f"the truncated normal has no probability there")
            return None
        return Distribution(kind, (mean, std), w)
    if kind in ("relative", "inside_bounds"):
        if not _number(v):
            problems.append(f"{where}: {kind} takes one finite number, got {v!r}")
            return None
        r = float(v)
        if kind == "relative" and r <= 0:
            problems.append(f"{where}: relative = {r:g} must be > 0")
            return None
        if kind == "inside_bounds" and not 0 < r <= 1:
            problems.append(f"{where}: inside_bounds = {r:g} must be in (0, 1] (a fraction of the distance "
                            f"to the bound: |xi0| < 1 is inside)")
            return None
        return Distribution(kind, (r,))
    # choice
    if not (isinstance(v, list) and len(v) >= 2):
        problems.append(f"{where}: choice takes a list of at least two values, got {v!r}")
        return None
    if len(set(map(repr, v))) != len(v):
        problems.append(f"{where}: choice lists a value twice: {v!r}")
        return None
    return Distribution(kind, tuple(v))


def uncertainty_from_dict(data: dict[str, Any], source: str) -> UncertaintySpec:
    problems: list[str] = []
    spec = UncertaintySpec(source=source)
    for key, value in data.items():
        if key == "description":
            if isinstance(value, str):
                spec.description = value
            else:
                problems.append(f"description: expected a string, got {value!r}")
        elif key in SECTIONS:
            if not isinstance(value, dict):
                problems.append(f"[{key}] must be a table of name = {{ distribution }}")
                continue
            section = spec.entries.setdefault(key, {})
            for name, dist in value.items():
                where = f"{key}.{name}"
                if key == "experiment" and name not in EXPERIMENT_KEYS:
                    problems.append(f"{where}: [experiment] takes {' and '.join(EXPERIMENT_KEYS)} only")
                    continue
                d = parse_distribution(where, dist, problems)
                if d is not None:
                    section[name] = d
        else:
            problems.append(f"unknown top-level key {key!r}; allowed: description, "
                            + ", ".join(f"[{s}]" for s in SECTIONS))
    if problems:
        raise UncertaintyError(f"uncertainty file {source}:\n  " + "\n  ".join(problems))
    if not any(spec.entries.values()):
        raise UncertaintyError(f"uncertainty file {source} names no uncertain parameter: nothing would vary")
    return spec


def load_uncertainty(path: str | Path) -> UncertaintySpec:
    path = Path(path)
    try:
        data = tomllib.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise UncertaintyError(f"uncertainty file {path} not found") from None
    except IsADirectoryError:
        raise UncertaintyError(f"uncertainty file {path} is a folder, not a TOML file") from None
    except OSError as e:
        raise UncertaintyError(f"uncertainty file {path} cannot be read: {e.strerror or e}") from None
    except UnicodeDecodeError as e:
        raise UncertaintyError(f"uncertainty file {path} is not UTF-8 text ({e.reason} at byte {e.start})") from None
    except tomllib.TOMLDecodeError as e:
        raise UncertaintyError(f"uncertainty file {path} is not valid TOML: {e}") from None
    return uncertainty_from_dict(data, str(path))


# ---------------------------------------------------------------------------------------------
# Names against the FMUs, base values, and the range each scalar can take
# ---------------------------------------------------------------------------------------------


def set_scalars(sets: list[str], descriptions: dict[str, ModelDescription]) -> set[str]:
    """The columns (``plant.q0[1]``, ``experiment.step_size``) that ``--set`` assignments fix: an
    array base fixes every element."""
    fixed: set[str] = set()
    for assignment in sets:
        key = assignment.split("=", 1)[0].strip()
        if key in EXPERIMENT_KEYS:
            fixed.add(f"experiment.{key}")
            continue
        unit, _, name = key.partition(".")
        if unit in descriptions:
            n = descriptions[unit].array_length(name)
            names = [f"{name}[{i}]" for i in range(1, n + 1)] if n and name not in descriptions[unit].variables \
                else [name]
            fixed.update(f"{unit}.{x}" for x in names)
    return fixed


def _check_type(where: str, var: ScalarVariable, d: Distribution, problems: list[str]) -> bool:
    if d.kind == "choice":
        bad = [v for v in d.args if not (isinstance(v, bool) if var.type == "Boolean" else
                                         (isinstance(v, int) and not isinstance(v, bool)) if var.type == "Integer"
                                         else _number(v))]
        if bad:
            problems.append(f"{where} ({var.type}): choice values {', '.join(_show(v) for v in bad)} are not "
                            f"{var.type} values")
            return False
        return True
    if var.type != "Real":
        problems.append(f"{where} is {var.type}: only {{ choice = [...] }} applies to it ({d.kind} is for Reals)")
        return False
    return True


def resolve_uncertainty(spec: UncertaintySpec, base: Scenario, descriptions: dict[str, ModelDescription],
                        fixed_by_set: set[str]) -> list[Uncertain]:
    """Every uncertain scalar with its base value, in the file's order; UncertaintyError listing
    every unknown name, wrong type, key also given by --set, or unusable base value.

    ``base`` must have its stop time and step size (``with_default_experiment``)."""
    problems: list[str] = []
    out: list[Uncertain] = []
    effective = effective_parameters(resolve(base, descriptions), descriptions)
    seen: dict[str, str] = {}
    for section in SECTIONS:
        for key, d in spec.entries.get(section, {}).items():
            where = f"{section}.{key}"
            if section == "experiment":
                scalars = [(key, None)]
            else:
                md = descriptions[section]
                params = md.parameters()
                n = md.array_length(key)
                if key in params:
                    scalars = [(key, params[key])]
                elif n and all(f"{key}[{i}]" in params for i in range(1, n + 1)):
                    scalars = [(f"{key}[{i}]", params[f"{key}[{i}]"]) for i in range(1, n + 1)]
                else:
                    what = f"is an {md.variables[key].causality}, not a parameter," if key in md.variables else \
                        "is not a parameter"
                    problems.append(f"{where}: {key!r} {what} of {md.model_identifier}"
                                    + _close_matches(key, md))
                    continue
            if d.kind == "inside_bounds" and not (section == "plant" and split_indexed(key)[0] == INSIDE_BOUNDS_BASE):
                problems.append(f"{where}: inside_bounds is for the plant's initial positions q0 only")
                continue
            for name, var in scalars:
                column = f"{section}.{name}"
                if column in seen:
                    problems.append(f"{where}: {name} is uncertain twice (also by {seen[column]})")
                    continue
                seen[column] = where
                if column in fixed_by_set:
                    problems.append(f"{where}: {name} is both --set and uncertain: drop one of them")
                    continue
                if section == "experiment":
                    b: Value = getattr(base, name)
                    typ = "Real"
                    if d.kind == "choice" and not all(_number(v) for v in d.args):
                        problems.append(f"{where}: choice values must be numbers of seconds")
                        continue
                else:
                    if not _check_type(where if len(scalars) == 1 else f"{where} ({name})", var, d, problems):
                        break
                    b, typ = effective[section][name], var.type
                if d.kind == "relative" and b == 0:
                    problems.append(f"{where}: relative needs a base value other than 0 ({name} is 0 after --set): "
                                    f"use {{ uniform = [low, high] }}")
                    continue
                out.append(Uncertain(section, name, key, d, b, typ))
    if any(u.dist.kind == "inside_bounds" for u in out) and effective["controller"].get("external_reference"):
        problems.append("plant.q0: inside_bounds needs the controller's built-in reference (external_reference is "
                        "true: the bounds at t = 0 are the master's inputs)")
    if problems:
        raise UncertaintyError(f"uncertainty file {spec.source} refused:\n  " + "\n  ".join(problems))
    return out


def bound_parameters(values: dict[str, dict[str, Value]], joint: int) -> tuple[float, float, float]:
    """(a_u, a_l, a_o) of joint ``joint`` (1-based) from a run's controller parameters."""
    c = values["controller"]
    return float(c[f"a_u[{joint}]"]), float(c[f"a_l[{joint}]"]), float(c[f"a_o[{joint}]"])


def q0_from_xi0(xi0: float, a_u: float, a_l: float, a_o: float) -> float:
    """The initial position whose barrier coordinate at t = 0 is xi0 (docs/model.md 2.1-2.2: the
    built-in x_d(0) = 0, so k_m(0) = a_u + a_o above it and k_n(0) = a_l + a_o below it)."""
    return xi0 * (a_u + a_o) if xi0 > 0 else xi0 * (a_l + a_o)


def value_range(u: Uncertain, uncertain: list[Uncertain], base_controller: dict[str, Value]) -> tuple[Value, ...]:
    """The values at the ends of ``u``'s range (for choice: every value). For inside_bounds, the
    extreme initial positions over the ends of the bound parameters' own ranges."""
    d = u.dist
    if d.kind in ("uniform", "log_uniform"):
        return d.args
    if d.kind == "normal":
        return d.within
    if d.kind == "relative":
        r, b = d.args[0], float(u.base)
        return b - r * abs(b), b + r * abs(b)
    if d.kind == "choice":
        return d.args
    f = d.args[0]
    joint = split_indexed(u.name)[1]
    by_column = {x.column: x for x in uncertain}

    def largest(name: str) -> float:
        x = by_column.get(f"controller.{name}[{joint}]")
        if x is None:
            return float(base_controller[f"{name}[{joint}]"])
        return float(max(value_range(x, uncertain, base_controller)))

    return -f * (largest("a_l") + largest("a_o")), f * (largest("a_u") + largest("a_o"))


# ---------------------------------------------------------------------------------------------
# Drawing
# ---------------------------------------------------------------------------------------------


def run_generator(seed: int, run: int) -> np.random.Generator:
    """Run ``run``'s own generator: a function of (seed, run) only."""
    return np.random.Generator(np.random.PCG64(np.random.SeedSequence(seed, spawn_key=(run,))))


def _from_uniform(u: Uncertain, x: float) -> Value:
    d = u.dist
    if d.kind == "uniform":
        low, high = d.args
        return low + x * (high - low)
    if d.kind == "log_uniform":
        low, high = d.args
        return math.exp(math.log(low) + x * (math.log(high) - math.log(low)))
    if d.kind == "relative":
        r, b = d.args[0], float(u.base)
        return b - r * abs(b) + x * (2 * r * abs(b))
    if d.kind == "normal":
        from scipy.stats import truncnorm

        mean, std = d.args
        a, b = (d.within[0] - mean) / std, (d.within[1] - mean) / std
        v = float(truncnorm.ppf(x, a, b, loc=mean, scale=std))
        return min(max(v, d.within[0]), d.within[1])
    if d.kind == "choice":
        return d.args[min(int(x * len(d.args)), len(d.args) - 1)]
    raise AssertionError(d.kind)  # inside_bounds is drawn by draw_run


def draw_run(uncertain: list[Uncertain], base_controller: dict[str, Value], seed: int, run: int) -> dict[str, Value]:
    """The values of run ``run``: column -> value, in ``uncertain``'s order. ``base_controller``
    holds every controller parameter's base value (the inside_bounds positions use the run's own
    a_u, a_l, a_o: sampled where they are uncertain)."""
    rng = run_generator(seed, run)
    xs = rng.random(len(uncertain))
    values: dict[str, Value] = {}
    later: list[tuple[Uncertain, float]] = []
    for u, x in zip(uncertain, xs):
        if u.dist.kind == "inside_bounds":
            later.append((u, float(x)))
            values[u.column] = math.nan  # keeps the column order; filled below
        else:
            v = _from_uniform(u, float(x))
            values[u.column] = float(v) if u.type == "Real" else v
    if later:
        controller = dict(base_controller)
        controller.update({c.split(".", 1)[1]: v for c, v in values.items() if c.startswith("controller.")})
        for u, x in later:
            f = u.dist.args[0]
            joint = split_indexed(u.name)[1]
            a_u, a_l, a_o = bound_parameters({"controller": controller}, joint)
            values[u.column] = q0_from_xi0(-f + 2 * f * x, a_u, a_l, a_o)
    return values


def apply_values(base: Scenario, values: dict[str, Value], name: str | None = None) -> Scenario:
    """``base`` with a run's values in place of the base ones."""
    sc = copy.deepcopy(base)
    if name is not None:
        sc.name = name
    for column, v in values.items():
        section, scalar = column.split(".", 1)
        if section == "experiment":
            setattr(sc, scalar, float(v))
            continue
        # Last: it overrides an array entry of the base ("q0 = [...]"), as a later entry does.
        entries = sc.section(section)
        entries.pop(scalar, None)
        entries[scalar] = v
    return sc
