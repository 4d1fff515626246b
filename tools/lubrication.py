"""1D lubrication model of a 2D viscous current released from a box against a wall:
h_t = (rho g / 3 mu) d/dx (h^3 dh/dx), no flux at x = 0. Finite volumes, explicit, small dt.
Prints x_N(t) / Huppert similarity."""
import numpy as np, sys
rho, mu, g = 1000.0, 50.0, 9.81
c = rho * g / (3 * mu)
L, H0 = 0.1, 0.1
dx = float(sys.argv[1]) if len(sys.argv) > 1 else 1e-3
X = 0.6
n = int(X / dx)
x = (np.arange(n) + 0.5) * dx
h = np.where(x < L, H0, 0.0)
area = h.sum() * dx
t = 0.0
times = [0.5, 1, 2, 4, 6, 8, 10, 15, 20]
k = 0
while k < len(times):
    hf = 0.5 * (h[1:] + h[:-1])
    # upwind-ish mobility: use average of h^3 at faces
    mob = 0.5 * (h[1:] ** 3 + h[:-1] ** 3)
    flux = -c * mob * (h[1:] - h[:-1]) / dx
    dmax = c * max(h.max() ** 3, 1e-12)
    dt = 0.2 * dx * dx / dmax
    if t + dt > times[k]:
        dt = times[k] - t
    dh = np.zeros(n)
    dh[:-1] -= flux
    dh[1:] += flux
    h = h + dt / dx * dh
    t += dt
    if abs(t - times[k]) < 1e-12:
        wet = np.nonzero(h > 1e-6)[0]
        xn = x[wet[-1]] + 0.5 * dx
        sim = 1.411 * (rho * g * area ** 3 * t / (3 * mu)) ** 0.2
        print(f"t {t}: x_N {xn:.4f} similarity {sim:.4f} ratio {xn / sim:.4f} area {h.sum()*dx:.5f}")
        k += 1
