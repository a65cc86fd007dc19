"""glTF mesh primitives to ``MeshData``.

Before any is decoded, ``check_budget`` counts the vertices and indices every used primitive
declares (``declared_elements``) against the file's ``MAX_MESH_ELEMENTS``.

One primitive is one ``MeshData``:

* ``mode`` 0 points, 1 lines, 2 line loop, 3 line strip, 4 triangles, 5 triangle strip,
  6 triangle fan; strips, loops and fans are expanded to independent lines or triangles in the
  order OpenGL draws them (``renderer.geometry.draw_modes``), through ``indices`` when the
  primitive has them (every index checked against the vertex count);
* ``POSITION`` (required), ``NORMAL``, ``TANGENT`` (VEC4, ``w`` the bitangent's sign),
  ``TEXCOORD_0`` (or the set the base colour texture names in ``texCoord``: a Frustum mesh has
  one set) and ``COLOR_0`` (VEC3 or VEC4, float or normalized unsigned integers: alpha 1
  when VEC3); all attributes must have ``POSITION``'s count;
* texture coordinates are flipped to OpenGL's origin, ``t = 1 - v``, as trimesh's glTF reader
  does for the old single-mesh import (``renderer.geometry.mesh_images``): Frustum's images are
  bottom row first, so ``(s, t)`` then index the image as OpenGL does, and a glTF written by
  Frustum flips them back;
* a triangle primitive without ``NORMAL`` asks for flat normals (glTF: "client implementations
  MUST calculate flat normals"), which the reader gives with the Geometry's ``normals = "face"``.

What Frustum does not draw is left out and reported (``MeshReport``): ``TEXCOORD_1`` and
further sets, ``COLOR_1``, skins (``JOINTS_0``/``WEIGHTS_0``) and morph targets.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from ..geometry import draw_modes
from ..geometry.limits import MAX_MESH_ELEMENTS
from ..geometry.mesh import MeshData
from .gltf_accessors import Accessors

__all__ = ["GLTF_MODES", "PrimitiveMesh", "primitive_mesh", "declared_elements",
           "check_budget"]

GLTF_MODES = {0: "points", 1: "lines", 2: "line_loop", 3: "line_strip", 4: "triangles",
              5: "triangle_strip", 6: "triangle_fan"}
_IGNORED = ("TEXCOORD_1", "TEXCOORD_2", "TEXCOORD_3", "COLOR_1", "JOINTS_0", "WEIGHTS_0",
            "JOINTS_1", "WEIGHTS_1")


class PrimitiveMesh(NamedTuple):
    """The mesh of one primitive, whether it had normals, and what of it was left out."""

    mesh: MeshData
    has_normals: bool
    left_out: tuple[str, ...]


def _attrs(prim) -> dict:
    a = prim.attributes
    raw = a if isinstance(a, dict) else dict(vars(a)) if a is not None else {}
    return {k: v for k, v in raw.items() if v is not None}


def _columns(arr: np.ndarray, n: int, where: str, src, kinds: tuple[int, ...]) -> np.ndarray:
    if arr.shape[1] not in kinds:
        src.fail(where, f"has {arr.shape[1]} components, expected {' or '.join(map(str, kinds))}")
    if len(arr) != n:
        src.fail(where, f"count {len(arr)} differs from POSITION's {n}")
    return arr


def declared_elements(acc: Accessors, m: int, p: int) -> int:
    """Vertices plus index elements that ``meshes[m].primitives[p]`` declares, whatever its
    mode, from the accessors' counts (nothing decoded): what the reader counts against the
    file's ``MAX_MESH_ELEMENTS`` before decoding.  Every attribute accessor is declared
    (``Accessors.declared``), so those without a bufferView are bounded too."""
    prim = acc.src.gltf.meshes[m].primitives[p]
    where = f"meshes[{m}].primitives[{p}]"
    attrs = _attrs(prim)
    if "POSITION" not in attrs:
        acc.src.fail(f"{where}.attributes", "has no POSITION")
    n = acc.declared(attrs["POSITION"], f"{where}.attributes.POSITION")
    for key, i in attrs.items():
        if key != "POSITION":
            acc.declared(i, f"{where}.attributes.{key}")
    if prim.indices is not None:
        n += acc.declared(prim.indices, f"{where}.indices")
    return n


def check_budget(acc: Accessors, used) -> None:
    """Refuse, before decoding, a file whose primitives of the meshes ``used`` declare more
    than ``MAX_MESH_ELEMENTS`` vertices and indices together (any mode), or whose accessors
    without a bufferView pass ``MAX_UNBACKED_BYTES``."""
    total = 0
    for m in used:
        for p in range(len(acc.src.gltf.meshes[m].primitives or [])):
            total += declared_elements(acc, m, p)
            if total > MAX_MESH_ELEMENTS:
                acc.src.fail(f"meshes[{m}].primitives[{p}]", f"the primitives declare more than "
                             f"the limit of {MAX_MESH_ELEMENTS:,} vertices and indices")


def primitive_mesh(acc: Accessors, m: int, p: int, name: str, uv_set: int = 0) -> PrimitiveMesh:
    """``meshes[m].primitives[p]`` as a ``MeshData`` named ``name`` (see the module doc), its
    texture coordinates from ``TEXCOORD_<uv_set>`` (the set its base colour texture uses)."""
    src = acc.src
    prim = src.gltf.meshes[m].primitives[p]
    where = f"meshes[{m}].primitives[{p}]"
    attrs = _attrs(prim)
    mode = 4 if prim.mode is None else prim.mode
    if mode not in GLTF_MODES or isinstance(mode, bool):
        src.fail(f"{where}.mode", f"{mode!r} is not a glTF primitive mode (0 to 6)")
    if "POSITION" not in attrs:
        src.fail(f"{where}.attributes", "has no POSITION")
    pos = acc.read(attrs["POSITION"], f"{where}.attributes.POSITION")
    if pos.shape[1] != 3:
        src.fail(f"{where}.attributes.POSITION", f"has {pos.shape[1]} components, expected 3")
    n = len(pos)

    def attr(key, kinds, normalize=True):
        if key not in attrs:
            return None
        w = f"{where}.attributes.{key}"
        return _columns(acc.read(attrs[key], w, normalize=normalize), n, w, src, kinds)

    normals = attr("NORMAL", (3,))
    tangents = attr("TANGENT", (4,))
    uv_key = f"TEXCOORD_{uv_set}" if f"TEXCOORD_{uv_set}" in attrs else "TEXCOORD_0"
    uvs = attr(uv_key, (2,))
    colors = attr("COLOR_0", (3, 4))
    if colors is not None and colors.dtype.kind != "f":
        src.fail(f"{where}.attributes.COLOR_0", "integer colours must be normalized")
    if uvs is not None:  # (integers that are not normalized: KHR_mesh_quantization)
        uvs = np.column_stack([uvs[:, 0], 1.0 - uvs[:, 1].astype(np.float64)])
    if prim.indices is not None:
        w = f"{where}.indices"
        raw = acc.read(prim.indices, w, normalize=False)
        if raw.shape[1] != 1 or raw.dtype.kind != "u":
            src.fail(w, "must be unsigned integer scalars")
        order = raw[:, 0].astype(np.int64)
        if order.size and int(order.max()) >= n:
            src.fail(w, f"index {int(order.max())} is out of range for {n} vertices")
    else:
        order = np.arange(n, dtype=np.int64)
    gl_mode = GLTF_MODES[mode]
    kind = draw_modes.primitive_kind(gl_mode)
    count = len(order)
    local = {"triangles": draw_modes.triangles, "lines": draw_modes.lines,
             "points": draw_modes.points}[kind](gl_mode, count)
    indices = order[np.asarray(local, dtype=np.int64)]
    if kind == "points":
        indices = indices.reshape(-1, 1)
    try:
        mesh = MeshData(pos, indices, normals=normals, uvs=uvs, colors=colors, mode=kind,
                        name=name, tangents=tangents)
    except ValueError as exc:
        src.fail(where, str(exc))
    left = [k for k in (*_IGNORED, "TEXCOORD_0") if k in attrs and k != uv_key]
    if prim.targets:
        left.append("morph targets")
    return PrimitiveMesh(mesh, normals is not None, tuple(left))
