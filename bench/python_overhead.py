#!/usr/bin/env python3
"""Overhead of calling graspq.quality.epsilon from Python versus the C++ computation it wraps.

For each grasp size, times `reps` calls from Python (wall clock, best of `rounds` rounds) and
subtracts the mean of EpsilonResult.seconds, the wall time ComputeEpsilon itself measures in C++.
The difference is what Python adds per call: argument conversion and checks, building the
quality::Grasp (validation, which the C++ timer does not cover either, so this is an upper bound on
the binding's own cost), releasing/reacquiring the GIL and wrapping the result.

Usage: PYTHONPATH=build/python /usr/bin/python3 bench/python_overhead.py [--reps 2000]
Figures: docs/python.md ("Overhead").
"""

import argparse
import time

import numpy as np

from graspq import quality


def grasp(n, seed=1):
    rng = np.random.default_rng(seed)
    p = rng.normal(size=(n, 3))
    p /= np.linalg.norm(p, axis=1, keepdims=True)
    return 0.05 * p, -p


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--reps", type=int, default=2000)
    ap.add_argument("--rounds", type=int, default=5)
    args = ap.parse_args()
    print(f"{'contacts':>8} {'edges':>5} {'space':>5} {'python us/call':>15} {'C++ us/call':>12} {'overhead us':>12}")
    for n, edges, space in [(3, 4, "S"), (4, 8, "F"), (8, 8, "F"), (16, 8, "S")]:
        p, nn = grasp(n)
        best, cpp = float("inf"), 0.0
        for _ in range(args.rounds):
            secs = 0.0
            t0 = time.perf_counter()
            for _ in range(args.reps):
                secs += quality.epsilon(p, nn, friction=0.5, edges=edges, space=space).seconds
            t = (time.perf_counter() - t0) / args.reps
            if t < best:
                best, cpp = t, secs / args.reps
        print(f"{n:>8} {edges:>5} {space:>5} {best * 1e6:>15.2f} {cpp * 1e6:>12.2f} {(best - cpp) * 1e6:>12.2f}")


if __name__ == "__main__":
    main()
