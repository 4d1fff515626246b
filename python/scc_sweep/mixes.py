"""The built-in mixes: the six C mixes of data/lbox_c_mixes.csv as FMU inputs."""
import csv
import ctypes
import pathlib

from .spec import SpecError
from .worker import rheology_from_slump_flow

MIXES_CSV = pathlib.Path(__file__).resolve().parents[2] / "data" / "lbox_c_mixes.csv"

# Where a mix's rheology comes from, as the library's `--yield-source`: both fitted to its
# slump test (`scc_rheology_from_slump_flow`, the default), the yield stress from its slump
# spread by Roussel & Coussot (`scc_yield_stress_from_slump`) with Table 7.1's viscosity, or
# both from Table 7.1.
YIELD_SOURCES = ("fit", "slump", "table")


def read_mixes(path=MIXES_CSV):
    """The rows of a mixes CSV (the columns of data/lbox_c_mixes.csv) by mix name."""
    path = pathlib.Path(path)
    if not path.is_file():
        raise SpecError(f"no mixes file at {path}")
    with open(path, newline="") as f:
        return {row["mix"]: row for row in csv.DictReader(f)}


def yield_stress_from_slump(lib, spread_m, density):
    fn = lib.scc_yield_stress_from_slump
    fn.argtypes = [ctypes.c_double, ctypes.c_double, ctypes.c_double, ctypes.POINTER(ctypes.c_double)]
    fn.restype = ctypes.c_int
    tau = ctypes.c_double()
    if fn(spread_m, density, 0.0, ctypes.byref(tau)) != 0:
        raise SpecError(f"scc_yield_stress_from_slump: {lib.scc_last_error().decode()}")
    return tau.value


def mix_values(lib, row, source):
    """The FMU inputs one mix sets: yield stress, plastic viscosity, density."""
    density = float(row["density_kg_m3"])
    if source == "fit":
        try:
            tau, eta = rheology_from_slump_flow(
                lib, float(row["slump_spread_mm"]) * 1e-3, float(row["t500_s"]), density)
        except RuntimeError as refused:
            raise SpecError(str(refused)) from None
        return {"yield_stress": tau, "plastic_viscosity": eta, "density": density}
    if source == "slump":
        tau = yield_stress_from_slump(lib, float(row["slump_spread_mm"]) * 1e-3, density)
    else:
        tau = float(row["yield_stress_pa"])
    return {"yield_stress": tau, "plastic_viscosity": float(row["plastic_viscosity_pa_s"]), "density": density}


def select(names_text, table):
    """The mixes named in "30C,60C" (or "all"), checked against the table."""
    if names_text.strip().lower() == "all":
        return list(table)
    names = [n.strip() for n in names_text.split(",")]
    if any(not n for n in names):
        raise SpecError(f"--mix: empty item in {names_text!r}")
    unknown = [n for n in names if n not in table]
    if unknown:
        raise SpecError(f"--mix: unknown mix {', '.join(unknown)}; the mixes are {', '.join(table)}")
    if len(set(names)) != len(names):
        raise SpecError(f"--mix: repeated mix in {names_text!r}")
    return names
