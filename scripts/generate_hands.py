#!/usr/bin/env python3
"""Generates the bundled hand models in data/hands/ (URDF + actuation sidecar + README).

Deterministic: running it twice gives byte-identical files. Pure Python 3 (no numpy): the PCA of the
anthropomorphic hand's posture set uses a cyclic Jacobi eigen-solver. Usage:

    python3 scripts/generate_hands.py            # writes data/hands/*
    python3 scripts/generate_hands.py --check    # exits 1 if a file would change

Units: metres, radians, N, N·m. Frames and conventions: docs/hands.md; sidecar schema:
docs/formats/actuation.md.
"""
import argparse
import math
import os
import sys

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
OUT = os.path.join(REPO, "data", "hands")
PI = math.pi


def num(x):
    """Shortest round-trip text of a float (deterministic), with -0 written as 0."""
    if x == 0:
        return "0"
    r = repr(float(x))
    if r.endswith(".0"):
        r = r[:-2]
    return r


def vec(v):
    return " ".join(num(x) for x in v)


# ------------------------------------------------------------------------------------------------
# Small rigid-body helpers (4x4 as nested lists).

def mat_mul(a, b):
    return [[sum(a[i][k] * b[k][j] for k in range(4)) for j in range(4)] for i in range(4)]


def rot_x(t):
    c, s = math.cos(t), math.sin(t)
    return [[1, 0, 0, 0], [0, c, -s, 0], [0, s, c, 0], [0, 0, 0, 1]]


def rot_y(t):
    c, s = math.cos(t), math.sin(t)
    return [[c, 0, s, 0], [0, 1, 0, 0], [-s, 0, c, 0], [0, 0, 0, 1]]


def rot_z(t):
    c, s = math.cos(t), math.sin(t)
    return [[c, -s, 0, 0], [s, c, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]


def trans(p):
    return [[1, 0, 0, p[0]], [0, 1, 0, p[1]], [0, 0, 1, p[2]], [0, 0, 0, 1]]


def rpy_matrix(rpy):
    return mat_mul(rot_z(rpy[2]), mat_mul(rot_y(rpy[1]), rot_x(rpy[0])))


def axis_angle(axis, t):
    x, y, z = axis
    n = math.sqrt(x * x + y * y + z * z)
    x, y, z = x / n, y / n, z / n
    c, s, C = math.cos(t), math.sin(t), 1 - math.cos(t)
    return [[c + x * x * C, x * y * C - z * s, x * z * C + y * s, 0],
            [y * x * C + z * s, c + y * y * C, y * z * C - x * s, 0],
            [z * x * C - y * s, z * y * C + x * s, c + z * z * C, 0], [0, 0, 0, 1]]


def rpy_from_columns(xc, yc, zc):
    """URDF rpy (R = Rz(y) Ry(p) Rx(r)) of the rotation whose columns are xc, yc, zc."""
    R = [[xc[0], yc[0], zc[0]], [xc[1], yc[1], zc[1]], [xc[2], yc[2], zc[2]]]
    pitch = math.asin(max(-1.0, min(1.0, -R[2][0])))
    if abs(math.cos(pitch)) > 1e-9:
        roll = math.atan2(R[2][1], R[2][2])
        yaw = math.atan2(R[1][0], R[0][0])
    else:
        roll = math.atan2(-R[1][2], R[1][1])
        yaw = 0.0
    return [clean(roll), clean(pitch), clean(yaw)]


def clean(x):
    """Snap values within 1e-15 of a multiple of pi/2 to it (deterministic text, exact zeros)."""
    for k in range(-4, 5):
        if abs(x - k * PI / 2) < 1e-15:
            return k * PI / 2
    return x


def apply(T, p):
    return [T[i][0] * p[0] + T[i][1] * p[1] + T[i][2] * p[2] + T[i][3] for i in range(3)]


def sub(a, b):
    return [a[i] - b[i] for i in range(3)]


def dot(a, b):
    return sum(a[i] * b[i] for i in range(3))


def norm(a):
    return math.sqrt(dot(a, a))


def cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def unit(a):
    n = norm(a)
    return [x / n for x in a]


# ------------------------------------------------------------------------------------------------
# Hand description -> URDF text.

class Hand:
    def __init__(self, name):
        self.name = name
        self.links = []  # (name, [shapes])
        self.joints = []  # dicts

    def link(self, name, shapes=()):
        self.links.append((name, list(shapes)))

    def joint(self, name, jtype, parent, child, xyz=(0, 0, 0), rpy=(0, 0, 0), axis=(0, 0, 1),
              limits=None, mimic=None):
        self.joints.append(dict(name=name, type=jtype, parent=parent, child=child, xyz=list(xyz),
                                rpy=list(rpy), axis=list(axis), limits=limits, mimic=mimic))

    # -- FK (for the generator's own checks) --
    def fk(self, theta):
        """theta: dict joint name -> value (mimic joints are computed here). Returns link -> 4x4."""
        values = dict(theta)
        for j in self.joints:
            if j["mimic"]:
                m, mult, off = j["mimic"]
                values[j["name"]] = mult * values[m] + off
        T = {self.links[0][0]: [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]}
        pending = list(self.joints)
        while pending:
            rest = []
            for j in pending:
                if j["parent"] not in T:
                    rest.append(j)
                    continue
                X = mat_mul(T[j["parent"]], mat_mul(trans(j["xyz"]), rpy_matrix(j["rpy"])))
                v = values.get(j["name"], 0.0)
                if j["type"] in ("revolute", "continuous"):
                    X = mat_mul(X, axis_angle(j["axis"], v))
                elif j["type"] == "prismatic":
                    a = unit(j["axis"])
                    X = mat_mul(X, trans([a[0] * v, a[1] * v, a[2] * v]))
                T[j["child"]] = X
            assert len(rest) < len(pending)
            pending = rest
        return T

    def urdf(self, comment):
        out = ['<?xml version="1.0"?>', "<!-- " + comment + " -->",
               "<!-- Generated by scripts/generate_hands.py; do not edit by hand. Units: m, rad, N, N*m. -->",
               '<robot name="%s">' % self.name]
        for name, shapes in self.links:
            if not shapes:
                out.append('  <link name="%s"/>' % name)
                continue
            out.append('  <link name="%s">' % name)
            for tag in ("visual", "collision"):
                for i, s in enumerate(shapes):
                    out.append('    <%s name="%s_%d">' % (tag, name, i))
                    out.append('      <origin xyz="%s" rpy="%s"/>' % (vec(s["xyz"]), vec(s["rpy"])))
                    if s["type"] == "box":
                        g = '<box size="%s"/>' % vec(s["size"])
                    elif s["type"] == "cylinder":
                        g = '<cylinder radius="%s" length="%s"/>' % (num(s["radius"]), num(s["length"]))
                    else:
                        g = '<sphere radius="%s"/>' % num(s["radius"])
                    out.append("      <geometry>%s</geometry>" % g)
                    out.append("    </%s>" % tag)
            out.append("  </link>")
        for j in self.joints:
            out.append('  <joint name="%s" type="%s">' % (j["name"], j["type"]))
            out.append('    <parent link="%s"/>' % j["parent"])
            out.append('    <child link="%s"/>' % j["child"])
            out.append('    <origin xyz="%s" rpy="%s"/>' % (vec(j["xyz"]), vec(j["rpy"])))
            if j["type"] != "fixed":
                out.append('    <axis xyz="%s"/>' % vec(j["axis"]))
            if j["limits"]:
                lo, hi, effort, vel = j["limits"]
                out.append('    <limit lower="%s" upper="%s" effort="%s" velocity="%s"/>' %
                           (num(lo), num(hi), num(effort), num(vel)))
            if j["mimic"]:
                m, mult, off = j["mimic"]
                out.append('    <mimic joint="%s" multiplier="%s" offset="%s"/>' % (m, num(mult), num(off)))
            out.append("  </joint>")
        out.append("</robot>")
        return "\n".join(out) + "\n"


def box(size, xyz=(0, 0, 0), rpy=(0, 0, 0)):
    return dict(type="box", size=list(size), xyz=list(xyz), rpy=list(rpy))


def sphere(radius, xyz=(0, 0, 0)):
    return dict(type="sphere", radius=radius, xyz=list(xyz), rpy=[0, 0, 0])


def capsule(p0, p1, radius):
    """A capsule from p0 to p1 (link frame) as a cylinder (axis along p1 - p0) plus two end spheres."""
    d = sub(p1, p0)
    length = norm(d)
    z = unit(d)
    helper = [1, 0, 0] if abs(z[0]) < 0.9 else [0, 1, 0]
    x = unit(cross(helper, z))
    y = cross(z, x)
    mid = [(p0[i] + p1[i]) / 2 for i in range(3)]
    return [dict(type="cylinder", radius=radius, length=length, xyz=mid, rpy=rpy_from_columns(x, y, z)),
            sphere(radius, p0), sphere(radius, p1)]


# ------------------------------------------------------------------------------------------------
# Geometry check: capsules/spheres/boxes approximated by segment-swept spheres for a self-collision
# check of the open posture (cheap and conservative enough for primitive hands).

def seg_seg_distance(p1, q1, p2, q2):
    d1, d2, r = sub(q1, p1), sub(q2, p2), sub(p1, p2)
    a, e, f = dot(d1, d1), dot(d2, d2), dot(d2, r)
    if a < 1e-18 and e < 1e-18:
        return norm(r)
    if a < 1e-18:
        s, t = 0.0, max(0.0, min(1.0, f / e))
    else:
        c = dot(d1, r)
        if e < 1e-18:
            t, s = 0.0, max(0.0, min(1.0, -c / a))
        else:
            b = dot(d1, d2)
            den = a * e - b * b
            s = max(0.0, min(1.0, (b * f - c * e) / den)) if den > 1e-18 else 0.0
            t = (b * s + f) / e
            if t < 0:
                t, s = 0.0, max(0.0, min(1.0, -c / a))
            elif t > 1:
                t, s = 1.0, max(0.0, min(1.0, (b - c) / a))
    c1 = [p1[i] + d1[i] * s for i in range(3)]
    c2 = [p2[i] + d2[i] * t for i in range(3)]
    return norm(sub(c1, c2))


def swept_spheres(shape):
    """Approximates a shape (in its link frame) by inscribed (p0, p1, radius) swept spheres."""
    T = mat_mul(trans(shape["xyz"]), rpy_matrix(shape["rpy"]))
    if shape["type"] == "sphere":
        c = apply(T, [0, 0, 0])
        return [(c, c, shape["radius"])]
    if shape["type"] == "cylinder":  # inscribed swept spheres (never outside the cylinder)
        h, r = shape["length"] / 2, shape["radius"]
        if h >= r:
            return [(apply(T, [0, 0, -(h - r)]), apply(T, [0, 0, h - r]), r)]
        out = []
        for i in range(-2, 3):
            y = (r - h) * i / 2.0
            half = math.sqrt(max(0.0, (r - h) ** 2 - y * y))
            out.append((apply(T, [-half, y, 0]), apply(T, [half, y, 0]), h))
        return out
    sx, sy, sz = shape["size"]
    dims = sorted([(sx, 0), (sy, 1), (sz, 2)])
    (small, i_small), (mid, i_mid), (big, i_big) = dims
    r = small / 2
    out = []
    for off in (-(mid / 2 - r), 0.0, (mid / 2 - r)):
        a = [0.0, 0.0, 0.0]
        b = [0.0, 0.0, 0.0]
        a[i_big], b[i_big] = -(big / 2 - r), (big / 2 - r)
        a[i_mid] = b[i_mid] = off
        out.append((apply(T, a), apply(T, b), r))
    return out


def self_collisions(hand, theta, ignore=()):
    """Pairs of non-adjacent links whose geometry overlaps at theta (same adjacency rule as graspq)."""
    T = hand.fk(theta)
    parent = {j["child"]: j["parent"] for j in hand.joints}
    movable = {j["child"]: j["type"] != "fixed" for j in hand.joints}
    geom = {name: shapes for name, shapes in hand.links}

    def geometric_parent(l):
        p = parent.get(l)
        while p is not None and not geom[p]:
            p = parent.get(p)
        return p

    def path_joints(l):
        out = set()
        while l in parent:
            if movable[l]:
                out.add(l)
            l = parent[l]
        return out

    names = [n for n, s in hand.links if s]
    hits = []
    for i, a in enumerate(names):
        for b in names[i + 1:]:
            if geometric_parent(a) == b or geometric_parent(b) == a or path_joints(a) == path_joints(b):
                continue
            if (a, b) in ignore or (b, a) in ignore:
                continue
            best = 1e9
            for sa in geom[a]:
                for p0, p1, ra in swept_spheres(sa):
                    for sb in geom[b]:
                        for r0, r1, rb in swept_spheres(sb):
                            d = seg_seg_distance(apply(T[a], p0), apply(T[a], p1), apply(T[b], r0),
                                                 apply(T[b], r1)) - ra - rb
                            best = min(best, d)
            if best < 0:
                hits.append((a, b, best))
    return hits


# ------------------------------------------------------------------------------------------------
# PCA (cyclic Jacobi on the sample covariance), same sign rule as graspq::kinematics.

def jacobi_eigen(A):
    n = len(A)
    A = [row[:] for row in A]
    V = [[1.0 if i == j else 0.0 for j in range(n)] for i in range(n)]
    for _ in range(100):
        off = sum(A[i][j] ** 2 for i in range(n) for j in range(n) if i != j)
        if off < 1e-30:
            break
        for p in range(n - 1):
            for q in range(p + 1, n):
                if abs(A[p][q]) < 1e-300:
                    continue
                theta = (A[q][q] - A[p][p]) / (2 * A[p][q])
                t = (1.0 if theta >= 0 else -1.0) / (abs(theta) + math.sqrt(theta * theta + 1))
                c = 1 / math.sqrt(t * t + 1)
                s = t * c
                for k in range(n):
                    akp, akq = A[k][p], A[k][q]
                    A[k][p], A[k][q] = c * akp - s * akq, s * akp + c * akq
                for k in range(n):
                    apk, aqk = A[p][k], A[q][k]
                    A[p][k], A[q][k] = c * apk - s * aqk, s * apk + c * aqk
                for k in range(n):
                    vkp, vkq = V[k][p], V[k][q]
                    V[k][p], V[k][q] = c * vkp - s * vkq, s * vkp + c * vkq
    return [A[i][i] for i in range(n)], V


def pca(postures, n_keep):
    n, m = len(postures[0]), len(postures)
    mean = [sum(p[i] for p in postures) / m for i in range(n)]
    D = [[p[i] - mean[i] for i in range(n)] for p in postures]
    C = [[sum(d[i] * d[j] for d in D) / (m - 1) for j in range(n)] for i in range(n)]
    vals, V = jacobi_eigen(C)
    order = sorted(range(n), key=lambda i: -vals[i])
    cols = []
    for i in order[:n_keep]:
        v = [V[k][i] for k in range(n)]
        nv = math.sqrt(sum(x * x for x in v))
        v = [x / nv for x in v]
        imax = 0
        for k in range(1, n):
            if abs(v[k]) > abs(v[imax]) + 1e-12:
                imax = k
        if v[imax] < 0:
            v = [-x for x in v]
        cols.append(v)
    total = sum(C[i][i] for i in range(n))
    return mean, cols, [max(0.0, vals[i]) for i in order[:n_keep]], total


# ------------------------------------------------------------------------------------------------
# Sidecar writer (YAML).

def yaml_list(values):
    return "[" + ", ".join(num(v) for v in values) + "]"


def yaml_str(s):
    return '"' + s.replace("\\", "\\\\").replace('"', '\\"') + '"'


def write_sidecar(hand, q_names, spec):
    lines = ["# Actuation sidecar of %s.urdf (schema: docs/formats/actuation.md)." % hand.name,
             "# Generated by scripts/generate_hands.py; do not edit by hand. Units: m, rad, N, N*m.",
             "format: graspq-actuation/1", "hand: %s" % hand.name,
             "description: %s" % yaml_str(spec["description"]),
             "joint_order: [%s]" % ", ".join(q_names),
             "palm: {link: %s, approach: %s}" % (spec["palm"], yaml_list(spec["approach"])),
             "fingers:"]
    for f in spec["fingers"]:
        lines.append("  - name: %s" % f["name"])
        lines.append("    base_link: %s" % f["base"])
        lines.append("    tip_link: %s" % f["tip"])
        lines.append("    tip_point: %s" % yaml_list(f["tip_point"]))
        lines.append("    pad_links: [%s]" % ", ".join(f["pads"]))
    lines.append("actuators:")
    for a in spec["actuators"]:
        lines.append("  - name: %s" % a["name"])
        lines.append("    ratios: {%s}" % ", ".join("%s: %s" % (j, num(r)) for j, r in a["ratios"]))
        lines.append("    effort: %s" % num(a["effort"]))
        lines.append("    closing_sign: %s" % num(a["closing_sign"]))
        lines.append("    adaptive: %s" % ("true" if a["adaptive"] else "false"))
    k = spec["stiffness"]
    if isinstance(k, (int, float)):
        lines.append("joint_stiffness: %s" % num(k))
    else:
        lines.append("joint_stiffness: %s" % yaml_list(k))
    lines.append("open_posture: %s" % yaml_list(spec["open"]))
    if spec.get("synergies"):
        lines.append("synergies:")
        for s in spec["synergies"]:
            lines.append("  - name: %s" % s["name"])
            lines.append("    source: %s" % yaml_str(s["source"]))
            lines.append("    q0: %s" % yaml_list(s["q0"]))
            lines.append("    matrix:")
            for i, row in enumerate(s["rows"]):
                lines.append("      - %s  # %s" % (yaml_list(row), q_names[i]))
            if "explained_variance" in s:
                lines.append("    explained_variance: %s" % yaml_list(s["explained_variance"]))
                lines.append("    total_variance: %s" % num(s["total_variance"]))
    if spec.get("postures"):
        lines.append("postures:")
        for p in spec["postures"]:
            lines.append("  - name: %s" % p["name"])
            lines.append("    taxonomy: %s" % yaml_str(p["taxonomy"]))
            lines.append("    q: %s" % yaml_list(p["q"]))
    if spec.get("collision_ignore"):
        lines.append("collision_ignore:")
        for a, b in spec["collision_ignore"]:
            lines.append("  - [%s, %s]" % (a, b))
    return "\n".join(lines) + "\n"


def readme(title, body):
    return "# %s\n\n%s\n" % (title, body.strip())


LICENCE = ("Licence: same as the graspq repository (BSD-3-Clause). Made here for graspq; no third-party "
           "hand files or meshes were used.")


# ------------------------------------------------------------------------------------------------
# 1. The 20-DOF anthropomorphic hand with the kinematics of SynGrasp's paradigmatic hand.

ANTHRO_DH = {  # finger: [(alpha, a [mm])] x 4, base (mm)
    "thumb": ([(-PI / 2, 0), (0, 25), (PI / 2, 15), (0, 10)], (-37, 45, 0)),
    "index": ([(-PI / 2, 0), (0, 37), (0, 30), (0, 15)], (-24, 73, 0)),
    "middle": ([(-PI / 2, 0), (0, 40), (0, 35), (0, 17)], (-8, 73, 0)),
    "ring": ([(-PI / 2, 0), (0, 37), (0, 30), (0, 15)], (8, 73, 0)),
    "little": ([(-PI / 2, 0), (0, 27), (0, 25), (0, 10)], (24, 73, 0)),
}
FINGERS5 = ["thumb", "index", "middle", "ring", "little"]
# Joint limits [rad]: human-like ranges (MCP flexion to 90 deg, PIP to 110 deg, DIP to 80 deg, small
# hyperextension, ab/adduction about +-20..35 deg), widened where the SynGrasp reference posture qm needs it
# (thumb j2 = 1.76, index j1 = 0.45, little j1 = -0.53). docs/hands.md lists them.
ANTHRO_LIMITS = {
    "thumb": [(-1.50, 0.50), (-0.30, 1.90), (-0.80, 0.80), (-0.60, 0.60)],
    "index": [(-0.35, 0.60), (-0.35, 1.60), (0.0, 1.92), (-0.10, 1.40)],
    "middle": [(-0.35, 0.35), (-0.35, 1.60), (0.0, 1.92), (-0.10, 1.40)],
    "ring": [(-0.45, 0.30), (-0.35, 1.60), (0.0, 1.92), (-0.10, 1.40)],
    "little": [(-0.70, 0.30), (-0.35, 1.60), (0.0, 1.92), (-0.10, 1.40)],
}
# Torque limits [N*m]: order of magnitude of a human-sized robotic hand (fingertip forces of 20-40 N at
# 0.05-0.1 m lever arms at the MCP; less at the distal joints and in ab/adduction).
ANTHRO_EFFORT = {
    "thumb": [2.0, 2.0, 1.5, 1.0],
    "index": [0.6, 2.0, 1.2, 0.6],
    "middle": [0.6, 2.2, 1.3, 0.6],
    "ring": [0.5, 1.8, 1.1, 0.5],
    "little": [0.4, 1.2, 0.8, 0.4],
}
ANTHRO_RADII = {  # capsule radii of links 2..4 [m]
    "thumb": [0.0095, 0.0088, 0.0080],
    "index": [0.0075, 0.0070, 0.0065],
    "middle": [0.0075, 0.0070, 0.0065],
    "ring": [0.0072, 0.0068, 0.0062],
    "little": [0.0065, 0.0060, 0.0055],
}


def anthro_postures():
    """24 grasp postures named after the GRASP taxonomy (Feix et al., IEEE THMS 46(1), 2016).

    Joint values are our own estimates for this kinematic model (not measured human data): per finger
    (ab/adduction, MCP, PIP, DIP), thumb (q1 rotation/opposition, q2, q3 flexion, q4 ab/adduction-like)."""
    spread = {"index": 0.25, "middle": 0.0, "ring": -0.2, "little": -0.4}
    def fingers(flex, abd=None, override=None):
        out = {}
        for f in ("index", "middle", "ring", "little"):
            a = (abd or {}).get(f, 0.0)
            out[f] = [a] + list((override or {}).get(f, flex))
        return out
    P = []
    def add(num_, name, thumb, fing):
        q = list(thumb)
        for f in ("index", "middle", "ring", "little"):
            q += fing[f]
        P.append(dict(name=name, taxonomy="Feix et al. 2016 GRASP taxonomy #%d %s" % (num_, name.replace("_", " ")), q=q))
    add(1, "large_diameter", [-0.90, 1.20, 0.20, 0.00], fingers((0.70, 0.80, 0.50), {"index": 0.05, "ring": -0.05, "little": -0.10}))
    add(2, "small_diameter", [-1.00, 1.50, 0.40, 0.00], fingers((1.10, 1.40, 1.00)))
    add(3, "medium_wrap", [-0.95, 1.35, 0.30, 0.05], fingers((0.90, 1.10, 0.70), {"little": -0.05}))
    add(4, "adducted_thumb", [-0.20, 0.40, 0.10, 0.20], fingers((1.00, 1.20, 0.80)))
    add(5, "light_tool", [-0.60, 1.00, 0.20, 0.10], fingers((0.90, 1.20, 0.80), None, {"index": (0.60, 0.90, 0.50)}))
    add(6, "prismatic_4_finger", [-1.10, 1.40, -0.20, 0.10], fingers((0.60, 0.50, 0.30)))
    add(7, "prismatic_3_finger", [-1.10, 1.45, -0.25, 0.10], fingers((0.60, 0.50, 0.30), None, {"little": (1.10, 1.40, 0.90)}))
    add(8, "prismatic_2_finger", [-1.05, 1.50, -0.30, 0.10], fingers((0.60, 0.50, 0.30), None, {"ring": (1.20, 1.50, 1.00), "little": (1.20, 1.50, 1.00)}))
    add(9, "palmar_pinch", [-1.00, 1.60, -0.40, 0.10], fingers((1.10, 1.40, 0.90), None, {"index": (0.70, 0.60, 0.30)}))
    add(10, "power_disk", [-1.20, 1.30, 0.00, 0.00], fingers((0.60, 0.70, 0.50), {"index": 0.35, "ring": -0.25, "little": -0.50}))
    add(11, "power_sphere", [-1.10, 1.40, 0.10, 0.00], fingers((0.70, 0.90, 0.60), {"index": 0.30, "ring": -0.25, "little": -0.45}))
    add(12, "precision_disk", [-1.20, 1.50, -0.30, 0.10], fingers((0.50, 0.50, 0.30), {"index": 0.40, "middle": 0.05, "ring": -0.30, "little": -0.55}))
    add(13, "precision_sphere", [-1.10, 1.60, -0.30, 0.10], fingers((0.60, 0.60, 0.40), spread))
    add(14, "tripod", [-1.00, 1.70, -0.40, 0.10], fingers((1.20, 1.50, 1.00), None, {"index": (0.70, 0.80, 0.40), "middle": (0.75, 0.85, 0.45)}))
    add(15, "fixed_hook", [-0.20, 0.30, 0.00, 0.00], fingers((0.10, 1.40, 1.00)))
    add(16, "lateral", [-0.30, 0.70, 0.30, 0.20], fingers((1.20, 1.50, 0.90)))
    add(17, "index_finger_extension", [-0.80, 1.20, 0.30, 0.00], fingers((1.00, 1.30, 0.90), None, {"index": (0.20, 0.10, 0.05)}))
    add(18, "extension_type", [-1.00, 1.00, -0.20, 0.00], fingers((0.30, 0.20, 0.10), {"index": 0.10, "little": -0.10}))
    add(20, "writing_tripod", [-0.90, 1.50, -0.20, 0.10], fingers((1.00, 1.30, 0.80), None, {"index": (0.60, 0.50, 0.60), "middle": (0.80, 1.00, 0.50)}))
    add(22, "parallel_extension", [-1.20, 1.20, -0.30, 0.00], fingers((0.90, 0.10, 0.05)))
    add(24, "tip_pinch", [-1.00, 1.75, -0.45, 0.15], fingers((1.10, 1.40, 0.90), None, {"index": (0.80, 1.00, 0.60)}))
    add(26, "sphere_4_finger", [-1.05, 1.45, 0.00, 0.05], fingers((0.75, 0.95, 0.60), {"index": 0.25, "ring": -0.20, "little": -0.40}))
    add(27, "quadpod", [-1.05, 1.65, -0.35, 0.10], fingers((1.20, 1.50, 1.00), {"index": 0.15, "ring": -0.10}, {"index": (0.70, 0.75, 0.40), "middle": (0.75, 0.80, 0.40), "ring": (0.80, 0.85, 0.45)}))
    add(33, "inferior_pincer", [-0.95, 1.55, -0.10, 0.05], fingers((1.00, 1.30, 0.90), None, {"index": (0.90, 0.70, 0.20)}))
    return P


SYNGRASP_QM = [-0.9825865684823639, 1.7595678201068148, -0.4304627215599208, 0.0915916834713841,
               0.45333636760190343, 0.46653204003106585, 1.059788503913098, 0.7065256692753987, 0,
               0.4953975734698601, 1.0600668962198414, 0.7067112641465609, -0.22291111676501238,
               0.5913906823295481, 1.2681464016582231, 0.8454309344388153, -0.5282730623203653,
               0.8393884488817642, 1.1513236485495593, 0.7675490990330395]


def build_anthropomorphic():
    h = Hand("anthropomorphic20")
    # Palm box (its grasping face is z = -0.004; fingers flex towards -z, so the approach is -z).
    h.link("palm", [box((0.068, 0.076, 0.024), (0.0, 0.036, 0.008))])
    q_names = []
    fingers = []
    for f in FINGERS5:
        dh, base = ANTHRO_DH[f]
        h.link("%s_base" % f)
        h.joint("%s_base_joint" % f, "fixed", "palm", "%s_base" % f, [c / 1000.0 for c in base], (0, 0, PI / 2))
        parent = "%s_base" % f
        origin = ((0, 0, 0), (0, 0, 0))
        for k in range(4):
            alpha, a = dh[k]
            link = "%s_link%d" % (f, k + 1)
            shapes = []
            if a > 0:
                shapes = capsule([0, 0, 0], [a / 1000.0, 0, 0], ANTHRO_RADII[f][k - 1])
            h.link(link, shapes)
            lo, hi = ANTHRO_LIMITS[f][k]
            h.joint("%s_j%d" % (f, k + 1), "revolute", parent, link, origin[0], origin[1], (0, 0, 1),
                    (lo, hi, ANTHRO_EFFORT[f][k], 3.0))
            q_names.append("%s_j%d" % (f, k + 1))
            parent = link
            origin = ((a / 1000.0, 0, 0), (alpha, 0, 0))
        h.link("%s_tip" % f)
        h.joint("%s_tip_joint" % f, "fixed", parent, "%s_tip" % f, origin[0], origin[1])
        fingers.append(dict(name=f, base="%s_base" % f, tip="%s_tip" % f, tip_point=[0, 0, 0],
                            pads=["%s_link%d" % (f, k) for k in (2, 3, 4)]))
    actuators = []
    closing = {"thumb": [-1, 1, 1, 0], "other": [0, 1, 1, 1]}
    for f in FINGERS5:
        for k in range(4):
            sign = (closing["thumb"] if f == "thumb" else closing["other"])[k]
            actuators.append(dict(name="%s_j%d" % (f, k + 1), ratios=[("%s_j%d" % (f, k + 1), 1.0)],
                                  effort=ANTHRO_EFFORT[f][k], closing_sign=sign, adaptive=True))
    open_q = [-0.20, 0.90, 0.00, 0.00] + [0.10, 0.10, 0.10, 0.05] + [0.0, 0.10, 0.10, 0.05] + \
             [-0.10, 0.10, 0.10, 0.05] + [-0.20, 0.10, 0.10, 0.05]
    postures = anthro_postures()
    mean, cols, ev, total = pca([p["q"] for p in postures], 15)
    rows = [[cols[c][i] for c in range(len(cols))] for i in range(20)]
    spec = dict(
        description="20-DOF anthropomorphic hand with the kinematics of SynGrasp's paradigmatic hand "
                    "(DH chains of /work/shared/docs/paradigmatic-hand.md, in metres); fully actuated "
                    "(one actuator per joint); postural synergies from PCA of 24 GRASP-taxonomy postures.",
        palm="palm", approach=[0, 0, -1], fingers=fingers, actuators=actuators,
        stiffness=0.001, open=open_q,
        synergies=[dict(name="pca", source="PCA of the 24 postures below (sample covariance, 1/(n-1)); "
                        "scripts/generate_hands.py", q0=mean, rows=rows, explained_variance=ev,
                        total_variance=total)],
        postures=postures,
        # thumb link 3 (15 mm) is shorter than the radii of links 2 and 4 (9.5 + 8 mm): they always touch.
        collision_ignore=[("thumb_link2", "thumb_link4")])
    return h, q_names, spec


# ------------------------------------------------------------------------------------------------
# Finger-frame helper for the grippers: a base frame F whose x axis is the finger direction at zero
# angles and whose z axis is the flexion axis (positive flexion turns x towards y_F = `flex_dir`).

def finger_rpy(along, flex_dir):
    z = cross(along, flex_dir)
    return rpy_from_columns(along, flex_dir, z)


def build_adaptive3f():
    h = Hand("adaptive_gripper_3f")
    h.link("palm", [box((0.12, 0.14, 0.05), (0, 0, -0.025))])
    L = [0.055, 0.040, 0.030]
    limits = [(-0.35, 1.22), (0.0, 1.57), (-0.96, 1.00)]
    effort = [4.0, 3.0, 2.0]
    ratios = [1.0, 0.8, 0.6]
    fingers_spec = [("finger_a", (0.0, -0.045, 0.0), (0, 1, 0)),
                    ("finger_b", (-0.035, 0.045, 0.0), (0, -1, 0)),
                    ("finger_c", (0.035, 0.045, 0.0), (0, -1, 0))]
    q_names, fingers, actuators = [], [], []
    for name, base, flex in fingers_spec:
        rpy = finger_rpy([0, 0, 1], list(flex))
        h.link("%s_base" % name, [box((0.015, 0.022, 0.026), (0.0075, 0, 0))])
        if name == "finger_a":
            h.joint("%s_mount" % name, "fixed", "palm", "%s_base" % name, base, rpy)
        elif name == "finger_b":
            h.joint("scissor_b", "revolute", "palm", "%s_base" % name, base, rpy, (1, 0, 0),
                    (-0.25, 0.25, 2.0, 1.0))
        else:
            h.joint("scissor_c", "revolute", "palm", "%s_base" % name, base, rpy, (1, 0, 0),
                    (-0.25, 0.25, 2.0, 1.0), mimic=("scissor_b", -1.0, 0.0))
        parent, origin = "%s_base" % name, (0.015, 0, 0)
        for k in range(3):
            link = "%s_link%d" % (name, k + 1)
            h.link(link, [box((L[k], 0.018, 0.022), (L[k] / 2, 0, 0))])
            h.joint("%s_j%d" % (name, k + 1), "revolute", parent, link, origin, (0, 0, 0), (0, 0, 1),
                    limits[k] + (effort[k], 2.0))
            q_names.append("%s_j%d" % (name, k + 1))
            parent, origin = link, (L[k], 0, 0)
        fingers.append(dict(name=name, base="%s_base" % name, tip="%s_link3" % name,
                            tip_point=[L[2], 0, 0], pads=["%s_link%d" % (name, k) for k in (1, 2, 3)]))
        actuators.append(dict(name=name, ratios=[("%s_j%d" % (name, k + 1), ratios[k]) for k in range(3)],
                              effort=5.0, closing_sign=1, adaptive=True))
    q_names.append("scissor_b")
    actuators.append(dict(name="scissor", ratios=[("scissor_b", 1.0)], effort=2.0, closing_sign=0,
                          adaptive=False))
    open_q = [-0.30, 0.0, 0.0] * 3 + [0.0]
    spec = dict(description="Underactuated adaptive three-finger gripper (Robotiq-3F-like): three fingers "
                            "of three phalanges, one adaptive actuator per finger through fixed ratios "
                            "1 : 0.8 : 0.6, and a scissor actuator rotating fingers b and c (mimic -1).",
                palm="palm", approach=[0, 0, 1], fingers=fingers, actuators=actuators, stiffness=1.0,
                open=open_q)
    return h, q_names, spec


def build_barrett():
    h = Hand("barrett_like")
    h.link("palm", [dict(type="cylinder", radius=0.045, length=0.05, xyz=[0, 0, -0.025], rpy=[0, 0, 0])])
    L = [0.070, 0.056]
    q_names, fingers, actuators = [], [], []
    spec_f = [("finger_1", (-0.025, 0.025, 0.0), (0, -1, 0)),
              ("finger_2", (0.025, 0.025, 0.0), (0, -1, 0)),
              ("finger_3", (0.0, -0.030, 0.0), (0, 1, 0))]
    for name, base, flex in spec_f:
        rpy = finger_rpy([0, 0, 1], list(flex))
        h.link("%s_knuckle" % name, [box((0.020, 0.024, 0.026), (0.010, 0, 0))])
        if name == "finger_1":
            h.joint("spread_1", "revolute", "palm", "%s_knuckle" % name, base, rpy, (1, 0, 0),
                    (0.0, PI, 1.0, 1.0))
        elif name == "finger_2":
            h.joint("spread_2", "revolute", "palm", "%s_knuckle" % name, base, rpy, (-1, 0, 0),
                    (0.0, PI, 1.0, 1.0), mimic=("spread_1", 1.0, 0.0))
        else:
            h.joint("%s_mount" % name, "fixed", "palm", "%s_knuckle" % name, base, rpy)
        prox, dist = "%s_proximal" % name, "%s_distal" % name
        h.link(prox, [box((L[0], 0.020, 0.024), (L[0] / 2, 0, 0))])
        h.joint("%s_j1" % name, "revolute", "%s_knuckle" % name, prox, (0.020, 0, 0), (0, 0, 0), (0, 0, 1),
                (0.0, 2.44, 2.0, 1.5))
        h.link(dist, capsule([0.0, 0, 0], [L[1] - 0.009, 0, 0], 0.009))
        h.joint("%s_j2" % name, "revolute", prox, dist, (L[0], 0, 0), (0, 0, 0), (0, 0, 1),
                (0.0, 0.84, 1.0, 1.5))
        q_names += ["%s_j1" % name, "%s_j2" % name]
        fingers.append(dict(name=name, base="%s_knuckle" % name, tip=dist, tip_point=[L[1], 0, 0],
                            pads=[prox, dist]))
        actuators.append(dict(name=name, ratios=[("%s_j1" % name, 1.0), ("%s_j2" % name, 1.0 / 3.0)],
                              effort=3.0, closing_sign=1, adaptive=True))
    q_names.append("spread_1")
    actuators.append(dict(name="spread", ratios=[("spread_1", 1.0)], effort=1.0, closing_sign=0,
                          adaptive=False))
    spec = dict(description="Barrett-like hand: three two-phalanx fingers, each driven by one actuator "
                            "coupling proximal and distal joints 3 : 1 with breakaway (adaptive); a spread "
                            "actuator rotates fingers 1 and 2 symmetrically (spread_2 mimics spread_1).",
                palm="palm", approach=[0, 0, 1], fingers=fingers, actuators=actuators, stiffness=1.0,
                open=[0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0])
    return h, q_names, spec


def build_parallel_jaw():
    h = Hand("parallel_jaw")
    h.link("palm", [box((0.06, 0.16, 0.04), (0, 0, -0.02))])
    jaw = [box((0.02, 0.01, 0.05), (0, 0, 0.026))]
    h.link("left_jaw", jaw)
    h.link("right_jaw", jaw)
    h.joint("left_jaw_joint", "prismatic", "palm", "left_jaw", (0, 0.05, 0), (0, 0, 0), (0, -1, 0),
            (0.0, 0.044, 60.0, 0.1))
    h.joint("right_jaw_joint", "prismatic", "palm", "right_jaw", (0, -0.05, 0), (0, 0, 0), (0, 1, 0),
            (0.0, 0.044, 60.0, 0.1), mimic=("left_jaw_joint", 1.0, 0.0))
    fingers = [dict(name="left", base="left_jaw", tip="left_jaw", tip_point=[0, -0.005, 0.046],
                    pads=["left_jaw"]),
               dict(name="right", base="right_jaw", tip="right_jaw", tip_point=[0, 0.005, 0.046],
                    pads=["right_jaw"])]
    actuators = [dict(name="jaw", ratios=[("left_jaw_joint", 1.0)], effort=60.0, closing_sign=1,
                      adaptive=False)]
    spec = dict(description="Parallel-jaw gripper: one actuator, two prismatic jaws (right_jaw_joint "
                            "mimics left_jaw_joint); q = travel of each jaw towards the centre, "
                            "opening = 0.09 - 2 q between the pads.",
                palm="palm", approach=[0, 0, 1], fingers=fingers, actuators=actuators, stiffness=1000.0,
                open=[0.0])
    return h, ["left_jaw_joint"], spec


def build_softhand():
    h = Hand("softhand_like")
    h.link("palm", [box((0.080, 0.088, 0.026), (0.0, 0.044, -0.009))])
    fingers_spec = {  # base (m), phalanx lengths (m), capsule radius (m)
        "index": ((-0.025, 0.088, 0.0), (0.045, 0.026, 0.022), 0.0085),
        "middle": ((-0.008, 0.090, 0.0), (0.048, 0.029, 0.024), 0.0085),
        "ring": ((0.009, 0.088, 0.0), (0.045, 0.027, 0.022), 0.0080),
        "little": ((0.025, 0.080, 0.0), (0.035, 0.021, 0.019), 0.0072),
    }
    q_names, fingers = [], []
    ratios = []
    # Thumb: base frame x along the thumb at rest, y_F towards the index in the palm plane, flexion
    # about z_F; j1 rolls the flexion plane about x_F (opposition), j2/j3 flex.
    along = unit([-0.6, 0.8, 0.0])
    flex_dir = unit([0.8, 0.6, 0.0])
    h.link("thumb_base", [])
    h.joint("thumb_base_joint", "fixed", "palm", "thumb_base", (-0.034, 0.022, 0.0),
            finger_rpy(along, flex_dir))
    thumb_L, thumb_r = (0.042, 0.032, 0.028), 0.0100
    h.link("thumb_link1", capsule([0, 0, 0], [thumb_L[0], 0, 0], thumb_r))
    h.joint("thumb_j1", "revolute", "thumb_base", "thumb_link1", (0, 0, 0), (0, 0, 0), (-1, 0, 0),
            (0.0, 1.40, 1.5, 2.0))
    h.link("thumb_link2", capsule([0, 0, 0], [thumb_L[1], 0, 0], thumb_r * 0.9))
    h.joint("thumb_j2", "revolute", "thumb_link1", "thumb_link2", (thumb_L[0], 0, 0), (0, 0, 0), (0, 0, 1),
            (0.0, 1.20, 1.2, 2.0))
    h.link("thumb_link3", capsule([0, 0, 0], [thumb_L[2] - thumb_r * 0.8, 0, 0], thumb_r * 0.8))
    h.joint("thumb_j3", "revolute", "thumb_link2", "thumb_link3", (thumb_L[1], 0, 0), (0, 0, 0), (0, 0, 1),
            (0.0, 1.30, 0.8, 2.0))
    q_names += ["thumb_j1", "thumb_j2", "thumb_j3"]
    ratios += [0.8, 0.7, 0.6]
    fingers.append(dict(name="thumb", base="thumb_link1", tip="thumb_link3", tip_point=[thumb_L[2], 0, 0],
                        pads=["thumb_link2", "thumb_link3"]))
    abd_ratio = {"index": -0.10, "middle": 0.0, "ring": 0.10, "little": 0.20}
    for f in ("index", "middle", "ring", "little"):
        base, L, r = fingers_spec[f]
        h.link("%s_base" % f, [])
        # x_F = palm +y (finger direction), flexion towards +z (the approach side).
        h.joint("%s_base_joint" % f, "fixed", "palm", "%s_base" % f, base, finger_rpy([0, 1, 0], [0, 0, 1]))
        h.link("%s_link1" % f, [])
        h.joint("%s_j1" % f, "revolute", "%s_base" % f, "%s_link1" % f, (0, 0, 0), (0, 0, 0), (0, -1, 0),
                (-0.35, 0.35, 0.5, 2.0))
        parent = "%s_link1" % f
        origin = (0, 0, 0)
        lim = [(0.0, 1.57), (0.0, 1.75), (0.0, 1.40)]
        eff = [1.5, 1.0, 0.6]
        for k in range(3):
            link = "%s_link%d" % (f, k + 2)
            end = L[k] - (r * 0.8 if k == 2 else 0.0)
            h.link(link, capsule([0, 0, 0], [end, 0, 0], r * (1.0 - 0.1 * k)))
            h.joint("%s_j%d" % (f, k + 2), "revolute", parent, link, origin, (0, 0, 0), (0, 0, 1),
                    lim[k] + (eff[k], 2.0))
            parent, origin = link, (L[k], 0, 0)
        q_names += ["%s_j%d" % (f, k) for k in (1, 2, 3, 4)]
        ratios += [abd_ratio[f], 1.0, 1.0, 0.7]
        fingers.append(dict(name=f, base="%s_base" % f, tip="%s_link4" % f, tip_point=[L[2], 0, 0],
                            pads=["%s_link%d" % (f, k) for k in (2, 3, 4)]))
    # Normalise the synergy to unit length so that u is the "synergy activation" (rad per unit).
    n = math.sqrt(sum(r * r for r in ratios))
    ratios = [r / n for r in ratios]
    actuators = [dict(name="synergy", ratios=list(zip(q_names, ratios)), effort=2.0, closing_sign=1,
                      adaptive=True)]
    open_q = [0.0] * len(q_names)
    spec = dict(description="SoftHand-like anthropomorphic hand: 19 joints (thumb 3, fingers 4 each) "
                            "driven by one actuator along a single closing synergy (adaptive); the synergy "
                            "is also stored as basis 'soft_synergy'.",
                palm="palm", approach=[0, 0, 1], fingers=fingers, actuators=actuators, stiffness=0.5,
                open=open_q,
                synergies=[dict(name="soft_synergy", source="the actuator's transmission ratios "
                                "(unit-norm closing synergy)", q0=open_q, rows=[[r] for r in ratios])])
    return h, q_names, spec


# ------------------------------------------------------------------------------------------------

READMES = {
    "anthropomorphic20": ("Anthropomorphic 20-DOF hand (SynGrasp paradigmatic kinematics)", """
Origin: made here for graspq by scripts/generate_hands.py. Its kinematics are exactly those of the
SynGrasp toolbox's paradigmatic hand as specified in /work/shared/docs/paradigmatic-hand.md (standard DH
A = Rz(q)·Tx(a)·Rx(alpha) chains turned into URDF joints: joint k has origin Tx(a_{k-1})·Rx(alpha_{k-1})
and axis z), converted from mm to metres. The collision geometry (capsules = cylinder + 2 spheres per
phalanx, a palm box), joint limits, torque limits, the 24 grasp postures and their PCA synergies are our
own design; no SynGrasp files were copied.

- Joint order q = thumb_j1..thumb_j4, index_j1..j4, middle, ring, little (the paper's q1..q20).
- Root frame = palm = the SynGrasp world frame (palm plane z = 0, fingers along +y at q = 0, flexing
  towards -z). Approach direction (palm normal towards the object) = -z.
- Link `<finger>_link<k>` is SynGrasp's link k: from joint origin k-1 to joint origin k, along the link's
  +x axis, so the SynGrasp contact (finger, link k, alpha) is the point (alpha·a_k, 0, 0) of
  `<finger>_link<k>`; `<finger>_tip` is the fingertip frame T_4.
- Limits and torque limits: see docs/hands.md. Joint stiffness 0.001 N·m/rad = SynGrasp's Kq = I in
  N·mm/rad.
- Synergy basis `pca`: PCA of the postures (mean + 15 principal directions + variances).

Units: m, rad, N·m.
""" + LICENCE),
    "adaptive_gripper_3f": ("Underactuated adaptive three-finger gripper", """
Origin: made here for graspq by scripts/generate_hands.py (Robotiq-3F-like layout, own dimensions).
Three fingers (finger_a opposing finger_b and finger_c) of three box phalanges (0.055, 0.040, 0.030 m)
on knuckle blocks; each finger is driven by one adaptive actuator through fixed transmission ratios
1 : 0.8 : 0.6 (when a proximal phalanx is blocked the distal ones keep closing). A scissor actuator
rotates fingers b and c about the palm normal (scissor_c mimics scissor_b with multiplier -1).
Palm: box 0.12 × 0.14 × 0.05 m below the palm plane z = 0; approach direction +z.

Units: m, rad, N·m.
""" + LICENCE),
    "barrett_like": ("Barrett-like three-finger hand", """
Origin: made here for graspq by scripts/generate_hands.py (BarrettHand-like layout, own dimensions).
Three two-phalanx fingers (proximal box 0.070 m, distal capsule 0.056 m), each driven by one actuator
that couples proximal and distal joints 3 : 1 with breakaway (adaptive); a spread actuator rotates
fingers 1 and 2 symmetrically about the palm normal over [0, pi] (spread_2 mimics spread_1; its axis is
mirrored). finger_3 is fixed to the palm. Palm: cylinder r = 0.045 m below z = 0; approach +z.

Units: m, rad, N·m.
""" + LICENCE),
    "parallel_jaw": ("Parallel-jaw gripper", """
Origin: made here for graspq by scripts/generate_hands.py. One actuator, two prismatic jaws:
right_jaw_joint mimics left_jaw_joint (multiplier 1), each jaw travels q in [0, 0.044] m towards the
centre; the opening between the pads is 0.09 - 2 q m. Jaw force limit 60 N. Palm: box below z = 0;
approach +z.

Units: m, N.
""" + LICENCE),
    "softhand_like": ("SoftHand-like anthropomorphic hand (one synergy)", """
Origin: made here for graspq by scripts/generate_hands.py (Pisa/IIT-SoftHand-like idea, own geometry).
19 joints (thumb: opposition roll + 2 flexions; index..little: ab/adduction + 3 flexions) driven by a
single adaptive actuator along one closing synergy (unit-norm transmission ratios, also stored as the
synergy basis `soft_synergy`). The middle finger's ab/adduction has ratio 0 (passive). Capsule phalanges,
palm box. Fingers point along +y at q = 0 and flex towards +z; approach +z.

Units: m, rad, N·m.
""" + LICENCE),
}


def render():
    files = {}
    for builder in (build_anthropomorphic, build_adaptive3f, build_barrett, build_parallel_jaw, build_softhand):
        h, q_names, spec = builder()
        title, body = READMES[h.name]
        d = h.name
        files[os.path.join(d, h.name + ".urdf")] = h.urdf(title)
        files[os.path.join(d, h.name + ".actuation.yaml")] = write_sidecar(h, q_names, spec)
        files[os.path.join(d, "README.md")] = readme(title, body)
        theta = dict(zip(q_names, spec["open"]))
        hits = self_collisions(h, theta, spec.get("collision_ignore", ()))
        if hits:
            raise SystemExit("%s: self-collision at the open posture: %s" % (h.name, hits))
        for p in spec.get("postures", []):
            limits = {j["name"]: j["limits"] for j in h.joints}
            for name, v in zip(q_names, p["q"]):
                lo, hi = limits[name][0], limits[name][1]
                assert lo <= v <= hi, (h.name, p["name"], name, v)
    return files


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--check", action="store_true", help="exit 1 if a generated file differs")
    args = ap.parse_args()
    files = render()
    changed = []
    for rel, text in sorted(files.items()):
        path = os.path.join(OUT, rel)
        old = open(path).read() if os.path.exists(path) else None
        if old != text:
            changed.append(rel)
            if not args.check:
                os.makedirs(os.path.dirname(path), exist_ok=True)
                with open(path, "w") as f:
                    f.write(text)
    if args.check:
        if changed:
            print("out of date: " + ", ".join(changed))
            return 1
        return 0
    print("wrote %d files (%d changed) in %s" % (len(files), len(changed), OUT))
    return 0


if __name__ == "__main__":
    sys.exit(main())
