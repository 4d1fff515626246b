"""What runs on a Dask worker: one FMU run, or one slump-flow fit, returned as a plain dict.

This module imports nothing from the rest of the package, so that a worker which has it (the
project's venv, or the zip a remote sweep uploads) needs only fmpy besides. The FMU archive
arrives on each worker as a file in its local directory (``distributed``'s ``UploadFile``
plugin, which the scheduler also gives to workers that join or restart later); it is
extracted once per worker process.
"""
import atexit
import ctypes
import os
import pathlib
import shutil
import socket
import tempfile
import time

# The FMI status names, for messages (fmi2OK .. fmi2Pending).
STATUS_NAMES = ("OK", "WARNING", "DISCARD", "ERROR", "FATAL", "PENDING")

# The extracted archives of this process: archive path -> (folder, model description).
_EXTRACTED = {}


def extracted(archive):
    """The folder and model description of an FMU archive, extracted once per process."""
    from fmpy import extract, read_model_description

    archive = str(archive)
    if archive not in _EXTRACTED:
        md = read_model_description(archive)
        folder = extract(archive, unzipdir=_extraction_folder())
        _EXTRACTED[archive] = (folder, md)
    return _EXTRACTED[archive]


def _extraction_folder():
    """A new folder for an extracted archive (about 10 MB) that does not outlive its process.

    On a Dask worker it lies in the worker's local directory, which `distributed` removes
    when the worker closes, and purges at the next start when a worker was killed. Elsewhere
    it is a temporary folder that this process removes when it exits. Every worker of every
    sweep used to leave one in the temporary directory."""
    try:
        from distributed import get_worker

        return tempfile.mkdtemp(prefix="scc-fmu-", dir=get_worker().local_directory)
    except (ImportError, ValueError):
        folder = tempfile.mkdtemp(prefix="scc-sweep-fmu-")
        atexit.register(shutil.rmtree, folder, ignore_errors=True)
        return folder


def worker_archive(name):
    """The path of an archive uploaded to this worker under `name` (or a local path)."""
    try:
        from distributed import get_worker

        path = pathlib.Path(get_worker().local_directory) / name
    except (ImportError, ValueError):
        path = pathlib.Path(name)
    if not path.exists():
        raise FileNotFoundError(f"FMU archive {name} was not sent to this worker ({path})")
    return path


def where():
    """host:pid of this process, for the results' `worker` column."""
    return f"{socket.gethostname()}:{os.getpid()}"


def set_values(fmu, md, values):
    """Sets `values` (name -> value) on an instance: integers, then booleans, then reals, one
    call per type. The FMU validates a set against the configuration it holds, so the
    integers (`dimension`) go before the reals (`particle_spacing`) that depend on them."""
    variables = {v.name: v for v in md.modelVariables}
    fmi3 = md.fmiVersion.startswith("3")
    groups = {"int": [], "bool": [], "real": []}
    for name, value in values.items():
        v = variables[name]
        kind = {"Integer": "int", "Int32": "int", "Boolean": "bool"}.get(v.type, "real")
        groups[kind].append((v.valueReference, value))
    setters = {
        "int": fmu.setInt32 if fmi3 else fmu.setInteger,
        "bool": fmu.setBoolean,
        "real": fmu.setFloat64 if fmi3 else fmu.setReal,
    }
    for kind in ("int", "bool", "real"):
        if groups[kind]:
            refs, vals = zip(*groups[kind])
            cast = {"int": int, "bool": bool, "real": float}[kind]
            setters[kind](list(refs), [cast(x) for x in vals])


class Log:
    """Collects an FMU's warning and error messages (fmpy's logger callback)."""

    def __init__(self):
        self.messages = []

    def __call__(self, component, instance, status, category, message):
        if status >= 1:
            text = message.decode("utf-8", "replace") if isinstance(message, bytes) else str(message)
            self.messages.append(f"[{STATUS_NAMES[status] if status < 6 else status}] {text}")

    def text(self):
        return " | ".join(self.messages)


def run_fmu(folder, md, values, end_time, interval, stop_at_rest=True, outputs=None):
    """One co-simulation run of an extracted FMU through fmpy's `simulate_fmu`.

    `values` are set on a fresh instance (see `set_values`), then fmpy runs it from 0 to
    `end_time` with communication step `interval`, ending early once `flow_stopped` is true
    when `stop_at_rest`. Returns {"status": "ok"|"error", "message", "time", outputs...,
    "wall_s", "worker"}: a refused value or a failed step is an "error" row with the FMU's
    logged reason, never an exception."""
    from fmpy import simulate_fmu
    from fmpy.simulation import instantiate_fmu

    if outputs is None:
        outputs = [v.name for v in md.modelVariables if v.causality == "output"]
    started = time.perf_counter()
    log = Log()
    row = {"status": "ok", "message": "", "time": None}
    row.update({name: None for name in outputs})
    fmu = None
    try:
        fmu = instantiate_fmu(folder, md, "CoSimulation", debug_logging=True, logger=log)
        set_values(fmu, md, values)

        def step_finished(t, recorder):
            if not (stop_at_rest and "flow_stopped" in outputs):
                return True
            names = [c[0] for c in recorder.cols]
            return not recorder.rows[-1][names.index("flow_stopped")]

        result = simulate_fmu(folder, model_description=md, fmu_instance=fmu, start_values={},
                              stop_time=end_time, output_interval=interval, output=outputs,
                              step_finished=step_finished, validate=False)
        last = result[-1]
        row["time"] = float(last["time"])
        for name in outputs:
            value = last[name]
            row[name] = bool(value) if value.dtype.kind == "b" else value.item()
    except Exception as error:  # the FMU refused a value or a step failed: a failed row
        row["status"] = "error"
        reason = log.text()
        row["message"] = f"{type(error).__name__}: {error}" + (f" -- {reason}" if reason else "")
    finally:
        if fmu is not None:
            try:
                fmu.freeInstance()
            except Exception:
                row["message"] += " (freeInstance failed)"
    row["wall_s"] = time.perf_counter() - started
    row["worker"] = where()
    return row


def lbox_task(archive_name, values, end_time, interval, stop_at_rest):
    """The Dask task of one sweep run: the uploaded archive, extracted once per worker."""
    folder, md = extracted(worker_archive(archive_name))
    return run_fmu(folder, md, values, end_time, interval, stop_at_rest)


# ---- calibration: (tau_y, eta) from a slump-flow test through libscc's C ABI ----------------

RHEOLOGY_FUNCTION = "scc_rheology_from_slump_flow"


class SccRheology(ctypes.Structure):
    _fields_ = [("yield_stress", ctypes.c_double), ("plastic_viscosity", ctypes.c_double)]


def fmu_library(folder, md):
    """The FMU's binary, which is libscc itself, loaded through ctypes."""
    platform = "linux64" if md.fmiVersion == "2.0" else "x86_64-linux"
    path = pathlib.Path(folder) / "binaries" / platform / f"{md.coSimulation.modelIdentifier}.so"
    lib = ctypes.CDLL(str(path))
    lib.scc_last_error.restype = ctypes.c_char_p
    return lib


def has_rheology_fit(lib):
    return hasattr(lib, RHEOLOGY_FUNCTION)


def rheology_from_slump_flow(lib, spread, t500, density):
    """(tau_y Pa, eta Pa s) from `lib`'s fit of one slump-flow test; RuntimeError with the
    library's message when it refuses."""
    if not has_rheology_fit(lib):
        raise RuntimeError(f"the FMU's library has no {RHEOLOGY_FUNCTION}")
    fn = getattr(lib, RHEOLOGY_FUNCTION)
    fn.argtypes = [ctypes.c_double, ctypes.c_double, ctypes.c_double, ctypes.POINTER(SccRheology)]
    fn.restype = ctypes.c_int
    out = SccRheology()
    status = fn(float(spread), float(t500), float(density), ctypes.byref(out))
    if status != 0:
        raise RuntimeError(f"{RHEOLOGY_FUNCTION} returned {status}: {lib.scc_last_error().decode()}")
    return out.yield_stress, out.plastic_viscosity


def fit_mix(folder, md, spread, t500, density):
    """(tau_y, eta) of one mix from its slump flow: spread (m), t500 (s), density (kg/m^3)."""
    started = time.perf_counter()
    row = {"yield_stress": None, "plastic_viscosity": None, "status": "ok", "message": ""}
    try:
        lib = fmu_library(folder, md)
        try:
            row["yield_stress"], row["plastic_viscosity"] = rheology_from_slump_flow(
                lib, spread, t500, density)
        except RuntimeError as refused:
            row["status"], row["message"] = "error", str(refused)
    except Exception as error:
        row["status"] = "error"
        row["message"] = f"{type(error).__name__}: {error}"
    row["wall_s"] = time.perf_counter() - started
    row["worker"] = where()
    return row


def calibrate_task(archive_name, spread, t500, density):
    """The Dask task of one calibration: one mix's fit on the uploaded archive's library."""
    folder, md = extracted(worker_archive(archive_name))
    return fit_mix(folder, md, spread, t500, density)
