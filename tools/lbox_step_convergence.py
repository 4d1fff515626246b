#!/usr/bin/env python3
"""The L-box speed case of issue 24 under a range of step rules: speed against the change of
the answers with the step (docs/BENCHMARKS.md, "The L-box's step").

    python3 tools/lbox_step_convergence.py [SCC] [--spacing 16.7mm] [--end-time 4s]
        [--rules 0.25:10ms,0.125:10ms]

Runs `scc lbox run` (3D, 16.7 mm unless told, eta 70 Pa s, tau_y 30 Pa, gate 1 s, to 4 s without the
stop) once per rule `CFL:MAX_DT`, one after the other, and prints a Markdown table: steps,
wall time, t200, t400 and H2/H1, each with its change from the finest rule (the last).
The standard library only.
"""
import argparse
import json
import subprocess

CASE = ["lbox", "run", "--viscosity", "70", "--yield-stress", "30Pa", "--no-stop", "--json"]
RULES = "0.4:10ms,0.25:10ms,0.125:10ms,0.25:2.5ms,0.125:2.5ms,0.0625:2.5ms,0.0625:1.25ms"


def run(binary, spacing, end_time, cfl, max_dt):
    out = subprocess.run([binary, *CASE, "--spacing", spacing, "--end-time", end_time, "--cfl", cfl,
                          "--max-dt", max_dt], check=True, capture_output=True, text=True).stdout
    d = json.loads(out)
    r = d["result"]
    return {"wall": d["wall_time"], "steps": d["engine"]["steps"], "t200": r["t200"],
            "t400": r["t400"], "h2_h1": r["H2_H1"]}


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("scc", nargs="?", default="target/release/scc")
    p.add_argument("--spacing", default="16.7mm")
    p.add_argument("--end-time", default="4s")
    p.add_argument("--rules", default=RULES, help="comma-separated CFL:MAX_DT, finest last")
    a = p.parse_args()
    rules = [r.split(":") for r in a.rules.split(",")]
    rows = []
    for cfl, max_dt in rules:
        r = run(a.scc, a.spacing, a.end_time, cfl, max_dt)
        print(f"# CFL {cfl}, max dt {max_dt}: {r}", flush=True)
        rows.append((cfl, max_dt, r))
    ref = rows[-1][2]

    def rel(x, y):
        return f"{x:.4f} ({100 * (x / y - 1):+.1f} %)" if x and y else "-"

    print("| CFL | max dt | steps | wall s | t200 s | t400 s | H2/H1 |")
    print("|---|---|---|---|---|---|---|")
    for cfl, max_dt, r in rows:
        print(f"| {cfl} | {max_dt} | {r['steps']} | {r['wall']:.2f} | {rel(r['t200'], ref['t200'])}"
              f" | {rel(r['t400'], ref['t400'])} | {r['h2_h1']:.3f} ({r['h2_h1'] - ref['h2_h1']:+.3f}) |")


if __name__ == "__main__":
    main()
