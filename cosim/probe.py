"""Ask the FMUs themselves whether a scenario can start, without running it.

A scenario's names and types are checked against the model descriptions (``cosim.scenario``),
but only the FMUs know their value rules (m2 > 0, a_o > 0, adaptation_method in 0..1), the rules
between parameters (|q0[2]| < pi/2, checked when initialization ends) and whether the start is
feasible (q0 inside the controller's bounds at t = 0, found when the controller first computes
its outputs). :func:`check_with_fmus` makes a throw-away instance of each FMU and does what a
run does up to its first row: instantiate, set every scenario value, set up the experiment,
enter and exit initialization, then the exchange at t = 0 (plant outputs -> controller inputs,
controller outputs -> plant inputs), reading every Real output of both. Whatever refuses is
reported with the FMU's own message. A scenario that passes produces its first row in a run.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from .driver import CONTROLLER_INPUTS, PLANT_INPUTS, PLANT_OUTPUTS, InstancePair, read_descriptions
from .fmu import FmuFailure, FmuLog, LogRecord, load_unit
from .modeldesc import ModelDescription
from .scenario import Scenario, resolve, with_default_experiment


@dataclass
class FmuCheck:
    """What the FMUs said about one scenario."""

    scenario: str
    failure: FmuFailure | None
    #: per unit, every Real output at t = 0 (only the units reached before a failure)
    outputs: dict[str, dict[str, float]] = field(default_factory=dict)
    log: list[LogRecord] = field(default_factory=list)

    @property
    def ok(self) -> bool:
        return self.failure is None

    @property
    def message(self) -> str:
        if self.failure is None:
            return ""
        f = self.failure
        return f"{f.unit} FMU refused the scenario in {f.call}: {f.fmu_says()}"


def _real_outputs(md: ModelDescription) -> list[str]:
    return [n for n, v in md.variables.items() if v.causality == "output" and v.type == "Real"]


def check_with_fmus(plant_fmu: str | Path, controller_fmu: str | Path, scenario: Scenario) -> FmuCheck:
    """Instantiate, set, initialize and exchange once at t = 0 on throw-away instances.

    Raises :class:`~cosim.scenario.ScenarioError` for names or types the descriptions refuse
    (nothing is instantiated then); an FMU's refusal is returned in ``FmuCheck.failure``.
    """
    descriptions = read_descriptions(plant_fmu, controller_fmu)
    scenario = with_default_experiment(scenario, descriptions)
    settings = resolve(scenario, descriptions)
    plant, ctrl = load_unit(plant_fmu, "plant"), load_unit(controller_fmu, "controller")
    check = FmuCheck(scenario.name, None)
    log = FmuLog()
    names = {role: _real_outputs(descriptions[role]) for role in descriptions}
    try:
        with InstancePair(plant, ctrl, settings, scenario.stop_time, log) as pair:
            try:
                measured = pair.plant.get_reals(PLANT_OUTPUTS, 0.0, "q, qd, I")
                pair.controller.set_reals(CONTROLLER_INPUTS, measured, 0.0, "q, qd, I")
                values = pair.controller.get_reals(names["controller"], 0.0, "every output")
                check.outputs["controller"] = dict(zip(names["controller"], values))
                U = [check.outputs["controller"][n] for n in PLANT_INPUTS]
                pair.plant.set_reals(PLANT_INPUTS, U, 0.0, "U")
                values = pair.plant.get_reals(names["plant"], 0.0, "every output")
                check.outputs["plant"] = dict(zip(names["plant"], values))
            except FmuFailure as e:
                pair.failed_unit = e.unit
                raise
    except FmuFailure as e:
        check.failure = e
    check.log = log.records
    return check
