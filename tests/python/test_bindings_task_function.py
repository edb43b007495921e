"""primservo.TaskFunction (eq. 9–13, 19–21) against the oracle's control law."""
import numpy as np
import pytest

import primservo
from primservo_harness.oracle import task as OT

RNG = np.random.default_rng(7)


def desired_cylinder():
    cdMo = np.eye(4)
    cdMo[2, 3] = 1.0
    return primservo.cylinder_features(cdMo, [0, 0, 0], [0, 1, 0], 0.04)


def cylinder_task(lambda_=0.7, **kw):
    s_d, L_d = desired_cylinder()
    tf = primservo.TaskFunction(lambda_, **kw)
    tf.add_feature(s_d, L_d, angles=(1, 3))
    return tf, s_d, L_d


def test_control_is_the_oracles_eq_12():
    tf, s_d, L_d = cylinder_task()
    for _ in range(5):
        s = s_d + RNG.normal(0, 0.01, 4)
        v = tf.control(s)
        np.testing.assert_allclose(v, OT.control_velocity(L_d, s, s_d, 0.7), atol=1e-12)
        np.testing.assert_allclose(tf.error, s - s_d, atol=1e-15)
    assert tf.rank == 4 and tf.dimension == 4


def test_angles_are_wrapped_in_the_error():
    tf, s_d, _ = cylinder_task()
    s = s_d.copy()
    s[3] -= 2 * np.pi  # θ2 = π written as −π: the same line
    np.testing.assert_allclose(tf.control(s), 0, atol=1e-12)


def test_a_user_W_with_the_kernel_of_L_gives_eq_9_to_11():
    tf, s_d, L_d = cylinder_task()
    A = np.eye(4) + 0.3 * RNG.normal(size=(4, 4))
    W = A @ L_d  # same row space, so Ker W = Ker L (eq. 10)
    tf.set_W(W)
    s = s_d + RNG.normal(0, 0.01, 4)
    np.testing.assert_allclose(tf.control(s), OT.control_velocity(L_d, s, s_d, 0.7, W=W), atol=1e-12)
    np.testing.assert_allclose(tf.free_motion_projector, OT.projector(W), atol=1e-12)


def test_the_secondary_schedule_is_eq_19_to_21():
    tf, s_d, L_d = cylinder_task()
    tf.set_secondary([{"axis": "vx", "velocity": 0.05, "from": 10, "to": 20}], dt=0.04)
    beta = OT.tracking_weight(L_d, "vx")
    assert tf.secondary_weights == pytest.approx([beta], rel=1e-12)
    np.testing.assert_allclose(tf.control(s_d, iteration=5), 0, atol=1e-15)   # outside the segment
    v = tf.control(s_d, iteration=10)  # first iteration of the segment: x − x0 − V t = 0
    ref = OT.control_velocity(L_d, s_d, s_d, 0.7, secondary={"axis": "vx", "speed": 0.05, "beta": beta})
    np.testing.assert_allclose(v, ref, atol=1e-12)
    assert v[0] == pytest.approx(0.05, rel=1e-9)  # at e = 0 the free motion along x is V (eq. 21)


def test_adaptive_gain_is_lambda_of_the_error_norm():
    tf, s_d, L_d = cylinder_task()
    tf.set_adaptive_gain(zero=4.0, infinity=0.4, slope=30.0)
    for scale in (1e-4, 1e-2, 0.1):
        s = s_d + scale * RNG.normal(size=4)
        v = tf.control(s)
        e = tf.e
        x = np.abs(e).max()
        lam = (4.0 - 0.4) * np.exp(-30.0 * x / (4.0 - 0.4)) + 0.4
        np.testing.assert_allclose(v, -lam * e, atol=1e-12)
        np.testing.assert_allclose(e, np.linalg.pinv(L_d) @ (s - s_d), atol=1e-12)  # eq. (9), (11) with W = L
    with pytest.raises(ValueError, match="zero must be greater than infinity"):
        tf.set_adaptive_gain(0.4, 4.0, 30.0)


def test_current_interaction_uses_the_given_L():
    tf, s_d, L_d = cylinder_task(interaction="current")
    cMo = np.eye(4)
    cMo[:3, 3] = [0.02, 0, 1.1]
    s, L = primservo.cylinder_features(cMo, [0, 0, 0], [0, 1, 0], 0.04)
    v = tf.control(s, L)
    np.testing.assert_allclose(v, -0.7 * np.linalg.pinv(L) @ (s - s_d), atol=1e-12)
    with pytest.raises(ValueError, match="L: interaction 'current' needs"):
        tf.control(s)


@pytest.mark.parametrize("call,fragment", [
    (lambda tf: tf.control(np.zeros(3)), "s: expected a vector of 4 values"),
    (lambda tf: tf.set_secondary([{"axis": "vy", "velocity": 0.1, "from": 0, "to": 5}], 0.04) or tf.control(np.zeros(4)),
     None),
    (lambda tf: tf.set_secondary([{"axis": "vz", "velocity": 0.1, "from": 0, "to": 5}], 0.04) or tf.control(np.zeros(4)),
     r"secondary\[0\].axis"),
    (lambda tf: tf.set_secondary([{"axis": "up", "velocity": 0.1, "from": 0, "to": 5}], 0.04), r"secondary\[0\].axis"),
    (lambda tf: tf.set_W(np.eye(6)[:3]) or tf.control(np.zeros(4)), "Ker W differs"),
    (lambda tf: tf.add_feature([0, 0], np.zeros((3, 6))), "L_d: expected a 2x6 matrix"),
    (lambda tf: tf.add_feature([0, 0], np.zeros((2, 6)), angles=[2]), "angles: index 2"),
])
def test_bad_configuration_raises_value_error(call, fragment):
    tf, _, _ = cylinder_task()
    if fragment is None:  # vy is free for the cylinder: no error
        call(tf)
        return
    with pytest.raises(ValueError, match=fragment):
        call(tf)


def test_bad_constructor_arguments():
    with pytest.raises(ValueError, match="interaction: expected desired, current or mean"):
        primservo.TaskFunction(0.5, "sometimes")
    with pytest.raises(ValueError, match="lambda"):
        primservo.TaskFunction(-1.0)
