"""Runs jobs as Dask tasks (or in this process) and appends each result as it arrives.

Dask does the scheduling: a `LocalCluster` sized to the machine, or the cluster whose
scheduler address is given. The FMU archive is sent to every worker, present and future, as
`distributed`'s `UploadFile` plugin; to a remote cluster the package itself goes the same way
(a zip), so its workers need only the pinned requirements. A worker that dies takes its
running task with it and the scheduler runs it again elsewhere (up to
`distributed.scheduler.allowed-failures` times); a run's row is written only once, when its
result reaches this client.
"""
import dataclasses
import datetime
import importlib.util
import logging
import os
import pathlib
import tempfile
import zipfile


@dataclasses.dataclass
class Job:
    """One task: its row key, a label for progress lines, the inputs its row records, and
    the worker function with its arguments."""

    key: str
    label: str
    inputs: dict
    fn: object
    args: tuple


class Interrupted(Exception):
    """The sweep was stopped (Ctrl-C); what finished is in the results file."""


def machine_workers():
    """The cores this process may use: the size of the default LocalCluster."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:
        return os.cpu_count() or 1


def open_client(scheduler=None, workers=None, quiet=False, threads_per_run=1):
    """A Dask client on the given scheduler, or on a new LocalCluster of `workers` processes
    of one Dask thread each (the machine's cores / `threads_per_run` by default). libscc's SPH
    runs on a rayon thread pool of every core unless told otherwise, so the LocalCluster's
    workers get RAYON_NUM_THREADS = `threads_per_run`: the cores go to parallel runs instead of
    being oversubscribed. Prints the dashboard's address when there is one (Dask serves it
    when bokeh is installed)."""
    from distributed import Client, LocalCluster

    has_bokeh = importlib.util.find_spec("bokeh") is not None
    if scheduler:
        client = Client(scheduler, timeout="30s")
    else:
        threads_per_run = max(1, int(threads_per_run))
        cluster = LocalCluster(n_workers=workers or max(1, machine_workers() // threads_per_run),
                               threads_per_worker=1, processes=True,
                               dashboard_address=":8787" if has_bokeh else None,
                               silence_logs=logging.ERROR, env={"RAYON_NUM_THREADS": str(threads_per_run)})
        client = Client(cluster)
    if not quiet:
        n = len(client.scheduler_info(n_workers=-1)["workers"])
        where = scheduler or f"LocalCluster of {n} workers x 1 thread"
        dashboard = dashboard_link(client) if (scheduler or has_bokeh) else None
        print(f"dask: {where}, {n} workers now; dashboard: "
              + (dashboard or "none (install bokeh for Dask's dashboard)"), flush=True)
    return client


def close(client):
    """Closes a client and the LocalCluster it started, if any."""
    cluster = client.cluster
    client.close()
    if cluster is not None:
        cluster.close()


def dashboard_link(client):
    services = client.scheduler_info(n_workers=0).get("services", {})
    return client.dashboard_link if "dashboard" in services else None


def send_archive(client, archive, remote):
    """The FMU archive (and, to a remote cluster, this package) to every worker."""
    from distributed.diagnostics.plugin import UploadFile

    with tempfile.TemporaryDirectory() as tmp:
        if remote:
            package = pathlib.Path(tmp) / "scc_sweep.zip"
            with zipfile.ZipFile(package, "w") as z:
                here = pathlib.Path(__file__).parent
                for path in sorted(here.glob("*.py")):
                    z.write(path, f"scc_sweep/{path.name}")
            client.register_plugin(UploadFile(str(package), load=True), name="scc-sweep-package")
        copy = pathlib.Path(tmp) / archive.upload_name
        copy.write_bytes(archive.path.read_bytes())
        client.register_plugin(UploadFile(str(copy), load=False), name=f"scc-sweep-{archive.upload_name}")


def utc_now():
    return datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ")


def execute(jobs, results, progress, archive, client=None, common=None, serial_archive_path=None):
    """Runs `jobs`, appending each finished row to `results` at once. Returns the jobs whose
    task was lost (not run to a result: a cancelled task, or one whose workers kept dying);
    they have no row and the next start runs them.

    With `client` None the jobs run one after another in this process (the serial baseline)."""
    common = dict(common or {})
    common.update(fmu_version=archive.version, fmu_sha256=archive.sha256)

    def record(job, result):
        row = {"key": job.key, **job.inputs, **common, **result, "finished_utc": utc_now()}
        results.append(row)
        progress.update(row, job.label)

    lost = []
    if client is None:
        try:
            for job in jobs:
                args = (str(serial_archive_path or archive.path),) + tuple(job.args[1:])
                record(job, job.fn(*args))
        except KeyboardInterrupt:
            raise Interrupted() from None
        return lost

    from distributed import as_completed

    futures = {}
    try:
        for job in jobs:
            futures[client.submit(job.fn, *job.args, key=f"scc-sweep-{job.key}", pure=False)] = job
        for future in as_completed(futures):
            job = futures[future]
            try:
                result = future.result()
            except Exception as error:  # KilledWorker, CancelledError: no row, run next time
                lost.append((job, f"{type(error).__name__}: {error}"))
                continue
            record(job, result)
            future.release()
    except KeyboardInterrupt:
        client.cancel(list(futures))
        raise Interrupted() from None
    return lost
