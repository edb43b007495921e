"""primservo's features and interaction matrices (C++ through pybind11) against the
harness's independent oracle on random poses, and against finite differences of the
bindings' own s (paper eq. 3: ds/dt = L T_c)."""
import numpy as np
import pytest

import primservo
from primservo_harness.oracle import features as F
from primservo_harness.oracle import se3

RNG = np.random.default_rng(20261213)
ANGLES = {"cylinder": (1, 3), "line": (1,), "sphere": (), "point": ()}


def random_pose(depth=1.0):
    """A camera about `depth` m from the object origin, looking at it, tilted up to ~15°."""
    t = np.array([RNG.uniform(-0.1, 0.1), RNG.uniform(-0.1, 0.1), depth * RNG.uniform(0.8, 1.3)])
    u = np.radians(RNG.uniform(-15, 15, 3))
    return se3.pose_to_matrix(np.concatenate([t, u]))


def unit(v):
    v = np.asarray(v, float)
    return v / np.linalg.norm(v)


def random_primitive(kind):
    if kind == "cylinder":
        return dict(point=RNG.uniform(-0.05, 0.05, 3), axis=unit([RNG.uniform(-0.3, 0.3), 1, RNG.uniform(-0.3, 0.3)]),
                    radius=RNG.uniform(0.02, 0.06))
    if kind == "sphere":
        return dict(center=RNG.uniform(-0.05, 0.05, 3), radius=RNG.uniform(0.01, 0.05))
    if kind == "line":
        return dict(point=RNG.uniform(-0.05, 0.05, 3), direction=unit([1, RNG.uniform(-0.5, 0.5), RNG.uniform(-0.3, 0.3)]))
    return dict(position=RNG.uniform(-0.1, 0.1, 3))


def bindings(kind, cMo, prim):
    return getattr(primservo, f"{kind}_features")(cMo, **prim)


def oracle(kind, cMo, prim):
    """(s, L) of the oracle, in the camera frame."""
    if kind == "cylinder":
        p, d = se3.transform_point(cMo, prim["point"]), se3.transform_direction(cMo, prim["axis"])
        s = F.cylinder_features(p, d, prim["radius"])
        return s, F.cylinder_interaction(p, d, prim["radius"], s)
    if kind == "sphere":
        c = se3.transform_point(cMo, prim["center"])
        return F.sphere_features(c, prim["radius"]), F.sphere_interaction(c, prim["radius"])
    if kind == "line":
        p, d = se3.transform_point(cMo, prim["point"]), se3.transform_direction(cMo, prim["direction"])
        return F.line3d_features(p, d), F.line3d_interaction(p, d)
    p = se3.transform_point(cMo, prim["position"])
    x, y = F.point_features(p)
    return np.array([x, y]), F.point_interaction(x, y, p[2])


CASES = [(kind, i) for kind in ("cylinder", "sphere", "line", "point") for i in range(8)]


@pytest.mark.parametrize("kind,seed", CASES)
def test_features_and_L_match_the_oracle(kind, seed):
    cMo, prim = random_pose(), random_primitive(kind)
    s, L = bindings(kind, cMo, prim)
    s_o, L_o = oracle(kind, cMo, prim)
    assert s.shape == s_o.shape and L.shape == (len(s), 6)
    np.testing.assert_allclose(s, s_o, rtol=0, atol=1e-12)
    np.testing.assert_allclose(L, L_o, rtol=0, atol=1e-12)


@pytest.mark.parametrize("kind,seed", CASES)
def test_L_is_the_derivative_of_s_under_camera_motion(kind, seed):
    """Central differences of the bindings' own s along each camera d.o.f.: step h = 1e-5
    (m or rad), truncation O(h²) ≈ 1e-10, rounding ≈ 1e-11; tolerance 1e-7."""
    cMo, prim = random_pose(), random_primitive(kind)
    s, L = bindings(kind, cMo, prim)
    h = 1e-5
    for j in range(6):
        v = np.zeros(6)
        v[j] = 1.0
        s_plus, _ = bindings(kind, se3.integrate(cMo, v, h), prim)
        s_minus, _ = bindings(kind, se3.integrate(cMo, v, -h), prim)
        d = s_plus - s_minus
        for a in ANGLES[kind]:
            d[a] = F.wrap_angle(d[a])
        np.testing.assert_allclose(d / (2 * h), L[:, j], rtol=0, atol=1e-7, err_msg=f"{kind}, column {j}")


def test_cylinder_at_the_papers_desired_pose_is_eq15():
    """s_d = (ρ_d, 0, ρ_d, π), ρ_d = −r/√(z_d² − r²), for the §4.1 cylinder (r = 4 cm, z_d = 1 m)."""
    cdMo = np.eye(4)
    cdMo[2, 3] = 1.0
    s, _ = primservo.cylinder_features(cdMo, [0, 0, 0], [0, 1, 0], 0.04)
    rho_d = -0.04 / np.sqrt(1 - 0.04**2)
    np.testing.assert_allclose(s, [rho_d, 0, rho_d, np.pi], atol=1e-12)


@pytest.mark.parametrize("call,fragment", [
    (lambda: primservo.point_features(np.eye(3), [0, 0, 1]), "cMo: expected a 4x4"),
    (lambda: primservo.point_features(np.diag([2.0, 1, 1, 1]), [0, 0, 1]), "cMo: not a homogeneous"),
    (lambda: primservo.point_features(np.eye(4), [0, 0]), "position: expected 3 values"),
    (lambda: primservo.point_features(np.eye(4), [0, 0, -1]), "not in front"),
    (lambda: primservo.cylinder_features(np.eye(4), [0, 0, 0.01], [0, 1, 0], 0.04), "cMo: no limbs"),
    (lambda: primservo.cylinder_features(np.eye(4), [0, 0, 1], [0, 0, 0], 0.04), "axis: expected a non-zero"),
    (lambda: primservo.sphere_features(np.eye(4), [0, 0, 1], -0.1), "radius: expected a positive"),
    (lambda: primservo.sphere_features(np.eye(4), [0, 0, 0.01], 0.02), "not entirely in front"),
    (lambda: primservo.line_features(np.eye(4), [0, 0, 1], [0, 0, 1]), "optical centre"),
])
def test_bad_arguments_raise_value_error_naming_them(call, fragment):
    with pytest.raises(ValueError, match=fragment):
        call()
