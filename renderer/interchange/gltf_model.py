"""The glTF JSON as pygltflib's object model, built directly.

pygltflib's own ``GLTF2.from_json`` decodes through dataclasses_json, which inspects the type
hints of every field of every object: 1.8 s for the 120 KB JSON of the benchmark's
Sponza-sized scene (``bench.gltf_import``), more than half the 3 s budget of the whole import.
``decode`` builds the same pygltflib dataclasses (``GLTF2``, ``Node``, ``Accessor``,
``Material`` ...) from ``json.loads``' output in a few milliseconds: each object's known keys
become its fields, nested objects their pygltflib classes, unknown keys are dropped (as
dataclasses_json drops them).  Two differences, both deliberate:

* a primitive's ``attributes`` stay a plain dict (pygltflib's ``Attributes`` knows only eight
  names; glTF allows ``TEXCOORD_n``, ``COLOR_n`` and application-specific ``_NAME``s);
* every object keeps the JSON it came from as ``_json`` (``json_of``), so a material, camera
  or light is handed on exactly as the file wrote it, without pygltflib's defaults filled in.

``split_glb`` reads the GLB container (header, JSON chunk, optional BIN chunk), checking every
length against the file's size.  An object that is not an object, or a list that is not a list,
is a one-line ``ValueError`` naming it ("nodes[3]: is not an object").
"""

from __future__ import annotations

import dataclasses
import json
import struct

import pygltflib as g

__all__ = ["decode", "split_glb", "json_of"]

# class -> {member: (nested class, is a list)}
_NESTED = {
    g.GLTF2: {"accessors": (g.Accessor, True), "asset": (g.Asset, False),
              "bufferViews": (g.BufferView, True), "buffers": (g.Buffer, True),
              "cameras": (g.Camera, True), "images": (g.Image, True),
              "materials": (g.Material, True), "meshes": (g.Mesh, True), "nodes": (g.Node, True),
              "samplers": (g.Sampler, True), "scenes": (g.Scene, True), "skins": (g.Skin, True),
              "textures": (g.Texture, True)},
    g.Accessor: {"sparse": (g.Sparse, False)},
    g.Sparse: {"indices": (g.AccessorSparseIndices, False), "values": (g.AccessorSparseValues, False)},
    g.Camera: {"perspective": (g.Perspective, False), "orthographic": (g.Orthographic, False)},
    g.Material: {"pbrMetallicRoughness": (g.PbrMetallicRoughness, False),
                 "normalTexture": (g.NormalMaterialTexture, False),
                 "occlusionTexture": (g.OcclusionTextureInfo, False),
                 "emissiveTexture": (g.TextureInfo, False)},
    g.PbrMetallicRoughness: {"baseColorTexture": (g.TextureInfo, False),
                             "metallicRoughnessTexture": (g.TextureInfo, False)},
    g.Mesh: {"primitives": (g.Primitive, True)},
}
_FIELDS = {}
_LISTS = {"children", "extensionsUsed", "extensionsRequired", "targets", "joints"}
_DICTS = {"extensions", "extras", "attributes"}


def _fields(cls) -> frozenset:
    got = _FIELDS.get(cls)
    if got is None:
        got = _FIELDS[cls] = frozenset(f.name for f in dataclasses.fields(cls))
    return got


def json_of(obj) -> dict:
    """The JSON object ``obj`` was decoded from (a copy-free reference: do not modify)."""
    return obj.__dict__.get("_json", {})


def _make(cls, d, where: str, fail):
    if not isinstance(d, dict):
        fail(where, "is not an object")
    known = _fields(cls)
    nested = _NESTED.get(cls, {})
    kw = {}
    for k, v in d.items():
        if k not in known:
            continue
        sub = nested.get(k)
        if sub is not None and v is not None:
            kind, many = sub
            if many:
                if not isinstance(v, list):
                    fail(f"{where}.{k}" if where else k, "is not a list")
                v = [_make(kind, x, f"{where}.{k}[{i}]" if where else f"{k}[{i}]", fail)
                     for i, x in enumerate(v)]
            else:
                v = _make(kind, v, f"{where}.{k}" if where else k, fail)
        elif k in _DICTS and not isinstance(v, dict):
            fail(f"{where}.{k}" if where else k, "is not an object")
        elif k in _LISTS and not isinstance(v, list):
            fail(f"{where}.{k}" if where else k, "is not a list")
        kw[k] = v
    obj = cls(**kw)
    obj.__dict__["_json"] = d
    return obj


def decode(tree, fail) -> g.GLTF2:
    """pygltflib's ``GLTF2`` of the parsed JSON ``tree``; ``fail(where, what)`` raises."""
    if not isinstance(tree, dict):
        fail("(top level)", "is not a JSON object")
    if "asset" not in tree:
        fail("asset", "is missing")
    return _make(g.GLTF2, tree, "", fail)


def split_glb(data: bytes, fail) -> tuple[dict, bytes | None]:
    """``(JSON tree, BIN chunk or None)`` of the GLB file ``data``."""
    if len(data) < 20 or data[:4] != b"glTF":
        fail("header", "not a GLB file (no 'glTF' header)")
    version, length = struct.unpack_from("<II", data, 4)
    if version != 2:
        fail("header", f"GLB version {version} is not 2")
    if length > len(data):
        fail("header", f"length {length} is more than the file's {len(data)} bytes")
    at, tree, binary = 12, None, None
    while at + 8 <= length:
        size, kind = struct.unpack_from("<II", data, at)
        at += 8
        if at + size > length:
            fail("header", f"a chunk of {size} bytes runs past the end of the file")
        chunk = data[at:at + size]
        if kind == 0x4E4F534A and tree is None:  # JSON
            try:
                tree = json.loads(chunk.decode("utf-8"))
            except (ValueError, UnicodeDecodeError, RecursionError) as exc:
                fail("JSON chunk", f"is not valid JSON ({' '.join(str(exc).split())[:120]})")
        elif kind == 0x004E4942 and binary is None:  # BIN
            binary = chunk
        at += size
    if tree is None:
        fail("header", "the GLB file has no JSON chunk")
    return tree, binary
