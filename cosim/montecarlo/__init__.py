"""Monte-Carlo closed loops on Dask: ``python -m cosim montecarlo``.

Modules: ``uncertainty`` (the uncertainty file, names against the FMUs, drawing a run's values
from (seed, run)), ``precheck`` (the FMUs judge every range's ends before anything runs),
``worker`` (a worker process: FMUs loaded once, instances reused with fmi2Reset, a run's
row), ``metrics`` (a run's figures with cosim/claims.py's functions), ``shipping`` (the worker
plugin that carries the FMUs and the code), ``runner`` (the cluster, the batches, the parts),
``study`` (manifest, parts, table, summary), ``report`` (worst run, figures), ``command`` (the
command line).
"""
