#!/usr/bin/env python3
"""Score contacts given as arrays, as a simulator (MuJoCo, Isaac, PyBullet) reports them.

A simulator gives, per contact, a world position and a normal; graspq wants the inward normal (into
the object, i.e. the direction the hand pushes). Here: three fingertips on a 60 mm cylinder of the
paper's Fig. 1, a thumb driven by one actuator and a two-phalanx finger by another.

Run: PYTHONPATH=build/python /usr/bin/python3 examples/python/score_contacts.py
"""

import numpy as np

from graspq import quality

positions = np.array([[0.0, -0.03, 0.0],            # world [m]
                      [0.015, 0.0259808, -0.015],
                      [-0.015, 0.0259808, 0.015]])
outward = positions * np.array([1, 1, 0]) / 0.03    # the cylinder's surface normals (outward)
normals = -outward                                  # graspq: inward normals
max_force = np.array([20.0, 10.0, 10.0])            # N
actuation = np.array([[1, 0, 0],                     # actuator 1: the thumb
                      [0, 1, 1]])                    # actuator 2: both phalanges of the finger

for space in ("S", "U", "F"):
    r = quality.epsilon(positions, normals, friction=0.6, max_force=max_force, actuation=actuation,
                        space=space)
    print(f"Q_{space} = {r.value:.6f} N  ({r.status}, {r.support_queries} support queries)")
c = r.conventions
print(f"reference point c = {c.reference_point} m ({c.reference_point_source}), "
      f"torque radius rho = {c.torque_radius:.4f} m ({c.torque_radius_source})")
print("weakest direction of GWS_F:", np.round(r.weakest_direction, 4))
