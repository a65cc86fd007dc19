"""``MeshData``: vertex arrays plus indices, the unit the GL cache uploads once and reuses.

Arrays are float32 (positions, normals, uvs, colours) and uint32 (indices), read-only once the
mesh is built, so a cached GL buffer can never go stale behind the cache's back: a changed mesh
is a new ``MeshData`` (with a new ``version``).  ``edges`` optionally lists the polygon outlines
(quads of a quad strip, for example) so that wireframe looks like ``glPolygonMode(GL_LINE)`` on
the original polygons rather than on their triangulation.  ``tangents`` optionally gives each
vertex a tangent ``(x, y, z, w)`` as glTF stores it (``w`` = +-1 is the bitangent's sign,
``B = w * cross(N, T)``); nothing draws them yet, but an imported mesh keeps them, the scene
file saves them inline and export writes them back.
"""

from __future__ import annotations

import itertools

import numpy as np

__all__ = ["MeshData"]

_ids = itertools.count(1)


def _scan(a, name, kinds):
    """Refuse strings, bools and other non-numbers hidden in (nested) lists before numpy coerces
    them (``np.asarray(["1.9"], float)`` is 1.9, ``np.asarray([True, 2])`` is ``[1, 2]``)."""
    if isinstance(a, np.ndarray):
        if a.dtype.kind not in kinds:
            what = "booleans" if a.dtype.kind == "b" else f"{a.dtype} values"
            raise ValueError(f"mesh {name}: expected numbers, got {what}")
        return a
    try:
        obj = np.asarray(a, dtype=object)
    except (ValueError, TypeError) as exc:
        raise ValueError(f"mesh {name}: not an array of numbers ({exc})") from None
    for x in obj.flat:
        if isinstance(x, (bool, np.bool_)) or not isinstance(x, (int, float, np.integer, np.floating)):
            why = " (rows of different lengths?)" if isinstance(x, (list, tuple)) else ""
            raise ValueError(f"mesh {name}: {x!r} is not a number{why}")
    try:
        return np.asarray(obj.tolist() if obj.dtype == object else obj,
                          dtype=np.float64 if "f" in kinds and "i" not in kinds else None)
    except (ValueError, TypeError, OverflowError) as exc:
        raise ValueError(f"mesh {name}: not an array of numbers ({exc})") from None


def _ro(a, dtype, cols, name):
    if a is None:
        return None
    a = _scan(a, name, "iuf")
    try:
        arr = np.ascontiguousarray(np.asarray(a, dtype=dtype))
    except (ValueError, TypeError, OverflowError) as exc:
        raise ValueError(f"mesh {name}: not an array of numbers ({exc})") from None
    if arr.ndim != 2 or arr.shape[1] != cols:
        raise ValueError(f"mesh {name}: expected shape (N, {cols}), got {arr.shape}")
    if arr.dtype.kind == "f" and not np.all(np.isfinite(arr)):
        raise ValueError(f"mesh {name}: contains NaN or infinity")
    arr.flags.writeable = False
    return arr


def _show(v) -> str:
    v = v.item() if hasattr(v, "item") else v
    return str(int(v)) if isinstance(v, float) and v.is_integer() else repr(v)


def _index(a, cols, n, name):
    """Indices as read-only uint32 ``(M, cols)``: whole numbers (ints, or integral floats),
    ``0 <= i < n``; strings, bools, fractions, NaN and anything that would wrap are refused."""
    a = _scan(a, name, "iuf")
    if a.dtype == object:  # python ints too big for int64
        raise ValueError(f"mesh {name}: index out of range for {n} vertices")
    if a.dtype.kind == "f":
        if not np.all(np.isfinite(a)):
            raise ValueError(f"mesh {name}: contains NaN or infinity")
        frac = a != np.floor(a)
        if frac.any():
            raise ValueError(f"mesh {name}: index {_show(a[frac].flat[0])} is not a whole number")
    if a.size % cols:
        raise ValueError(f"mesh {name}: {a.size} values is not a whole number of {cols}-tuples")
    if a.size:
        lo, hi = a.min(), a.max()
        if lo < 0:
            raise ValueError(f"mesh {name}: index {_show(lo)} is negative")
        if hi >= n:
            raise ValueError(f"mesh {name}: index {_show(hi)} >= vertex count {n}")
    arr = np.ascontiguousarray(a.reshape(-1, cols).astype(np.uint32))
    arr.flags.writeable = False
    return arr


class MeshData:
    """Triangles (``mode="triangles"``, indices ``(M, 3)``) or lines (``mode="lines"``, ``(M, 2)``)."""

    def __init__(self, positions, indices, normals=None, uvs=None, colors=None, mode="triangles",
                 edges=None, name="mesh", tangents=None):
        if mode not in ("triangles", "lines", "points"):
            raise ValueError(f"mesh mode must be triangles, lines or points, not {mode!r}")
        self.mode = mode
        self.name = name
        self.positions = _ro(positions, np.float32, 3, "positions")
        n = len(self.positions)
        cols = {"triangles": 3, "lines": 2, "points": 1}[mode]
        self.indices = _index(indices, cols, n, "indices")
        self.normals = _ro(normals, np.float32, 3, "normals")
        self.uvs = _ro(uvs, np.float32, 2, "uvs")
        if colors is not None:
            c = np.asarray(_scan(colors, "colors", "iuf"), dtype=np.float32)
            if c.ndim == 2 and c.shape[1] == 3:
                c = np.hstack([c, np.ones((len(c), 1), np.float32)])
            colors = c
        self.colors = _ro(colors, np.float32, 4, "colors")
        self.tangents = _ro(tangents, np.float32, 4, "tangents")
        for nm in ("normals", "uvs", "colors", "tangents"):
            arr = getattr(self, nm)
            if arr is not None and len(arr) != n:
                raise ValueError(f"mesh {nm}: {len(arr)} rows for {n} vertices")
        self.edges = _index(edges, 2, n, "edges") if edges is not None else None
        self.id = next(_ids)  # identity for GL caches; a new mesh gets a new id
        lo = self.positions.min(axis=0) if n else np.zeros(3, np.float32)
        hi = self.positions.max(axis=0) if n else np.zeros(3, np.float32)
        self._aabb = np.array([lo, hi], dtype=np.float64)
        self._aabb.flags.writeable = False

    @property
    def vertex_count(self) -> int:
        return len(self.positions)

    @property
    def triangle_count(self) -> int:
        return len(self.indices) if self.mode == "triangles" else 0

    @property
    def aabb(self) -> np.ndarray:
        """``[[min x, y, z], [max x, y, z]]`` in the mesh's own coordinates."""
        return self._aabb

    def bounding_sphere(self) -> tuple[np.ndarray, float]:
        c = self._aabb.mean(axis=0)
        r = float(np.sqrt(((self.positions - c) ** 2).sum(axis=1).max())) if self.vertex_count else 0.0
        return c, r

    @classmethod
    def from_trimesh(cls, mesh, name: str = "mesh") -> MeshData:
        """Wrap a ``trimesh.Trimesh`` (smooth area-weighted vertex normals, uvs and colours if any)."""
        import trimesh

        if isinstance(mesh, trimesh.Scene):
            mesh = mesh.to_geometry() if hasattr(mesh, "to_geometry") else mesh.dump(concatenate=True)
        if not isinstance(mesh, trimesh.Trimesh):
            raise ValueError(f"{name}: not a triangle mesh ({type(mesh).__name__})")
        if len(mesh.faces) == 0:
            raise ValueError(f"{name}: the mesh has no faces")
        uvs = colors = None
        vis = mesh.visual
        if getattr(vis, "kind", None) == "texture" and getattr(vis, "uv", None) is not None:
            if len(vis.uv) == len(mesh.vertices):
                uvs = vis.uv
        elif getattr(vis, "kind", None) == "vertex":
            colors = np.asarray(vis.vertex_colors, dtype=np.float32) / 255.0
        return cls(mesh.vertices, mesh.faces, normals=mesh.vertex_normals, uvs=uvs, colors=colors,
                   name=name)

    def __repr__(self) -> str:
        return f"MeshData({self.name!r}, {self.vertex_count} vertices, {len(self.indices)} {self.mode})"
