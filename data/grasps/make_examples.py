#!/usr/bin/env python3
"""Writes the generated example grasps of this folder (see README.md). Pure standard library.

    python3 data/grasps/make_examples.py
"""
import json
import math
import os

HERE = os.path.dirname(os.path.abspath(__file__))


def write(name, doc):
    with open(os.path.join(HERE, name), "w") as f:
        json.dump(doc, f, indent=2)
        f.write("\n")


def cube_frictionless_12():
    # Two frictionless contacts per face of a 100 mm cube, offset by +-a along one axis: face pair k spans
    # the plane (force_k, moment_{k+1}); closed forms in docs/measures.md ("Analytic cases").
    s, a, fmax = 0.05, 0.03, 2.0
    contacts, actuation = [], [[0] * 12 for _ in range(6)]
    for si, sg in enumerate((1.0, -1.0)):
        for off in (a, -a):
            for axis, (p, n) in enumerate((([sg * s, 0, off], [-sg, 0, 0]),
                                           ([off, sg * s, 0], [0, -sg, 0]),
                                           ([0, off, sg * s], [0, 0, -sg]))):
                face = "xyz"[axis] + ("+" if sg > 0 else "-")
                actuation[3 * si + axis][len(contacts)] = 1
                contacts.append({"position": p, "normal": n, "friction": 0.0, "max_force": fmax,
                                 "finger": "face_" + face})
    ap = a / 0.05
    write("cube_frictionless_12.json", {
        "$schema": "../../docs/formats/grasp.schema.json",
        "name": "cube_frictionless_12",
        "description": "Analytic case: 12 frictionless contacts on a 100 mm cube, one actuator per face. "
                       "With a' = a/rho = 0.6: Q_S = f_max min(1,a')/sqrt(3) = %.12f, "
                       "Q_U = f_max min(1, 2a'/sqrt(1+a'^2)) = %.12f, Q_F = f_max 2a'/sqrt(1+a'^2) = %.12f N."
                       % (fmax * min(1, ap) / math.sqrt(3), fmax * min(1, 2 * ap / math.sqrt(1 + ap * ap)),
                          fmax * 2 * ap / math.sqrt(1 + ap * ap)),
        "contacts": contacts,
        "reference_point": [0, 0, 0],
        "torque_radius": 0.05,
        "actuation": actuation,
    })


def soft_face_centres():
    s, gamma, fmax = 0.04, 0.02, 1.5
    contacts = []
    for k in range(3):
        for sg in (1.0, -1.0):
            p = [0.0, 0.0, 0.0]
            n = [0.0, 0.0, 0.0]
            p[k] = sg * s
            n[k] = -sg
            contacts.append({"position": p, "normal": n, "friction": 0.0, "torsional_friction": gamma,
                             "max_force": fmax})
    gp = gamma / 0.05
    write("soft_face_centres.json", {
        "$schema": "../../docs/formats/grasp.schema.json",
        "name": "soft_face_centres",
        "description": "Analytic case: six frictionless soft fingers at the face centres of an 80 mm cube, "
                       "exact cones. With g' = gamma/rho = 0.4: Q_S = f_max min(1,g')/sqrt(3) = %.12f, "
                       "Q_F = f_max min(1, 2g'/sqrt(1+g'^2)) = %.12f N."
                       % (fmax * min(1, gp) / math.sqrt(3), fmax * min(1, 2 * gp / math.sqrt(1 + gp * gp))),
        "contacts": contacts,
        "torque_radius": 0.05,
        "cone": {"model": "exact"},
    })


def cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def sub(a, b):
    return [x - y for x, y in zip(a, b)]


def two_finger_realizable():
    # A two-finger gripper, each finger a planar 2R chain with joints about y, grasping a 40 mm cube
    # (lengths in mm). Joint origins o; a contact on link k moves with joints 0..k of its finger:
    # J column i = y x (p - o_i). Realizable normal forces come from the joint torque limits (N mm).
    y = [0.0, 1.0, 0.0]
    fingers = {
        "left": {"joints": [0, 1], "origins": [[-35.0, 0.0, -30.0], [-35.0, 0.0, 0.0]]},
        "right": {"joints": [2, 3], "origins": [[35.0, 0.0, -30.0], [35.0, 0.0, 0.0]]},
    }
    spec = [("left", "proximal", 0, [-20.0, 6.0, -10.0], [1, 0, 0]),
            ("left", "distal", 1, [-20.0, -6.0, 10.0], [1, 0, 0]),
            ("right", "proximal", 0, [20.0, -6.0, -10.0], [-1, 0, 0]),
            ("right", "distal", 1, [20.0, 6.0, 10.0], [-1, 0, 0])]
    nq = 4
    contacts, jac = [], []
    for finger, link, k, p, n in spec:
        contacts.append({"position": p, "normal": n, "friction": 0.7, "finger": finger, "link": link})
        rows = [[0.0] * nq for _ in range(3)]
        f = fingers[finger]
        for i in range(k + 1):
            col = cross(y, sub(p, f["origins"][i]))
            for r in range(3):
                rows[r][f["joints"][i]] = round(col[r], 12)
        jac.extend(rows)
    write("two_finger_realizable.json", {
        "$schema": "../../docs/formats/grasp.schema.json",
        "name": "two_finger_realizable",
        "description": "A two-finger gripper (two planar 2R fingers) on a 40 mm cube, lengths in mm. No "
                       "max_force: each contact gets its realizable normal force from hand_jacobian and "
                       "joint_torque_limits (paper Sec. III-C, force_limits paper), the two contacts of a finger scaled "
                       "together. "
                       "One tendon per finger: actuation [[1,1,0,0],[0,0,1,1]].",
        "length_unit": "mm",
        "contacts": contacts,
        "hand_jacobian": jac,
        "joint_torque_limits": [400.0, 250.0, 400.0, 250.0],
        "actuation": [[1, 1, 0, 0], [0, 0, 1, 1]],
        "cone": {"model": "exact"},
        "force_limits": "paper",
    })


if __name__ == "__main__":
    cube_frictionless_12()
    soft_face_centres()
    two_finger_realizable()
