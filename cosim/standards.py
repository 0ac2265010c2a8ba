"""The FMI standards the driver runs the closed loop in (``--fmi 2`` or ``--fmi 3``): per standard,
where ``cargo fmu`` packages its FMUs, how their descriptions are read, the run and the check.

Both give the same :class:`~cosim.driver.RunResult` and :class:`~cosim.probe.FmuCheck`, so
everything downstream (outputs, figures, claims) is the same code for either.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Callable

from . import driver, driver3, probe, probe3
from .modeldesc import FmuFileError, ModelDescription, read_model_description

REPO_ROOT = Path(__file__).resolve().parent.parent


@dataclass(frozen=True)
class Standard:
    version: int  # the --fmi value
    label: str  # "FMI 2.0"
    fmu_dir: Path  # where `cargo fmu` writes this standard's fmu_plant.fmu and fmu_controller.fmu
    reader: Callable[[Path, Path], dict[str, ModelDescription]]  # without the version check
    run: Callable[..., driver.RunResult]
    check_with_fmus: Callable[..., probe.FmuCheck]

    def read_descriptions(self, plant_fmu: Path, controller_fmu: Path) -> dict[str, ModelDescription]:
        """Both descriptions; FmuFileError when an FMU is of the other standard, saying which
        option or folder fits it."""
        for role, path in (("plant", plant_fmu), ("controller", controller_fmu)):
            if not Path(path).is_file():
                continue  # the reader says it is missing, and how to build it
            found = read_model_description(path).fmi_version
            if found.split(".")[0] != str(self.version):
                other = next((s for s in STANDARDS.values() if found.split(".")[0] == str(s.version)), None)
                hint = (f"run it with --fmi {other.version}, or point --fmu-dir at the {self.label} FMUs "
                        f"(`cargo fmu` writes them to {self.fmu_dir.relative_to(REPO_ROOT)}/)") if other else \
                    f"this driver runs FMI 2.0 and FMI 3.0 FMUs only"
                raise FmuFileError(f"{role} FMU {path} is an FMI {found or '(no fmiVersion)'} FMU, but --fmi "
                                   f"{self.version} runs {self.label} FMUs: {hint}")
        return self.reader(plant_fmu, controller_fmu)


STANDARDS: dict[int, Standard] = {
    2: Standard(2, "FMI 2.0", REPO_ROOT / "target" / "fmu", driver.read_descriptions, driver.run,
                probe.check_with_fmus),
    3: Standard(3, "FMI 3.0", REPO_ROOT / "target" / "fmu" / "fmi3", driver3.read_descriptions3, driver3.run,
                probe3.check_with_fmus3),
}
