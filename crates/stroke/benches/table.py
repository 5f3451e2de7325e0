#!/usr/bin/env python3
"""Turn one run of the `expand` criterion benchmark into the BENCHMARKS.md table.

Usage (from the workspace root):
    cargo bench -p strokex-stroke --bench expand | tee /tmp/expand.txt
    python3 crates/stroke/benches/table.py /tmp/expand.txt

Reads the `LINES ...` lines the benchmark prints and criterion's estimates
under target/criterion/, and prints a Markdown table: per set and
tolerance, each stroker's mean time (ms) and line count, and the time
ratio to tiny-skia from the same run.
"""
import json
import os
import re
import sys

ROOT = os.path.join(os.path.dirname(__file__), "..", "..", "..")
CRIT = os.path.join(ROOT, "target", "criterion")
PEERS = ["strokex", "tiny-skia", "kurbo"]


def mean_ms(group, peer, tol):
    for name in (tol, tol.rstrip("0").rstrip(".") if "." in tol else tol):
        p = os.path.join(CRIT, group, peer, name, "new", "estimates.json")
        if os.path.exists(p):
            with open(p) as f:
                return json.load(f)["mean"]["point_estimate"] / 1e6
    return None


def main():
    lines = {}
    with open(sys.argv[1]) as f:
        for line in f:
            m = re.match(r"LINES set=(\S+) stroked_paths=(\d+) tol=(\S+) strokex=(\S+) tiny-skia=(\S+) kurbo=(\S+)", line)
            if m:
                s, paths, tol, a, b, c = m.groups()
                lines[(s, tol)] = (paths, {"strokex": a, "tiny-skia": b, "kurbo": c})
    print("| set | tol px | strokex ms | lines | tiny-skia ms | lines | kurbo ms | lines | strokex / tiny-skia time |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    for (s, tol), (paths, n) in lines.items():
        group = f"expand_{s}"
        t = {p: mean_ms(group, p, tol) for p in PEERS}
        fmt = lambda v: "n/a" if v is None else f"{v:.2f}"
        ratio = "n/a" if not (t["strokex"] and t["tiny-skia"]) else f"{t['strokex'] / t['tiny-skia']:.2f}"
        print(f"| {s} ({paths} stroked paths) | {tol} | {fmt(t['strokex'])} | {n['strokex']} | {fmt(t['tiny-skia'])} | {n['tiny-skia']} | {fmt(t['kurbo'])} | {n['kurbo']} | {ratio} |")


if __name__ == "__main__":
    main()
