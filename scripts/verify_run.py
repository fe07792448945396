#!/usr/bin/env python3
"""Checks a swarm (or async) run from its files alone, independently of the program.

  scripts/verify_run.py DIR [DIR ...]

Reads DIR/target.xyz and DIR/placements.csv and replays every placement with a plain
implementation of the lattice rules (DESIGN.md section 1): the cell is in the target and
empty, it is insertable (for no axis are both neighbours occupied, the ground counting as
occupied), it touches the ground or a cube, and a free path leads to it from outside the
target's box. Then it looks for a dead state in the final one: an unfilled target cell on a
lattice line between two filled cells (or a filled cell and the ground) with only unfilled
target cells between them, which can never be completed. Exit 1 if any run breaks a rule or
is found dead, with one line per problem. Cells that DIR/summary.json lists as
unbuildable_cells (given up under robots that stalled there for good) leave the target first.
"""
import json
import sys
from collections import deque
from pathlib import Path

FACES = [(1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, -1, 0), (0, 0, 1), (0, 0, -1)]


def read_target(path):
    cells = set()
    for line in path.read_text().splitlines():
        line = line.split("#", 1)[0].strip()
        if not line:
            continue
        x, y, z = (int(v) for v in line.replace(",", " ").split())
        cells.add((x, y, z))
    return cells


def occupied(built, c):
    return c[2] < 0 or c in built


def add(c, d):
    return (c[0] + d[0], c[1] + d[1], c[2] + d[2])


def reachable(built, c, lo, hi):
    seen, queue = {c}, deque([c])
    while queue:
        x = queue.popleft()
        if any(x[i] < lo[i] or x[i] > hi[i] for i in range(3)):
            return True
        for d in FACES:
            n = add(x, d)
            if n[2] >= 0 and n not in built and n not in seen:
                seen.add(n)
                queue.append(n)
    return False


def verify(run):
    target = read_target(run / "target.xyz")
    summary = run / "summary.json"
    if summary.exists():
        target -= {tuple(c) for c in json.loads(summary.read_text()).get("unbuildable_cells", [])}
    lo = tuple(min(c[i] for c in target) for i in range(3))
    hi = tuple(max(c[i] for c in target) for i in range(3))
    built, problems = set(), []
    lines = (run / "placements.csv").read_text().splitlines()
    for line in lines[1:]:
        f = line.split(",")
        step, c = f[0], (int(f[2]), int(f[3]), int(f[4]))
        why = None
        if c not in target:
            why = "not in the target"
        elif c in built:
            why = "already filled"
        elif any(occupied(built, add(c, FACES[2 * a])) and occupied(built, add(c, FACES[2 * a + 1]))
                 for a in range(3)):
            why = "not insertable"
        elif not any(occupied(built, add(c, d)) for d in FACES):
            why = "touches nothing"
        elif not reachable(built, c, lo, hi):
            why = "unreachable from outside"
        if why:
            problems.append(f"{run}: step {step} at {c}: {why}")
        built.add(c)
    # A dead state: a line gap anywhere in the final state.
    for c in built:
        for d in FACES:
            n, gap = add(c, d), 0
            while n in target and n not in built:
                n, gap = add(n, d), gap + 1
            if gap and occupied(built, n):
                problems.append(f"{run}: dead: {gap} unfilled cell(s) between {c} and {n}")
                break
    complete = built == target
    return problems, complete, len(built), len(target)


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    bad = 0
    for arg in sys.argv[1:]:
        problems, complete, placed, total = verify(Path(arg))
        for p in problems[:10]:
            print(p)
        bad += len(problems)
        print(f"{arg}: {placed} of {total} placed, {'complete' if complete else 'incomplete'}, "
              f"{len(problems)} problem(s)")
    sys.exit(1 if bad else 0)


if __name__ == "__main__":
    main()
