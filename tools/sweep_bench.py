"""Sweeps: runs per hour serial against a LocalCluster, and Dask's overhead per task.

    .venv/bin/python tools/sweep_bench.py                 # docs/SWEEPS.md, "Benchmark"
    .venv/bin/python tools/sweep_bench.py --end-time 0.2 --tiny 20

1. The same sweep of L-box runs at the FMU's co-simulation settings (3D, its default 10 mm
   spacing, two bars), serially in a fresh process (`--serial`: one run after another) with
   libscc's rayon pool on one core and on every core (its default), then on a LocalCluster of
   one single-threaded worker per core (RAYON_NUM_THREADS=1, the sweep's default). The rows of
   all three are compared bit for bit. Rates count the runs' own wall time (serial) and the
   sweep's elapsed time without the cluster's start (cluster).
2. Tiny runs (2D, 25 mm, 10 ms simulated) on the same cluster: the time per task the
   cluster adds to the run's own wall time (submission, scheduling, transfer, result).
"""
import argparse
import csv
import os
import pathlib
import subprocess
import sys
import tempfile
import time

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "python"))

from scc_sweep import lbox, runner  # noqa: E402


def rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def timed(argv, client=None):
    started = time.perf_counter()
    code = lbox.main(argv, client=client)
    if code != 0:
        raise SystemExit(f"sweep failed ({code}): {argv}")
    return time.perf_counter() - started


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--end-time", type=float, default=0.3, help="simulated s of each full-resolution run")
    p.add_argument("--tiny", type=int, default=40, help="tiny runs for the overhead")
    p.add_argument("--workers", type=int, default=runner.machine_workers())
    args = p.parse_args(argv)
    tmp = pathlib.Path(tempfile.mkdtemp(prefix="sweep-bench-"))
    full = ["--yield-stress", "20,60", "--viscosity", "9,30", "--end-time", str(args.end_time),
            "--interval", "0.05", "--no-stop-at-rest", "--quiet"]
    tiny = ["--dimension", "2", "--spacing", "0.025", "--yield-stress", f"10:200:{args.tiny}",
            "--end-time", "0.01", "--interval", "0.01", "--quiet"]
    print(f"machine: {os.cpu_count()} cores, load average {os.getloadavg()[0]:.2f} at the start", flush=True)

    serial, serial_rows = {}, {}
    for threads in (1, os.cpu_count()):
        out = tmp / f"serial-{threads}"
        env = dict(os.environ, RAYON_NUM_THREADS=str(threads), PYTHONPATH=str(ROOT / "python"))
        subprocess.run([sys.executable, "-m", "scc_sweep", "lbox", *full, "--serial", "--out", str(out)],
                       env=env, check=True, cwd=ROOT)
        serial_rows[threads] = rows(out / "results.csv")
        serial[threads] = sum(float(r["wall_s"]) for r in serial_rows[threads])
    started = time.perf_counter()
    client = runner.open_client(workers=args.workers, quiet=True, threads_per_run=1)
    startup = time.perf_counter() - started
    try:
        cluster = timed(full + ["--out", str(tmp / "cluster")], client)
        tiny_serial = timed(tiny + ["--serial", "--out", str(tmp / "tiny-serial")])
        tiny_cluster = timed(tiny + ["--out", str(tmp / "tiny-cluster")], client)
    finally:
        runner.close(client)
    cluster_rows = {r["key"]: r for r in rows(tmp / "cluster" / "results.csv")}
    same = all(all(r[c] == cluster_rows[r["key"]][c] for c in r if c not in ("wall_s", "worker", "finished_utc"))
               for runs in serial_rows.values() for r in runs)
    n = len(cluster_rows)
    run_wall = serial[1] / n
    tiny_rows = rows(tmp / "tiny-cluster" / "results.csv")
    tiny_wall = sum(float(r["wall_s"]) for r in tiny_rows) / len(tiny_rows)
    overhead = tiny_cluster * args.workers / len(tiny_rows) - tiny_wall
    print(f"full runs: {n} x {args.end_time:g} s simulated, 3D, default spacing; one run on one core {run_wall:.1f} s")
    print("| | wall, s | runs/h | against serial on 1 core |\n|---|---:|---:|---:|")
    for threads, wall in serial.items():
        print(f"| serial, rayon on {threads} core{'s' if threads > 1 else ''} | {wall:.1f} | {n / wall * 3600:.0f} | "
              f"{serial[1] / wall:.2f} |")
    print(f"| LocalCluster, {args.workers} workers x 1 core | {cluster:.1f} | {n / cluster * 3600:.0f} | "
          f"{serial[1] / cluster:.2f} |")
    print(f"rows bit for bit equal (serial 1 core, serial all cores, cluster): {same}")
    print(f"cluster start (LocalCluster + client): {startup:.1f} s; archive upload is in the cluster wall")
    print(f"tiny runs: {len(tiny_rows)}, mean run wall {1e3 * tiny_wall:.1f} ms; serial {tiny_serial:.2f} s, "
          f"cluster {tiny_cluster:.2f} s; overhead per task {1e3 * overhead:.1f} ms "
          f"({100 * overhead / run_wall:.2f} % of a full run's wall)")
    print(f"load average {os.getloadavg()[0]:.2f} at the end")
    return 0 if same else 1


if __name__ == "__main__":
    sys.exit(main())
