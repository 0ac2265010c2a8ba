"""Closed-loop co-simulation of the robot plant and the neural adaptive barrier controller FMUs.

Modules: ``driver`` (the closed loop: one run, parameters in, trajectory or failure out),
``fmu`` (one FMU through its C functions, with a per-run log), ``schedule`` (time grid and
recorded rows), ``probe`` (ask the FMUs whether a scenario can start), ``scenario`` (scenario
files, parameter checks), ``claims`` (the paper's claims, computed from recorded data),
``figures`` (Figs. 3-9), ``results`` (CSV I/O), ``outputs`` (the files of one run), ``ssp``
(the closed loop as an SSP archive), ``cli`` (the command line).
Command line: ``python -m cosim run --case all --out out/``.
"""

__all__ = ["claims", "cli", "driver", "figures", "fmu", "modeldesc", "outputs", "probe", "results", "scenario",
           "schedule", "ssp"]
