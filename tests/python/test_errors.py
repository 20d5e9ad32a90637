"""Every error mapping: wrong shapes, dtypes, NaN/inf, bad option values -> graspq.InputError (a
ValueError) naming the argument and the expected shape; the grasp JSON errors carry the CLI's
message; never a crash or a silent broadcast."""

import json

import numpy as np
import pytest

import graspq
from graspq import quality

P = np.array([[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0]], dtype=float)
N = -P


def test_input_error_is_a_value_error():
    assert issubclass(graspq.InputError, ValueError)
    assert issubclass(graspq.InternalError, RuntimeError)


@pytest.mark.parametrize("kwargs, message", [
    (dict(positions=P[:, :2], normals=N), r"positions: expected shape \(n, 3\), got \(4, 2\)"),
    (dict(positions=P.ravel(), normals=N), r"positions: expected shape \(n, 3\), got \(12,\)"),
    (dict(positions=P, normals=N[:3]), r"normals: expected shape \(n, 3\) with n = len\(positions\), got \(3, 3\)"),
    (dict(positions=P, normals=N[:1]), r"normals: expected shape .*got \(1, 3\)"),  # no broadcast
    (dict(positions=np.zeros((0, 3)), normals=np.zeros((0, 3))), r"n >= 1"),
    (dict(positions=P.astype(complex), normals=N), r"positions: expected a real .*dtype complex128"),
    (dict(positions=P.astype(bool), normals=N), r"positions: expected a real .*dtype bool"),
    (dict(positions=[[1, 0], [0, 1, 2]], normals=N), r"positions: .*(ragged|cannot convert)"),
    (dict(positions="abc", normals=N), r"positions: expected a real"),
    (dict(positions=None, normals=N), r"positions: expected an array of shape \(n, 3\), got None"),
])
def test_shape_and_dtype_errors(kwargs, message):
    with pytest.raises(graspq.InputError, match=message):
        quality.epsilon(**kwargs)


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_non_finite_positions_name_the_entry(bad):
    p = P.copy()
    p[2, 1] = bad
    with pytest.raises(ValueError, match=r"positions\[2, 1\]: must be finite"):
        quality.epsilon(p, N)


@pytest.mark.parametrize("kwargs, message", [
    (dict(friction=np.array([0.5, 0.5])), r"friction: expected shape \(4,\) or a scalar, got \(2,\)"),
    (dict(friction=np.nan), r"friction: must be finite"),
    (dict(friction=-0.5), r"contact 0.*friction"),
    (dict(max_force=np.ones((4, 1))), r"max_force: expected shape \(4,\) or a scalar, got \(4, 1\)"),
    (dict(reference_point=[0, 0]), r"reference_point: expected shape \(3,\), got \(2,\)"),
    (dict(reference_point=[0, np.nan, 0]), r"reference_point\[1\]: must be finite"),
    (dict(torque_radius=-1.0), r"torque_radius"),
    (dict(torque_radius=np.ones(2)), r"torque_radius: expected a real number"),
    (dict(space="Q"), r"space: expected one of 'F', 'S', 'U', got 'Q'"),
    (dict(space="U"), r"actuation"),
    (dict(cone="round"), r"cone: expected one of 'exact', 'linear', got 'round'"),
    (dict(force_bound="x"), r"force_bound: expected one of"),
    (dict(edges=2), r"cone.edges"),
    (dict(actuation=np.ones((2, 3))), r"actuation: expected shape \(n_a, n\) with n = len\(positions\), got \(2, 3\)"),
    (dict(actuation=-np.ones((1, 4))), r"actuation"),
    (dict(relative_tolerance=2.0), r"relative_tolerance"),
    (dict(max_support_queries=0), r"max_support_queries"),
    (dict(fingers=["a"]), r"fingers: expected 4 labels"),
    (dict(tangents=np.ones((4, 2))), r"tangents: expected shape \(n, 3\)"),
    (dict(object_center_of_mass=[0, 0, 0]), r"give both or neither"),
])
def test_option_errors(kwargs, message):
    with pytest.raises(ValueError, match=message):
        quality.epsilon(P, N, **kwargs)


def test_zero_normal_is_an_input_error():
    n = N.copy()
    n[1] = 0
    with pytest.raises(graspq.InputError, match="contact 1"):
        quality.epsilon(P, n)


def test_robustness_errors():
    J = np.ones((12, 2))
    with pytest.raises(ValueError, match=r"hand_jacobian: expected shape \(3n, nq\), got \(11, 2\)"):
        quality.pcr(P, N, np.ones((11, 2)))
    with pytest.raises(ValueError, match=r"joint_stiffness: expected shape \(nq,\)"):
        quality.pcr(P, N, J, joint_stiffness=np.ones(3))
    with pytest.raises(ValueError, match=r"synergies: expected shape \(nq, nz\)"):
        quality.pgr(P, N, J, synergies=np.ones((3, 1)))
    with pytest.raises(ValueError, match=r"method"):
        quality.pcr(P, N, J, method="fast")
    with pytest.raises(ValueError, match=r"external_wrench: expected shape \(6,\)"):
        quality.pcr(P, N, J, external_wrench=np.ones(3))
    with pytest.raises(ValueError, match=r"jacobians: expected shape \(n, 3, nq\)"):
        quality.realizable_forces(P, N, np.ones((4, 3)), np.ones(2))


def test_grasp_json_errors_have_the_cli_message(cli, tmp_path):
    """The same bad file gives the same message from Python as from `graspq score` (exit code 2)."""
    bad = {"contacts": [{"position": [0, 0, 0], "normal": [0, 0, 1], "friction": -0.5}]}
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(bad))
    proc = cli("score", path, check=False)
    assert proc.returncode == 2
    with pytest.raises(graspq.InputError) as e:
        graspq.Grasp.load(str(path))
    assert str(e.value) in proc.stderr
    assert "contacts[0].friction" in str(e.value)
    # The same from a dict or text, with the caller's source name.
    with pytest.raises(ValueError, match=r"^mine: contacts\[0\]\.friction"):
        graspq.Grasp.from_json(bad, source="mine")
    with pytest.raises(ValueError, match=r"not valid JSON"):
        graspq.Grasp.from_json("{", source="text")
    with pytest.raises(ValueError, match=r"torque_raduis"):
        graspq.Grasp.from_json({**bad, "torque_raduis": 1.0})
    with pytest.raises(ValueError, match=r"x: must be finite"):
        graspq.Grasp.from_json({"x": float("nan")})
    with pytest.raises(ValueError, match=r"cannot be written as JSON"):
        graspq.Grasp.from_json({"x": object()})


def test_missing_files_raise_value_error(tmp_path):
    with pytest.raises(ValueError, match="nothing.json"):
        graspq.Grasp.load(str(tmp_path / "nothing.json"))
    with pytest.raises(ValueError, match="nothing.urdf"):
        graspq.Hand.load(str(tmp_path / "nothing.urdf"))
    with pytest.raises(ValueError, match="nothing.obj"):
        graspq.Object.load(str(tmp_path / "nothing.obj"))
    with pytest.raises(ValueError, match="scale"):
        graspq.Object.load(str(tmp_path / "nothing.obj"), scale=-1.0)
