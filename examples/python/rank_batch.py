#!/usr/bin/env python3
"""Rank a batch of candidate grasps by Q_F, scoring them on a thread pool (the C++ calls release the
GIL, so threads run in parallel), and write the best one in the CLI's grasp JSON format so that
`graspq score best.json` reproduces its numbers.

Run: PYTHONPATH=build/python /usr/bin/python3 examples/python/rank_batch.py [out.json]
"""

import sys
from concurrent.futures import ThreadPoolExecutor

import numpy as np

import graspq

rng = np.random.default_rng(42)
radius = 0.04  # a 40 mm sphere centred at the origin


def candidate(k):
    """Four random contacts on the sphere, inward normals."""
    d = rng.normal(size=(4, 3))
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    return graspq.Grasp(radius * d, -d, friction=0.5, max_force=10.0,
                        object_center_of_mass=np.zeros(3), object_surface_radius=radius)


grasps = [candidate(k) for k in range(200)]
with ThreadPoolExecutor(max_workers=2) as pool:
    results = list(pool.map(lambda g: g.epsilon("F"), grasps))
order = sorted(range(len(grasps)), key=lambda i: -results[i].value)
closed = sum(r.force_closure for r in results)
print(f"{closed} of {len(grasps)} candidates are force closure")
for rank, i in enumerate(order[:5], 1):
    print(f"{rank}. candidate {i}: Q_F = {results[i].value:.6f} N")
out = sys.argv[1] if len(sys.argv) > 1 else None
if out:
    with open(out, "w") as f:
        f.write(grasps[order[0]].to_json())
    print(f"best grasp written to {out} (graspq score {out})")
