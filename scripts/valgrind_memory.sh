#!/usr/bin/env bash
# Memory check of the shipped FMUs. Runs the harnesses
# tests/src/bin/memory_loop.rs (FMI 2.0, both FMUs of target/fmu) and
# tests/src/bin/memory_loop_fmi3.rs (FMI 3.0, both FMUs of target/fmu/fmi3) -- instantiate /
# initialize / step / get-set FMU state / serialize-deserialize / refused calls / a failed
# computation / terminate / reset / free, in a loop (FMI 3.0: Event Mode too, every refusal
# ending the run and brought back) -- under valgrind memcheck, and fails on any definitely or
# indirectly lost byte and on any invalid read or write; then, without valgrind, checks that the
# resident set stays flat between N and 10 N iterations.
#
#   bash scripts/valgrind_memory.sh            # 20 iterations under valgrind (~10 s), RSS 100/1000
#   VALGRIND_ITERATIONS=200 RSS_N=1000 bash scripts/valgrind_memory.sh
#
# The harness is built with the cargo profile test-opt (what scripts/test.sh tests with, so its
# build is shared); MEMORY_PROFILE=release for the shipped profile.
#
# Needs valgrind (`bash scripts/setup.sh test` installs it) and the packaged FMUs of both
# standards (`cargo fmu`). The full valgrind reports are kept in target/valgrind/<harness>.log.
set -uo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"

say() { echo "valgrind_memory.sh: $*"; }

iterations="${VALGRIND_ITERATIONS:-20}"
rss_n="${RSS_N:-100}"
rss_bound_kib="${RSS_GROWTH_KIB:-512}"

if ! command -v valgrind >/dev/null 2>&1; then
    say "valgrind is not installed (bash scripts/setup.sh installs it)" >&2
    exit 1
fi
profile="${MEMORY_PROFILE:-test-opt}"
cargo build --profile "$profile" --quiet -p system_tests --bin memory_loop --bin memory_loop_fmi3 || exit 1
mkdir -p target/valgrind

for name in memory_loop memory_loop_fmi3; do
    harness="target/$profile/$name"
    log="target/valgrind/$name.log"
    say "$name: valgrind memcheck, $iterations iterations of both FMUs"
    valgrind --leak-check=full --error-exitcode=1 --errors-for-leak-kinds=definite,indirect \
        --log-file="$log" "$harness" --iterations "$iterations"
    status=$?
    grep -E "LEAK SUMMARY|definitely lost|indirectly lost|possibly lost|still reachable|All heap blocks|ERROR SUMMARY" "$log" \
        | sed 's/^==[0-9]*== *//'
    if [ "$status" -ne 0 ]; then
        say "FAILED: $name: valgrind reported errors or leaks (exit $status); see $log" >&2
        exit 1
    fi

    say "$name: resident set after $rss_n and $((10 * rss_n)) iterations (no valgrind)"
    out="$("$harness" --rss-at "$rss_n,$((10 * rss_n))")" || { echo "$out"; exit 1; }
    read -r before after < <(echo "$out" | awk '/^rss_kib/ {printf "%s ", $3} END {print ""}')
    growth=$((after - before))
    say "$name: VmRSS $before KiB -> $after KiB (growth $growth KiB, bound $rss_bound_kib KiB)"
    if [ "$growth" -gt "$rss_bound_kib" ]; then
        say "FAILED: $name: the resident set grew by $growth KiB" >&2
        exit 1
    fi
done
say "ok"
