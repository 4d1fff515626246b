"""`python -m scc_sweep calibrate`: (tau_y, eta) of mixes from their slump-flow tests, one Dask
task a mix, into DIR/fits.csv (resumable like a sweep).

Each task calls libscc's `scc_rheology_from_slump_flow(spread, t500, density, &out)` through
ctypes on the FMU archive's binary (which is libscc itself), sent to the workers as the
sweeps send it. A mix the fit refuses is a failed row with libscc's message.
"""
import argparse
import sys
import time

from . import mixes as mixes_mod
from . import runner, spec, worker
from .archive import DEFAULT_FMU, Archive
from .progress import Progress, duration
from .results import ResultsFile

COLUMNS = ["key", "status", "mix", "spread", "t500", "density", "yield_stress", "plastic_viscosity", "wall_s",
           "worker", "fmu_version", "fmu_sha256", "finished_utc", "message"]


def mix_tests(path, only=None):
    """(mix, spread m, t500 s, density kg/m^3) of each mix of a CSV with the columns of
    data/lbox_c_mixes.csv (mix, slump_spread_mm, t500_s, density_kg_m3)."""
    table = mixes_mod.read_mixes(path)
    names = mixes_mod.select(only, table) if only else list(table)
    out = []
    for name in names:
        row = table[name]
        try:
            values = (float(row["slump_spread_mm"]) * 1e-3, float(row["t500_s"]), float(row["density_kg_m3"]))
        except (KeyError, TypeError, ValueError) as error:
            raise spec.SpecError(f"{path}, mix {name}: needs slump_spread_mm, t500_s and density_kg_m3 ({error})")
        out.append((name,) + values)
    return out


def build_parser():
    p = argparse.ArgumentParser(prog="python -m scc_sweep calibrate", description=__doc__.splitlines()[0])
    p.add_argument("--mixes", default=str(mixes_mod.MIXES_CSV), help="mixes CSV (default %(default)s)")
    p.add_argument("--only", help="these mixes of the file (30C,60C)")
    p.add_argument("--fmu", default=str(DEFAULT_FMU), help="the FMU archive whose libscc fits")
    p.add_argument("--out", required=True, help="folder of fits.csv")
    p.add_argument("--scheduler", help="a running Dask scheduler, tcp://HOST:8786 (default: a LocalCluster)")
    p.add_argument("--workers", type=int, help="LocalCluster workers (default: the cores / --threads-per-run)")
    p.add_argument("--threads-per-run", type=int, default=1,
                   help="cores one run of a LocalCluster worker uses (RAYON_NUM_THREADS; default 1)")
    p.add_argument("--serial", action="store_true", help="no Dask: fit in this process")
    p.add_argument("--retry-failed", action="store_true")
    p.add_argument("--quiet", action="store_true")
    return p


def main(argv, client=None):
    args = build_parser().parse_args(argv)
    try:
        archive = Archive(args.fmu)
        if not worker.has_rheology_fit(archive.library()):
            raise spec.SpecError(
                f"the FMU's library ({archive.version}, {archive.path}) has no {worker.RHEOLOGY_FUNCTION}: "
                "it is a libscc from before the slump-flow fit; rebuild the FMU from a libscc that "
                "exports it (make fmu)")
        tests = mix_tests(args.mixes, args.only)
        results = ResultsFile(f"{args.out}/fits.csv", COLUMNS)
    except (spec.SpecError, ValueError) as error:
        print(f"error: {error}", file=sys.stderr)
        return 2
    done = results.done(args.retry_failed)
    jobs = []
    for mix, spread, t500, density in tests:
        inputs = {"mix": mix, "spread": spread, "t500": t500, "density": density}
        key = spec.run_key(inputs, {"fit": worker.RHEOLOGY_FUNCTION})
        if key not in done:
            jobs.append(runner.Job(key, mix, inputs, worker.calibrate_task,
                                   (archive.upload_name, spread, t500, density)))
    print(f"calibrate: {len(tests)} mixes, {len(tests) - len(jobs)} already in {results.path}, "
          f"{len(jobs)} to fit; {archive.version}", flush=True)
    if not jobs:
        return 0
    progress = Progress(len(tests), len(tests) - len(jobs), quiet=args.quiet, unit="fits")
    own = client is None and not args.serial
    started = time.monotonic()
    try:
        if own:
            client = runner.open_client(args.scheduler, args.workers, args.quiet, args.threads_per_run)
        if client is not None:
            runner.send_archive(client, archive, remote=bool(args.scheduler))
        lost = runner.execute(jobs, results, progress, archive, client)
    except (runner.Interrupted, KeyboardInterrupt):
        print(f"\nstopped; run the same command again to go on ({results.path})", file=sys.stderr)
        return 130
    finally:
        if own and client is not None:
            runner.close(client)
    print(f"done: {progress.done} fits in {duration(time.monotonic() - started)} ({progress.failed} failed, "
          f"{len(lost)} lost) -> {results.path}")
    for job, why in lost:
        print(f"lost: {job.label}: {why}", file=sys.stderr)
    return 1 if lost else 0
