"""Summarises valgrind memcheck logs: errors per process, and those in libscc.

    python3 tools/memcheck_summary.py [--strict] target/memcheck/vg.*.log

An error belongs to libscc when any frame of its stacks lies in libscc.so or in the FMU's
SccLBox.so (the same cdylib, extracted by fmpy into a temporary folder) or names a function
of the `scc` crate. Exit status 1 when any unsuppressed error has such a frame, or, with
`--strict`, when any process reports an unsuppressed error at all; 0 otherwise. (Valgrind's
XML output is not used: a child forked before an exec writes into its parent's XML file.)
"""
import argparse
import collections
import re
import sys

FRAME = re.compile(r"^==\d+==    (at|by) 0x[0-9A-Fa-f]+: (.*)$")
LINE = re.compile(r"^==\d+== (.*)$")
SUMMARY = re.compile(r"ERROR SUMMARY: (\d+) errors from (\d+) contexts \(suppressed: (\d+) from (\d+)\)")
COMMAND = re.compile(r"^==\d+== Command: (.*)$")
# Lines that open a further stack of the same error, not a new error.
SUB_STACK = ("Address 0x", "Block was alloc", "Uninitialised value was created", "Block was free")


def ours(frame):
    return "libscc.so" in frame or "SccLBox.so" in frame or "scc::" in frame


def parse(path):
    """(command, (errors, contexts, suppressed, suppressed contexts) or None, error blocks)."""
    with open(path, errors="replace") as f:
        lines = f.read().splitlines()
    command, summary, blocks = "", None, []
    for i, line in enumerate(lines):
        if m := COMMAND.match(line):
            command = m.group(1)
        if m := SUMMARY.search(line):
            summary = tuple(int(g) for g in m.groups())
        if m := FRAME.match(line):
            if m.group(1) == "at":
                header = LINE.match(lines[i - 1]).group(1).strip() if i and LINE.match(lines[i - 1]) else ""
                if not header.startswith(SUB_STACK) or not blocks:
                    blocks.append({"kind": header, "frames": []})
            if blocks:
                blocks[-1]["frames"].append(m.group(2))
    return command, summary, blocks


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("logs", nargs="+")
    parser.add_argument("--strict", action="store_true", help="fail on any unsuppressed error")
    args = parser.parse_args(argv)
    total = suppressed = in_ours = processes = 0
    kinds = collections.Counter()
    for path in args.logs:
        command, summary, blocks = parse(path)
        if summary is None:
            print(f"{path}: no ERROR SUMMARY (a fork that exec'd an untraced program, or killed): "
                  f"{command[:90]}")
            continue
        processes += 1
        errors, contexts, supp, _ = summary
        total += errors
        suppressed += supp
        mine = [b for b in blocks if any(ours(f) for f in b["frames"])]
        in_ours += len(mine)
        for b in blocks:
            kinds[(b["kind"][:70], b["frames"][0][:90] if b["frames"] else "?")] += 1
        print(f"{path}: {errors} errors from {contexts} contexts, {supp} suppressed, "
              f"{len(mine)} contexts with a libscc frame: {command[:90]}")
        for b in mine:
            print("  libscc:", b["kind"])
            for frame in b["frames"][:12]:
                print("     ", frame)
    print(f"total over {processes} processes: {total} errors, {suppressed} suppressed, "
          f"{in_ours} contexts with a libscc frame")
    for (kind, frame), n in kinds.most_common(10):
        print(f"  {n} x {kind} at {frame}")
    return 1 if in_ours or (args.strict and total) else 0


if __name__ == "__main__":
    sys.exit(main())
