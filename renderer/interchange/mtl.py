"""MTL material libraries: the values an OBJ's materials give, and how they map to Frustum.

trimesh's MTL reader keeps only ``Ka``/``Kd``/``Ks``/``Ns`` and the ``map_Kd`` image (decoded),
and drops ``d``, ``Tr``, ``illum`` and ``Ke``, so the library is read here, line by line (an MTL
is small: it is read whole, under the same file checks as every other reference).

The mapping (``material_nodes``), as Blender's OBJ importer reads the same statements:

* ``Ka`` -> ambient, ``Kd`` -> diffuse, ``Ks`` -> specular, ``Ke`` -> emission (RGB; one
  number is a grey).  A value the library does not give is OpenGL's default material's
  (ambient 0.2, diffuse 0.8, specular 0, emission 0, shininess 0), which is also what a
  material named by ``usemtl`` but defined nowhere gets (with a warning).
* ``Ns`` (0 .. 1000) -> shininess (0 .. 128, OpenGL's range): ``shininess = Ns * 128 / 1000``,
  clamped.  Both are Phong/Blinn exponents; the MTL range is only wider.
* ``d`` (dissolve, 1 opaque) -> the diffuse alpha; without ``d``, ``Tr`` (transparency) gives
  ``alpha = 1 - Tr``.  An alpha below 1 adds a blending ``RenderState`` (blend on, src_alpha /
  one_minus_src_alpha, depth writes off), as glTF's alphaMode BLEND does.
* ``illum``: 0 (colour on, ambient off) -> lighting off (a ``RenderState`` with lighting False;
  the geometry's colour is ``Kd``); 1 (colour and ambient, no highlight) -> specular 0;
  2 (highlight on) -> ``Ks``; 3 .. 10 (ray-traced reflection, glass ...) are drawn as 2 and
  listed in the summary as approximated.  No ``illum`` is read as 2.
* ``map_Kd`` -> a ``Texture`` (modulate: the image times the lit ``Kd``, as the MTL spec says).
  The file is the rest of the line, else its last word (options such as ``-s 1 1 1`` come
  first); those options are not applied and are listed as approximated.  Other maps
  (``map_Ks``, ``map_Bump``, ``bump``, ``map_d``, ``refl`` ...) are not imported: approximated.
"""

from __future__ import annotations

from dataclasses import dataclass, field

__all__ = ["MtlMaterial", "parse_mtl", "shininess_from_ns", "OPENGL_DEFAULTS"]

#: OpenGL's default material (``glMaterial``'s initial values), for what an MTL does not say
OPENGL_DEFAULTS = {"Ka": (0.2, 0.2, 0.2), "Kd": (0.8, 0.8, 0.8), "Ks": (0.0, 0.0, 0.0),
                   "Ke": (0.0, 0.0, 0.0)}
_COLOURS = ("ka", "kd", "ks", "ke")
_MAPS = ("map_ka", "map_ks", "map_ns", "map_d", "map_bump", "bump", "disp", "decal", "refl",
         "norm", "map_ke", "map_pr", "map_pm", "map_ps", "map_refl", "map_disp")


def shininess_from_ns(ns: float) -> float:
    """OBJ's specular exponent ``Ns`` (0 .. 1000) as OpenGL's shininess (0 .. 128)."""
    return min(max(float(ns), 0.0), 1000.0) * 128.0 / 1000.0


@dataclass
class MtlMaterial:
    """One ``newmtl`` block: the values given (``None`` where the library says nothing)."""

    name: str
    colours: dict = field(default_factory=dict)  # "Ka" / "Kd" / "Ks" / "Ke" -> (r, g, b)
    ns: float | None = None
    d: float | None = None
    tr: float | None = None
    illum: int | None = None
    map_kd: str | None = None  # the rest of the line after map_Kd
    notes: list = field(default_factory=list)  # what is approximated, one line each
    folder: object = None  # the folder of the library it came from (maps resolve from it)

    @property
    def alpha(self) -> float:
        if self.d is not None:
            return min(max(self.d, 0.0), 1.0)
        if self.tr is not None:
            return min(max(1.0 - self.tr, 0.0), 1.0)
        return 1.0

    def colour(self, key: str) -> tuple[float, float, float]:
        return self.colours.get(key, OPENGL_DEFAULTS[key])

    def map_candidates(self) -> list[str]:
        """The image file names ``map_Kd`` may mean: the rest of the line, then its last word
        (backslashes as slashes: exporters on Windows write them)."""
        if not self.map_kd:
            return []
        rest = self.map_kd.strip().replace("\\", "/")
        out = [rest]
        last = rest.split()[-1]
        if last != rest:
            out.append(last)
        return out


def _floats(words, key, name, notes) -> list[float] | None:
    try:
        return [float(w) for w in words]
    except ValueError:
        notes.append(f"material {name!r}: {key} {' '.join(words)!r} is not a list of numbers; "
                     f"it is ignored")
        return None


def parse_mtl(text: str, folder=None) -> dict[str, MtlMaterial]:
    """The materials of one MTL library, by name, in the order they are defined.

    Never raises for a bad line: a value that is not a number is ignored, with a note on the
    material (``MtlMaterial.notes``)."""
    out: dict[str, MtlMaterial] = {}
    cur: MtlMaterial | None = None
    for raw in text.splitlines():
        line = raw.strip()
        if not line or line.startswith("#"):
            continue
        words = line.split()
        key = words[0].lower()
        args = words[1:]
        if key == "newmtl":
            name = " ".join(args) or "default"
            cur = out.setdefault(name, MtlMaterial(name, folder=folder))
            continue
        if cur is None or not args:
            continue
        if key in _COLOURS:
            if args[0].lower() in ("spectral", "xyz"):
                cur.notes.append(f"material {cur.name!r}: {words[0]} {args[0]} colours are not "
                                 f"read; it keeps the default")
                continue
            v = _floats(args[:3], words[0], cur.name, cur.notes)
            if v:
                cur.colours[words[0][0].upper() + words[0][1].lower()] = \
                    tuple(v) if len(v) == 3 else (v[0],) * 3
        elif key in ("ns", "d", "tr"):
            v = _floats(args[-1:], words[0], cur.name, cur.notes)  # (``d -halo 0.5``)
            if v:
                setattr(cur, key, v[0])
        elif key == "illum":
            try:
                cur.illum = int(float(args[0]))
            except ValueError:
                cur.notes.append(f"material {cur.name!r}: illum {args[0]!r} is not a number")
        elif key == "map_kd":
            cur.map_kd = line[len(words[0]):].strip()
            if args[0].startswith("-") and len(args) > 1:
                cur.notes.append(f"material {cur.name!r}: map_Kd options "
                                 f"{' '.join(a for a in args[:-1] if a.startswith('-'))} "
                                 f"are not applied")
        elif key in _MAPS:
            cur.notes.append(f"material {cur.name!r}: {words[0]} is not imported")
    return out
