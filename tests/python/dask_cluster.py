"""A real Dask cluster for the tests: ``dask scheduler`` and ``dask worker`` processes on
127.0.0.1, as a user starts them from this repository's Python environment.

The workers run in a scratch folder with no PYTHONPATH: they have the environment's packages
and nothing of the checkout, so a study that runs on them proves that the worker plugin
carries everything (the FMUs and the code). Waits poll for what they wait for (the scheduler
file, the workers' registration), never a fixed sleep.
"""

from __future__ import annotations

import json
import os
import signal
import socket
import subprocess
import sys
import time
from contextlib import contextmanager
from pathlib import Path
from typing import Iterator

BIN = Path(sys.executable).parent
STARTUP_TIMEOUT = 180.0  # s: a busy 2-core machine takes tens of seconds to import distributed


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def bare_env(extra: dict[str, str] | None = None) -> dict[str, str]:
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    env.update(extra or {})
    return env


def wait_for(what: str, ready, timeout: float = STARTUP_TIMEOUT, procs=()) -> None:
    deadline = time.monotonic() + timeout
    while not ready():
        for p in procs:
            if p.poll() is not None:
                raise RuntimeError(f"{what}: a process exited with {p.returncode}: {p.args}")
        if time.monotonic() > deadline:
            raise TimeoutError(f"{what}: not ready after {timeout:g} s")
        time.sleep(0.1)


class Cluster:
    def __init__(self, folder: Path, env: dict[str, str]) -> None:
        self.folder, self.env = folder, env
        self.port = free_port()
        self.address = f"tcp://127.0.0.1:{self.port}"
        self.scheduler: subprocess.Popen | None = None
        self.workers: list[subprocess.Popen] = []

    def _spawn(self, args: list[str], log: str) -> subprocess.Popen:
        out = open(self.folder / log, "ab")
        return subprocess.Popen(args, cwd=self.folder, env=self.env, stdout=out, stderr=subprocess.STDOUT,
                                start_new_session=True)

    def start_scheduler(self) -> None:
        sched_file = self.folder / "scheduler.json"
        self.scheduler = self._spawn([str(BIN / "dask"), "scheduler", "--host", "127.0.0.1", "--port", str(self.port),
                                      "--no-dashboard", "--scheduler-file", str(sched_file)], "scheduler.log")
        wait_for("dask scheduler", lambda: sched_file.is_file() and json.loads(sched_file.read_text() or "{}"),
                 procs=[self.scheduler])

    def add_worker(self, name: str) -> None:
        scratch = self.folder / name
        scratch.mkdir(exist_ok=True)
        self.workers.append(self._spawn(
            [str(BIN / "dask"), "worker", self.address, "--nthreads", "1", "--nworkers", "1", "--no-dashboard",
             "--host", "127.0.0.1", "--name", name, "--local-directory", str(scratch)], f"{name}.log"))

    def client(self):
        from distributed import Client

        return Client(self.address, timeout="60s")

    def wait_for_workers(self, n: int) -> None:
        with self.client() as c:
            c.wait_for_workers(n, timeout=STARTUP_TIMEOUT)

    def worker_pids(self) -> dict[str, int]:
        """Worker address -> pid of the worker process (the nanny's child, the one that computes)."""
        with self.client() as c:
            return c.run(os.getpid)

    def stop(self) -> None:
        for p in [*self.workers, self.scheduler]:
            if p is not None and p.poll() is None:
                os.killpg(p.pid, signal.SIGTERM)
        for p in [*self.workers, self.scheduler]:
            if p is None:
                continue
            try:
                p.wait(timeout=30)
            except subprocess.TimeoutExpired:
                os.killpg(p.pid, signal.SIGKILL)
                p.wait()


@contextmanager
def dask_cluster(folder: Path, n_workers: int, env: dict[str, str] | None = None) -> Iterator[Cluster]:
    """A scheduler on a free port of 127.0.0.1 (no dashboard) and ``n_workers`` single-threaded
    workers, each under a nanny (which restarts a worker process that dies)."""
    folder.mkdir(parents=True, exist_ok=True)
    cluster = Cluster(folder, bare_env(env))
    try:
        cluster.start_scheduler()
        for i in range(n_workers):
            cluster.add_worker(f"w{i + 1}")
        cluster.wait_for_workers(n_workers)
        yield cluster
    finally:
        cluster.stop()
