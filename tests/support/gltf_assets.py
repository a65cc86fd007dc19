"""Small glTF files for the import tests, built with pygltflib and numpy.

``GltfBuilder`` collects arrays into one binary buffer (each bufferView 4-byte aligned) and
accessors over them, on a ``pygltflib.GLTF2`` (``.gltf``) that tests fill in directly, and
saves it as ``.glb`` (BIN chunk), ``.gltf`` + ``.bin``, or ``.gltf`` with a data URI.
"""

from __future__ import annotations

import base64
import io
import json
from pathlib import Path

import numpy as np
import pygltflib
from PIL import Image

_CTYPE = {np.dtype(np.int8): 5120, np.dtype(np.uint8): 5121, np.dtype(np.int16): 5122,
          np.dtype(np.uint16): 5123, np.dtype(np.uint32): 5125, np.dtype(np.float32): 5126}
_TYPE = {1: "SCALAR", 2: "VEC2", 3: "VEC3", 4: "VEC4", 16: "MAT4"}


def png_bytes(rows) -> bytes:
    """A PNG of ``rows`` (top row first, RGB or RGBA tuples), as an image file stores it."""
    buf = io.BytesIO()
    Image.fromarray(np.asarray(rows, np.uint8)).save(buf, format="PNG")
    return buf.getvalue()


class GltfBuilder:
    def __init__(self, generator: str = "tests"):
        self.gltf = pygltflib.GLTF2(asset=pygltflib.Asset(version="2.0", generator=generator))
        self.blob = bytearray()

    def view(self, data: bytes, stride: int | None = None) -> int:
        while len(self.blob) % 4:
            self.blob.append(0)
        self.gltf.bufferViews.append(pygltflib.BufferView(
            buffer=0, byteOffset=len(self.blob), byteLength=len(data), byteStride=stride))
        self.blob += data
        return len(self.gltf.bufferViews) - 1

    def accessor(self, array, *, normalized: bool = False, view: int | None = None,
                 offset: int | None = None, count: int | None = None, minmax: bool = False) -> int:
        a = np.asarray(array)
        a2 = a.reshape(len(a), -1)
        if view is None:
            view = self.view(np.ascontiguousarray(a2).tobytes())
        acc = pygltflib.Accessor(bufferView=view, byteOffset=offset, componentType=_CTYPE[a.dtype],
                                 count=len(a2) if count is None else count,
                                 type=_TYPE[a2.shape[1]], normalized=normalized or None)
        if minmax:
            acc.min, acc.max = a2.min(0).tolist(), a2.max(0).tolist()
        self.gltf.accessors.append(acc)
        return len(self.gltf.accessors) - 1

    def mesh(self, positions, indices=None, *, name=None, mode=None, material=None, **attrs) -> int:
        """A one-primitive mesh; ``attrs`` are accessor indices (NORMAL=..., TEXCOORD_0=...)."""
        prim = self.primitive(positions, indices, mode=mode, material=material, **attrs)
        self.gltf.meshes.append(pygltflib.Mesh(name=name, primitives=[prim]))
        return len(self.gltf.meshes) - 1

    def primitive(self, positions, indices=None, *, mode=None, material=None, **attrs):
        pos = self.accessor(np.asarray(positions, np.float32), minmax=True)
        idx = None if indices is None else self.accessor(np.asarray(indices, np.uint16).reshape(-1))
        return pygltflib.Primitive(attributes=pygltflib.Attributes(POSITION=pos, **attrs),
                                   indices=idx, mode=mode, material=material)

    def node(self, **kw) -> int:
        self.gltf.nodes.append(pygltflib.Node(**kw))
        return len(self.gltf.nodes) - 1

    def scene(self, *roots) -> None:
        self.gltf.scenes = [pygltflib.Scene(nodes=list(roots))]
        self.gltf.scene = 0

    def image(self, data: bytes, *, uri: str | None = None, name: str | None = None) -> int:
        if uri is None:
            img = pygltflib.Image(bufferView=self.view(data), mimeType="image/png", name=name)
        else:
            img = pygltflib.Image(uri=uri, name=name)
        self.gltf.images.append(img)
        return len(self.gltf.images) - 1

    def json_tree(self, uri: str | None) -> dict:
        self.gltf.buffers = [pygltflib.Buffer(byteLength=len(self.blob), uri=uri)] if self.blob else []
        return json.loads(self.gltf.gltf_to_json())

    def save(self, path, *, tree: dict | None = None, data_uri: bool = False) -> Path:
        """Write ``path`` (.glb or .gltf); ``tree`` replaces the JSON (for broken files)."""
        path = Path(path)
        if path.suffix == ".glb":
            tree = tree if tree is not None else self.json_tree(None)
            js = json.dumps(tree).encode()
            js += b" " * (-len(js) % 4)
            blob = bytes(self.blob) + b"\0" * (-len(self.blob) % 4)
            chunks = len(js).to_bytes(4, "little") + b"JSON" + js
            if blob:
                chunks += len(blob).to_bytes(4, "little") + b"BIN\0" + blob
            path.write_bytes(b"glTF" + (2).to_bytes(4, "little") +
                             (12 + len(chunks)).to_bytes(4, "little") + chunks)
            return path
        if tree is None:
            if data_uri:
                uri = "data:application/octet-stream;base64," + base64.b64encode(self.blob).decode()
            else:
                uri = path.stem + ".bin"
                (path.parent / uri).write_bytes(bytes(self.blob))
            tree = self.json_tree(uri)
        elif not data_uri and self.blob:
            (path.parent / (path.stem + ".bin")).write_bytes(bytes(self.blob))
        path.write_text(json.dumps(tree))
        return path


QUAD = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], np.float32)
QUAD_UV = np.array([[0, 1], [1, 1], [1, 0], [0, 0]], np.float32)  # glTF: origin top left
QUAD_TRIS = [0, 1, 2, 0, 2, 3]
