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
# order, after masking wall-clock figures (a number next to "wall" or "ms", "<n> s wall" forms,
# and the cells of a table column whose header names "wall", "CPU" or "memory") on both sides;
# blank lines are not compared. `check-slow:` marks a block whose command takes minutes: it is rerun only with --all.
#
# A page that a script writes whole (docs/paper-results.md, docs/swarm-results.md) carries a
# file marker instead, anywhere in it (the script writes it into the page):
#
#   <!-- check-file-slow: scripts/swarm_results.sh --doc {out} -->
#
# The command must name `{out}`: it is replaced by a temporary file, which the command writes,
# and that file must equal the page as committed, line by line, masked as above. In such a page
# a comment `<!-- wall-clock -->` marks the block after it (as for a check marker) as timings of
# the machine that ran it: that block is left out on both sides. `check-file:` is the quick
# form, `check-file-slow:` the one rerun only with --all.
#
# A number in prose is checked by a values marker before its paragraph (the lines up to the next
# blank line, or the fenced block right after the marker):
#
#   <!-- check-values: scripts/some_figures.sh -->
#   Without a lease, 38 of 40 runs reached a dead state.
#
# The command prints `name=value` lines (blank lines ignored), and every value must appear in the
# paragraph as written, as a whole number: `38` is not found in `380` or `3.8`. Line breaks in the
# paragraph count as spaces. `check-values-slow:` is the form rerun only with --all.
#
# A block of timings elsewhere (a benchmark's table) names its command with
# `<!-- wall-clock: CMD -->`: the marker and its block are checked for form and listed, never
# compared, since no two runs give the same times. Any other comment that starts with `check` or
# `wall-clock` is a bad marker.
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
import tempfile
from pathlib import Path

MARK = re.compile(r"^<!--\s*(check(-file|-values)?(-slow)?|wall-clock):\s*(.*?)\s*-->\s*$")
# What looks meant as a marker: a misspelt one is an error, not a block silently left unchecked.
MARKISH = re.compile(r"^<!--\s*(check|wall-clock)\b")
WALL_CLOCK = re.compile(r"^<!--\s*wall-clock\s*-->\s*$")
# Wall-clock figures: "0.31 s wall", "wall 0.31 s", "wall_seconds": 0.3, "12 ms", "(0.3 s)" after
# the word wall, "24.6 min of wall time", and durations in a progress line.
WALL = [
    (re.compile(r"\d+(\.\d+)?(e[-+]?\d+)?\s*(s|ms|min)\s+(of\s+)?wall"), "<wall>"),
    (re.compile(r"wall(\s+time)?[:=]?\s*\d+(\.\d+)?(e[-+]?\d+)?\s*(s|ms|min)?"), "<wall>"),
    (re.compile(r'"wall_seconds":\s*[0-9.e+-]+'), '"wall_seconds": <wall>'),
    (re.compile(r'"(cpu_seconds|peak_rss_mib)":\s*[0-9.e+-]+'), r'"\1": <measured>'),
    (re.compile(r"\d+(\.\d+)?\s*ms\b"), "<ms>"),
    (re.compile(r"\d+(\.\d+)?x simulated time"), "<speed>x simulated time"),
]


def mask(line):
    line = line.rstrip()
    for pattern, repl in WALL:
        line = pattern.sub(repl, line)
    return line


def mask_tables(lines):
    """Lines with the cells of every table column whose header names "wall", "CPU" or "memory"
    (measurements, never the same twice) masked."""
    out, wall_columns = [], None
    for line in lines:
        row = line.strip()
        if not row.startswith("|"):
            wall_columns = None
        elif wall_columns is None:  # a table's header
            wall_columns = {i for i, c in enumerate(row.strip("|").split("|"))
                            if any(w in c.lower() for w in ("wall", "cpu", "memory"))}
        elif wall_columns:
            cells = row.strip("|").split("|")
            line = "|" + "|".join("<wall>" if i in wall_columns else c
                                  for i, c in enumerate(cells)) + "|"
        out.append(line)
    return out


def bad_marker(text):
    """A marker or block that cannot be checked: one line on stderr, exit 2."""
    print(f"check_docs: {text}", file=sys.stderr)
    sys.exit(2)


def block_after(lines, i, where):
    """The figure block after line i (0-based): (its lines, the index just past it)."""
    j = i + 1
    body = []
    if j < len(lines) and lines[j].startswith("```"):
        j += 1
        while j < len(lines) and not lines[j].startswith("```"):
            body.append(lines[j])
            j += 1
        if j == len(lines):
            bad_marker(f"{where}: the fenced block after the marker never ends")
        j += 1
    else:
        while j < len(lines) and lines[j].strip():
            body.append(lines[j])
            j += 1
    if not body:
        bad_marker(f"{where}: no figure block after the marker")
    return body, j


def blocks(path):
    """Each marker of a file: (line, kind, slow?, command, the block's lines).

    kind is "block" (compared), "values" (a paragraph holding the values the command prints),
    "file" (a whole page, compared) or "wall-clock" (never run)."""
    lines = path.read_text().splitlines()
    fence = 0  # the backticks of the open code fence: a marker shown inside one is an example
    for i, line in enumerate(lines):
        ticks = len(line) - len(line.lstrip("`"))
        if ticks >= 3:
            if not fence:
                fence = ticks
            elif ticks >= fence and not line.strip("`").strip():
                fence = 0
            continue
        if fence:
            continue
        where = f"{path}:{i + 1}"
        m = MARK.match(line.strip())
        if not m:
            if MARKISH.match(line.strip()) and not WALL_CLOCK.match(line.strip()):
                bad_marker(f"{where}: a bad marker: {line.strip()} (expected "
                         "<!-- check: CMD -->, check-slow:, check-values:, check-values-slow:, "
                         "check-file:, check-file-slow: or wall-clock:)")
            continue
        timing = m.group(1) == "wall-clock"
        whole, slow, command = m.group(2) == "-file", bool(m.group(3)), m.group(4)
        if not command:
            bad_marker(f"{where}: a check marker without a command")
        if whole:
            if "{out}" not in command:
                bad_marker(f"{where}: a check-file command must name {{out}}, the file "
                         "it writes")
            yield i + 1, "file", slow, command, None
            continue
        body, _ = block_after(lines, i, where)
        if m.group(2) == "-values":
            yield i + 1, "values", slow, command, body
            continue
        yield (i + 1, "wall-clock" if timing else "block", slow, command,
               [b for b in body if not b.startswith("$ ")])


def page_lines(text, where):
    """A whole page's lines to compare, numbered, less its wall-clock blocks and blank lines."""
    lines = mask_tables(text.splitlines())
    kept = []
    i = 0
    while i < len(lines):
        if WALL_CLOCK.match(lines[i].strip()):
            _, i = block_after(lines, i, f"{where}:{i + 1}")
            continue
        if lines[i].strip():
            kept.append((i + 1, mask(lines[i])))
        i += 1
    return kept


def run(command, where):
    proc = subprocess.run(["bash", "-c", command], capture_output=True, text=True)
    if proc.returncode != 0:
        last = (proc.stderr.strip().splitlines() or ["no message"])[-1]
        print(f"check_docs: {where}: `{command}` exited {proc.returncode}: {last}",
              file=sys.stderr)
        return None
    return proc.stdout


def first_difference(got, exp):
    return next((k for k in range(max(len(got), len(exp)))
                 if k >= len(got) or k >= len(exp) or got[k] != exp[k]), 0)


def check_block(path, line_no, command, want):
    """None if the command failed, else True when its output is the block."""
    out = run(command, f"{path}:{line_no}")
    if out is None:
        return None
    got = [mask(g) for g in mask_tables(out.splitlines()) if g.strip()]
    exp = [mask(w) for w in mask_tables(want) if w.strip()]
    if got == exp:
        return True
    k = first_difference(got, exp)
    print(f"{path}:{line_no}: stale: `{command}`")
    print(f"  doc:  {exp[k] if k < len(exp) else '(no more lines)'}")
    print(f"  now:  {got[k] if k < len(got) else '(no more lines)'}")
    return False


def check_values(path, line_no, command, paragraph):
    """As check_block, for a values marker: every value the command prints is in the paragraph."""
    out = run(command, f"{path}:{line_no}")
    if out is None:
        return None
    text = " ".join(p.strip() for p in paragraph)
    values = []
    for row in out.splitlines():
        if not row.strip():
            continue
        name, eq, value = row.partition("=")
        if not eq or not name.strip() or not value.strip():
            print(f"check_docs: {path}:{line_no}: `{command}` printed {row.strip()!r}, expected "
                  "name=value", file=sys.stderr)
            return None
        values.append((name.strip(), value.strip()))
    if not values:
        print(f"check_docs: {path}:{line_no}: `{command}` printed no values", file=sys.stderr)
        return None
    # A whole number: no digit, decimal point or thousands comma of a longer one on either side.
    missing = [(n, v) for n, v in values
               if not re.search(r"(?<![0-9.,])" + re.escape(v) + r"(?![0-9]|[.,][0-9])", text)]
    for name, value in missing:
        print(f"{path}:{line_no}: stale value: `{command}`")
        print(f"  now:  {name}={value}, not in the paragraph at {path}:{line_no + 1}")
    return not missing


def check_file(path, line_no, command):
    """As check_block, for a marker whose command writes the whole page to {out}."""
    exp = page_lines(path.read_text(), path)  # a bad wall-clock marker fails before the run
    with tempfile.TemporaryDirectory(prefix="check_docs.") as tmp:
        written = Path(tmp) / path.name
        cmd = command.replace("{out}", str(written))
        if run(cmd, f"{path}:{line_no}") is None:
            return None
        if not written.exists():
            print(f"check_docs: {path}:{line_no}: `{command}` wrote no file at {{out}}",
                  file=sys.stderr)
            return None
        got = page_lines(written.read_text(), written)
    if [g for _, g in got] == [e for _, e in exp]:
        return True
    k = first_difference([g for _, g in got], [e for _, e in exp])
    at = f"{path}:{exp[k][0]}" if k < len(exp) else f"{path}: after its last line"
    print(f"{path}:{line_no}: stale page: `{command}`")
    print(f"  doc ({at}):  {exp[k][1] if k < len(exp) else '(no more lines)'}")
    print(f"  now:  {got[k][1] if k < len(got) else '(no more lines)'}")
    return False


def main(argv):
    run_all = "--all" in argv
    list_only = "--list" in argv
    for a in argv:
        if a.startswith("--") and a not in ("--all", "--list"):
            print(f"check_docs: unknown option {a}: expected --all, --list or FILE.md",
                  file=sys.stderr)
            return 2
    files = [Path(a) for a in argv if not a.startswith("--")]
    if not files:
        files = [Path("README.md")] + sorted(Path("docs").glob("*.md"))
    stale = checked = skipped = timings = 0
    for path in files:
        if not path.exists():
            print(f"check_docs: {path}: no such file", file=sys.stderr)
            return 2
        for line_no, kind, slow, command, want in blocks(path):
            if list_only:
                tag = ("slow " if slow else "") + ("" if kind == "block" else kind + " ")
                print(f"{path}:{line_no}: {tag}{command}")
                continue
            if kind == "wall-clock":
                timings += 1
                continue
            if slow and not run_all:
                skipped += 1
                continue
            if kind == "file":
                ok = check_file(path, line_no, command)
            elif kind == "values":
                ok = check_values(path, line_no, command, want)
            else:
                ok = check_block(path, line_no, command, want)
            if ok is None:
                return 2
            checked += 1
            stale += 0 if ok else 1
    if not list_only:
        print(f"check_docs: {checked} figure blocks checked, {stale} stale"
              + (f", {skipped} slow ones skipped (--all runs them)" if skipped else "")
              + (f", {timings} wall-clock blocks not compared" if timings else ""))
    return 1 if stale else 0


sys.exit(main(sys.argv[1:]))
EOF
