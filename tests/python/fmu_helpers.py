"""Helpers for driving the L-box FMUs through fmpy's low-level classes, and the L-box C ABI."""
import ctypes
import os
import pathlib
import shutil
import tempfile

from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave
from fmpy.fmi3 import FMU3Slave

from conftest import ROOT

FMU2 = pathlib.Path(os.environ.get("SCC_FMU2", ROOT / "fmu" / "SccLBox.fmu"))
FMU3 = pathlib.Path(os.environ.get("SCC_FMU3", ROOT / "fmu" / "SccLBox-fmi3.fmu"))

# SCC_FMU_COARSE=1 (make memcheck-python): the coarsest cases, for runs under valgrind.
COARSE = os.environ.get("SCC_FMU_COARSE") == "1"
# A fast configuration: the 2D mid-plane slice at 12.5 mm (25 mm coarse), gate lifted in 0.1 s.
QUICK = {"dimension": 2, "particle_spacing": 0.025 if COARSE else 0.0125, "gate_lift_time": 0.1}
OUTPUTS = ["flow_front", "H1", "H2", "H2_H1", "t200", "t400", "volume_error", "kinetic_energy"]


class Slave:
    """One instance of an FMU with name-based get/set."""

    def __init__(self, path=FMU2, instance="lbox", logging=False):
        self.path = pathlib.Path(path)
        self.md = read_model_description(str(self.path))
        self.fmi3 = self.md.fmiVersion.startswith("3")
        self.dir = extract(str(self.path), unzipdir=tempfile.mkdtemp())
        self.vars = {v.name: v for v in self.md.modelVariables}
        cls = FMU3Slave if self.fmi3 else FMU2Slave
        self.fmu = cls(
            guid=self.md.guid,
            unzipDirectory=self.dir,
            modelIdentifier=self.md.coSimulation.modelIdentifier,
            instanceName=instance,
        )
        self.fmu.instantiate(loggingOn=logging)
        self.time = 0.0

    def set(self, **values):
        for name, value in values.items():
            v = self.vars[name]
            if v.type in ("Real", "Float64"):
                (self.fmu.setFloat64 if self.fmi3 else self.fmu.setReal)([v.valueReference], [value])
            elif v.type in ("Integer", "Int32"):
                (self.fmu.setInt32 if self.fmi3 else self.fmu.setInteger)([v.valueReference], [value])
            else:
                self.fmu.setBoolean([v.valueReference], [value])

    def get(self, name):
        v = self.vars[name]
        if v.type in ("Real", "Float64"):
            return (self.fmu.getFloat64 if self.fmi3 else self.fmu.getReal)([v.valueReference])[0]
        if v.type in ("Integer", "Int32"):
            return (self.fmu.getInt32 if self.fmi3 else self.fmu.getInteger)([v.valueReference])[0]
        return self.fmu.getBoolean([v.valueReference])[0]

    def outputs(self):
        return {name: self.get(name) for name in OUTPUTS}

    def initialize(self, **values):
        self.set(**values)
        if self.fmi3:
            self.fmu.enterInitializationMode(startTime=0.0)
        else:
            self.fmu.setupExperiment(startTime=0.0)
            self.fmu.enterInitializationMode()
        self.fmu.exitInitializationMode()

    def step(self, h):
        self.fmu.doStep(currentCommunicationPoint=self.time, communicationStepSize=h)
        self.time += h

    def free(self):
        self.fmu.terminate()
        self.fmu.freeInstance()
        shutil.rmtree(self.dir, ignore_errors=True)


class SccLboxConfig(ctypes.Structure):
    _fields_ = [(n, ctypes.c_double) for n in (
        "hopper_length", "width", "hopper_height", "channel_length", "channel_height", "fill_height",
        "yield_stress", "plastic_viscosity", "density", "gate_lift_time")] + [
        ("bars", ctypes.c_int32), ("bar_diameter", ctypes.c_double), ("bar_x", ctypes.c_double),
        ("particle_spacing", ctypes.c_double), ("dimension", ctypes.c_int32), ("aggregates", ctypes.c_int32),
        ("seed", ctypes.c_uint32), ("regularisation", ctypes.c_double), ("wall_friction", ctypes.c_double),
        ("end_time", ctypes.c_double), ("gate_profile", ctypes.c_int32), ("stop_when_at_rest", ctypes.c_int32),
        ("max_particles", ctypes.c_uint32)]


class SccLboxObservation(ctypes.Structure):
    _fields_ = [(n, ctypes.c_double) for n in ("time", "flow_front", "h1", "h2", "h2_h1", "t200", "t400")] + [
        ("stopped", ctypes.c_int32), ("agg_passed", ctypes.c_uint32 * 4), ("agg_section", ctypes.c_double * 4),
        ("kinetic_energy", ctypes.c_double), ("volume_error", ctypes.c_double)]
