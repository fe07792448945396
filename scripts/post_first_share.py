#!/usr/bin/env python3
"""How often Algorithm 1 builds frame_post's post first, in each world (docs/planar.md).

Runs `swarmbuild plan --world W --shape frame_post --samples 20000 --seed 1` for the planar and
the 3-D world and counts the samples whose first placement (the cube removed last) is a cube of
the post: a cube of maps/frame_post.xyz off the border of its bounding box. Prints `name=value`
lines for a check-values marker: the count and its share of the samples.
  scripts/post_first_share.py [--binary build/bin/swarmbuild]
"""
import json
import subprocess
import sys
from pathlib import Path

binary = sys.argv[2] if len(sys.argv) > 2 and sys.argv[1] == "--binary" else "build/bin/swarmbuild"
cells = [tuple(map(int, line.split())) for line in Path("maps/frame_post.xyz").read_text().splitlines()
         if line.strip() and not line.startswith("#")]
xs, ys = [c[0] for c in cells], [c[1] for c in cells]
post = {c[:2] for c in cells if min(xs) < c[0] < max(xs) and min(ys) < c[1] < max(ys)}
for world in ("planar", "3d"):
    out = subprocess.run([binary, "plan", "--world", world, "--shape", "frame_post", "--samples",
                          "20000", "--seed", "1"], capture_output=True, text=True, check=True)
    plan = json.loads(out.stdout)
    first = sum(c["count"] for c in plan["candidates"] if (c["x"], c["y"]) in post)
    print(f"{world}={first} ({100 * first / plan['samples']:.1f} %)")
