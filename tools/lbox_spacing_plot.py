"""Speed against error of the L-box model: plots docs/lbox-spacing.csv (one row per particle
spacing, 60C) as docs/lbox-spacing.svg, three panels: t200/t400, H2/H1 and wall time
against the spacing. Hand-written SVG so that the venv needs no plotting library.

Usage: python3 tools/lbox_spacing_plot.py docs/lbox-spacing.csv docs/lbox-spacing.svg
"""
import csv
import sys


def panel(x0, title, xs, series, ylabel, width=300, height=220):
    """One panel at horizontal offset x0: series is a list of (label, ys, colour)."""
    ys_all = [y for _, ys, _ in series for y in ys]
    lo, hi = min(ys_all + [0.0]), max(ys_all) * 1.15
    xlo, xhi = min(xs) * 0.9, max(xs) * 1.1
    px = lambda x: x0 + 50 + (x - xlo) / (xhi - xlo) * (width - 70)
    py = lambda y: 30 + (1 - (y - lo) / (hi - lo)) * (height - 70)
    out = [f'<text x="{x0 + width / 2}" y="18" text-anchor="middle" font-size="13">{title}</text>',
           f'<line x1="{px(xlo)}" y1="{py(lo)}" x2="{px(xhi)}" y2="{py(lo)}" stroke="black"/>',
           f'<line x1="{px(xlo)}" y1="{py(lo)}" x2="{px(xlo)}" y2="{py(hi)}" stroke="black"/>',
           f'<text x="{x0 + width / 2}" y="{height - 8}" text-anchor="middle" font-size="11">particle spacing (mm)</text>',
           f'<text x="{x0 + 12}" y="{py((lo + hi) / 2)}" font-size="11" transform="rotate(-90 {x0 + 12} {py((lo + hi) / 2)})" text-anchor="middle">{ylabel}</text>']
    for x in xs:
        out.append(f'<text x="{px(x)}" y="{py(lo) + 14}" text-anchor="middle" font-size="10">{x:.1f}</text>')
    for k in range(5):
        y = lo + (hi - lo) * k / 4
        label = f"{y:.0f}" if hi > 20 else f"{y:.2f}"
        out.append(f'<text x="{px(xlo) - 4}" y="{py(y) + 3}" text-anchor="end" font-size="10">{label}</text>')
    for i, (label, ys, colour) in enumerate(series):
        pts = " ".join(f"{px(x)},{py(y)}" for x, y in zip(xs, ys))
        out.append(f'<polyline points="{pts}" fill="none" stroke="{colour}" stroke-width="2"/>')
        for x, y in zip(xs, ys):
            out.append(f'<circle cx="{px(x)}" cy="{py(y)}" r="3" fill="{colour}"/>')
        out.append(f'<text x="{x0 + width - 10}" y="{40 + 14 * i}" text-anchor="end" font-size="11" fill="{colour}">{label}</text>')
    return out


def main(src, dst):
    rows = sorted(csv.DictReader(open(src)), key=lambda r: float(r["spacing_mm"]))
    xs = [float(r["spacing_mm"]) for r in rows]
    f = lambda k: [float(r[k]) for r in rows]
    svg = ['<svg xmlns="http://www.w3.org/2000/svg" width="930" height="230" font-family="sans-serif">',
           '<rect width="100%" height="100%" fill="white"/>']
    svg += panel(0, "arrival times, 60C", xs, [("t200", f("t200_s"), "#1f77b4"), ("t400", f("t400_s"), "#d62728"),
                                              ("lab t200", [0.81] * len(xs), "#9ecae1"), ("lab t400", [1.65] * len(xs), "#fcae91")], "s")
    svg += panel(310, "passing ratio, 60C", xs, [("H2/H1", f("h2_h1"), "#2ca02c"), ("lab", [0.87] * len(xs), "#a1d99b")], "H2/H1")
    svg += panel(620, "cost", xs, [("wall time", f("wall_s"), "black")], "wall s per 5 s")
    svg.append("</svg>")
    open(dst, "w").write("\n".join(svg))


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
