#!/usr/bin/env bash
# The test command (README): set-up, packaging, every Rust test, lints, formatting, and the
# Python tests against the packaged FMUs. Every step runs even when an earlier one failed, so one
# run shows every failure; the exit status is non-zero when any step failed.
set -uo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"

failed=()
step() {
    local name="$1"
    shift
    echo
    echo "=== test.sh: $name: $*"
    if "$@"; then
        echo "=== test.sh: $name: ok"
    else
        echo "=== test.sh: $name: FAILED (exit $?)"
        failed+=("$name")
    fi
}

pytest_step() {
    .venv/bin/python -m pytest tests/python -q
    local status=$?
    if [ "$status" -eq 5 ]; then
        echo "test.sh: pytest collected no test in tests/python"
        return 0
    fi
    return "$status"
}

# Without the set-up nothing else can run.
bash scripts/setup.sh test || { echo "=== test.sh: setup FAILED"; exit 1; }

step "package" cargo fmu
step "cargo test" cargo test --workspace --profile test-opt
step "clippy" cargo clippy --workspace --all-targets -- -D warnings
step "rustfmt" cargo fmt --all --check
step "pytest" pytest_step
step "valgrind" bash scripts/valgrind_memory.sh
# Benchmarks in smoke mode only (figures are for BENCHMARKS.md, not tests): each runs once, built
# with the tests' profile so that CI does not pay another fat-LTO build of the workspace.
step "bench smoke" cargo bench --quiet --profile test-opt -p fmu_benches --bench fmu_calls -- --test
step "end-to-end smoke" cargo run --profile test-opt --quiet -p fmu_benches --bin end_to_end -- --smoke

echo
if [ "${#failed[@]}" -gt 0 ]; then
    echo "test.sh: FAILED steps: ${failed[*]}"
    exit 1
fi
echo "test.sh: every step passed"
