"""The study's worker plugin: the FMUs' bytes and the driver's code, to every worker once.

A worker needs nothing but the Python environment of requirements*.txt (no checkout, no FMU
files): :class:`StudyShipment` carries the two .fmu files and a zip of the ``cosim`` package
the driver runs, and travels by value (this module imports only the standard library and
``distributed``, so the worker can unpickle it before it has ``cosim``). ``setup`` runs once
per worker process, also on a worker that joins or restarts later: it writes both into the
worker's own scratch folder, puts the code first on ``sys.path`` and loads the FMUs there
(``cosim.montecarlo.worker.install``). The plugin's name holds a hash of everything it
carries, and it is idempotent: a second study with the same FMUs and code on the same cluster
reuses what the workers already hold.
"""

from __future__ import annotations

import hashlib
import io
import sys
import zipfile
from pathlib import Path

from distributed.diagnostics.plugin import WorkerPlugin

PACKAGE = "cosim"


def package_zip(package_dir: Path) -> bytes:
    """The package's .py files (and nothing else: no caches), zipped in a fixed order."""
    buf = io.BytesIO()
    with zipfile.ZipFile(buf, "w", zipfile.ZIP_DEFLATED) as zf:
        for path in sorted(package_dir.rglob("*.py")):
            if "__pycache__" in path.parts:
                continue
            info = zipfile.ZipInfo(str(Path(PACKAGE) / path.relative_to(package_dir)), date_time=(1980, 1, 1, 0, 0, 0))
            zf.writestr(info, path.read_bytes())
    return buf.getvalue()


def shipment_key(code: bytes, fmus: dict[str, bytes]) -> str:
    h = hashlib.sha256(code)
    for role in sorted(fmus):
        h.update(role.encode())
        h.update(hashlib.sha256(fmus[role]).digest())
    return h.hexdigest()[:16]


class StudyShipment(WorkerPlugin):
    """FMUs (role -> bytes), the code and the engine, set up once in each worker process."""

    idempotent = True

    def __init__(self, code: bytes, fmus: dict[str, bytes], engine: str, step_size: float) -> None:
        self.code, self.fmus, self.engine, self.step_size = code, fmus, engine, step_size
        self.key = shipment_key(code + engine.encode(), fmus)
        self.name = f"cosim-montecarlo-{self.key}"

    def setup(self, worker) -> None:
        root = Path(worker.local_directory) / self.name
        src = root / "src"
        if not (src / PACKAGE / "__init__.py").is_file():
            with zipfile.ZipFile(io.BytesIO(self.code)) as zf:
                zf.extractall(src)
        paths = {}
        for role, data in self.fmus.items():
            path = root / f"{role}.fmu"
            if not path.is_file():
                tmp = path.with_suffix(".tmp")
                tmp.write_bytes(data)
                tmp.replace(path)
            paths[role] = str(path)
        self._use_code(str(src))
        from cosim.montecarlo import worker as study_worker

        study_worker.install(self.key, paths["plant"], paths["controller"], self.engine, self.step_size)
        self._worker_module = study_worker

    @staticmethod
    def _use_code(src: str) -> None:
        """The shipped package first on sys.path; a ``cosim`` imported from elsewhere before
        (another study's code on a long-lived worker) is forgotten, so that this one loads."""
        if sys.path[:1] != [src]:
            if src in sys.path:
                sys.path.remove(src)
            sys.path.insert(0, src)
        loaded = sys.modules.get(PACKAGE)
        if loaded is not None and not str(getattr(loaded, "__file__", "")).startswith(src):
            for name in [m for m in sys.modules if m == PACKAGE or m.startswith(PACKAGE + ".")]:
                del sys.modules[name]

    def teardown(self, worker) -> None:
        module = getattr(self, "_worker_module", None)
        if module is not None:
            module.uninstall(self.key)

    def __getstate__(self):  # what setup() loaded stays on the worker
        state = dict(self.__dict__)
        state.pop("_worker_module", None)
        return state


def batch_task():
    """The task function. The scheduler unpickles every task it is given, and it has no
    ``cosim`` (only the workers get it, from the plugin): the function must travel by value, and
    only built-in types may cross (the base scenario as a dict, the rows as dicts). Dask pickles
    a graph with plain pickle, which would send a module-level function by reference; a function
    made here cannot be, so Dask falls back to cloudpickle, which sends it by value."""

    def run_batch(key: str, base: dict, batch: list) -> list:
        from cosim.montecarlo import worker as study_worker
        from cosim.scenario import Scenario

        return study_worker.run_batch(key, Scenario(**base), batch)

    return run_batch
