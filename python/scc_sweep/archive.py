"""The FMU archive a sweep runs: where it is, what it is (version, digest), and a check of
every swept value against the FMU itself before any task starts."""
import hashlib
import os
import pathlib

from . import worker
from .spec import SpecError

ROOT = pathlib.Path(__file__).resolve().parents[2]
DEFAULT_FMU = pathlib.Path(os.environ.get("SCC_FMU2", ROOT / "fmu" / "SccLBox.fmu"))


class Archive:
    """An FMU archive: its bytes' digest, model description and a local extraction."""

    def __init__(self, path=DEFAULT_FMU):
        self.path = pathlib.Path(path)
        if not self.path.is_file():
            raise SpecError(f"no FMU archive at {self.path} (make fmu builds fmu/SccLBox.fmu)")
        self.sha256 = hashlib.sha256(self.path.read_bytes()).hexdigest()
        self.folder, self.md = worker.extracted(self.path)
        self.version = f"{self.md.modelName} {self.md.version or '?'} (FMI {self.md.fmiVersion})"
        # The name the archive has on the workers: its digest keeps two FMUs apart.
        self.upload_name = f"{self.md.coSimulation.modelIdentifier}-{self.sha256[:12]}.fmu"

    def library(self):
        return worker.fmu_library(self.folder, self.md)


def preflight(archive, sweep):
    """Refuses, before any task, a value that the FMU refuses in every run that has it.

    The FMU validates a set against its whole configuration (fmi2Error with a logged reason),
    which costs about 2 ms on a fresh instance and allocates nothing. Each distinct value of
    each axis is tried in the runs that contain it until one accepts it; a value that no run
    accepts is an error here, naming the FMU's reason. A value refused only in some
    combinations (a spacing too fine for 3D but not for 2D) runs, and those runs are recorded
    as failed rows."""
    from fmpy.simulation import instantiate_fmu

    runs = list(sweep.runs())
    for name, values in sweep.axes.items():
        for value in values:
            reason = None
            for _, mix, run_values in runs:
                if (mix if name == "mix" else run_values.get(name)) != value:
                    continue
                log = worker.Log()
                fmu = instantiate_fmu(archive.folder, archive.md, "CoSimulation", debug_logging=True, logger=log)
                try:
                    worker.set_values(fmu, archive.md, run_values)
                    reason = None
                    break
                except Exception as error:
                    reason = log.text() or str(error)
                finally:
                    fmu.freeInstance()
            if reason is not None:
                label = f"--mix {value}" if name == "mix" else f"{name} = {value!r}"
                raise SpecError(f"{label} is refused by the FMU in every run of this sweep: {reason}")
