"""`python -m scc_sweep lbox`: a sweep of L-box runs over any of the FMU's inputs and
parameters, resumable, into DIR/results.csv."""
import argparse
import json
import pathlib
import sys
import time

from . import mixes as mixes_mod
from . import runner, spec, worker
from .archive import DEFAULT_FMU, Archive, preflight
from .progress import Progress, duration
from .results import ResultsFile


def build_parser(md):
    p = argparse.ArgumentParser(
        prog="python -m scc_sweep lbox",
        description="Runs the L-box FMU over a grid of inputs and parameters as Dask tasks. "
                    "Values: start:stop:count (both ends included), start:stop:count:log, "
                    "a list v1,v2,... or one value.")
    p.add_argument("--fmu", default=str(DEFAULT_FMU), help="the FMU archive (default %(default)s)")
    p.add_argument("--out", required=True, help="folder of results.csv (and sweep.json)")
    group = p.add_argument_group("the FMU's inputs and parameters (unset: the FMU's start value)")
    aliases = {v: k for k, v in spec.ALIASES.items()}
    for name, v in spec.settable(md).items():
        flags = [f"--{name.replace('_', '-')}"] + ([f"--{aliases[name]}"] if name in aliases else [])
        group.add_argument(*flags, dest=f"var_{name}", metavar="VALUES",
                           help=f"{v.description or name} [{v.unit or '-'}], start {v.start}")
    p.add_argument("--set", action="append", default=[], metavar="NAME=VALUES",
                   help="any input or parameter by its FMU name")
    p.add_argument("--mix", help="built-in mixes (30C,60C or all): each sets yield_stress, "
                                 "plastic_viscosity and density")
    p.add_argument("--mix-yield", choices=mixes_mod.YIELD_SOURCES, default="fit",
                   help="a mix's rheology: fitted to its slump test (default), tau_y from its spread with Table 7.1's eta, or Table 7.1")
    p.add_argument("--mixes-file", default=str(mixes_mod.MIXES_CSV), help=argparse.SUPPRESS)
    p.add_argument("--end-time", type=float, help="simulated seconds (default: the FMU's stop time)")
    p.add_argument("--interval", type=float, help="communication step, s (default: the FMU's step)")
    p.add_argument("--no-stop-at-rest", action="store_true", help="run to the end time even at rest")
    p.add_argument("--scheduler", help="a running Dask scheduler, tcp://HOST:8786 (default: a LocalCluster)")
    p.add_argument("--workers", type=int, help="LocalCluster workers (default: the cores / --threads-per-run)")
    p.add_argument("--threads-per-run", type=int, default=1,
                   help="cores one run of a LocalCluster worker uses (RAYON_NUM_THREADS; default 1)")
    p.add_argument("--serial", action="store_true", help="no Dask: run in this process, one after another")
    p.add_argument("--retry-failed", action="store_true", help="run again the runs recorded as failed")
    p.add_argument("--max-runs", type=int, default=spec.DEFAULT_MAX_RUNS, help="refuse larger sweeps")
    p.add_argument("--dry-run", action="store_true", help="check and list the runs, run nothing")
    p.add_argument("--quiet", action="store_true")
    return p


def make_sweep(args, archive):
    md = archive.md
    axes = {}
    for name in spec.settable(md):
        text = getattr(args, f"var_{name}")
        if text is not None:
            axes[name] = text
    for item in args.set:
        if "=" not in item:
            raise spec.SpecError(f"--set {item!r}: give NAME=VALUES")
        name, text = item.split("=", 1)
        name = spec.resolve_name(md, name)
        if name in axes:
            raise spec.SpecError(f"{name} is given twice")
        axes[name] = text
    variables = spec.settable(md)
    axes = {n: spec.parse_values(t, spec.variable_kind(variables[n]), n) for n, t in axes.items()}
    table = {}
    if args.mix:
        rows = mixes_mod.read_mixes(args.mixes_file)
        names = mixes_mod.select(args.mix, rows)
        lib = archive.library()
        table = {n: mixes_mod.mix_values(lib, rows[n], args.mix_yield) for n in names}
        axes = {"mix": names, **axes}
    sweep = spec.Sweep(md, axes, table, args.end_time, args.interval, not args.no_stop_at_rest)
    if len(sweep) > args.max_runs:
        raise spec.SpecError(f"{len(sweep)} runs is more than --max-runs {args.max_runs}")
    return sweep


def columns(md):
    return (["key", "status", "mix"] + list(spec.settable(md)) + ["end_time", "interval", "stop_at_rest", "time"]
            + spec.outputs(md) + ["wall_s", "worker", "fmu_version", "fmu_sha256", "finished_utc", "message"])


def jobs(sweep, archive, done):
    out = []
    for key, mix, values in sweep.runs():
        if key in done:
            continue
        swept = [n for n in sweep.swept() if n != "mix"]
        label = " ".join(([mix] if mix else []) + [f"{n}={values[n]:g}" if isinstance(values[n], float)
                                                   else f"{n}={values[n]}" for n in swept])
        out.append(runner.Job(key, label, {"mix": mix or "", **values, **sweep.settings()}, worker.lbox_task,
                              (archive.upload_name, values, sweep.end_time, sweep.interval, sweep.stop_at_rest)))
    return out


def main(argv, client=None):
    """The command; `client` runs it on an existing Dask client (kept open) instead."""
    pre = argparse.ArgumentParser(add_help=False)
    pre.add_argument("--fmu", default=str(DEFAULT_FMU))
    known, _ = pre.parse_known_args(argv)
    try:
        archive = Archive(known.fmu)
    except spec.SpecError as error:
        print(f"error: {error}", file=sys.stderr)
        return 2
    parser = build_parser(archive.md)
    args = parser.parse_args(argv)
    try:
        sweep = make_sweep(args, archive)
        preflight(archive, sweep)
        out = pathlib.Path(args.out)
        results = ResultsFile(out / "results.csv", columns(archive.md), create=not args.dry_run)
    except (spec.SpecError, ValueError) as error:
        print(f"error: {error}", file=sys.stderr)
        return 2
    todo = jobs(sweep, archive, results.done(args.retry_failed))
    total = len(sweep)
    shape = " x ".join(f"{len(sweep.axes[n])} {n}" for n in sweep.swept()) or "one point"
    print(f"sweep: {total} runs ({shape}), "
          f"{total - len(todo)} already in {results.path}, {len(todo)} to run; {archive.version}, "
          f"{sweep.end_time:g} s simulated, step {sweep.interval:g} s", flush=True)
    if args.dry_run or not todo:
        return 0
    (out / "sweep.json").write_text(json.dumps({
        "command": "python -m scc_sweep lbox " + " ".join(argv), "axes": sweep.axes,
        "settings": sweep.settings(), "fmu": archive.version, "fmu_sha256": archive.sha256}, indent=1))
    return run(todo, results, archive, total, args, client)


def run(todo, results, archive, total, args, client=None):
    progress = Progress(total, total - len(todo), quiet=args.quiet)
    own = client is None and not args.serial
    started = time.monotonic()
    try:
        if own:
            client = runner.open_client(args.scheduler, args.workers, args.quiet, args.threads_per_run)
        if client is not None:
            runner.send_archive(client, archive, remote=bool(args.scheduler))
        lost = runner.execute(todo, results, progress, archive, client)
    except (runner.Interrupted, KeyboardInterrupt):
        print(f"\nstopped: {progress.done} runs finished in this start, {total - progress.already - progress.done} "
              f"left; run the same command again to go on ({results.path})", file=sys.stderr)
        return 130
    finally:
        if own and client is not None:
            runner.close(client)
    print(f"done: {progress.done} runs in {duration(time.monotonic() - started)} "
          f"({progress.failed} failed, {len(lost)} lost) -> {results.path}", flush=True)
    for job, why in lost:
        print(f"lost: {job.label}: {why}", file=sys.stderr)
    if lost:
        print("run the same command again to run the lost ones", file=sys.stderr)
    return 1 if lost else 0
