"""Q_eps from arrays and from grasp files equals `graspq score` to 1e-12 on the bundled example
grasps; PCR/PGR/internal forces of the file with a hand Jacobian equal the CLI's; the array API gives
the same numbers as the grasp API; analytic cases."""

import json
import math

import numpy as np
import pytest

import graspq
from graspq import quality

TOL = 1e-12
GRASPS = ["cube_frictionless_12.json", "fig1_three_contacts.json", "soft_face_centres.json",
          "two_finger_realizable.json"]


def close(a, b, tol=TOL):
    return abs(a - b) <= tol * max(1.0, abs(a), abs(b))


def assert_json_close(py, ref, path="", skip=("seconds",)):
    """Recursive equality of two JSON values: numbers to TOL (relative), all else exact."""
    if isinstance(ref, dict):
        assert isinstance(py, dict), path
        assert set(py) == set(ref), f"{path}: keys {sorted(py)} vs {sorted(ref)}"
        for k in ref:
            if k not in skip:
                assert_json_close(py[k], ref[k], f"{path}.{k}", skip)
    elif isinstance(ref, list):
        assert isinstance(py, list) and len(py) == len(ref), path
        for i, (a, b) in enumerate(zip(py, ref)):
            assert_json_close(a, b, f"{path}[{i}]", skip)
    elif isinstance(ref, bool) or ref is None or isinstance(ref, str):
        assert py == ref, f"{path}: {py!r} vs {ref!r}"
    else:
        assert close(float(py), float(ref)), f"{path}: {py!r} vs {ref!r}"


@pytest.mark.parametrize("name", GRASPS)
def test_score_equals_cli(name, data_dir, score_cli):
    path = data_dir / "grasps" / name
    ref = score_cli(path)
    mine = graspq.Grasp.load(str(path)).score()
    for key in ("measures", "conventions", "contacts"):
        assert_json_close(mine[key], ref[key], key)
    if "internal_forces" in ref:
        assert_json_close(mine["internal_forces"], ref["internal_forces"], "internal_forces")


@pytest.mark.parametrize("name", GRASPS)
def test_epsilon_from_arrays_equals_cli(name, data_dir, score_cli):
    """What a simulator user does: contacts as arrays -> quality.epsilon; same numbers as the CLI."""
    path = data_dir / "grasps" / name
    ref = score_cli(path)
    g = graspq.Grasp.load(str(path))
    raw = json.loads(path.read_text())
    if raw.get("length_unit", "m") == "m":
        doc = g.to_dict()  # SI units
    else:  # to_dict refuses to mix SI with the robustness fields in mm: take the values from g
        assert "reference_point" not in raw and "torque_radius" not in raw
        doc = {k: raw[k] for k in ("cone", "force_bound", "actuation") if k in raw}
        doc["contacts"] = [{"position": p, "normal": n, "friction": mu, "max_force": f}
                           for p, n, mu, f in zip(g.positions, g.normals, g.friction, g.max_force)]
    contacts = doc["contacts"]
    kw = dict(
        friction=np.array([c["friction"] for c in contacts]),
        max_force=np.array([c["max_force"] for c in contacts]),
        torsional_friction=np.array([c.get("torsional_friction", 0.0) for c in contacts]),
        soft_finger=any(c.get("model") == "soft_finger" for c in contacts),
        force_bound=doc.get("force_bound", "normal"), cone=doc.get("cone", {}).get("model", "linear"),
        edges=doc.get("cone", {}).get("edges", 8),
        reference_point=doc.get("reference_point"), torque_radius=doc.get("torque_radius"),
        actuation=doc.get("actuation"),
    )
    if any("tangent" in c for c in contacts):
        kw["tangents"] = np.array([c["tangent"] for c in contacts])
    positions = np.array([c["position"] for c in contacts])
    normals = np.array([c["normal"] for c in contacts])
    for measure, space in (("Q_S", "S"), ("Q_F", "F"), ("Q_U", "U")):
        if measure not in ref["measures"]:
            continue
        r = quality.epsilon(positions, normals, space=space, **kw)
        m = ref["measures"][measure]
        assert close(r.value, m["value"]) and close(r.lower, m["lower"]) and close(r.upper, m["upper"])
        assert r.status == m["status"]
        assert r.support_queries == m["support_queries"]
        np.testing.assert_allclose(r.weakest_direction, m["weakest_direction"], rtol=0, atol=TOL)
        want = {k: v for k, v in ref["conventions"].items() if k not in ("actuation", "file_length_unit_in_m")}
        # The arrays pass every contact's force bound explicitly, so the force-limit model is `given`, even
        # where the CLI derived the same bounds from the file's hand Jacobian (`paper`, Sec. III-C).
        assert ref["conventions"].get("force_limits") in ("given", "paper")
        want["force_limits"] = "given"
        assert_json_close(r.conventions.to_dict(), want)
        assert_json_close(r.to_dict(), m)


def test_robustness_from_arrays_equals_cli(data_dir, score_cli):
    path = data_dir / "grasps" / "two_finger_realizable.json"
    ref = score_cli(path)
    raw = json.loads(path.read_text())
    g = graspq.Grasp.load(str(path))
    mm = 1e-3
    J = np.array(raw["hand_jacobian"]) * mm
    kw = dict(friction=g.friction, max_force=g.max_force)
    if "joint_stiffness" in raw:
        kw["joint_stiffness"] = np.asarray(raw["joint_stiffness"], dtype=float) * mm
    assert "contact_stiffness" not in raw and "synergies" not in raw and "external_wrench" not in raw
    p = quality.pcr(g.positions, g.normals, J, **kw)
    assert close(p.value, ref["measures"]["PCR"]["value"])
    assert p.status == ref["measures"]["PCR"]["status"]
    r = quality.pgr(g.positions, g.normals, J, **kw)
    assert close(r.value, ref["measures"]["PGR"]["value"])
    assert r.best_combination == ref["measures"]["PGR"]["best_combination"]
    e = quality.internal_forces(g.positions, g.normals, J, **kw)
    assert e.dimension == ref["internal_forces"]["dimension"]
    P = e.basis @ e.basis.T
    B = np.array(ref["internal_forces"]["basis_world"])
    np.testing.assert_allclose(P, B @ B.T, atol=1e-9)


def test_realizable_forces_equal_cli(data_dir, score_cli):
    path = data_dir / "grasps" / "two_finger_realizable.json"
    ref = score_cli(path)
    raw = json.loads(path.read_text())
    g = graspq.Grasp.load(str(path))
    J = np.array(raw["hand_jacobian"]) * 1e-3
    n = g.num_contacts
    jac = J.reshape(n, 3, -1)
    limits = np.array(raw["joint_torque_limits"]) * 1e-3  # N mm -> N m
    r = quality.realizable_forces(g.positions, g.normals, jac, limits, fingers=g.fingers)
    for i, c in enumerate(ref["contacts"]):
        assert close(r.max_normal_force[i], c["realizable_max_force"])
        assert r.limiting_joint[i] == c["limiting_joint"]


def test_grasp_object_and_function_agree():
    rng = np.random.default_rng(7)
    p = rng.normal(size=(5, 3))
    n = -p / np.linalg.norm(p, axis=1, keepdims=True)
    for space in "SF":
        a = quality.epsilon(p, n, friction=0.4, space=space)
        b = graspq.Grasp(p, n, friction=0.4).epsilon(space)
        assert a.value == b.value and a.support_queries == b.support_queries


def test_analytic_frictionless_octahedron():
    """Six frictionless unit contacts at the faces of a cube are not force closure (no torque);
    with friction they are. Q_S <= Q_F always (GWS_S is a subset of GWS_F)."""
    p = np.array([[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1]], dtype=float)
    n = -p
    r = quality.epsilon(p, n, friction=0.0, space="F")
    assert r.status in ("not_force_closure", "degenerate") and r.value == 0.0
    assert r.certificate is not None and r.certificate.shape == (6,)
    s = quality.epsilon(p, n, friction=0.5, space="S")
    f = quality.epsilon(p, n, friction=0.5, space="F")
    assert s.force_closure and f.force_closure and 0 < s.value <= f.value
    # Scaling every force bound by k scales Q by k (the GWS scales).
    f3 = quality.epsilon(p, n, friction=0.5, max_force=3.0, space="F")
    assert close(f3.value, 3.0 * f.value, 1e-9)


def test_non_contiguous_and_integer_arrays_are_accepted():
    base = np.zeros((6, 6))
    p = np.array([[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1]])  # int64
    base[:, ::2] = p
    strided = base[:, ::2]
    assert not strided.flags.c_contiguous
    a = quality.epsilon(strided, -p, friction=0.5)
    b = quality.epsilon(p.astype(float), -p.astype(float), friction=0.5)
    assert a.value == b.value
    f_order = np.asfortranarray(p.astype(float))
    assert quality.epsilon(f_order, -f_order, friction=0.5).value == b.value


def test_pgr_method_syngrasp_equals_cli(data_dir, cli):
    """pgr_method='syngrasp' (the SynGrasp toolbox's BruteForcePGR, reproduced) gives the CLI's number."""
    path = data_dir / "grasps" / "two_finger_realizable.json"
    ref = json.loads(cli("score", "--pgr-method", "syngrasp", str(path)).stdout)["measures"]["PGR"]
    assert ref["pgr_method"] == "syngrasp"
    raw = json.loads(path.read_text())
    g = graspq.Grasp.load(str(path))
    mm = 1e-3
    J = np.array(raw["hand_jacobian"]) * mm
    kw = dict(friction=g.friction, max_force=g.max_force)
    if "joint_stiffness" in raw:
        kw["joint_stiffness"] = np.asarray(raw["joint_stiffness"], dtype=float) * mm
    r = quality.pgr(g.positions, g.normals, J, pgr_method="syngrasp", **kw)
    assert close(r.value, ref["value"])
    assert r.best_combination == ref["best_combination"]
    with pytest.raises(ValueError, match="pgr_method"):
        quality.pgr(g.positions, g.normals, J, pgr_method="toolbox", **kw)
