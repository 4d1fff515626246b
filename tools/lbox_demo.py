"""The main demo: mix 60C's slump test in, its rheology fitted, the L-box through the FMU out.

The chain a user runs: the mix's slump-flow test (spread 655 mm, t500 1.40 s, density
2310.3 kg/m^3, Table 5.3) goes into `scc_rheology_from_slump_flow` (C ABI, ctypes), which
gives the yield stress (from the spread, Roussel & Coussot) and the plastic viscosity (from
t500, by the simulated slump). Those go into fmu/SccLBox.fmu (FMI 2.0 Co-Simulation) with
fmpy, which runs until the flow has stopped or the end time, printing a line per
communication step; then t200, t400, H1, H2, H2/H1 are printed beside the measured values
(Table 5.4) and the thesis's simulated ones (Table 7.4). `--yield slump|table` runs the older
sources (Table 7.1's viscosity) instead.

    make demo                                  # build, package, venv, then this script
    .venv/bin/python tools/lbox_demo.py --spacing 0.01 --end-time 6 --yield table
"""
import argparse
import sys

import scc_data

# Particle spacing of the demo, m: 3D at 12.5 mm on the symmetric half width runs ~3 s of
# flow in about 1.5 min on 2 cores. Finer spacing is more accurate and slower (~r0^-4).
DEMO_SPACING = 0.0125
# Simulated time after which the demo stops even if the flow still creeps, s.
DEMO_END_TIME = 8.0
# Communication step of the master, s.
DEMO_INTERVAL = 0.1
DEMO_MIX = "60C"


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--mix", default=DEMO_MIX, help="row of lbox_c_mixes.csv (default 60C)")
    parser.add_argument("--spacing", type=float, default=DEMO_SPACING, help="SPH spacing r0, m")
    parser.add_argument("--end-time", type=float, default=DEMO_END_TIME, help="simulated s")
    parser.add_argument("--dimension", type=int, default=3, choices=(2, 3))
    parser.add_argument("--yield", dest="source", default="fit", choices=scc_data.YIELD_SOURCES,
                        help="rheology fitted to the slump test (default), tau_y from the spread "
                             "with Table 7.1's eta, or Table 7.1")
    args = parser.parse_args(argv)

    rows = {row["mix"]: row for row in scc_data.c_mixes()}
    if args.mix not in rows:
        parser.error(f"no mix {args.mix!r} in lbox_c_mixes.csv: {', '.join(rows)}")
    row = rows[args.mix]
    lib = scc_data.load_libscc()
    inputs = scc_data.mix_inputs(lib, row, args.source)
    inputs.update(particle_spacing=args.spacing, dimension=args.dimension)
    if args.source == "fit":
        print(f"slump test of mix {args.mix} in: spread {row['slump_spread_mm']} mm, t500 "
              f"{row['t500_s']} s, density {row['density_kg_m3']} kg/m^3")
        print(f"rheology fitted (scc_rheology_from_slump_flow): tau_y = {inputs['yield_stress']:.1f} Pa "
              f"(spread, Roussel & Coussot), eta = {inputs['plastic_viscosity']:.1f} Pa s (t500, simulated "
              f"slump; Table 7.1 has {float(row['plastic_viscosity_pa_s']):.2f})")
    print(f"L-box through {scc_data.FMU2.name} (fmpy), mix {args.mix}: "
          f"eta = {inputs['plastic_viscosity']:.2f} Pa s, rho = {inputs['density']:.1f} kg/m^3, "
          f"tau_y = {inputs['yield_stress']:.1f} Pa "
          f"({ {'fit': 'fitted to the slump test', 'slump': 'slump spread ' + row['slump_spread_mm'] + ' mm, Roussel & Coussot', 'table': 'Table 7.1'}[args.source]}), "
          f"{args.dimension}D, r0 = {1e3 * args.spacing:g} mm, up to {args.end_time:g} s")

    def progress(t, out, wall_s):
        reached = lambda v: f"{v:5.2f} s" if v >= 0 else "   --  "
        print(f"  t = {t:5.2f} s  front {1e3 * out['flow_front']:5.0f} mm  H1 {1e3 * out['H1']:5.1f} mm"
              f"  H2 {1e3 * out['H2']:5.1f} mm  t200 {reached(out['t200'])}  t400 {reached(out['t400'])}"
              f"  [{wall_s:5.1f} s wall]", flush=True)

    result = scc_data.simulate(inputs, args.end_time, DEMO_INTERVAL, progress)
    report(result, row)
    return 0


def report(result, row):
    measured = {"t200": float(row["t200_exp_s"]), "t400": float(row["t400_exp_s"]),
                "H2_H1": float(row["h2_h1_exp"])}
    thesis = {"t200": float(row["t200_thesis_sph_s"]), "t400": float(row["t400_thesis_sph_s"])}
    print()
    print(f"{'':10} {'FMU':>9} {'measured':>9} {'error':>7} {'thesis SPH':>11} {'error':>7}")
    for name, unit in (("t200", "s"), ("t400", "s"), ("H1", "mm"), ("H2", "mm"), ("H2_H1", "")):
        value = result[name]
        shown = f"{1e3 * value:.1f}" if unit == "mm" else ("not yet" if value < 0 else f"{value:.2f}")
        m, th = measured.get(name), thesis.get(name)
        print(f"{name + (' (' + unit + ')' if unit else ''):10} {shown:>9} "
              f"{'—' if m is None else f'{m:.2f}':>9} {scc_data.percent(scc_data.relative_error(value, m)):>7} "
              f"{'—' if th is None else f'{th:.2f}':>11} {scc_data.percent(scc_data.relative_error(value, th)):>7}")
    print(f"stopped    {'yes' if result['flow_stopped'] else 'no'} (at t = {result['time']:.2f} s; "
          f"volume error {100 * result['volume_error']:+.2f} %)")
    print(f"wall time  {result['wall_s']:.1f} s")
    print("measured: Table 5.4; thesis SPH: Table 7.4 (times only; its H2/H1 is not tabulated). "
          "H1, H2 are not tabulated either, only their ratio.")


if __name__ == "__main__":
    sys.exit(main())
