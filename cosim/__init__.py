"""Closed-loop co-simulation of the robot plant and the neural adaptive barrier controller FMUs.

Modules: ``driver`` (the fmpy master), ``scenario`` (scenario files, parameter checks),
``claims`` (the paper's claims, computed from recorded data), ``figures`` (Figs. 3-9),
``results`` (CSV I/O), ``mockfmu`` (stand-in FMUs for tests and the per-call floor).
Command line: ``python -m cosim run --case all --out out/``.
"""

__all__ = ["driver", "scenario", "claims", "figures", "results", "modeldesc"]
