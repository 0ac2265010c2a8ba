"""``python -m cosim montecarlo`` on real Dask clusters: a ``dask scheduler`` with ``dask worker``
processes started here on 127.0.0.1 (tests/python/dask_cluster.py), and the local cluster the
command starts itself.

What is checked, each against an independent expectation:

- the table's figures for a few runs equal closed loops run one by one through
  ``cosim.driver.run`` with the same parameters (fresh instances, no Dask), and claims.json's
  figures for the nominal run; worst.toml reproduces the worst run bit for bit;
- the same seed gives the same table on 1 worker (local cluster) and on 2 (the cluster);
- a worker killed mid-study loses no run and duplicates none; with no failure allowed the lost
  batch becomes "worker died" rows and the study goes on, and --resume computes them;
- --resume after the driver was killed computes only the missing runs, to the same table;
- a step size too large gives rows with the FMU's message, margins <= 0 at the failing point.

The runs are short (0.05 s to 0.3 s of simulated time) and use the fmpy engine: each worker
would otherwise compile the numba loop first (test_montecarlo_engines.py shows both engines
give the same table). Needs the packaged FMUs.
"""

from __future__ import annotations

import math
import os
import re
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pyarrow.parquet as pq
import pytest

REPO = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO))
sys.path.insert(0, str(Path(__file__).resolve().parent))

pytest.importorskip("distributed")

from cosim import cli  # noqa: E402
from cosim.claims import RMS_WINDOW, claims_from_result, rms_window  # noqa: E402
from cosim.driver import run  # noqa: E402
from cosim.results import read_csv  # noqa: E402
from cosim.scenario import apply_set, builtin_scenario  # noqa: E402
from dask_cluster import bare_env, dask_cluster, wait_for  # noqa: E402

UNCERTAINTY = """
[plant]
m2 = { relative = 0.2 }
KN = { relative = 0.2 }
q0 = { inside_bounds = 0.9 }
enable_dr = { choice = [true, false] }
[controller]
Gamma1 = { log_uniform = [50.0, 200.0] }
"k1[1]" = { normal = [3.0, 0.5], within = [2.0, 4.0] }
[experiment]
step_size = { log_uniform = [1e-4, 1e-3] }
"""
#: The study run three ways below (killed worker, killed driver, no failure allowed).
LONG = ["--set", "stop_time=0.3", "--runs", "30", "--seed", "7", "--batch-size", "2"]
COMMON = ["--engine", "fmpy", "--no-figures", "--quiet"]
FIGURES = [f"{n}[{j}]" for n in ("min_margin", "max_abs_e1_after_2s", "rms_e1", "peak_abs_U") for j in (1, 2, 3)]


@pytest.fixture(scope="module")
def uncertainty(tmp_path_factory) -> Path:
    path = tmp_path_factory.mktemp("uncertainty") / "u.toml"
    path.write_text(UNCERTAINTY)
    return path


@pytest.fixture(scope="module")
def cluster(tmp_path_factory, plant_fmu):
    with dask_cluster(tmp_path_factory.mktemp("cluster"), 2) as c:
        yield c


def study(*args: str) -> int:
    return cli.main(["montecarlo", "--fmu-dir", str(REPO / "target" / "fmu"), *COMMON, *args])


def table(out: Path) -> dict[str, list]:
    """runs.parquet without the columns that say where and how fast a run ran."""
    t = pq.read_table(out / "runs.parquet").to_pydict()
    t.pop("wall_s")
    t.pop("worker")
    return t


def same(a: dict[str, list], b: dict[str, list]) -> bool:
    """Equal column by column, NaN equal to NaN (a figure a run had no window for)."""
    if list(a) != list(b):
        return False
    for k in a:
        for x, y in zip(a[k], b[k], strict=True):
            if not (x == y or (isinstance(x, float) and math.isnan(x) and math.isnan(y))):
                return False
    return True


def parameter_sets(row: dict) -> list[str]:
    """The row's sampled values as ``--set`` assignments (the independent way in)."""
    out = []
    for column, value in row.items():
        section, _, name = column.partition(".")
        if section == "experiment":
            out.append(f"{name}={value!r}")
        elif section in ("plant", "controller"):
            out.append(f"{column}={'true' if value is True else 'false' if value is False else repr(value)}")
    return out


def independent_run(row: dict, stop_time: float):
    sc = apply_set(builtin_scenario("case1"), f"stop_time={stop_time!r}")
    for s in parameter_sets(row):
        sc = apply_set(sc, s)
    return run(REPO / "target" / "fmu" / "fmu_plant.fmu", REPO / "target" / "fmu" / "fmu_controller.fmu", sc,
               record_every=1, progress=False)


def nan(x):
    return math.nan if x is None else x


def test_figures_equal_independent_closed_loops_and_worst_reproduces(cluster, uncertainty, tmp_path):
    out = tmp_path / "s"
    assert study("--scheduler", cluster.address, "--uncertainty", str(uncertainty), "--set", "stop_time=0.05",
                 "--runs", "6", "--seed", "3", "--out", str(out)) == 0
    rows = pq.read_table(out / "runs.parquet").to_pylist()
    assert [r["run"] for r in rows] == list(range(6))
    for row in rows:
        res = independent_run(row, 0.05)
        cc = claims_from_result(res)
        assert row["completed"] == res.ok and row["message"] == res.message
        assert row["t_end"] == (res.stop_time if res.ok else res.failed_time)
        # The same FMU calls on instances made equal by fmi2Reset: the figures are equal, not close.
        for jd in cc.joints:
            j = jd["joint"]
            assert row[f"min_margin[{j}]"] == jd["min_margin"]
            assert row[f"peak_abs_U[{j}]"] == jd["peak_abs_U"]
            assert math.isnan(row[f"max_abs_e1_after_2s[{j}]"]) and jd["max_abs_e1_after_2s"] is None  # 0.05 s < 2 s
            assert math.isnan(row[f"rms_e1[{j}]"])
            assert row[f"xi0[{j}]"] == res[f"xi{j}"][0]
        xi = max(max(abs(res[f"xi{j}"])) for j in (1, 2, 3))
        assert row["min_xi_margin"] == 1 - xi
        assert row["worker"] in cluster.worker_pids()
    # worst.toml is the worst run; `run --scenario` repeats it bit for bit.
    again = tmp_path / "again"
    assert cli.main(["run", "--scenario", str(out / "worst.toml"), "--out", str(again), "--no-figures", "--quiet",
                     "--fmu-dir", str(REPO / "target" / "fmu")]) in (0, 1)
    assert (again / "worst" / "worst.csv").read_bytes() == (out / "worst" / "worst.csv").read_bytes()
    import json

    worst = json.loads((out / "summary.json").read_text())["worst_run"]["run"]
    failed = [r for r in rows if not r["completed"]]
    expected = min(failed, key=lambda r: (r["t_end"], r["run"])) if failed else \
        min(rows, key=lambda r: (r["min_xi_margin"], r["run"]))
    assert worst == expected["run"]


def test_nominal_run_row_equals_claims_json(cluster, tmp_path):
    """Runs whose only uncertain value came out nominal (d_r on, the paper's case 1) against
    `run --case case1`'s claims.json, computed on every communication point too."""
    u = tmp_path / "u.toml"
    u.write_text("[plant]\nenable_dr = { choice = [true, false] }\n")
    out = tmp_path / "s"
    assert study("--scheduler", cluster.address, "--uncertainty", str(u), "--set", "stop_time=2.5", "--runs", "4",
                 "--out", str(out)) == 0
    ref = tmp_path / "ref"
    assert cli.main(["run", "--case", "case1", "--stop-time", "2.5", "--record-every", "1", "--out", str(ref),
                     "--no-figures", "--quiet", "--fmu-dir", str(REPO / "target" / "fmu")]) == 0
    import json

    joints = json.loads((ref / "claims.json").read_text())["cases"]["case1"]["joints"]
    rows = [r for r in pq.read_table(out / "runs.parquet").to_pylist() if r["plant.enable_dr"]]
    assert rows, "seed 0 draws d_r on in at least one of 4 runs"
    res = run(REPO / "target" / "fmu" / "fmu_plant.fmu", REPO / "target" / "fmu" / "fmu_controller.fmu",
              apply_set(builtin_scenario("case1"), "stop_time=2.5"), record_every=1, progress=False)
    for row in rows:
        for jd in joints:
            j = jd["joint"]
            assert row[f"min_margin[{j}]"] == jd["min_margin"]
            assert row[f"max_abs_e1_after_2s[{j}]"] == jd["max_abs_e1_after_2s"]
            assert row[f"peak_abs_U[{j}]"] == jd["peak_abs_U"]
            assert row[f"rms_e1[{j}]"] == rms_window(res.time, res[f"e1_{j}"], RMS_WINDOW[0], 2.5)


def test_same_seed_same_table_on_one_and_two_workers(cluster, uncertainty, tmp_path):
    args = ["--uncertainty", str(uncertainty), "--set", "stop_time=0.05", "--runs", "12", "--seed", "11",
            "--batch-size", "2"]
    assert study("--workers", "1", *args, "--out", str(tmp_path / "one")) == 0
    assert study("--scheduler", cluster.address, *args, "--out", str(tmp_path / "two")) == 0
    one, two = table(tmp_path / "one"), table(tmp_path / "two")
    assert same(one, two)
    workers = set(pq.read_table(tmp_path / "two" / "runs.parquet").column("worker").to_pylist())
    assert len(workers) == 2, "both workers ran batches"


def _wait_for_parts(out: Path, n: int, proc: subprocess.Popen | None = None) -> None:
    wait_for(f"{n} part(s) in {out}", lambda: len(list((out / "parts").glob("runs-*.parquet"))) >= n,
             procs=[proc] if proc else ())


def _command(*args: str) -> list[str]:
    return [sys.executable, "-m", "cosim", "montecarlo", "--fmu-dir", str(REPO / "target" / "fmu"), *COMMON, *args]


@pytest.fixture(scope="module")
def killed_worker_study(cluster, uncertainty, tmp_path_factory) -> Path:
    """The LONG study with one worker process killed (SIGKILL) once the first batch is in."""
    out = tmp_path_factory.mktemp("killed_worker") / "s"
    p = subprocess.Popen(_command("--scheduler", cluster.address, "--uncertainty", str(uncertainty), *LONG,
                                  "--out", str(out)), cwd=REPO, env=bare_env(), stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True)
    _wait_for_parts(out, 1, p)
    victim = next(iter(cluster.worker_pids().values()))
    os.kill(victim, signal.SIGKILL)
    stdout, stderr = p.communicate(timeout=600)
    assert p.returncode == 0, stderr
    assert "Traceback" not in stderr
    cluster.wait_for_workers(2)  # the nanny restarted it
    return out


def test_killed_worker_loses_no_run_and_duplicates_none(killed_worker_study):
    t = table(killed_worker_study)
    assert t["run"] == list(range(30))  # assemble() also refuses duplicates
    assert all(m != "worker died" for m in t["message"])


def test_resume_after_the_driver_was_killed(cluster, uncertainty, killed_worker_study, tmp_path, capsys):
    out = tmp_path / "s"
    p = subprocess.Popen(_command("--scheduler", cluster.address, "--uncertainty", str(uncertainty), *LONG,
                                  "--out", str(out)), cwd=REPO, env=bare_env(), stdout=subprocess.DEVNULL,
                         stderr=subprocess.DEVNULL)
    _wait_for_parts(out, 2, p)
    p.kill()
    p.wait()
    before = {x.name for x in (out / "parts").glob("runs-*.parquet")}
    assert not (out / "runs.parquet").exists()
    # Another seed is another study: refused, naming what differs, and nothing is computed.
    assert study("--scheduler", cluster.address, "--uncertainty", str(uncertainty), *LONG, "--seed", "8",
                 "--out", str(out), "--resume") == 2
    assert "seed: the study has 7, now 8" in capsys.readouterr().err
    assert {x.name for x in (out / "parts").glob("*.parquet")} == before
    assert study("--scheduler", cluster.address, "--uncertainty", str(uncertainty), *LONG, "--out", str(out),
                 "--resume") == 0
    import json

    summary = json.loads((out / "summary.json").read_text())
    done_before = sum(int(name.rsplit("-", 1)[1].split(".")[0]) for name in before)
    assert summary["computed_now"] == 30 - done_before
    assert before <= {x.name for x in (out / "parts").glob("runs-*.parquet")}
    assert same(table(out), table(killed_worker_study))
    # A larger --runs extends the study: only the new runs are computed, the old rows stay.
    longer = [*LONG[:3], "34", *LONG[4:]]
    assert study("--scheduler", cluster.address, "--uncertainty", str(uncertainty), *longer, "--out", str(out),
                 "--resume") == 0
    assert json.loads((out / "summary.json").read_text())["computed_now"] == 4
    extended = table(out)
    assert extended["run"] == list(range(34))
    assert same({k: v[:30] for k, v in extended.items()}, table(killed_worker_study))


def test_no_failure_allowed_gives_worker_died_rows_then_resume(uncertainty, killed_worker_study, tmp_path):
    """allowed-failures = 0: the batch on the killed worker is not retried; its runs become rows
    "worker died", the other batches complete; --resume computes those runs."""
    import dask
    import psutil

    out = tmp_path / "s"
    me = psutil.Process()

    def kill_a_worker():
        _wait_for_parts(out, 1)
        workers = [c for c in me.children(recursive=True) if "spawn_main" in " ".join(c.cmdline())]
        workers[0].kill()

    killer = threading.Thread(target=kill_a_worker, daemon=True)
    with dask.config.set({"distributed.scheduler.allowed-failures": 0}):
        killer.start()
        code = study("--workers", "2", "--uncertainty", str(uncertainty), *LONG, "--out", str(out))
        killer.join(timeout=60)
    t = table(out)
    died = [r for r, m in zip(t["run"], t["message"]) if m == "worker died"]
    assert t["run"] == list(range(30))
    assert code == 1 and 1 <= len(died) <= 2 * 2  # the batches that were running on it (batch size 2)
    assert study("--workers", "2", "--uncertainty", str(uncertainty), *LONG, "--out", str(out), "--resume") == 0
    assert same(table(out), table(killed_worker_study))


def test_step_size_too_large_gives_rows_with_the_fmus_message(cluster, tmp_path):
    u = tmp_path / "u.toml"
    u.write_text("[plant]\nq0 = { inside_bounds = 0.95 }\n[experiment]\nstep_size = { uniform = [3e-3, 1e-2] }\n")
    out = tmp_path / "s"
    assert study("--scheduler", cluster.address, "--uncertainty", str(u), "--set", "stop_time=0.5", "--runs", "4",
                 "--out", str(out)) == 0
    rows = pq.read_table(out / "runs.parquet").to_pylist()
    assert not any(r["completed"] for r in rows)
    facts = re.compile(r"q\[(\d)\] = (\S+) rad, allowed k_lower < q < k_upper with k_lower = (\S+) rad, "
                       r"k_upper = (\S+) rad")
    for row in rows:
        res = independent_run(row, 0.5)
        assert not res.ok and row["message"] == res.message and "FMU says" in row["message"]
        assert row["t_end"] == res.failed_time < 0.5
        m = facts.search(row["message"])
        assert m, row["message"]
        j, q, lower, upper = int(m[1]), float(m[2]), float(m[3]), float(m[4])
        # The margin at the failing point, from the controller's own numbers in its message.
        assert row[f"min_margin[{j}]"] == min(upper - q, q - lower) <= 0
        assert row["min_xi_margin"] <= 0
