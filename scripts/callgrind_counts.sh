#!/usr/bin/env bash
# Instruction counts of the packaged FMUs under valgrind's callgrind: repeatable from run to run
# (unlike wall time on a shared machine), so a regression shows as a number (BENCHMARKS.md).
#
#   bash scripts/callgrind_counts.sh [STEPS]     (default 100000: the whole of case 1)
#   FMU_DIR=dir bash scripts/callgrind_counts.sh  (FMUs from dir and dir/fmi3 instead of target/fmu)
#
# Runs benches/src/bin/callgrind_steps (case 1's closed loop over both FMUs' C ABI) for STEPS
# communication steps and for 0 (the baseline: loading, instantiation, initialization), then
# prints, from callgrind's call records (inclusive instructions of every call from the harness
# into each FMU's exported functions, told apart by the callee's object):
#   - instructions per fmi2DoStep of each FMU, and per fmi2GetReal / fmi2SetReal call;
#   - instructions per communication step of the whole loop, (Ir(STEPS) - Ir(0)) / STEPS,
#     and the share of them spent in libm;
#   - the same subtraction for the monolithic sampled loop (the same model code without FMI,
#     callgrind_steps --monolithic), and the ratio of the two loops;
#   - the same for the FMI 3.0 FMUs (callgrind_steps --fmi 3: the Event Mode loop of
#     docs/fmi3.md): instructions per fmi3DoStep, fmi3GetFloat64, fmi3SetFloat64 call of each
#     FMU and per fmi3EnterEventMode / fmi3UpdateDiscreteStates / fmi3EnterStepMode call of the
#     controller, per communication step, and the ratios to the monolithic and the FMI 2.0 loop.
# The counts are of the exported functions, which keep their names in the dynamic symbol table
# of the stripped binaries that cargo fmu ships. For names inside the FMUs (callgrind_annotate),
# package unstripped copies and count those:
#   cargo fmu --no-build --unstripped --out target/fmu-unstripped
#   FMU_DIR=target/fmu-unstripped bash scripts/callgrind_counts.sh
# (valgrind cannot be pointed at the separate debug files target/fmu/debug/<id>.so.debug: it
# looks for them beside the loaded .so, which the harness extracts to a fresh temporary folder.)
# Needs the packaged FMUs (cargo fmu), valgrind and python3.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
steps="${1:-100000}"

command -v valgrind >/dev/null || { echo "callgrind_counts.sh: valgrind is not installed" >&2; exit 1; }
fmu_dir="${FMU_DIR:-target/fmu}"
for id in fmu_plant fmu_controller; do
    for fmu in "$fmu_dir/$id.fmu" "$fmu_dir/fmi3/$id.fmu"; do
        [ -f "$fmu" ] || { echo "callgrind_counts.sh: $fmu missing: run cargo fmu" >&2; exit 1; }
    done
done
cargo build --release --quiet -p fmu_benches --bin callgrind_steps
harness=target/release/callgrind_steps

out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT

for n in 0 "$steps"; do
    valgrind --tool=callgrind --callgrind-out-file="$out/cg.$n" "$harness" --steps "$n" --fmu-dir "$fmu_dir" \
        >"$out/stdout.$n" 2>"$out/valgrind.$n" || { cat "$out/valgrind.$n" >&2; exit 1; }
done

for n in 0 "$steps"; do
    valgrind --tool=callgrind --callgrind-out-file="$out/mono.$n" "$harness" --steps "$n" --monolithic \
        >"$out/stdout.mono.$n" 2>"$out/valgrind.mono.$n" || { cat "$out/valgrind.mono.$n" >&2; exit 1; }
done

for n in 0 "$steps"; do
    valgrind --tool=callgrind --callgrind-out-file="$out/cg3.$n" "$harness" --steps "$n" --fmi 3 \
        --fmu-dir "$fmu_dir/fmi3" >"$out/stdout3.$n" 2>"$out/valgrind3.$n" || { cat "$out/valgrind3.$n" >&2; exit 1; }
done

total() { awk '/^(summary|totals):/ { print $2; exit }' "$1"; }
base="$(total "$out/cg.0")"
full="$(total "$out/cg.$steps")"
mono_base="$(total "$out/mono.0")"
mono_full="$(total "$out/mono.$steps")"
base3="$(total "$out/cg3.0")"
full3="$(total "$out/cg3.$steps")"

# Per-call inclusive counts from callgrind's call records: every call from the harness into an
# FMU object's exported fmi2* function, with its call count and inclusive instructions (the two
# FMUs export the same names, so calls are told apart by the callee's object).
python3 - "$out/cg.$steps" "$steps" "$base" "$full" "$mono_base" "$mono_full" \
    "$out/cg3.$steps" "$base3" "$full3" <<'PY'
import re
import sys
from collections import defaultdict

path, steps, base, full = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4])
mono_base, mono_full = int(sys.argv[5]), int(sys.argv[6])
path3, base3, full3 = sys.argv[7], int(sys.argv[8]), int(sys.argv[9])
space = {"ob": "ob", "cob": "ob", "fn": "fn", "cfn": "fn", "fl": "fl", "fi": "fl", "fe": "fl",
         "cfi": "fl", "cfl": "fl"}


def call_records(path, prefix):
    """(callee object, callee function) -> [calls, inclusive Ir] of every call from the harness
    into an exported function named prefix*, and the exclusive Ir of libm."""
    names = {"ob": {}, "fn": {}, "fl": {}}

    def resolve(kind, value):
        m = re.match(r"\((\d+)\)(?: (.*))?$", value)
        if not m:
            return value
        table = names[space[kind]]
        if m.group(2) is not None:
            table[m.group(1)] = m.group(2)
        return table.get(m.group(1), "?")

    ob = fn = cob = cfn = None
    pending = None
    calls = defaultdict(lambda: [0, 0])
    libm = 0
    for line in open(path):
        if pending is not None:
            parts = line.split()
            if pending != "skip" and len(parts) >= 2:
                calls[pending][1] += int(parts[1])
            pending = None
            continue
        m = re.match(r"^(ob|fn|fl|fi|fe|cob|cfn|cfi|cfl)=(.*)$", line.rstrip("\n"))
        if m:
            kind, value = m.groups()
            v = resolve(kind, value)
            if kind == "ob":
                ob, cob = v, None
            elif kind == "fn":
                fn, cob = v, None
            elif kind == "cob":
                cob = v
            elif kind == "cfn":
                cfn = v
            continue
        m = re.match(r"^calls=(\d+)", line)
        if m:
            callee = cob if cob is not None else ob
            if callee != ob and "callgrind_steps" in ob and cfn.startswith(prefix):
                key = (callee.rsplit("/", 1)[-1], cfn)
                calls[key][0] += int(m.group(1))
                pending = key
            else:
                pending = "skip"
            cob = None
            continue
        # Exclusive cost lines of functions in libm.
        if ob and "libm" in ob and re.match(r"^[+-]?\d+|^\*", line):
            parts = line.split()
            if len(parts) >= 2 and parts[1].isdigit():
                libm += int(parts[1])
    return calls, libm


calls, libm = call_records(path, "fmi2")

print(f"callgrind: case 1, {steps} communication steps through the C ABI (h = 1e-4, thin master)")
print(f"{'function':<34} {'calls':>8} {'instructions/call':>18}")
for fmu in ("fmu_plant.so", "fmu_controller.so"):
    for fn in ("fmi2DoStep", "fmi2GetReal", "fmi2SetReal"):
        n, ir = calls.get((fmu, fn), (0, 0))
        label = f"{fmu[:-3]} {fn}"
        print(f"{label:<34} {n:>8} {ir // n if n else 0:>18}")
fmu_total = sum(ir for (obj, fn), (n, ir) in calls.items() if n >= steps)
per_step = (full - base) // steps
print(f"{'both FMUs, per communication step':<34} {'':>8} {fmu_total // steps:>18}")
print(f"{'whole loop, per communication step':<34} {'':>8} {per_step:>18}")
print(f"{'  of which in libm':<34} {'':>8} {100 * libm / (full - base):>17.1f}%")
mono_per_step = (mono_full - mono_base) // steps
print(f"{'monolithic sampled loop, per step':<34} {'':>8} {mono_per_step:>18}")
print(f"{'FMU loop / monolithic loop':<34} {'':>8} {per_step / mono_per_step:>18.3f}")
print(f"(Ir of the baseline run with 0 steps: {base}; with {steps} steps: {full}; monolithic: "
      f"{mono_base} and {mono_full})")

calls3, libm3 = call_records(path3, "fmi3")
hot3 = [("fmu_plant.so", fn) for fn in ("fmi3DoStep", "fmi3GetFloat64", "fmi3SetFloat64")] + [
    ("fmu_controller.so", fn) for fn in ("fmi3DoStep", "fmi3GetFloat64", "fmi3SetFloat64",
                                         "fmi3EnterEventMode", "fmi3UpdateDiscreteStates",
                                         "fmi3EnterStepMode")]
print()
print(f"callgrind: the same {steps} steps through the FMI 3.0 FMUs (Event Mode, thin master)")
print(f"{'function':<40} {'calls':>8} {'instructions/call':>18}")
for fmu, fn in hot3:
    n, ir = calls3.get((fmu, fn), (0, 0))
    label = f"{fmu[:-3]} {fn}"
    print(f"{label:<40} {n:>8} {ir // n if n else 0:>18}")
fmu_total3 = sum(calls3.get(key, (0, 0))[1] for key in hot3)
per_step3 = (full3 - base3) // steps
print(f"{'both FMUs, per communication step':<40} {'':>8} {fmu_total3 // steps:>18}")
print(f"{'whole loop, per communication step':<40} {'':>8} {per_step3:>18}")
print(f"{'  of which in libm':<40} {'':>8} {100 * libm3 / (full3 - base3):>17.1f}%")
print(f"{'FMI 3 loop / monolithic loop':<40} {'':>8} {per_step3 / mono_per_step:>18.3f}")
print(f"{'FMI 3 loop / FMI 2 loop':<40} {'':>8} {per_step3 / per_step:>18.3f}")
print(f"(Ir of the FMI 3.0 baseline run with 0 steps: {base3}; with {steps} steps: {full3})")
PY
