"""The closed loop on the FMI 3.0 FMUs (``target/fmu/fmi3/``): :func:`run` takes the same
scenario and gives the same :class:`~cosim.driver.RunResult` (the same rows, columns, recording
schedule and failure report) as :func:`cosim.driver.run` does on the FMI 2.0 FMUs, so figures,
CSVs and claims are made from it by the same code. docs/fmi3.md "The closed loop" says what the
two orderings are in FMI 3.0 terms, and that each gives the FMI 2.0 ordering's values bit for
bit; the tests hold them to it.

FMI 3.0 exchanges arrays: the plant's ``q``, ``qd``, ``I`` (three value references, nine values)
go into the controller's ``q``, ``qd``, ``I``; the controller's ``U`` (one value reference,
three values) into the plant's ``U``. The recorded controller outputs are the FMI 2.0 driver's
list (``cosim.driver.CONTROLLER_OUTPUTS``), read as the 16 variables that hold those 44 values in
that order (checked against the description, :class:`Wiring3`); ``U`` is first, so an
unrecorded step reads one value reference, three values.

``gauss-seidel`` (the controller instantiated with ``eventModeUsed`` = true)
    at each t_k: get the plant's q, qd, I -> set them on the controller, in Event Mode -> get U
    (Event Mode evaluates the controller at t_k from the measurements of t_k, the direct
    feedthrough) -> fmi3UpdateDiscreteStates -> fmi3EnterStepMode -> set the plant's U ->
    fmi3DoStep(t_k, h) on the controller, then on the plant -> fmi3EnterEventMode on the
    controller for the next exchange. fmi3ExitInitializationMode leaves the controller in Event
    Mode for the exchange at t_0; the last row (t = stop) is one more exchange, no step.

``jacobi`` (Step Mode only: ``eventModeUsed`` = false)
    in Step Mode a Get after a Set is refused until the next fmi3DoStep (FMI 3.0 §4.2), so the
    consistent exchange at t_0 is made while the controller is still in Initialization Mode,
    where its outputs are evaluated from the inputs just set: plant q, qd, I (the plant already
    initialized, in Step Mode) -> controller inputs -> every controller output ->
    fmi3ExitInitializationMode on the controller -> plant U. Then at each t_k: step both, get
    every output (the controller's computed at t_k+1 from the inputs it still holds), set every
    input, as ``cosim.driver``'s Jacobi loop does.

A DoStep or fmi3UpdateDiscreteStates that asks for what this master does not do (terminate the
simulation, update discrete states again, a time event) stops the run with a failure naming
the flag: these FMUs never ask it (docs/fmi3.md), and going on would ignore the FMU.
"""

from __future__ import annotations

import time as _time
from ctypes import addressof, c_bool, c_double
from pathlib import Path

from .driver import (CONTROLLER_INPUTS, CONTROLLER_OUTPUTS, ORDERINGS, PLANT_INPUTS, PLANT_OUTPUTS, UNITS, LoopEnd,
                     Progress, Rows, RunResult, failure_report, plan_run)
from .fmu import FmuLog
from .fmu3 import FMI3_DISCARD, FMI3_ERROR, Fmi3Failure, FmuInstance3, FmuUnit3, existing_fmu3, load_unit3
from .modeldesc import FmuFileError, ScalarVariable
from .modeldesc3 import ModelDescription3, read_model_description3
from .scenario import Scenario, Value, effective_parameters, resolve, with_default_experiment
from .schedule import Schedule

# The calls of the loop, as failure reports name them.
GET_MEASURED, SET_MEASURED = "fmi3GetFloat64(q, qd, I)", "fmi3SetFloat64(q, qd, I)"
GET_U, GET_ALL, SET_U = "fmi3GetFloat64(U)", "fmi3GetFloat64(U, diagnostics)", "fmi3SetFloat64(U)"
DO_STEP = "fmi3DoStep"
UPDATE, TO_STEP, TO_EVENT = "fmi3UpdateDiscreteStates", "fmi3EnterStepMode", "fmi3EnterEventMode"


def read_descriptions3(plant_fmu: str | Path, controller_fmu: str | Path) -> dict[str, ModelDescription3]:
    """Both FMI 3.0 model descriptions, read from the .fmu zips (nothing extracted or loaded)."""
    return {"plant": read_model_description3(existing_fmu3(plant_fmu, "plant")),
            "controller": read_model_description3(existing_fmu3(controller_fmu, "controller"))}


# ---------------------------------------------------------------------------------------------
# The pieces of a run
# ---------------------------------------------------------------------------------------------


def variables_holding(md: ModelDescription3, role: str, elements: list[str]) -> list[str]:
    """The Float64 variables whose elements, whole and in row-major order, are ``elements`` in
    sequence (``q[1] q[2] q[3] qd[1] ...`` -> ``q, qd, ...``); FmuFileError naming the first
    that does not fit."""
    names, i = [], 0
    while i < len(elements):
        if elements[i] not in md.elements:
            raise FmuFileError(f"{role} FMU ({md.model_identifier}) lacks {elements[i]!r} of the closed loop's "
                               f"interface")
        var, _ = md.variable_of(elements[i])
        wanted = elements[i:i + var.size]
        if var.element_names() != wanted or var.type != "Float64":
            raise FmuFileError(f"{role} FMU ({md.model_identifier}): {var.name} is a {var.type} of elements "
                               f"{var.element_names()}, but the closed loop exchanges {wanted} as Float64")
        names.append(var.name)
        i += var.size
    return names


class Wiring3:
    """The value references of the loop's connections as ctypes arrays built once, with the
    number of values each list names."""

    def __init__(self, plant: FmuUnit3, controller: FmuUnit3) -> None:
        def wire(unit: FmuUnit3, elements: list[str]):
            return unit.value_references(variables_holding(unit.md, unit.role, elements))

        self.plant_out, self.n_plant_out = wire(plant, PLANT_OUTPUTS)
        self.controller_in, self.n_controller_in = wire(controller, CONTROLLER_INPUTS)
        self.controller_out, self.n_controller_out = wire(controller, CONTROLLER_OUTPUTS)
        self.plant_in, self.n_plant_in = wire(plant, PLANT_INPUTS)
        # U is the first controller output variable and holds exactly the plant's inputs.
        assert variables_holding(controller.md, "controller", PLANT_INPUTS) == ["U"] == \
            variables_holding(controller.md, "controller", CONTROLLER_OUTPUTS)[:1]
        assert (self.n_plant_out, self.n_controller_in, self.n_controller_out, self.n_plant_in) == \
            (len(PLANT_OUTPUTS), len(CONTROLLER_INPUTS), len(CONTROLLER_OUTPUTS), len(PLANT_INPUTS))


class InstancePair3:
    """Both units instantiated, given the scenario's values and initialized (``with`` block);
    freed on exit, the one that failed without fmi3Terminate.

    ``event_mode``: the controller is instantiated with eventModeUsed and leaves Initialization
    Mode into Event Mode. Without it the controller is left in Initialization Mode, for the
    Jacobi loop's exchange at t_0, which ends it (the plant is always initialized first, as the
    FMI 2.0 pair does, so that its own parameter rules are reported by it)."""

    def __init__(self, plant: FmuUnit3, controller: FmuUnit3, settings: dict[str, list[tuple[ScalarVariable, Value]]],
                 stop_time: float, log: FmuLog, event_mode: bool) -> None:
        self.units = {"plant": plant, "controller": controller}
        self.settings, self.stop_time, self.log, self.event_mode = settings, stop_time, log, event_mode
        self.instances: dict[str, FmuInstance3] = {}
        self.failed_unit: str | None = None

    @property
    def plant(self) -> FmuInstance3:
        return self.instances["plant"]

    @property
    def controller(self) -> FmuInstance3:
        return self.instances["controller"]

    def __enter__(self) -> InstancePair3:
        try:
            for role in UNITS:
                event_mode = role == "controller" and self.event_mode
                self.instances[role] = self.units[role].instantiate(role, self.log, event_mode)
            for role in UNITS:
                inst = self.instances[role]
                inst.set_values(self.settings[role])
                inst.enter_initialization(self.stop_time)
                if role == "plant" or self.event_mode:
                    inst.exit_initialization(event_mode=role == "controller")
        except BaseException as e:  # an interrupt too: nothing instantiated is left behind
            if isinstance(e, Fmi3Failure):
                self.failed_unit = e.unit
            self.close()
            raise
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def close(self) -> None:
        for role, inst in self.instances.items():
            inst.free(terminate=role != self.failed_unit)

    def on_status(self, status: int, role: str, call: str, t: float) -> None:
        """A call returned non-OK: a warning passes (it is in the log), the rest stop the run."""
        if status >= FMI3_DISCARD:
            raise self.instances[role].failure(status, call, t)

    def unhandled_request(self, role: str, call: str, t: float, flags: dict[str, bool]) -> Fmi3Failure:
        """A call returned OK but set a flag asking for what this master does not do."""
        raised = ", ".join(f"{name} = true" for name, on in flags.items() if on)
        why = (f"it returned {raised}, which this master does not handle (it co-simulates units without "
               f"discrete states, time events or early termination; docs/fmi3.md)")
        return Fmi3Failure(role, call, t, FMI3_ERROR, [why, *self.log.problems(role)])


class StepFlags:
    """The out-arguments of fmi3DoStep and fmi3UpdateDiscreteStates, allocated once and passed
    by address (``cosim.fmu3`` binds them as void*)."""

    def __init__(self) -> None:
        self.event_needed, self.terminate, self.early_return = c_bool(), c_bool(), c_bool()
        self.last_time = c_double()
        self.need_update, self.update_terminate, self.nominals, self.values = c_bool(), c_bool(), c_bool(), c_bool()
        self.next_event_defined, self.next_event = c_bool(), c_double()

    def step_args(self) -> tuple[int, ...]:
        return tuple(map(addressof, (self.event_needed, self.terminate, self.early_return, self.last_time)))

    def update_args(self) -> tuple[int, ...]:
        return tuple(map(addressof, (self.need_update, self.update_terminate, self.nominals, self.values,
                                     self.next_event_defined, self.next_event)))

    def step_request(self) -> dict[str, bool]:
        return {"terminateSimulation": self.terminate.value, "earlyReturn": self.early_return.value}

    def update_request(self) -> dict[str, bool]:
        return {"discreteStatesNeedUpdate": self.need_update.value, "terminateSimulation": self.update_terminate.value,
                "nextEventTimeDefined": self.next_event_defined.value}


# ---------------------------------------------------------------------------------------------
# The two stepping loops, written as cosim.driver's: one function of local variables each.
# ---------------------------------------------------------------------------------------------


def gauss_seidel_loop(pair: InstancePair3, wiring: Wiring3, rows: Rows, plan: Schedule, progress: Progress) -> LoopEnd:
    """At each t_k: exchange in the controller's Event Mode (plant -> controller -> plant),
    record, step controller then plant, back to Event Mode."""
    cp, cc = pair.plant.handle, pair.controller.handle
    plant, ctrl = pair.plant.unit, pair.controller.unit
    p_get, p_set, p_step = plant.GetFloat64, plant.SetFloat64, plant.DoStep
    c_get, c_set, c_step = ctrl.GetFloat64, ctrl.SetFloat64, ctrl.DoStep
    c_update, c_to_step, c_to_event = ctrl.UpdateDiscreteStates, ctrl.EnterStepMode, ctrl.EnterEventMode
    p_out, c_in, c_out, p_in = wiring.plant_out, wiring.controller_in, wiring.controller_out, wiring.plant_in
    nv_p_out, nv_c_in, nv_c_out = len(p_out), len(c_in), len(c_out)
    pbuf, cbuf, pview, cview = rows.plant_buffer, rows.controller_buffer, rows.plant_view, rows.controller_view
    T, P, C = rows.time, rows.plant, rows.controller
    n_p, n_c = len(pbuf), len(cbuf)
    flags = StepFlags()
    ev, term, early, last = flags.step_args()
    need, uterm, nominals, values, next_def, next_t = flags.update_args()
    step_term, early_ret, need_update, update_term, next_defined = (
        flags.terminate, flags.early_return, flags.need_update, flags.update_terminate, flags.next_event_defined)
    h, n_steps, last_k, h_last = plan.step_size, plan.n_steps, plan.n_steps - 1, plan.last_step
    fine, every = plan.fine_steps, plan.record_every
    on_status, unhandled = pair.on_status, pair.unhandled_request
    next_check = progress.check_every
    rec = k = 0
    t = 0.0
    try:
        # A failure in iteration k leaves k steps done (the plant's DoStep ends a step).
        for k in range(n_steps):
            t = k * h
            record = k < fine or k % every == 0
            if st := p_get(cp, p_out, nv_p_out, pbuf, n_p):
                on_status(st, "plant", GET_MEASURED, t)
            if st := c_set(cc, c_in, nv_c_in, pbuf, n_p):
                on_status(st, "controller", SET_MEASURED, t)
            # U first in c_out: an unrecorded step reads just U (one reference) into cbuf[0:3].
            if st := c_get(cc, c_out, nv_c_out if record else 1, cbuf, n_c if record else 3):
                on_status(st, "controller", GET_U, t)
            if st := c_update(cc, need, uterm, nominals, values, next_def, next_t):
                on_status(st, "controller", UPDATE, t)
            if need_update.value or update_term.value or next_defined.value:
                raise unhandled("controller", UPDATE, t, flags.update_request())
            if st := c_to_step(cc):
                on_status(st, "controller", TO_STEP, t)
            if st := p_set(cp, p_in, 1, cbuf, 3):
                on_status(st, "plant", SET_U, t)
            if record:
                T[rec] = t
                P[rec] = pview
                C[rec] = cview
                rec += 1
            step = h if k != last_k else h_last
            if st := c_step(cc, t, step, True, ev, term, early, last):
                on_status(st, "controller", DO_STEP, t)
            if step_term.value or early_ret.value:
                raise unhandled("controller", DO_STEP, t, flags.step_request())
            if st := p_step(cp, t, step, True, ev, term, early, last):
                on_status(st, "plant", DO_STEP, t)
            if step_term.value or early_ret.value:
                raise unhandled("plant", DO_STEP, t, flags.step_request())
            if st := c_to_event(cc):
                on_status(st, "controller", TO_EVENT, t + step)
            if k == next_check:
                next_check += progress.check_every
                progress.update(k, t)
        # The last row, at t = stop: one more exchange (the controller in Event Mode), no step.
        k = n_steps
        t = plan.stop_time
        if st := p_get(cp, p_out, nv_p_out, pbuf, n_p):
            on_status(st, "plant", GET_MEASURED, t)
        if st := c_set(cc, c_in, nv_c_in, pbuf, n_p):
            on_status(st, "controller", SET_MEASURED, t)
        if st := c_get(cc, c_out, nv_c_out, cbuf, n_c):
            on_status(st, "controller", GET_ALL, t)
        T[rec], P[rec], C[rec] = t, pview, cview
        rec += 1
    except Fmi3Failure as failure:
        return LoopEnd(k, rec, failure)
    return LoopEnd(n_steps, rec, None)


def jacobi_loop(pair: InstancePair3, wiring: Wiring3, rows: Rows, plan: Schedule, progress: Progress) -> LoopEnd:
    """The exchange at t_0 with the controller in Initialization Mode, which it then leaves; then
    at each t_k: record, step both, read all outputs, set all inputs (Step Mode only)."""
    cp, cc = pair.plant.handle, pair.controller.handle
    plant, ctrl = pair.plant.unit, pair.controller.unit
    p_get, p_set, p_step = plant.GetFloat64, plant.SetFloat64, plant.DoStep
    c_get, c_set, c_step = ctrl.GetFloat64, ctrl.SetFloat64, ctrl.DoStep
    p_out, c_in, c_out, p_in = wiring.plant_out, wiring.controller_in, wiring.controller_out, wiring.plant_in
    nv_p_out, nv_c_in, nv_c_out = len(p_out), len(c_in), len(c_out)
    pbuf, cbuf, pview, cview = rows.plant_buffer, rows.controller_buffer, rows.plant_view, rows.controller_view
    T, P, C = rows.time, rows.plant, rows.controller
    n_p, n_c = len(pbuf), len(cbuf)
    flags = StepFlags()
    ev, term, early, last = flags.step_args()
    step_term, early_ret = flags.terminate, flags.early_return
    h, n_steps, last_k, h_last, stop = plan.step_size, plan.n_steps, plan.n_steps - 1, plan.last_step, plan.stop_time
    fine, every = plan.fine_steps, plan.record_every
    on_status, unhandled = pair.on_status, pair.unhandled_request
    next_check = progress.check_every
    rec = done = 0
    t = 0.0
    try:
        if st := p_get(cp, p_out, nv_p_out, pbuf, n_p):
            on_status(st, "plant", GET_MEASURED, t)
        if st := c_set(cc, c_in, nv_c_in, pbuf, n_p):
            on_status(st, "controller", SET_MEASURED, t)
        if st := c_get(cc, c_out, nv_c_out, cbuf, n_c):
            on_status(st, "controller", GET_ALL, t)
        pair.controller.exit_initialization(event_mode=False)
        if st := p_set(cp, p_in, 1, cbuf, 3):
            on_status(st, "plant", SET_U, t)
        for k in range(n_steps):
            t = k * h
            if k < fine or k % every == 0:
                T[rec] = t
                P[rec] = pview
                C[rec] = cview
                rec += 1
            step = h if k != last_k else h_last
            if st := c_step(cc, t, step, True, ev, term, early, last):
                on_status(st, "controller", DO_STEP, t)
            if step_term.value or early_ret.value:
                raise unhandled("controller", DO_STEP, t, flags.step_request())
            if st := p_step(cp, t, step, True, ev, term, early, last):
                on_status(st, "plant", DO_STEP, t)
            if step_term.value or early_ret.value:
                raise unhandled("plant", DO_STEP, t, flags.step_request())
            done = k + 1
            t = done * h if k != last_k else stop
            # The next exchange is a row: read every controller output, not only U.
            row_next = done < fine or done % every == 0 or k == last_k
            # Read everything first (the controller still holds y(t_k)), then set.
            if st := p_get(cp, p_out, nv_p_out, pbuf, n_p):
                on_status(st, "plant", GET_MEASURED, t)
            if st := c_get(cc, c_out, nv_c_out if row_next else 1, cbuf, n_c if row_next else 3):
                on_status(st, "controller", GET_U, t)
            if st := c_set(cc, c_in, nv_c_in, pbuf, n_p):
                on_status(st, "controller", SET_MEASURED, t)
            if st := p_set(cp, p_in, 1, cbuf, 3):
                on_status(st, "plant", SET_U, t)
            if k == next_check:
                next_check += progress.check_every
                progress.update(k, t)
        T[rec], P[rec], C[rec] = stop, pview, cview
        rec += 1
    except Fmi3Failure as failure:
        return LoopEnd(done, rec, failure)
    return LoopEnd(done, rec, None)


LOOPS = {"gauss-seidel": gauss_seidel_loop, "jacobi": jacobi_loop}


# ---------------------------------------------------------------------------------------------
# One run
# ---------------------------------------------------------------------------------------------


def run(
    plant_fmu: str | Path,
    controller_fmu: str | Path,
    scenario: Scenario,
    *,
    ordering: str = "gauss-seidel",
    record_every: int | None = None,
    fine_until: float = 0.1,
    progress: bool = True,
    echo_log: bool = False,
) -> RunResult:
    """:func:`cosim.driver.run` on FMI 3.0 FMUs: the same arguments, checks and result.

    The scenario is read as for FMI 2.0 (its elements, ``cosim.scenario.resolve``, against the
    descriptions' element view) and each array it touches is set whole, the elements it leaves
    alone at their start values. A failing FMU call does not raise: the result has
    ``status == "error"`` with the unit, call, time, the FMU's message and the rows up to it.
    """
    if ordering not in ORDERINGS:
        raise ValueError(f"ordering must be one of {ORDERINGS}, got {ordering!r}")
    descriptions = read_descriptions3(plant_fmu, controller_fmu)
    scenario = with_default_experiment(scenario, descriptions)
    settings = resolve(scenario, descriptions)
    plan = plan_run(scenario, record_every, fine_until)
    rows = Rows(plan)
    plant, ctrl = load_unit3(plant_fmu, "plant"), load_unit3(controller_fmu, "controller")
    wiring = Wiring3(plant, ctrl)
    result = RunResult(
        name=scenario.name, columns={}, status="ok", message="", step_size=plan.step_size,
        stop_time=plan.stop_time, ordering=ordering, steps_done=0, wall_time=0.0, setup_time=0.0,
        parameters=effective_parameters(settings, descriptions), record_every=plan.record_every,
        fine_until=fine_until,
    )
    log = FmuLog(echo=echo_log)
    prog = Progress(scenario.name, plan.n_steps, progress)
    t_setup = _time.perf_counter()
    try:
        with InstancePair3(plant, ctrl, settings, plan.stop_time, log, event_mode=ordering == "gauss-seidel") as pair:
            result.setup_time = _time.perf_counter() - t_setup
            t_loop = _time.perf_counter()
            end = LOOPS[ordering](pair, wiring, rows, plan, prog)
            result.wall_time = _time.perf_counter() - t_loop
            pair.failed_unit = end.failure.unit if end.failure else None
    except Fmi3Failure as setup_failure:  # instantiation, parameters or initialization
        result.setup_time = _time.perf_counter() - t_setup
        end = LoopEnd(0, 0, setup_failure)
    result.steps_done = end.steps_done
    result.columns = rows.columns(end.rows)
    result.log = log.records
    if end.failure is None:
        prog.done(f"done, {plan.n_steps} steps in {result.wall_time:.2f} s")
    else:
        f = end.failure
        result.status = "error"
        result.failed_unit, result.failed_call, result.failed_time = f.unit, f.call, f.t
        result.message = failure_report(f, plan, end.steps_done, float(rows.time[end.rows - 1]) if end.rows else None)
        prog.done(f"STOPPED at t = {f.t:.6g} s ({f.unit})")
    return result
