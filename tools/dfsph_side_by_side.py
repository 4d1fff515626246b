#!/usr/bin/env python3
"""Our engine against SPlisHSPlasH's DFSPH on DFSPH's own dam break, back to back on one
machine (issue 24; docs/BENCHMARKS.md, "Side by side with DFSPH").

    python3 tools/dfsph_side_by_side.py --peer PEER_DIR [--scc target/release/scc]
                                        [--spacing 25mm] [--end-time 1s] [--order ours-first|dfsph-first]
                                        [--out docs/benchmarks/dfsph.json] [-- extra scc sph dam-break flags]

Runs, one after the other (never at once: OpenMP's threads and ours would share the cores):
1. DFSPH: the peer's `run.sh` on a copy of its 25 mm scene with VTK export at 10 frames per
   second added (one frame of 59k points per 0.1 s; its cost is in DFSPH's wall time), which
   gives its particles at 0.3 s and at the end;
2. ours: `scc sph dam-break --json` to the end time, and to 0.3 s for the front there.

Both fronts use one rule on the particles alone: the x beyond which 0.1 % of the fluid lies,
measured from the end wall (DFSPH's box spans x = -2..2 m, so its x is shifted by 2 m).
Prints a markdown table: wall s per simulated s, steps, the ratio, both fronts, peak memory.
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


def tail_front(xs):
    """The x beyond which 0.1 % of the particles lie (the rule of `scc sph dam-break`)."""
    xs = sorted(xs, reverse=True)
    return xs[min(len(xs) // 1000, len(xs) - 1)]


def vtk_points(path):
    """Points of a SPlisHSPlasH legacy binary VTK file (big-endian float32)."""
    with open(path, "rb") as f:
        data = f.read()
    m = re.search(rb"POINTS (\d+) float\n", data)
    if not m:
        raise ValueError(f"{path}: no POINTS block")
    n = int(m.group(1))
    raw = data[m.end():m.end() + 12 * n]
    values = struct.unpack(f">{3 * n}f", raw)
    return [values[3 * i:3 * i + 3] for i in range(n)]


def run_dfsph(peer, spacing, end_time, threads):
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
    c["dataExportFPS"] = FPS
    c["particleAttributes"] = "velocity"
    c["stopAt"] = end_time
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
        frame = os.path.join(out, "vtk", f"ParticleData_Fluid_{round(t * FPS) + 1}.vtk")
        if os.path.exists(frame):
            fronts[t] = tail_front([p[0] + 2.0 for p in vtk_points(frame)])
    shutil.rmtree(work, ignore_errors=True)
    return summary, fronts


def run_ours(scc, spacing, end_time, threads, extra):
    def one(t):
        cmd = [scc, "sph", "dam-break", "--spacing", f"{spacing}m", "--end-time", f"{t}s",
               "--threads", str(threads), "--json", *extra]
        return json.loads(subprocess.run(cmd, check=True, capture_output=True, text=True).stdout)
    full = one(end_time)
    early = one(0.3) if end_time > 0.3 else full
    return full, {0.3: early["front_tail"], end_time: full["front_tail"]}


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
    p.add_argument("extra", nargs="*", help="more `scc sph dam-break` flags (after --)")
    a = p.parse_args()
    if not os.path.exists(os.path.join(a.peer, "run.sh")):
        sys.exit(f"no peer build at {a.peer}: no run.sh there")
    runs = {}
    for who in (["dfsph", "ours"] if a.order == "dfsph-first" else ["ours", "dfsph"]):
        print(f"# running {who} ...", file=sys.stderr, flush=True)
        if who == "dfsph":
            runs[who] = run_dfsph(a.peer, a.spacing, a.end_time, a.threads)
        else:
            runs[who] = run_ours(a.scc, a.spacing, a.end_time, a.threads, a.extra)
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
    print(f"settings (ours): h/r0 {ours['smoothing_ratio']}, CFL {ours['cfl']}, max dt "
          f"{ours['max_dt']} s, pressure tolerance {ours['pressure_tolerance']:g}, "
          f"{ours['threads']} threads; order {a.order}")
    print("| quantity | ours | DFSPH | ours / DFSPH |")
    print("|---|---|---|---|")
    for r in rows:
        print("| " + " | ".join(r) + " |")
    s = ours["shares"]
    print(f"our stage shares: neighbours {s['neighbours']:.0f} %, pressure {s['pressure']:.0f} %, "
          f"viscosity {s['viscosity']:.0f} %, other {s['other'] + s['time_step']:.0f} %; "
          f"{ours['pressure_iterations_per_step']:.1f} pressure CG iterations a step")
    if a.out:
        with open(a.out, "w") as f:
            json.dump({"ours": ours, "ours_fronts": our_fronts, "dfsph": dfsph,
                       "dfsph_fronts": dfsph_fronts, "ratio": ratio, "order": a.order}, f,
                      indent=1)


if __name__ == "__main__":
    main()
