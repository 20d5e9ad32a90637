#!/usr/bin/env python3
"""Throughput and peak memory of `graspq rank` against the number of candidates (issue 21).

For each size N it writes N seeded random 3-contact contact sets (positions on a 5 cm sphere, inward
normals, mu = 0.5, 4-edge cones: the generator of tests/apps/rank_scale_cli_test.cc) as JSON Lines and
ranks them with Q_S in three modes in the same run:
  stream   --stream PREFIX           (scored stream, nothing kept)
  top100   --stream PREFIX --top 100 (bounded heap as well)
  keep_all no --stream, no --top     (the ranked list of every candidate, as before streaming)
and reports wall time, candidates/s and the child's peak RSS (wait4 rusage). The ratio keep_all / stream
of the peak RSS shows what streaming saves.

Usage: python3 bench/rank_scale.py [--graspq build/bin/graspq] [--sizes 1000,10000,100000] [--threads 2]
                                    [--modes stream,top100,keep_all] [--measures Q_S]
"""
import argparse
import json
import math
import os
import random
import subprocess
import sys
import tempfile
import time


def write_candidates(n, path):
    rng = random.Random(11)
    with open(path, "w") as out:
        for i in range(n):
            contacts = []
            for _ in range(3):
                v = [rng.gauss(0, 1) for _ in range(3)]
                norm = math.sqrt(sum(x * x for x in v)) + 1e-12
                contacts.append({"position": [0.05 * x / norm for x in v],
                                 "normal": [-x / norm for x in v], "friction": 0.5})
            out.write(json.dumps({"id": i, "contacts": contacts,
                                  "cone": {"model": "linear", "edges": 4}}) + "\n")


def run(cmd):
    t0 = time.monotonic()
    with open(os.devnull, "w") as devnull:
        p = subprocess.Popen(cmd, stdout=devnull, stderr=subprocess.PIPE)
        _, status, usage = os.wait4(p.pid, 0)
    wall = time.monotonic() - t0
    code = os.waitstatus_to_exitcode(status)
    if code != 0:
        sys.exit("failed (%d): %s\n%s" % (code, " ".join(cmd), p.stderr.read().decode()))
    return wall, usage.ru_maxrss  # KiB on Linux


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--graspq", default=os.path.join(os.path.dirname(__file__), "..", "build", "bin", "graspq"))
    ap.add_argument("--sizes", default="1000,10000,100000")
    ap.add_argument("--threads", default="2")
    ap.add_argument("--modes", default="stream,top100,keep_all")
    ap.add_argument("--measures", default="Q_S")
    a = ap.parse_args()
    modes = a.modes.split(",")
    print("| N | mode | wall s | candidates/s | peak RSS MiB | RSS / stream RSS |")
    print("|---|---|---|---|---|---|")
    with tempfile.TemporaryDirectory() as tmp:
        for n in [int(s) for s in a.sizes.split(",")]:
            cands = os.path.join(tmp, "c%d.jsonl" % n)
            write_candidates(n, cands)
            base = [a.graspq, "rank", cands, "--measures", a.measures, "--sort-by", a.measures.split(",")[0],
                    "--threads", a.threads, "--quiet"]
            results = {}
            for mode in modes:
                prefix = os.path.join(tmp, "out_%d_%s" % (n, mode))
                extra = {"stream": ["--stream", prefix], "top100": ["--stream", prefix, "--top", "100"],
                         "keep_all": []}[mode]
                results[mode] = run(base + extra)
                for ext in (".jsonl", ".csv"):
                    if os.path.exists(prefix + ext):
                        os.remove(prefix + ext)
            for mode in modes:
                wall, rss = results[mode]
                ratio = rss / results["stream"][1] if "stream" in results else float("nan")
                print("| %d | %s | %.1f | %.0f | %.1f | %.2f |" % (n, mode, wall, n / wall, rss / 1024.0, ratio))
            sys.stdout.flush()
            os.remove(cands)


if __name__ == "__main__":
    main()
