"""The Frustum scene file: versioned JSON, loaded strictly (no eval, no pickle).

Format (``"format": "frustum-scene"``, ``"version": 1``)::

    {
      "format": "frustum-scene", "version": 1,
      "settings": {"clear_color": [0, 0, 0, 1], "shading": "gouraud", ...},
      "root": "<id>", "active_camera": "<id>" | null,
      "nodes": [
        {"id": "...", "kind": "group", "name": "Root", "visible": true, "children": ["..."]},
        {"id": "...", "kind": "transform", "mode": "components", "translation": [2, 0, 0], ...},
        {"id": "...", "kind": "transform", "mode": "matrix", "matrix": [16 numbers, row-major]},
        {"id": "...", "kind": "geometry", "primitive": "sphere", "params": {"radius": 1},
         "color": [1, 1, 1, 1], "material": {"diffuse": [...], ...} | null},
        {"id": "...", "kind": "geometry", "mesh": {"file": "bunny.ply"}},
        {"id": "...", "kind": "geometry", "mesh": {"positions": [[x, y, z], ...],
                                                    "indices": [[i, j, k], ...]}},
        ...
      ]
    }

Nodes are listed once each and refer to their children by id, so a shared node (the DAG)
round-trips as one node with several parents.  Matrices are written row-major, in the same
``M[row][col]`` order as ``renderer.math``.  Mesh files are resolved relative to the scene
file.  Every problem is a ``SceneFormatError`` (a ``ValueError``) whose message names the file,
the node and the field.
"""

from __future__ import annotations

import json
import os
import tempfile
from pathlib import Path

import numpy as np

from .fields import fields_of
from .geometry import Geometry
from .node import Group, Node, Switch
from .scene import Scene
from .state import STATE_FIELDS, Light, Material, RenderState
from .transform import Camera, Transform

__all__ = ["FORMAT", "VERSION", "SceneFormatError", "scene_to_dict", "scene_from_dict",
           "save_scene", "load_scene", "dumps", "loads", "atomic_write_text"]

FORMAT = "frustum-scene"
VERSION = 1
KINDS = {c.kind: c for c in (Group, Switch, Transform, Geometry, Material, Light, Camera, RenderState)}
_COMMON = ("id", "kind", "name", "visible", "children")


class SceneFormatError(ValueError):
    """A scene file that cannot be loaded; the message says where and why."""


# writing ---------------------------------------------------------------------------------------
def _jsonable(v):
    if isinstance(v, tuple):
        return list(v)
    return v


def _field_values(node: Node, skip=()) -> dict:
    return {k: _jsonable(getattr(node, k)) for k in fields_of(type(node))
            if k not in ("name", "visible") and k not in skip}


def _node_dict(node: Node, base_dir: Path | None) -> dict:
    d = {"id": node.id, "kind": node.kind, "name": node.name, "visible": node.visible}
    if isinstance(node, Transform):
        if node.mode == "matrix":
            d.update(mode="matrix", matrix=node.matrix.reshape(-1).tolist())
        else:
            d.update(_field_values(node))
    elif isinstance(node, Camera):
        d.update(_field_values(node))
        if node.placement == "matrix":
            d["pose"] = node.pose.reshape(-1).tolist()
    elif isinstance(node, Geometry):
        d["color"] = list(node.color)
        if node.primitive is not None:
            d.update(primitive=node.primitive, params=node.params)
        elif node.source is not None:
            src = Path(node.source)
            if base_dir is not None and src.is_absolute():
                try:
                    src = Path(os.path.relpath(src, base_dir))
                except ValueError:
                    pass
            d["mesh"] = {"file": src.as_posix()}
        else:
            m = node.mesh
            mesh = {"mode": m.mode, "positions": m.positions.tolist(), "indices": m.indices.tolist()}
            for k in ("normals", "uvs", "colors", "edges"):
                if getattr(m, k) is not None:
                    mesh[k] = getattr(m, k).tolist()
            d["mesh"] = mesh
        d["material"] = _field_values(node.material) if node.material is not None else None
    elif isinstance(node, RenderState):
        d.update(node.overrides())
        d = {k: _jsonable(v) for k, v in d.items()}
    else:
        d.update(_field_values(node))
    d["children"] = [c.id for c in node.children]
    return d


def scene_to_dict(scene: Scene, base_dir: Path | None = None) -> dict:
    return {
        "format": FORMAT,
        "version": VERSION,
        "settings": {k: _jsonable(v) for k, v in scene.settings.overrides().items()},
        "root": scene.root.id,
        "active_camera": scene.active_camera.id if scene.active_camera else None,
        "nodes": [_node_dict(n, base_dir) for n in scene.root.walk()],
    }


def dumps(scene: Scene, base_dir: Path | None = None) -> str:
    return json.dumps(scene_to_dict(scene, base_dir), indent=1, allow_nan=False)


def save_scene(scene: Scene, path) -> None:
    """Write atomically (see ``atomic_write_text``): an existing file is replaced only whole."""
    path = Path(path)
    atomic_write_text(path, dumps(scene, path.parent.resolve()))


def atomic_write_text(path, text: str) -> None:
    """Write ``text`` to a temporary file in ``path``'s folder, flush it to disk, then rename it
    over ``path``: readers see the old file or the new one, never a half-written one."""
    path = Path(path)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            f.write(text)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


# reading ---------------------------------------------------------------------------------------
def _reject_constant(name):
    raise SceneFormatError(f"{name} is not allowed in a scene file")


def loads(text: str, base_dir: Path | None = None, origin: str = "scene") -> Scene:
    try:
        data = json.loads(text, parse_constant=_reject_constant)
    except SceneFormatError as exc:
        raise SceneFormatError(f"{origin}: {exc}") from None
    except json.JSONDecodeError as exc:
        raise SceneFormatError(f"{origin}: not valid JSON ({exc.msg} at line {exc.lineno}, "
                               f"column {exc.colno})") from None
    return scene_from_dict(data, base_dir, origin)


def load_scene(path) -> Scene:
    path = Path(path)
    try:
        raw = path.read_bytes()
    except OSError as exc:
        raise SceneFormatError(f"{path}: cannot read the file ({exc.strerror})") from None
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError:
        raise SceneFormatError(f"{path}: not a text file (not UTF-8)") from None
    return loads(text, path.parent, str(path))


def _matrix(value, where):
    a = np.asarray(value, dtype=np.float64) if isinstance(value, list) else None
    if a is None or a.size != 16:
        raise SceneFormatError(f"{where}: expected 16 numbers (row-major 4x4)")
    return a.reshape(4, 4)


def _set_fields(node: Node, d: dict, where: str, skip=()) -> None:
    known = fields_of(type(node))
    for k, v in d.items():
        if k in _COMMON or k in skip:
            continue
        if k not in known:
            raise SceneFormatError(f"{where}: unknown field {k!r} for a {node.kind} node")
        try:
            setattr(node, k, v)
        except ValueError as exc:
            raise SceneFormatError(f"{where}: {exc}") from None


def _mesh_from(d, where: str, base_dir: Path | None):
    from ..geometry import MeshData

    if not isinstance(d, dict):
        raise SceneFormatError(f"{where}: 'mesh' must be an object")
    if "file" in d:
        from ..geometry.load import load_mesh

        f = Path(d["file"]) if isinstance(d["file"], str) else None
        if f is None:
            raise SceneFormatError(f"{where}: mesh 'file' must be a path")
        if not f.is_absolute() and base_dir is not None:
            f = base_dir / f
        try:
            return load_mesh(f), str(f)
        except ValueError as exc:
            raise SceneFormatError(f"{where}: {exc}") from None
    try:
        args = {k: d[k] for k in ("positions", "indices")}
    except KeyError as exc:
        raise SceneFormatError(f"{where}: inline mesh needs {exc.args[0]!r}") from None
    extra = set(d) - {"positions", "indices", "normals", "uvs", "colors", "edges", "mode"}
    if extra:
        raise SceneFormatError(f"{where}: unknown mesh key(s) {', '.join(sorted(extra))}")
    try:
        return MeshData(**args, **{k: d[k] for k in ("normals", "uvs", "colors", "edges", "mode")
                                   if k in d}), None
    except (ValueError, TypeError) as exc:
        raise SceneFormatError(f"{where}: {exc}") from None


def _make_node(d: dict, where: str, base_dir: Path | None) -> Node:
    kind = d.get("kind")
    if kind not in KINDS:
        raise SceneFormatError(f"{where}: unknown node kind {kind!r} (known: {', '.join(KINDS)})")
    nid = d.get("id")
    if not isinstance(nid, str) or not nid:
        raise SceneFormatError(f"{where}: 'id' must be a non-empty string")
    name = d.get("name", kind.capitalize())
    try:
        if kind == "geometry":
            mat = d.get("material")
            if "primitive" in d:
                if not isinstance(d.get("params", {}), dict):
                    raise SceneFormatError(f"{where}: 'params' must be an object")
                node = Geometry(d["primitive"], name, id=nid, params=d.get("params", {}))
            elif "mesh" in d:
                mesh, src = _mesh_from(d["mesh"], where, base_dir)
                node = Geometry(mesh=mesh, name=name, id=nid, source=src)
            else:
                raise SceneFormatError(f"{where}: a geometry node needs 'primitive' or 'mesh'")
            if mat is not None:
                if not isinstance(mat, dict):
                    raise SceneFormatError(f"{where}: 'material' must be an object or null")
                m = Material(f"{name} material")
                _set_fields(m, mat, f"{where} material")
                node.material = m
            _set_fields(node, d, where, skip=("primitive", "params", "mesh", "material"))
        elif kind == "transform":
            node = Transform(name=name, id=nid)
            if d.get("mode") == "matrix":
                node.matrix = _matrix(d.get("matrix"), f"{where} matrix")
                _set_fields(node, d, where, skip=("mode", "matrix"))
            else:
                _set_fields(node, d, where)
        elif kind == "camera":
            node = Camera(name, id=nid)
            _set_fields(node, d, where, skip=("pose",))
            if d.get("placement") == "matrix":
                node.pose = _matrix(d.get("pose"), f"{where} pose")
        else:
            node = KINDS[kind](name, id=nid)
            _set_fields(node, d, where)
        if "visible" in d:
            node.visible = d["visible"]
        if "name" in d:
            node.name = d["name"]
    except SceneFormatError:
        raise
    except ValueError as exc:
        raise SceneFormatError(f"{where}: {exc}") from None
    return node


def scene_from_dict(data, base_dir: Path | None = None, origin: str = "scene") -> Scene:
    def err(msg):
        return SceneFormatError(f"{origin}: {msg}")

    if not isinstance(data, dict):
        raise err("the top level must be a JSON object")
    if data.get("format") != FORMAT:
        raise err(f"not a Frustum scene ('format' is {data.get('format')!r}, expected {FORMAT!r})")
    ver = data.get("version")
    if not isinstance(ver, int) or isinstance(ver, bool) or ver < 1:
        raise err(f"'version' must be a positive whole number, got {ver!r}")
    if ver > VERSION:
        raise err(f"made by a newer Frustum (format version {ver}; this one reads up to {VERSION})")
    nodes = data.get("nodes")
    if not isinstance(nodes, list) or not nodes:
        raise err("'nodes' must be a non-empty list")
    by_id: dict[str, Node] = {}
    specs = []
    for i, d in enumerate(nodes):
        where = f"nodes[{i}]"
        if not isinstance(d, dict):
            raise err(f"{where}: each node must be an object")
        if isinstance(d.get("name"), str):
            where += f" ({d['name']})"
        try:
            node = _make_node(d, where, base_dir)
        except SceneFormatError as exc:
            raise err(str(exc)) from None
        if node.id in by_id:
            raise err(f"{where}: duplicate id {node.id!r}")
        by_id[node.id] = node
        specs.append((where, node, d.get("children", [])))
    for where, node, kids in specs:
        if not isinstance(kids, list):
            raise err(f"{where}: 'children' must be a list of ids")
        for k in kids:
            if k not in by_id:
                raise err(f"{where}: child id {k!r} is not a node in this file")
            try:
                node.add_child(by_id[k])
            except ValueError as exc:
                raise err(f"{where}: {exc}") from None
    root = by_id.get(data.get("root"))
    if root is None:
        raise err(f"'root' {data.get('root')!r} is not a node in this file")
    settings = data.get("settings", {})
    if not isinstance(settings, dict):
        raise err("'settings' must be an object")
    st = RenderState.defaults()
    for k, v in settings.items():
        if k not in STATE_FIELDS:
            raise err(f"settings: unknown setting {k!r}")
        try:
            setattr(st, k, _tuple(v))
        except ValueError as exc:
            raise err(f"settings: {exc}") from None
    scene = Scene(root, st)
    cam = data.get("active_camera")
    if cam is not None:
        node = by_id.get(cam)
        if not isinstance(node, Camera) or node not in scene:
            raise err(f"'active_camera' {cam!r} is not a camera in the scene")
        scene.active_camera = node
    return scene


def _tuple(v):
    return tuple(v) if isinstance(v, list) else v


