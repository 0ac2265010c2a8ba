"""The co-simulation driver on the FMI 3.0 FMUs (cosim.driver3, ``--fmi 3``) against itself on
the FMI 2.0 FMUs (cosim.driver): docs/fmi3.md promises that the FMI 3.0 closed loop gives the
FMI 2.0 closed loop's numbers bit for bit, Gauss-Seidel (Event Mode) and Jacobi (Step Mode
only) alike. The FMI 2.0 run is the independent expectation: another standard's binaries,
another calling sequence, the scalar interface instead of arrays. Equality is bitwise (the
IEEE bit patterns of every recorded value, no tolerance): the promise is identity, and both
runs evaluate the same model code on the same values in the same order.

Also: the element view of the FMI 3.0 descriptions against the FMI 2.0 descriptions (names,
types, causality, start values), failures at the same place with the same FMU words, the
command line (``--fmi`` refused values, missing FMI 3.0 FMUs, an FMU of the other standard), and
``check``/``run`` writing the same files for either standard.

Needs both packagings: target/fmu/<id>.fmu and target/fmu/fmi3/<id>.fmu (`cargo fmu`; FMU_DIR
and FMU3_DIR override the folders).
"""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

REPO = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO))

from cosim import claims as cl  # noqa: E402
from cosim import driver, driver3  # noqa: E402
from cosim.driver import RunResult  # noqa: E402
from cosim.modeldesc import FmuFileError, read_model_description  # noqa: E402
from cosim.modeldesc3 import read_model_description3  # noqa: E402
from cosim.probe import check_with_fmus  # noqa: E402
from cosim.probe3 import check_with_fmus3  # noqa: E402
from cosim.scenario import apply_set, builtin_scenario  # noqa: E402

FMU_IDS = ("fmu_plant", "fmu_controller")


@pytest.fixture(scope="session")
def fmi3_dir() -> Path:
    folder = Path(os.environ.get("FMU3_DIR", REPO / "target" / "fmu" / "fmi3"))
    for ident in FMU_IDS:
        if not (folder / f"{ident}.fmu").is_file():
            pytest.fail(f"{folder / ident}.fmu is missing although {ident}/fmi3/modelDescription.xml is committed: "
                        f"run `cargo fmu`")
    return folder


@pytest.fixture(scope="session")
def fmi2(plant_fmu, controller_fmu) -> tuple[Path, Path]:
    return plant_fmu, controller_fmu


@pytest.fixture(scope="session")
def fmi3(fmi3_dir) -> tuple[Path, Path]:
    return fmi3_dir / "fmu_plant.fmu", fmi3_dir / "fmu_controller.fmu"


def scenario(case: str, *sets: str):
    sc = builtin_scenario(case)
    for s in sets:
        sc = apply_set(sc, s)
    return sc


def bits(x: np.ndarray) -> np.ndarray:
    """The IEEE 754 bit patterns (so that 0.0 and -0.0, or two NaNs of different payloads, differ)."""
    return np.ascontiguousarray(x, dtype=np.float64).view(np.uint64)


#: The FMI 2.0 calls a failure report may name, and their FMI 3.0 counterparts.
CALLS = {"fmi2SetReal": "fmi3SetFloat64", "fmi2SetInteger": "fmi3SetInt64", "fmi2SetBoolean": "fmi3SetBoolean",
         "fmi2GetReal": "fmi3GetFloat64", "fmi2ExitInitializationMode": "fmi3ExitInitializationMode",
         "fmi2DoStep": "fmi3DoStep"}


#: The sentence an FMU adds to an error about the state its instance is now in: the standards'
#: state machines differ there (FMI 2.0 Error, FMI 3.0 Terminated), the rest of a message not.
INSTANCE_STATE = re.compile(r" The instance is now "
                            r"(in the Error state \(.*?accepted\)|Terminated \(.*?bring it back)\.")


def in_fmi3_terms(text: str) -> str:
    for fmi2_call, fmi3_call in CALLS.items():
        text = text.replace(fmi2_call, fmi3_call)
    return text


def without_state(message: str) -> str:
    """``message`` without the instance-state sentence (and the full stop that then ends it)."""
    return INSTANCE_STATE.sub("", message).rstrip(".")


def assert_same_run(r2: RunResult, r3: RunResult, same_words: bool = True) -> None:
    """Every recorded signal bit for bit, the same rows, the same end and the same parameters;
    and, with ``same_words``, the same failure report but for the call names and the instance
    state sentence."""
    assert list(r3.columns) == list(r2.columns)
    assert len(r3.time) == len(r2.time)
    for name in r2.columns:
        differ = np.nonzero(bits(r2[name]) != bits(r3[name]))[0]
        assert differ.size == 0, (f"{name} differs at {differ.size} rows, first t = {r2.time[differ[0]]}: "
                                  f"FMI 2.0 {r2[name][differ[0]]!r}, FMI 3.0 {r3[name][differ[0]]!r}")
    assert (r3.status, r3.steps_done, r3.step_size, r3.stop_time, r3.ordering, r3.record_every) == \
        (r2.status, r2.steps_done, r2.step_size, r2.stop_time, r2.ordering, r2.record_every)
    assert r3.parameters == r2.parameters
    assert (r3.failed_unit, r3.failed_time) == (r2.failed_unit, r2.failed_time)
    # The failure report names the other standard's call; the rest is word for word.
    assert r3.failed_call == (in_fmi3_terms(r2.failed_call) if r2.failed_call else None)
    if same_words:
        assert without_state(r3.message) == without_state(in_fmi3_terms(r2.message))


def both(fmi2, fmi3, sc, **kw) -> tuple[RunResult, RunResult]:
    return driver.run(*fmi2, sc, progress=False, **kw), driver3.run(*fmi3, sc, progress=False, **kw)


# ---------------------------------------------------------------------------------------------
# The descriptions: the element view of FMI 3.0 is FMI 2.0's variables
# ---------------------------------------------------------------------------------------------


@pytest.mark.parametrize("role", [0, 1], ids=["plant", "controller"])
def test_element_view_is_the_fmi2_interface(fmi2, fmi3, role):
    md2, md3 = read_model_description(fmi2[role]), read_model_description3(fmi3[role])
    assert md3.fmi_version.startswith("3.") and md2.fmi_version.startswith("2.")
    assert md3.model_identifier == md2.model_identifier
    assert (md3.default_start, md3.default_stop, md3.default_step) == \
        (md2.default_start, md2.default_stop, md2.default_step)
    # FMI 3.0 has more (time, and the controller's W1, W2 matrices); every FMI 2.0 variable is an
    # element of the same name, type, causality and start value (the same bits).
    for name, v2 in md2.variables.items():
        v3 = md3.variables.get(name)
        assert v3 is not None, f"{name} has no FMI 3.0 element"
        assert (v3.type, v3.causality) == (v2.type, v2.causality), name
        if v2.causality == "parameter":
            assert v3.variability == v2.variability, name
        if isinstance(v2.start, float):
            assert bits(np.array([v3.start])) == bits(np.array([v2.start])), name
        else:
            assert v3.start == v2.start, name
    extra = sorted(set(md3.variables) - set(md2.variables))
    expected_extra = {"plant": ["time"],
                      "controller": ["time"] + [f"W{k}[{i},{j}]" for k in (1, 2) for i in range(1, 11)
                                                for j in range(1, 4)]}["controller" if role else "plant"]
    assert extra == sorted(expected_extra)


# ---------------------------------------------------------------------------------------------
# The runs, bit for bit
# ---------------------------------------------------------------------------------------------


@pytest.mark.parametrize("case", ["case1", "case2"])
def test_full_case_gauss_seidel_default_step(fmi2, fmi3, case):
    """The paper's run (scenario stop time, h = 1e-4), and the claims made from it."""
    r2, r3 = both(fmi2, fmi3, scenario(case))
    assert r2.ok, r2.message
    assert_same_run(r2, r3)
    c2, c3 = cl.claims_from_result(r2).to_dict(), cl.claims_from_result(r3).to_dict()
    c2["run"].pop("wall_time_s"), c3["run"].pop("wall_time_s")
    assert c3 == c2


# (case, ordering, step size, stop time): the default step, finer, coarser, one that does not
# divide the stop time (a shorter last step), and h = 1e-3, where case 1 leaves the joint-2
# bound at t = 0.52 s (docs/model.md §4): the failure is reproduced too.
SHORT_RUNS = [
    (case, ordering, h, stop)
    for case in ("case1", "case2")
    for ordering in ("gauss-seidel", "jacobi")
    for h, stop in ((1e-4, 0.3), (5e-5, 0.1), (2.5e-4, 0.5), (3e-4, 0.5), (1e-3, 1.0))
]


@pytest.mark.parametrize("case, ordering, h, stop", SHORT_RUNS)
def test_short_runs(fmi2, fmi3, case, ordering, h, stop):
    sc = scenario(case, f"stop_time={stop!r}", f"step_size={h!r}")
    r2, r3 = both(fmi2, fmi3, sc, ordering=ordering)
    assert_same_run(r2, r3)


def test_h_1e3_failure_is_reproduced(fmi2, fmi3):
    """The coarse run of SHORT_RUNS that stops: both stop in the controller at the same step."""
    r2, r3 = both(fmi2, fmi3, scenario("case1", "stop_time=1.0", "step_size=1e-3"))
    assert not r2.ok and r2.failed_unit == "controller" and "joint 2" in r2.message
    assert_same_run(r2, r3)


@pytest.mark.parametrize("ordering", ["gauss-seidel", "jacobi"])
def test_partial_arrays_booleans_and_enumeration(fmi2, fmi3, ordering):
    """Scenario values onto FMI 3.0 arrays: one element of an array (the others keep their
    start), a whole array, Booleans, and the Enumeration (fmi3SetInt64)."""
    sc = scenario("case1", "stop_time=0.3", "controller.k1[2]=5", "controller.u_M=[25.0, 28.0, 18.0]",
                  "plant.enable_f=false", "plant.q0[3]=-0.55", "controller.adaptation_method=1")
    r2, r3 = both(fmi2, fmi3, sc, ordering=ordering)
    assert r2.ok, r2.message
    assert r3.parameters["controller"]["k1[1]"] == 3.0 and r3.parameters["controller"]["k1[2]"] == 5.0
    assert_same_run(r2, r3)


def test_record_every(fmi2, fmi3):
    r2, r3 = both(fmi2, fmi3, scenario("case2", "stop_time=0.4"), record_every=7, fine_until=0.05)
    assert_same_run(r2, r3)


#: Values the FMUs refuse, or a start they cannot compute (test_cosim_cli.py's list), and
#: whether the FMU words it alike in both standards (an Enumeration's rule is FMI 3.0's).
FMU_REFUSALS = [
    ("plant.m2=-1", "plant", "m2 = -1 refused: must be > 0", True),
    ("controller.a_o[1]=0", "controller", "a_o[1] = 0 refused: must be > 0", True),
    ("controller.adaptation_method=7", "controller", "adaptation_method = 7 refused", False),
    ("plant.q0[2]=1.6", "plant", "q0[2] = 1.6", True),
    ("plant.q0[1]=1.0", "controller", "joint 1 is outside its constraint at t = 0 s", True),
]


@pytest.mark.parametrize("ordering", ["gauss-seidel", "jacobi"])
@pytest.mark.parametrize("assignment, unit, says, same_words", FMU_REFUSALS)
def test_refusals_stop_both_alike(fmi2, fmi3, assignment, unit, says, same_words, ordering):
    sc = scenario("case1", "stop_time=0.01", assignment)
    r2, r3 = both(fmi2, fmi3, sc, ordering=ordering)
    for r in (r2, r3):
        assert not r.ok and r.failed_unit == unit and says in r.message and len(r.time) == 0, r.message
        assert any(says in rec.message for rec in r.log)
    assert_same_run(r2, r3, same_words)


@pytest.mark.parametrize("assignment, unit, says, same_words", FMU_REFUSALS)
def test_check_refuses_alike(fmi2, fmi3, assignment, unit, says, same_words):
    sc = scenario("case1", "stop_time=0.01", assignment)
    c2, c3 = check_with_fmus(*fmi2, sc), check_with_fmus3(*fmi3, sc)
    assert not c2.ok and not c3.ok
    assert c3.failure.unit == c2.failure.unit == unit
    assert c3.failure.call == in_fmi3_terms(c2.failure.call)
    assert says in c3.message and says in c2.message
    if same_words:
        assert without_state(c3.message) == without_state(in_fmi3_terms(c2.message))


def test_check_reads_the_first_row(fmi2, fmi3):
    """The FMI 3.0 check's outputs at t = 0, element by element, are the FMI 2.0 check's."""
    sc = scenario("case2", "controller.k1[1]=30", "plant.enable_dr=false")
    c2, c3 = check_with_fmus(*fmi2, sc), check_with_fmus3(*fmi3, sc)
    assert c2.ok and c3.ok, (c2.message, c3.message)
    for unit in ("plant", "controller"):
        assert set(c2.outputs[unit]) <= set(c3.outputs[unit])
        for name, v in c2.outputs[unit].items():
            assert bits(np.array([c3.outputs[unit][name]])) == bits(np.array([v])), (unit, name)


def test_the_fmi3_run_refuses_fmi2_fmus(fmi2):
    with pytest.raises(FmuFileError, match="not 3.0"):
        driver3.run(*fmi2, scenario("case1", "stop_time=0.01"), progress=False)


def test_missing_fmi3_fmu_says_how_to_build(tmp_path, fmi3):
    with pytest.raises(FileNotFoundError, match=r"cargo fmu.*target/fmu/fmi3/fmu_plant\.fmu"):
        driver3.run(tmp_path / "fmu_plant.fmu", fmi3[1], scenario("case1"), progress=False)


# ---------------------------------------------------------------------------------------------
# The command line
# ---------------------------------------------------------------------------------------------


def cosim(*args: str) -> subprocess.CompletedProcess:
    p = subprocess.run([sys.executable, "-m", "cosim", *args], cwd=REPO, capture_output=True, text=True, timeout=300)
    assert "Traceback" not in p.stderr and "Traceback" not in p.stdout, p.stderr
    return p


@pytest.mark.parametrize("command", ["run", "check"])
@pytest.mark.parametrize("value", ["4", "three", "2.1", ""])
def test_bad_fmi_value(command, value):
    p = cosim(command, "--fmi", value)
    assert p.returncode == 2
    assert f"--fmi: {value!r} is not an FMI version this driver runs: give 2 (FMI 2.0) or 3 (FMI 3.0)" in p.stderr
    assert "usage:" in p.stderr


@pytest.mark.parametrize("command", ["run", "check"])
def test_missing_fmi3_fmus(tmp_path, command):
    extra = ["--out", str(tmp_path / "out")] if command == "run" else []
    p = cosim(command, "--fmi", "3", "--fmu-dir", str(tmp_path), *extra)
    assert p.returncode == 2
    assert "FMI 3.0 FMU(s) not found" in p.stderr and "run `cargo fmu`" in p.stderr
    assert "target/fmu/fmi3/fmu_plant.fmu" in p.stderr
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize("command", ["run", "check"])
def test_fmus_of_the_other_standard(tmp_path, fmi2, fmi3, command):
    extra = ["--out", str(tmp_path / "out"), "--stop-time", "0.01"] if command == "run" else []
    p = cosim(command, "--fmi", "3", "--fmu-dir", str(fmi2[0].parent), "--case", "case1", *extra)
    assert p.returncode == 2
    assert "is an FMI 2.0 FMU, but --fmi 3 runs FMI 3.0 FMUs: run it with --fmi 2" in p.stderr
    p = cosim(command, "--fmu-dir", str(fmi3[0].parent), "--case", "case1", *extra)
    assert p.returncode == 2
    assert "is an FMI 3.0 FMU, but --fmi 2 runs FMI 2.0 FMUs: run it with --fmi 3" in p.stderr
    assert not (tmp_path / "out").exists()


def test_check_prints_the_same(fmi2, fmi3):
    p2 = cosim("check", "--fmu-dir", str(fmi2[0].parent), "--set", "controller.k1[1]=30")
    p3 = cosim("check", "--fmi", "3", "--fmu-dir", str(fmi3[0].parent), "--set", "controller.k1[1]=30")
    assert p2.returncode == p3.returncode == 0, (p2.stderr, p3.stderr)
    assert "case1: OK" in p3.stdout and "case2: OK" in p3.stdout
    assert p3.stdout == p2.stdout


def test_check_refusal_exit_1(fmi3):
    p = cosim("check", "--fmi", "3", "--fmu-dir", str(fmi3[0].parent), "--case", "case1", "--set", "plant.m2=-1")
    assert p.returncode == 1
    assert "plant FMU refused the scenario in fmi3SetFloat64(m2=-1.0)" in p.stderr and "m2 = -1 refused" in p.stderr


@pytest.mark.parametrize("ordering", ["gauss-seidel", "jacobi"])
def test_run_writes_the_same_files(tmp_path, fmi2, fmi3, ordering):
    """CSV, scenario, figures and claims of `run --fmi 3` are FMI 2.0's byte for byte (the claims
    but for the loop's wall time)."""
    common = ["--case", "case1", "--stop-time", "0.25", "--ordering", ordering, "--quiet"]
    p2 = cosim("run", "--fmu-dir", str(fmi2[0].parent), "--out", str(tmp_path / "2"), *common)
    p3 = cosim("run", "--fmi", "3", "--out", str(tmp_path / "3"), "--fmu-dir", str(fmi3[0].parent), *common)
    assert p2.returncode == p3.returncode == 0, (p2.stderr, p3.stderr)
    files = sorted(p.relative_to(tmp_path / "2") for p in (tmp_path / "2").rglob("*") if p.is_file())
    assert files == sorted(p.relative_to(tmp_path / "3") for p in (tmp_path / "3").rglob("*") if p.is_file())
    assert len([f for f in files if f.suffix == ".png"]) == 6
    for f in files:
        if f.name in ("claims.json", "claims.md"):
            continue
        assert (tmp_path / "3" / f).read_bytes() == (tmp_path / "2" / f).read_bytes(), f
    j2, j3 = (json.loads((tmp_path / d / "claims.json").read_text()) for d in ("2", "3"))
    for j in (j2, j3):
        j["cases"]["case1"]["run"].pop("wall_time_s")
    assert j3 == j2
    md2, md3 = (re.sub(r"loop wall time [0-9.]+ s", "", (tmp_path / d / "claims.md").read_text()) for d in ("2", "3"))
    assert md3 == md2 and "case1" in md2
