#!/usr/bin/env python3
"""Prints figures of one run as `name=value` lines, for a check-values marker in the docs.

  scripts/summary_values.py RUN_DIR NAME=FORMAT ...

FORMAT is a Python f-string over the run's summary.json keys: `{total_time:,.1f}` is the
simulated time with thousands commas and one decimal, `{cubes}` the cube count,
`{motion_plans / 1e6:.1f} million` an expression. The value printed is the formatted text, as
the prose writes it.
A key missing from summary.json, or a bad format, is one line on stderr and exit 2.
"""
import json
import sys
from pathlib import Path


def main(argv):
    if len(argv) < 2:
        print("summary_values: usage: summary_values.py RUN_DIR NAME=FORMAT ...", file=sys.stderr)
        return 2
    path = Path(argv[0]) / "summary.json"
    try:
        summary = json.loads(path.read_text())
    except (OSError, ValueError) as e:
        print(f"summary_values: {path}: {e}", file=sys.stderr)
        return 2
    for arg in argv[1:]:
        name, eq, fmt = arg.partition("=")
        if not eq or not name:
            print(f"summary_values: {arg!r}: expected NAME=FORMAT", file=sys.stderr)
            return 2
        try:
            value = eval("f" + repr(fmt), {"__builtins__": {"round": round, "int": int, "len": len}},
                         summary)
        except (NameError, KeyError, IndexError, ValueError, TypeError, SyntaxError) as e:
            print(f"summary_values: {path}: {name}={fmt}: {type(e).__name__} {e}",
                  file=sys.stderr)
            return 2
        print(f"{name}={value}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
