"""The prediction chain for the six C mixes, through the FMUs with fmpy.

For each mix of data/lbox_c_mixes.csv: (tau_y, eta) are fitted from its own slump test only
(spread, t500, density; `scc_rheology_from_slump_flow` through ctypes), then, with those
values and nothing refitted,
- the L-box FMU (fmu/SccLBox.fmu) at its defaults, run to rest: t200, t400, H2/H1 against
  Table 5.4;
- the slump-flow FMU (fmu/SccSlumpFlow.fmu) with j_ring = true: SF_J and t500J against
  Table 5.4;
- the slump-flow FMU without the ring: the simulated SF and t500 against the test the fit
  was given (what the fit's surface reproduces at the FMU's spacing).
The runs go two at a time (one per core). Writes docs/validation/slump-chain.{md,csv}.

    make validate-slump
    .venv/bin/python tools/slump_validate.py --mixes 60C --out /tmp/chain
"""
import argparse
import csv
import multiprocessing
import pathlib
import sys
import time

import scc_data

END_TIME = 20.0  # s: every run stops at rest well before (the FMUs skip ahead once at rest)
INTERVAL = 0.05


def fit(row):
    lib = scc_data.load_libscc()
    density = float(row["density_kg_m3"])
    spread = float(row["slump_spread_mm"]) * 1e-3
    t500 = float(row["t500_s"])
    started = time.perf_counter()
    tau, eta = scc_data.rheology_from_slump_flow(lib, spread, t500, density)
    return {"yield_stress": tau, "plastic_viscosity": eta, "density": density,
            "fit_wall_s": time.perf_counter() - started}


def run_task(task):
    """One FMU run: (mix, kind, inputs) -> (mix, kind, outputs)."""
    mix, kind, inputs = task
    if kind == "lbox":
        out = scc_data.simulate(inputs, END_TIME, INTERVAL)
    else:
        values = dict(inputs, j_ring=(kind == "jring"))
        out = scc_data.simulate(values, END_TIME, INTERVAL, fmu=scc_data.SLUMP_FMU2,
                                outputs=scc_data.SLUMP_OUTPUTS)
    out.pop("history", None)
    return mix, kind, out


def err(sim, ref):
    e = scc_data.relative_error(sim, ref)
    return "—" if e is None else f"{100 * e:+.0f} %"


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--mixes", default="", help="comma-separated mix names (default: all six)")
    p.add_argument("--out", default=str(scc_data.ROOT / "docs" / "validation"))
    p.add_argument("--jobs", type=int, default=2)
    args = p.parse_args(argv)
    rows = [r for r in scc_data.c_mixes() if not args.mixes or r["mix"] in args.mixes.split(",")]
    fits = {r["mix"]: fit(r) for r in rows}
    for r in rows:
        f = fits[r["mix"]]
        print(f"{r['mix']}: spread {r['slump_spread_mm']} mm, t500 {r['t500_s']} s -> "
              f"tau_y {f['yield_stress']:.1f} Pa, eta {f['plastic_viscosity']:.1f} Pa s "
              f"({1e3 * f['fit_wall_s']:.1f} ms)", flush=True)
    tasks = []
    for kind in ("lbox", "jring", "slump"):
        for r in rows:
            f = fits[r["mix"]]
            inputs = {k: f[k] for k in ("yield_stress", "plastic_viscosity", "density")}
            tasks.append((r["mix"], kind, inputs))
    results = {}
    started = time.perf_counter()
    with multiprocessing.get_context("spawn").Pool(args.jobs) as pool:
        for n, (mix, kind, out) in enumerate(pool.imap_unordered(run_task, tasks), 1):
            results[(mix, kind)] = out
            elapsed = time.perf_counter() - started
            print(f"[{n}/{len(tasks)}] {mix} {kind}: " + ", ".join(
                f"{k} {v:.3f}" for k, v in out.items() if isinstance(v, float)) +
                f"; {elapsed:.0f} s elapsed, about {elapsed / n * (len(tasks) - n):.0f} s left",
                flush=True)
    out_dir = pathlib.Path(args.out)
    out_dir.mkdir(parents=True, exist_ok=True)
    write(rows, fits, results, out_dir)


def write(rows, fits, results, out_dir):
    table = []
    for r in rows:
        m = r["mix"]
        lb, jr, sl = results[(m, "lbox")], results[(m, "jring")], results[(m, "slump")]
        table.append({
            "mix": m, "tau_y": fits[m]["yield_stress"], "eta": fits[m]["plastic_viscosity"],
            "t200": lb["t200"], "t200_lab": float(r["t200_exp_s"]),
            "t200_thesis": float(r["t200_thesis_sph_s"]),
            "t400": lb["t400"], "t400_lab": float(r["t400_exp_s"]),
            "t400_thesis": float(r["t400_thesis_sph_s"]),
            "h2_h1": lb["H2_H1"], "h2_h1_lab": float(r["h2_h1_exp"]),
            "lbox_rest": lb["time"] if lb["flow_stopped"] else -1.0, "lbox_wall_s": lb["wall_s"],
            "sf_j": jr["spread"], "sf_j_lab": float(r["jring_spread_mm"]) * 1e-3,
            "t500j": jr["t500"], "t500j_lab": float(r["t500j_s"]),
            "blocking_step": jr["blocking_step"], "jring_wall_s": jr["wall_s"],
            "sf": sl["spread"], "sf_lab": float(r["slump_spread_mm"]) * 1e-3,
            "t500": sl["t500"], "t500_lab": float(r["t500_s"]), "slump_wall_s": sl["wall_s"],
        })
    with open(out_dir / "slump-chain.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(table[0]))
        w.writeheader()
        w.writerows(table)
    lines = [
        "| mix | tau_y (Pa) | eta (Pa s) | t200 sim / lab / thesis (s) | err | t400 sim / lab / thesis (s) | err | H2/H1 sim / lab | diff | SF_J sim / lab (mm) | err | t500J sim / lab (s) | err | PJ (mm) | SF sim / lab (mm) | t500 sim / lab (s) |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for t in table:
        lines.append(
            f"| {t['mix']} | {t['tau_y']:.1f} | {t['eta']:.1f} "
            f"| {t['t200']:.2f} / {t['t200_lab']:.2f} / {t['t200_thesis']:.2f} | {err(t['t200'], t['t200_lab'])} "
            f"| {t['t400']:.2f} / {t['t400_lab']:.2f} / {t['t400_thesis']:.2f} | {err(t['t400'], t['t400_lab'])} "
            f"| {t['h2_h1']:.2f} / {t['h2_h1_lab']:.2f} | {t['h2_h1'] - t['h2_h1_lab']:+.2f} "
            f"| {1e3 * t['sf_j']:.0f} / {1e3 * t['sf_j_lab']:.0f} | {err(t['sf_j'], t['sf_j_lab'])} "
            f"| {t['t500j']:.2f} / {t['t500j_lab']:.2f} | {err(t['t500j'], t['t500j_lab'])} "
            f"| {1e3 * t['blocking_step']:.1f} "
            f"| {1e3 * t['sf']:.0f} / {1e3 * t['sf_lab']:.0f} | {t['t500']:.2f} / {t['t500_lab']:.2f} |")

    summary = []
    for key, lab, name in [("t200", "t200_lab", "t200"), ("t400", "t400_lab", "t400"),
                           ("sf_j", "sf_j_lab", "SF_J"), ("t500j", "t500j_lab", "t500J")]:
        e = [scc_data.relative_error(t[key], t[lab]) for t in table]
        reached = [abs(v) for v in e if v is not None]
        if not reached:
            summary.append(f"{name}: never reached")
            continue
        missing = len(e) - len(reached)
        summary.append(f"{name}: mean |error| {100 * sum(reached) / len(reached):.0f} %, worst "
                       f"{100 * max(reached):.0f} %" + (f" ({missing} not reached)" if missing else ""))
    worst_h = max(abs(t["h2_h1"] - t["h2_h1_lab"]) for t in table)
    summary.append(f"H2/H1: worst |difference| {worst_h:.2f}")
    text = "\n".join(lines) + "\n\n" + "; ".join(summary) + ".\n"
    (out_dir / "slump-chain.md").write_text(text)
    print(text)


if __name__ == "__main__":
    sys.exit(main())
