"""Textures with every field away from its default, for the round-trip tests and the fuzz sources.

``varied_texture(seed)`` sets each ``Texture`` field (read from ``fields_of(Texture)`` and each
field's validator kind, so a field added later is varied too, or the helper fails loudly) to a
value other than its default; ``png_bytes`` makes a small deterministic PNG file's bytes.
"""

from __future__ import annotations

import io
import random

import numpy as np

from renderer.scene import Texture, fields_of

__all__ = ["varied_values", "varied_texture", "png_bytes", "texture_fields_equal"]


def png_bytes(w: int = 4, h: int = 2, seed: int = 0) -> bytes:
    from PIL import Image

    px = np.random.default_rng(seed).integers(0, 256, (h, w, 3), dtype=np.uint8)
    buf = io.BytesIO()
    Image.fromarray(px).save(buf, format="PNG")
    return buf.getvalue()


def _other(rng: random.Random, name: str, f):
    kind, info, d = getattr(f.check, "kind", None), getattr(f.check, "info", {}), f.default
    if kind == "bool":
        return not d
    if kind == "choice":
        return rng.choice([o for o in info["options"] if o != d])
    if kind == "choices":
        while True:
            v = tuple(rng.choice(info["options"]) for _ in range(info["n"]))
            if v != d:
                return v
    if kind == "rgba":
        return tuple(round(rng.random(), 3) for _ in range(4))
    if kind == "number":
        lo, hi = max(info["lo"], -1e3), min(info["hi"], 1e3)
        return round(rng.uniform(lo, hi), 3)
    if kind in ("vec", "matrix"):
        return tuple(round(rng.uniform(-4, 4), 3) for _ in range(info.get("n", 16)))
    if kind == "text":
        return f"{name} {rng.randrange(1000)}"
    raise AssertionError(f"texture_values: no varied value for field {name!r} of kind {kind!r}")


def varied_values(seed: int = 0, image: str = "builtin:checkerboard") -> dict:
    rng = random.Random(seed)
    out = {k: _other(rng, k, f) for k, f in fields_of(Texture).items() if k != "image"}
    out["image"] = image
    return out


def varied_texture(seed: int = 0, image: str = "builtin:checkerboard", data: bytes | None = None):
    """A ``Texture`` with every field varied (``embed`` is varied too: pass ``data`` for the
    bytes an embedded texture carries)."""
    t = Texture(**varied_values(seed, image))
    if data is not None:
        t.attach_data(data)
    return t


def texture_fields_equal(a: Texture, b: Texture) -> list[str]:
    """The names of the fields in which ``a`` and ``b`` differ (empty when equal)."""
    return [k for k in fields_of(Texture) if getattr(a, k) != getattr(b, k)]
