"""Ask the FMUs, before a study starts, whether every uncertain value can be taken.

For each uncertain scalar and each end of its range (for ``choice``: each value; for
``inside_bounds``: the extreme initial positions the run's own bounds allow), a throw-away pair of
instances is given the base scenario with that one value in place, then set up, entered into
and exited from initialization: what a run does before its first step. The base scenario
itself, with every uncertain value in the middle of its range, is asked first, so that a
refusal is blamed on the value that causes it. Every refusal is reported with the key, the
value and the FMU's own message, and nothing starts.
"""

from __future__ import annotations

from pathlib import Path

from ..driver import InstancePair, plan_run, read_descriptions
from ..fmu import FmuFailure, FmuLog, load_unit
from ..scenario import Scenario, ScenarioError, Value, effective_parameters, resolve
from .uncertainty import Uncertain, UncertaintyError, apply_values, value_range


def _middle(u: Uncertain, ends: tuple[Value, ...]) -> Value:
    if u.dist.kind == "choice":
        return ends[0]
    if u.dist.kind == "inside_bounds":
        return 0.0
    return 0.5 * (float(ends[0]) + float(ends[-1]))


def _refusal(plant, ctrl, scenario: Scenario, descriptions) -> str | None:
    """None if both units initialize with ``scenario``; else what refused it."""
    try:
        settings = resolve(scenario, descriptions)
        plan_run(scenario, record_every=1, fine_until=0.0)
    except ScenarioError as e:
        return str(e).split("\n", 1)[-1].strip()
    try:
        with InstancePair(plant, ctrl, settings, scenario.stop_time, FmuLog()):
            pass
    except FmuFailure as f:
        return f"the {f.unit} FMU refused it in {f.call}: {f.fmu_says()}"
    return None


def check_ranges(plant_fmu: str | Path, controller_fmu: str | Path, base: Scenario,
                 uncertain: list[Uncertain], source: str) -> int:
    """Raise UncertaintyError listing every refused end; return how many values were asked."""
    descriptions = read_descriptions(plant_fmu, controller_fmu)
    plant, ctrl = load_unit(plant_fmu, "plant"), load_unit(controller_fmu, "controller")
    base_controller = effective_parameters(resolve(base, descriptions), descriptions)["controller"]
    ends = {u.column: value_range(u, uncertain, base_controller) for u in uncertain}
    middle = apply_values(base, {u.column: _middle(u, ends[u.column]) for u in uncertain})
    why = _refusal(plant, ctrl, middle, descriptions)
    if why:
        raise UncertaintyError(f"uncertainty file {source}: the base scenario {base.name!r} with every uncertain "
                               f"value in the middle of its range cannot start: {why}")
    problems, asked = [], 1
    for u in uncertain:
        for which, value in zip(("low end", "high end") if u.dist.kind != "choice" else
                                (f"choice {i + 1}" for i in range(len(ends[u.column]))), ends[u.column]):
            asked += 1
            why = _refusal(plant, ctrl, apply_values(base, {u.column: value}), descriptions)
            if why:
                problems.append(f"{u.column} = {value!r} ({which} of {u.key} = {{ {u.dist.describe()} }}): {why}")
    if problems:
        raise UncertaintyError(f"uncertainty file {source}: the FMUs refuse values of these ranges (nothing was "
                               f"run):\n  " + "\n  ".join(problems))
    return asked
