"""The repository stands on its own, and its crates keep the lines the layout draws.

- No tracked file points outside the clone: no locator of the team's sources beside it, none of
  their file names, no path of a build machine. A user's clone has none of them, so a file that
  names one is a broken reference (system paths such as /usr/bin/env are fine).
- The math crates know nothing of FMI: `cargo tree -e normal` of plant_model and
  controller_model lists none of the FMI runtimes, bindings, importers or libc.
- `unsafe` only where Cargo.toml's lint comment allows it: the runtimes, the conformance
  importers, test_support, and test binaries of the conformance crates.
"""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]

# Spelled in pieces so that this file does not name them itself.
FORBIDDEN = [
    "../" + "shared",
    "shared" + "/spec",
    "shared" + "/golden",
    "shared" + "/paper",
    "MODEL" + ".md",
    "INTERFACE" + ".md",
    "FMI3" + ".md",
    "/" + "work/",
    "/" + "root/",
    "/" + "home/",
]

# The crates (by folder) that may opt back in to unsafe code (Cargo.toml, [workspace.lints.rust]).
UNSAFE_ALLOWED = ("runtime/", "fmi2/", "fmi3/", "tests/support/")

MATH_CRATES = ("plant_model", "controller_model")
FMI_CRATES = {"fmi2", "fmi3", "fmi-sys", "fmi", "fmi-schema", "libc", "fmu_runtime", "model_description",
              "fmi2_conformance", "fmi3_conformance"}


def tracked_files() -> list[Path]:
    if shutil.which("git") is None or not (ROOT / ".git").exists():
        pytest.skip("not a git checkout: the tracked files are unknown")
    out = subprocess.run(["git", "ls-files", "-z"], cwd=ROOT, check=True, capture_output=True).stdout
    return [ROOT / name for name in out.decode().split("\0") if name]


def text_of(path: Path) -> str | None:
    data = path.read_bytes()
    if b"\0" in data[:8192]:
        return None  # binary
    return data.decode("utf-8", errors="replace")


def forbidden_in(path: Path) -> list[str]:
    """`line: needle` for every forbidden locator in the text file `path` (none in a binary)."""
    text = text_of(path)
    if text is None:
        return []
    return [f"{number}: {needle!r}" for number, line in enumerate(text.splitlines(), 1)
            for needle in FORBIDDEN if needle in line]


def test_no_tracked_file_points_outside_the_clone():
    found = [f"{path.relative_to(ROOT)}:{hit}" for path in tracked_files() for hit in forbidden_in(path)]
    assert not found, "tracked files name what a clone lacks:\n" + "\n".join(found[:50])


def test_the_scan_finds_each_forbidden_name(tmp_path):
    """The scan can fail: each locator is found on the line it is on, and a clean file passes."""
    for needle in FORBIDDEN:
        sample = tmp_path / "sample.md"
        sample.write_text(f"first line\nsee {needle}x for the equations\n")
        assert forbidden_in(sample) == [f"2: {needle!r}"]
    clean = tmp_path / "clean.md"
    clean.write_text("#!/usr/bin/env bash\ncat /proc/self/status docs/model.md\n")
    assert forbidden_in(clean) == []


@pytest.mark.parametrize("crate", MATH_CRATES)
def test_math_crates_know_nothing_of_fmi(crate):
    if shutil.which("cargo") is None:
        pytest.skip("cargo is not on PATH")
    out = subprocess.run(["cargo", "tree", "-p", crate, "-e", "normal", "--prefix", "none", "--offline"],
                         cwd=ROOT, capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    names = {line.split()[0] for line in out.stdout.splitlines() if line.strip()}
    assert crate in names, out.stdout  # the tree was read
    assert not names & FMI_CRATES, f"{crate} depends on {sorted(names & FMI_CRATES)}"


def test_unsafe_only_where_the_workspace_allows_it():
    opted_in = []
    for path in tracked_files():
        if path.suffix != ".rs":
            continue
        text = text_of(path) or ""
        if "allow(unsafe_code)" in text:
            opted_in.append(path.relative_to(ROOT).as_posix())
    assert opted_in, "no crate opts in to unsafe code: the runtimes must"
    outside = [p for p in opted_in if not p.startswith(UNSAFE_ALLOWED)]
    assert not outside, f"unsafe code outside the runtimes, importers and test_support: {outside}"
    lints = (ROOT / "Cargo.toml").read_text()
    assert 'unsafe_code = "deny"' in lints
