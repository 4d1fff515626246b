"""Second method for the SPH dam-break tests: the 1D lubrication (shallow-layer) equation of a
2D current released from a box against a wall, h_t + q_x = 0, no flux at x = 0, solved by
explicit finite volumes with an adaptive step.

  newtonian: q = -(rho g / 3 mu) h^3 h_x                             (Huppert 1982)
  bingham:   q = -(rho g / 6 eta) Y^2 (3 h - Y) h_x,  Y = max(0, h - tau / (rho g |h_x|))
             (Liu & Mei 1989; Y is the height of the yield surface, a plug rides above it)

Prints the front x_N(t) and, for Bingham, h(x) at the sample points, so the SPH run can be
compared at the same times rather than only once stopped.

With --profile CSV (x_low,x_high,top per bin: the top of an SPH run's fluid, as written by
`cargo bench --bench sph -- no-table bingham` with a `profile` prefix in the `bingham`
section of its settings file, docs/SPH.md), the bins are compared
with the highest h of the 1D solution over each bin at the last of --times, and with the
stopped profile (the critical state at the 1D front).

usage: lubrication.py newtonian MU [--dx 2e-3]
       lubrication.py bingham ETA TAU [--dx 2e-3] [--profile CSV]
Box 0.1 x 0.1 m, rho = 1000 kg/m^3 (as in tests/sph_dam_break.rs).
"""
import argparse

import numpy as np

p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
p.add_argument("model", choices=["newtonian", "bingham"])
p.add_argument("viscosity", type=float, help="mu or eta, Pa s")
p.add_argument("tau", type=float, nargs="?", default=0.0, help="yield stress, Pa (bingham)")
p.add_argument("--dx", type=float, default=2e-3)
p.add_argument("--times", type=str, default="0.5,1,2,4,6,8,10,15,20")
p.add_argument(
    "--fractions",
    type=str,
    default="0.15,0.3,0.5,0.7,0.85,0.95",
    help="bingham: also print h over the stopped profile at these fractions of x_N",
)
p.add_argument("--profile", type=str, help="bingham: an SPH run's surface bins to compare")
a = p.parse_args()
rho, g, L, H0 = 1000.0, 9.81, 0.1, 0.1
dx = a.dx
n = int(0.8 / dx)
x = (np.arange(n) + 0.5) * dx
h = np.where(x < L, H0, 0.0)
area = h.sum() * dx
times = [float(t) for t in a.times.split(",")]
probes = [0.05, 0.1, 0.2, 0.3]


def front(h):
    """x_N: the downstream edge of the last wet cell."""
    return x[np.nonzero(h > 1e-5)[0][-1]] + 0.5 * dx


def stopped(xn, at):
    """The stopped (critical) profile sqrt(2 tau (x_N - x) / (rho g)) of a front at xn."""
    return (2 * a.tau * np.clip(xn - np.asarray(at, dtype=float), 0, None) / (rho * g)) ** 0.5


t, k = 0.0, 0
while k < len(times):
    hf = 0.5 * (h[1:] + h[:-1])
    slope = (h[1:] - h[:-1]) / dx
    if a.model == "newtonian":
        mobility = rho * g / (3 * a.viscosity) * 0.5 * (h[1:] ** 3 + h[:-1] ** 3)
    else:
        with np.errstate(divide="ignore"):
            y = np.clip(hf - a.tau / (rho * g * np.abs(slope)), 0.0, None)
        mobility = rho * g / (6 * a.viscosity) * y * y * (3 * hf - y)
    flux = -mobility * slope
    dt = 0.2 * dx * dx / max(mobility.max(), 1e-30)
    if t + dt >= times[k]:
        dt = times[k] - t
    dh = np.zeros(n)
    dh[:-1] -= flux
    dh[1:] += flux
    h = h + dt / dx * dh
    t += dt
    if abs(t - times[k]) < 1e-12:
        xn = front(h)
        line = f"t {t:g}: x_N {xn:.4f}"
        if a.model == "newtonian":
            sim = 1.411 * (rho * g * area**3 * t / (3 * a.viscosity)) ** 0.2
            line += f" similarity {sim:.4f} ratio {xn / sim:.4f}"
        else:
            line += " h: " + " ".join(f"{q}={np.interp(q, x, h):.4f}" for q in probes)
            line += " (stopped profile at this front: " + " ".join(f"{s:.4f}" for s in stopped(xn, probes)) + ")"
            fractions = [float(f) for f in a.fractions.split(",")]
            over = [np.interp(f * xn, x, h) / stopped(xn, f * xn) for f in fractions]
            line += " h/stopped at " + " ".join(f"{f:g}={r:.3f}" for f, r in zip(fractions, over)) + " x_N"
        print(line + f" area {h.sum() * dx:.5f}", flush=True)
        k += 1

if a.profile:
    rows = np.loadtxt(a.profile, delimiter=",", skiprows=1, ndmin=2)
    xn = front(h)
    print(f"profile {a.profile} at t {times[-1]:g}: SPH fluid reaches {rows[-1, 1]:.4f} m, 1D x_N {xn:.4f} m")
    print("x_low x_high  SPH top   1D max  SPH/1D  stopped  SPH/stopped")
    for lo, hi, top in rows:
        inside = (x >= lo) & (x < hi)
        one_d = h[inside].max() if inside.any() else 0.0
        critical = stopped(xn, lo)
        ratio = top / one_d if one_d > 0 else float("inf")
        rs = top / critical if critical > 0 else float("inf")
        print(f"{lo:.4f} {hi:.4f}  {top:.4f}  {one_d:.4f}  {ratio:6.3f}  {critical:.4f}  {rs:6.3f}")
