"""python -m scc_sweep {lbox, plot, calibrate} ... (see docs/SWEEPS.md)."""
import sys

COMMANDS = {
    "lbox": "a sweep of L-box runs over inputs and parameters",
    "plot": "the workability map of a sweep's results",
    "calibrate": "(tau_y, eta) of mixes from their slump-flow tests, as parallel tasks",
}


def main(argv=None):
    argv = sys.argv[1:] if argv is None else list(argv)
    if not argv or argv[0] not in COMMANDS:
        print("usage: python -m scc_sweep {" + ",".join(COMMANDS) + "} ...\n"
              + "\n".join(f"  {name:10} {text}" for name, text in COMMANDS.items()), file=sys.stderr)
        return 0 if argv and argv[0] in ("-h", "--help") else 2
    command, rest = argv[0], argv[1:]
    if command == "lbox":
        from .lbox import main as run
    elif command == "plot":
        from .plot import main as run
    else:
        from .calibrate import main as run
    return run(rest)


if __name__ == "__main__":
    sys.exit(main())
