#!/usr/bin/env python3
"""The L-box speed case of issue 24 side by side: two `scc` binaries (before, after) run
alternately on the same machine, the shortest wall time of each kept, with the outputs.

    python3 tools/lbox_speed.py OLD_SCC NEW_SCC [--repeat 2] [--end-time 4s]

Case: 3D, 16.7 mm, eta 70 Pa s, tau_y 30 Pa, to 4 s without stopping (the half width).
Prints a markdown table: wall s, ratio, t200, t400, H2/H1 and their differences.
"""
import argparse
import json
import subprocess

CASE = ["lbox", "run", "--spacing", "16.7mm", "--viscosity", "70", "--yield-stress", "30Pa",
        "--no-stop", "--json"]


def run(binary, end_time):
    out = subprocess.run([binary, *CASE, "--end-time", end_time], check=True,
                         capture_output=True, text=True).stdout
    d = json.loads(out)
    r = d["result"]
    return {"wall": d["wall_time"], "t200": r["t200"], "t400": r["t400"], "h2_h1": r["H2_H1"],
            "steps": d.get("engine", {}).get("steps")}


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("old")
    p.add_argument("new")
    p.add_argument("--repeat", type=int, default=2)
    p.add_argument("--end-time", default="4s")
    a = p.parse_args()
    best = {}
    for k in range(a.repeat):
        for label, binary in (("before", a.old), ("after", a.new)):
            m = run(binary, a.end_time)
            print(f"# {label} run {k + 1}: {m}", flush=True)
            if label not in best or m["wall"] < best[label]["wall"]:
                best[label] = m
    b, n = best["before"], best["after"]
    print("| build | wall s | ratio | t200 s | t400 s | H2/H1 |")
    print("|---|---|---|---|---|---|")
    print(f"| before | {b['wall']:.2f} | 1 | {b['t200']:.4f} | {b['t400']:.4f} | {b['h2_h1']:.3f} |")
    print(f"| after | {n['wall']:.2f} | {b['wall'] / n['wall']:.2f}x faster | {n['t200']:.4f} "
          f"({100 * (n['t200'] / b['t200'] - 1):+.2f} %) | {n['t400']:.4f} "
          f"({100 * (n['t400'] / b['t400'] - 1):+.2f} %) | {n['h2_h1']:.3f} "
          f"({n['h2_h1'] - b['h2_h1']:+.3f}) |")


if __name__ == "__main__":
    main()
