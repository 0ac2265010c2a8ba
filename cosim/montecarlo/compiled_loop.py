"""The study's compiled engine: the driver's Gauss-Seidel loop, compiled with numba.

The same FMU calls in the same order with the same values as ``cosim.driver.gauss_seidel_loop``
(read plant q, qd, I -> set the controller's inputs -> read U, or every diagnostic on a recorded
point -> set the plant's U -> step the controller, then the plant; the last exchange at
t = stop), into the same :class:`~cosim.driver.Rows`, so a run gives the fmpy loop's rows bit
for bit (tests/python/test_montecarlo_engines.py). What changes is who calls: a loop compiled
to machine code calls the FMUs' C functions through plain function pointers, instead of the
interpreter calling each through ctypes; a Python master pays several microseconds per call
for that, more than the FMUs' own work (BENCHMARKS.md, rows (b) and (c)).

The loop returns how it ended (steps done, rows written, which call failed and its status);
the failure itself, with the FMU's message from the run's log, is then built in Python exactly
as the driver builds it.
"""

from __future__ import annotations

import ctypes
from ctypes import c_double, c_int, c_size_t, c_void_p

import numpy as np

from ..driver import DO_STEP, GET_ALL, GET_MEASURED, GET_U, SET_MEASURED, SET_U, InstancePair, LoopEnd, Rows, Wiring
from ..fmu import FmuUnit
from ..schedule import Schedule

_ARRAY_CALL = ctypes.CFUNCTYPE(c_int, c_void_p, c_void_p, c_size_t, c_void_p)  # fmi2Get/SetReal
_STEP_CALL = ctypes.CFUNCTYPE(c_int, c_void_p, c_double, c_double, c_int)  # fmi2DoStep

#: The loop's failure codes: (unit, call) of the driver's failure reports.
FAILED_CALL = {
    1: ("plant", GET_MEASURED), 2: ("controller", SET_MEASURED), 3: ("controller", GET_U), 4: ("plant", SET_U),
    5: ("controller", DO_STEP), 6: ("plant", DO_STEP),
    7: ("plant", GET_MEASURED), 8: ("controller", SET_MEASURED), 9: ("controller", GET_ALL),
}
FMI2_DISCARD = 2

_LOOP = None


def _compile():
    """The loop, compiled on first use in this process (numba)."""
    global _LOOP
    if _LOOP is not None:
        return _LOOP
    import numba

    @numba.njit(cache=False, nogil=True)
    def loop(p_get, p_set, p_step, c_get, c_set, c_step, cp, cc, p_out, c_in, c_out, p_in, pbuf, cbuf,
             h, n_steps, h_last, stop, fine, every, T, P, C):
        n_p, n_c = p_out.shape[0], c_out.shape[0]
        rec = 0
        last_k = n_steps - 1
        for k in range(n_steps):
            t = k * h
            record = k < fine or k % every == 0
            st = p_get(cp, p_out.ctypes, n_p, pbuf.ctypes)
            if st >= FMI2_DISCARD:
                return k, rec, 1, st, t
            st = c_set(cc, c_in.ctypes, n_p, pbuf.ctypes)
            if st >= FMI2_DISCARD:
                return k, rec, 2, st, t
            st = c_get(cc, c_out.ctypes, n_c if record else 3, cbuf.ctypes)
            if st >= FMI2_DISCARD:
                return k, rec, 3, st, t
            st = p_set(cp, p_in.ctypes, 3, cbuf.ctypes)
            if st >= FMI2_DISCARD:
                return k, rec, 4, st, t
            if record:
                T[rec] = t
                for j in range(n_p):
                    P[rec, j] = pbuf[j]
                for j in range(n_c):
                    C[rec, j] = cbuf[j]
                rec += 1
            step = h if k != last_k else h_last
            st = c_step(cc, t, step, 1)
            if st >= FMI2_DISCARD:
                return k, rec, 5, st, t
            st = p_step(cp, t, step, 1)
            if st >= FMI2_DISCARD:
                return k, rec, 6, st, t
        t = stop
        st = p_get(cp, p_out.ctypes, n_p, pbuf.ctypes)
        if st >= FMI2_DISCARD:
            return n_steps, rec, 7, st, t
        st = c_set(cc, c_in.ctypes, n_p, pbuf.ctypes)
        if st >= FMI2_DISCARD:
            return n_steps, rec, 8, st, t
        st = c_get(cc, c_out.ctypes, n_c, cbuf.ctypes)
        if st >= FMI2_DISCARD:
            return n_steps, rec, 9, st, t
        T[rec] = t
        for j in range(n_p):
            P[rec, j] = pbuf[j]
        for j in range(n_c):
            C[rec, j] = cbuf[j]
        return n_steps, rec + 1, 0, 0, t

    _LOOP = loop
    return loop


def _pointers(unit: FmuUnit) -> tuple:
    def address(f) -> int:
        return ctypes.cast(f, c_void_p).value

    return (_ARRAY_CALL(address(unit.GetReal)), _ARRAY_CALL(address(unit.SetReal)),
            _STEP_CALL(address(unit.DoStep)))


class CompiledLoop:
    """The compiled loop bound to one plant and one controller unit (their C functions) and the
    loop's wiring (its value references as uint32 arrays)."""

    def __init__(self, plant: FmuUnit, controller: FmuUnit, wiring: Wiring) -> None:
        self.loop = _compile()
        self.plant_calls, self.controller_calls = _pointers(plant), _pointers(controller)

        def vrs(arr) -> np.ndarray:
            return np.ctypeslib.as_array(arr).astype(np.uint32)

        self.p_out, self.c_in = vrs(wiring.plant_out), vrs(wiring.controller_in)
        self.c_out, self.p_in = vrs(wiring.controller_out), vrs(wiring.plant_in)

    def __call__(self, pair: InstancePair, rows: Rows, plan: Schedule) -> LoopEnd:
        """Run ``plan`` on ``pair`` into ``rows``: the contract of the driver's loops."""
        p_get, p_set, p_step = self.plant_calls
        c_get, c_set, c_step = self.controller_calls
        k, rec, code, status, t = self.loop(
            p_get, p_set, p_step, c_get, c_set, c_step, pair.plant.handle, pair.controller.handle,
            self.p_out, self.c_in, self.c_out, self.p_in, rows.plant_view, rows.controller_view,
            plan.step_size, plan.n_steps, plan.last_step, plan.stop_time, plan.fine_steps, plan.record_every,
            rows.time, rows.plant, rows.controller)
        if code == 0:
            return LoopEnd(k, rec, None)
        role, call = FAILED_CALL[code]
        return LoopEnd(k, rec, pair.instances[role].failure(status, call, t))
