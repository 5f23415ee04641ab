"""The rotation library against scipy's Rotation (Debian python3-scipy, an independent
implementation; note its quaternions are scalar last) and against hand-derived cases."""

import math

import numpy as np
import pytest
from scipy.spatial.transform import Rotation, Slerp

import imud

RNG = np.random.default_rng(20)
Q = RNG.normal(size=(200, 4))
Q /= np.linalg.norm(Q, axis=1, keepdims=True)
# The hard cases: identity, tiny angles, exactly π and near π, both signs.
HARD = np.array([[1, 0, 0, 0], [-1, 0, 0, 0], [math.cos(5e-6), math.sin(5e-6), 0, 0], [0, 1, 0, 0], [0, 0, 0, -1],
                 [0, 0.6, 0.8, 0], [1e-9, 0, 1, 0], [-1e-9, 0.6, 0, 0.8]], dtype=float)
HARD /= np.linalg.norm(HARD, axis=1, keepdims=True)
ALL = np.vstack([Q, HARD])


def scipy_rot(q_wxyz):
    return Rotation.from_quat(np.roll(q_wxyz, -1, axis=-1))


def assert_same_rotation(qa, qb, atol=1e-12):
    """q and -q are one rotation."""
    dots = np.abs(np.sum(np.atleast_2d(qa) * np.atleast_2d(qb), axis=1))
    np.testing.assert_allclose(dots, 1.0, atol=atol)


def test_matrix_both_ways():
    np.testing.assert_allclose(imud.quat_to_matrix(ALL), scipy_rot(ALL).as_matrix(), atol=1e-14)
    assert_same_rotation(imud.matrix_to_quat(scipy_rot(ALL).as_matrix()), ALL)
    assert (imud.matrix_to_quat(scipy_rot(ALL).as_matrix())[:, 0] >= 0).all()
    assert imud.quat_to_matrix(ALL[0]).shape == (3, 3)


def test_rotation_vectors():
    rv = scipy_rot(ALL).as_rotvec()
    ours = imud.quat_to_rotvec(ALL)
    # At exactly π, v and -v are the same rotation; compare the rotations there.
    np.testing.assert_allclose(imud.rotvec_to_matrix(ours), scipy_rot(ALL).as_matrix(), atol=1e-12)
    away = np.linalg.norm(rv, axis=1) < math.pi - 1e-6
    np.testing.assert_allclose(ours[away], rv[away], atol=1e-12)
    assert_same_rotation(imud.rotvec_to_quat(rv), ALL)
    np.testing.assert_allclose(imud.rotvec_to_matrix(rv), Rotation.from_rotvec(rv).as_matrix(), atol=1e-12)
    np.testing.assert_allclose(imud.rotvec_to_matrix(imud.matrix_to_rotvec(scipy_rot(ALL).as_matrix())),
                               scipy_rot(ALL).as_matrix(), atol=1e-12)


def test_axis_angle():
    axis, angle = imud.quat_to_axis_angle(Q)
    np.testing.assert_allclose(axis * angle[:, None], scipy_rot(Q).as_rotvec(), atol=1e-12)
    assert_same_rotation(imud.axis_angle_to_quat(axis, angle), Q)
    # Hand-derived: 90° about z is [cos 45°, 0, 0, sin 45°]; one axis pairs with a batch of angles.
    np.testing.assert_allclose(imud.axis_angle_to_quat([0, 0, 2], math.pi / 2), [math.sqrt(0.5), 0, 0, math.sqrt(0.5)])
    assert imud.axis_angle_to_quat([0, 0, 1], [0.1, 0.2, 0.3]).shape == (3, 4)


def test_24_euler_conventions():
    seqs = imud.euler_sequences()
    assert len(seqs) == 24 and len(set(seqs)) == 24
    for seq in seqs:
        letters, frame = seq.split("-")
        scipy_seq = letters.upper() if frame == "intrinsic" else letters.lower()
        angles = scipy_rot(Q).as_euler(scipy_seq)
        assert_same_rotation(imud.euler_to_quat(angles, seq), Q)
        ours = imud.quat_to_euler(Q, seq)
        np.testing.assert_allclose(ours, angles, atol=1e-9, err_msg=seq)
    # No suffix means intrinsic; lower case letters too.
    np.testing.assert_array_equal(imud.quat_to_euler(Q, "zyx"), imud.quat_to_euler(Q, "ZYX-intrinsic"))


def test_gimbal_lock_hand_derived():
    # Yaw 0.3, pitch exactly +90°, roll 0.2 (intrinsic ZYX): only yaw − roll is determined; the rule
    # puts all of it into a1 and zeroes a3.
    q = imud.euler_to_quat([0.3, math.pi / 2, 0.2], "ZYX")
    angles, locked = imud.quat_to_euler(q, "ZYX", gimbal_lock=True)
    assert locked
    np.testing.assert_allclose(angles, [0.1, math.pi / 2, 0.0], atol=1e-9)
    with pytest.raises(ValueError, match="unknown Euler sequence 'ZZY'"):
        imud.quat_to_euler(q, "ZZY")


def test_products_inverse_rotate():
    a, b = Q[:100], Q[100:]
    assert_same_rotation(imud.quat_multiply(a, b), (scipy_rot(a) * scipy_rot(b)).as_quat()[:, [3, 0, 1, 2]])
    assert_same_rotation(imud.quat_inverse(a), scipy_rot(a).inv().as_quat()[:, [3, 0, 1, 2]])
    # q⁻¹ = q*/‖q‖² for a non-unit q.
    np.testing.assert_allclose(imud.quat_inverse([2, 0, 0, 0]), [0.5, 0, 0, 0])
    v = RNG.normal(size=(100, 3))
    np.testing.assert_allclose(imud.quat_rotate(a, v), scipy_rot(a).apply(v), atol=1e-12)
    np.testing.assert_allclose(imud.quat_rotate(a[0], v), scipy_rot(a[0]).apply(v), atol=1e-12)
    np.testing.assert_allclose(imud.angle_between(a, b), (scipy_rot(a).inv() * scipy_rot(b)).magnitude(), atol=1e-9)
    np.testing.assert_allclose(imud.angle_between(a, -a), 0.0, atol=1e-7)
    assert (imud.quat_canonical(-np.abs(Q))[:, 0] >= 0).all()


def test_slerp():
    a, b = Q[0], Q[1]
    t = np.linspace(0, 1, 11)
    expected = Slerp([0, 1], scipy_rot(np.array([a, b])))(t).as_quat()[:, [3, 0, 1, 2]]
    assert_same_rotation(imud.slerp(a, b, t), expected)
    # The shorter arc: -b is b.
    assert_same_rotation(imud.slerp(a, -b, t), expected)
    # Hand-derived: halfway from identity to 90° about x is 45° about x.
    np.testing.assert_allclose(imud.slerp([1, 0, 0, 0], [math.sqrt(0.5), math.sqrt(0.5), 0, 0], 0.5),
                               [math.cos(math.pi / 8), math.sin(math.pi / 8), 0, 0], atol=1e-15)
    with pytest.raises(ValueError, match="batches of different lengths: 3 and 11"):
        imud.slerp(Q[:3], b, t)


def test_swing_twist_hand_derived():
    # q = R_y(0.3) R_x(0.5): twist about x by 0.5, swing about y by 0.3.
    ry = [math.cos(0.15), 0, math.sin(0.15), 0]
    rx = [math.cos(0.25), math.sin(0.25), 0, 0]
    q = imud.quat_multiply(ry, rx)
    swing, twist, swing_angle, twist_angle = imud.swing_twist(q, [1, 0, 0])
    np.testing.assert_allclose(swing, ry, atol=1e-15)
    np.testing.assert_allclose(twist, rx, atol=1e-15)
    assert swing_angle == pytest.approx(0.3) and twist_angle == pytest.approx(0.5)
    # Batches: swing ⊗ twist gives q back, the twist is about the axis, the swing perpendicular to it.
    axis = np.array([0.0, 0.6, 0.8])
    s, t, _, _ = imud.swing_twist(Q, axis)
    assert_same_rotation(imud.quat_multiply(s, t), Q)
    np.testing.assert_allclose(np.cross(t[:, 1:], axis), 0, atol=1e-12)
    np.testing.assert_allclose(s[:, 1:] @ axis, 0, atol=1e-12)


def test_shapes():
    with pytest.raises(ValueError, match=r"q must have shape \(4,\) or \(N, 4\), not \(2, 3\)"):
        imud.quat_to_matrix(np.zeros((2, 3)))
    with pytest.raises(ValueError, match=r"matrix must have shape \(3, 3\) or \(N, 3, 3\), not \(3,\)"):
        imud.matrix_to_quat(np.zeros(3))
