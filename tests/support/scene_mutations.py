"""Deterministic mutations of valid scene files, for the fuzz tests (tests/unit) and ``make stress``.

``sources()`` gives the text of every built-in example and of a few rich scenes (every node kind,
textures with every field varied, embedded image bytes, a shared node, a raw-matrix transform, a
camera placed by matrix, an inline mesh, settings).
``mutants(n, seed)`` yields ``n`` ``(name, bytes)`` pairs, each one or more mutations of one of
them: structural ones on the parsed JSON (a key deleted, a value of another type, duplicate or
swapped ids, cycles, deep nesting, unknown keys, unicode/NUL, long strings, huge or negative
primitive sizes, permuted key orders) and textual ones on the bytes (truncation, flipped bytes).
The same ``(n, seed)`` always gives the same files.
"""

from __future__ import annotations

import copy
import json
import random

import numpy as np

from renderer import math as fm
from renderer.examples import EXAMPLES, build_example
from renderer.scene import (
    Camera,
    Geometry,
    Group,
    Light,
    Material,
    RenderState,
    Scene,
    Switch,
    Texture,
    Transform,
    dumps,
)
from renderer.scene.serialize import dict_to_text

__all__ = ["sources", "mutants", "MUTATIONS"]


def _rich_scenes() -> dict[str, Scene]:
    from renderer.geometry import MeshData

    out = {}
    root = Group("Root")
    cam = root.add_child(Camera("Cam", eye=(1, 2, 6), projection="frustum", near=0.5, far=40))
    ortho = root.add_child(Camera("Ortho", projection="orthographic", left=-3, right=3, bottom=-2, top=2))
    ortho.pose = fm.translate(0, 0, 5)
    root.add_child(Light("Spot", position=(0, 3, 0, 1), spot_cutoff=30.0, spot_exponent=4.0))
    root.add_child(Light("Sun", position=(1, 1, 1, 0)))
    state = root.add_child(RenderState(polygon_mode="line", lighting=False))
    sw = state.add_child(Switch("Pick", active=1))
    shared = Geometry("torus", "Ring", params={"inner": 0.2, "outer": 0.8, "sides": 8, "rings": 12})
    shared.get_material().set_fields(diffuse=(0.8, 0.1, 0.1, 1), shininess=64.0)
    for i, prim in enumerate(["sphere", "cone", "cylinder", "plane"]):
        t = sw.add_child(Transform(translation=(i, 0, 0), rotation=(10 * i, 0, 5), scale=(1, 2, 1),
                                   order="SRT", name=f"T{i}"))
        t.add_child(Geometry(prim, f"{prim} {i}", color=(0.2 * i, 0.5, 1, 1)))
        t.add_child(shared)
    mt = root.add_child(Transform(fm.translate(1, 2, 3) @ fm.rotate(40, 0, 1, 0), name="Raw"))
    mt.add_child(Material("Brass", diffuse=(0.7, 0.5, 0.2, 1), shininess=30.0))
    mt.add_child(Geometry(mesh=MeshData(np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], float),
                                        np.array([[0, 1, 2], [0, 2, 3], [0, 3, 1], [1, 3, 2]])),
                          name="Tetra"))
    mt.add_child(shared)
    s = Scene(root)
    s.settings.set_fields(clear_color=(0.1, 0.2, 0.3, 1.0), fog_mode="linear")
    s.active_camera = cam
    out["rich"] = s

    out["textured"] = _textured_scene()

    deep = Group("Root")
    node = deep
    for i in range(30):
        node = node.add_child(Transform(translation=(0.1, 0, 0), name=f"L{i}"))
    node.add_child(Geometry("icosahedron", "Tip"))
    out["deep"] = Scene(deep)
    return out


def _textured_scene() -> Scene:
    """Texture nodes (one shared, every field varied, one embedded) and an own texture."""
    from texture_values import png_bytes, varied_texture

    root = Group("Root")
    shared = root.add_child(varied_texture(11))
    shared.add_child(Geometry("cube", "Boxed"))
    root.add_child(Transform(translation=(2, 0, 0), name="Again")).add_child(shared)
    emb = root.add_child(Texture("Embedded", image="/nonexistent/photo.png", embed=True,
                                 min_filter="linear_mipmap_linear"))
    emb.attach_data(png_bytes(8, 4, 5))
    emb.add_child(Geometry("sphere", "Photo ball"))
    g = root.add_child(Geometry("torus", "Own"))
    g.texture = varied_texture(12)
    return Scene(root)


def _stable_ids(text: str) -> str:
    """The scene text with its random node ids renamed n0, n1, ... (so mutants are reproducible)."""
    doc = json.loads(text)
    ids = {n["id"]: f"n{i}" for i, n in enumerate(doc["nodes"])}
    for n in doc["nodes"]:
        n["id"] = ids[n["id"]]
        n["children"] = [ids[c] for c in n["children"]]
    doc["root"] = ids[doc["root"]]
    if doc["active_camera"] is not None:
        doc["active_camera"] = ids[doc["active_camera"]]
    return dict_to_text(doc)  # the same layout as a saved file


def sources() -> dict[str, str]:
    """name -> scene-file text of every built-in example and the rich scenes."""
    out = {f"ex{k}": dumps(build_example(k)) for k in EXAMPLES}
    out.update({k: dumps(s) for k, s in _rich_scenes().items()})
    return {k: _stable_ids(v) for k, v in out.items()}


# values of other types, and edge cases of the right type
_ODD_VALUES = [[], [1, 2], {}, {"a": 1}, "", "x", 2 ** 64, -(2 ** 63), 10 ** 30, 1e308, -1e308, -0.0,
               0, -1, True, False, None, [None] * 4, ["1", "2", "3", "4"], [1e308] * 16, "\u0000",
               "\U0001F600" * 3, 0.5, [[1, 2], [3]]]
_HUGE_LITERALS = ["NaN", "Infinity", "-Infinity", "1e999", "-1e999", "1" * 400, "1e-400", "-0.0",
                  "123456789012345678901234567890"]
_SIZE_VALUES = [0, -1, -1e9, 1e9, 2 ** 31, 2 ** 62, 1e308, 4096, 4097, 3.5, 0.0001, "16", None, [16]]


def _odd(rng, values):
    """One of ``values``, copied: a shared list put into one document would otherwise be changed
    in place by a later mutation (and so change every later mutant: they were not reproducible)."""
    return copy.deepcopy(rng.choice(values))


def _node(rng, doc):
    return rng.choice(doc["nodes"])


def _path_values(rng, obj, depth=0):
    """A random (container, key) inside ``obj``, preferring fields of nodes."""
    if isinstance(obj, dict) and obj:
        k = rng.choice(list(obj))
        if isinstance(obj[k], dict | list) and obj[k] and depth < 4 and rng.random() < 0.5:
            return _path_values(rng, obj[k], depth + 1)
        return obj, k
    if isinstance(obj, list) and obj:
        i = rng.randrange(len(obj))
        if isinstance(obj[i], dict | list) and obj[i] and depth < 4 and rng.random() < 0.6:
            return _path_values(rng, obj[i], depth + 1)
        return obj, i
    return None


def m_delete_key(rng, doc):
    target = rng.choice([doc, _node(rng, doc)])
    if target:
        del target[rng.choice(list(target))]


def m_retype(rng, doc):
    hit = _path_values(rng, doc)
    if hit:
        c, k = hit
        c[k] = _odd(rng, _ODD_VALUES)


def m_literal(rng, doc):
    """A JSON literal Python's encoder would not write (NaN, Infinity, 400 digits ...)."""
    hit = _path_values(rng, doc)
    if hit:
        c, k = hit
        c[k] = "@@LITERAL@@"
    return rng.choice(_HUGE_LITERALS)


def m_duplicate_id(rng, doc):
    a, b = _node(rng, doc), _node(rng, doc)
    if rng.random() < 0.5:
        b["id"] = a.get("id")
    else:
        doc["nodes"].append(json.loads(json.dumps(a)))


def m_swap_children(rng, doc):
    a, b = _node(rng, doc), _node(rng, doc)
    a["children"], b["children"] = b.get("children", []), a.get("children", [])


def m_cycle(rng, doc):
    ids = [n.get("id") for n in doc["nodes"]]
    a = _node(rng, doc)
    target = rng.choice([doc.get("root"), rng.choice(ids), a.get("id")])
    a.setdefault("children", [])
    if isinstance(a["children"], list):
        a["children"].append(target)


def m_dangling(rng, doc):
    a = _node(rng, doc)
    if isinstance(a.get("children"), list):
        a["children"].append(rng.choice(["nope", "", 7, None, ["x"]]))
    else:
        doc["root"] = rng.choice(["nope", None, 3, ""])


def m_nest(rng, doc):
    depth = rng.choice([10, 63, 64, 65, 200, 5000, 50_000])
    hit = _path_values(rng, doc)
    if hit:
        c, k = hit
        c[k] = f"@@NEST{depth}@@"
    return depth


def m_unknown_key(rng, doc):
    target = rng.choice([doc, _node(rng, doc), doc.get("settings") or {}])
    if isinstance(target, dict):
        target[rng.choice(["bogus", "", "kind ", "Id", "\u00e9t\u00e9", "x" * 500])] = _odd(rng, _ODD_VALUES)


def m_unicode(rng, doc):
    n = _node(rng, doc)
    field = rng.choice(["name", "id", "name"])
    n[field] = rng.choice(["\u0000", "a\u0000b", "\U0001F600\u200d\u2603", "\ud800", "  ", "\n\t",
                           "\u202e evil", "名前", "x" * rng.choice([1000, 100_000])])


def m_long_string(rng, doc):
    hit = _path_values(rng, doc)
    if hit:
        c, k = hit
        c[k] = rng.choice("ab\u00e9") * rng.choice([300, 10_000, 1_000_000])


def m_primitive_size(rng, doc):
    geoms = [n for n in doc["nodes"] if isinstance(n.get("params"), dict)]
    if not geoms:
        doc["nodes"].append({"id": "extra", "kind": "geometry", "primitive": "sphere", "params": {}})
        doc["nodes"][0].setdefault("children", []).append("extra")
        geoms = [doc["nodes"][-1]]
    g = rng.choice(geoms)
    key = rng.choice(["radius", "slices", "stacks", "step", "size", "divisions", "sides", "rings",
                      "inner", "outer", "height", "width"])
    g["params"][key] = _odd(rng, _SIZE_VALUES)
    if rng.random() < 0.3:
        g["primitive"] = rng.choice(["sphere", "plane", "torus", "course_sphere", "teapot", ""])


def m_permute(rng, doc):
    for i, n in enumerate(doc["nodes"]):
        if isinstance(n, dict):
            keys = list(n)
            rng.shuffle(keys)
            doc["nodes"][i] = {k: n[k] for k in keys}
    rng.shuffle(doc["nodes"])


def m_drop_node(rng, doc):
    if len(doc["nodes"]) > 1:
        doc["nodes"].pop(rng.randrange(len(doc["nodes"])))


def m_settings(rng, doc):
    st = doc.setdefault("settings", {})
    if isinstance(st, dict):
        st[rng.choice(["clear_color", "shading", "lighting", "fog_mode", "point_size", "line_width",
                       "polygon_mode", "cull"])] = _odd(rng, _ODD_VALUES)


def m_kind(rng, doc):
    n = _node(rng, doc)
    n["kind"] = rng.choice(["group", "transform", "geometry", "material", "light", "camera", "switch",
                            "state", "node", "Group", ""])


def m_header(rng, doc):
    key = rng.choice(["format", "version", "active_camera", "root"])
    doc[key] = rng.choice(_ODD_VALUES + ["frustum-scene", 1, 2, 0])


MUTATIONS = [m_delete_key, m_retype, m_literal, m_duplicate_id, m_swap_children, m_cycle, m_dangling,
             m_nest, m_unknown_key, m_unicode, m_long_string, m_primitive_size, m_permute, m_drop_node,
             m_settings, m_kind, m_header]
TEXT_MUTATIONS = ["truncate", "flip", "flip_many", "bom", "latin1"]


def _finish(text: str, extras) -> str:
    for kind, arg in extras:
        if kind == "literal":
            text = text.replace('"@@LITERAL@@"', arg, 1)
        elif kind == "nest":
            text = text.replace(f'"@@NEST{arg}@@"', "[" * arg + "]" * arg, 1)
    return text


def mutate_text(rng, kind: str, data: bytes) -> bytes:
    if kind == "truncate":
        return data[: rng.randrange(0, len(data))]
    if kind in ("flip", "flip_many"):
        b = bytearray(data)
        for _ in range(1 if kind == "flip" else rng.choice([4, 32, 256])):
            i = rng.randrange(len(b))
            b[i] = rng.randrange(256) if rng.random() < 0.5 else b[i] ^ (1 << rng.randrange(8))
        return bytes(b)
    if kind == "bom":
        return b"\xef\xbb\xbf" + data
    return data.decode().replace("o", "\u00f6").encode("latin-1", "replace")


def mutants(n: int, seed: int = 8, srcs: dict[str, str] | None = None):
    """``n`` deterministic ``(file name, bytes)`` mutants."""
    rng = random.Random(seed)
    srcs = srcs or sources()
    names = sorted(srcs)
    kinds = [m.__name__[2:] for m in MUTATIONS] + TEXT_MUTATIONS
    for i in range(n):
        src = names[i % len(names)] if i < len(names) * 2 else rng.choice(names)
        kind = kinds[i % len(kinds)]
        if kind in TEXT_MUTATIONS:
            data = mutate_text(rng, kind, srcs[src].encode())
        else:
            doc = json.loads(srcs[src])
            extras = []
            mut = [MUTATIONS[kinds.index(kind)]] + rng.sample(MUTATIONS, rng.choice([0, 0, 1, 2]))
            for m in mut:
                try:
                    arg = m(rng, doc)
                except (KeyError, IndexError, TypeError, AttributeError, ValueError):
                    continue  # an earlier mutation removed what this one works on
                if m is m_literal:
                    extras.append(("literal", arg))
                elif m is m_nest:
                    extras.append(("nest", arg))
            data = _finish(json.dumps(doc, indent=rng.choice([None, 1])), extras).encode(
                "utf-8", "surrogatepass")
        yield f"{i:04d}_{src}_{kind}.json", data
