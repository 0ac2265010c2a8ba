"""``python -m cosim`` with bad input of every kind it accepts, run as a user runs it (a
subprocess): each gives a message naming what was wrong, the documented exit status (2: bad
command line, scenario or files; 1: an FMU refused a value or stopped the run) and never a
Python traceback. Runs stopped by an FMU still write what they have.

Needs the packaged FMUs (`cargo fmu`): the values refused here are refused by the FMUs
themselves, which only the real ones know.
"""

from __future__ import annotations

import json
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO))

from cosim.results import read_csv  # noqa: E402

SHORT = ["--stop-time", "0.01"]  # runs that succeed need not be long


def cosim(*args: str, cwd: Path = REPO) -> subprocess.CompletedProcess:
    p = subprocess.run([sys.executable, "-m", "cosim", *args], cwd=cwd, capture_output=True, text=True, timeout=300)
    assert "Traceback" not in p.stderr and "Traceback" not in p.stdout, p.stderr
    return p


@pytest.fixture(scope="module")
def built_dir(plant_fmu: Path, controller_fmu: Path) -> Path:
    assert plant_fmu.parent == controller_fmu.parent
    return plant_fmu.parent


def strict_json(path: Path):
    """json.load refusing NaN and Infinity (not JSON)."""
    def refuse(token):
        raise ValueError(f"{path}: {token} is not JSON")

    return json.loads(path.read_text(), parse_constant=refuse)


# ---------------------------------------------------------------------------------------------
# The command line itself (argparse): exit 2 with a usage message
# ---------------------------------------------------------------------------------------------


@pytest.mark.parametrize("args, must_contain", [
    ([], "required"),
    (["bench"], "invalid choice"),  # moved to benches/python/fmpy_bench.py
    (["run", "--case", "case3"], "invalid choice: 'case3'"),
    (["run", "--ordering", "sideways"], "invalid choice: 'sideways'"),
    (["run", "--step-size", "abc"], "--step-size: 'abc' is not a number of seconds"),
    (["run", "--step-size", "0"], "--step-size: '0': must be a finite number of seconds > 0"),
    (["run", "--step-size", "-1e-4"], "--step-size"),
    (["run", "--step-size", "nan"], "--step-size: 'nan'"),
    (["run", "--step-size", "inf"], "--step-size: 'inf'"),
    (["check", "--stop-time", "0"], "--stop-time: '0'"),
    (["check", "--stop-time", "ten"], "--stop-time: 'ten' is not a number"),
    (["run", "--record-every", "0"], "--record-every: '0': must be at least 1"),
    (["run", "--record-every", "2.5"], "--record-every: '2.5' is not an integer"),
    (["run", "--csv-interval", "-1e-3"], "--csv-interval"),
    (["run", "--no-such-option"], "unrecognized arguments"),
])
def test_bad_command_line(args, must_contain):
    p = cosim(*args)
    assert p.returncode == 2, p.stderr
    assert must_contain in p.stderr and "usage:" in p.stderr


# ---------------------------------------------------------------------------------------------
# Scenarios refused before anything runs: exit 2, nothing written
# ---------------------------------------------------------------------------------------------


@pytest.mark.parametrize("assignment, must_contain", [
    # malformed --set
    ("controller.k1[1]", "expected KEY=VALUE"),
    ("ctrl.k1[1]=3", "plant.NAME / controller.NAME"),
    ("=3", "plant.NAME / controller.NAME"),
    ("plant.=1", "plant.NAME / controller.NAME"),
    ("controller.k1[1]=abc", "is not a TOML value"),
    ("step_size=fast", "is not a TOML value"),
    ("stop_time=-1", "must be a finite number > 0"),
    ("step_size=0", "must be a finite number > 0"),
    ("step_size=20", "step_size 20.0 > stop_time"),
    ("name=../elsewhere", "cannot be a folder name"),
    ("name=", "must not be empty"),
    ("stop_time=1e12", "more than half this machine's memory"),
    # unknown names
    ("controller.kl[1]=3", "close matches: k3[1], k2[1], k1[1]"),
    ("controller.k1[4]=3", "no parameter named 'k1[4]'"),
    ("plant.U[1]=3", "not a parameter"),
    ("plant.q00=[0, 0, 0]", "q00"),
    # wrong types
    ("plant.enable_dr=1", "expected a Boolean"),
    ("controller.Gamma1=true", "expected a Real"),
    ("controller.a_o=[0.1, 0.2]", "array of length 2"),
    ("plant.q0=0.1", "is an array of 3"),
    ("plant.m2=[1, 2, 3]", "is a scalar"),
    ("controller.adaptation_method=1.5", "expected an Integer"),
    ("controller.k1[1]=nan", "expected a finite Real"),
])
@pytest.mark.parametrize("command", ["run", "check"])
def test_refused_scenario_values(built_dir, tmp_path, command, assignment, must_contain):
    out = tmp_path / "out"
    extra = ["--out", str(out)] if command == "run" else []
    p = cosim(command, "--case", "case1", "--fmu-dir", str(built_dir), "--set", assignment, *extra)
    assert p.returncode == 2, (p.stdout, p.stderr)
    assert must_contain in p.stderr and "error:" in p.stderr
    assert not out.exists()  # refused before anything ran


@pytest.mark.parametrize("content, must_contain", [
    (b"stop_time = = 1\n", "is not valid TOML"),
    (b"stop_tme = 1.0\n", "unknown top-level key 'stop_tme' (did you mean stop_time"),
    (b'step_size = "1e-4"\n', "step_size: expected a number"),
    (b"stop_time = 0.0\n", "stop_time: must be a finite number > 0"),
    (b"plant = 3\n", "[plant] must be a table"),
    (b'name = "a/b"\n', "cannot be a folder name"),
    (b"[actuator]\nx = 1\n", "unknown top-level key 'actuator'"),
    (b"[plant]\nm9 = 1.0\n", "no parameter named 'm9'"),
    (b"[controller]\nk1 = [1.0, 2.0]\n", "array of length 2"),
    (b"stop_time = 1.0\n\xff\xfe\n", "is not UTF-8 text"),
])
def test_bad_scenario_file(built_dir, tmp_path, content, must_contain):
    f = tmp_path / "bad.toml"
    f.write_bytes(content)
    for command in ("run", "check"):
        extra = ["--out", str(tmp_path / "out")] if command == "run" else []
        p = cosim(command, "--scenario", str(f), "--fmu-dir", str(built_dir), *extra)
        assert p.returncode == 2, (command, p.stdout, p.stderr)
        assert must_contain in p.stderr, (command, p.stderr)
    assert not (tmp_path / "out").exists()


def test_scenario_file_missing_or_a_folder(built_dir, tmp_path):
    p = cosim("check", "--scenario", str(tmp_path / "nope.toml"), "--fmu-dir", str(built_dir))
    assert p.returncode == 2 and "nope.toml not found" in p.stderr
    p = cosim("check", "--scenario", str(tmp_path), "--fmu-dir", str(built_dir))
    assert p.returncode == 2 and "is a folder, not a TOML file" in p.stderr


def test_scenario_and_case_together(built_dir):
    p = cosim("check", "--scenario", str(REPO / "scenarios" / "case2.toml"), "--case", "case1",
              "--fmu-dir", str(built_dir))
    assert p.returncode == 2 and "either --scenario or --case" in p.stderr


# ---------------------------------------------------------------------------------------------
# Missing or unusable FMUs and output folders: exit 2
# ---------------------------------------------------------------------------------------------


@pytest.mark.parametrize("command", ["run", "check"])
def test_missing_fmus(tmp_path, command):
    for folder in (tmp_path / "empty", tmp_path / "does-not-exist"):
        if folder.name == "empty":
            folder.mkdir()
        extra = ["--out", str(tmp_path / "out")] if command == "run" else []
        p = cosim(command, "--fmu-dir", str(folder), *extra)
        assert p.returncode == 2
        assert "FMU(s) not found" in p.stderr and "cargo fmu" in p.stderr
    assert not (tmp_path / "out").exists()


def _fmu_dir_with(tmp_path: Path, controller_fmu: Path, plant_bytes_or_zip) -> Path:
    d = tmp_path / "fmus"
    d.mkdir()
    (d / "fmu_controller.fmu").write_bytes(controller_fmu.read_bytes())
    plant_bytes_or_zip(d / "fmu_plant.fmu")
    return d


@pytest.mark.parametrize("broken, must_contain", [
    ("not a zip", "is not an FMU: not a zip archive"),
    ("no description", "the archive holds no modelDescription.xml"),
    ("bad xml", "modelDescription.xml is not well-formed XML"),
    ("no binary", "its binary cannot be loaded"),
])
@pytest.mark.parametrize("command", ["run", "check"])
def test_unusable_fmu(tmp_path, plant_fmu, controller_fmu, command, broken, must_contain):
    def write(path: Path) -> None:
        if broken == "not a zip":
            path.write_bytes(b"this is not an FMU")
            return
        with zipfile.ZipFile(path, "w") as zf:
            if broken == "no description":
                zf.writestr("documentation/index.html", "")
            elif broken == "bad xml":
                zf.writestr("modelDescription.xml", "<fmiModelDescription")
            else:  # the real description, no binaries/
                with zipfile.ZipFile(plant_fmu) as real:
                    zf.writestr("modelDescription.xml", real.read("modelDescription.xml"))

    d = _fmu_dir_with(tmp_path, controller_fmu, write)
    extra = ["--out", str(tmp_path / "out")] + SHORT if command == "run" else []
    p = cosim(command, "--case", "case1", "--fmu-dir", str(d), *extra)
    assert p.returncode == 2, (p.stdout, p.stderr)
    assert must_contain in p.stderr and "fmu_plant.fmu" in p.stderr


def test_output_folder_that_is_a_file(built_dir, tmp_path):
    f = tmp_path / "a-file"
    f.write_text("")
    p = cosim("run", "--case", "case1", "--fmu-dir", str(built_dir), "--out", str(f), "--quiet", *SHORT)
    assert p.returncode == 2 and "cannot create the output folder" in p.stderr and str(f) in p.stderr


# ---------------------------------------------------------------------------------------------
# Values the FMUs refuse, or a start they cannot compute: exit 1 with the FMU's own message
# ---------------------------------------------------------------------------------------------

#: (--set, the unit that refuses, what its message must say). The FMU's words are the
#: expectation: the Rust FMUs' value rules (fmu_*/model/src/params.rs) and constraint check.
FMU_REFUSALS = [
    ("plant.m2=-1", "plant", "m2 = -1 refused: must be > 0"),
    ("controller.a_o[1]=0", "controller", "a_o[1] = 0 refused: must be > 0"),
    ("controller.adaptation_method=7", "controller", "adaptation_method = 7 refused"),
    ("plant.q0[2]=1.6", "plant", "q0[2] = 1.6"),
    ("plant.q0[1]=1.0", "controller", "joint 1 is outside its constraint at t = 0 s"),
]


@pytest.mark.parametrize("assignment, unit, says", FMU_REFUSALS)
def test_check_asks_the_fmus(built_dir, assignment, unit, says):
    p = cosim("check", "--case", "case1", "--fmu-dir", str(built_dir), "--set", assignment)
    assert p.returncode == 1, (p.stdout, p.stderr)
    assert f"{unit} FMU refused the scenario" in p.stderr and says in p.stderr
    assert "REFUSED" in p.stdout and "OK" not in p.stdout


@pytest.mark.parametrize("assignment, unit, says", FMU_REFUSALS)
def test_run_stopped_at_t0_writes_what_it_can(built_dir, tmp_path, assignment, unit, says):
    out = tmp_path / "out"
    p = cosim("run", "--case", "case1", "--fmu-dir", str(built_dir), "--set", assignment, "--out", str(out), "--quiet")
    assert p.returncode == 1, (p.stdout, p.stderr)
    assert f"{unit} FMU failed" in p.stdout and says in p.stdout and "no rows" in p.stdout
    case = out / "case1"
    assert read_csv(case / "case1.csv")["time"].size == 0  # the header, no rows
    assert not list(case.glob("*.png"))
    assert says in (case / "fmu_log.txt").read_text()
    assert assignment.split("=")[0].split(".")[1] in (case / "scenario.toml").read_text()
    claims = strict_json(out / "claims.json")["cases"]["case1"]
    assert claims["run"]["rows"] == 0 and claims["run"]["completed"] is False
    assert all(j["min_margin"] is None for j in claims["joints"])
    assert not any(c["holds"] for c in claims["claims"])
    md = (out / "claims.md").read_text()
    assert "STOPPED** before its first row" in md and "not reached" in md


def test_run_stopped_later_keeps_rows_figures_and_claims(built_dir, tmp_path):
    """docs/model.md §4: h = 1e-3 leaves the joint-2 bound at t ≈ 0.52 s."""
    out = tmp_path / "out"
    p = cosim("run", "--case", "case1", "--fmu-dir", str(built_dir), "--step-size", "1e-3", "--stop-time", "1",
              "--out", str(out), "--quiet")
    assert p.returncode == 1 and "controller FMU failed" in p.stdout and "joint 2" in p.stdout
    d = read_csv(out / "case1" / "case1.csv")
    assert 0.4 <= d["time"][-1] <= 0.7
    assert len(list((out / "case1").glob("*.png"))) == 6
    claims = strict_json(out / "claims.json")["cases"]["case1"]
    assert claims["run"]["completed"] is False and claims["run"]["rows"] > 100
    verdict = {c["id"]: c["holds"] for c in claims["claims"]}
    assert verdict["within_bounds"] is False
    assert all(j["min_margin"] is not None for j in claims["joints"])


def test_accepted_scenarios_exit_0(built_dir):
    p = cosim("check", "--fmu-dir", str(built_dir))
    assert p.returncode == 0, p.stderr
    assert "case1: OK, the FMUs accept it" in p.stdout and "case2: OK, the FMUs accept it" in p.stdout
