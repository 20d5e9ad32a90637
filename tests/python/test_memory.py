"""10^5 calls without memory growth (resident set size, with slack): argument conversion, grasp
construction, results and exceptions do not leak.

One Q_eps computation costs ~1-3 ms of C++ (bench/README.md), so 10^5 of them would take minutes:
the 10^5 calls go through the binding paths that do not depend on the measure (array conversion and
checks, Grasp construction, conventions, JSON conversion, errors), and 2,000 full epsilon calls
cover the result objects."""

import numpy as np
import pytest

import graspq
from graspq import quality

P = np.vstack([np.eye(3), -np.eye(3)])
N = -P


def rss_bytes():
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * 4096


def grow(call, warmup, reps):
    for _ in range(warmup):
        call()
    before = rss_bytes()
    for _ in range(reps):
        call()
    return rss_bytes() - before


def test_1e5_binding_calls_do_not_grow_memory():
    def call():
        g = graspq.Grasp(P, N, friction=np.full(6, 0.5), max_force=2.0, actuation=np.eye(6),
                         reference_point=[0, 0, 0.001], fingers=list("abcdef"))
        c = g.conventions
        return c.reference_point[0] + g.positions[0, 0] + c.torque_radius
    growth = grow(call, 5000, 100_000)
    # A leak of 40 bytes a call would be 4 MB.
    assert growth < 4 * 2**20, f"RSS grew {growth / 2**20:.1f} MiB over 1e5 calls"


def test_epsilon_results_do_not_grow_memory():
    def call():
        r = quality.epsilon(P, N, friction=0.5, edges=4, space="S")
        return r.value + r.weakest_direction[0] + len(r.to_dict())
    growth = grow(call, 500, 2000)
    assert growth < 2 * 2**20, f"RSS grew {growth / 2**20:.1f} MiB over 2000 epsilon calls"


def test_errors_do_not_leak():
    bad = np.zeros((3, 2))

    def call():
        with pytest.raises(ValueError):
            quality.epsilon(bad, bad)
        with pytest.raises(ValueError):
            graspq.Grasp.from_json({"contacts": []})
    growth = grow(call, 2000, 50_000)
    assert growth < 4 * 2**20, f"RSS grew {growth / 2**20:.1f} MiB over 1e5 failing calls"
