#!/usr/bin/env python3
"""Plan grasps of the bundled mug with the bundled 3-finger adaptive gripper, print them, re-score the best
one from its scoreable grasp, and write the grasps as a viewer page (open it in a browser) and the plan
document that `graspq plan` would print for the same arguments.

Run: PYTHONPATH=build/python /usr/bin/python3 examples/python/plan_and_view.py [OUT_PREFIX]
     -> OUT_PREFIX.html (viewer page), OUT_PREFIX.json (plan document); default prefix: mug_plan
"""

import sys
from pathlib import Path

import graspq

root = Path(__file__).resolve().parents[2]
prefix = sys.argv[1] if len(sys.argv) > 1 else "mug_plan"

hand = graspq.Hand.load(str(root / "data/hands/adaptive_gripper_3f/adaptive_gripper_3f.urdf"))
mug = graspq.Object.load(str(root / "data/objects/mug.obj"))
result = graspq.plan(hand, mug, objective="qu", grasps=3, samples=2000, seed=1)
print(f"{result.status}: {result.message}")
for g in result.grasps:
    m = g.measures
    print(f"  rank {g.rank}: Q_U {m['Q_U']['value']:.4g} N, Q_F {m['Q_F']['value']:.4g} N, "
          f"{len(g.contact_points)} contacts on {sorted(set(g.contact_links))}, wrist at {g.wrist_pose[:3, 3].round(3)}")

if result.grasps:
    best = result.grasps[0]
    rescored = best.grasp.score()["measures"]["Q_U"]["value"]
    print(f"best grasp re-scored from its contact set: Q_U {rescored:.6g} N (planner: {best.measures['Q_U']['value']:.6g})")
    result.write_scene(prefix + ".html")
    print(f"viewer page: {prefix}.html")
Path(prefix + ".json").write_text(result.to_json())
print(f"plan document: {prefix}.json")
