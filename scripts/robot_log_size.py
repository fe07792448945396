#!/usr/bin/env python3
"""The size of a swarm's event log, and how much of it is the robots' traffic.

Runs `swarmbuild swarm --shape SHAPE --robots N --seed SEED` for each N and prints, per run, the
bytes of events.lcm and the events and bytes per channel (an LCM event log: per event a 4-byte
sync word, 8-byte event number, 8-byte timestamp, 4-byte channel length, 4-byte data length,
then the channel and the data). The figures of docs/viewing.md come from

    scripts/robot_log_size.py --robots 100 1000
"""
import argparse
import collections
import os
import struct
import subprocess
import sys


def channel_sizes(path):
    sizes = collections.defaultdict(lambda: [0, 0])
    with open(path, "rb") as f:
        data = f.read()
    pos = 0
    while pos < len(data):
        sync, _, _, clen, dlen = struct.unpack_from(">IqqII", data, pos)
        if sync != 0xEDA1DA01:
            sys.exit(f"{path}: byte {pos}: not an LCM event")
        channel = data[pos + 28:pos + 28 + clen].decode()
        size = 28 + clen + dlen
        sizes[channel][0] += 1
        sizes[channel][1] += size
        pos += size
    return sizes, len(data)


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--binary", default="build/bin/swarmbuild")
    p.add_argument("--shape", default="hand")
    p.add_argument("--seed", default="1")
    p.add_argument("--robots", type=int, nargs="+", default=[100, 1000])
    p.add_argument("--out", default="out/robot_log_size")
    args = p.parse_args()
    print(f"| robots | events.lcm | robot states | robot routes | robot share |")
    print(f"|-------:|-----------:|-------------:|-------------:|------------:|")
    for n in args.robots:
        out = os.path.join(args.out, f"robots{n}")
        subprocess.run([args.binary, "swarm", "--shape", args.shape, "--robots", str(n), "--seed",
                        args.seed, "--out", out, "--quiet", "--force"], check=True,
                       stdout=subprocess.DEVNULL)
        sizes, total = channel_sizes(os.path.join(out, "events.lcm"))
        states = sizes["SWARMBUILD_ROBOT_STATE"]
        routes = sizes["SWARMBUILD_ROBOT_ROUTE"]
        share = (states[1] + routes[1]) / total
        print(f"| {n} | {total / 1e6:.2f} MB | {states[0]:,} ({states[1] / 1e6:.2f} MB) | "
              f"{routes[0]:,} ({routes[1] / 1e6:.2f} MB) | {share:.0%} |")


if __name__ == "__main__":
    main()
