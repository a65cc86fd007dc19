"""glTF cameras to Frustum's ``Camera`` and back.

A glTF camera looks along its node's -Z with +Y up, which is OpenGL's eye frame, so an imported
camera is a ``Camera`` with placement "matrix" and an identity pose under its node's
``Transform``: the node places it.  ``perspective``: ``yfov`` (radians) to ``fovy`` (degrees),
``aspectRatio`` to ``aspect`` (absent: the viewport's), ``znear`` / ``zfar`` to ``near`` / ``far``;
an infinite ``zfar`` (absent) becomes ``far_hint`` (the reader passes a distance that holds
the scene) or 1000 ``znear``, with a note.  ``orthographic``: ``xmag`` / ``ymag`` (half-widths)
to ``left = -xmag``, ``right = xmag``, ``bottom = -ymag``, ``top = ymag``, as three.js reads them.

Export gives the camera dict and the camera's pose (camera-to-parent, the glTF node's matrix).
An asymmetric ``glFrustum`` camera and an extra projection call sequence have no glTF form:
the first is written as the symmetric perspective of the same vertical extent, the second is
left out, each with a note.
"""

from __future__ import annotations

import math

import numpy as np

from ..scene import Camera

__all__ = ["camera_from_gltf", "camera_to_gltf"]


def _num(d: dict, key: str, where: str, *, default=None, positive=True) -> float:
    v = d.get(key, default)
    if v is None:
        raise ValueError(f"{where}.{key}: missing")
    try:
        v = float(v)
    except (TypeError, ValueError):
        raise ValueError(f"{where}.{key}: {v!r} is not a number") from None
    if not math.isfinite(v) or (positive and v <= 0):
        raise ValueError(f"{where}.{key}: {v!r} must be a finite number above 0")
    return v


def camera_from_gltf(cam: dict, name: str, *, where: str = "camera",
                     far_hint: float | None = None) -> tuple[Camera, list[str]]:
    """A ``Camera`` for the glTF camera dict ``cam`` and one-line notes; raises ``ValueError``
    naming ``where`` for a bad value (near 0, far not beyond near, an unknown type)."""
    kind = cam.get("type")
    notes: list[str] = []
    if kind == "perspective":
        p = cam.get("perspective")
        if not isinstance(p, dict):
            raise ValueError(f"{where}.perspective: missing")
        w = f"{where}.perspective"
        yfov = _num(p, "yfov", w)
        if yfov >= math.pi:
            raise ValueError(f"{w}.yfov: {yfov:g} radians is not below pi")
        near = _num(p, "znear", w)
        if p.get("zfar") is None:
            far = max(far_hint or 0.0, near * 1000.0)
            notes.append(f"{w}: an infinite far plane is drawn with far = {far:g}")
        else:
            far = _num(p, "zfar", w)
        aspect = _num(p, "aspectRatio", w) if p.get("aspectRatio") is not None else None
        if far <= near:
            raise ValueError(f"{w}: zfar {far:g} must be beyond znear {near:g}")
        out = Camera(name, projection="perspective", fovy=math.degrees(yfov), aspect=aspect,
                     near=near, far=far)
    elif kind == "orthographic":
        o = cam.get("orthographic")
        if not isinstance(o, dict):
            raise ValueError(f"{where}.orthographic: missing")
        w = f"{where}.orthographic"
        xmag, ymag = _num(o, "xmag", w, positive=False), _num(o, "ymag", w, positive=False)
        if xmag == 0 or ymag == 0:
            raise ValueError(f"{w}: xmag and ymag must not be 0")
        near = _num(o, "znear", w, positive=False)
        far = _num(o, "zfar", w)
        if near < 0 or far <= near:
            raise ValueError(f"{w}: need 0 <= znear < zfar, got {near:g} and {far:g}")
        out = Camera(name, projection="orthographic", left=-xmag, right=xmag, bottom=-ymag,
                     top=ymag, near=near, far=far)
    else:
        raise ValueError(f"{where}.type: {kind!r} is not perspective or orthographic")
    out.pose = np.eye(4)
    return out, notes


def camera_to_gltf(camera: Camera, aspect: float | None = None) -> tuple[dict, np.ndarray, list[str]]:
    """The glTF camera dict for ``camera`` (``aspect`` stands in for a camera that follows the
    viewport only where glTF needs one: it does not), its pose, and one-line notes."""
    notes = []
    name = camera.name
    if camera.projection == "orthographic":
        out = {"type": "orthographic", "name": name,
               "orthographic": {"xmag": 0.5 * (camera.right - camera.left) or 1.0,
                                "ymag": 0.5 * (camera.top - camera.bottom) or 1.0,
                                "znear": max(float(camera.near), 0.0), "zfar": float(camera.far)}}
        if abs(camera.right + camera.left) > 1e-9 or abs(camera.top + camera.bottom) > 1e-9:
            notes.append(f"camera {name!r}: an off-centre orthographic view is written centred")
    else:
        if camera.projection == "frustum":
            fovy = 2.0 * math.degrees(math.atan(0.5 * (camera.top - camera.bottom) / camera.near))
            a = (camera.right - camera.left) / (camera.top - camera.bottom)
            notes.append(f"camera {name!r}: glFrustum is written as a symmetric perspective")
        else:
            fovy, a = float(camera.fovy), camera.aspect
        p = {"yfov": math.radians(fovy), "znear": float(camera.near), "zfar": float(camera.far)}
        if a:
            p["aspectRatio"] = float(a)
        out = {"type": "perspective", "name": name, "perspective": p}
    if camera.extra_projection:
        notes.append(f"camera {name!r}: its extra projection calls have no glTF form (left out)")
    return out, np.array(camera.pose, dtype=np.float64), notes
