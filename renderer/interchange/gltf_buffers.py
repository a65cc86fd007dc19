"""The binary side of a glTF file: one buffer of aligned views, accessors, and the file container.

``BufferBuilder`` packs numpy arrays into one little-endian blob.  Every buffer view starts on a
4-byte boundary and is padded to one (glTF 2.0 section 3.6.2.4: an accessor's offset must be a
multiple of its component size; 4 covers float32 and uint32, and the GLB chunk after it), each
attribute gets a view of its own (so ``byteStride`` is never needed: the spec requires it only
when several vertex accessors share a view), vertex views say ``target`` 34962 and index views
34963, image views say no target.  ``POSITION`` accessors carry ``min`` and ``max`` of the float32
values actually written, which is what the validator compares them with.

``document_json`` turns the pygltflib document into JSON text.  pygltflib's own ``to_json``
goes through ``dataclasses.asdict`` with a deep copy of every value, which takes 2.3 s for the
20,000 nodes of benchmark S1, more than the whole export may take; this walk gives the same
JSON (None and empty values left out, as pygltflib's ``delete_empty_keys`` does, except inside
``extensions`` and ``extras``, whose empty objects mean something: ``KHR_materials_unlit: {}``)
in a fraction of the time; the nodes, which ``gltf_nodes`` writes as JSON-ready dicts, are
passed through as they are.  ``glb_bytes`` is the GLB container (header, JSON chunk padded
with spaces, BIN chunk padded with zeros), as pygltflib's ``save_to_bytes`` writes it.
"""

from __future__ import annotations

import dataclasses
import json
import struct

import numpy as np
import pygltflib as g

__all__ = ["BufferBuilder", "document_json", "glb_bytes", "ARRAY_BUFFER", "ELEMENT_ARRAY_BUFFER"]

ARRAY_BUFFER = 34962
ELEMENT_ARRAY_BUFFER = 34963
_COMPONENT = {np.dtype(np.float32): g.FLOAT, np.dtype(np.uint32): g.UNSIGNED_INT,
              np.dtype(np.uint16): g.UNSIGNED_SHORT, np.dtype(np.uint8): g.UNSIGNED_BYTE}
_TYPE = {1: g.SCALAR, 2: g.VEC2, 3: g.VEC3, 4: g.VEC4, 16: g.MAT4}


class BufferBuilder:
    """Collects buffer views and accessors into one blob (``blob()``)."""

    def __init__(self, doc: g.GLTF2):
        self.doc = doc
        self._parts: list[bytes] = []
        self._length = 0

    def view(self, data: bytes, target: int | None = None) -> int:
        """Append ``data`` as a buffer view (4-byte aligned) and return its index."""
        offset = self._length
        self._parts.append(data)
        pad = -len(data) % 4
        if pad:
            self._parts.append(b"\0" * pad)
        self._length += len(data) + pad
        self.doc.bufferViews.append(g.BufferView(buffer=0, byteOffset=offset, byteLength=len(data),
                                                 target=target))
        return len(self.doc.bufferViews) - 1

    def accessor(self, array: np.ndarray, target: int | None = ARRAY_BUFFER, *,
                 bounds: bool = False, name: str | None = None) -> int:
        """An accessor over a new view holding ``array`` ((N,) or (N, k), float32 or unsigned);
        ``bounds`` adds ``min``/``max`` (required on POSITION)."""
        a = np.ascontiguousarray(array)
        if a.dtype not in _COMPONENT:
            raise ValueError(f"glTF accessor: unsupported dtype {a.dtype}")
        a = a.astype(a.dtype.newbyteorder("<"), copy=False)
        cols = 1 if a.ndim == 1 else a.shape[1]
        view = self.view(a.tobytes(), target)
        acc = g.Accessor(bufferView=view, componentType=_COMPONENT[a.dtype], count=len(a),
                         type=_TYPE[cols], name=name)
        if bounds and len(a):
            flat = a.reshape(len(a), cols)
            acc.min = [v.item() for v in flat.min(axis=0)]
            acc.max = [v.item() for v in flat.max(axis=0)]
        self.doc.accessors.append(acc)
        return len(self.doc.accessors) - 1

    def blob(self) -> bytes:
        return b"".join(self._parts)

    @property
    def length(self) -> int:
        return self._length


_FIELDS: dict[type, tuple[str, ...]] = {}


def _plain(obj, keep_empty: bool = False):
    """``obj`` (pygltflib dataclasses, dicts, lists, numbers) as JSON-ready values."""
    t = type(obj)
    if t is dict:
        out = {}
        for k, v in obj.items():
            if v is None:
                continue
            if k == "nodes" and t is dict and type(v) is list and v and type(v[0]) is dict:
                out[k] = v  # (gltf_nodes writes them JSON-ready: the bulk of a big file)
                continue
            inner = keep_empty or k in ("extensions", "extras")
            pv = _plain(v, inner)
            if not keep_empty and not inner and type(pv) in (list, dict, str) and not pv:
                continue
            out[k] = pv
        return out
    if t is list or t is tuple:
        return [_plain(v, keep_empty) for v in obj]
    if t is g.Attributes:
        return {k: v for k, v in obj.__dict__.items() if v is not None}
    if dataclasses.is_dataclass(obj):
        names = _FIELDS.get(t)
        if names is None:
            names = _FIELDS[t] = tuple(f.name for f in dataclasses.fields(t))
        return _plain({k: getattr(obj, k) for k in names})
    if isinstance(obj, np.generic):
        return obj.item()
    return obj


def document_json(doc: g.GLTF2, *, indent: int | None = None) -> str:
    """The document as glTF JSON text (see the module docstring)."""
    d = _plain(doc)
    if indent is None:
        return json.dumps(d, separators=(",", ":"), allow_nan=False, ensure_ascii=False)
    return json.dumps(d, indent=indent, allow_nan=False, ensure_ascii=False)


def glb_bytes(json_text: str, blob: bytes) -> bytes:
    """The GLB container for ``json_text`` and the BIN chunk ``blob`` (omitted when empty)."""
    j = json_text.encode("utf-8")
    j += b" " * (-len(j) % 4)
    chunks = [struct.pack("<II", len(j), 0x4E4F534A), j]
    if blob:
        b = blob + b"\0" * (-len(blob) % 4)
        chunks += [struct.pack("<II", len(b), 0x004E4942), b]
    body = b"".join(chunks)
    return struct.pack("<III", 0x46546C67, 2, 12 + len(body)) + body
