"""Opaque instances drawn nearest first, so the depth test rejects what they hide before it is shaded.

With the depth test on and depth writes on, an opaque group's picture does not depend on the
order of its instances (each pixel keeps the nearest fragment) except where faces of two
instances lie in one plane at the same depth: there ``GL_LESS`` keeps the first drawn, so
instances of different sizes whose faces coincide (boxes of different lengths against one
wall) can swap which one shows; ``Renderer.front_to_back = False`` draws in tree order.  Its
cost does depend on the order: a fragment
behind one already drawn fails the depth test before the fragment shader runs (llvmpipe, like
any GPU, tests depth early when the shader neither discards nor writes depth), so drawing the
near instances first shades each pixel about once instead of once per layer.  A grid of 1,000
cubes seen from one side is shaded several times over in the wrong order.

``front_to_back`` gives, per eligible opaque group, the order of the rows of its instance data
to upload: the instances by the eye-space depth of their bounding-box centres (as
``DrawGroup.centres`` places them), nearest first, inside the rows view-frustum culling kept and inside
each part of a selection (the selected rows stay first, for their stencil draw).  Equal centre
depths keep the group's order (a stable sort), so instances that coincide whole z-fight as
they did.
Eligible: at least ``MIN_INSTANCES`` instances (the few-instance scenes of the course keep
their order exactly: coplanar instances of one group, a decal on a wall, would otherwise
z-fight differently from OpenGL's fixed function drawing them in tree order), triangles,
filled, depth test and depth writes on, no blending.  Nothing here calls GL.
"""

from __future__ import annotations

import numpy as np

__all__ = ["front_to_back", "eligible", "MIN_INSTANCES"]

MIN_INSTANCES = 64


def eligible(g) -> bool:
    """Does ``g``'s picture not depend on its instances' order, and has it enough of them?"""
    if len(g.instances) < MIN_INSTANCES or g.mesh.mode != "triangles":
        return False
    st = g.uniform_state()
    return bool(st["depth_test"] and st.get("depth_write", True) and not st.get("blend", False)
                and st["polygon_mode"] == "fill" and "edge_faces" not in st)


def _depths(g, world: np.ndarray, vz: np.ndarray) -> np.ndarray:
    """``DrawGroup.centres(world) @ vz[:3]`` per instance of ``g``, as one (k, 16) by (16, 2)
    product: each model matrix ``M`` (row-major) against ``vz`` (x) ``c`` and ``e3`` (x) ``c``,
    which give ``vz[:3] . (M c)`` and ``(M c)_w`` for the mesh's box centre ``c`` (w = 1)."""
    key = (g.mesh.id, vz.tobytes())
    got = g.__dict__.get("_depth_coef")  # (kept while the camera and the mesh stay)
    if got is None or got[0] != key:
        local = np.append(np.asarray(g.mesh.aabb, dtype=np.float64).mean(axis=0), 1.0)
        coef = np.empty((16, 2))
        coef[:, 0] = np.outer(np.append(vz[:3], 0.0), local).ravel()
        coef[:, 1] = np.outer(_E3, local).ravel()
        got = g._depth_coef = (key, coef)
    coef = got[1]
    h = world.reshape(-1, 16).take(g._index(), 0) @ coef  # (k, 2); k rows: BLAS on this thread
    w = h[:, 1]
    if not (w == 1.0).all():  # (a projective model matrix: its centre divided through)
        return h[:, 0] / w
    return h[:, 0]


_E3 = np.array([0.0, 0.0, 0.0, 1.0])


def front_to_back(groups, world: np.ndarray, stamp, view: np.ndarray, marks: dict) -> dict:
    """``{id(group): (rows, k)}`` (``marks``'s form: ``outline.partition``,
    ``cullset.cull_orders``) for each eligible group of ``groups``: its rows of ``marks`` (all,
    when it has none) nearest first, the first ``k`` (selected) and the rest each sorted.
    ``stamp`` is the world version (the renderer keeps the result while it, the camera, the
    culling and the selection stay the same)."""
    out = {}
    vz = np.asarray(view, dtype=np.float64)[2]
    for g in groups:
        if not eligible(g):
            continue
        depth = _depths(g, world, vz)  # eye z (less a constant): larger is nearer
        rows, k = marks.get(id(g), (None, 0))
        if rows is None:  # every row (all selected, or none): one part
            out[id(g)] = (np.argsort(-depth, kind="stable"), k)
            continue
        rows = np.asarray(rows, dtype=np.int64)
        parts = [rows[:k], rows[k:]] if k else [rows]
        out[id(g)] = (np.concatenate([p[np.argsort(-depth[p], kind="stable")] for p in parts]), k)
    return out
