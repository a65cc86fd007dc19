"""A model of editing for the undo soaks: ``apply`` does one random editor operation on a
``Document`` (valid or invalid values), ``run_sequence`` applies many and checks, after every
step, that the scene saves and loads equal and that a refused edit left the scene and the undo
stack as they were; at the end, that undo-all gives the start and redo-all the end."""

from __future__ import annotations

from app.document import Document
from renderer.scene import Camera, Geometry, Group, Light, Material, RenderState, Transform, dumps, loads

__all__ = ["OPS", "apply", "run_sequence"]

OPS = ["add", "delete", "remove_paths", "move", "move_keep", "instance", "unique", "duplicate",
       "material", "light", "camera", "transform", "matrix", "params", "settings", "active",
       "undo", "undo", "redo"]

_NUMBERS = [0.0, 0.5, 1.0, 2.0, -1.0, 1e9, -0.0, 64.0, 129.0, float("nan"), float("inf"), 10 ** 30, True,
            "1", None, [1, 2], 2 ** 64]
_COLOURS = [(0.1, 0.2, 0.3, 1.0), (1, 1, 1), (0.5,) * 4, (float("nan"),) * 4, (1, 2), "red", None,
            (1e308, 0, 0, 1), [0.2, 0.4, 0.6, 0.8]]
_VECS = [(0, 0, 0), (1, 2, 3), (0, 1, 0), (0, 0, -1), (float("inf"), 0, 0), (1, 2), "x", (1e308,) * 3]
_PARAMS = {"radius": _NUMBERS, "slices": [3, 8, 16, 2, 4096, 5000, 2.5, float("inf"), -1, "8"],
           "stacks": [1, 2, 8, 0, 4096, float("nan")], "size": _NUMBERS, "step": [0.5, 10, 80, 0.1, 90],
           "divisions": [1, 10, 2000, 0, 10 ** 9], "sides": [3, 8, 1], "rings": [3, 12, 10 ** 12],
           "inner": _NUMBERS, "outer": _NUMBERS, "height": _NUMBERS, "bogus": [1]}


def _pick(seq, i):
    return seq[i % len(seq)]


def _path(node) -> list[str]:
    """One path of ids from the root to ``node`` (following first parents)."""
    out = [node.id]
    while node.parents:
        node = node.parents[0]
        out.append(node.id)
    return out[::-1]


def _new_node(i):
    return _pick([lambda: Geometry(_pick(["cube", "sphere", "torus", "plane", "cone"], i // 7)),
                  lambda: Transform(translation=(i % 5, 1, 0), rotation=(0, i % 90, 0)),
                  lambda: Camera(eye=(0, 1, 4 + i % 3)),
                  lambda: Light(position=(1, 1, 1, i % 2)),
                  lambda: Material(diffuse=(0.2, 0.4, i % 2, 1)),
                  lambda: RenderState(polygon_mode="line"),
                  lambda: Group("G")], i)()


def apply(doc: Document, op: str, i: int, j: int, k: int) -> None:
    """Do one operation; a ``ValueError`` (a refused edit) is the caller's to check."""
    nodes = doc.scene.nodes
    node, other = _pick(nodes, i), _pick(nodes, j)
    parents = node.parents
    kinds = {t: [n for n in nodes if isinstance(n, t)] for t in (Geometry, Light, Camera, Transform)}
    if op == "add":
        doc.add_node(node, _new_node(k), None if k % 3 else 0)
    elif op == "delete" and parents:
        doc.remove_node(_pick(parents, k), node)
    elif op == "remove_paths" and parents:
        paths = [_path(node)] + ([_path(other)] if k % 2 and other.parents else [])
        doc.remove_paths(paths)
    elif op in ("move", "move_keep") and parents:
        doc.move_node(node, _pick(parents, k), other, None if k % 4 else 0, keep_world=op == "move_keep",
                      path=_path(node) if k % 2 else None)
    elif op == "instance":
        doc.instance_node(node, other)
    elif op == "unique" and parents:
        doc.make_unique(_pick(parents, k), node)
    elif op == "duplicate" and parents:
        doc.duplicate(parents[0], node)
    elif op == "material" and k % 4 == 0 and kinds[Geometry]:
        doc.set_own_material(_pick(kinds[Geometry], j), k % 8 == 0)
    elif op == "material":
        mats = [g.material for g in kinds[Geometry] if g.material is not None]
        mats += [n for n in nodes if isinstance(n, Material)]
        if mats:
            m = _pick(mats, j)
            field = _pick(["diffuse", "ambient", "specular", "emission", "shininess"], k)
            value = _pick(_NUMBERS, k // 5) if field == "shininess" else _pick(_COLOURS, k // 5)
            owner = next((g for g in kinds[Geometry] if g.material is m), m)
            if owner is m:
                doc.set_fields(m, {field: value})
            else:  # a geometry's own material: edited through its geometry, as the panel does
                doc.edit(owner, lambda g: g.material.set_fields(**{field: value}), "Edit material")
    elif op == "light" and kinds[Light]:
        light = _pick(kinds[Light], j)
        field = _pick(["position", "diffuse", "constant_attenuation", "linear_attenuation", "spot_cutoff",
                       "spot_exponent", "spot_direction", "enabled"], k)
        value = {"position": _pick([(0, 1, 0, 1), (1, 1, 1, 0), (0, 0, 0, 1), (1, 2, 3), "x"], k // 8),
                 "diffuse": _pick(_COLOURS, k // 8), "spot_direction": _pick(_VECS, k // 8),
                 "spot_cutoff": _pick([180.0, 30.0, 90.0, 91.0, -1.0, float("nan")], k // 8),
                 "enabled": _pick([True, False, 1, None], k // 8)}.get(field, _pick(_NUMBERS, k // 8))
        if k % 5 == 0:
            doc.edit(light, lambda n: n.set_kind(_pick(["ambient", "point", "spot", "directional", "x"],
                                                       k // 5)), "Light kind")
        else:
            doc.set_fields(light, {field: value})
    elif op == "camera" and kinds[Camera]:
        cam = _pick(kinds[Camera], j)
        field = _pick(["eye", "center", "up", "near", "far", "fovy", "projection", "aspect", "left"], k)
        value = {"eye": _pick(_VECS, k // 9), "center": _pick(_VECS, k // 9), "up": _pick(_VECS, k // 9),
                 "projection": _pick(["perspective", "orthographic", "frustum", "fisheye"], k // 9),
                 "aspect": _pick([None, 1.5, 0.0, -1.0, float("inf")], k // 9)}.get(
                     field, _pick(_NUMBERS, k // 9))
        doc.set_fields(cam, {field: value})
    elif op == "transform" and kinds[Transform]:
        t = _pick(kinds[Transform], j)
        field = _pick(["translation", "rotation", "scale", "shear", "order"], k)
        value = _pick(["SRT", "TRHS", "T", "XX", ""], k // 5) if field == "order" else _pick(_VECS, k // 5)
        if field == "scale" and k % 3 == 0:
            value = (0, 1, 1)  # singular
        doc.set_components(t, {field: value})
    elif op == "matrix" and kinds[Transform]:
        t = _pick(kinds[Transform], j)
        m = [[1, 0, 0, k % 3], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]
        if k % 4 == 0:
            m[0][0] = 0.0  # singular
        elif k % 4 == 1:
            m[1][1] = float("nan")
        doc.set_matrix(t, m)
    elif op == "params":
        prims = [g for g in kinds[Geometry] if g.primitive is not None]
        if prims:
            g = _pick(prims, j)
            key = _pick(sorted(_PARAMS), k)
            doc.set_params(g, {key: _pick(_PARAMS[key], k // 11)})
    elif op == "settings":
        key = _pick(["clear_color", "lighting", "shading", "fog_mode", "fog_density", "point_size",
                     "global_ambient", "polygon_mode", "bogus"], k)
        value = {"clear_color": _pick(_COLOURS, k // 9), "global_ambient": _pick(_COLOURS, k // 9),
                 "lighting": _pick([True, False, None, 0], k // 9),
                 "shading": _pick(["flat", "phong", "gouraud", "toon"], k // 9),
                 "fog_mode": _pick(["off", "exp", "linear", 3], k // 9),
                 "polygon_mode": _pick(["line", "fill", "point", ""], k // 9)}.get(
                     key, _pick(_NUMBERS, k // 9))
        doc.set_settings({key: value}, merge="drag" if k % 7 == 0 else None)
    elif op == "active":
        cams = [c for c in kinds[Camera] if c in doc.scene]
        doc.set_active_camera(_pick(cams, j) if cams and k % 3 else None)
    elif op == "undo":
        doc.undo_stack.undo()
    elif op == "redo":
        doc.undo_stack.redo()


def run_sequence(doc: Document, ops) -> dict:
    """Apply ``ops``; check after each step; return counts (steps, refused, pushed)."""
    counts = {"steps": 0, "refused": 0, "pushed": 0}
    start = dumps(doc.scene)
    cam0 = doc.scene.active_camera
    for op, i, j, k in ops:
        before = dumps(doc.scene)
        index, count = doc.undo_stack.index(), doc.undo_stack.count()
        try:
            apply(doc, op, i, j, k)
        except ValueError as exc:
            counts["refused"] += 1
            assert "\n" not in str(exc), str(exc)
            assert doc.undo_stack.index() == index and doc.undo_stack.count() == count, (op, str(exc))
            assert dumps(doc.scene) == before, f"{op} was refused ({exc}) but changed the scene"
        counts["steps"] += 1
        counts["pushed"] += doc.undo_stack.index() != index and op not in ("undo", "redo")
        text = dumps(doc.scene)
        assert dumps(loads(text)) == text, f"after {op} the scene does not save and load equal"
    while doc.undo_stack.canRedo():
        doc.undo_stack.redo()
    end, end_cam = dumps(doc.scene), doc.scene.active_camera
    while doc.undo_stack.canUndo():
        doc.undo_stack.undo()
    assert dumps(doc.scene) == start and doc.scene.active_camera is cam0
    while doc.undo_stack.canRedo():
        doc.undo_stack.redo()
    assert dumps(doc.scene) == end and doc.scene.active_camera is end_cam
    return counts
