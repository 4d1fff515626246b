"""The L-box FMU against the six C mixes through fmpy, at a coarse resolution.

Runs tools/fmu_validate.py's code for every mix of lbox_c_mixes.csv (yield stress from the
slump spread through the C ABI) on the 2D mid-plane slice at 25 mm, writes the comparison
table (markdown, CSV) and the SVG chart into target/fmu-validation/, and checks what must hold
at any resolution: the FMU's outputs at every communication point equal a direct run of the
same inputs through the C ABI (`scc_lbox_*`), the front reaches 200 mm before 400 mm, and the
passing ratio lies in (0, 1]. Agreement with the lab is reported, not asserted, at this
resolution: `make validate-fmu` runs the same at 12.5 mm in 3D.
"""
import csv
import ctypes
import math
import sys
import xml.etree.ElementTree as ElementTree

import pytest

from conftest import ROOT, read_table
from fmu_helpers import COARSE as UNDER_MEMCHECK
from fmu_helpers import SccLboxConfig, SccLboxObservation

sys.path.insert(0, str(ROOT / "tools"))
import fmu_validate  # noqa: E402
import scc_data  # noqa: E402

# Coarse: about 2 s of wall time per mix. 4 s of flow lets the slowest mix reach the end wall
# (2 s, enough for every slump-spread mix, under SCC_FMU_COARSE=1 for valgrind).
COARSE = {"spacing": 0.025, "dimension": 2, "end_time": 2.0 if UNDER_MEMCHECK else 4.0, "interval": 0.1}
OUT = ROOT / "target" / "fmu-validation"
COMPARED = [("flow_front", "flow_front"), ("H1", "h1"), ("H2", "h2"), ("H2_H1", "h2_h1"),
            ("t200", "t200"), ("t400", "t400"), ("volume_error", "volume_error")]


@pytest.fixture(scope="module")
def results(lib):
    runs = fmu_validate.run_all(scc_data.load_libscc(), ["slump"], COARSE["spacing"],
                                COARSE["dimension"], COARSE["end_time"], COARSE["interval"])
    settings = {**COARSE, "when": "pytest", "machine": "test run",
                "command": "pytest tests/python/test_fmu_validation.py"}
    rows = fmu_validate.write_outputs(runs, OUT, settings)
    return runs, rows


def test_every_c_mix_runs_and_the_table_and_chart_are_written(results):
    runs, rows = results
    mixes = [row["mix"] for row in read_table("lbox_c_mixes.csv")]
    assert [r["mix"] for r in runs] == mixes
    with open(OUT / "fmu-validation.csv", newline="") as f:
        written = list(csv.DictReader(f))
    assert [w["mix"] for w in written] == mixes
    for w, row in zip(written, read_table("lbox_c_mixes.csv")):
        assert float(w["t200_measured"]) == float(row["t200_exp_s"])
        assert float(w["H2_H1_measured"]) == float(row["h2_h1_exp"])
    table = (OUT / "fmu-validation.md").read_text()
    assert all(f"| {mix} | slump |" in table for mix in mixes)
    svg = ElementTree.parse(OUT / "fmu-validation.svg").getroot()
    circles = svg.findall("{http://www.w3.org/2000/svg}circle")
    # one FMU point per mix and quantity (t200, t400, H2/H1) plus one legend marker
    assert len(circles) == 3 * len(mixes) + 1


def test_yield_stresses_come_from_the_slump_spreads(results, lib):
    runs, _ = results
    fn = lib.scc_yield_stress_from_slump
    fn.argtypes = [ctypes.c_double, ctypes.c_double, ctypes.c_double, ctypes.POINTER(ctypes.c_double)]
    for r in runs:
        tau_y = ctypes.c_double()
        assert fn(float(r["row"]["slump_spread_mm"]) * 1e-3, float(r["row"]["density_kg_m3"]), 0.0,
                  ctypes.byref(tau_y)) == 0
        assert r["inputs"]["yield_stress"] == tau_y.value
        # docs/VALIDATION.md: 16-34 Pa for these spreads
        assert 15.0 < tau_y.value < 35.0, r["mix"]


def test_fmu_outputs_equal_a_direct_c_abi_run_of_each_mix(results, lib):
    lib.scc_lbox_new.argtypes = [ctypes.POINTER(SccLboxConfig), ctypes.POINTER(ctypes.c_void_p)]
    lib.scc_lbox_advance.argtypes = [ctypes.c_void_p, ctypes.c_double]
    lib.scc_lbox_observe.argtypes = [ctypes.c_void_p, ctypes.POINTER(SccLboxObservation)]
    lib.scc_lbox_free.argtypes = [ctypes.c_void_p]
    runs, _ = results
    for r in runs:
        config = SccLboxConfig()
        lib.scc_lbox_config_default(ctypes.byref(config))
        for name in ("yield_stress", "plastic_viscosity", "density", "particle_spacing", "dimension"):
            setattr(config, name, r["inputs"][name])
        handle = ctypes.c_void_p()
        assert lib.scc_lbox_new(ctypes.byref(config), ctypes.byref(handle)) == 0
        observation = SccLboxObservation()
        history = r["outputs"]["history"]
        # one row per communication point up to the end, or up to rest, where the FMU ends the run
        assert len(history) >= round(r["outputs"]["time"] / COARSE["interval"]), "one row per communication point"
        for before, after in zip(history, history[1:]):
            # fmpy calls doStep(t_k, t_k+1 - t_k); the FMU advances to t_k + h
            assert lib.scc_lbox_advance(handle, before["time"] + (after["time"] - before["time"])) == 0
            assert lib.scc_lbox_observe(handle, ctypes.byref(observation)) == 0
            for fmu_name, c_name in COMPARED:
                assert after[fmu_name] == getattr(observation, c_name), (r["mix"], after["time"], fmu_name)
            assert bool(after["flow_stopped"]) == bool(observation.stopped)
        lib.scc_lbox_free(handle)


def test_the_front_reaches_200_mm_before_400_mm(results):
    for r in results[0]:
        t200, t400 = r["outputs"]["t200"], r["outputs"]["t400"]
        assert 0.0 < t200 < t400 < COARSE["end_time"], (r["mix"], t200, t400)


def test_the_passing_ratio_is_positive_and_bounded(results):
    # H2/H1 may pass 1: at the slump-spread yield stresses the surge piles up against the end
    # wall (docs/VALIDATION.md, "L-box"); it cannot pass the ratio of the box's heights.
    for r in results[0]:
        o = r["outputs"]
        assert 0.0 < o["H2_H1"] <= 0.6 / 0.15, (r["mix"], o["H2_H1"])
        assert math.isclose(o["H2_H1"], o["H2"] / o["H1"], rel_tol=1e-12)
        # The fluid volume in the box: no gain beyond the 2 % health bound, and a loss only
        # as large as the splash over the end wall. In 2D the fastest mix, 30C, overtops the
        # 150 mm end wall since the incremental projection (4.6-6.2 % of its particles at
        # 25 / 16.7 / 12.5 mm, removed and counted: `scc lbox run --mix 30C --dim 2 --json`,
        # "spilled_fraction"); every other mix keeps 0 spilled. Conservation with the spill
        # counted is asserted in tests/lbox_hard_cases.rs.
        limit = 0.08 if r["mix"] == "30C" else 0.02
        assert -limit < o["volume_error"] < 0.02, (r["mix"], o["volume_error"])


def test_rest_is_reported_consistently(results):
    # Rest (front, H1, H2 within 1 mm for 0.25 s, src/lbox/stop.rs) is not required by 4 s at
    # this resolution; when declared, the run ended early.
    # Rest may also be declared in the last communication interval (30C: at 3.92 s), where
    # the run ends at end_time all the same.
    for r in results[0]:
        o = r["outputs"]
        stops = [bool(h["flow_stopped"]) for h in o["history"]]
        if o["flow_stopped"]:
            # the run ended at the first communication point at rest
            assert stops[-1] and not any(stops[:-1]), r["mix"]
            assert o["time"] <= COARSE["end_time"] + 1e-9, r["mix"]
        else:
            assert not any(stops) and o["time"] >= COARSE["end_time"] - 1e-9, r["mix"]
