"""Summarises valgrind memcheck logs: errors per process, and those with a libscc frame.

    python3 tools/memcheck_summary.py target/memcheck/vg.*.log

A frame belongs to libscc when it lies in libscc.so or in the FMU's SccLBox.so (the same
cdylib, extracted by fmpy into a temporary folder) or names a function of the `scc` crate.
Exit status 1 when any error (after suppressions) has such a frame, or when a log reports
errors at all and `--strict` is given; 0 otherwise.
"""
import argparse
import collections
import re
import sys

ERROR_START = re.compile(r"^==(\d+)== (Invalid|Conditional|Use of uninitialised|Syscall param|"
                         r"Mismatched|Source and destination|Argument|\d+ bytes in \d+ blocks are definitely)")
FRAME = re.compile(r"^==\d+==    (?:at|by) 0x[0-9A-F]+: (.*)$")
SUMMARY = re.compile(r"ERROR SUMMARY: (\d+) errors from (\d+) contexts \(suppressed: (\d+) from (\d+)\)")
COMMAND = re.compile(r"^==\d+== Command: (.*)$")


def ours(frame):
    return "libscc.so" in frame or "SccLBox.so" in frame or "scc::" in frame


def parse(path):
    with open(path, errors="replace") as f:
        lines = f.read().splitlines()
    command, summary, blocks, block = "", None, [], None
    for line in lines:
        if m := COMMAND.match(line):
            command = m.group(1)
        if m := SUMMARY.search(line):
            summary = tuple(int(g) for g in m.groups())
        if ERROR_START.match(line):
            block = {"kind": line.split("== ", 1)[1], "frames": []}
            blocks.append(block)
        elif block is not None and (m := FRAME.match(line)):
            block["frames"].append(m.group(1))
        elif block is not None and line.rstrip().endswith("=="):
            block = None
    return command, summary, blocks


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("logs", nargs="+")
    parser.add_argument("--strict", action="store_true", help="fail on any unsuppressed error")
    args = parser.parse_args(argv)
    total = suppressed = in_ours = 0
    top_frames = collections.Counter()
    for path in args.logs:
        command, summary, blocks = parse(path)
        if summary is None:
            print(f"{path}: no ERROR SUMMARY (process killed or still running?): {command[:90]}")
            continue
        errors, contexts, supp, _ = summary
        total += errors
        suppressed += supp
        mine = [b for b in blocks if any(ours(f) for f in b["frames"])]
        in_ours += len(mine)
        for b in blocks:
            top_frames[(b["kind"][:60], b["frames"][0] if b["frames"] else "?")] += 1
        print(f"{path}: {errors} errors from {contexts} contexts, {supp} suppressed, "
              f"{len(mine)} contexts with a libscc frame: {command[:90]}")
        for b in mine:
            print("  libscc:", b["kind"])
            for frame in b["frames"][:12]:
                print("     ", frame)
    print(f"total: {total} errors, {suppressed} suppressed, {in_ours} contexts with a libscc frame")
    for (kind, frame), n in top_frames.most_common(10):
        print(f"  {n} x {kind} at {frame}")
    return 1 if in_ours or (args.strict and total) else 0


if __name__ == "__main__":
    sys.exit(main())
