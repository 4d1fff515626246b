#!/usr/bin/env python3
"""Samples of a `perf record` profile per source line of this crate, inlining resolved.

    CARGO_PROFILE_RELEASE_DEBUG=line-tables-only cargo build --release --bin scc
    RAYON_NUM_THREADS=1 perf record -F 4000 -o perf.data target/release/scc lbox run ...
    python3 tools/perf_lines.py perf.data target/release/scc [N]

`perf report --sort srcline` names the innermost line, which is mostly nalgebra's or the
standard library's, and the closures of the pair loops all report as `call_mut`. This maps
every sampled address with `addr2line -i`, keeps the innermost frame under `src/`, and
prints the N hottest lines and the share of each file's outermost frame (docs/BENCHMARKS.md,
"Stalls and mispredictions in the pair loops"). Needs perf, addr2line and readelf.
"""
import collections
import os
import re
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
data, binary = sys.argv[1], os.path.abspath(sys.argv[2])
n = int(sys.argv[3]) if len(sys.argv) > 3 else 40
mm = subprocess.run(['perf', 'script', '-i', data, '--show-mmap-events'], capture_output=True, text=True).stdout
m = re.search(r'\[(0x[0-9a-f]+)\((0x[0-9a-f]+)\) @ (0x[0-9a-f]+) .*r-xp ' + re.escape(binary), mm)
if m is None:
    sys.exit(f"{binary} is not mapped executable in {data}: profile that binary")
base, size, off = (int(x, 16) for x in m.groups())
ips = subprocess.run(['perf', 'script', '-i', data, '-F', 'ip', '-G'], capture_output=True, text=True).stdout.split()
cnt = collections.Counter(int(x, 16) for x in ips)
total = sum(cnt.values())
inside = {a: c for a, c in cnt.items() if base <= a < base + size}
addrs = sorted(inside, key=lambda a: -inside[a])[:3000]
# The executable LOAD segment (its flags, between MemSiz and Align, include E): its file
# offset and virtual address differ by what addr2line's addresses need added.
load = subprocess.run(['readelf', '-lW', binary], capture_output=True, text=True).stdout
segments = [l.split() for l in load.split('\n') if l.strip().startswith('LOAD')]
offset, vaddr = next((s[1], s[2]) for s in segments if 'E' in s[6:-1])
delta = int(vaddr, 16) - int(offset, 16)
file_addrs = [hex(a - base + off + delta) for a in addrs]
out = subprocess.run(['addr2line', '-e', binary, '-i', '-a'] + file_addrs, capture_output=True, text=True).stdout
agg = collections.Counter(); fn = collections.Counter()
blocks = re.split(r'^0x[0-9a-f]+\n', out, flags=re.M)[1:]
for a, blk in zip(addrs, blocks):
    frames = [l for l in blk.split('\n') if l]
    ours = [f for f in frames if ROOT + '/src' in f]
    key = ours[0].replace(ROOT + '/', '').split(' ')[0] if ours else 'other'
    agg[key] += inside[a]
    outer = ours[-1].replace(ROOT + '/', '').split(':')[0] if ours else 'other'
    fn[outer] += inside[a]
print(f"total samples {total}, in binary {sum(inside.values())}")
for k, v in agg.most_common(n):
    print(f"{100*v/total:5.2f}% {k}")
print('--- by outermost file of ours')
for k, v in fn.most_common(15):
    print(f"{100*v/total:5.2f}% {k}")
