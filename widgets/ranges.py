"""What range, step and slider each number field gets in the inspector.

The renderer's validators say what is *allowed* (a radius is any positive number); this table
says what is *sensible to offer*: the spin box range, how many decimals, a fixed step or
``None`` for a step proportional to the value (a tenth of its magnitude) but never less than
``base`` (so from 0 one Up gives ``base``, not the last decimal), and a slider's range
(``log=True`` for quantities that span decades, such as sizes and fog density).  It is keyed by
field or primitive-parameter name, so a field added to the renderer falls back to ``DEFAULT``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

__all__ = ["UiRange", "DEFAULT", "COLOR", "MATRIX", "FIELD_RANGES", "PARAM_RANGES", "range_for",
           "param_range", "int_param_range"]


@dataclass(frozen=True)
class UiRange:
    lo: float = -1e6
    hi: float = 1e6
    decimals: int = 4
    step: float | None = None  # None: proportional to the value (adaptive decimal steps)
    slider: tuple[float, float] | None = None
    log: bool = False
    special: str | None = None  # shown at ``lo``, meaning None (e.g. "auto")
    base: float | None = 0.1  # with step None: the least step (near 0 the adaptive step is tiny)


DEFAULT = UiRange()
COLOR = UiRange(0.0, 10.0, 3, 0.01)
MATRIX = UiRange(-1e6, 1e6, 4)
_SIZE = UiRange(1e-4, 1e4, 4, None, (0.1, 10.0), log=True, base=0.01)
_COORD = UiRange(-1e5, 1e5, 3)
_DIR = UiRange(-1e4, 1e4, 3, 0.1)
_EXPONENT = UiRange(0.0, 128.0, 1, 1.0, (0.0, 128.0))
_ATTEN = UiRange(0.0, 1e3, 4, base=0.01)
_CLIP = UiRange(-1e5, 1e5, 3)
_PIXELS = UiRange(0.1, 64.0, 1, 0.5, (0.5, 16.0))

FIELD_RANGES: dict[str, UiRange] = {
    # material / light
    "shininess": _EXPONENT,
    "spot_exponent": _EXPONENT,
    "spot_cutoff": UiRange(0.0, 180.0, 1, 1.0, (0.0, 90.0)),  # 180: not a spot (91..179 refused)
    "constant_attenuation": _ATTEN,
    "linear_attenuation": _ATTEN,
    "quadratic_attenuation": UiRange(0.0, 1e3, 4, base=0.001),
    "position": _COORD,
    "spot_direction": _DIR,
    # camera
    "fovy": UiRange(1.0, 179.0, 1, 1.0, (1.0, 179.0)),
    "aspect": UiRange(0.0, 100.0, 3, None, special="auto (viewport)"),
    "near": _CLIP,
    "far": _CLIP,
    "left": _CLIP,
    "right": _CLIP,
    "bottom": _CLIP,
    "top": _CLIP,
    "eye": _COORD,
    "center": _COORD,
    "up": _DIR,
    # transform
    "translation": _COORD,
    "rotation": UiRange(-3600.0, 3600.0, 2, 1.0),
    "scale": UiRange(-1e4, 1e4, 3),
    "shear": UiRange(-100.0, 100.0, 3, 0.05),
    # render state / scene settings
    "fog_density": UiRange(0.0, 100.0, 3, None, (0.01, 10.0), log=True, base=0.01),
    "fog_start": _CLIP,
    "fog_end": _CLIP,
    "point_size": _PIXELS,
    "line_width": _PIXELS,
}

PARAM_RANGES: dict[str, UiRange] = {
    **{k: _SIZE for k in ("radius", "size", "base", "height", "inner", "outer", "dia")},
    "width": UiRange(1e-4, 1e4, 3, None, (0.5, 200.0), log=True),
    "depth": UiRange(1e-4, 1e4, 3, None, (0.5, 200.0), log=True),
    "step": UiRange(0.5, 80.0, 2, None, (0.5, 80.0), log=True),
}


def int_param_range(check, hi: int = 4096) -> tuple[int, int]:
    """The whole-number range a primitive parameter's validator accepts, found by asking it
    (the renderer stays the one place that says a sphere needs 2 stacks, a cone 1)."""

    def ok(v):
        try:
            check(v)
            return True
        except (ValueError, TypeError):
            return False

    lo = next((v for v in range(0, 65) if ok(v)), 1)
    while hi > lo and not ok(hi):
        hi //= 2
    return lo, max(hi, lo)


def range_for(name: str | None, lo: float = -math.inf, hi: float = math.inf) -> UiRange:
    """The range for field ``name``, within the validator's ``[lo, hi]``."""
    r = FIELD_RANGES.get(name or "")
    if r is not None:
        return r
    lo2 = lo if math.isfinite(lo) else DEFAULT.lo
    hi2 = hi if math.isfinite(hi) else DEFAULT.hi
    slider = (lo2, hi2) if math.isfinite(lo) and math.isfinite(hi) and hi - lo <= 1000 else None
    return UiRange(lo2, hi2, DEFAULT.decimals, None, slider)


def param_range(name: str) -> UiRange:
    """The range of a float primitive parameter (``renderer.geometry.PRIMITIVES``)."""
    return PARAM_RANGES.get(name, _SIZE)
