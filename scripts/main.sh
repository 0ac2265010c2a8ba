#!/usr/bin/env bash
# The main job (README): set up, package both FMUs with `cargo fmu` (FMI 2.0 and FMI 3.0), validate
# all four with fmpy, and run both case studies of the paper's Section 4 through the fmpy
# co-simulation driver, writing figures, result CSVs and the claims summary under out/ (or the
# folder given as $1).
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
out="${1:-out}"

bash scripts/setup.sh main
cargo fmu

for fmu in target/fmu/fmu_plant.fmu target/fmu/fmu_controller.fmu \
    target/fmu/fmi3/fmu_plant.fmu target/fmu/fmi3/fmu_controller.fmu; do
    echo "main.sh: fmpy validate $fmu"
    .venv/bin/fmpy validate "$fmu"
done

.venv/bin/python -m cosim run --case all --out "$out"
