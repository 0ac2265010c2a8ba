#!/usr/bin/env bash
# The main job (README): set up, package both FMUs, validate them with fmpy, and run them.
# Today: a short open-loop run of the plant (tests/python/smoke_open_loop.py) and, once both FMUs
# are packaged, the paper's case studies through the co-simulation driver (python -m cosim),
# which writes figures, CSVs and the claims to out/.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"

bash scripts/setup.sh
cargo fmu

plant=target/fmu/fmu_plant.fmu
controller=target/fmu/fmu_controller.fmu
found=0
for fmu in "$plant" "$controller"; do
    if [ -f "$fmu" ]; then
        found=$((found + 1))
        echo "main.sh: fmpy validate $fmu"
        .venv/bin/fmpy validate "$fmu"
    else
        echo "main.sh: $fmu is not packaged yet (its variable table is not wired into cargo fmu)"
    fi
done
if [ "$found" -eq 0 ]; then
    echo "main.sh: no FMU was packaged: nothing to run" >&2
    exit 1
fi

if [ -f "$plant" ]; then
    .venv/bin/python tests/python/smoke_open_loop.py "$plant"
fi

if [ -f "$plant" ] && [ -f "$controller" ]; then
    .venv/bin/python -m cosim run --case all --out out/
else
    echo "main.sh: the closed-loop case studies need both FMUs; skipped"
fi
