"""The shipped .so loads on glibc 2.17-era Linux (RHEL/CentOS 7): `cargo fmu` builds it with
`cargo zigbuild --target x86_64-unknown-linux-gnu.2.17` (docs/masters.md, "Old Linux").

Read from the packaged binaries/linux64/<id>.so of target/fmu/<id>.fmu, as a loader sees it:
every versioned symbol it imports from glibc is at most GLIBC_2.17 (objdump -T), it needs only
libraries glibc 2.17 has, no DT_RELR (glibc >= 2.36), and it still exports fmi2* only.
"""

from __future__ import annotations

import re
import shutil
import subprocess
import zipfile
from pathlib import Path

import pytest

from conftest import FMU_IDS, require_fmu

MAX_GLIBC = (2, 17)
#: what glibc 2.17 provides (plus libgcc_s, there on any such system)
GLIBC_217_LIBS = {"libc.so.6", "libm.so.6", "libpthread.so.0", "libdl.so.2", "librt.so.1", "ld-linux-x86-64.so.2",
                  "libgcc_s.so.1"}


def _binutil(name: str) -> str:
    exe = shutil.which(name)
    if exe is None:
        pytest.fail(f"{name} not found: binutils is installed by `bash scripts/setup.sh main`")
    return exe


@pytest.fixture(scope="module", params=FMU_IDS)
def packaged_so(request, fmu_dir: Path, tmp_path_factory) -> Path:
    fmu = require_fmu(fmu_dir, request.param)
    out = tmp_path_factory.mktemp(request.param)
    with zipfile.ZipFile(fmu) as zf:
        zf.extract(f"binaries/linux64/{request.param}.so", out)
    return out / "binaries" / "linux64" / f"{request.param}.so"


def glibc_versions(so: Path) -> list[tuple[int, ...]]:
    """The GLIBC_x.y[.z] versions of the dynamic symbols (objdump -T)."""
    out = subprocess.run([_binutil("objdump"), "-T", str(so)], capture_output=True, text=True, check=True).stdout
    return sorted({tuple(int(p) for p in v.split(".")) for v in re.findall(r"GLIBC_(\d+(?:\.\d+)+)", out)})


def test_highest_glibc_symbol_version_is_at_most_2_17(packaged_so: Path) -> None:
    versions = glibc_versions(packaged_so)
    assert versions, f"objdump -T found no GLIBC_ symbol in {packaged_so}"
    highest = versions[-1]
    assert highest <= MAX_GLIBC, (
        f"{packaged_so.name} needs GLIBC_{'.'.join(map(str, highest))} > 2.17: was it built with "
        f"`cargo fmu --target-glibc host`? `cargo fmu` (default --target-glibc 2.17) builds with cargo-zigbuild")


def test_needs_only_libraries_of_glibc_2_17_and_no_relr(packaged_so: Path) -> None:
    out = subprocess.run([_binutil("readelf"), "-dV", str(packaged_so)], capture_output=True, text=True,
                         check=True).stdout
    needed = set(re.findall(r"\(NEEDED\)\s+Shared library: \[([^\]]+)\]", out))
    assert needed <= GLIBC_217_LIBS, needed - GLIBC_217_LIBS
    assert "GLIBC_ABI_DT_RELR" not in out and "(RELR)" not in out


def test_exports_fmi2_only(packaged_so: Path) -> None:
    out = subprocess.run([_binutil("nm"), "-D", "--defined-only", str(packaged_so)], capture_output=True, text=True,
                         check=True).stdout
    names = [line.split()[-1] for line in out.splitlines() if line.strip()]
    assert "fmi2Instantiate" in names and "fmi2DoStep" in names
    assert [n for n in names if not n.startswith("fmi2")] == []
