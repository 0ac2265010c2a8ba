"""Scenario files and --set: expansion, and refusal of unknown names / wrong types before any
FMU is instantiated. Runs without the real FMUs (the mock FMUs' descriptions, tests/python/mocks);
the same checks run against the committed descriptions and against the built FMUs' when they
have been built."""

from __future__ import annotations

import os
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO))

from cosim import driver  # noqa: E402
from cosim.modeldesc import read_model_description  # noqa: E402
from cosim.scenario import (  # noqa: E402
    Scenario, ScenarioError, apply_set, builtin_scenario, load_scenario, resolve, scenario_from_dict,
    scenario_to_toml, with_default_experiment,
)
from mocks import mock_model_description  # noqa: E402

FMU_DIR = Path(os.environ.get("FMU_DIR", REPO / "target" / "fmu"))
REAL = {"plant": FMU_DIR / "fmu_plant.fmu", "controller": FMU_DIR / "fmu_controller.fmu"}
COMMITTED = {"plant": REPO / "fmu_plant" / "modelDescription.xml",
             "controller": REPO / "fmu_controller" / "modelDescription.xml"}


@pytest.fixture(scope="module")
def fake_descriptions(tmp_path_factory):
    """The mock FMUs' modelDescription.xml files (generated from the committed descriptions)."""
    d = tmp_path_factory.mktemp("md")
    out = {}
    for unit in ("plant", "controller"):
        p = d / f"{unit}_modelDescription.xml"
        p.write_text(mock_model_description(unit))
        out[unit] = read_model_description(p)
    return out


def _descriptions_params():
    """The fixture always; the committed descriptions and the built FMUs' when they exist."""
    params = ["fake"]
    if all(p.is_file() for p in COMMITTED.values()):
        params.append("committed")
    if all(p.is_file() for p in REAL.values()):
        params.append("built")
    return params


@pytest.fixture(params=_descriptions_params())
def descriptions(request, fake_descriptions):
    if request.param == "fake":
        return fake_descriptions
    paths = COMMITTED if request.param == "committed" else REAL
    return {u: read_model_description(p) for u, p in paths.items()}


def _names(resolved, unit):
    return {var.name: val for var, val in resolved[unit]}


def test_case_files_expand(descriptions):
    r1 = resolve(builtin_scenario("case1"), descriptions)
    assert r1 == {"plant": [], "controller": []}  # case 1 is the defaults
    c2 = builtin_scenario("case2")
    assert (c2.stop_time, c2.step_size) == (25.0, 1e-4)
    r2 = resolve(c2, descriptions)
    assert _names(r2, "plant") == {"q0[1]": -0.1, "q0[2]": 0.1, "q0[3]": -0.1}
    assert _names(r2, "controller") == {
        "a_u[1]": 0.0, "a_u[2]": 0.1, "a_u[3]": 0.0, "a_l[1]": 0.1, "a_l[2]": 0.0, "a_l[3]": 0.1,
        "a_o[1]": 0.005, "a_o[2]": 0.01, "a_o[3]": 0.008,
    }
    # types follow the model description: Real values are floats
    assert all(isinstance(v, float) for v in _names(r2, "controller").values())


def test_set_overrides_and_order(descriptions):
    sc = builtin_scenario("case1")
    sc = apply_set(sc, "controller.k1=[3, 3, 3]")
    sc = apply_set(sc, "controller.k1[1]=30")  # later entry wins, for joint 1 only
    sc = apply_set(sc, "plant.enable_dr=false")
    sc = apply_set(sc, "step_size=5e-5")
    r = resolve(sc, descriptions)
    assert _names(r, "controller") == {"k1[1]": 30.0, "k1[2]": 3.0, "k1[3]": 3.0}
    assert _names(r, "plant") == {"enable_dr": False}
    assert sc.step_size == 5e-5 and sc.stop_time == 10.0


def test_quoted_structured_names_in_file(tmp_path, descriptions):
    p = tmp_path / "my.toml"
    p.write_text('stop_time = 1.0\nstep_size = 1e-4\n[plant]\n"q0[1]" = -0.1\nm2 = 2\n[controller]\nGamma1 = 50.0\n')
    sc = load_scenario(p)
    assert sc.name == "my"
    r = resolve(sc, descriptions)
    assert _names(r, "plant") == {"q0[1]": -0.1, "m2": 2.0}
    assert _names(r, "controller") == {"Gamma1": 50.0}
    # round trip through the writer
    p2 = tmp_path / "back.toml"
    p2.write_text(scenario_to_toml(sc))
    assert resolve(load_scenario(p2), descriptions) == r


@pytest.mark.parametrize(
    "assignment, must_contain",
    [
        ("controller.kl[1]=3", ["kl[1]", "close matches", "k1[1]"]),
        ("controller.k1[4]=3", ["k1[4]", "k1[3]"]),
        ("controller.sigmaa=0.1", ["sigmaa", "sigma_a"]),
        ("plant.U[1]=3", ["U[1]", "not a parameter"]),
        ("plant.q00=[0, 0, 0]", ["q00", "q0"]),
    ],
)
def test_unknown_name_refused_naming_it(descriptions, assignment, must_contain):
    with pytest.raises(ScenarioError) as e:
        resolve(apply_set(builtin_scenario("case1"), assignment), descriptions)
    for s in must_contain:
        assert s in str(e.value)


@pytest.mark.parametrize(
    "assignment, must_contain",
    [
        ("plant.enable_dr=1", ["enable_dr", "Boolean"]),
        ("controller.Gamma1=true", ["Gamma1", "Real"]),
        ("controller.a_o=[0.1, 0.2]", ["a_o", "length 2"]),
        ("controller.a_o=[0.1, 0.2, 0.3, 0.4]", ["a_o", "length 4"]),
        ("plant.q0=0.1", ["q0", "array of 3"]),
        ("plant.m2=[1, 2, 3]", ["m2", "scalar"]),
        ("controller.k1[1]=nan", ["k1[1]", "finite"]),
    ],
)
def test_wrong_type_refused(descriptions, assignment, must_contain):
    with pytest.raises(ScenarioError) as e:
        resolve(apply_set(builtin_scenario("case1"), assignment), descriptions)
    for s in must_contain:
        assert s in str(e.value)


def test_integer_parameter_type(fake_descriptions):
    # the controller has an Integer parameter: the descriptions check its type only (2 passes;
    # its range is the FMU's to enforce), 2.0 and true are refused
    sc = builtin_scenario("case1")
    assert _names(resolve(apply_set(sc, "controller.adaptation_method=2"), fake_descriptions), "controller") == {
        "adaptation_method": 2}
    for bad in ("2.0", "true"):
        with pytest.raises(ScenarioError, match="adaptation_method"):
            resolve(apply_set(sc, f"controller.adaptation_method={bad}"), fake_descriptions)


def test_every_problem_listed(descriptions):
    sc = scenario_from_dict({"stop_time": 1.0, "plant": {"q00": 1.0, "enable_f": 3}, "controller": {"k9": 1.0}})
    with pytest.raises(ScenarioError) as e:
        resolve(sc, descriptions)
    msg = str(e.value)
    assert "q00" in msg and "enable_f" in msg and "k9" in msg


@pytest.mark.parametrize(
    "data, must_contain",
    [
        ({"stop_tme": 1.0}, "stop_tme"),
        ({"stop_time": -1.0}, "stop_time"),
        ({"step_size": "1e-4"}, "step_size"),
        ({"stop_time": 1.0, "step_size": 2.0}, "larger than stop_time"),
        ({"actuator": {"x": 1}}, "actuator"),
    ],
)
def test_bad_top_level_refused(data, must_contain):
    with pytest.raises(ScenarioError, match=must_contain.replace("[", r"\[")):
        scenario_from_dict(data)


@pytest.mark.parametrize("bad", ["controller.k1[1]", "ctrl.k1[1]=3", "controller.k1[1]=abc", "step_size=fast"])
def test_bad_set_syntax(bad):
    with pytest.raises(ScenarioError):
        apply_set(builtin_scenario("case1"), bad)


def test_bad_toml_file(tmp_path):
    p = tmp_path / "bad.toml"
    p.write_text("stop_time = = 1\n")
    with pytest.raises(ScenarioError, match="not valid TOML"):
        load_scenario(p)
    with pytest.raises(ScenarioError, match="not found"):
        load_scenario(tmp_path / "missing.toml")


def test_refused_before_any_instantiation(tmp_path, monkeypatch, fake_descriptions):
    """run() checks the scenario against the descriptions in the .fmu zips before it extracts,
    loads or instantiates anything."""
    import zipfile

    fmus = {}
    for unit in ("plant", "controller"):
        p = tmp_path / f"{unit}.fmu"
        with zipfile.ZipFile(p, "w") as zf:  # no binary at all: loading would fail loudly
            zf.writestr("modelDescription.xml", mock_model_description(unit))
        fmus[unit] = p

    def forbidden(*a, **k):
        raise AssertionError("an FMU was loaded before the scenario was checked")

    monkeypatch.setattr(driver, "load_unit", forbidden)
    monkeypatch.setattr(driver.FmuUnit, "__init__", forbidden)
    sc = apply_set(Scenario(name="bad", stop_time=1.0), "controller.k1[7]=3")
    with pytest.raises(ScenarioError, match=r"k1\[7\]"):
        driver.run(fmus["plant"], fmus["controller"], sc, progress=False)


def test_experiment_defaults_are_the_fmus(descriptions):
    """A scenario without stop_time/step_size runs the FMUs' DefaultExperiment."""
    import xml.etree.ElementTree as ET

    sc = scenario_from_dict({"plant": {"m2": 2.0}})
    assert (sc.stop_time, sc.step_size) == (None, None)
    filled = with_default_experiment(sc, descriptions)
    de = ET.parse(COMMITTED["plant"]).getroot().find("DefaultExperiment")
    assert (filled.stop_time, filled.step_size) == (float(de.get("stopTime")), float(de.get("stepSize")))
    assert with_default_experiment(apply_set(sc, "stop_time=2"), descriptions).stop_time == 2.0
    assert "stop_time" not in scenario_to_toml(sc)  # written back as given: still the FMUs'


def test_experiment_defaults_refused_when_missing_or_disagreeing(fake_descriptions):
    import dataclasses

    sc = scenario_from_dict({})
    other = dict(fake_descriptions, controller=dataclasses.replace(fake_descriptions["controller"], default_stop=5.0))
    with pytest.raises(ScenarioError, match="DefaultExperiment stopTime differ .*plant 10, controller 5.*set stop_time"):
        with_default_experiment(sc, other)
    none = {u: dataclasses.replace(md, default_step=None) for u, md in fake_descriptions.items()}
    with pytest.raises(ScenarioError, match="neither FMU declares a DefaultExperiment stepSize: set step_size"):
        with_default_experiment(sc, none)
    with pytest.raises(ScenarioError, match="step_size 0.0001 s is larger than stop_time 1e-05 s"):
        with_default_experiment(apply_set(sc, "stop_time=1e-5"), fake_descriptions)
