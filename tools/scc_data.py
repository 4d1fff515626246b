"""What the FMU scripts in tools/ share: the thesis data, libscc through ctypes, the FMU runs.

The measured and simulated L-box values come from the repository's data/lbox_c_mixes.csv
(Tables 5.4, 7.1, 7.4). The yield stress of a mix is taken from its slump-flow spread by
Roussel & Coussot's formula through the C ABI (`scc_yield_stress_from_slump`), or from the
thesis's Table 7.1 (an inverse SPH fit, 5-10x larger) when asked.
"""
import csv
import ctypes
import os
import pathlib
import time

ROOT = pathlib.Path(__file__).resolve().parents[1]
DATA = ROOT / "data"
LIB = pathlib.Path(os.environ.get("SCC_LIB", ROOT / "target" / "release" / "libscc.so"))
FMU2 = pathlib.Path(os.environ.get("SCC_FMU2", ROOT / "fmu" / "SccLBox.fmu"))
SLUMP_FMU2 = pathlib.Path(os.environ.get("SCC_SLUMP_FMU2", ROOT / "fmu" / "SccSlumpFlow.fmu"))

# The outputs a run reports, by their FMU names.
OUTPUTS = ["flow_front", "H1", "H2", "H2_H1", "t200", "t400", "flow_stopped", "volume_error"]
SLUMP_OUTPUTS = ["spread", "t500", "blocking_step", "flow_stopped", "volume_error",
                 "diameter_x", "diameter_y", "centre_height", "spilled_fraction"]


class SccRheology(ctypes.Structure):
    _fields_ = [("yield_stress", ctypes.c_double), ("plastic_viscosity", ctypes.c_double)]

# Where a yield stress comes from: the slump spread (Roussel & Coussot) or Table 7.1.
YIELD_SOURCES = ("slump", "table")


def c_mixes():
    """The six C mixes of lbox_c_mixes.csv as dicts of strings, in file order."""
    with open(DATA / "lbox_c_mixes.csv", newline="") as f:
        return list(csv.DictReader(f))


def load_libscc(path=LIB):
    lib = ctypes.CDLL(str(path))
    lib.scc_last_error.restype = ctypes.c_char_p
    lib.scc_yield_stress_from_slump.argtypes = [
        ctypes.c_double, ctypes.c_double, ctypes.c_double, ctypes.POINTER(ctypes.c_double)]
    lib.scc_yield_stress_from_slump.restype = ctypes.c_int
    lib.scc_rheology_from_slump_flow.argtypes = [
        ctypes.c_double, ctypes.c_double, ctypes.c_double, ctypes.POINTER(SccRheology)]
    lib.scc_rheology_from_slump_flow.restype = ctypes.c_int
    return lib


def rheology_from_slump_flow(lib, spread_m, t500_s, density):
    """(tau_y Pa, eta Pa s) fitted to one slump-flow test (scc_rheology_from_slump_flow)."""
    out = SccRheology()
    status = lib.scc_rheology_from_slump_flow(spread_m, t500_s, density, ctypes.byref(out))
    if status != 0:
        raise RuntimeError(f"scc_rheology_from_slump_flow: {lib.scc_last_error().decode()}")
    return out.yield_stress, out.plastic_viscosity


def yield_stress_from_slump(lib, spread_m, density):
    """tau_y in Pa from the final slump-flow spread, Abrams cone (cone_volume 0)."""
    tau_y = ctypes.c_double()
    status = lib.scc_yield_stress_from_slump(spread_m, density, 0.0, ctypes.byref(tau_y))
    if status != 0:
        raise RuntimeError(f"scc_yield_stress_from_slump: {lib.scc_last_error().decode()}")
    return tau_y.value


def mix_inputs(lib, row, source="slump"):
    """The FMU's rheology inputs for one CSV row: yield stress, plastic viscosity, density."""
    density = float(row["density_kg_m3"])
    if source == "slump":
        tau_y = yield_stress_from_slump(lib, float(row["slump_spread_mm"]) * 1e-3, density)
    elif source == "table":
        tau_y = float(row["yield_stress_pa"])
    else:
        raise ValueError(f"yield source must be one of {YIELD_SOURCES}, got {source!r}")
    return {"yield_stress": tau_y, "plastic_viscosity": float(row["plastic_viscosity_pa_s"]),
            "density": density}


def simulate(inputs, end_time, interval=0.1, progress=None, fmu=FMU2, outputs=OUTPUTS):
    """Runs the FMU through fmpy until the flow has stopped or `end_time` is reached.

    `progress(time, outputs, wall_s)` is called after every communication step. Returns the
    outputs at the last communication point plus `time` (s simulated), `wall_s`, and `history`:
    the outputs at every communication point, `time` included, as fmpy recorded them."""
    from fmpy import simulate_fmu

    start = time.perf_counter()
    last = {}
    recorded = []

    def step_finished(t, recorder):
        names = [c[0] for c in recorder.cols]
        last.clear()
        last.update(zip(names, recorder.rows[-1]))
        if not recorded:
            recorded.append(recorder)
        if progress is not None:
            progress(t, last, time.perf_counter() - start)
        return not bool(last["flow_stopped"])

    simulate_fmu(str(fmu), stop_time=end_time, output_interval=interval, start_values=inputs,
                 output=outputs, step_finished=step_finished)
    result = {name: float(last[name]) for name in outputs if name != "flow_stopped"}
    result["flow_stopped"] = bool(last["flow_stopped"])
    result["time"] = float(last["time"])
    names = [c[0] for c in recorded[0].cols]
    result["history"] = [dict(zip(names, row)) for row in recorded[0].rows]
    result["wall_s"] = time.perf_counter() - start
    return result


def relative_error(simulated, reference):
    """(simulated - reference) / reference, or None when either is missing or not reached."""
    if simulated is None or reference is None or simulated < 0 or reference == 0:
        return None
    return (simulated - reference) / reference


def percent(value):
    return "—" if value is None else f"{100 * value:+.0f} %"
