"""`python -m scc_sweep plot DIR`: the workability map of a sweep, DIR/map.png.

Three panels over two swept inputs: t400, t200 and H2/H1 at the end of each run, with the
passing-ability limit H2/H1 = 0.80 drawn on each (EFNARC 2005 PA1 / EN 206 PL1 with two bars,
PA2 / PL2 with three), and the fitted (tau_y, eta) of mixes as points when a calibration CSV
is given (`--mixes-fit calib/fits.csv`).
"""
import argparse
import math
import pathlib
import sys

from .results import read_rows

LIMIT = 0.80  # H2/H1 at or above it passes (EFNARC 2005 PA1/PA2, EN 206 PL1/PL2)
CLASSES = ("Passing ability (EN 12350-10 L-box): H2/H1 >= 0.80 with 2 bars (59 mm gaps) is EFNARC "
           "PA1 / EN 206 PL1; H2/H1 >= 0.80 with 3 bars (41 mm gaps) is PA2 / PL2.")
PANELS = [("t400", "t400, s"), ("t200", "t200, s"), ("H2_H1", "H2/H1")]
LABELS = {"yield_stress": "yield stress tau_y, Pa", "plastic_viscosity": "plastic viscosity eta, Pa s",
          "gate_lift_time": "gate lift time, s", "density": "density, kg/m^3",
          "particle_spacing": "particle spacing, m"}
# Columns of the results file that are not inputs.
NOT_INPUTS = {"key", "status", "message", "time", "wall_s", "worker", "fmu_version", "fmu_sha256",
              "finished_utc", "flow_front", "H1", "H2", "H2_H1", "t200", "t400", "flow_stopped",
              "volume_error", "kinetic_energy", "gate_open_fraction"}


def number(text):
    try:
        return float(text)
    except (TypeError, ValueError):
        return None


def varying_inputs(rows):
    inputs = [c for c in rows[0] if c not in NOT_INPUTS and not c.startswith("agg_")]
    return [c for c in inputs if len({r[c] for r in rows}) > 1]


def choose_axes(rows, x, y, where):
    """The two inputs of the map and the rows on it (the others fixed by `where`)."""
    for name, value in where.items():
        rows = [r for r in rows if number(r.get(name)) == number(value) or r.get(name) == value]
    if not rows:
        raise SystemExit("error: no rows left after --where")
    varying = varying_inputs(rows)
    if x is None or y is None:
        preferred = [c for c in ("yield_stress", "plastic_viscosity") if c in varying]
        rest = [c for c in varying if c not in preferred]
        pick = (preferred + rest)[:2]
        if len(pick) < 2:
            raise SystemExit(f"error: a map needs two swept inputs; this sweep varies {varying or 'none'}")
        x, y = x or pick[0], y or (pick[1] if pick[1] != x else pick[0])
    others = [c for c in varying if c not in (x, y)]
    if others:
        raise SystemExit(f"error: the sweep also varies {', '.join(others)}: fix them with --where NAME=VALUE "
                         f"(values: {', '.join(sorted({r[others[0]] for r in rows}))})")
    return rows, x, y


def is_geometric(values):
    if len(values) < 3 or min(values) <= 0:
        return False
    ratios = [b / a for a, b in zip(values, values[1:])]
    return max(ratios) / min(ratios) < 1.001 and ratios[0] > 1.5


def grid(rows, x, y, name):
    xs = sorted({number(r[x]) for r in rows})
    ys = sorted({number(r[y]) for r in rows})
    values = [[math.nan] * len(xs) for _ in ys]
    for r in rows:
        v = number(r.get(name)) if r["status"] == "ok" else None
        if v is not None and not (name != "H2_H1" and v < 0):  # -1: not reached
            values[ys.index(number(r[y]))][xs.index(number(r[x]))] = v
    return xs, ys, values


def read_fits(path):
    rows = read_rows(path)
    return [(r["mix"], float(r["yield_stress"]), float(r["plastic_viscosity"])) for r in rows
            if r.get("status") == "ok" and r.get("yield_stress")]


def bars_note(rows):
    dims = {r.get("dimension") for r in rows}
    bars = {r.get("bars") for r in rows}
    if dims == {"2"}:
        return "These runs: the 2D mid-plane slice, which has no bars: the 0.80 line is for reference."
    if bars == {"2"}:
        return "These runs: 2 bars, so the 0.80 line is the PA1/PL1 limit."
    if bars == {"3"}:
        return "These runs: 3 bars, so the 0.80 line is the PA2/PL2 limit."
    return f"These runs: bars {', '.join(sorted(b for b in bars if b))}."


def default_title(rows):
    """'L-box workability map: 64 runs, 2D, r0 = 25 mm, gate lift 1.0 s, 2.0 s simulated (FMU)'."""
    first = rows[0]
    parts = [f"{len(rows)} runs"]
    if first.get("dimension"):
        parts.append(f"{first['dimension']}D")
    if number(first.get("particle_spacing")):
        parts.append(f"r0 = {1e3 * number(first['particle_spacing']):g} mm")
    if first.get("gate_lift_time"):
        parts.append(f"gate lift {first['gate_lift_time']} s")
    if first.get("end_time"):
        parts.append(f"{first['end_time']} s simulated")
    return "L-box workability map: " + ", ".join(parts) + (f" ({first['fmu_version']})" if first.get("fmu_version") else "")


def plot(rows, x, y, out, fits=(), title=None):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    fig, axes = plt.subplots(1, 3, figsize=(15, 5.2), constrained_layout=True)
    _, _, ratio = grid(rows, x, y, "H2_H1")
    ratio = np.ma.masked_invalid(np.array(ratio))
    failed = [r for r in rows if r["status"] != "ok"]
    for ax, (name, label) in zip(axes, PANELS):
        xs, ys, values = grid(rows, x, y, name)
        data = np.ma.masked_invalid(np.array(values))
        cmap = matplotlib.colormaps["viridis" if name != "H2_H1" else "RdYlGn"].copy()
        cmap.set_bad("#d0d0d0")
        norm = None
        if name == "H2_H1":  # red below the limit, green above it
            top = max(1.0, float(data.max()) if data.count() else 1.0)
            norm = matplotlib.colors.TwoSlopeNorm(vmin=0.0, vcenter=LIMIT, vmax=top)
        mesh = ax.pcolormesh(xs, ys, data, shading="nearest", cmap=cmap, norm=norm)
        fig.colorbar(mesh, ax=ax, label=label + (" (green: >= 0.80)" if name == "H2_H1" else " (grey: not reached)"))
        if len(xs) > 1 and len(ys) > 1 and ratio.count() > 3:
            lines = ax.contour(xs, ys, ratio, levels=[LIMIT], colors="black", linewidths=2)
            ax.clabel(lines, fmt={LIMIT: "H2/H1 = 0.80"}, fontsize=8)
        for r in failed:
            ax.plot(number(r[x]), number(r[y]), "x", color="red", markersize=7)
        if fits and {x, y} == {"yield_stress", "plastic_viscosity"}:
            for i, (mix, tau, eta) in enumerate(fits):
                px, py = (tau, eta) if x == "yield_stress" else (eta, tau)
                ax.plot(px, py, "o", markerfacecolor="white", markeredgecolor="black", markersize=7)
                ax.annotate(mix, (px, py), textcoords="offset points", xytext=(6, 4 if i % 2 == 0 else -11),
                            fontsize=8)  # alternate above/below: neighbours' labels stay apart
        for axis, values, setter in ((x, xs, ax.set_xscale), (y, ys, ax.set_yscale)):
            if is_geometric(values):
                setter("log")
        ax.set_xlabel(LABELS.get(x, x))
        ax.set_ylabel(LABELS.get(y, y))
        ax.set_title(label)
    fig.suptitle(title or default_title(rows), fontsize=11)
    note = CLASSES + " " + bars_note(rows) + (" Red x: failed run." if failed else "") + (
        " Points: fitted (tau_y, eta) of the mixes." if fits else "")
    fig.text(0.5, -0.02, note, ha="center", va="top", fontsize=8.5, wrap=True)
    out = pathlib.Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=110, bbox_inches="tight")
    plt.close(fig)
    return out


def main(argv):
    p = argparse.ArgumentParser(prog="python -m scc_sweep plot", description=__doc__.splitlines()[0])
    p.add_argument("sweep", help="a sweep's folder (its results.csv)")
    p.add_argument("--x", help="input on the x axis (default yield_stress or the first swept)")
    p.add_argument("--y", help="input on the y axis (default plastic_viscosity or the second swept)")
    p.add_argument("--where", action="append", default=[], metavar="NAME=VALUE",
                   help="fix another swept input")
    p.add_argument("--mixes-fit", help="a calibration CSV (python -m scc_sweep calibrate): mixes as points")
    p.add_argument("--title")
    p.add_argument("--out", help="the image (default SWEEP/map.png)")
    args = p.parse_args(argv)
    path = pathlib.Path(args.sweep) / "results.csv"
    if not path.is_file():
        print(f"error: no results file {path}", file=sys.stderr)
        return 2
    rows = read_rows(path)
    if not rows:
        print(f"error: {path} has no rows yet", file=sys.stderr)
        return 2
    where = dict(w.split("=", 1) for w in args.where)
    rows, x, y = choose_axes(rows, args.x, args.y, where)
    fits = read_fits(args.mixes_fit) if args.mixes_fit else ()
    out = plot(rows, x, y, args.out or pathlib.Path(args.sweep) / "map.png", fits, args.title)
    print(f"wrote {out} ({len(rows)} runs, {x} x {y})")
    return 0
