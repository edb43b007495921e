"""The oracle against finite differences, the tangent geometry and the paper's numbers."""
import numpy as np
import pytest

from primservo_harness.oracle import features as F
from primservo_harness.oracle import linkage as K
from primservo_harness.oracle import scene as S
from primservo_harness.oracle import se3
from primservo_harness.oracle import task as T

RNG = np.random.default_rng(7)

PRIMITIVES = {
    "point": {"type": "point", "position": np.array([0.02, -0.03, 0.0])},
    "line": {"type": "line", "point": np.array([0.0, 0.0, 0.0]), "direction": np.array([0.0, 1.0, 0.0])},
    "cylinder": {"type": "cylinder", "axis": np.array([0.0, 1.0, 0.0]), "point": np.array([0.0, 0.0, 0.0]),
                 "radius": 0.04},
    "sphere": {"type": "sphere", "center": np.array([0.0, 0.0, 0.0]), "radius": 0.018},
    "square": {"type": "square", "center": np.array([0.0, 0.0, 0.0]), "normal": np.array([0.0, 0.0, 1.0]),
               "side": 0.1},
}


def pose(t, r_deg):
    return se3.pose_to_matrix(np.concatenate([t, np.radians(r_deg)]))


POSES = {
    "desired": pose([0, 0, 1.0], [0, 0, 0]),
    "random1": pose([0.05, -0.04, 0.8], [10, -15, 20]),
    "random2": pose([-0.08, 0.03, 1.3], [-20, 25, -40]),
    "near-singular": pose([0.0, 0.0, 0.5], [70, 0, 0]),  # plane / lines seen almost edge-on
    "close": pose([0.01, 0.02, 0.15], [5, 5, 5]),
}


def numeric_interaction(prim, cMo, h=1e-6):
    """Central finite differences of the features under each unit camera twist."""
    s0 = S.primitive_features(prim, cMo)
    line = S.is_line_like(prim)
    cols = []
    for j in range(6):
        v = np.zeros(6)
        v[j] = 1.0
        sp = S.primitive_features(prim, se3.integrate(cMo, v, h))
        sm = S.primitive_features(prim, se3.integrate(cMo, v, -h))
        if line:
            sp, sm = F.align_lines(sp, s0), F.align_lines(sm, s0)
        cols.append((sp - sm) / (2 * h))
    return np.column_stack(cols)


# --- SE(3) ----------------------------------------------------------------

def test_pose_roundtrip():
    for _ in range(20):
        p = np.concatenate([RNG.normal(size=3), RNG.uniform(-3, 3, 3) / np.sqrt(3) * 0.95])
        np.testing.assert_allclose(se3.matrix_to_pose(se3.pose_to_matrix(p)), p, atol=1e-9)


def test_integrate_convention():
    """A camera moving forward (v_z > 0) brings the object closer: cMo z decreases by v dt;
    a rotation ω for dt rotates the object the other way."""
    cMo = pose([0, 0, 1], [0, 0, 0])
    M = se3.integrate(cMo, [0, 0, 0.5, 0, 0, 0], 0.2)
    np.testing.assert_allclose(M[:3, 3], [0, 0, 0.9], atol=1e-12)
    M = se3.integrate(np.eye(4), [0, 0, 0, 0, 0, 0.3], 1.0)
    np.testing.assert_allclose(se3.log_so3(M[:3, :3]), [0, 0, -0.3], atol=1e-12)
    # exp of a twist equals the limit of many small steps
    v = np.array([0.1, -0.2, 0.3, 0.4, -0.5, 0.6])
    M1 = se3.integrate(cMo, v, 1.0)
    M2 = cMo.copy()
    for _ in range(10000):
        M2 = se3.integrate(M2, v, 1e-4)
    np.testing.assert_allclose(M1, M2, atol=1e-9)


# --- interaction matrices vs finite differences ----------------------------

@pytest.mark.parametrize("pose_name", list(POSES))
@pytest.mark.parametrize("prim_name", list(PRIMITIVES))
def test_interaction_matches_finite_differences(prim_name, pose_name):
    """Every feature's L against central differences of its own projection (step 1e-6,
    tolerance 1e-5 relative to the largest entry)."""
    prim, cMo = PRIMITIVES[prim_name], POSES[pose_name]
    L = S.primitive_interaction(prim, cMo)
    Ln = numeric_interaction(prim, cMo)
    np.testing.assert_allclose(L, Ln, atol=1e-5 * max(1.0, np.abs(Ln).max()))


def test_interaction_on_aligned_branch():
    """With s given on the other (−ρ, θ+π) branch, L is that branch's derivative."""
    prim, cMo = PRIMITIVES["cylinder"], POSES["random1"]
    s = S.primitive_features(prim, cMo)
    s_other = np.array([-s[0], s[1] + np.pi, -s[2], s[3] - np.pi])
    L = S.primitive_interaction(prim, cMo, s_other)
    Ln = numeric_interaction(prim, cMo)
    np.testing.assert_allclose(L, Ln * np.array([-1, 1, -1, 1])[:, None], atol=1e-5)


# --- cylinder limbs vs tangent geometry -----------------------------------

@pytest.mark.parametrize("pose_name", list(POSES))
def test_cylinder_limbs_are_tangent(pose_name):
    """Each limb's interpretation plane contains the axis direction and lies at distance r
    from the axis; points of the 3D limb project on the image line."""
    prim, cMo = PRIMITIVES["cylinder"], POSES[pose_name]
    P = se3.transform_point(cMo, prim["point"])
    d = se3.transform_direction(cMo, prim["axis"])
    s = F.cylinder_features(P, d, prim["radius"])
    for rho, theta in ((s[0], s[1]), (s[2], s[3])):
        n = np.array([np.cos(theta), np.sin(theta), -rho])
        n /= np.linalg.norm(n)
        assert abs(n @ d) < 1e-12
        assert abs(abs(n @ P) - prim["radius"]) < 1e-12
        # the tangency point: axis point P' nearest... move from the axis by r along ∓n
        foot = P - (n @ P) * n
        for t in (-0.3, 0.1, 0.4):
            q = foot + t * d
            x, y = q[:2] / q[2]
            assert abs(x * np.cos(theta) + y * np.sin(theta) - rho) < 1e-12


def test_sphere_moments_match_sampled_contour():
    """The image conic of the sphere: centre and moments against a dense polygon of the
    silhouette (tangent cone), area-normalised moments x 4 = paper's μ_ij."""
    c, r = np.array([0.1, -0.05, 0.6]), 0.05
    (xc, yc), mu = F.sphere_moments(c, r)
    # tangent-cone rays: unit vectors at angle asin(r/|c|) from c
    cu = c / np.linalg.norm(c)
    a = np.cross(cu, [1, 0, 0]); a /= np.linalg.norm(a)
    b = np.cross(cu, a)
    phi = np.arcsin(r / np.linalg.norm(c))
    t = np.linspace(0, 2 * np.pi, 20000, endpoint=False)
    rays = np.cos(phi) * cu[None] + np.sin(phi) * (np.cos(t)[:, None] * a + np.sin(t)[:, None] * b)
    x, y = rays[:, 0] / rays[:, 2], rays[:, 1] / rays[:, 2]
    # polygon moments (Green's theorem)
    x1, y1 = np.roll(x, -1), np.roll(y, -1)
    cr = x * y1 - x1 * y
    A = cr.sum() / 2
    cx = ((x + x1) * cr).sum() / (6 * A)
    cy = ((y + y1) * cr).sum() / (6 * A)
    m20 = ((x * x + x * x1 + x1 * x1) * cr).sum() / (12 * A) - cx * cx
    m02 = ((y * y + y * y1 + y1 * y1) * cr).sum() / (12 * A) - cy * cy
    m11 = ((x * y1 + 2 * x * y + 2 * x1 * y1 + x1 * y) * cr).sum() / (24 * A) - cx * cy
    np.testing.assert_allclose([xc, yc], [cx, cy], atol=1e-8)
    np.testing.assert_allclose(mu, 4 * np.array([m20, m11, m02]), rtol=1e-6)


def test_align_line():
    assert F.align_line(0.1, 0.0, -0.1, np.pi) == pytest.approx((-0.1, np.pi))
    assert F.align_line(0.1, 0.1, 0.1, 2 * np.pi) == pytest.approx((0.1, 0.1 + 2 * np.pi))
    rho, th = F.align_line(-0.2, -3.1, 0.2, 0.0)
    assert rho == pytest.approx(0.2) and th == pytest.approx(-3.1 + np.pi)


# --- the paper's numbers: cylinder §4.1 ------------------------------------

ZD, R_CYL = 1.0, 0.04
RHO_D = -R_CYL / np.sqrt(ZD**2 - R_CYL**2)
LAM = -ZD / (ZD**2 - R_CYL**2)
ALPHA = 1 + RHO_D**2
BETA = LAM**2 + ALPHA**2


def cylinder_at_sd():
    prim = PRIMITIVES["cylinder"]
    return S.primitive_features(prim, POSES["desired"]), S.primitive_interaction(prim, POSES["desired"])


def test_eq15_desired_features():
    s_d, _ = cylinder_at_sd()
    np.testing.assert_allclose(s_d, [RHO_D, 0.0, RHO_D, np.pi], atol=1e-12)


def test_eq16_interaction_at_sd():
    _, L = cylinder_at_sd()
    L16 = np.array([
        [LAM, 0, -LAM * RHO_D, 0, -ALPHA, 0],
        [0, 0, 0, -RHO_D, 0, -1],
        [-LAM, 0, -LAM * RHO_D, 0, ALPHA, 0],
        [0, 0, 0, RHO_D, 0, -1],
    ])
    np.testing.assert_allclose(L, L16, atol=1e-12)


def test_eq17_kernel_and_linkage():
    _, L = cylinder_at_sd()
    rank, Ker = K.rank_and_kernel(L)
    assert rank == 4
    K17 = np.array([[0, ALPHA], [1, 0], [0, 0], [0, 0], [0, LAM], [0, 0]])
    np.testing.assert_allclose(L @ K17, 0, atol=1e-12)
    assert K.same_subspace(Ker, K17)
    assert K.classify(Ker)[0] == "cylindrical"


def test_eq18_projectors():
    _, L = cylinder_at_sd()
    Wp = np.linalg.pinv(L)
    Wp18 = np.array([
        [LAM / (2 * BETA), 0, -LAM / (2 * BETA), 0],
        [0, 0, 0, 0],
        [-1 / (2 * LAM * RHO_D), 0, -1 / (2 * LAM * RHO_D), 0],
        [0, -1 / (2 * RHO_D), 0, 1 / (2 * RHO_D)],
        [-ALPHA / (2 * BETA), 0, ALPHA / (2 * BETA), 0],
        [0, -0.5, 0, -0.5],
    ])
    np.testing.assert_allclose(Wp, Wp18, atol=1e-10)
    P18 = np.zeros((6, 6))
    P18[0, 0], P18[0, 4], P18[4, 0], P18[4, 4] = ALPHA**2 / BETA, LAM * ALPHA / BETA, LAM * ALPHA / BETA, LAM**2 / BETA
    P18[1, 1] = 1
    np.testing.assert_allclose(T.projector(L), P18, atol=1e-10)


def test_eq21_free_motion_at_e0():
    """At e = 0 with β_x = β/α_d² (= 1/[I − W⁺W]_xx): T_c = (V_x, 0, 0, 0, V_x λρ/α_d, 0)."""
    s_d, L = cylinder_at_sd()
    assert T.tracking_weight(L, "vx") == pytest.approx(BETA / ALPHA**2)
    Tc = T.control_velocity(L, s_d, s_d, 0.5, secondary={"axis": "vx", "speed": 0.05})
    np.testing.assert_allclose(Tc, [0.05, 0, 0, 0, 0.05 * LAM / ALPHA, 0], atol=1e-12)
    # the rotation is about the cylinder axis: ω_y = −V_x / z_d exactly
    assert Tc[4] == pytest.approx(-0.05 / ZD)


def test_cylinder_closed_loop_with_secondary_task():
    """Oracle closed loop (exact features, exponential-map integration, dt = 0.04):
    converges, then moves at v_x = 0.05 while s stays at s_d. λ = 1: with λ = 0.5 (per
    second, decay 1 − λ dt per iteration) ‖s − s_d‖ is still 7e-3 at iteration 200."""
    prim = PRIMITIVES["cylinder"]
    s_d, L = cylinder_at_sd()
    cMo = pose([0.1, 0.05, 1.3], [10, 20, 15])
    errs, vx = [], []
    for it in range(380):
        s = S.scene_features([prim], cMo, reference=s_d)
        sec = {"axis": "vx", "speed": 0.05} if it >= 200 else None
        v = T.control_velocity(L, s, s_d, 1.0, secondary=sec)
        errs.append(np.linalg.norm(s - s_d))
        vx.append(v[0])
        cMo = se3.integrate(cMo, v, 0.04)
    assert errs[199] < 1e-3
    assert max(errs[210:]) < 2e-3
    np.testing.assert_allclose(vx[210:], 0.05, rtol=0.02)


# --- the paper's numbers: sphere §4.2 ---------------------------------------

ZS, R_SPH = 0.5, 0.018
MU_D = R_SPH**2 / (ZS**2 - R_SPH**2)


def test_eq22_sphere_at_sd():
    c = np.array([0, 0, ZS])
    s_d = F.sphere_features(c, R_SPH)
    np.testing.assert_allclose(s_d, [0, 0, MU_D], atol=1e-15)
    L = F.sphere_interaction(c, R_SPH)
    L22 = np.array([
        [-1 / ZS, 0, 0, 0, -1 - MU_D, 0],
        [0, -1 / ZS, 0, 1 + MU_D, 0, 0],
        [0, 0, 2 * MU_D / ZS, 0, 0, 0],
    ])
    # within the paper's approximation: entries differ by at most a relative μ_d (r² terms dropped)
    np.testing.assert_allclose(L, L22, rtol=1.01 * MU_D, atol=1e-15)
    # the exact values
    D = ZS**2 - R_SPH**2
    assert L[0, 0] == pytest.approx(-ZS / D) and L[2, 2] == pytest.approx(2 * MU_D * ZS / D)


def test_eq23_sphere_kernel_and_linkage():
    c = np.array([0, 0, ZS])
    L = F.sphere_interaction(c, R_SPH)
    rank, Ker = K.rank_and_kernel(L)
    assert rank == 3
    K23 = np.array([[0, ZS * (1 + MU_D), 0], [0, 0, ZS * (1 + MU_D)], [0, 0, 0],
                    [0, 0, 1], [0, -1, 0], [1, 0, 0]])
    # exact kernel: rotations about the sphere centre (z_d in place of z_d (1 + μ_d))
    K23_exact = K23.copy()
    K23_exact[0, 1] = K23_exact[1, 2] = ZS
    assert K.same_subspace(Ker, K23_exact)
    assert np.abs(L @ K23).max() < 2 * MU_D
    assert K.classify(Ker)[0] == "ball-and-socket"


# --- linkage of other tasks --------------------------------------------------

@pytest.mark.parametrize("prim_name, expected_rank, expected", [
    ("square", 6, "rigid"),
    ("point", 2, "linear annular"),
    ("line", 2, "linear rectilinear"),
])
def test_linkage_classification(prim_name, expected_rank, expected):
    L = S.primitive_interaction(PRIMITIVES[prim_name], POSES["desired"])
    out = K.analyse(L)
    assert out["rank"] == expected_rank
    assert out["linkage"] == expected


def test_classify_simple_kernels():
    e = np.eye(6)
    assert K.classify(e[:, [2]])[0] == "prismatic"
    assert K.classify(e[:, [5]])[0] == "revolute"
    assert K.classify((e[:, 2] + e[:, 5])[:, None])[0] == "helical"
    assert K.classify(e[:, [0, 1, 5]])[0] == "planar"
    assert K.classify(e[:, [0, 1, 2]])[0] == "translation"
