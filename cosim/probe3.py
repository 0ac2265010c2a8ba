"""Ask the FMI 3.0 FMUs themselves whether a scenario can start, without running it: what
:func:`cosim.probe.check_with_fmus` does for FMI 2.0, on throw-away FMI 3.0 instances, the way
the Gauss-Seidel run starts (``cosim.driver3``): instantiate (the controller with Event Mode),
set every scenario value, initialize, then the exchange at t = 0 with the controller in Event
Mode, reading every Float64 output of both (the plant's before its U is set). The outputs are
reported per element, by their FMI 2.0 names (``U[1]``), so a check reads the same for either
standard.
"""

from __future__ import annotations

from pathlib import Path

from .driver import CONTROLLER_INPUTS, PLANT_INPUTS, PLANT_OUTPUTS
from .driver3 import InstancePair3, read_descriptions3, variables_holding
from .fmu import FmuLog
from .fmu3 import Fmi3Failure, load_unit3
from .modeldesc3 import ModelDescription3
from .probe import FmuCheck
from .scenario import Scenario, resolve, with_default_experiment


def _float64_outputs(md: ModelDescription3) -> list[str]:
    return [n for n, v in md.arrays.items() if v.causality == "output" and v.type == "Float64"]


def _elements(md: ModelDescription3, variables: list[str], values: list[float]) -> dict[str, float]:
    names = [e for v in variables for e in md.arrays[v].element_names()]
    return dict(zip(names, values))


def check_with_fmus3(plant_fmu: str | Path, controller_fmu: str | Path, scenario: Scenario) -> FmuCheck:
    """Instantiate, set, initialize and exchange once at t = 0 on throw-away FMI 3.0 instances.

    Raises :class:`~cosim.scenario.ScenarioError` for names or types the descriptions refuse
    (nothing is instantiated then); an FMU's refusal is returned in ``FmuCheck.failure``.
    """
    descriptions = read_descriptions3(plant_fmu, controller_fmu)
    scenario = with_default_experiment(scenario, descriptions)
    settings = resolve(scenario, descriptions)
    plant, ctrl = load_unit3(plant_fmu, "plant"), load_unit3(controller_fmu, "controller")
    measured_out = variables_holding(plant.md, "plant", PLANT_OUTPUTS)
    measured_in = variables_holding(ctrl.md, "controller", CONTROLLER_INPUTS)
    voltages = variables_holding(plant.md, "plant", PLANT_INPUTS)
    check = FmuCheck(scenario.name, None)
    log = FmuLog()
    names = {role: _float64_outputs(md) for role, md in descriptions.items()}
    try:
        with InstancePair3(plant, ctrl, settings, scenario.stop_time, log, event_mode=True) as pair:
            try:
                measured = pair.plant.get_float64(measured_out, 0.0, "q, qd, I")
                pair.controller.set_float64(measured_in, measured, 0.0, "q, qd, I")
                values = pair.controller.get_float64(names["controller"], 0.0, "every output")
                check.outputs["controller"] = _elements(descriptions["controller"], names["controller"], values)
                # Before U is set: in Step Mode a Get after a Set waits for fmi3DoStep, and no
                # plant output depends on U at the same instant (its ModelStructure).
                values = pair.plant.get_float64(names["plant"], 0.0, "every output")
                check.outputs["plant"] = _elements(descriptions["plant"], names["plant"], values)
                U = [check.outputs["controller"][n] for n in PLANT_INPUTS]
                pair.plant.set_float64(voltages, U, 0.0, "U")
            except Fmi3Failure as e:
                pair.failed_unit = e.unit
                raise
    except Fmi3Failure as e:
        check.failure = e
    check.log = log.records
    return check
