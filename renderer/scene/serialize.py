"""The Frustum scene file: versioned JSON, loaded strictly (no eval, no pickle).

Format (``"format": "frustum-scene"``, ``"version": 2``)::

    {
      "format": "frustum-scene", "version": 2,
      "settings": {"clear_color": [0, 0, 0, 1], "shading": "gouraud", ...},
      "root": "<id>", "active_camera": "<id>" | null,
      "nodes": [
        {"id": "...", "kind": "group", "name": "Root", "visible": true, "children": ["..."]},
        {"id": "...", "kind": "transform", "mode": "components", "translation": [2, 0, 0], ...},
        {"id": "...", "kind": "transform", "mode": "matrix", "matrix": [16 numbers, row-major]},
        {"id": "...", "kind": "geometry", "primitive": "sphere", "params": {"radius": 1},
         "color": [1, 1, 1, 1], "material": {"diffuse": [...], ...} | null,
         "texture": {"image": "brick.png", "min_filter": "linear", ...}},
        {"id": "...", "kind": "texture", "image": "builtin:checkerboard", "embed": false, ...},
        {"id": "...", "kind": "texture", "image": "photo.jpg", "embed": true, "data": "<base64>"},
        {"id": "...", "kind": "geometry", "mesh": {"file": "bunny.ply"}},
        {"id": "...", "kind": "csg", "operation": "difference", "color": [1, 1, 1, 1],
         "material": {...} | null, "children": ["<first operand>", "<cut from it>", ...]},
        {"id": "...", "kind": "geometry", "mesh": {"positions": [[x, y, z], ...],
                                                    "indices": [[i, j, k], ...]}},
        {"id": "...", "kind": "spin", "axis": [1, 1, 0], "rate": 60, "phase": 30},
        {"id": "...", "kind": "keyframes", "loop": "clamp",
         "keys": [[0, [tx, ty, tz], [rx, ry, rz], [sx, sy, sz], "linear"], ...]},
        {"id": "...", "kind": "shape", "draw_mode": "quad_strip", "vertices": [[x, y, z, r, g,
         b, a, nx, ny, nz, u, v], ...], "point_size": null, "polygon_back": "line", ...},
        ...
      ]
    }

Nodes are listed once each and refer to their children by id, so a shared node (the DAG)
round-trips as one node with several parents.  Matrices are written row-major, in the same
``M[row][col]`` order as ``renderer.math``.  Mesh and image files are resolved relative to the
scene file.  Every problem is a ``SceneFormatError`` (a ``ValueError``) whose message names the
file, the node and the field.

Version 2 added textures (``texture`` nodes and a geometry's own ``"texture"``; see
``texfile``); a version-1 file is a version-2 file without them and loads unchanged.  A ``csg``
node (``scene.csg``: union, intersection or difference of its children) keeps its operation and
look; its result is not saved but evaluated again on load.  An optional top-level
``"course_events"`` (``[[event, what it does], ...]``) is Example 1g's event table, which the
viewport shows and whose keys it follows.  A ``shape`` node (``scene.shape``:
a ``glBegin(mode)`` block) keeps its draw mode and vertices; its mesh is made on load.  A texture
whose image is missing or corrupt does not refuse the file: it loads with the placeholder image
and ``load_scene(..., warnings=[])`` collects one line per broken texture.

Animation nodes (``spin``, ``keyframes``: see ``animation``) keep their fields; their matrix is
a function of the clock's time, which is not saved (a file opens at time 0).
"""

from __future__ import annotations

import gc
import json
import os
from contextlib import contextmanager
from pathlib import Path

import numpy as np

from .animation import Keyframes, Spin
from .csg import CSG
from .fields import fields_of, quote
from .fileio import FileWriteError, atomic_write_text, read_bytes_bounded
from .geometry import Geometry
from .limits import MAX_NODES, MAX_SCENE_FILE_BYTES
from .linking import is_id as _is_id
from .linking import link as _link
from .node import Group, Node, Switch, new_id
from .pool import POOL
from .redisplay import Redisplay
from .scene import Scene
from .shape import Shape
from .state import STATE_FIELDS, Light, Material, RenderState
from .texfile import (
    attach_embedded,
    check_embedded_sizes,
    check_images,
    kept_warnings,
    texture_dict,
    texture_values,
)
from .texture import Texture
from .transform import Camera, Transform

__all__ = ["FORMAT", "VERSION", "SceneFormatError", "scene_to_dict", "scene_from_dict",
           "save_scene", "load_scene", "dumps", "loads", "atomic_write_text", "FileWriteError"]

FORMAT = "frustum-scene"
VERSION = 2
KINDS = {c.kind: c for c in (Group, Switch, Transform, Geometry, Material, Light, Camera, RenderState,
                             Texture)}
KINDS[CSG.file_kind] = CSG  # (a CSG node is drawn as a geometry; its file says "csg": see csg)
KINDS[Redisplay.kind] = Redisplay  # the course's theta += 1 per redisplay (see redisplay)
KINDS.update({c.kind: c for c in (Spin, Keyframes)})  # animation: fields only, posed at time 0
KINDS[Shape.file_kind] = Shape  # (a glBegin(mode) vertex list, drawn as a geometry: see shape)


class SceneFormatError(ValueError):
    """A scene file that cannot be loaded; the message says where and why."""


# writing ---------------------------------------------------------------------------------------
def _jsonable(v):
    if isinstance(v, tuple):
        return list(v)
    return v


def _field_values(node: Node, skip=()) -> dict:
    own = node.__dict__  # (the stored values, read without a descriptor call per field)
    out = {}
    for k, f in fields_of(type(node)).items():
        if k in ("name", "visible") or k in skip:
            continue
        v = own.get(f.attr, f.default)
        out[k] = list(v) if type(v) is tuple else v
    return out


def _normals_settings(node) -> dict:
    """A geometry's normals fields (renderer.geometry.normals) where they are not the defaults."""
    return {k: _jsonable(getattr(node, k)) for k in ("normals", "crease_angle", "flip_normals")
            if getattr(node, k) != fields_of(Geometry)[k].default}


def _node_dict(node: Node, base_dir: Path | None, kept: list | None = None, side=None) -> dict:
    own = node.__dict__
    d = {"id": node._id, "kind": node.kind, "name": own.get("_f_name", "Node"),
         "visible": own.get("_f_visible", True)}
    if isinstance(node, Transform):
        if own.get("_f_mode") == "matrix":
            d.update(mode="matrix", matrix=node.matrix.reshape(-1).tolist())
        else:
            d.update(_field_values(node))
    elif isinstance(node, Camera):
        d.update(_field_values(node))
        if node.placement == "matrix":
            d["pose"] = node.pose.reshape(-1).tolist()
    elif isinstance(node, CSG | Shape):  # fields and the look; the mesh is made on load
        d["kind"] = node.file_kind
        d.update(_field_values(node))
        d["material"] = _field_values(node.material) if node.material is not None else None
        if node.texture is not None:
            d["texture"] = texture_dict(node.texture, base_dir, kept=kept, side=side)
    elif isinstance(node, Geometry):
        d["color"] = list(node.color)
        d.update(_normals_settings(node))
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
            m = node.base_mesh  # (the normals settings are fields, applied on load)
            mesh = {"mode": m.mode, "positions": m.positions.tolist(), "indices": m.indices.tolist()}
            for k in ("normals", "uvs", "colors", "edges", "tangents"):
                if getattr(m, k, None) is not None:
                    mesh[k] = getattr(m, k).tolist()
            d["mesh"] = mesh
        d["material"] = _field_values(node.material) if node.material is not None else None
        if node.texture is not None:
            d["texture"] = texture_dict(node.texture, base_dir, kept=kept, side=side)
    elif isinstance(node, Texture):
        d.update(texture_dict(node, base_dir, with_name=False, kept=kept, side=side))
    elif isinstance(node, RenderState):
        d.update(node.overrides())
        d = {k: _jsonable(v) for k, v in d.items()}
    else:
        d.update(_field_values(node))
    d["children"] = [c._id for c in node._children]
    return d


def scene_to_dict(scene: Scene, base_dir: Path | None = None, *, kept: list | None = None,
                  side=None) -> dict:
    """The scene as the file's dict; ``kept``, if given, gets each texture whose image bytes are
    written only because its image file is gone (see ``texfile``).  ``side`` is the autosave's
    hook for image bytes kept in files of their own (see ``texfile.texture_dict``)."""
    return {
        "format": FORMAT,
        "version": VERSION,
        "settings": {k: _jsonable(v) for k, v in scene.settings.overrides().items()},
        "root": scene.root.id,
        "active_camera": scene.active_camera.id if scene.active_camera else None,
        "nodes": [_node_dict(n, base_dir, kept, side) for n in scene.root.walk()],
    } | _events_dict(scene)


def _events_dict(scene) -> dict:
    """Example 1g's event table (``course_events``: (event, what it does) pairs), if any."""
    ev = getattr(scene, "course_events", None)
    return {"course_events": [list(p) for p in ev]} if ev else {}


def _events(value, err) -> tuple:
    if (not isinstance(value, list) or len(value) > 64
            or not all(isinstance(p, list) and len(p) == 2 and all(isinstance(x, str) and len(x) <= 200
                                                                    for x in p) for p in value)):
        raise err("'course_events' must be a list of at most 64 [event, what it does] pairs of "
                  "strings of at most 200 characters")
    return tuple(tuple(p) for p in value)


def dumps(scene: Scene, base_dir: Path | None = None, *, kept: list | None = None) -> str:
    """The scene file's text (see ``dict_to_text``); ``kept`` as for ``scene_to_dict``."""
    return dict_to_text(scene_to_dict(scene, base_dir, kept=kept))


def dict_to_text(d: dict) -> str:
    """A scene dict as text with one node per line: readable and diffable, and written by
    the json module's C encoder (an indented dump goes through its pure-Python one, 10x
    slower on a 100,000-node scene)."""
    head = {k: v for k, v in d.items() if k != "nodes"}
    # every node object starts with its "id" (and a quote inside a string is escaped), so the
    # boundaries between nodes are exactly the '}, {"id": ' of one encoding of the whole list
    lines = json.dumps(d["nodes"], allow_nan=False)[1:-1].replace('}, {"id": ', '},\n{"id": ')
    return f'{json.dumps(head, allow_nan=False)[:-1]},\n"nodes": [\n{lines}\n]}}\n'


def save_scene(scene: Scene, path, *, warnings: list | None = None) -> None:
    """Write atomically (see ``fileio.atomic_write_text``): an existing file is replaced only
    whole, keeps its permissions, and a symlink is written through.  Mesh files are referred to
    relative to the folder of the file written.  Failures are a ``FileWriteError`` (a
    ``ValueError``) with one line naming the file and the reason.

    What is saved can be loaded: an embedded image over ``MAX_EMBEDDED_IMAGE_BYTES`` or a file
    over ``MAX_SCENE_FILE_BYTES`` is refused before anything is written (an existing file is
    left as it was).  ``warnings``, if given, gets one line for each texture whose image bytes
    are kept in the file although ``embed`` is off, because its image file is gone."""
    path = Path(path)
    folder = Path(os.path.abspath(os.path.realpath(path) if path.is_symlink() else path)).parent
    try:
        check_embedded_sizes(scene.root.walk())
    except ValueError as exc:
        raise FileWriteError(f"cannot save {path}: {exc}") from None
    kept: list = []
    text = dumps(scene, folder, kept=kept)
    size = len(text.encode("utf-8")) if len(text) * 4 > MAX_SCENE_FILE_BYTES else len(text)
    if size > MAX_SCENE_FILE_BYTES:
        raise FileWriteError(f"cannot save {path}: the scene file would be {size / 2**20:,.1f} MB, "
                             f"larger than the {MAX_SCENE_FILE_BYTES / 2**20:,.0f} MB a scene file "
                             "may be (embedded images count 4/3 of their size)")
    atomic_write_text(path, text)
    if warnings is not None:
        warnings.extend(kept_warnings(path.name, kept))


# reading ---------------------------------------------------------------------------------------
def _reject_constant(name):
    raise SceneFormatError(f"{name} is not allowed in a scene file")


def _parse_int(text: str) -> int | float:
    """Whole numbers beyond int64 become floats (``inf`` past double precision) instead of
    failing inside the JSON parser: every field's own check then refuses them, naming the node
    and the field (and Python's 4300-digit limit on ``int()`` never comes into play)."""
    if len(text) > 18:
        return float(text)
    return int(text)


@contextmanager
def _collector_paused():
    """A big file makes a million small objects at once, and the cycle collector would scan
    them again and again while they are made (a quarter of the load time); none of them is
    garbage yet, so pause it for the load."""
    was_on = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if was_on:
            gc.enable()


def loads(text: str, base_dir: Path | None = None, origin: str = "scene", *,
          warnings: list | None = None, prepare=None) -> Scene:
    """A ``Scene`` from scene-file text; ``base_dir`` resolves relative mesh and image files.
    ``warnings``, if given, gets one line for each texture whose image cannot be used (the
    scene still loads; those textures show the placeholder).  ``prepare``, if given, is called
    with the parsed JSON before it is read (the autosave's reader puts the bytes of its side
    image files in; a ``ValueError`` from it refuses the file)."""
    with _collector_paused():
        return _loads(text, base_dir, origin, warnings, prepare)


def _loads(text: str, base_dir: Path | None, origin: str, warnings: list | None,
           prepare=None) -> Scene:
    try:
        data = json.loads(text, parse_constant=_reject_constant, parse_int=_parse_int)
    except SceneFormatError as exc:
        raise SceneFormatError(f"{origin}: {exc}") from None
    except json.JSONDecodeError as exc:
        raise SceneFormatError(f"{origin}: not valid JSON ({exc.msg} at line {exc.lineno}, "
                               f"column {exc.colno})") from None
    except RecursionError:
        raise SceneFormatError(f"{origin}: the JSON is nested too deeply") from None
    if prepare is not None:
        try:
            prepare(data)
        except ValueError as exc:
            raise SceneFormatError(f"{origin}: {exc}") from None
    return scene_from_dict(data, base_dir, origin, warnings=warnings)


def load_scene(path, *, warnings: list | None = None) -> Scene:
    """Load a scene file: strict, bounded (see ``limits``), never half-applied.  Mesh and image
    files are resolved relative to the scene file and kept as absolute paths.  A texture whose
    image is missing or corrupt loads with the placeholder image; ``warnings``, if given, gets
    one line (naming the file, the node and the image) for each."""
    path = Path(path)
    try:
        raw = read_bytes_bounded(path, MAX_SCENE_FILE_BYTES, "scene file")
    except ValueError as exc:
        raise SceneFormatError(str(exc)) from None
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError:
        raise SceneFormatError(f"{path}: not a text file (not UTF-8)") from None
    return loads(text, Path(os.path.abspath(path)).parent, str(path), warnings=warnings)


def _matrix(value, where):
    if not isinstance(value, list) or len(value) != 16:
        raise SceneFormatError(f"{where}: expected 16 numbers (row-major 4x4)")
    try:
        return np.asarray(value, dtype=np.float64).reshape(4, 4)
    except (TypeError, ValueError, OverflowError):
        raise SceneFormatError(f"{where}: expected 16 numbers (row-major 4x4)") from None


_SKIP = frozenset(("id", "kind", "children"))
_SKIP_MATRIX = _SKIP | {"mode", "matrix"}
_SKIP_POSE = _SKIP | {"pose"}
_SKIP_GEOMETRY = _SKIP | {"primitive", "params", "mesh", "material", "texture"}
_SKIP_TEXTURE = _SKIP | {"data"}


def _file_fields(cls, d: dict, where: str, skip=()) -> dict:
    """The fields of node class ``cls`` given in ``d`` (lists as tuples), unknown ones refused."""
    known = fields_of(cls)
    out = {"name": cls.kind.capitalize()}
    for k, v in d.items():
        if k in ("id", "kind", "children") or k in skip:
            continue
        if k not in known:
            raise SceneFormatError(f"{where}: unknown field {quote(k)} for a {cls.kind} node")
        out[k] = _tuple(v)
    return out


def _mesh_from(d, where: str, base_dir: Path | None):
    from ..geometry import MeshData

    if not isinstance(d, dict):
        raise SceneFormatError(f"{where}: 'mesh' must be an object")
    if "file" in d:
        from ..geometry.load import load_mesh

        if set(d) != {"file"}:
            raise SceneFormatError(f"{where}: a mesh file reference has only the key 'file'")
        if not isinstance(d["file"], str) or not d["file"] or "\0" in d["file"]:
            raise SceneFormatError(f"{where}: mesh 'file' must be a path, got {quote(d['file'])}")
        f = Path(d["file"])
        if not f.is_absolute() and base_dir is not None:
            f = base_dir / f
        f = Path(os.path.abspath(f))
        try:
            return load_mesh(f), str(f)
        except ValueError as exc:
            raise SceneFormatError(f"{where}: {exc}") from None
        except OSError as exc:
            from .fileio import describe_os_error

            raise SceneFormatError(f"{where}: cannot read mesh {quote(str(f))}: "
                                   f"{describe_os_error(exc)}") from None
    try:
        args = {k: d[k] for k in ("positions", "indices")}
    except KeyError as exc:
        raise SceneFormatError(f"{where}: inline mesh needs {exc.args[0]!r}") from None
    extra = set(d) - {"positions", "indices", "normals", "uvs", "colors", "edges", "mode", "tangents"}
    if extra:
        raise SceneFormatError(f"{where}: unknown mesh key(s) {quote(', '.join(sorted(extra)))}")
    try:
        return MeshData(**args, **{k: d[k] for k in ("normals", "uvs", "colors", "edges", "mode",
                                                     "tangents") if k in d}), None
    except (ValueError, TypeError, OverflowError) as exc:
        raise SceneFormatError(f"{where}: mesh: {str(exc)[:200]}") from None


def _make_node(d: dict, where: str, base_dir: Path | None, textures: list | None = None) -> Node:
    """One node from its file entry.  A node's fields are validated together, as one set (so
    a camera's eye and centre, or a light's attenuation factors, may come in any order).
    Textures made (a node, or a geometry's own) are appended to ``textures`` (if given) as
    ``(where, texture)``, for their images to be read once the whole file is accepted."""
    if textures is None:  # (``copy.clone`` makes one node at a time)
        textures = []
    kind = d.get("kind")
    if not isinstance(kind, str) or kind not in KINDS:
        raise SceneFormatError(f"{where}: unknown node kind {quote(kind)} (known: {', '.join(KINDS)})")
    nid = d.get("id")
    if not isinstance(nid, str) or not nid:
        raise SceneFormatError(f"{where}: 'id' must be a non-empty string, got {quote(nid)}")
    cls = KINDS[kind]
    try:
        if kind in ("geometry", CSG.file_kind, Shape.file_kind):
            mat = d.get("material")
            if kind in (CSG.file_kind, Shape.file_kind):
                node = KINDS[kind].from_values(nid, d, _SKIP_GEOMETRY)
            elif "primitive" in d:
                prim, params = d["primitive"], d.get("params", {})
                if not isinstance(prim, str):
                    raise SceneFormatError(f"{where}: 'primitive' must be a name, got {quote(prim)}")
                if not isinstance(params, dict):
                    raise SceneFormatError(f"{where}: 'params' must be an object")
                node = Geometry.from_values(nid, d, _SKIP_GEOMETRY, primitive=prim, params=params)
            elif "mesh" in d:
                mesh, src = _mesh_from(d["mesh"], where, base_dir)
                node = Geometry.from_values(nid, d, _SKIP_GEOMETRY, mesh=mesh, source=src)
            else:
                raise SceneFormatError(f"{where}: a geometry node needs 'primitive' or 'mesh'")
            if mat is not None:
                if not isinstance(mat, dict):
                    raise SceneFormatError(f"{where}: 'material' must be an object or null")
                values = _file_fields(Material, mat, f"{where} material")
                if "name" not in mat:
                    values["name"] = f"{node.name} material"
                node.material = Material.from_values(new_id(), values)
            tex = d.get("texture")
            if tex is not None:
                if not isinstance(tex, dict):
                    raise SceneFormatError(f"{where}: 'texture' must be an object or null")
                tw = f"{where} texture"
                values = _file_fields(Texture, texture_values(tex, base_dir), tw)
                if "name" not in tex:
                    values["name"] = f"{node.name} texture"
                own = Texture.from_values(new_id(), values)
                _attach(own, tex, tw)
                node.texture = own
                textures.append((f"{where} own texture", own))
        elif kind == "texture":
            node = Texture.from_values(nid, texture_values(d, base_dir), _SKIP_TEXTURE)
            _attach(node, d, where)
            textures.append((f"{where} texture", node))
        elif kind == "transform":
            mode = d.get("mode", "components")
            if mode == "matrix":
                matrix = _matrix(d.get("matrix"), f"{where} matrix")
                node = Transform.from_values(nid, d, _SKIP_MATRIX)
                node.matrix = matrix
            elif mode == "components":
                node = Transform.from_values(nid, d, _SKIP)
            else:
                raise SceneFormatError(f"{where}: 'mode' must be 'components' or 'matrix', got {quote(mode)}")
        elif kind == "camera":
            node = Camera.from_values(nid, d, _SKIP_POSE)
            if node.placement == "matrix":
                node.pose = _matrix(d.get("pose"), f"{where} pose")
        else:
            node = cls.from_values(nid, d, _SKIP)
    except SceneFormatError:
        raise
    except (ValueError, TypeError, OverflowError) as exc:
        raise SceneFormatError(f"{where}: {str(exc)[:300]}") from None
    return node


def _attach(tex: Texture, d: dict, where) -> None:
    """``attach_embedded``, whose message already names ``where`` (not to be prefixed again)."""
    try:
        attach_embedded(tex, d, where)
    except ValueError as exc:
        raise SceneFormatError(str(exc)) from None


class _Where:
    """``nodes[12] (Arm)``: where a node is in the file, formatted only for a message."""

    __slots__ = ("i", "d")

    def __init__(self, i: int, d: dict):
        self.i, self.d = i, d

    def __str__(self) -> str:
        name = self.d.get("name")
        if isinstance(name, str):
            return f"nodes[{self.i}] ({_printable(name[:40])}{'...' if len(name) > 40 else ''})"
        return f"nodes[{self.i}]"

    __format__ = lambda self, spec: format(str(self), spec)  # noqa: E731


def _make_nodes(nodes: list, base_dir, err, textures: list) -> tuple[dict, list]:
    by_id: dict[str, Node] = {}
    specs = []
    for i, d in enumerate(nodes):
        if not isinstance(d, dict):
            raise err(f"nodes[{i}]: each node must be an object")
        where = _Where(i, d)
        nid = d.get("id")
        try:
            if d.get("kind") == "transform" and "mode" not in d and type(nid) is str and nid:
                try:  # the most common node of a big file, without the general dispatch
                    node = Transform.from_values(nid, d, _SKIP)
                except (ValueError, TypeError, OverflowError) as exc:
                    raise SceneFormatError(f"{where}: {str(exc)[:300]}") from None
            else:
                node = _make_node(d, where, base_dir, textures)
        except SceneFormatError as exc:
            raise err(str(exc)) from None
        if node._id in by_id:
            raise err(f"{where}: duplicate id {quote(node.id)}")
        by_id[node._id] = node
        specs.append((where, node, d.get("children", [])))
    return by_id, specs


def scene_from_dict(data, base_dir: Path | None = None, origin: str = "scene", *,
                    warnings: list | None = None) -> Scene:
    """A ``Scene`` from the parsed file; every problem is one ``SceneFormatError``.  Broken
    texture images are not problems of the file: see ``loads``'s ``warnings``."""
    def err(msg):
        return SceneFormatError(f"{origin}: {msg}")

    if not isinstance(data, dict):
        raise err("the top level must be a JSON object")
    if data.get("format") != FORMAT:
        raise err(f"not a Frustum scene ('format' is {quote(data.get('format'))}, expected {FORMAT!r})")
    ver = data.get("version")
    if not isinstance(ver, int) or isinstance(ver, bool) or ver < 1:
        raise err(f"'version' must be a positive whole number, got {quote(ver)}")
    if ver > VERSION:
        raise err(f"made by a newer Frustum (format version {ver}; this one reads up to {VERSION})")
    nodes = data.get("nodes")
    if not isinstance(nodes, list) or not nodes:
        raise err("'nodes' must be a non-empty list")
    if len(nodes) > MAX_NODES:
        raise err(f"{len(nodes):,} nodes: the limit is {MAX_NODES:,}")
    textures: list = []
    with POOL.deferred():
        by_id, specs = _make_nodes(nodes, base_dir, err, textures)
    rid = data.get("root")
    root = by_id.get(rid) if _is_id(rid) else None
    if root is None:
        raise err(f"'root' {quote(rid)} is not a node in this file")
    instances = _link(by_id, specs, root, err)
    settings = data.get("settings", {})
    if not isinstance(settings, dict):
        raise err("'settings' must be an object")
    st = RenderState.defaults()
    unknown = [k for k in settings if k not in STATE_FIELDS]
    if unknown:
        raise err(f"settings: unknown setting {quote(unknown[0])}")
    nulls = [k for k, v in settings.items() if v is None]
    if nulls:  # None means "inherit" in a render state node; the scene's settings have values
        raise err(f"settings: {quote(nulls[0])} is null; a scene setting needs a value "
                  "(leave it out for the default)")
    try:
        st.set_fields(**{k: _tuple(v) for k, v in settings.items()})
    except (ValueError, TypeError, OverflowError) as exc:
        raise err(f"settings: {str(exc)[:300]}") from None
    scene = Scene(root, st, _instances=instances)
    cam = data.get("active_camera")
    if cam is not None:
        node = by_id.get(cam) if _is_id(cam) else None
        if not isinstance(node, Camera) or node not in scene:
            raise err(f"'active_camera' {quote(cam)} is not a camera in the scene")
        scene.active_camera = node
    if "course_events" in data:
        scene.course_events = _events(data["course_events"], err)
    if textures:  # the file is accepted: read the images of the textures that are in the scene
        used = [(w, t) for w, t in textures if (t._owner if t._owner is not None else t) in scene]
        found = check_images(used, origin, base_dir)
        if warnings is not None:
            warnings.extend(found)
    return scene


def _printable(name: str) -> str:
    """``name`` with control characters escaped (``\\n`` stays two characters), so that a node
    named with a line break still gives a one-line message."""
    return name if name.isprintable() else "".join(c if c.isprintable() else repr(c)[1:-1] for c in name)


def _tuple(v):
    return tuple(v) if isinstance(v, list) else v
