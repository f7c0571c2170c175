import numpy as np
import pytest
from scipy.spatial.transform import Rotation, Slerp

from skilldsl.geometry import (
    Pose,
    angle_between_deg,
    enforce_hemisphere,
    pose_distance,
    product_of_quaternions,
    quaternion_conjugate,
    quaternion_exp,
    quaternion_log,
    quaternion_multiply,
    quaternion_rotate,
    rotated_vector,
    rotation_vector,
    slerp,
    vector_norm,
)

RNG = np.random.default_rng(0)


def random_quaternions(n):
    return Rotation.random(n, random_state=1).as_quat()


def test_log_exp_round_trip_relative_to_reference():
    q = random_quaternions(50)
    ref = random_quaternions(1)[0]
    r = quaternion_log(q, ref)
    assert np.all(np.linalg.norm(r, axis=1) <= np.pi + 1e-9)
    back = quaternion_exp(r, ref)
    assert np.allclose(angle_between_deg(back, q), 0.0, atol=1e-6)


def test_log_of_reference_is_zero():
    ref = random_quaternions(1)[0]
    assert np.allclose(quaternion_log(ref, ref), 0.0)


def test_hemisphere_continuity_removes_sign_flips():
    q = Rotation.from_euler("z", np.linspace(0, 3, 40)[:, None]).as_quat()
    flipped = q.copy()
    flipped[10:20] *= -1
    flipped[25] *= -1
    fixed = enforce_hemisphere(flipped)
    assert np.all(np.einsum("ij,ij->i", fixed[1:], fixed[:-1]) > 0)
    assert np.allclose(np.abs(np.einsum("ij,ij->i", fixed, q)), 1.0)


def test_pose_compose_inverse_is_identity():
    a = Pose(RNG.normal(size=3), random_quaternions(1)[0])
    identity = a * a.inverse()
    assert np.allclose(identity.position, 0, atol=1e-12)
    assert angle_between_deg(identity.quaternion, [0, 0, 0, 1]) < 1e-6


def test_pose_matches_homogeneous_matrices():
    a = Pose(RNG.normal(size=3), random_quaternions(1)[0])
    b = Pose(RNG.normal(size=3), random_quaternions(2)[1])
    assert np.allclose((a * b).as_matrix(), a.as_matrix() @ b.as_matrix())
    assert np.allclose(Pose.from_matrix(a.as_matrix()).as_matrix(), a.as_matrix())


def test_translated_local_follows_own_axes():
    tag = Pose([1.0, 0.0, 0.0], Rotation.from_euler("z", 90, degrees=True).as_quat())
    assert np.allclose(tag.translated([0.2, 0, 0]).position, [1.0, 0.2, 0.0])
    assert np.allclose(tag.translated([0.2, 0, 0], frame="world").position, [1.2, 0.0, 0.0])
    with pytest.raises(ValueError):
        tag.translated([0, 0, 0], frame="tool")


def test_rotated_about_own_z():
    tag = Pose([0, 0, 0], Rotation.from_euler("x", 90, degrees=True).as_quat())
    turned = tag.rotated([0, 0, 1], np.radians(-120))
    expected = Rotation.from_euler("x", 90, degrees=True) * Rotation.from_euler("z", -120, degrees=True)
    assert angle_between_deg(turned.quaternion, expected.as_quat()) < 1e-6


def test_vector_round_trip():
    ref = random_quaternions(1)[0]
    a = Pose([0.1, 0.2, 0.3], random_quaternions(3)[2])
    assert a.distance_to(Pose.from_vector(a.as_vector(ref), ref))[1] < 1e-6


def test_invalid_quaternion_rejected():
    with pytest.raises(ValueError):
        Pose([0, 0, 0], [0, 0, 0, 0])


def test_numpy_quaternion_helpers_agree_with_scipy():
    a, b = Rotation.random(40, random_state=5), Rotation.random(40, random_state=6)
    vectors = RNG.normal(size=(40, 3))
    np.testing.assert_allclose(quaternion_multiply(a.as_quat(), b.as_quat()), (a * b).as_quat(), atol=1e-15)
    for qa, qb, v in zip(a.as_quat(), b.as_quat(), vectors, strict=True):
        np.testing.assert_allclose(quaternion_multiply(qa, qb), (Rotation.from_quat(qa) * Rotation.from_quat(qb))
                                   .as_quat(), atol=1e-15)
        np.testing.assert_allclose(quaternion_rotate(qa, v), Rotation.from_quat(qa).apply(v), atol=1e-14)
        np.testing.assert_allclose(quaternion_rotate(quaternion_conjugate(qa), quaternion_rotate(qa, v)), v,
                                   atol=1e-14)
        np.testing.assert_allclose(rotation_vector(qa), Rotation.from_quat(qa).as_rotvec(), atol=1e-12)


def test_slerp_of_a_pair_matches_scipy_slerp():
    pairs = Rotation.random(60, random_state=7).as_quat().reshape(30, 2, 4)
    for (q0, q1), fraction in zip(pairs, RNG.uniform(0.0, 1.0, 30), strict=True):
        expected = Slerp([0.0, 1.0], Rotation.from_quat([q0, q1]))([fraction]).as_quat()[0]
        assert angle_between_deg(slerp(q0, q1, fraction), expected) < 1e-9
    q = random_quaternions(1)[0]
    np.testing.assert_allclose(slerp(q, q, 0.3), q, atol=1e-15)
    np.testing.assert_allclose(angle_between_deg(slerp(q, -q, 0.7), q), 0.0, atol=1e-9)   # same rotation


def test_angle_between_is_the_relative_rotation_magnitude_and_exact_for_tiny_angles():
    a, b = Rotation.random(30, random_state=8), Rotation.random(30, random_state=9)
    np.testing.assert_allclose(angle_between_deg(a.as_quat(), b.as_quat()),
                               np.degrees((a.inv() * b).magnitude()), atol=1e-12)
    tiny = Rotation.from_rotvec([1e-9, 0.0, 0.0]).as_quat()
    assert angle_between_deg(np.array([0.0, 0.0, 0.0, 1.0]), tiny) == pytest.approx(np.degrees(1e-9), rel=1e-6)
    q = random_quaternions(1)[0]
    assert angle_between_deg(q, -q) == pytest.approx(0.0, abs=1e-12)


def test_vector_norm_is_numpys_norm_to_the_last_bit():
    for size in (3, 4, 6):
        for scale in (1e-9, 1e-3, 1.0, 1e3):
            vectors = RNG.standard_normal((500, size)) * scale
            assert [vector_norm(v) for v in vectors] == [float(np.linalg.norm(v)) for v in vectors]
    assert vector_norm(np.zeros(3)) == 0.0


def test_the_angle_of_one_pair_is_the_batch_angle_to_the_last_bit():
    first = random_quaternions(300) * RNG.uniform(0.5, 2.0, (300, 1))      # not normalised
    second = Rotation.random(300, random_state=4).as_quat()
    near = first / np.linalg.norm(first, axis=1, keepdims=True) + RNG.standard_normal((300, 4)) * 1e-8
    for a, b in ((first, second), (first, near)):
        batch = angle_between_deg(a, b)
        assert [float(angle_between_deg(x, y)) for x, y in zip(a, b, strict=True)] == batch.tolist()


def test_the_float_pose_arithmetic_is_scipys_rotation_algebra():
    a, b = Rotation.random(200, random_state=5), Rotation.random(200, random_state=6)
    vectors = RNG.standard_normal((200, 3))
    for qa, qb, v, ra, rb in zip(a.as_quat(), b.as_quat(), vectors, a, b, strict=True):
        product = Rotation.from_quat(product_of_quaternions(qa.tolist(), qb.tolist()))
        assert (product * (ra * rb).inv()).magnitude() < 1e-12
        np.testing.assert_allclose(rotated_vector(qa.tolist(), v.tolist()), ra.apply(v), atol=1e-12)


def test_pose_distance_is_the_distance_and_the_relative_rotations_angle():
    a, b = Rotation.random(200, random_state=7), Rotation.random(200, random_state=8)
    positions = RNG.standard_normal((200, 2, 3))
    for ra, rb, (pa, pb) in zip(a, b, positions, strict=True):
        distance, angle = pose_distance(pa.tolist(), (ra.as_quat() * 3.0).tolist(), pb.tolist(), rb.as_quat().tolist())
        assert distance == pytest.approx(np.linalg.norm(pa - pb), rel=1e-12)
        assert angle == pytest.approx(np.degrees((ra.inv() * rb).magnitude()), abs=1e-9)
