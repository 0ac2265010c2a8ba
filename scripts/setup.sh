#!/usr/bin/env bash
# Idempotent set-up of this project on a Debian machine (run as root, or with sudo at hand), in
# one of two profiles:
#
#   bash scripts/setup.sh main   what the main job needs (scripts/main.sh): libclang-dev and a C
#                                compiler (fmi-sys generates its FMI bindings with bindgen and
#                                compiles a small C file), binutils (`cargo fmu` checks the
#                                exported symbols and the dynamic flags), and .venv with
#                                requirements.txt (fmpy, numpy, matplotlib for the run;
#                                cargo-zigbuild and ziglang for the glibc-2.17 build);
#   bash scripts/setup.sh montecarlo
#                                the main profile plus requirements-montecarlo.txt (dask,
#                                distributed, pyarrow, tqdm, numba, scipy: `python -m cosim
#                                montecarlo`);
#   bash scripts/setup.sh test   the main and montecarlo profiles plus what only the tests, benchmarks and
#                                interoperability masters need (scripts/test.sh): valgrind,
#                                libtbb12 (ecospy's libecosc.so), requirements-test.txt,
#                                requirements-bench.txt and requirements-interop.txt.
#
# Debian packages are installed only when missing; pip runs for a requirements file only when it
# changed since its last successful install. The Rust toolchain (cargo, rustc, clippy, rustfmt) is
# expected on the machine already. Override the interpreter with PYTHON=/path/to/python3.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"

say() { echo "setup.sh: $*"; }

profile="${1:-}"
case "$profile" in
    main | montecarlo | test) ;;
    *)
        say "usage: bash scripts/setup.sh main|montecarlo|test (got '${profile}'): 'main'" \
            "installs what scripts/main.sh needs, 'montecarlo' also what python -m cosim" \
            "montecarlo needs, 'test' everything scripts/test.sh needs" >&2
        exit 2
        ;;
esac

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

apt_updated=no
apt_install() {
    export DEBIAN_FRONTEND=noninteractive
    if [ "$apt_updated" = no ]; then
        as_root apt-get update
        apt_updated=yes
    fi
    as_root apt-get install -y --no-install-recommends "$@"
}

# --- Debian packages --------------------------------------------------------------------------
missing=()
if command -v dpkg-query >/dev/null 2>&1; then
    installed libclang-dev || missing+=(libclang-dev)
    command -v cc >/dev/null 2>&1 || missing+=(gcc libc6-dev)
    # cargo fmu checks the exports (nm) and NODELETE (readelf), and strips the binaries (objcopy)
    { command -v nm && command -v readelf && command -v objcopy; } >/dev/null 2>&1 || missing+=(binutils)
    if [ "$profile" = test ]; then
        command -v valgrind >/dev/null 2>&1 || missing+=(valgrind)   # scripts/valgrind_memory.sh
        installed libtbb12 || missing+=(libtbb12)                     # ecospy's libecosc.so
    fi
else
    say "not a Debian system: make sure libclang, a C compiler and binutils are installed"
fi
if [ "${#missing[@]}" -gt 0 ]; then
    say "installing ${missing[*]}"
    apt_install "${missing[@]}"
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
        apt_install python3-venv
    fi
    say "creating .venv with $("$python" --version)"
    "$python" -m venv .venv
fi

# Installs one pinned requirements file into .venv unless it is unchanged since its last install.
install_requirements() {
    local file="$1"
    local stamp=".venv/.${file%.txt}.sha256"
    local wanted
    wanted="$(sha256sum "$file" | cut -d' ' -f1)"
    if [ "$(cat "$stamp" 2>/dev/null)" != "$wanted" ]; then
        say "installing $file into .venv"
        .venv/bin/python -m pip install --quiet --disable-pip-version-check -r "$file"
        echo "$wanted" > "$stamp"
    else
        say ".venv is up to date with $file"
    fi
}

install_requirements requirements.txt
if [ "$profile" = montecarlo ] || [ "$profile" = test ]; then
    install_requirements requirements-montecarlo.txt
fi
if [ "$profile" = test ]; then
    install_requirements requirements-test.txt
    install_requirements requirements-bench.txt
    install_requirements requirements-interop.txt
    # ecospy's wheel ships its executables without the run bit.
    for exe in .venv/lib/python3*/site-packages/ecospy/binaries/ecos \
        .venv/lib/python3*/site-packages/ecospy/binaries/proxyfmu; do
        if [ -f "$exe" ] && [ ! -x "$exe" ]; then chmod +x "$exe"; fi
    done
fi
