"""A glTF mesh as Frustum nodes (the general rules), and the bounds of what a file draws.

``mesh_node(reader, m)``: with one primitive, a ``Geometry`` (its own material and texture,
``gltf_materials``); with several, a ``Group`` named after the mesh holding one Geometry per
primitive.  A primitive whose material asks for drawing state (blended, masked, single-sided,
unlit, vertex colours: ``gltf_materials.state_key``) sits inside the ``RenderState`` for that
combination, one per combination per mesh, at the place of the first primitive that uses it.
A triangle primitive without normals is drawn with flat normals (``normals = "face"``), as
glTF asks; an unlit one takes its base colour as the Geometry's current colour, which OpenGL
shows with lighting off.  Under a mirroring transform (negative determinant) glTF's front faces
are the clockwise ones: such nodes get their own copy of the mesh's node whose single-sided
RenderStates cull front faces instead (over the same Geometry nodes).

``bounding_sphere`` is the world-space sphere around every drawn mesh (on each node's first
path), for a camera whose far plane glTF leaves infinite.
"""

from __future__ import annotations

import numpy as np

from ..scene.geometry import Geometry
from ..scene.node import Group
from .gltf_materials import render_state, state_key

__all__ = ["mesh_node", "bounding_sphere"]

_UNLIT, _COLOURS = 3, 4  # (places in a state key)


def mesh_node(reader, m: int, mirrored: bool = False):
    """The node for ``meshes[m]`` of ``reader`` (a ``gltf_read`` reader whose meshes are
    decoded); the reader keeps it, so that every glTF node using the mesh shares it.
    ``mirrored``: for nodes whose world matrix has a negative determinant, where glTF's front
    faces are the clockwise ones (OpenGL does not turn ``glFrontFace`` by itself), so a
    single-sided material culls front faces."""
    src, mats = reader.src, reader.mats
    mesh = src.gltf.meshes[m]
    name = mesh.name or f"mesh {m}"
    parts, states = [], {}
    for p, prim in enumerate(mesh.primitives):
        pm = reader.prims[(m, p)]
        geo = reader.geometries.get((m, p))  # (one Geometry, mirrored or not)
        if geo is None:
            mat, tex = mats.for_primitive(prim.material, f"meshes[{m}].primitives[{p}]")
            geo = reader.geometries[(m, p)] = Geometry(mesh=pm.mesh, name=pm.mesh.name,
                                                       material=mat, texture=tex)
            if pm.mesh.mode == "triangles" and not pm.has_normals:
                geo.normals = "face"
        d = mats.material_dict(prim.material)
        try:
            key = state_key(d, faces=pm.mesh.mode == "triangles", colors=pm.mesh.colors is not None)
        except ValueError as exc:
            src.fail(f"materials[{prim.material}]", str(exc))
        if key is not None and key[_UNLIT]:  # OpenGL shows the current colour
            base = ((d or {}).get("pbrMetallicRoughness") or {}).get("baseColorFactor")
            if base is not None:
                geo.color = tuple(min(max(float(c), 0.0), 1.0) for c in base)
        if key is not None and key[_COLOURS]:
            reader.note("vertex colours replace the base colour (glColorMaterial) instead of "
                        "multiplying it")
        if key is None:
            parts.append(geo)
            continue
        rs = states.get(key)
        if rs is None:
            rs = states[key] = render_state(key, mirrored)
            parts.append(rs)
        rs.add_child(geo)
    return parts[0] if len(parts) == 1 else Group(name, children=parts)


def bounding_sphere(src, worlds: dict, prims: dict) -> tuple[float | None, np.ndarray]:
    """``(radius, centre)`` around every mesh drawn (radius None when none is)."""
    gltf = src.gltf
    mats, boxes = [], []
    for i, w in worlds.items():
        m = gltf.nodes[i].mesh
        if m is not None:
            for p in range(len(gltf.meshes[m].primitives)):
                mats.append(w)
                boxes.append(prims[(m, p)].mesh.aabb)
    if not mats:
        return None, np.zeros(3)
    b = np.array(boxes)  # (k, 2, 3): each mesh's [min, max]
    pick = np.array([[x, y, z] for x in (0, 1) for y in (0, 1) for z in (0, 1)], bool)
    corners = np.where(pick[None], b[:, None, 1], b[:, None, 0])  # (k, 8, 3)
    w = np.array(mats)  # (k, 4, 4)
    pts = (np.einsum("kij,kcj->kci", w[:, :3, :3], corners) + w[:, None, :3, 3]).reshape(-1, 3)
    centre = 0.5 * (pts.min(0) + pts.max(0))
    return float(np.linalg.norm(pts - centre, axis=1).max()), centre
