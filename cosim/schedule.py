"""The time grid of a run and which of its communication points are recorded.

t_k = k h from the integer k (no running sum of h). A stop time that is not a whole number of
steps (beyond 1e-9 relative) gets a shorter last step, so the run ends exactly at stop_time.

Rows: every step while t < ``fine_until`` (where the fast transient is), then every
``record_every`` steps, and always the last row at t = stop_time.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

#: Default row spacing after ``fine_until``: the golden co-simulation's 1e-4 s.
DEFAULT_ROW_SPACING = 1e-4


@dataclass(frozen=True)
class Schedule:
    step_size: float
    stop_time: float
    n_steps: int
    last_step: float  # h of step n_steps - 1
    fine_steps: int  # steps k < fine_steps are all recorded
    record_every: int
    fine_until: float
    n_rows: int

    @classmethod
    def plan(cls, step_size: float, stop_time: float, record_every: int | None = None,
             fine_until: float = 0.1) -> Schedule:
        """``record_every`` defaults to the number of steps in 1e-4 s (every step at h = 1e-4)."""
        h, stop = float(step_size), float(stop_time)
        if not (math.isfinite(h) and h > 0 and math.isfinite(stop) and stop >= h):
            raise ValueError(f"need finite 0 < step_size <= stop_time, got step_size {h!r}, stop_time {stop!r}")
        ratio = stop / h
        whole = abs(ratio - round(ratio)) <= 1e-9 * max(1.0, ratio)
        n_steps = int(round(ratio)) if whole else int(math.ceil(ratio))
        if record_every is None:
            record_every = max(1, int(round(DEFAULT_ROW_SPACING / h)))
        if not (isinstance(record_every, int) and record_every >= 1):
            raise ValueError(f"record_every must be an integer >= 1, got {record_every!r}")
        fine_steps = min(n_steps, int(math.ceil(fine_until / h - 1e-9))) if fine_until > 0 else 0
        first_coarse = -(-fine_steps // record_every) * record_every
        n_coarse = (n_steps - 1 - first_coarse) // record_every + 1 if first_coarse < n_steps else 0
        last_step = h if n_steps * h <= stop * (1 + 1e-12) else stop - (n_steps - 1) * h
        return cls(step_size=h, stop_time=stop, n_steps=n_steps, last_step=last_step, fine_steps=fine_steps,
                   record_every=record_every, fine_until=fine_until, n_rows=fine_steps + n_coarse + 1)

    def recorded(self, k: int) -> bool:
        """Whether the exchange at t_k is a row (the loops inline this test)."""
        return k < self.fine_steps or k % self.record_every == 0 or k == self.n_steps

    def time(self, k: int) -> float:
        return self.stop_time if k >= self.n_steps else k * self.step_size
