"""glTF accessors to numpy arrays: bufferViews, ``byteStride``, normalized integers, sparse.

``read_accessor(src, i)`` returns a float64 or integer array ``(count, components)`` (a fresh
copy, never a view into the file's bytes).  Every number it uses is checked first, so a bad file
is one line naming the accessor, never a numpy error or a silent read past a buffer:

* ``componentType`` one of glTF's six, ``type`` SCALAR, VEC2-4, MAT2-4;
* the accessor's bytes lie inside its bufferView: ``byteOffset + stride * (count - 1) + element
  size <= byteLength`` ("accessors[2]: count 1000 at byteOffset 0 needs 12000 bytes,
  bufferView 1 has 400"); ``byteStride`` is at least one element;
* an accessor without a bufferView is zeros (then sparse values), at most ``MAX_ELEMENTS``, and
  all of them together at most ``MAX_UNBACKED_BYTES`` (zeros are free in the file, so their
  size is bounded by itself; ``declared`` counts it before anything is decoded);
* sparse ``indices`` are unsigned, inside ``count``; their and the values' bytes are checked
  as above.

``normalized`` integers map to [0, 1] (unsigned) or [-1, 1] (signed, ``max(c / (2^(b-1) - 1),
-1)``) as the glTF specification says.  Accessors are cached per reader (``Accessors``), since
meshes share them.
"""

from __future__ import annotations

import numpy as np

from ..geometry.limits import MAX_MESH_TRIANGLES, MAX_UNBACKED_BYTES
from .gltf_source import GltfSource, size_text

__all__ = ["Accessors", "COMPONENT_TYPES", "TYPE_SIZES", "MAX_ELEMENTS"]

COMPONENT_TYPES = {5120: np.int8, 5121: np.uint8, 5122: np.int16, 5123: np.uint16,
                   5125: np.uint32, 5126: np.float32}
TYPE_SIZES = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4, "MAT2": 4, "MAT3": 9, "MAT4": 16}
#: elements an accessor may have (three per triangle of the largest mesh Frustum imports)
MAX_ELEMENTS = 3 * MAX_MESH_TRIANGLES
_NORMALIZE = {np.int8: 127.0, np.uint8: 255.0, np.int16: 32767.0, np.uint16: 65535.0,
              np.uint32: 4294967295.0}


def _int(v) -> bool:
    return isinstance(v, int) and not isinstance(v, bool)


class Accessors:
    """Decoded accessors of one glTF, each decoded once."""

    def __init__(self, src: GltfSource):
        self.src = src
        self._cache: dict[tuple[int, bool], np.ndarray] = {}
        self._declared: set[int] = set()
        self._unbacked = 0  # bytes of the declared accessors without a bufferView

    def read(self, i, where: str, *, normalize: bool = True) -> np.ndarray:
        """Accessor ``i`` (checked as an index at ``where``) as ``(count, components)``; its
        normalized integers as floats when ``normalize``.  Read-only."""
        self.src.index(i, "accessors", where)
        key = (i, normalize)
        got = self._cache.get(key)
        if got is None:
            got = self._decode(i, normalize)
            got.flags.writeable = False
            self._cache[key] = got
        return got

    def count(self, i) -> int:
        return self.src.gltf.accessors[i].count

    def declared(self, i, where: str) -> int:
        """The ``count`` of accessor ``i`` (checked as an index at ``where``), with its type
        and count checked, without decoding it.  An accessor without a bufferView adds its
        bytes (once) to the file's total of such accessors, refused over
        ``MAX_UNBACKED_BYTES``."""
        src = self.src
        self.src.index(i, "accessors", where)
        acc = src.gltf.accessors[i]
        dtype, comps = self._layout(f"accessors[{i}]", acc.componentType, acc.type)
        count = self._checked_count(i, acc.count)
        if acc.bufferView is None and i not in self._declared:
            self._unbacked += count * comps * dtype.itemsize
            if self._unbacked > MAX_UNBACKED_BYTES:
                src.fail(f"accessors[{i}]", f"the accessors without a bufferView come to more "
                                            f"than the {size_text(MAX_UNBACKED_BYTES)} limit")
        self._declared.add(i)
        return count

    def _checked_count(self, i: int, count) -> int:
        where = f"accessors[{i}].count"
        if not _int(count) or count < 0:
            self.src.fail(where, f"{count!r} is not a count")
        if count > MAX_ELEMENTS:
            self.src.fail(where, f"{count:,} is more than the limit of {MAX_ELEMENTS:,}")
        return count

    # ---------------------------------------------------------------------------------------
    def _layout(self, where: str, ctype, atype):
        dtype = COMPONENT_TYPES.get(ctype) if _int(ctype) else None
        if dtype is None:
            self.src.fail(f"{where}.componentType", f"{ctype!r} is not a glTF component type")
        comps = TYPE_SIZES.get(atype) if isinstance(atype, str) else None
        if comps is None:
            self.src.fail(f"{where}.type", f"{atype!r} is not a glTF accessor type")
        return np.dtype(dtype).newbyteorder("<"), comps

    def _strided(self, where: str, view_index, offset, count: int, dtype, comps: int,
                 tight: bool = False) -> np.ndarray:
        """``count`` elements of ``comps`` values of ``dtype`` from ``bufferViews[view_index]``
        at ``offset``, with the view's byteStride (``tight``: sparse data has none)."""
        src = self.src
        v = src.index(view_index, "bufferViews", f"{where}.bufferView")
        if offset is None:
            offset = 0
        if not _int(offset) or offset < 0:
            src.fail(f"{where}.byteOffset", f"{offset!r} is not a byte offset")
        data = src.view_bytes(v)
        elem = dtype.itemsize * comps
        stride = None if tight else src.gltf.bufferViews[v].byteStride
        if stride is None:
            stride = elem
        elif not _int(stride) or stride < elem or stride > 252:
            src.fail(f"bufferViews[{v}].byteStride", f"{stride!r} is not between the element "
                                                       f"size {elem} and 252")
        need = offset + stride * (count - 1) + elem if count else 0
        if need > len(data):
            src.fail(where, f"count {count} at byteOffset {offset} needs {need} bytes, "
                            f"bufferView {v} has {len(data)}")
        if count == 0:
            return np.zeros((0, comps), dtype)
        arr = np.ndarray((count, comps), dtype=dtype, buffer=data, offset=offset,
                         strides=(stride, dtype.itemsize))
        return np.array(arr, dtype=dtype.newbyteorder("="))

    def _decode(self, i: int, normalize: bool) -> np.ndarray:
        src = self.src
        acc = src.gltf.accessors[i]
        where = f"accessors[{i}]"
        dtype, comps = self._layout(where, acc.componentType, acc.type)
        count = self._checked_count(i, acc.count)
        if acc.bufferView is None:
            if acc.byteOffset:
                src.fail(f"{where}.byteOffset", "is set without a bufferView")
            out = np.zeros((count, comps), dtype.newbyteorder("="))
        else:
            out = self._strided(where, acc.bufferView, acc.byteOffset, count, dtype, comps)
        if acc.sparse is not None:
            out = self._sparse(where, acc.sparse, out, dtype, comps)
        if acc.normalized and normalize:
            scale = _NORMALIZE.get(dtype.type)
            if scale is None:
                src.fail(f"{where}.normalized", "is set on float or 32-bit integer components")
            out = out.astype(np.float64) / scale
            if dtype.kind == "i":
                np.maximum(out, -1.0, out=out)
        if out.dtype.kind == "f" and not np.isfinite(out).all():
            src.fail(where, "contains NaN or infinity")
        return out

    def _sparse(self, where: str, sparse, out: np.ndarray, dtype, comps: int) -> np.ndarray:
        src = self.src
        n = sparse.count
        w = f"{where}.sparse"
        if not _int(n) or not 1 <= n <= len(out):
            src.fail(f"{w}.count", f"{n!r} is not between 1 and the accessor's count {len(out)}")
        ind, val = sparse.indices, sparse.values
        if ind is None or val is None:
            src.fail(w, "needs indices and values")
        itype = COMPONENT_TYPES.get(ind.componentType) if _int(ind.componentType) else None
        if itype not in (np.uint8, np.uint16, np.uint32):
            src.fail(f"{w}.indices.componentType", f"{ind.componentType!r} is not an unsigned "
                                                    f"integer type")
        idx = self._strided(f"{w}.indices", ind.bufferView, ind.byteOffset, n,
                            np.dtype(itype).newbyteorder("<"), 1, tight=True)[:, 0]
        if idx.size and int(idx.max()) >= len(out):
            src.fail(f"{w}.indices", f"index {int(idx.max())} is out of range for count {len(out)}")
        vals = self._strided(f"{w}.values", val.bufferView, val.byteOffset, n, dtype, comps,
                             tight=True)
        out = np.array(out)
        out[idx.astype(np.int64)] = vals
        return out
