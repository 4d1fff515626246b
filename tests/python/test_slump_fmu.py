"""The slump-flow FMUs (fmu/SccSlumpFlow.fmu, SccSlumpFlow-fmi3.fmu) through fmpy, and the
rheology fit through ctypes: the fixed variables of fmu.md, the J-ring switch, the two
standards giving the same numbers, bad input refused at the set, and the prediction chain
the validation runs (fit, then the slump simulated with the fitted values reproduces the test).
"""
import ctypes
import os
import pathlib

import pytest
from fmpy import read_model_description, simulate_fmu
from fmpy.validation import validate_fmu

from conftest import ROOT, SCC_OK, SCC_OUT_OF_RANGE, last_error, read_table
from fmu_helpers import Slave

SLUMP2 = pathlib.Path(os.environ.get("SCC_SLUMP_FMU2", ROOT / "fmu" / "SccSlumpFlow.fmu"))
SLUMP3 = pathlib.Path(os.environ.get("SCC_SLUMP_FMU3", ROOT / "fmu" / "SccSlumpFlow-fmi3.fmu"))
BOTH = [SLUMP2, SLUMP3]
# A quick case: the 3D quarter at 25 mm (a few hundred particles), the cone lifted in 1 s.
QUICK = {"particle_spacing": 0.025, "cone_lift_time": 1.0, "yield_stress": 20.0,
         "plastic_viscosity": 20.0}
OUTPUTS = ["spread", "t500", "blocking_step", "volume_error"]
CONTRACT = {  # fmu.md, "The slump-flow FMU": name -> causality
    "yield_stress": "input", "plastic_viscosity": "input", "cone_lift_time": "input",
    "density": "parameter", "particle_spacing": "parameter", "j_ring": "parameter",
    "seed": "parameter", "spread": "output", "t500": "output", "flow_stopped": "output",
    "blocking_step": "output", "volume_error": "output",
}


class SccRheology(ctypes.Structure):
    _fields_ = [("yield_stress", ctypes.c_double), ("plastic_viscosity", ctypes.c_double)]


@pytest.mark.parametrize("path", BOTH, ids=["fmi2", "fmi3"])
def test_archive_validates_and_serves_the_contract_variables(path):
    assert validate_fmu(str(path)) == []
    md = read_model_description(str(path))
    assert md.coSimulation.modelIdentifier == "SccSlumpFlow"
    declared = {v.name: v.causality for v in md.modelVariables}
    for name, causality in CONTRACT.items():
        assert declared.get(name) == causality, name


def test_fmi2_and_fmi3_give_the_same_numbers_and_the_spread_passes_500_mm():
    a = simulate_fmu(str(SLUMP2), stop_time=1.5, output_interval=0.1, start_values=QUICK, output=OUTPUTS)
    b = simulate_fmu(str(SLUMP3), stop_time=1.5, output_interval=0.1, start_values=QUICK, output=OUTPUTS)
    for name in OUTPUTS:
        assert list(a[name]) == list(b[name]), name
    assert a["spread"][0] == pytest.approx(0.2, abs=0.03), "the cone's 200 mm base at the start"
    assert 0.5 < a["spread"][-1] < 1.0 and 0 < a["t500"][-1] < 1.5
    assert list(a["blocking_step"]) == [0.0] * len(a), "no ring, no step"


def test_the_j_ring_switch_puts_the_rods_in():
    ring = simulate_fmu(str(SLUMP2), stop_time=1.0, output_interval=0.1,
                        start_values=dict(QUICK, particle_spacing=0.0125, j_ring=True),
                        output=OUTPUTS)
    assert ring["blocking_step"][-1] > 0.0, "concrete stands higher inside the ring"


def test_bad_values_are_refused_at_the_set():
    s = Slave(SLUMP2, instance="slump")
    try:
        for name, value in [("cone_lift_time", 0.01), ("particle_spacing", 0.5),
                            ("plastic_viscosity", float("nan")), ("yield_stress", -1.0)]:
            with pytest.raises(Exception):
                s.set(**{name: value})
        # The J-ring needs 3D: refused when the pair is set, with the other values kept.
        s.set(j_ring=True)
        with pytest.raises(Exception):
            s.set(dimension=2)
        assert s.get("j_ring") is True or s.get("j_ring") == 1
    finally:
        s.fmu.freeInstance()


def test_the_fit_reproduces_the_test_it_was_given(lib):
    """The chain of docs/validation/slump-chain.md for one mix at a coarse spacing: the fitted
    (tau_y, eta) of mix 40C, simulated, give a t500 near the measured one (the surface is of
    10 mm; at 12.5 mm the simulated t500 is within 25 %), and bad input is refused with out
    untouched."""
    fit = lib.scc_rheology_from_slump_flow
    fit.argtypes = [ctypes.c_double] * 3 + [ctypes.POINTER(SccRheology)]
    fit.restype = ctypes.c_int
    row = next(r for r in read_table("lbox_c_mixes.csv") if r["mix"] == "40C")
    spread, t500, density = (float(row["slump_spread_mm"]) * 1e-3, float(row["t500_s"]),
                             float(row["density_kg_m3"]))
    out = SccRheology()
    assert fit(spread, t500, density, ctypes.byref(out)) == SCC_OK, last_error(lib)
    assert 20 < out.yield_stress < 50 and 5 < out.plastic_viscosity < 100
    sentinel = SccRheology(-1.0, -1.0)
    assert fit(0.45, t500, density, ctypes.byref(sentinel)) == SCC_OUT_OF_RANGE
    assert "500 mm" in last_error(lib) and sentinel.yield_stress == -1.0
    run = simulate_fmu(str(SLUMP2), stop_time=1.5, output_interval=0.05,
                       start_values={"yield_stress": out.yield_stress,
                                     "plastic_viscosity": out.plastic_viscosity,
                                     "density": density, "particle_spacing": 0.0125},
                       output=["spread", "t500"])
    assert run["t500"][-1] == pytest.approx(t500, rel=0.25)
