"""graspq.plan and graspq.rank against the CLI: the same documents for the same arguments (timings aside),
planned grasps that re-score identically, viewer scenes, and the error mappings of both."""

import json
from pathlib import Path

import numpy as np
import pytest

import graspq

from test_quality import assert_json_close

# Keys whose values are measured times (they differ between any two runs).
TIMING_KEYS = ("seconds", "timings_s", "evaluations_per_second", "distinct_force_closure_per_second")


def strip_timings(doc):
    if isinstance(doc, dict):
        return {k: strip_timings(v) for k, v in doc.items() if k not in TIMING_KEYS}
    if isinstance(doc, list):
        return [strip_timings(v) for v in doc]
    return doc


@pytest.fixture(scope="module")
def jaw_on_box(data_dir, cli):
    """One small planning problem, planned by the CLI and by Python with the same arguments."""
    urdf = data_dir / "hands" / "parallel_jaw" / "parallel_jaw.urdf"
    mesh = data_dir / "objects" / "box_60x40x80mm.obj"
    args = dict(samples=300, grasps=2, seed=1, threads=1)
    ref = json.loads(cli("plan", "--hand", urdf, "--object", mesh, "--samples", 300, "--grasps", 2, "--seed", 1,
                         "--threads", 1).stdout)
    hand = graspq.Hand.load(str(urdf))
    obj = graspq.Object.load(str(mesh))
    result = graspq.plan(hand, obj, **args)
    return hand, obj, result, ref


def test_plan_document_equals_cli(jaw_on_box):
    _, _, result, ref = jaw_on_box
    doc = json.loads(result.to_json())
    assert doc == result.to_dict()
    assert result.status == ref["status"] == "success"
    assert len(result.grasps) == 2
    assert_json_close(strip_timings(doc), strip_timings(ref), skip=TIMING_KEYS)
    # Not a vacuous comparison: the documents hold the grasps and the options.
    assert doc["grasps"][0]["measures"]["Q_U"]["value"] > 0
    assert doc["options"]["max_samples"] == 300


def test_planned_grasps_as_arrays(jaw_on_box):
    hand, _, result, _ = jaw_on_box
    for g, entry in zip(result.grasps, result.to_dict()["grasps"]):
        X = g.wrist_pose
        assert X.shape == (4, 4)
        np.testing.assert_allclose(X[:3, 3], entry["wrist_pose"]["position"], rtol=0, atol=1e-15)
        np.testing.assert_allclose(X[:3, :3].T @ X[:3, :3], np.eye(3), atol=1e-12)
        assert g.q.shape == (hand.nq,)
        np.testing.assert_array_equal(g.q, entry["q"])
        n = len(entry["hand_contacts"])
        assert g.contact_points.shape == g.contact_normals.shape == (n, 3)
        np.testing.assert_array_equal(g.contact_points, [c["point"] for c in entry["hand_contacts"]])
        np.testing.assert_allclose(np.linalg.norm(g.contact_normals, axis=1), 1.0, atol=1e-12)
        assert g.contact_links == [c["link"] for c in entry["hand_contacts"]]
        assert g.score == entry["score"] and g.rank == entry["rank"]
        # The scoreable grasp re-scores to the planner's measures.
        scored = g.grasp.score()["measures"]
        for q in ("Q_S", "Q_F", "Q_U"):
            assert scored[q]["value"] == pytest.approx(g.measures[q]["value"], rel=1e-12, abs=0)


def test_plan_is_deterministic_given_a_seed(jaw_on_box):
    hand, obj, result, _ = jaw_on_box
    again = graspq.plan(hand, obj, samples=300, grasps=2, seed=1, threads=2)
    assert strip_timings(json.loads(again.to_json()))["grasps"] == strip_timings(result.to_dict())["grasps"]


def test_plan_writes_viewer_scenes(jaw_on_box, tmp_path):
    _, _, result, _ = jaw_on_box
    glb = tmp_path / "plan.glb"
    html = tmp_path / "plan.html"
    result.write_scene(str(glb))
    data = glb.read_bytes()
    assert data[:4] == b"glTF" and int.from_bytes(data[8:12], "little") == len(data)
    try:
        result.write_scene(str(html))
    except ValueError as e:  # a build without viewer/node_modules (scripts/install-deps.sh installs them)
        assert "built without the browser viewer" in str(e)
    else:
        assert "<html" in html.read_text()[:2000].lower()
    with pytest.raises(ValueError, match="write_scene"):
        result.write_scene(str(tmp_path / "plan.png"))


def test_plan_errors_are_value_errors(jaw_on_box):
    hand, obj, _, _ = jaw_on_box
    with pytest.raises(ValueError, match="objective"):
        graspq.plan(hand, obj, objective="bogus")
    with pytest.raises(ValueError):
        graspq.plan(hand, obj, grasps=0)


def contact_set_candidates(data_dir):
    names = ["fig1_three_contacts.json", "two_finger_realizable.json", "soft_face_centres.json"]
    return [{"id": n, "grasp": json.loads((data_dir / "grasps" / n).read_text())} for n in names]


def test_rank_equals_cli_for_files_and_python_lists(data_dir, cli, tmp_path):
    candidates = contact_set_candidates(data_dir)
    path = tmp_path / "cands.json"
    path.write_text(json.dumps({"candidates": candidates}))
    ref = json.loads(cli("rank", path, "--threads", 1).stdout)
    from_file = graspq.rank(str(path), threads=1)
    assert from_file.exit_code == 0 and not from_file.completed_with_failures
    assert_json_close(strip_timings(from_file.document), strip_timings(ref), skip=TIMING_KEYS)
    from_list = graspq.rank(candidates, threads=2)
    doc = from_list.document
    assert doc["source"] == "<python>"
    assert_json_close(strip_timings(doc)["candidates"], strip_timings(ref)["candidates"], skip=TIMING_KEYS)
    assert len(doc["candidates"]) == 3
    assert json.loads(from_list.to_json()) == doc


def test_rank_top_k_keeps_the_best(data_dir):
    candidates = contact_set_candidates(data_dir)
    full = graspq.rank(candidates, measures="Q_S,Q_F", sort_by="Q_F").document
    top = graspq.rank(candidates, measures="Q_S,Q_F", sort_by="Q_F", top=1).document
    assert len(full["candidates"]) == 3 and len(top["candidates"]) == 1
    assert top["candidates"][0]["id"] == full["candidates"][0]["id"]
    values = [c["measures"]["Q_F"]["value"] for c in full["candidates"]]
    assert values == sorted(values, reverse=True)


def test_rank_errors_are_value_errors(data_dir, tmp_path):
    with pytest.raises(ValueError, match="Q_X"):
        graspq.rank(contact_set_candidates(data_dir), measures="Q_X")
    with pytest.raises(ValueError, match="candidates"):
        graspq.rank([{"id": 1, "contactz": []}])
    with pytest.raises(ValueError, match="on_error"):
        graspq.rank(contact_set_candidates(data_dir), on_error="ignore")
    with pytest.raises(ValueError, match="top: expected an integer"):
        graspq.rank(contact_set_candidates(data_dir), top=1.5)
    with pytest.raises(ValueError, match="top: must be a positive integer"):
        graspq.rank(contact_set_candidates(data_dir), top=0)
    with pytest.raises(ValueError, match="no_such_file"):
        graspq.rank(str(tmp_path / "no_such_file.json"))


def test_plan_robust_qu_equals_cli(data_dir, cli):
    urdf = data_dir / "hands" / "parallel_jaw" / "parallel_jaw.urdf"
    mesh = data_dir / "objects" / "box_60x40x80mm.obj"
    ref = json.loads(cli("plan", "--hand", urdf, "--object", mesh, "--samples", 300, "--grasps", 1, "--seed", 1,
                         "--threads", 1, "--placement", "retreat", "--objective", "robust_qu", "--uncertainty", 0.0005,
                         "--object-translation-uncertainty", 0.0001, "--object-rotation-uncertainty", 0.001).stdout)
    got = graspq.plan(graspq.Hand.load(str(urdf)), graspq.Object.load(str(mesh)), samples=300, grasps=1, seed=1,
                      threads=1, placement="retreat", objective="robust_qu", uncertainty=0.0005, object_translation_uncertainty=0.0001,
                      object_rotation_uncertainty=0.001)
    assert_json_close(strip_timings(got.to_dict()), strip_timings(ref), skip=TIMING_KEYS)
    assert got.grasps and got.grasps[0].measures["Q_U"]["worst_case"]["status"] == "certified"


def test_plan_quasi_static_closing_matches_the_cli(cli, data_dir):
    urdf = data_dir / "hands" / "adaptive_gripper_3f" / "adaptive_gripper_3f.urdf"
    mesh = data_dir / "objects" / "cylinder_r30mm_h100mm.obj"
    ref = json.loads(cli("plan", "--hand", urdf, "--object", mesh, "--samples", 200, "--grasps", 2, "--seed", 1,
                         "--threads", 1, "--no-refine", "--adaptive-closing", "quasi_static").stdout)
    got = graspq.plan(graspq.Hand.load(str(urdf)), graspq.Object.load(str(mesh)), samples=200, grasps=2, seed=1,
                      threads=1, refine=False, adaptive_closing="quasi_static")
    assert_json_close(strip_timings(got.to_dict()), strip_timings(ref), skip=TIMING_KEYS)
    assert got.to_dict()["options"]["closing"]["adaptive"] == "quasi_static"
    with pytest.raises(ValueError, match="adaptive closing"):
        graspq.plan(graspq.Hand.load(str(urdf)), graspq.Object.load(str(mesh)), samples=10, adaptive_closing="slide")


def test_plan_opposition_and_local_search_match_the_cli(cli, data_dir):
    urdf = data_dir / "hands" / "adaptive_gripper_3f" / "adaptive_gripper_3f.urdf"
    mesh = data_dir / "objects" / "cylinder_r30mm_h100mm.obj"
    ref = json.loads(cli("plan", "--hand", urdf, "--object", mesh, "--samples", 200, "--grasps", 2, "--seed", 1,
                         "--threads", 1, "--no-refine", "--opposition-ratio", 1, "--local-search", 0.25).stdout)
    got = graspq.plan(graspq.Hand.load(str(urdf)), graspq.Object.load(str(mesh)), samples=200, grasps=2, seed=1,
                      threads=1, refine=False, opposition_ratio=1.0, local_search=0.25)
    assert_json_close(strip_timings(got.to_dict()), strip_timings(ref), skip=TIMING_KEYS)
    assert got.to_dict()["options"]["opposition_ratio"] == 1.0
    assert got.to_dict()["options"]["local_search"]["ratio"] == 0.25
    assert got.to_dict()["summary"]["local_samples"] > 0
    with pytest.raises(ValueError, match="opposition_ratio"):
        graspq.plan(graspq.Hand.load(str(urdf)), graspq.Object.load(str(mesh)), samples=10, opposition_ratio=1.5)
