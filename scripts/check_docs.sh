#!/usr/bin/env bash
# Checks that the figures printed in README.md and docs/*.md are what their commands print now.
#
# A checked figure block is marked in the Markdown by a comment naming the command that makes it,
# run from the repository root:
#
#   <!-- check: build/bin/swarmbuild assemble --shape wall --seed 1 --out out/x --force -->
#   ```text
#   $ swarmbuild assemble --shape wall ...      (lines starting "$ " are not compared)
#   ...what the command prints...
#   ```
#
# The block is the fenced block right after the comment, or, if no fence follows, the lines up to
# the next blank line (a Markdown table). Its lines must equal the command's output lines, in
# order, after masking wall-clock figures (a number next to "wall" or "ms", and "<n> s wall"
# forms) on both sides. `check-slow:` marks a block whose command takes minutes: it is rerun only
# with --all.
#
#   scripts/check_docs.sh [--all] [--list] [FILE.md ...]
# Exit 0 if every checked block matches, 1 if some block is stale (each mismatch printed with its
# file, line and the first line that differs), 2 for a bad marker or a command that failed.
set -euo pipefail
cd "$(dirname "$0")/.."
exec python3 - "$@" <<'EOF'
import re
import subprocess
import sys
from pathlib import Path

MARK = re.compile(r"^<!--\s*check(-slow)?:\s*(.*?)\s*-->\s*$")
# Wall-clock figures: "0.31 s wall", "wall 0.31 s", "wall_seconds": 0.3, "12 ms", "(0.3 s)" after
# the word wall, and durations in a progress line.
WALL = [
    (re.compile(r"\d+(\.\d+)?(e[-+]?\d+)?\s*(s|ms|min)\s+wall"), "<wall>"),
    (re.compile(r"wall(\s+time)?[:=]?\s*\d+(\.\d+)?(e[-+]?\d+)?\s*(s|ms|min)?"), "<wall>"),
    (re.compile(r'"wall_seconds":\s*[0-9.e+-]+'), '"wall_seconds": <wall>'),
    (re.compile(r"\d+(\.\d+)?\s*ms\b"), "<ms>"),
    (re.compile(r"\d+(\.\d+)?x simulated time"), "<speed>x simulated time"),
]


def mask(line):
    line = line.rstrip()
    for pattern, repl in WALL:
        line = pattern.sub(repl, line)
    return line


def blocks(path):
    lines = path.read_text().splitlines()
    for i, line in enumerate(lines):
        m = MARK.match(line.strip())
        if not m:
            continue
        slow, command = bool(m.group(1)), m.group(2)
        if not command:
            sys.exit(f"check_docs: {path}:{i + 1}: a check marker without a command")
        j = i + 1
        body = []
        if j < len(lines) and lines[j].startswith("```"):
            j += 1
            while j < len(lines) and not lines[j].startswith("```"):
                body.append(lines[j])
                j += 1
            if j == len(lines):
                sys.exit(f"check_docs: {path}:{i + 1}: the fenced block after the marker never ends")
        else:
            while j < len(lines) and lines[j].strip():
                body.append(lines[j])
                j += 1
        if not body:
            sys.exit(f"check_docs: {path}:{i + 1}: no figure block after the marker")
        yield i + 1, slow, command, [b for b in body if not b.startswith("$ ")]


def main(argv):
    run_all = "--all" in argv
    list_only = "--list" in argv
    files = [Path(a) for a in argv if not a.startswith("--")]
    if not files:
        files = [Path("README.md")] + sorted(Path("docs").glob("*.md"))
    stale = checked = skipped = 0
    for path in files:
        if not path.exists():
            print(f"check_docs: {path}: no such file", file=sys.stderr)
            return 2
        for line_no, slow, command, want in blocks(path):
            if list_only:
                print(f"{path}:{line_no}: {'slow ' if slow else ''}{command}")
                continue
            if slow and not run_all:
                skipped += 1
                continue
            proc = subprocess.run(["bash", "-c", command], capture_output=True, text=True)
            if proc.returncode != 0:
                last = (proc.stderr.strip().splitlines() or ["no message"])[-1]
                print(f"check_docs: {path}:{line_no}: `{command}` exited {proc.returncode}: {last}",
                      file=sys.stderr)
                return 2
            got = [mask(g) for g in proc.stdout.splitlines() if g.strip()]
            exp = [mask(w) for w in want if w.strip()]
            checked += 1
            if got == exp:
                continue
            stale += 1
            k = next((k for k in range(max(len(got), len(exp)))
                      if k >= len(got) or k >= len(exp) or got[k] != exp[k]), 0)
            print(f"{path}:{line_no}: stale: `{command}`")
            print(f"  doc:  {exp[k] if k < len(exp) else '(no more lines)'}")
            print(f"  now:  {got[k] if k < len(got) else '(no more lines)'}")
    if not list_only:
        print(f"check_docs: {checked} figure blocks checked, {stale} stale"
              + (f", {skipped} slow ones skipped (--all runs them)" if skipped else ""))
    return 1 if stale else 0


sys.exit(main(sys.argv[1:]))
EOF
