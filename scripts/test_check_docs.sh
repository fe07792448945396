#!/usr/bin/env bash
# ctest check_docs: scripts/check_docs.sh on temporary Markdown files. A block that matches its
# command passes, a stale one fails (exit 1) naming its file and line, a whole page is compared
# less its wall-clock blocks, and each bad marker (no command, no block, an unterminated fence, a
# check-file without {out}, a misspelt marker) exits 2 with one line naming where. Needs no build.
#   scripts/test_check_docs.sh
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
tmp=$(mktemp -d "${TMPDIR:-/tmp}/test-check-docs.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
failed=0
bad() {
  echo "FAILED: $*"
  failed=1
}

# expect NAME CODE PATTERN: runs check_docs.sh on $tmp/NAME.md; its exit code must be CODE and
# its output (stdout and stderr) must hold PATTERN (a fixed string).
expect() {
  local name=$1 want=$2 pattern=$3 code=0
  "$root/scripts/check_docs.sh" "${@:4}" "$tmp/$name.md" >"$tmp/$name.out" 2>&1 || code=$?
  if [ "$code" != "$want" ] || ! grep -qF -- "$pattern" "$tmp/$name.out"; then
    bad "$name: exit $code (expected $want), output without '$pattern':"
    sed 's/^/    /' "$tmp/$name.out"
  fi
}

# A matching block: a fence with a "$ " line (not compared), a wall-clock figure masked, and a
# table whose "wall" column is masked. A marker shown inside a four-backtick fence is an example, not a marker.
cat >"$tmp/match.md" <<'MD'
# A page

<!-- check: printf 'result 42\ncomplete in 0.31 s wall\n' -->
```text
$ some-command --flag
result 42
complete in 9.99 s wall
```

<!-- check: printf '| a | b | wall s |\n|---|---|---|\n| 1 | 2 | 0.4 |\n' -->
| a | b | wall s |
|---|---|---|
| 1 | 2 | 3.7 |

````text
<!-- check: false -->
```text
anything
```
````

<!-- wall-clock: false -->
| timing, s |
|---|
| 0.123 |
MD
expect match 0 "2 figure blocks checked, 0 stale, 1 wall-clock blocks not compared"

# A stale block: the file and line of its marker, the line in the doc and the line now.
cat >"$tmp/stale.md" <<'MD'
Intro.

<!-- check: printf 'result 43\n' -->
```text
result 42
```
MD
expect stale 1 "$tmp/stale.md:3: stale: \`printf 'result 43\\n'\`"
grep -qF "doc:  result 42" "$tmp/stale.out" && grep -qF "now:  result 43" "$tmp/stale.out" ||
  bad "stale: the differing lines are not shown: $(cat "$tmp/stale.out")"

# Slow blocks run only with --all; --list names every marker.
cat >"$tmp/slow.md" <<'MD'
<!-- check-slow: printf 'x\n' -->
```text
y
```
MD
expect slow 0 "0 figure blocks checked, 0 stale, 1 slow ones skipped"
expect slow 1 "$tmp/slow.md:1: stale" --all
expect slow 0 "$tmp/slow.md:1: slow printf 'x\n'" --list

# A whole page: the command writes it to {out}; its wall-clock blocks are left out, and a
# difference is named by the page's own line.
cat >"$tmp/page.md" <<'MD'
# Generated
<!-- check-file: sed -e 's/0\.5/0.7/' -e 's/^ours 1$/ours OURS/' GEN >{out} -->

<!-- wall-clock -->
| shape | s |
|---|---|
| wall | 0.5 |

ours 1
MD
sed "s|GEN|$tmp/page.md|" "$tmp/page.md" >"$tmp/page.tmp" && mv "$tmp/page.tmp" "$tmp/page.md"
expect page 1 "$tmp/page.md:9):  ours 1"
sed -i 's/ours OURS/ours 1/' "$tmp/page.md" # the command now writes the page less its timing
expect page 0 "1 figure blocks checked, 0 stale"

# Values in prose: each value the command prints is in the paragraph after the marker, as a whole
# number (across its line breaks); a stale one names the file and line, and a longer number that
# holds it does not count.
cat >"$tmp/values.md" <<'MD'
Intro.

<!-- check-values: printf 'dead=38\nruns=40\nsize=264 KB\n' -->
Without a lease, 38 of 40 runs reached a dead state; the log is 264
KB.

<!-- check-values: printf 'dead=38\n' -->
Without a lease, 380 runs and 3.8 and 38.5 and 1,038.

<!-- check-values-slow: printf 'x=1\n' -->
Nothing: 2.
MD
expect values 1 "$tmp/values.md:7: stale value: \`printf 'dead=38\\n'\`"
grep -qF "now:  dead=38, not in the paragraph at $tmp/values.md:8" "$tmp/values.out" ||
  bad "values: the missing value is not named: $(cat "$tmp/values.out")"
grep -qF "values.md:3: stale" "$tmp/values.out" && bad "values: a matching paragraph failed"
sed -i '8d' "$tmp/values.md"
sed -i '7a Without a lease, 38 of them.' "$tmp/values.md"
expect values 0 "2 figure blocks checked, 0 stale, 1 slow ones skipped"
expect values 1 "$tmp/values.md:10: stale value" --all
expect values 0 "$tmp/values.md:3: values printf" --list
printf '<!-- check-values: echo 38 -->\n38 runs.\n' >"$tmp/novalue.md"
expect novalue 2 "$tmp/novalue.md:1: \`echo 38\` printed '38', expected name=value"
printf '<!-- check-values: true -->\n38 runs.\n' >"$tmp/empty.md"
expect empty 2 "$tmp/empty.md:1: \`true\` printed no values"

# A command that fails is exit 2 with its last line of stderr.
printf '<!-- check: echo broken >&2; exit 3 -->\n```text\nx\n```\n' >"$tmp/fails.md"
expect fails 2 "$tmp/fails.md:1: \`echo broken >&2; exit 3\` exited 3: broken"

# Bad markers: each one line naming the file and line, exit 2, nothing run.
printf 'a\n\n<!-- check:   -->\n```text\nx\n```\n' >"$tmp/nocommand.md"
expect nocommand 2 "$tmp/nocommand.md:3: a check marker without a command"
printf '<!-- check: true -->\n\ntext\n' >"$tmp/noblock.md"
expect noblock 2 "$tmp/noblock.md:1: no figure block after the marker"
printf '<!-- check: true -->\n```text\nx\n' >"$tmp/unterminated.md"
expect unterminated 2 "$tmp/unterminated.md:1: the fenced block after the marker never ends"
printf 'x\n<!-- check-file-slow: scripts/make_page.sh -->\n' >"$tmp/noout.md"
expect noout 2 "$tmp/noout.md:2: a check-file command must name {out}"
printf '<!-- check-fast: true -->\n| a |\n' >"$tmp/misspelt.md"
expect misspelt 2 "$tmp/misspelt.md:1: a bad marker: <!-- check-fast: true -->"
printf '# a\n<!-- wall-clock -->\n\nx\n' >"$tmp/nowallblock.md"
printf '<!-- check-file: cp %s {out} -->\n' "$tmp/nowallblock.md" >>"$tmp/nowallblock.md"
expect nowallblock 2 "$tmp/nowallblock.md:2: no figure block after the marker"
for f in nocommand noblock unterminated noout misspelt; do
  [ "$(wc -l <"$tmp/$f.out")" = 1 ] || bad "$f: more than one line: $(cat "$tmp/$f.out")"
done

# An unknown option.
code=0
"$root/scripts/check_docs.sh" --fast "$tmp/match.md" >"$tmp/opt.out" 2>&1 || code=$?
[ "$code" = 2 ] && grep -qF "unknown option --fast" "$tmp/opt.out" ||
  bad "--fast: exit $code, $(cat "$tmp/opt.out")"

[ "$failed" = 0 ] && echo "ok: check_docs.sh passes matching blocks, names stale ones, refuses bad markers"
exit "$failed"
