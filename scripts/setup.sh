#!/usr/bin/env bash
# Idempotent set-up of this project on a Debian machine (run as root, or with sudo at hand):
#   - libclang-dev, which fmi-sys needs to generate its FMI bindings with bindgen, and a C
#     compiler (fmi-sys compiles a small C file); valgrind (the memory check); installed only
#     when missing;
#   - the Python environment .venv (Python >= 3.11) with the pinned requirements.txt (and
#     requirements-bench.txt, requirements-montecarlo.txt, requirements-interop.txt); pip runs
#     only when a file changed since its last successful install;
#   - libtbb12 and the run bit on ecospy's bundled binaries (the Ecos master of the interop tests);
#     cargo-zigbuild + ziglang (requirements-interop.txt), with which `cargo fmu` builds the
#     shipped .so for glibc 2.17.
# The Rust toolchain (cargo, rustc, clippy, rustfmt) is expected on the machine already.
# Override the interpreter with PYTHON=/path/to/python3.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"

say() { echo "setup.sh: $*"; }

as_root() {
    if [ "$(id -u)" -eq 0 ]; then
        "$@"
    elif command -v sudo >/dev/null 2>&1; then
        sudo "$@"
    else
        say "need root for: $* (run as root or install sudo)" >&2
        return 1
    fi
}

installed() { dpkg-query -W -f='${Status}' "$1" 2>/dev/null | grep -q "install ok installed"; }

# --- Debian packages --------------------------------------------------------------------------
missing=()
if command -v dpkg-query >/dev/null 2>&1; then
    installed libclang-dev || missing+=(libclang-dev)
    command -v cc >/dev/null 2>&1 || missing+=(gcc libc6-dev)
    command -v nm >/dev/null 2>&1 || missing+=(binutils)   # cargo fmu checks the export list
    command -v valgrind >/dev/null 2>&1 || missing+=(valgrind)   # scripts/valgrind_memory.sh
    installed libtbb12 || missing+=(libtbb12)             # ecospy's libecosc.so (interop tests)
else
    say "not a Debian system: make sure libclang and a C compiler are installed"
fi
if [ "${#missing[@]}" -gt 0 ]; then
    say "installing ${missing[*]}"
    export DEBIAN_FRONTEND=noninteractive
    as_root apt-get update
    as_root apt-get install -y --no-install-recommends "${missing[@]}"
fi

# --- Python environment -----------------------------------------------------------------------
python="${PYTHON:-}"
if [ -z "$python" ]; then
    for candidate in python3.11 python3.12 python3.13 python3; do
        if command -v "$candidate" >/dev/null 2>&1; then python="$candidate"; break; fi
    done
fi
if [ -z "$python" ] || ! "$python" -c 'import sys; sys.exit(sys.version_info < (3, 11))' 2>/dev/null; then
    say "need Python >= 3.11 (found: ${python:-none}); on Debian: apt-get install python3 python3-venv" >&2
    exit 1
fi

if [ ! -x .venv/bin/python ]; then
    if ! "$python" -c 'import ensurepip' 2>/dev/null; then
        say "installing python3-venv (ensurepip is missing)"
        export DEBIAN_FRONTEND=noninteractive
        as_root apt-get update
        as_root apt-get install -y --no-install-recommends python3-venv
    fi
    say "creating .venv with $("$python" --version)"
    "$python" -m venv .venv
fi

stamp=.venv/.requirements.sha256
wanted="$(sha256sum requirements.txt | cut -d' ' -f1)"
if [ "$(cat "$stamp" 2>/dev/null)" != "$wanted" ]; then
    say "installing requirements.txt into .venv"
    .venv/bin/python -m pip install --quiet --disable-pip-version-check -r requirements.txt
    echo "$wanted" > "$stamp"
else
    say ".venv is up to date with requirements.txt"
fi

# The benchmarks' extra packages (numba, pythonfmu, pyinstrument: benches/, BENCHMARKS.md).
bench_stamp=.venv/.requirements-bench.sha256
bench_wanted="$(sha256sum requirements-bench.txt | cut -d' ' -f1)"
if [ "$(cat "$bench_stamp" 2>/dev/null)" != "$bench_wanted" ]; then
    say "installing requirements-bench.txt into .venv"
    .venv/bin/python -m pip install --quiet --disable-pip-version-check -r requirements-bench.txt
    echo "$bench_wanted" > "$bench_stamp"
else
    say ".venv is up to date with requirements-bench.txt"
fi

# The Monte-Carlo study's packages (dask, distributed, pyarrow, tqdm, numba:
# `python -m cosim montecarlo`, cosim/montecarlo/).
montecarlo_stamp=.venv/.requirements-montecarlo.sha256
montecarlo_wanted="$(sha256sum requirements-montecarlo.txt | cut -d' ' -f1)"
if [ "$(cat "$montecarlo_stamp" 2>/dev/null)" != "$montecarlo_wanted" ]; then
    say "installing requirements-montecarlo.txt into .venv"
    .venv/bin/python -m pip install --quiet --disable-pip-version-check -r requirements-montecarlo.txt
    echo "$montecarlo_wanted" > "$montecarlo_stamp"
else
    say ".venv is up to date with requirements-montecarlo.txt"
fi

# The interoperability masters and checkers (libcosimpy, ecospy, fmu-manipulation-toolbox) and
# cargo-zigbuild + ziglang, with which `cargo fmu` builds the .so for glibc 2.17 (docs/masters.md).
interop_stamp=.venv/.requirements-interop.sha256
interop_wanted="$(sha256sum requirements-interop.txt | cut -d' ' -f1)"
if [ "$(cat "$interop_stamp" 2>/dev/null)" != "$interop_wanted" ]; then
    say "installing requirements-interop.txt into .venv"
    .venv/bin/python -m pip install --quiet --disable-pip-version-check -r requirements-interop.txt
    echo "$interop_wanted" > "$interop_stamp"
else
    say ".venv is up to date with requirements-interop.txt"
fi
# ecospy's wheel ships its executables without the run bit.
for exe in .venv/lib/python3*/site-packages/ecospy/binaries/ecos .venv/lib/python3*/site-packages/ecospy/binaries/proxyfmu; do
    if [ -f "$exe" ] && [ ! -x "$exe" ]; then chmod +x "$exe"; fi
done
