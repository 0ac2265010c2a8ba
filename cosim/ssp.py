"""The closed loop as an SSP 1.0 archive: ``python -m cosim.ssp`` writes target/ssp/closed_loop.ssp.

The archive (a zip, docs/ssp.md) holds

* ``SystemStructure.ssd``: system ``closed_loop`` with the components ``plant`` and
  ``controller`` (``resources/fmu_plant.fmu``, ``resources/fmu_controller.fmu``), their
  connectors, the 12 connections of docs/interface.md ("The closed loop"), one ParameterBinding per
  component with *every* parameter at the value the scenario uses (case 1: the FMU defaults),
  and a DefaultExperiment (start 0, stop and step of the scenario; the step also as libcosim's
  ``osp:FixedStepAlgorithm baseStepSize`` annotation, which libcosim reads and other tools
  ignore);
* ``resources/<id>.fmu``: the FMUs as ``cargo fmu`` built them (copied byte for byte from
  target/fmu; run ``cargo fmu`` first).

The connectors are the connected inputs and outputs, ``xi[1..3]`` of the controller (to check
the constraints from a tool's result) and the bound parameters (kind ``parameter``). Few
connectors on purpose: fmpy's SSP runner reads and writes every input/output connector with
one Python call per step each.

Command line::

    python -m cosim.ssp [--case case1 | --scenario FILE] [--set KEY=VALUE ...]
                        [--fmu-dir target/fmu] [--out target/ssp/closed_loop.ssp]
"""

from __future__ import annotations

import argparse
import sys
import zipfile
from pathlib import Path
from xml.sax.saxutils import quoteattr

from .modeldesc import ModelDescription, read_model_description
from .scenario import (Scenario, ScenarioError, apply_set, builtin_scenario, effective_parameters, load_scenario,
                       resolve, with_default_experiment)

REPO_ROOT = Path(__file__).resolve().parent.parent
DEFAULT_FMU_DIR = REPO_ROOT / "target" / "fmu"
DEFAULT_OUT = REPO_ROOT / "target" / "ssp" / "closed_loop.ssp"

JOINTS = (1, 2, 3)
#: (start component, connector) -> (end component, connector): docs/interface.md "The closed loop"
CONNECTIONS = [(("plant", f"{v}[{i}]"), ("controller", f"{v}[{i}]")) for v in ("q", "qd", "I") for i in JOINTS] + \
              [(("controller", f"U[{i}]"), ("plant", f"U[{i}]")) for i in JOINTS]
#: outputs exposed as connectors besides the connected ones
EXTRA_OUTPUTS = {"plant": [], "controller": [f"xi[{i}]" for i in JOINTS]}
COMPONENTS = {"plant": "fmu_plant", "controller": "fmu_controller"}  # component name -> modelIdentifier

NS = {
    "ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
    "ssc": "http://ssp-standard.org/SSP1/SystemStructureCommon",
    "ssv": "http://ssp-standard.org/SSP1/SystemStructureParameterValues",
    "osp": "http://opensimulationplatform.com/SSP/OSPAnnotations",
}


def _value_xml(type_name: str, value) -> str:
    if type_name == "Real":
        return f"<ssv:Real value={quoteattr(repr(float(value)))}/>"
    if type_name == "Integer":
        return f"<ssv:Integer value=\"{int(value)}\"/>"
    if type_name == "Boolean":
        return f"<ssv:Boolean value=\"{'true' if value else 'false'}\"/>"
    raise ValueError(f"parameter type {type_name} is not supported in the SSD")


def _connector_xml(name: str, kind: str, type_name: str) -> str:
    return f"        <ssd:Connector name={quoteattr(name)} kind=\"{kind}\"><ssc:{type_name}/></ssd:Connector>"


def system_structure(scenario: Scenario, descriptions: dict[str, ModelDescription]) -> str:
    """The SystemStructure.ssd text for ``scenario`` (checked against the descriptions)."""
    scenario = with_default_experiment(scenario, descriptions)
    params = effective_parameters(resolve(scenario, descriptions), descriptions)
    lines = [
        '<?xml version="1.0" encoding="UTF-8"?>',
        f'<ssd:SystemStructureDescription xmlns:ssd="{NS["ssd"]}" xmlns:ssc="{NS["ssc"]}" '
        f'xmlns:ssv="{NS["ssv"]}" xmlns:osp="{NS["osp"]}" version="1.0" name="closed_loop" '
        f'generationTool="cosim.ssp">',
        f'  <ssd:System name="closed_loop" description={quoteattr(f"{scenario.name}: {scenario.description}")}>',
        "    <ssd:Elements>",
    ]
    for comp, ident in COMPONENTS.items():
        md = descriptions[comp]
        ins = [c for (_, _), (ec, c) in CONNECTIONS if ec == comp]
        outs = [c for (sc, c), _ in CONNECTIONS if sc == comp] + EXTRA_OUTPUTS[comp]
        lines.append(f'      <ssd:Component name="{comp}" type="application/x-fmu-sharedlibrary" '
                     f'source="resources/{ident}.fmu">')
        lines.append("       <ssd:Connectors>")
        for name in ins:
            lines.append(_connector_xml(name, "input", md.variables[name].type))
        for name in outs:
            lines.append(_connector_xml(name, "output", md.variables[name].type))
        for name in params[comp]:
            lines.append(_connector_xml(name, "parameter", md.variables[name].type))
        lines.append("       </ssd:Connectors>")
        lines.append("       <ssd:ParameterBindings>")
        lines.append("        <ssd:ParameterBinding>")
        lines.append("         <ssd:ParameterValues>")
        lines.append(f'          <ssv:ParameterSet version="1.0" name="{scenario.name}_{comp}">')
        lines.append("           <ssv:Parameters>")
        for name, value in params[comp].items():
            lines.append(f"            <ssv:Parameter name={quoteattr(name)}>"
                         f"{_value_xml(md.variables[name].type, value)}</ssv:Parameter>")
        lines.append("           </ssv:Parameters>")
        lines.append("          </ssv:ParameterSet>")
        lines.append("         </ssd:ParameterValues>")
        lines.append("        </ssd:ParameterBinding>")
        lines.append("       </ssd:ParameterBindings>")
        lines.append("      </ssd:Component>")
    lines.append("    </ssd:Elements>")
    lines.append("    <ssd:Connections>")
    for (sc, so), (ec, ei) in CONNECTIONS:
        lines.append(f'      <ssd:Connection startElement="{sc}" startConnector={quoteattr(so)} '
                     f'endElement="{ec}" endConnector={quoteattr(ei)}/>')
    lines.append("    </ssd:Connections>")
    lines.append("  </ssd:System>")
    lines.append(f'  <ssd:DefaultExperiment startTime="0.0" stopTime={quoteattr(repr(float(scenario.stop_time)))}>')
    lines.append("    <ssd:Annotations>")
    lines.append('      <ssc:Annotation type="com.opensimulationplatform">')
    lines.append(f'        <osp:Algorithm><osp:FixedStepAlgorithm baseStepSize='
                 f'{quoteattr(repr(float(scenario.step_size)))}/></osp:Algorithm>')
    lines.append("      </ssc:Annotation>")
    lines.append("    </ssd:Annotations>")
    lines.append("  </ssd:DefaultExperiment>")
    lines.append("</ssd:SystemStructureDescription>")
    return "\n".join(lines) + "\n"


def build_ssp(fmu_dir: str | Path = DEFAULT_FMU_DIR, out: str | Path = DEFAULT_OUT,
              scenario: Scenario | None = None) -> Path:
    """Write the SSP archive of ``scenario`` (default: case 1) with the FMUs of ``fmu_dir``."""
    fmu_dir, out = Path(fmu_dir), Path(out)
    scenario = scenario or builtin_scenario("case1")
    fmus = {comp: fmu_dir / f"{ident}.fmu" for comp, ident in COMPONENTS.items()}
    missing = [str(p) for p in fmus.values() if not p.is_file()]
    if missing:
        raise FileNotFoundError(f"FMU(s) not found: {', '.join(missing)}. Build them first: run `cargo fmu` "
                                f"in {REPO_ROOT} (it writes target/fmu/), or pass --fmu-dir.")
    descriptions = {comp: read_model_description(p) for comp, p in fmus.items()}
    ssd = system_structure(scenario, descriptions)
    out.parent.mkdir(parents=True, exist_ok=True)
    partial = out.with_suffix(".ssp.partial")
    with zipfile.ZipFile(partial, "w", zipfile.ZIP_DEFLATED) as zf:
        # Fixed time stamps: the same FMUs and scenario give the same archive.
        info = zipfile.ZipInfo("SystemStructure.ssd", date_time=(1980, 1, 1, 0, 0, 0))
        info.compress_type = zipfile.ZIP_DEFLATED
        zf.writestr(info, ssd)
        for comp, path in fmus.items():
            info = zipfile.ZipInfo(f"resources/{COMPONENTS[comp]}.fmu", date_time=(1980, 1, 1, 0, 0, 0))
            info.compress_type = zipfile.ZIP_STORED  # an FMU is a zip already
            zf.writestr(info, path.read_bytes())
    partial.replace(out)
    return out


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m cosim.ssp", description=__doc__.split("\n\n")[0])
    p.add_argument("--case", choices=["case1", "case2"], default=None, help="built-in case (default case1)")
    p.add_argument("--scenario", type=Path, help="scenario TOML file instead of a built-in case")
    p.add_argument("--set", action="append", metavar="KEY=VALUE", help="override, as in `python -m cosim run`")
    p.add_argument("--fmu-dir", type=Path, default=DEFAULT_FMU_DIR, help=f"default {DEFAULT_FMU_DIR}")
    p.add_argument("--out", type=Path, default=None, help=f"default {DEFAULT_OUT} (case1), closed_loop_<case>.ssp otherwise")
    args = p.parse_args(argv)
    try:
        sc = load_scenario(args.scenario) if args.scenario else builtin_scenario(args.case or "case1")
        for s in args.set or []:
            sc = apply_set(sc, s)
        out = args.out or (DEFAULT_OUT if sc.name == "case1" and not args.set
                           else DEFAULT_OUT.with_name(f"closed_loop_{sc.name}.ssp"))
        path = build_ssp(args.fmu_dir, out, sc)
        sc = with_default_experiment(sc, {comp: read_model_description(args.fmu_dir / f"{ident}.fmu")
                                          for comp, ident in COMPONENTS.items()})
    except (ScenarioError, FileNotFoundError) as e:
        print(f"cosim.ssp: {e}", file=sys.stderr)
        return 2
    print(f"wrote {path} ({sc.name}: stop {sc.stop_time:g} s, step {sc.step_size:g} s)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
