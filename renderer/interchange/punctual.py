"""``KHR_lights_punctual`` lights to OpenGL's ``Light`` and back.

A glTF light shines along its node's -Z; a point or spot light sits at the node's origin.
OpenGL's light has a homogeneous ``position`` (w = 0: a direction *towards* the light), a
``spot_direction``, ``spot_cutoff`` / ``spot_exponent`` and the attenuation
``1 / (kc + kl d + kq d^2)``.

Import (``light_from_gltf``), with ``I`` the glTF ``intensity`` (default 1) and ``c`` its
``color``:

* directional: ``position`` = (the node's +Z in world space, 0); ``diffuse`` = ``specular`` =
  ``c * I`` (lux taken as a plain multiplier);
* point and spot: ``position`` = (the node's world origin, 1); ``diffuse`` = ``specular`` = ``c``
  and the inverse-square law ``I / d^2`` as ``kc = 1, kl = 0, kq = 1 / I``: the same falloff far
  from the light, capped at ``c`` next to it instead of growing without bound (OpenGL's
  attenuation cannot reach infinity).  glTF's ``range`` (a smooth cut to 0) has no fixed-function
  equivalent and is left out, with a note;
* spot: ``spot_direction`` = the node's -Z in world space; ``spot_cutoff`` = the outer cone angle
  (at most 90 degrees); ``spot_exponent`` makes ``cos(angle) ** e`` fall to one half midway
  between the inner and outer cone angles (0, a hard edge, when they are equal).

``world`` is the light node's world matrix; with ``world=None`` the light is placed in its
node's own frame (a head-light under a camera).  Export (``light_to_gltf``) inverts this and
gives the local matrix of a node that puts the light where ``position`` / ``spot_direction``
say, with notes on what glTF cannot carry (a light ambient colour, a specular colour other
than the diffuse one, linear attenuation, OpenGL's light with no falloff).
"""

from __future__ import annotations

import math

import numpy as np

from ..scene import Light

__all__ = ["light_from_gltf", "light_to_gltf", "spot_exponent_for", "EXTENSION"]

EXTENSION = "KHR_lights_punctual"


def spot_exponent_for(inner: float, outer: float) -> float:
    """The exponent (0..128) whose ``cos ** e`` is one half midway between the cone angles
    (radians)."""
    if outer - inner <= 1e-6:
        return 0.0
    mid = 0.5 * (inner + outer)
    c = math.cos(mid)
    if c >= 1.0 - 1e-12:
        return 128.0
    return float(min(max(math.log(0.5) / math.log(c), 0.0), 128.0))


def _inner_for(exponent: float, outer: float) -> float:
    if exponent <= 0.0:
        return outer * (1.0 - 1e-3)  # a hard edge: inner just inside outer (must be smaller)
    mid = math.acos(0.5 ** (1.0 / exponent))
    return float(min(max(2.0 * mid - outer, 0.0), outer * (1.0 - 1e-3)))


def _unit(v, fallback):
    v = np.asarray(v, dtype=np.float64)
    n = float(np.linalg.norm(v))
    return v / n if n > 1e-12 and math.isfinite(n) else np.asarray(fallback, dtype=np.float64)


def light_from_gltf(light: dict, world, name: str, *, where: str = "light") -> tuple[Light, list[str]]:
    """A ``Light`` for the glTF light dict ``light`` at the world matrix ``world`` (4x4, or None
    for the node's own frame), and one-line notes on what was approximated, naming the light by
    ``name`` ("light 'RedPt': range 10 is not kept ...").  Raises ``ValueError`` naming
    ``where`` (its place in the file) for an unknown type or a bad value."""
    kind = light.get("type")
    if kind not in ("directional", "point", "spot"):
        raise ValueError(f"{where}.type: {kind!r} is not directional, point or spot")
    try:
        color = np.array(light.get("color", (1.0, 1.0, 1.0)), dtype=np.float64).reshape(3)
        intensity = float(light.get("intensity", 1.0))
    except (TypeError, ValueError):
        raise ValueError(f"{where}: color must be 3 numbers and intensity a number") from None
    if not (np.all(np.isfinite(color)) and math.isfinite(intensity)) or intensity < 0 or np.any(color < 0):
        raise ValueError(f"{where}: color and intensity must be finite and not negative")
    m = np.eye(4) if world is None else np.asarray(world, dtype=np.float64)
    notes = []
    if kind == "directional":
        to_light = _unit(m[:3, :3] @ (0.0, 0.0, 1.0), (0.0, 0.0, 1.0))
        rgb = color * intensity
        out = Light(name, position=(*to_light, 0.0), diffuse=(*rgb, 1.0), specular=(*rgb, 1.0))
        return out, notes
    origin = m[:3, 3]
    kq = 1.0 / intensity if intensity > 0 else 0.0
    kw = dict(position=(*origin, 1.0), diffuse=(*color, 1.0), specular=(*color, 1.0),
              constant_attenuation=1.0, linear_attenuation=0.0, quadratic_attenuation=kq)
    if intensity == 0:
        kw["diffuse"] = kw["specular"] = (0.0, 0.0, 0.0, 1.0)
    if light.get("range") is not None:
        notes.append(f"light {name!r}: range {light['range']} is not kept (OpenGL's attenuation never "
                     "reaches 0)")
    if kind == "spot":
        spot = light.get("spot") or {}
        try:
            inner = float(spot.get("innerConeAngle", 0.0))
            outer = float(spot.get("outerConeAngle", math.pi / 4))
        except (TypeError, ValueError):
            raise ValueError(f"{where}.spot: cone angles must be numbers") from None
        if not (0.0 <= inner < outer <= math.pi / 2 + 1e-9):
            raise ValueError(f"{where}.spot: need 0 <= innerConeAngle < outerConeAngle <= pi/2, got "
                             f"{inner:g} and {outer:g}")
        kw["spot_direction"] = tuple(_unit(m[:3, :3] @ (0.0, 0.0, -1.0), (0.0, 0.0, -1.0)))
        kw["spot_cutoff"] = min(math.degrees(outer), 90.0)
        kw["spot_exponent"] = spot_exponent_for(inner, outer)
        e = kw["spot_exponent"]
        notes.append(f"light {name!r}: the spot's smooth cone edge is OpenGL's cos^{e:.1f} falloff")
    return Light(name, **kw), notes


def _rotation_to(direction) -> np.ndarray:
    """A rotation taking -Z to ``direction`` (a unit vector)."""
    d = _unit(direction, (0.0, 0.0, -1.0))
    z = -d  # the node's +Z
    up = np.array((0.0, 1.0, 0.0)) if abs(z[1]) < 0.999 else np.array((1.0, 0.0, 0.0))
    x = _unit(np.cross(up, z), (1.0, 0.0, 0.0))
    y = np.cross(z, x)
    r = np.eye(4)
    r[:3, 0], r[:3, 1], r[:3, 2] = x, y, z
    return r


def light_to_gltf(light: Light) -> tuple[dict, np.ndarray, list[str]]:
    """The ``KHR_lights_punctual`` dict for ``light``, the local matrix of the glTF node that
    places it (in the frame of the light's parent), and notes on what glTF cannot carry."""
    notes = []
    name = light.name
    diffuse = np.array(light.diffuse[:3], dtype=np.float64)
    if np.any(np.abs(np.array(light.specular[:3]) - diffuse) > 1e-6):
        notes.append(f"light {name!r}: glTF has one colour (the diffuse one is written)")
    if any(light.ambient[:3]):
        notes.append(f"light {name!r}: glTF lights have no ambient colour (left out)")
    x, y, z, w = (float(v) for v in light.position)
    peak = float(diffuse.max())
    color = diffuse / peak if peak > 1.0 else diffuse
    if w == 0.0:
        m = _rotation_to(-np.array((x, y, z)))
        out = {"type": "directional", "color": [float(v) for v in color],
               "intensity": max(peak, 1.0), "name": name}
        return out, m, notes
    kc, kl, kq = light.constant_attenuation, light.linear_attenuation, light.quadratic_attenuation
    if kq > 0:
        intensity = 1.0 / kq
        if abs(kc - 1.0) > 1e-6 or kl != 0.0:
            notes.append(f"light {name!r}: only its quadratic attenuation is kept (glTF's falloff "
                         "is the inverse-square law)")
    else:
        intensity = 1.0
        notes.append(f"light {name!r}: a light without quadratic attenuation falls off by the "
                     "inverse-square law in glTF")
    intensity *= max(peak, 1.0)
    is_spot = light.spot_cutoff < 180.0
    m = _rotation_to(light.spot_direction) if is_spot else np.eye(4)
    m[:3, 3] = (x / w, y / w, z / w)
    out = {"type": "spot" if is_spot else "point", "color": [float(v) for v in color],
           "intensity": float(intensity), "name": name}
    if is_spot:
        outer = math.radians(max(light.spot_cutoff, 1e-3))
        out["spot"] = {"innerConeAngle": _inner_for(light.spot_exponent, outer), "outerConeAngle": outer}
    return out, m, notes
