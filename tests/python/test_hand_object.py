"""Hand and Object: forward kinematics against the rigid-transform rules, Jacobians against finite
differences of fk, the actuation matrix of the bundled Barrett-like hand, object mass properties and
surface queries against the analytic box."""

import numpy as np
import pytest

import graspq


@pytest.fixture(scope="module")
def hand(data_dir):
    return graspq.Hand.load(str(data_dir / "hands" / "barrett_like" / "barrett_like.urdf"))


def test_hand_basics(hand):
    assert hand.nq == len(hand.joint_names) == hand.lower_limits.shape[0]
    assert hand.link_names[0] == "palm"
    assert np.all(hand.lower_limits <= hand.open_posture) and np.all(hand.open_posture <= hand.upper_limits)
    X = hand.fk(hand.open_posture)
    assert X.shape == (len(hand.link_names), 4, 4)
    np.testing.assert_allclose(X[0], np.eye(4), atol=1e-15)  # the root is the hand frame
    for T in X:
        R = T[:3, :3]
        np.testing.assert_allclose(R.T @ R, np.eye(3), atol=1e-12)
    # A wrist pose moves every link rigidly: X_WL = X_WH X_HL.
    X_WH = np.eye(4)
    c, s = np.cos(0.3), np.sin(0.3)
    X_WH[:3, :3] = [[c, -s, 0], [s, c, 0], [0, 0, 1]]
    X_WH[:3, 3] = [0.1, -0.2, 0.3]
    Xw = hand.fk(hand.open_posture, X_WH)
    np.testing.assert_allclose(Xw, X_WH @ X, atol=1e-14)


def test_point_jacobian_matches_finite_differences(hand):
    rng = np.random.default_rng(5)
    q = hand.lower_limits + rng.uniform(0.2, 0.8, hand.nq) * (hand.upper_limits - hand.lower_limits)
    link = "finger_2_distal"
    li = hand.link_names.index(link)
    p_L = np.array([0.01, 0.005, 0.02, 1.0])
    X = hand.fk(q)
    p_W = (X[li] @ p_L)[:3]
    J = hand.point_jacobian(link, p_W, q)
    assert J.shape == (3, hand.nq)
    h = 1e-6
    Jfd = np.zeros_like(J)
    for k in range(hand.nq):
        dq = np.zeros(hand.nq)
        dq[k] = h
        Jfd[:, k] = ((hand.fk(q + dq)[li] @ p_L)[:3] - (hand.fk(q - dq)[li] @ p_L)[:3]) / (2 * h)
    np.testing.assert_allclose(J, Jfd, atol=1e-8)
    H = hand.hand_jacobian([link, "palm"], np.vstack([p_W, [0, 0, 0.01]]), q)
    np.testing.assert_allclose(H[:3], J, atol=0)
    np.testing.assert_allclose(H[3:], 0, atol=0)  # the palm does not move with q


def test_actuation_matrix_and_labels(hand):
    links = ["finger_1_proximal", "finger_1_distal", "finger_2_distal", "palm"]
    A = hand.actuation_matrix(links)
    assert A.shape[1] == 4
    assert np.all(A[:, 3] == 0)  # the palm is moved by no actuator
    assert np.all((A == 0) | (A == 1))
    labels = hand.finger_labels(links)
    assert labels[3] == "" and labels[0] == labels[1]
    S = hand.actuation_synergy_matrix()
    assert S.shape == (hand.nq, hand.na)


def test_hand_input_errors(hand):
    with pytest.raises(ValueError, match=rf"q: expected shape \({hand.nq},\), got \(2,\)"):
        hand.fk(np.zeros(2))
    with pytest.raises(ValueError, match=r"X_WH: expected shape \(4, 4\)"):
        hand.fk(hand.open_posture, np.eye(3))
    with pytest.raises(ValueError, match=r"X_WH: the rotation block"):
        hand.fk(hand.open_posture, 2 * np.eye(4) - np.diag([0, 0, 0, 1]))
    with pytest.raises(ValueError, match="no_such_link"):
        hand.point_jacobian("no_such_link", np.zeros(3), hand.open_posture)
    with pytest.raises(ValueError, match=r"points_W: expected shape \(n, 3\) with n = len\(links\)"):
        hand.hand_jacobian(["palm"], np.zeros((2, 3)), hand.open_posture)


def test_synergies(data_dir):
    h = graspq.Hand.load(str(data_dir / "hands" / "softhand_like" / "softhand_like.urdf"))
    assert "soft_synergy" in h.synergy_names
    S = h.synergy_matrix("soft_synergy")
    assert S.shape[0] == h.nq
    assert h.synergy_reference_posture("soft_synergy").shape == (h.nq,)
    with pytest.raises(ValueError, match="nope"):
        h.synergy_matrix("nope")


def test_box_object(data_dir):
    o = graspq.Object.load(str(data_dir / "objects" / "box_60x40x80mm.obj"))
    a, b, c = 0.06, 0.04, 0.08
    assert o.volume == pytest.approx(a * b * c, rel=1e-12)
    assert o.mass == pytest.approx(1000 * a * b * c, rel=1e-12)
    m = o.mass
    np.testing.assert_allclose(np.sort(np.diag(o.inertia)),
                               np.sort([m * (b * b + c * c) / 12, m * (a * a + c * c) / 12, m * (a * a + b * b) / 12]),
                               rtol=1e-10)
    com = o.center_of_mass
    assert o.torque_radius == pytest.approx(0.5 * np.sqrt(a * a + b * b + c * c), rel=1e-12)
    # Closest point and signed distance: a point 1 cm outside the +x face, and the centre.
    q = np.array([com + [a / 2 + 0.01, 0, 0], com])
    s, n, d = o.closest_point(q)
    np.testing.assert_allclose(s[0], com + [a / 2, 0, 0], atol=1e-12)
    np.testing.assert_allclose(n[0], [1, 0, 0], atol=1e-12)
    np.testing.assert_allclose(d, [0.01, -b / 2], atol=1e-12)
    np.testing.assert_allclose(o.signed_distance(q), d, atol=0)
    p, nn = o.sample_surface(100, seed=1)
    assert p.shape == (100, 3) and np.all(np.abs(o.signed_distance(p)) < 1e-12)
    assert np.array_equal(o.sample_surface(100, seed=1)[0], p)
    with pytest.raises(ValueError, match=r"points_O: expected shape \(k, 3\)"):
        o.signed_distance(np.zeros(3))


def test_scaled_object_and_mass(data_dir):
    o = graspq.Object.load(str(data_dir / "objects" / "box_60x40x80mm_in_mm.stl"), scale=1e-3, mass=0.5)
    assert o.volume == pytest.approx(0.06 * 0.04 * 0.08, rel=1e-9)
    assert o.mass == pytest.approx(0.5, rel=1e-12)
