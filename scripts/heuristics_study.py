#!/usr/bin/env python3
"""The paper's section 6.1 comparison: with configuration 2 a hundred times slower
(`--rates case2`), the time per cube and the placements with k = 2 under each site heuristic,
mean over seeds. The README's table is this script's output with the defaults.
"""
import json
import statistics
import subprocess
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import study_common  # noqa: E402  (the study scripts' common flags)


def main():
    p = study_common.parser(__doc__, seeds=3, out="out/heuristics-study")
    p.add_argument("--rates", default="case2")
    a = p.parse_args()
    rows = []
    for heuristic in ("quickest", "random", "most"):
        per_cube, k2 = [], []
        for seed in range(1, a.seeds + 1):
            run = Path(a.out) / f"{heuristic}-s{seed}"
            cmd = [a.binary, "assemble", "--shape", a.shape, "--rates", a.rates, "--heuristic",
                   heuristic, "--seed", str(seed), "--out", str(run), "--quiet", "--force"]
            proc = subprocess.run(cmd, capture_output=True, text=True)
            if proc.returncode != 0:
                sys.exit(f"failed ({proc.returncode}): {' '.join(cmd)}\n{proc.stderr}")
            s = json.loads((run / "summary.json").read_text())
            per_cube.append(s["time_per_cube"])
            k2.append(s["configuration_counts"]["k2"])
        rows.append(f"| {heuristic:<13} | {statistics.mean(per_cube):.2f} s{'':7} | "
                    f"{statistics.mean(k2):<21.0f} |")
    print("| `--heuristic` | time per cube | placements with k = 2 |")
    print("|---------------|---------------|-----------------------|")
    print("\n".join(rows))


if __name__ == "__main__":
    main()
