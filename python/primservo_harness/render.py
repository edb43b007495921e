"""The harness's own renderer: vectorised ray casting of shaded primitives in numpy.

Independent of the C++ renderer on purpose. Rays go through pixel centres (pixel
(u, v) has its centre at integer coordinates, normalised x = (u − u0)/px), one
ray per pixel first, restricted to each primitive's projected bounding box;
pixels on a silhouette (their primitive id differs from a neighbour's) are then
re-cast with ``supersample``² sub-pixel rays and averaged, which gives
anti-aliased, sub-pixel-accurate edges. Then: lighting gradient, optional
occluder rectangle, Gaussian blur, Gaussian noise, 8-bit quantisation.

Render-only boards (``render.props``, :mod:`primservo_harness.props`) are drawn like the
scene, optionally textured. Motion blur (``exposure`` > 0, a fraction of the frame interval)
averages ``exposure_samples`` renders at poses spread over the exposure (the camera's path
just before the frame's pose, :func:`trajectory.exposure_poses`; :func:`render_exposed`);
blur, noise and quantisation come after.

Shading is Lambertian, ``grey = albedo (ambient + (1 − ambient) max(0, n·l))``
with ``l`` the unit direction to a light in the camera frame.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import cv2
import numpy as np

from .oracle import features as F
from .oracle.se3 import transform_direction, transform_point
from .props import props_from_render, sample_texture


@dataclass(frozen=True)
class RenderSettings:
    background: float = 60.0
    albedo: float = 200.0
    ambient: float = 0.6                # keeps limbs at grazing light 60 grey levels above the background
    light: tuple = (-0.4, -0.5, -1.0)   # direction from the scene towards the light (camera frame)
    noise_sigma: float = 0.0
    blur_sigma: float = 0.0
    light_gradient: float = 0.0         # grey levels added from the left to the right edge
    supersample: int = 21               # sub-pixel rays per silhouette pixel (Fibonacci lattice)
    seed: int = 1
    occluder: dict | None = None        # {rect: [u_min, v_min, u_max, v_max], grey: 30, frames: [from, to)}
    exposure: float = 0.0               # motion blur: shutter open this fraction of the frame interval
    exposure_samples: int = 7           # renders averaged over the exposure
    props: tuple = ()                   # normalised boards (props.board) drawn but not tracked
    extra: dict = field(default_factory=dict)

    @staticmethod
    def from_dict(d):
        d = dict(d or {})
        props = tuple(props_from_render(d))
        d.pop("props", None)
        known = {k: d.pop(k) for k in list(d) if k in RenderSettings.__dataclass_fields__ and k not in ("extra", "props")}
        if "light" in known:
            known["light"] = tuple(float(x) for x in known["light"])
        return RenderSettings(**known, props=props, extra=d)


# render keys that only the harness reads (primservo rejects unknown keys: generate leaves
# these out of the task file it writes)
HARNESS_ONLY_KEYS = ("albedo", "ambient", "light", "supersample", "occluder", "exposure", "exposure_samples", "props")


_FIB = {8: 5, 13: 8, 21: 13, 34: 21, 55: 34, 89: 55}


def _lattice(n):
    """Sub-pixel offsets in (−0.5, 0.5)² of an n-point rank-1 (Fibonacci) lattice: every
    sample has its own column and row, so straight edges of any orientation are resolved to
    about 1/n pixel (a k x k grid only resolves axis-aligned edges to 1/k)."""
    g = _FIB.get(n)
    i = np.arange(n)
    if g is None:  # any n: golden-ratio lattice
        return (i + 0.5) / n - 0.5, np.mod(i * 0.6180339887498949 + 0.5 / n, 1.0) - 0.5
    return (i + 0.5) / n - 0.5, np.mod(i * g + 0.5, n) / n - 0.5


def _cap_visible(Pc, n_out, r, cam):
    """An end disc can be seen only from its outer side and when its projection meets the image."""
    if -Pc @ n_out <= 0:
        return False
    box = Pc[None] + r * np.array([[i, j, k] for i in (-1, 1) for j in (-1, 1) for k in (-1, 1)], float)
    if np.any(box[:, 2] <= 1e-6):
        return True
    u, v = cam.to_pixels(box[:, 0] / box[:, 2], box[:, 1] / box[:, 2])
    return u.max() >= -2 and u.min() <= cam.width + 1 and v.max() >= -2 and v.min() <= cam.height + 1


def _prims_in_camera(scene, cMo, cam, props=()):
    out = []
    for b in props:
        q = {"type": "board", "albedo": b["grey"], "C": transform_point(cMo, b["C"]),
             "e1": transform_direction(cMo, b["e1"]), "e2": transform_direction(cMo, b["e2"]),
             "n": transform_direction(cMo, b["n"]), "h1": b["h1"], "h2": b["h2"], "texture": b["texture"],
             "owner": -1 if b["edge_of"] is None else int(b["edge_of"])}
        out.append(q)
    for k, prim in enumerate(scene):
        t = prim["type"]
        q = {"type": t, "albedo": float(prim.get("grey", prim.get("albedo", -1))), "owner": k}
        if t == "sphere":
            q.update(c=transform_point(cMo, prim["center"]), r=float(prim["radius"]))
        elif t == "cylinder":
            q.update(P=transform_point(cMo, prim["point"]), a=transform_direction(cMo, prim["axis"]),
                     r=float(prim["radius"]), h=float(prim.get("length", 0.8)) / 2.0,
                     closed=bool(prim.get("closed", True)))
            q["caps"] = [s for s in (-1.0, 1.0) if _cap_visible(q["P"] + s * q["h"] * q["a"], s * q["a"], q["r"], cam)]
        elif t == "square":
            e1, e2 = F.square_edge_frame(prim["normal"])
            q.update(C=transform_point(cMo, prim["center"]), n=transform_direction(cMo, prim["normal"]),
                     e1=transform_direction(cMo, e1), e2=transform_direction(cMo, e2),
                     h=float(prim["side"]) / 2.0)
        else:
            continue  # points, lines and image-only primitives are not drawn
        out.append(q)
    return out


def _bbox(q, cam, margin=3):
    """Pixel bounding box (u0, v0, u1, v1) inclusive of a primitive, or the whole image."""
    W, H = cam.width, cam.height
    if q["type"] == "sphere":
        try:
            (xc, yc), mu = F.sphere_moments(q["c"], q["r"])
        except ValueError:
            return 0, 0, W - 1, H - 1
        x0, x1 = xc - np.sqrt(mu[0]), xc + np.sqrt(mu[0])
        y0, y1 = yc - np.sqrt(mu[2]), yc + np.sqrt(mu[2])
        pts_x, pts_y = np.array([x0, x1]), np.array([y0, y1])
    else:
        if q["type"] == "cylinder":
            a = q["a"]
            b = np.cross(a, [1.0, 0, 0]) if abs(a[0]) < 0.9 else np.cross(a, [0, 1.0, 0])
            b /= np.linalg.norm(b)
            c = np.cross(a, b)
            pts = np.array([q["P"] + i * q["h"] * a + j * q["r"] * b + k * q["r"] * c
                            for i in (-1, 1) for j in (-1, 1) for k in (-1, 1)])
        else:
            h1, h2 = (q["h1"], q["h2"]) if q["type"] == "board" else (q["h"], q["h"])
            pts = np.array([q["C"] + i * h1 * q["e1"] + j * h2 * q["e2"] for i in (-1, 1) for j in (-1, 1)])
        if np.any(pts[:, 2] < 1e-3):
            return 0, 0, W - 1, H - 1
        pts_x, pts_y = pts[:, 0] / pts[:, 2], pts[:, 1] / pts[:, 2]
    u, v = cam.to_pixels(pts_x, pts_y)
    return (int(max(0, np.floor(u.min()) - margin)), int(max(0, np.floor(v.min()) - margin)),
            int(min(W - 1, np.ceil(u.max()) + margin)), int(min(H - 1, np.ceil(v.max()) + margin)))


def _intersect(q, dx, dy):
    """Depth t (= Z, rays are (dx, dy, 1)) of the first hit (inf where none) and the normals."""
    with np.errstate(invalid="ignore", divide="ignore"):
        return _intersect_raw(q, dx, dy)


def _intersect_raw(q, dx, dy):
    inf = np.full(dx.shape, np.inf)
    if q["type"] == "sphere":
        c, r = q["c"], q["r"]
        A = dx * dx + dy * dy + 1.0
        B = dx * c[0] + dy * c[1] + c[2]
        C = c @ c - r * r
        disc = B * B - A * C
        ok = disc >= 0
        t = np.where(ok, (B - np.sqrt(np.where(ok, disc, 0.0))) / A, np.inf)
        t = np.where(t > 0, t, np.inf)
        nx, ny, nz = (t * dx - c[0]) / r, (t * dy - c[1]) / r, (t - c[2]) / r
        return t, (nx, ny, nz)
    if q["type"] == "cylinder":
        P, a, r, h = q["P"], q["a"], q["r"], q["h"]
        da = dx * a[0] + dy * a[1] + a[2]
        pdx, pdy, pdz = dx - da * a[0], dy - da * a[1], 1.0 - da * a[2]
        qv = -P - np.dot(-P, a) * a
        A = pdx * pdx + pdy * pdy + pdz * pdz
        B = pdx * qv[0] + pdy * qv[1] + pdz * qv[2]
        C = qv @ qv - r * r
        disc = B * B - A * C
        ok = (disc >= 0) & (A > 1e-15)
        t = np.where(ok, (-B - np.sqrt(np.where(ok, disc, 0.0))) / np.where(A > 1e-15, A, 1.0), np.inf)
        ax_coord = t * da - P @ a
        t = np.where((t > 0) & (np.abs(ax_coord) <= h), t, np.inf)
        # side normal: radial component of the hit point
        with np.errstate(invalid="ignore"):
            hx, hy, hz = t * dx - P[0], t * dy - P[1], t - P[2]
            ha = hx * a[0] + hy * a[1] + hz * a[2]
            nx, ny, nz = (hx - ha * a[0]) / r, (hy - ha * a[1]) / r, (hz - ha * a[2]) / r
        if q["closed"]:
            for sgn in q["caps"]:
                Pc = P + sgn * h * a
                with np.errstate(divide="ignore", invalid="ignore"):
                    tc = (Pc @ a) / da
                    ex, ey, ez = tc * dx - Pc[0], tc * dy - Pc[1], tc - Pc[2]
                    hit = (tc > 0) & (ex * ex + ey * ey + ez * ez <= r * r) & (tc < t)
                t = np.where(hit, tc, t)
                nx = np.where(hit, sgn * a[0], nx)
                ny = np.where(hit, sgn * a[1], ny)
                nz = np.where(hit, sgn * a[2], nz)
        return t, (nx, ny, nz)
    if q["type"] in ("square", "board"):
        C, n = q["C"], q["n"]
        h1, h2 = (q["h1"], q["h2"]) if q["type"] == "board" else (q["h"], q["h"])
        dn = dx * n[0] + dy * n[1] + n[2]
        with np.errstate(divide="ignore", invalid="ignore"):
            t = (C @ n) / dn
            ex, ey, ez = t * dx - C[0], t * dy - C[1], t - C[2]
        e1, e2 = q["e1"], q["e2"]
        inside = (np.abs(ex * e1[0] + ey * e1[1] + ez * e1[2]) <= h1) & (np.abs(ex * e2[0] + ey * e2[1] + ez * e2[2]) <= h2)
        t = np.where(inside & (t > 0), t, np.inf)
        ones = np.ones(dx.shape)
        return t, (n[0] * ones, n[1] * ones, n[2] * ones)
    return inf, (inf, inf, inf)


def _shade(q, normal, dx, dy, st, t):
    nx, ny, nz = normal
    # face the camera: the normal must point against the ray
    flip = np.where(nx * dx + ny * dy + nz > 0, -1.0, 1.0)
    l = np.asarray(st.light, dtype=float)
    l = l / np.linalg.norm(l)
    lam = np.clip(flip * (nx * l[0] + ny * l[1] + nz * l[2]), 0.0, 1.0)
    albedo = q["albedo"] if q["albedo"] >= 0 else st.albedo
    grey = albedo * (st.ambient + (1.0 - st.ambient) * lam)
    if q.get("texture") is not None:
        tex, scale = q["texture"]
        ex, ey, ez = t * dx - q["C"][0], t * dy - q["C"][1], t - q["C"][2]
        a = ex * q["e1"][0] + ey * q["e1"][1] + ez * q["e1"][2]
        b = ex * q["e2"][0] + ey * q["e2"][1] + ez * q["e2"][2]
        grey = grey + sample_texture(tex, a, b, scale)
    return grey


def _cast(prims, boxes, us, vs, dx, dy, st):
    """Grey level of rays (N, k) through sub-pixel positions of the pixels (us, vs) (N,);
    each primitive is intersected only for the pixels inside its bounding box."""
    grey = np.full(dx.shape, float(st.background))
    zbuf = np.full(dx.shape, np.inf)
    for q, (u0, v0, u1, v1) in zip(prims, boxes):
        sel = np.nonzero((us >= u0) & (us <= u1) & (vs >= v0) & (vs <= v1))[0]
        if sel.size == 0:
            continue
        sdx, sdy = dx[sel], dy[sel]
        t, normal = _intersect(q, sdx, sdy)
        zb = zbuf[sel]
        closer = t < zb
        if not closer.any():
            continue
        zb[closer] = t[closer]
        zbuf[sel] = zb
        g = grey[sel]
        g[closer] = _shade(q, tuple(c[closer] for c in normal), sdx[closer], sdy[closer], st, t[closer])
        grey[sel] = g
    return grey


def render(scene, cMo, cam, settings=None, frame=0):
    """Render the scene (task-file primitives, object frame) seen from cMo into a uint8 image."""
    st = settings or RenderSettings()
    return finish(render_layers(scene, cMo, cam, st, st.supersample)[0], st, frame)


def render_exposed(scene, poses, cam, settings=None, frame=0):
    """Motion blur: the mean of renders at ``poses`` (the camera over the exposure), then blur,
    noise and quantisation as :func:`render`; returns (uint8 image, owner mask of the middle
    pose). Sub-pixel rays are fewer per render: the average over poses smooths the edges."""
    st = settings or RenderSettings()
    if len(poses) == 1:
        grey, owner = render_layers(scene, poses[0], cam, st, st.supersample)
        return finish(grey, st, frame), owner
    ss = max(5, st.supersample // len(poses))
    acc = np.zeros((cam.height, cam.width), np.float32)
    owner = None
    for i, cMo in enumerate(poses):
        grey, own = render_layers(scene, cMo, cam, st, ss)
        acc += grey
        if i == len(poses) // 2:
            owner = own
    return finish(acc / np.float32(len(poses)), st, frame), owner


def owner_mask(owner):
    """uint8 mask: k + 1 where the pixel shows scene primitive k (boards with ``edge_of: k``
    count as k), 0 elsewhere."""
    return np.clip(owner + 1, 0, 255).astype(np.uint8)


def render_layers(scene, cMo, cam, st, supersample):
    """(float grey before the image effects, owner per pixel: scene index or −1)."""
    H, W = cam.height, cam.width
    prims = _prims_in_camera(scene, cMo, cam, st.props)
    grey = np.full((H, W), float(st.background), dtype=np.float32)
    ident = np.full((H, W), -1, dtype=np.int16)
    zbuf = np.full((H, W), np.inf)
    boxes = [_bbox(q, cam) for q in prims]
    for i, (q, (u0, v0, u1, v1)) in enumerate(zip(prims, boxes)):
        if u1 < u0 or v1 < v0:
            continue
        uu, vv = np.meshgrid(np.arange(u0, u1 + 1, dtype=float), np.arange(v0, v1 + 1, dtype=float))
        dx, dy = cam.to_normalised(uu, vv)
        t, normal = _intersect(q, dx, dy)
        zb = zbuf[v0:v1 + 1, u0:u1 + 1]
        closer = t < zb
        if not closer.any():
            continue
        zb[closer] = t[closer]
        ident[v0:v1 + 1, u0:u1 + 1][closer] = i
        grey[v0:v1 + 1, u0:u1 + 1][closer] = _shade(q, tuple(c[closer] for c in normal), dx[closer], dy[closer], st,
                                                    t[closer])
    # silhouette pixels: id differs from a 4-neighbour (both sides marked)
    edge = np.zeros((H, W), dtype=bool)
    dh = ident[:, 1:] != ident[:, :-1]
    dv = ident[1:, :] != ident[:-1, :]
    edge[:, 1:] |= dh
    edge[:, :-1] |= dh
    edge[1:, :] |= dv
    edge[:-1, :] |= dv
    vs, us = np.nonzero(edge)
    if vs.size:
        ox, oy = _lattice(supersample)
        su = us[:, None] + ox[None, :]
        sv = vs[:, None] + oy[None, :]
        dx, dy = cam.to_normalised(su, sv)
        grey[vs, us] = _cast(prims, boxes, us, vs, dx, dy, st).mean(axis=1)
    owners = np.array([q["owner"] for q in prims] + [-1], dtype=np.int16)
    return grey, owners[ident]


def finish(grey, st, frame):
    """Lighting gradient, occluder, blur, noise, quantisation of a float render."""
    grey = grey.copy()
    H, W = grey.shape
    if st.light_gradient:
        grey += np.linspace(0.0, st.light_gradient, W, dtype=np.float32)[None, :]
    occ = st.occluder
    if occ and _occluder_active(occ, frame):
        a, b, c, d = [int(round(x)) for x in occ["rect"]]
        grey[max(0, b):max(0, d), max(0, a):max(0, c)] = float(occ.get("grey", 30.0))
    if st.blur_sigma > 0:
        grey = cv2.GaussianBlur(grey, (0, 0), st.blur_sigma)
    if st.noise_sigma > 0:
        rng = np.random.default_rng([int(st.seed), int(frame)])
        grey += np.float32(st.noise_sigma) * rng.standard_normal(grey.shape, dtype=np.float32)
    return np.clip(np.rint(grey), 0, 255).astype(np.uint8)


def _occluder_active(occ, frame):
    fr = occ.get("frames")
    return fr is None or (fr[0] <= frame < fr[1])
