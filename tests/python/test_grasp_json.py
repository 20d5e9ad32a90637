"""Grasp.from_json / to_json in the CLI's grasp format: round trips, unit conversion, and a file
written from Python scores the same with the CLI."""

import json

import numpy as np
import pytest

import graspq

GRASPS = ["cube_frictionless_12.json", "fig1_three_contacts.json", "soft_face_centres.json",
          "two_finger_realizable.json"]


@pytest.mark.parametrize("name", [g for g in GRASPS if g != "two_finger_realizable.json"])  # mm: see below
def test_round_trip(name, data_dir):
    g = graspq.Grasp.load(str(data_dir / "grasps" / name))
    d = g.to_dict()
    h = graspq.Grasp.from_json(d)
    assert h.to_dict() == d
    assert graspq.Grasp.from_json(g.to_json()).to_dict() == d
    for space in ("S", "F"):
        assert h.epsilon(space).value == g.epsilon(space).value


def test_written_file_scores_the_same_with_the_cli(cli, tmp_path):
    rng = np.random.default_rng(3)
    p = rng.normal(size=(4, 3))
    n = -p / np.linalg.norm(p, axis=1, keepdims=True)
    g = graspq.Grasp(p, n, friction=[0.3, 0.4, 0.5, 0.6], max_force=2.0, cone="exact",
                     actuation=[[1, 1, 0, 0], [0, 0, 1, 1]], fingers=["a", "a", "b", "b"])
    path = tmp_path / "g.json"
    path.write_text(g.to_json())
    ref = json.loads(cli("score", path).stdout)
    for space, key in (("S", "Q_S"), ("U", "Q_U"), ("F", "Q_F")):
        r = g.epsilon(space)
        assert r.value == ref["measures"][key]["value"]
        assert r.upper == ref["measures"][key]["upper"]


def test_length_unit_is_converted(data_dir):
    g = graspq.Grasp.load(str(data_dir / "grasps" / "two_finger_realizable.json"))  # mm file
    raw = json.loads((data_dir / "grasps" / "two_finger_realizable.json").read_text())
    np.testing.assert_allclose(g.positions, np.array([c["position"] for c in raw["contacts"]]) * 1e-3)
    with pytest.raises(ValueError, match="length unit"):
        g.to_json()  # its robustness fields are in mm: refuse rather than mix units


def test_properties():
    p = np.eye(3)
    g = graspq.Grasp(p, -p, friction=0.5, links=["a", "b", "c"])
    assert g.num_contacts == 3 and g.links == ["a", "b", "c"] and g.actuation is None
    assert g.positions.shape == (3, 3) and g.friction.shape == (3,)
    c = g.conventions
    assert c.reference_point_source == "contact_centroid"
    np.testing.assert_allclose(c.reference_point, p.mean(axis=0))
