"""The L-box FMUs through fmpy: validation, simulation, states, instances, bad input.

fmpy's validation reads the XML only and never loads the binary; every other test here loads
and runs it."""
import ctypes
import json
import math
import subprocess
import sys

import pytest
from fmpy import simulate_fmu
from fmpy.fmi1 import FMICallException
from fmpy.validation import validate_fmu

from conftest import ROOT
from fmu_helpers import FMU2, FMU3, OUTPUTS, QUICK, SccLboxConfig, SccLboxObservation, Slave

BOTH = [FMU2, FMU3]


@pytest.mark.parametrize("path", BOTH, ids=["fmi2", "fmi3"])
def test_archive_validates(path):
    assert validate_fmu(str(path)) == []


@pytest.mark.parametrize("path", BOTH, ids=["fmi2", "fmi3"])
def test_fmpy_simulates_with_default_start_values(path):
    # Default start values: full 3D at 10 mm with two bars; a short window keeps it fast.
    result = simulate_fmu(str(path), stop_time=0.02, output_interval=0.01, output=["flow_front", "t200", "H1"])
    assert len(result) >= 2
    assert result["t200"][-1] == -1.0, "the front cannot reach 200 mm in 20 ms"
    assert 0.5 < result["H1"][-1] <= 0.61, "the hopper is still nearly full"


def test_fmi2_and_fmi3_give_the_same_numbers():
    a = simulate_fmu(str(FMU2), stop_time=0.2, output_interval=0.05, start_values=QUICK, output=OUTPUTS)
    b = simulate_fmu(str(FMU3), stop_time=0.2, output_interval=0.05, start_values=QUICK, output=OUTPUTS)
    for name in OUTPUTS:
        assert list(a[name]) == list(b[name]), name
    assert a["flow_front"][-1] > 0.05, "the concrete has left the hopper"


def test_outputs_through_the_fmu_equal_the_direct_c_api_run(lib):
    lib.scc_lbox_new.argtypes = [ctypes.POINTER(SccLboxConfig), ctypes.POINTER(ctypes.c_void_p)]
    lib.scc_lbox_advance.argtypes = [ctypes.c_void_p, ctypes.c_double]
    lib.scc_lbox_observe.argtypes = [ctypes.c_void_p, ctypes.POINTER(SccLboxObservation)]
    lib.scc_lbox_free.argtypes = [ctypes.c_void_p]
    config = SccLboxConfig()
    lib.scc_lbox_config_default(ctypes.byref(config))
    config.dimension, config.particle_spacing, config.gate_lift_time = (
        QUICK["dimension"], QUICK["particle_spacing"], QUICK["gate_lift_time"])
    handle = ctypes.c_void_p()
    assert lib.scc_lbox_new(ctypes.byref(config), ctypes.byref(handle)) == 0
    fmu = Slave(FMU2)
    fmu.initialize(**QUICK)
    observation = SccLboxObservation()
    for _ in range(8):
        fmu.step(0.05)  # fmu.time accumulates t += h, as the master does
        assert lib.scc_lbox_advance(handle, fmu.time) == 0
        assert lib.scc_lbox_observe(handle, ctypes.byref(observation)) == 0
        assert fmu.get("flow_front") == observation.flow_front
        assert fmu.get("H1") == observation.h1
        assert fmu.get("volume_error") == observation.volume_error
    lib.scc_lbox_free(handle)
    fmu.free()


@pytest.mark.parametrize("path", BOTH, ids=["fmi2", "fmi3"])
def test_a_restored_state_replays_identically(path):
    s = Slave(path)
    s.initialize(**QUICK)
    s.step(0.05)
    state = s.fmu.getFMUState()
    s.step(0.05)
    reference = s.outputs()
    s.fmu.setFMUState(state)
    s.time = 0.05
    s.step(0.05)
    assert s.outputs() == reference
    s.fmu.freeFMUState(state)
    s.free()


def test_a_serialized_state_restores_in_another_instance_and_another_process(tmp_path):
    s = Slave(FMU2)
    s.initialize(**QUICK)
    s.step(0.05)
    state = s.fmu.getFMUstate()
    blob = s.fmu.serializeFMUstate(state)
    s.fmu.freeFMUstate(state)
    s.step(0.05)
    reference = s.outputs()
    other = Slave(FMU2, instance="other")
    other.initialize(**QUICK)
    restored = other.fmu.deSerializeFMUstate(blob)
    other.fmu.setFMUstate(restored)
    other.fmu.freeFMUstate(restored)
    other.time = 0.05
    other.step(0.05)
    assert other.outputs() == reference
    (tmp_path / "state.bin").write_bytes(blob)
    script = f"""
import json, sys
sys.path.insert(0, {str(ROOT / 'tests' / 'python')!r})
from fmu_helpers import Slave, QUICK
s = Slave()
s.initialize(**QUICK)
state = s.fmu.deSerializeFMUstate(open({str(tmp_path / 'state.bin')!r}, 'rb').read())
s.fmu.setFMUstate(state)
s.fmu.freeFMUstate(state)
s.time = 0.05
s.step(0.05)
print(json.dumps(s.outputs()))
s.free()
"""
    out = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, check=True)
    assert json.loads(out.stdout.strip().splitlines()[-1]) == reference
    s.free()
    other.free()


def test_two_instances_keep_their_own_state():
    a, b, c = Slave(FMU2, "a"), Slave(FMU2, "b"), Slave(FMU2, "c")
    a.initialize(**QUICK)
    b.initialize(**{**QUICK, "yield_stress": 400.0})
    c.initialize(**QUICK)
    for _ in range(4):
        for s in (a, b, c):
            s.step(0.05)
    assert a.outputs() == c.outputs(), "same inputs, same results"
    assert b.get("flow_front") < a.get("flow_front"), "a stiffer mix flows less"
    for s in (a, b, c):
        s.free()


@pytest.mark.parametrize("name,value", [
    ("plastic_viscosity", float("nan")),
    ("plastic_viscosity", -1.0),
    ("yield_stress", -5.0),
    ("gate_lift_time", float("inf")),
    ("particle_spacing", 0.0),
])
def test_bad_values_are_refused_with_a_logged_reason(capsys, name, value):
    s = Slave(FMU2, logging=True)
    before = s.get(name)
    with pytest.raises(FMICallException):
        s.set(**{name: value})
    assert "[ERROR]" in capsys.readouterr().out
    assert s.get(name) == before or (math.isnan(before) and math.isnan(s.get(name)))
    s.fmu.freeInstance()


def test_wrong_type_unknown_reference_and_early_step_are_errors(capsys):
    s = Slave(FMU2, logging=True)
    with pytest.raises(FMICallException):
        s.fmu.setInteger([s.vars["plastic_viscosity"].valueReference], [3])
    with pytest.raises(FMICallException):
        s.fmu.getReal([9999])
    with pytest.raises(FMICallException):
        s.fmu.doStep(currentCommunicationPoint=0.0, communicationStepSize=0.1)
    out = capsys.readouterr().out
    assert "not Integer" in out or "is Real" in out
    assert "unknown value reference 9999" in out
    assert "not allowed in phase" in out
    s.initialize(**QUICK)
    s.step(0.05)
    assert s.get("flow_front") >= 0.0, "the instance still works after refused calls"
    s.free()


def test_a_state_is_refused_by_another_instance_and_freed_with_its_own(capsys):
    s = Slave(FMU2, logging=True)
    s.initialize(**QUICK)
    s.step(0.05)
    state = s.fmu.getFMUstate()
    other = Slave(FMU2, instance="other", logging=True)
    with pytest.raises(FMICallException):
        other.fmu.setFMUstate(state)
    assert "not made by this instance" in capsys.readouterr().out
    other.fmu.freeInstance()
    # `state` is never freed by the master: fmi2FreeInstance frees it (make memcheck-python
    # would report it as definitely lost otherwise).
    s.free()
