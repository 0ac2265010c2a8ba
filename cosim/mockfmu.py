"""Stand-in FMUs with the variable names of INTERFACE.md and trivial dynamics, built with gcc.

Two uses:

* tests of the driver that need no Rust build (ordering, time handling, failure reporting);
* the per-step *floor* of a Python master: the same loop of fmpy/ctypes calls against FMUs that
  do almost nothing (``python -m cosim bench``), to compare with the real FMUs' per-step cost.

Mock plant: per joint q' = U (exact for a held U: q(t+h) = q(t) + h U), qd = U, I = U / R.
Mock controller: U = -k1 (q - x_d) with x_d = 0, e1 = q, bounds k_upper = a_u + a_o,
k_lower = -(a_l + a_o) (constant); any other output is 0. Like the real controller it checks
the bounds whenever it computes outputs from its inputs (GetReal of an output, DoStep) and
fails with fmi2Error and a log line naming the joint and the time. Both check DoStep's time
(|t - t_k| <= 1e-9 max(1, |t|), t + h <= stop) as INTERFACE.md's runtime rules say.

Not part of the product: the mock only mimics the interface. Its modelDescription also lists
an Integer parameter ``adaptation_method`` so that Integer handling can be tested.
"""

from __future__ import annotations

import shutil
import subprocess
import zipfile
from dataclasses import dataclass
from pathlib import Path
from xml.sax.saxutils import quoteattr

J = (1, 2, 3)

# (name, type, causality, variability, start) -- start per joint is a 3-tuple
PLANT_VARS: list[tuple] = [
    ("U", "Real", "input", "continuous", (0.0, 0.0, 0.0)),
    ("f_ext", "Real", "input", "continuous", (0.0, 0.0, 0.0)),
    ("q", "Real", "output", "continuous", None),
    ("qd", "Real", "output", "continuous", None),
    ("I", "Real", "output", "continuous", None),
    ("tau", "Real", "output", "continuous", None),
    ("m1", "Real", "parameter", "fixed", 2.0), ("m2", "Real", "parameter", "fixed", 1.0),
    ("m3", "Real", "parameter", "fixed", 0.2), ("L1", "Real", "parameter", "fixed", 0.35),
    ("L2", "Real", "parameter", "fixed", 0.32), ("g", "Real", "parameter", "fixed", 9.81),
    ("R", "Real", "parameter", "fixed", (1.6,) * 3), ("La", "Real", "parameter", "fixed", (0.0048,) * 3),
    ("Ke", "Real", "parameter", "fixed", (0.19,) * 3), ("KN", "Real", "parameter", "fixed", (30.0,) * 3),
    ("q0", "Real", "parameter", "fixed", (-1.8, 0.8, -0.6)), ("qd0", "Real", "parameter", "fixed", (0.0,) * 3),
    ("I0", "Real", "parameter", "fixed", (0.1,) * 3),
    ("enable_dr", "Boolean", "parameter", "fixed", True), ("enable_da", "Boolean", "parameter", "fixed", True),
    ("enable_f", "Boolean", "parameter", "fixed", True),
]
CONTROLLER_VARS: list[tuple] = [
    ("q", "Real", "input", "continuous", (0.0,) * 3), ("qd", "Real", "input", "continuous", (0.0,) * 3),
    ("I", "Real", "input", "continuous", (0.0,) * 3),
    ("ref_x_d", "Real", "input", "continuous", (0.0,) * 3),
    ("ref_x_d_dot", "Real", "input", "continuous", (2.0, 0.5, 0.2)),
    ("ref_k_upper", "Real", "input", "continuous", (0.2, 1.0, 0.2)),
    ("ref_k_lower", "Real", "input", "continuous", (-2.0, -0.2, -0.8)),
    ("ref_k_upper_dot", "Real", "input", "continuous", (2.0, -0.3, 0.2)),
    ("ref_k_lower_dot", "Real", "input", "continuous", (3.8, 0.5, 0.8)),
    *[(n, "Real", "output", "continuous", None) for n in
      ("U", "u", "x_d", "k_upper", "k_lower", "e1", "e2", "e3", "xi", "alpha", "tau_d", "T_d")],
    ("W1_norm", "Real", "output", "continuous", "scalar"), ("W2_norm", "Real", "output", "continuous", "scalar"),
    ("Dr_hat", "Real", "output", "continuous", None), ("Da_hat", "Real", "output", "continuous", None),
    ("k1", "Real", "parameter", "tunable", (3.0,) * 3), ("k2", "Real", "parameter", "tunable", (1.0,) * 3),
    ("k3", "Real", "parameter", "tunable", (1.0,) * 3),
    *[(n, "Real", "parameter", "tunable", v) for n, v in (
        ("Gamma1", 100.0), ("Gamma2", 100.0), ("sigma1", 0.05), ("sigma2", 0.05), ("sigma_r", 0.05),
        ("sigma_a", 0.05), ("eta1", 0.1), ("eta2", 0.1), ("eta3", 0.1))],
    ("f_bar", "Real", "parameter", "tunable", (2.0, 2.0, 1.0)),
    ("tau_M", "Real", "parameter", "tunable", (30.0, 30.0, 20.0)),
    ("u_M", "Real", "parameter", "tunable", (30.0, 30.0, 20.0)),
    ("KN", "Real", "parameter", "fixed", (30.0,) * 3),
    *[(n, "Real", "parameter", "fixed", v) for n, v in (
        ("nn_center_min", -3.0), ("nn_center_max", 3.0), ("nn_width", 10.0), ("W1_0", 0.1), ("W2_0", 0.1),
        ("Dr_0", 0.1), ("Da_0", 0.1))],
    ("a_u", "Real", "parameter", "fixed", (0.0, 0.8, 0.0)), ("a_l", "Real", "parameter", "fixed", (1.8, 0.0, 0.6)),
    ("a_o", "Real", "parameter", "fixed", (0.2, 0.2, 0.2)),
    ("traj_amp", "Real", "parameter", "fixed", (1.0, 0.5, 0.2)),
    ("traj_freq", "Real", "parameter", "fixed", (2.0, 1.0, 1.0)),
    ("traj_decay", "Real", "parameter", "fixed", (0.2, 0.0, 0.0)),
    ("external_reference", "Boolean", "parameter", "fixed", False),
    ("adaptation_method", "Integer", "parameter", "fixed", 1),
]


DESCRIPTIONS = {"adaptation_method": "Integration of the adaptive states over a step: 0 = exact solution with "
                                     "held inputs (the trivial and model mocks ignore it), 1 = explicit Euler at t_k"}


@dataclass
class _Scalar:
    name: str
    type: str
    causality: str
    variability: str
    start: object
    vr: int


def _expand(table: list[tuple]) -> list[_Scalar]:
    out: list[_Scalar] = []
    counters = {"Real": 0, "Integer": 0, "Boolean": 0}
    for name, typ, caus, var, start in table:
        names_starts = ([(name, None)] if start == "scalar" else
                        [(f"{name}[{j}]", None if start is None else start[j - 1]) for j in J]
                        if start is None or isinstance(start, tuple) else [(name, start)])
        for n, s in names_starts:
            out.append(_Scalar(n, typ, caus, var, s, counters[typ]))
            counters[typ] += 1
    return out


def model_description_xml(role: str) -> str:
    """The mock's modelDescription.xml (also a fixture of the scenario tests)."""
    ident = f"mock_{role}"
    scalars = _expand(PLANT_VARS if role == "plant" else CONTROLLER_VARS)
    lines = [
        '<?xml version="1.0" encoding="UTF-8"?>',
        f'<fmiModelDescription fmiVersion="2.0" modelName="{ident}" guid="{{mock-{role}-0001}}" '
        f'variableNamingConvention="structured" numberOfEventIndicators="0">',
        f'  <CoSimulation modelIdentifier="{ident}" canHandleVariableCommunicationStepSize="true" '
        f'canNotUseMemoryManagementFunctions="true"/>',
        '  <DefaultExperiment startTime="0" stopTime="10" stepSize="1e-4"/>',
        "  <ModelVariables>",
    ]
    for s in scalars:
        attrs = f'name={quoteattr(s.name)} valueReference="{s.vr}" causality="{s.causality}" variability="{s.variability}"'
        start = ""
        if s.start is not None:
            start = f' start="{str(s.start).lower() if s.type == "Boolean" else s.start}"'
        if s.name in DESCRIPTIONS:
            attrs += f" description={quoteattr(DESCRIPTIONS[s.name])}"
        lines.append(f"    <ScalarVariable {attrs}><{s.type}{start}/></ScalarVariable>")
    lines += ["  </ModelVariables>", "  <ModelStructure/>", "</fmiModelDescription>", ""]
    return "\n".join(lines)


_C_SOURCE = r"""
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "fmi2Functions.h"

typedef struct {
    fmi2CallbackLogger log; fmi2ComponentEnvironment env; char name[64];
    double r[NR]; int i[NI]; int b[NB];
    double t, stop; int stop_defined; int failed;
} M;

static void logf_(M *m, fmi2Status st, const char *msg) { if (m->log) m->log(m->env, m->name, st, "logStatusError", "%s", msg); }

#define JL(v) for (int j = 0; j < 3; j++) v
#if IS_CONTROLLER
static int outputs(M *m) {
    char msg[256];
    for (int j = 0; j < 3; j++) {
        double q = m->r[VR_Q + j];
        double ku = m->r[VR_AU + j] + m->r[VR_AO + j], kl = -(m->r[VR_AL + j] + m->r[VR_AO + j]);
        if (!(q < ku && q > kl)) {
            snprintf(msg, sizeof msg, "mock controller: joint %d left its bounds at t = %g s: q = %g, bounds [%g, %g]",
                     j + 1, m->t, q, kl, ku);
            logf_(m, fmi2Error, msg); m->failed = 1; return 1;
        }
        m->r[VR_U + j] = -m->r[VR_K1 + j] * q;
        m->r[VR_E1 + j] = q; m->r[VR_KU + j] = ku; m->r[VR_KL + j] = kl;
    }
    return 0;
}
#else
static int outputs(M *m) { (void)m; return 0; }
#endif

fmi2Component fmi2Instantiate(fmi2String name, fmi2Type type, fmi2String guid, fmi2String res,
                              const fmi2CallbackFunctions *f, fmi2Boolean vis, fmi2Boolean lo) {
    (void)res; (void)vis; (void)lo;
    if (!name || !f || !f->logger || type != fmi2CoSimulation || !guid || strcmp(guid, GUID)) return NULL;
    M *m = calloc(1, sizeof(M));
    m->log = f->logger; m->env = f->componentEnvironment; strncpy(m->name, name, 63);
    START_VALUES
    return m;
}
void fmi2FreeInstance(fmi2Component c) { free(c); }
fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean td, fmi2Real tol, fmi2Real t0, fmi2Boolean sd, fmi2Real t1) {
    M *m = c; (void)td; (void)tol; m->t = t0; m->stop_defined = sd; m->stop = t1; return fmi2OK; }
fmi2Status fmi2EnterInitializationMode(fmi2Component c) { (void)c; return fmi2OK; }
fmi2Status fmi2ExitInitializationMode(fmi2Component c) {
#if !IS_CONTROLLER
    M *m = c; JL(m->r[VR_Q + j] = m->r[VR_Q0 + j]);
#else
    (void)c;
#endif
    return fmi2OK; }
fmi2Status fmi2Terminate(fmi2Component c) { (void)c; return fmi2OK; }
fmi2Status fmi2Reset(fmi2Component c) { (void)c; return fmi2Error; }
fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Real v[]) {
    M *m = c;
    if (!m->failed && IS_CONTROLLER && n && outputs(m)) return fmi2Error;
    for (size_t k = 0; k < n; k++) { if (vr[k] >= NR) return fmi2Error; v[k] = m->r[vr[k]]; }
    return fmi2OK; }
fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Real v[]) {
    M *m = c; if (m->failed) return fmi2Error;
    for (size_t k = 0; k < n; k++) { if (vr[k] >= NR || !isfinite(v[k])) return fmi2Error; m->r[vr[k]] = v[k]; }
    return fmi2OK; }
fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Integer v[]) {
    M *m = c; for (size_t k = 0; k < n; k++) { if (vr[k] >= NI) return fmi2Error; v[k] = m->i[vr[k]]; } return fmi2OK; }
fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Integer v[]) {
    M *m = c; for (size_t k = 0; k < n; k++) { if (vr[k] >= NI) return fmi2Error; m->i[vr[k]] = v[k]; } return fmi2OK; }
fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Boolean v[]) {
    M *m = c; for (size_t k = 0; k < n; k++) { if (vr[k] >= NB) return fmi2Error; v[k] = m->b[vr[k]]; } return fmi2OK; }
fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Boolean v[]) {
    M *m = c; for (size_t k = 0; k < n; k++) { if (vr[k] >= NB) return fmi2Error; m->b[vr[k]] = v[k]; } return fmi2OK; }
fmi2Status fmi2DoStep(fmi2Component c, fmi2Real t, fmi2Real h, fmi2Boolean ns) {
    M *m = c; (void)ns; char msg[200];
    if (m->failed) return fmi2Error;
    double tol = 1e-9 * (fabs(m->t) > 1 ? fabs(m->t) : 1);
    if (fabs(t - m->t) > tol || !(h > 0) || (m->stop_defined && t + h > m->stop + tol)) {
        snprintf(msg, sizeof msg, "fmi2DoStep: bad time t = %.17g (expected %.17g), h = %g, stop = %g", t, m->t, h, m->stop);
        logf_(m, fmi2Error, msg); return fmi2Error; }
#if IS_CONTROLLER
    if (outputs(m)) return fmi2Error;
#else
    JL(m->r[VR_Q + j] += h * m->r[VR_U + j]);
    JL(m->r[VR_QD + j] = m->r[VR_U + j]);
#endif
    m->t = t + h;
    return fmi2OK; }

const char *fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }
const char *fmi2GetVersion(void) { return fmi2Version; }
fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean on, size_t n, const fmi2String cat[]) { (void)c; (void)on; (void)n; (void)cat; return fmi2OK; }
#define UNSUPPORTED(sig) sig { return fmi2Error; }
UNSUPPORTED(fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2String v[]))
UNSUPPORTED(fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2String v[]))
UNSUPPORTED(fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate *s))
UNSUPPORTED(fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate s))
UNSUPPORTED(fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate *s))
UNSUPPORTED(fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate s, size_t *n))
UNSUPPORTED(fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate s, fmi2Byte b[], size_t n))
UNSUPPORTED(fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte b[], size_t n, fmi2FMUstate *s))
UNSUPPORTED(fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference u[], size_t nu, const fmi2ValueReference k[], size_t nk, const fmi2Real dk[], fmi2Real du[]))
UNSUPPORTED(fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Integer o[], const fmi2Real v[]))
UNSUPPORTED(fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Integer o[], fmi2Real v[]))
UNSUPPORTED(fmi2Status fmi2CancelStep(fmi2Component c))
UNSUPPORTED(fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind k, fmi2Status *v))
UNSUPPORTED(fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind k, fmi2Real *v))
UNSUPPORTED(fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind k, fmi2Integer *v))
UNSUPPORTED(fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind k, fmi2Boolean *v))
UNSUPPORTED(fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind k, fmi2String *v))
"""


def _defines(role: str) -> list[str]:
    scalars = _expand(PLANT_VARS if role == "plant" else CONTROLLER_VARS)
    by = {s.name: s for s in scalars}

    def vr(n: str) -> int:
        return by[n].vr

    counts = {t: sum(1 for s in scalars if s.type == t) for t in ("Real", "Integer", "Boolean")}
    starts = []
    for s in scalars:
        if s.start is None:
            continue
        arr = {"Real": "r", "Integer": "i", "Boolean": "b"}[s.type]
        val = (1 if s.start else 0) if s.type == "Boolean" else s.start
        starts.append(f"m->{arr}[{s.vr}] = {val};")
    d = [f"-DNR={counts['Real']}", f"-DNI={max(1, counts['Integer'])}", f"-DNB={max(1, counts['Boolean'])}",
         f'-DGUID="{{mock-{role}-0001}}"', f"-DSTART_VALUES={' '.join(starts)}"]
    if role == "plant":
        d += ["-DIS_CONTROLLER=0", f"-DVR_Q={vr('q[1]')}", f"-DVR_QD={vr('qd[1]')}", f"-DVR_U={vr('U[1]')}",
              f"-DVR_Q0={vr('q0[1]')}"]
    else:
        d += ["-DIS_CONTROLLER=1", f"-DVR_Q={vr('q[1]')}", f"-DVR_U={vr('U[1]')}", f"-DVR_K1={vr('k1[1]')}",
              f"-DVR_E1={vr('e1[1]')}", f"-DVR_KU={vr('k_upper[1]')}", f"-DVR_KL={vr('k_lower[1]')}",
              f"-DVR_AU={vr('a_u[1]')}", f"-DVR_AL={vr('a_l[1]')}", f"-DVR_AO={vr('a_o[1]')}"]
    return d


def _vr_header(role: str) -> str:
    """vr.h for mock_model.c: VR_<base> = value reference of <base> (or <base>[1])."""
    scalars = _expand(PLANT_VARS if role == "plant" else CONTROLLER_VARS)
    lines, seen = [], set()
    for s in scalars:
        base = s.name.split("[")[0]
        if base not in seen:
            seen.add(base)
            lines.append(f"#define VR_{base} {s.vr}")
    return "\n".join(lines) + "\n"


MODEL_SOURCE = Path(__file__).with_name("mock_model.c")


def build_mock_fmus(out_dir: str | Path, flavour: str = "trivial") -> tuple[Path, Path]:
    """Compile both mock FMUs into ``out_dir``; returns (plant.fmu, controller.fmu).

    ``flavour``: ``"trivial"`` (q' = U, U = -k1 q: exact closed-loop formulas for the tests) or
    ``"model"`` (MODEL.md implemented in C, cosim/mock_model.c: the golden co-simulation's scheme,
    RK4 plant with 1e-5 sub-steps and explicit-Euler adaptation at t_k).
    Needs gcc; fmi2Functions.h comes from fmpy's bundled c-code folder.
    """
    import fmpy

    if flavour not in ("trivial", "model"):
        raise ValueError(f"flavour must be 'trivial' or 'model', got {flavour!r}")
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    cc = shutil.which("gcc") or shutil.which("cc")
    if cc is None:
        raise RuntimeError("no C compiler (gcc/cc) found: the mock FMUs cannot be built")
    include = Path(fmpy.__file__).parent / "c-code"
    if flavour == "trivial":
        src = out_dir / "mock_fmu.c"
        src.write_text(_C_SOURCE)
    else:
        src = MODEL_SOURCE
    paths = []
    for role in ("plant", "controller"):
        ident = f"mock_{role}"
        so = out_dir / f"{ident}.so"
        defines = _defines(role)
        if flavour == "model":
            hdr_dir = out_dir / f"include_{role}"
            hdr_dir.mkdir(exist_ok=True)
            (hdr_dir / "vr.h").write_text(_vr_header(role))
            defines = [d for d in defines if not d.startswith("-DVR_")] + [f"-I{hdr_dir}"]
        p = subprocess.run([cc, "-O2", "-shared", "-fPIC", "-o", str(so), str(src), f"-I{include}", *defines, "-lm"],
                           capture_output=True, text=True)
        if p.returncode != 0:
            raise RuntimeError(f"building the {flavour} mock {role} failed:\n{p.stderr}")
        fmu = out_dir / f"{ident}.fmu"
        with zipfile.ZipFile(fmu, "w") as zf:
            zf.writestr("modelDescription.xml", model_description_xml(role))
            zf.write(so, f"binaries/linux64/{ident}.so")
        paths.append(fmu)
    return paths[0], paths[1]
