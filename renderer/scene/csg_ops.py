"""The pure part of CSG: meshes to manifold3d solids, the booleans, volumes and mesh export.

Nothing here touches a scene node, so ``evaluate`` may run on any thread or in another process
(``app.csg_jobs``).  Primitives repeat vertices along seams and at flat-shaded edges; vertices
closer than ``MERGE_TOLERANCE`` of the mesh's size are merged into one before manifold3d sees
them, and a mesh that still does not close a manifold surface is refused with the reason (open
edges, edges of three or more triangles, inconsistent winding).
"""

from __future__ import annotations

import atexit

import numpy as np

from ..geometry import MeshData
from .fields import quote

__all__ = ["CSGError", "OPERATIONS", "EXPORT_SUFFIXES", "EMPTY", "evaluate", "export_mesh",
           "mesh_volume", "to_manifold"]

OPERATIONS = ("union", "intersection", "difference")
MERGE_TOLERANCE = 1e-6  # vertices closer than this (relative to the mesh size) are one vertex
SHARP_ANGLE = 30.0  # degrees: edges sharper than this keep a normal per side (box edges, rims;
# a 16-slice sphere bends 22.5 degrees between facets and stays smooth)
EMPTY = MeshData(np.zeros((0, 3)), np.zeros((0, 3), np.uint32), normals=np.zeros((0, 3)),
                 name="empty CSG result")


class CSGError(ValueError):
    """A CSG evaluation that cannot be done; the message is one line naming the node."""


def to_manifold(mesh: MeshData, matrix, label: str):
    """A ``manifold3d.Manifold`` of ``mesh`` moved by ``matrix`` (vertices at the same place are
    merged: primitives repeat them along seams and at flat-shaded edges), or a ``CSGError``
    (``label`` begins the message) when it is not a closed, consistently wound solid."""
    import manifold3d

    if mesh.mode != "triangles" or mesh.triangle_count == 0:
        raise CSGError(f"{label} is not a solid (it has no triangles)")
    p = mesh.positions.astype(np.float64) @ matrix[:3, :3].T + matrix[:3, 3]
    lo = p.min(axis=0)
    size = float((p.max(axis=0) - lo).max()) or 1.0
    # cells of MERGE_TOLERANCE * size: at most 1e6 + 1 per axis, so one int64 names a cell
    q = np.round((p - lo) / (size * MERGE_TOLERANCE)).astype(np.int64)
    cell = (q[:, 0] * 1_000_003 + q[:, 1]) * 1_000_003 + q[:, 2]
    _, first, inv = np.unique(cell, return_index=True, return_inverse=True)
    verts = p[first]
    tris = inv.reshape(-1)[mesh.indices.astype(np.int64)]
    tris = tris[(tris[:, 0] != tris[:, 1]) & (tris[:, 1] != tris[:, 2]) & (tris[:, 0] != tris[:, 2])]
    if np.linalg.det(matrix[:3, :3]) < 0:
        tris = tris[:, ::-1]  # a mirror turns the winding inside out
    if len(tris) < 4:
        raise CSGError(f"{label} is not a closed manifold solid (fewer than four triangles)")
    # manifold3d 2 and 3 give a Manifold with a bad status(); 4 raises ManifoldError
    refused = getattr(manifold3d, "ManifoldError", ())
    try:
        m = manifold3d.Manifold(manifold3d.Mesh(np.ascontiguousarray(verts, np.float32),
                                                np.ascontiguousarray(tris, np.uint32)))
        status = "" if m.status() == manifold3d.Error.NoError else m.status().name
    except refused as exc:
        status = str(exc) or type(exc).__name__
    if status:  # (only then is it worth saying exactly why)
        why = _edge_problem(tris, len(verts)) or status
        raise CSGError(f"{label} is not a closed manifold solid ({why})")
    if m.volume() < 0:
        raise CSGError(f"{label} is not a closed manifold solid (it is inside out)")
    return m


_LEAVES: dict = {}  # (mesh id, matrix bytes) -> Manifold: the solids of the last evaluations
_LEAVES_KEPT = 16
atexit.register(_LEAVES.clear)  # (held at exit, nanobind would report them as leaked)


def _leaf(mesh: MeshData, matrix, label: str):
    """``to_manifold``, remembered for the operands that did not change since the last
    evaluations (dragging one operand re-reads only that one); Manifolds are immutable."""
    key = (mesh.id, np.asarray(matrix, np.float64).tobytes())
    m = _LEAVES.get(key)
    if m is None:
        m = to_manifold(mesh, matrix, label)
        if len(_LEAVES) >= _LEAVES_KEPT:
            _LEAVES.pop(next(iter(_LEAVES)), None)
        _LEAVES[key] = m
    return m


def _edge_problem(tris: np.ndarray, n: int) -> str:
    """Why the triangles do not close a manifold surface ('' if they do): every directed edge
    must appear once and its reverse once."""
    e = np.concatenate([tris[:, [0, 1]], tris[:, [1, 2]], tris[:, [2, 0]]])
    code = e[:, 0] * n + e[:, 1]
    undirected = np.minimum(e[:, 0], e[:, 1]) * n + np.maximum(e[:, 0], e[:, 1])
    _, counts = np.unique(undirected, return_counts=True)
    if (counts == 1).any():
        return f"open edges: {int((counts == 1).sum())} edges with one triangle"
    if (counts > 2).any():
        return f"{int((counts > 2).sum())} edges shared by more than two triangles"
    if len(np.unique(code)) != len(code):
        return "triangles wound inconsistently"
    return ""


def _with_normals(result):
    """``result`` with vertex normals in property channels 3-5, split at edges sharper than
    ``SHARP_ANGLE``.  manifold3d 2 and 3 take the first channel and the angle; 4 always writes
    channels 3-5 and takes the angle alone."""
    try:
        return result.calculate_normals(0, SHARP_ANGLE)
    except TypeError:
        return result.calculate_normals(SHARP_ANGLE)


def evaluate(operation: str, operands: list, name: str = "CSG", progress=None) -> MeshData:
    """The boolean ``operation`` of ``operands`` (``[(operand name, [(solid name, MeshData,
    matrix)])]``; the solids of one operand are united): a ``MeshData`` with smooth normals
    except at sharp edges, or a ``CSGError`` naming ``name`` and the operand.  ``progress``, if
    given, is called with ``(fraction, text)`` as the steps go."""
    import manifold3d

    if operation not in OPERATIONS:
        raise CSGError(f"CSG {quote(name)}: unknown operation {quote(operation)}")
    if not operands:
        return EMPTY
    total = sum(len(leaves) for _, leaves in operands) + 1
    done, solids = 0, []
    for _, leaves in operands:
        parts = []
        for leaf_name, mesh, matrix in leaves:
            if progress is not None:
                progress(done / total, f"reading {leaf_name}")
            parts.append(_leaf(mesh, matrix, f"CSG {quote(name)}: operand {quote(leaf_name)}"))
            done += 1
        solids.append(parts[0] if len(parts) == 1 else manifold3d.Manifold.batch_boolean(
            parts, manifold3d.OpType.Add))
    if progress is not None:
        progress(done / total, f"{operation} of {len(solids)} operands")
    op = {"union": manifold3d.OpType.Add, "intersection": manifold3d.OpType.Intersect,
          "difference": manifold3d.OpType.Subtract}[operation]
    try:
        result = solids[0] if len(solids) == 1 else manifold3d.Manifold.batch_boolean(solids, op)
        status = "" if result.status() == manifold3d.Error.NoError else result.status().name
    except getattr(manifold3d, "ManifoldError", ()) as exc:  # (manifold3d 4 raises)
        status = str(exc) or type(exc).__name__
    if status:
        raise CSGError(f"CSG {quote(name)}: the {operation} failed ({status})")
    if result.is_empty():
        return EMPTY
    out = _with_normals(result).to_mesh()
    props = np.asarray(out.vert_properties, dtype=np.float64)
    if progress is not None:
        progress(1.0, "done")
    return MeshData(props[:, :3], np.asarray(out.tri_verts), normals=props[:, 3:6],
                    name=f"{operation} of {len(solids)}")


def mesh_volume(mesh: MeshData) -> float:
    """The signed volume a closed triangle mesh encloses (divergence theorem), in its own units."""
    p = mesh.positions.astype(np.float64)[mesh.indices.astype(np.int64)]
    return float(np.einsum("ij,ij->i", p[:, 0], np.cross(p[:, 1], p[:, 2])).sum() / 6.0)


EXPORT_SUFFIXES = (".stl", ".obj", ".ply")


def export_mesh(mesh: MeshData, path, matrix=None, what: str = "the mesh") -> None:
    """Write ``mesh`` (moved by ``matrix`` if given) to ``path`` as STL, OBJ or PLY (by its
    suffix), through trimesh, atomically.  Vertices at the same place are written once, so a CSG
    result (whose vertices are split at sharp edges for their normals) is a watertight file.
    Every problem is one ``ValueError`` line naming the file."""
    import os

    import trimesh

    from .fileio import atomic_write_bytes

    path = os.fspath(path)
    suffix = os.path.splitext(path)[1].lower()
    if suffix not in EXPORT_SUFFIXES:
        raise ValueError(f"cannot export to {quote(path)}: the file name must end in "
                         f"{', '.join(EXPORT_SUFFIXES)}")
    if mesh.mode != "triangles" or mesh.triangle_count == 0:
        raise ValueError(f"cannot export {what} to {quote(path)}: it has no triangles")
    p = mesh.positions.astype(np.float64)
    if matrix is not None:
        p = p @ np.asarray(matrix)[:3, :3].T + np.asarray(matrix)[:3, 3]
    verts, inv = np.unique(p, axis=0, return_inverse=True)
    faces = inv.reshape(-1)[mesh.indices.astype(np.int64)]
    tm = trimesh.Trimesh(verts, faces, process=False)
    data = tm.export(file_type=suffix[1:])
    atomic_write_bytes(path, data.encode("utf-8") if isinstance(data, str) else data)
