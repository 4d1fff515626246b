"""Second method for the SPH dam-break tests: the 1D lubrication (shallow-layer) equation of a
2D current released from a box against a wall, h_t + q_x = 0, no flux at x = 0, solved by
explicit finite volumes with an adaptive step.

  newtonian: q = -(rho g / 3 mu) h^3 h_x                             (Huppert 1982)
  bingham:   q = -(rho g / 6 eta) Y^2 (3 h - Y) h_x,  Y = max(0, h - tau / (rho g |h_x|))
             (Liu & Mei 1989; Y is the height of the yield surface, a plug rides above it)

Prints the front x_N(t) and, for Bingham, h(x) at the sample points, so the SPH run can be
compared at the same times rather than only once stopped.

usage: lubrication.py newtonian MU [--dx 2e-3]
       lubrication.py bingham ETA TAU [--dx 2e-3]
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
a = p.parse_args()
rho, g, L, H0 = 1000.0, 9.81, 0.1, 0.1
dx = a.dx
n = int(0.8 / dx)
x = (np.arange(n) + 0.5) * dx
h = np.where(x < L, H0, 0.0)
area = h.sum() * dx
times = [float(t) for t in a.times.split(",")]
probes = [0.05, 0.1, 0.2, 0.3]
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
        wet = np.nonzero(h > 1e-5)[0]
        xn = x[wet[-1]] + 0.5 * dx
        line = f"t {t:g}: x_N {xn:.4f}"
        if a.model == "newtonian":
            sim = 1.411 * (rho * g * area**3 * t / (3 * a.viscosity)) ** 0.2
            line += f" similarity {sim:.4f} ratio {xn / sim:.4f}"
        else:
            line += " h: " + " ".join(f"{q}={np.interp(q, x, h):.4f}" for q in probes)
            stopped = (2 * a.tau * np.clip(xn - np.array(probes), 0, None) / (rho * g)) ** 0.5
            line += " (stopped profile at this front: " + " ".join(f"{s:.4f}" for s in stopped) + ")"
        print(line + f" area {h.sum() * dx:.5f}", flush=True)
        k += 1
