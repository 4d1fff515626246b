"""Compares two recordings of tools/lbox_equivalence.sh (two builds): the JSON finals exactly
(the keys of the older), the CSV series within the older CSV's printed precision, the VTK
snapshots byte for byte. Usage: python3 tools/lbox_equivalence.py BEFORE AFTER."""
import csv, json, sys, os, filecmp, math
before, after = sys.argv[1], sys.argv[2]
old_cols = "time_s,flow_front_m,h1_m,h2_m,h2_h1,t200_s,t400_s,stopped,agg_passed_ge_20,agg_passed_16_20,agg_passed_12_16,agg_passed_8_12,agg_section_ge_20,agg_section_16_20,agg_section_12_16,agg_section_8_12,kinetic_energy_j,volume_error".split(",")
decimals = {"time_s": 4, "flow_front_m": 6, "h1_m": 6, "h2_m": 6, "h2_h1": 5, "t200_s": 5, "t400_s": 5}
ok = True
names = sorted(f[:-5] for f in os.listdir(before) if f.endswith(".json"))
for name in names:
    b = json.load(open(f"{before}/{name}.json")); a = json.load(open(f"{after}/{name}.json"))
    diffs = []
    for k, v in b.items():
        if k in ("wall_time",):
            continue
        if k == "result":
            for rk, rv in v.items():
                if a["result"].get(rk) != rv:
                    diffs.append(f"result.{rk}: {rv} -> {a['result'].get(rk)}")
        elif a.get(k) != v:
            diffs.append(f"{k}: {v} -> {a.get(k)}")
    rb = list(csv.DictReader(open(f"{before}/{name}.csv"))); ra = list(csv.reader(open(f"{after}/{name}.csv")))
    head, rows = ra[0], ra[1:]
    if len(rb) != len(rows):
        diffs.append(f"csv rows {len(rb)} -> {len(rows)}")
    worst = 0.0
    for rowb, rowa in zip(rb, rows):
        for i, col in enumerate(old_cols):
            x, y = float(rowb[col]), float(rowa[i])
            if col in decimals:
                tol = 0.5 * 10 ** -decimals[col] * 1.000001
            elif col in ("kinetic_energy_j", "volume_error"):
                tol = abs(x) * 5e-7 * 1.000001 + 1e-300
            else:
                tol = 0.0
            if abs(x - y) > tol:
                diffs.append(f"csv t={rowb['time_s']} {col}: {x} vs {y}")
    vb, va = f"{before}/vtk_{name}", f"{after}/vtk_{name}"
    nvtk = 0
    if os.path.isdir(vb):
        for f in sorted(os.listdir(vb)):
            nvtk += 1
            if not filecmp.cmp(f"{vb}/{f}", f"{va}/{f}", shallow=False):
                diffs.append(f"vtk {f} differs")
    status = "IDENTICAL" if not diffs else "DIFFERENT"
    ok &= not diffs
    print(f"{name:18} {status}: {len(rows)} samples, {nvtk} VTK files, final t200 {b['result']['t200']:.6f} t400 {b['result']['t400']:.6f} h2_h1 {b['result']['h2_h1']:.6f} particles {b['particles']}")
    for d in diffs[:5]:
        print("   ", d)
print("ALL IDENTICAL" if ok else "SOME DIFFER")
