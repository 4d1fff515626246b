#!/usr/bin/env python3
"""Our engine against SPlisHSPlasH's DFSPH on DFSPH's own dam break, back to back on one
machine (issue 24; docs/BENCHMARKS.md, "Side by side with DFSPH").

    python3 tools/dfsph_side_by_side.py --peer PEER_DIR [--scc target/release/scc]
                                        [--spacing 25mm] [--end-time 1s] [--order ours-first|dfsph-first]
                                        [--out docs/benchmarks/dfsph.json] [--speeds]
                                        [--dfsph-viscosity NU]
                                        [-- extra scc sph dam-break flags]

Runs, one after the other (never at once: OpenMP's threads and ours would share the cores):
1. DFSPH: the peer's `run.sh` on a copy of its 25 mm scene with VTK export at 10 frames per
   second added (one frame of 59k points per 0.1 s; its cost is in DFSPH's wall time), which
   gives its particles at 0.3 s and at the end;
2. ours: `scc sph dam-break --json` to the end time, and to 0.3 s for the front there.

Both fronts use one rule on the particles alone: the x beyond which 0.1 % of the fluid lies,
measured from the end wall (DFSPH's box spans x = -2..2 m, so its x is shifted by 2 m).
Prints a markdown table: wall s per simulated s, steps, the ratio, both fronts, peak memory.

`--dfsph-viscosity NU` sets the kinematic viscosity of DFSPH's fluid (m^2/s; its scene file
has 0.01, 10^4 times water's, where ours defaults to water): 1e-6 runs water against water.
`-- --viscosity 10 --free-slip` runs ours with the scene file's fluid and walls instead.

`--speeds` also compares the speeds that set the CFL step: DFSPH's frames every 0.05 s
(from its exported velocities; the export's cost is in its wall time) against
`scc ... --speeds 50ms`, as the fastest particle, its place, and the 99.9th and 99th
percentiles of the fluid's speed (the corner jet, docs/BENCHMARKS.md).
"""
import argparse
import json
import os
import re
import shutil
import struct
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
FPS = 10
G = 9.81
SPEED_FPS = 20


def tail_front(xs):
    """The x beyond which 0.1 % of the particles lie (the rule of `scc sph dam-break`)."""
    xs = sorted(xs, reverse=True)
    return xs[min(len(xs) // 1000, len(xs) - 1)]


def vtk_vectors(path, header):
    """The 3-vectors after `header` (a regex whose group 1 is the count) in a SPlisHSPlasH
    legacy binary VTK file (big-endian float32)."""
    with open(path, "rb") as f:
        data = f.read()
    m = re.search(header, data)
    if not m:
        raise ValueError(f"{path}: no block {header!r}")
    n = int(m.group(1))
    raw = data[m.end():m.end() + 12 * n]
    values = struct.unpack(f">{3 * n}f", raw)
    return [values[3 * i:3 * i + 3] for i in range(n)]


def vtk_points(path):
    return vtk_vectors(path, rb"POINTS (\d+) float\n")


def speed_sample(points, velocities):
    """The fastest particle (its place in our axes: x from the end wall, y across, z up), and
    the speeds exceeded by 0.1 % and 1 % of the particles, as `scc --speeds` ranks them."""
    order = sorted(((vx * vx + vy * vy + vz * vz) ** 0.5, i)
                   for i, (vx, vy, vz) in enumerate(velocities))[::-1]
    rank = lambda f: order[min(int(len(order) * f), len(order) - 1)][0]
    x, y, z = points[order[0][1]]
    # Mean |v|^2 / 2 + g y over the particles, y above the floor (DFSPH's box spans y 0..3).
    energy = sum(0.5 * s * s for s, _ in order) / len(order) + G * sum(
        p[1] for p in points) / len(points)
    # DFSPH's box spans x -2..2, z -0.75..0.75 across, y up.
    return {"max": order[0][0], "fastest_at": [x + 2.0, z + 0.75, y], "p999": rank(1e-3),
            "p99": rank(1e-2), "energy": energy}


def run_dfsph(peer, spacing, end_time, threads, speeds=False, viscosity=None):
    work = tempfile.mkdtemp(prefix="dfsph-side-")
    copy = os.path.join(work, "peer")
    shutil.copytree(peer, copy)
    scenes = os.path.join(copy, "data", "Scenes")
    radius = {0.025: "r0125", 0.05: "r025"}.get(round(spacing, 6))
    if radius is None:
        raise SystemExit(f"the peer has scenes at 25 mm and 50 mm only, not {spacing} m")
    with open(os.path.join(scenes, f"DamBreak_DFSPH_{radius}.json")) as f:
        scene = json.load(f)
    c = scene["Configuration"]
    c["enableVTKExport"] = True
    fps = SPEED_FPS if speeds else FPS
    c["dataExportFPS"] = fps
    c["particleAttributes"] = "velocity"
    c["stopAt"] = end_time
    if viscosity is not None:
        scene["Materials"][0]["Standard viscosity"]["viscosity"] = viscosity
    summary_viscosity = scene["Materials"][0]["Standard viscosity"]["viscosity"]
    scene_path = os.path.join(scenes, "side_by_side.json")
    with open(scene_path, "w") as f:
        json.dump(scene, f, indent=1)
    out = os.path.join(work, "out")
    env = dict(os.environ, SPLISH_OUT=out, OMP_NUM_THREADS=str(threads))
    line = subprocess.run([os.path.join(copy, "run.sh"), scene_path], env=env, check=True,
                          capture_output=True, text=True).stdout.strip().splitlines()[-1]
    summary = {k: float(v) for k, v in (kv.split("=") for kv in line.split())}
    fronts = {}
    for t in (0.3, end_time):
        frame = os.path.join(out, "vtk", f"ParticleData_Fluid_{round(t * fps) + 1}.vtk")
        if os.path.exists(frame):
            fronts[t] = tail_front([p[0] + 2.0 for p in vtk_points(frame)])
    samples = []
    for k in range(1, round(end_time * fps) + 1) if speeds else ():
        frame = os.path.join(out, "vtk", f"ParticleData_Fluid_{k + 1}.vtk")
        if os.path.exists(frame):
            velocities = vtk_vectors(frame, rb"velocity 3 (\d+) float\n")
            samples.append({"time": k / fps, **speed_sample(vtk_points(frame), velocities)})
    summary["speeds"] = samples
    summary["viscosity"] = summary_viscosity
    shutil.rmtree(work, ignore_errors=True)
    return summary, fronts


def run_ours(scc, spacing, end_time, threads, extra, speeds=False):
    def one(t, more=()):
        cmd = [scc, "sph", "dam-break", "--spacing", f"{spacing}m", "--end-time", f"{t}s",
               "--threads", str(threads), "--json", *more, *extra]
        return json.loads(subprocess.run(cmd, check=True, capture_output=True, text=True).stdout)
    full = one(end_time, ["--speeds", f"{1000 / SPEED_FPS:g}ms"] if speeds else [])
    early = one(0.3) if end_time > 0.3 else full
    return full, {0.3: early["front_tail"], end_time: full["front_tail"]}


def print_speeds(theirs, ours):
    """Both codes' speed samples side by side, matched by time (ours are taken after the
    first step that reaches the time, so they lie up to one step later)."""
    print()
    print("| t (s) | DFSPH fastest (m/s) | at x, y, z (m) | 99.9th / 99th pct | ours fastest | "
          "at x, y, z | 99.9th / 99th pct | our steps | fastest, ours / DFSPH | "
          "energy (J/kg), DFSPH / ours |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    where = lambda s: ", ".join(f"{c:.2f}" for c in s["fastest_at"])
    for d in theirs:
        o = min(ours, key=lambda s: abs(s["time"] - d["time"]), default=None)
        if o is None or abs(o["time"] - d["time"]) > 0.01:
            continue
        print(f"| {d['time']:.2f} | {d['max']:.2f} | {where(d)} | {d['p999']:.2f} / {d['p99']:.2f} "
              f"| {o['max']:.2f} | {where(o)} | {o['p999']:.2f} / {o['p99']:.2f} | {o['steps']} "
              f"| {o['max'] / max(d['max'], 1e-9):.2f} | {d['energy']:.3f} / {o['energy']:.3f} |")


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--scc", default=os.path.join(ROOT, "target", "release", "scc"))
    p.add_argument("--peer", required=True,
                   help="the folder of the SPlisHSPlasH build with its run.sh (the peers folder "
                        "beside the checkout; docs/BENCHMARKS.md)")
    p.add_argument("--spacing", type=float, default=0.025, help="m")
    p.add_argument("--end-time", type=float, default=1.0, help="s")
    p.add_argument("--threads", type=int, default=2)
    p.add_argument("--order", choices=["ours-first", "dfsph-first"], default="dfsph-first")
    p.add_argument("--out", help="write the measured numbers as JSON here")
    p.add_argument("--dfsph-viscosity", type=float,
                   help="kinematic viscosity of DFSPH's fluid, m^2/s (default: its scene file's, 0.01)")
    p.add_argument("--speeds", action="store_true",
                   help="also tabulate both codes' fluid speeds every 0.05 s")
    p.add_argument("extra", nargs="*", help="more `scc sph dam-break` flags (after --)")
    a = p.parse_args()
    if not os.path.exists(os.path.join(a.peer, "run.sh")):
        sys.exit(f"no peer build at {a.peer}: no run.sh there")
    runs = {}
    for who in (["dfsph", "ours"] if a.order == "dfsph-first" else ["ours", "dfsph"]):
        print(f"# running {who} ...", file=sys.stderr, flush=True)
        if who == "dfsph":
            runs[who] = run_dfsph(a.peer, a.spacing, a.end_time, a.threads, a.speeds,
                                  a.dfsph_viscosity)
        else:
            runs[who] = run_ours(a.scc, a.spacing, a.end_time, a.threads, a.extra, a.speeds)
    (dfsph, dfsph_fronts), (ours, our_fronts) = runs["dfsph"], runs["ours"]
    n = ours["fluid_particles"]
    ratio = dfsph["wall_per_sim_s"] / ours["wall_per_sim_s"]
    rows = [
        ("fluid particles", f"{n}", f"{int(dfsph['particles'])}", ""),
        ("steps", f"{ours['steps']}", f"{int(dfsph['steps'])}",
         f"{ours['steps'] / dfsph['steps']:.2f}"),
        ("wall s per simulated s", f"{ours['wall_per_sim_s']:.1f}",
         f"{dfsph['wall_per_sim_s']:.1f}", f"**{ratio:.2f}x** (ours faster above 1)"),
        ("fluid particle-steps/s", f"{ours['particle_steps_per_s']:.3e}",
         f"{dfsph['particles'] * dfsph['steps'] / dfsph['wall_s']:.3e}", ""),
    ]
    for t in sorted(set(our_fronts) | set(dfsph_fronts)):
        o, d = our_fronts.get(t), dfsph_fronts.get(t)
        rows.append((f"front at {t:g} s (m)", f"{o:.4f}" if o else "-", f"{d:.4f}" if d else "-",
                     f"{o - d:+.4f} m" if o and d else ""))
    rows.append(("peak memory per fluid particle (B, whole process)",
                 f"{ours['peak_rss_bytes_per_particle']:.0f}",
                 f"{dfsph['peak_rss_mb'] * 2**20 / dfsph['particles']:.0f}", ""))
    rows.append(("our engine's arrays per fluid particle (B)",
                 f"{ours['engine_bytes_per_particle']:.0f}", "-", ""))
    print(f"settings (ours): viscosity {ours['viscosity']:g} Pa s, "
          f"{'free-slip' if ours['free_slip'] else 'no-slip'} walls, h/r0 {ours['smoothing_ratio']}, "
          f"CFL {ours['cfl']}, max dt {ours['max_dt']} s, pressure tolerance "
          f"{ours['pressure_tolerance']:g}, {ours['threads']} threads; order {a.order}; DFSPH's "
          f"kinematic viscosity {dfsph['viscosity']:g} m^2/s")
    print("| quantity | ours | DFSPH | ours / DFSPH |")
    print("|---|---|---|---|")
    for r in rows:
        print("| " + " | ".join(r) + " |")
    s = ours["shares"]
    print(f"our stage shares: neighbours {s['neighbours']:.0f} %, pressure {s['pressure']:.0f} %, "
          f"viscosity {s['viscosity']:.0f} %, other {s['other'] + s['time_step']:.0f} %; "
          f"{ours['pressure_iterations_per_step']:.1f} pressure CG iterations a step")
    if a.speeds:
        print_speeds(dfsph["speeds"], ours.get("speeds", []))
    if a.out:
        with open(a.out, "w") as f:
            json.dump({"ours": ours, "ours_fronts": our_fronts, "dfsph": dfsph,
                       "dfsph_fronts": dfsph_fronts, "ratio": ratio, "order": a.order}, f,
                      indent=1)


if __name__ == "__main__":
    main()
