"""The viewport's normals overlay and the normals edits of the selected geometry (course 1.6).

``NormalsView`` hosts ``renderer.normals_overlay.NormalsOverlay`` as one of the viewport's
``extra_overlays``: vertex or face normals (or none), ``fraction`` of the scene's bounding
radius long (so they read the same on a unit cube and on a 100-unit model), for every drawn
geometry or only the selected nodes' subtrees.

``set_normals`` edits the normals fields of several geometries (recompute by a method, a crease
angle, flip) as ONE undo step: one ``EditNode`` per geometry inside an undo macro; a refused
value changes none of them.
"""

from __future__ import annotations

from renderer.normals_overlay import KINDS, NormalsOverlay
from renderer.scene import CSG, Geometry, fields_of

__all__ = ["NormalsView", "LENGTHS", "target_geometries", "set_normals"]

LENGTHS = (0.02, 0.05, 0.1, 0.2)  # of the scene's bounding radius


class NormalsView:
    """What the normals overlay shows in ``viewport`` (``kind``, ``fraction``, ``selected_only``)."""

    def __init__(self, viewport, selection):
        self.viewport, self.selection = viewport, selection
        self.overlay = NormalsOverlay()
        self.kind = "off"
        self.fraction = 0.05
        self.selected_only = False
        viewport.extra_overlays.append(self.overlay_scene)

    def set_kind(self, kind: str) -> None:
        if kind not in KINDS:
            raise ValueError(f"normals: kind {kind!r} must be one of {', '.join(KINDS)}")
        self.kind = kind
        self.viewport.update()

    def set_fraction(self, fraction: float) -> None:
        f = float(fraction)
        if not (0.0 < f <= 1.0):
            raise ValueError(f"normals: length {fraction!r} must be in (0, 1] of the scene's size")
        self.fraction = f
        self.viewport.update()

    def set_selected_only(self, on: bool) -> None:
        self.selected_only = bool(on)
        self.viewport.update()

    def length(self, scene) -> float:
        """The lines' length in world units: ``fraction`` of the scene's bounding radius."""
        sphere = scene.bounding_sphere() if scene is not None else None
        r = float(sphere[1]) if sphere is not None else 1.0
        return self.fraction * (r if r > 0 else 1.0)

    def overlay_scene(self):
        """This frame's overlay Scene (the viewport calls it), or None when nothing is shown."""
        scene = self.viewport.scene
        if self.kind == "off" or scene is None:
            if not self.overlay.empty:
                self.overlay.set_view("off")
                self.overlay.update(None)
            return None
        only = {p[-1] for p in self.selection.paths} if self.selected_only else None
        self.overlay.set_view(self.kind, self.length(scene))
        self.overlay.update(scene, only)
        return None if self.overlay.empty else self.overlay.scene


def target_geometries(scene, nodes) -> list:
    """The geometry the normals edits apply to: ``nodes`` that are geometry and the geometry
    below the others (each once, in order); a CSG node's result and a Shape's vertices are not
    edited (``Geometry.takes_normals``)."""
    out, seen = [], set()
    stack = list(reversed(list(nodes)))
    while stack:
        n = stack.pop()
        if n.id in seen:
            continue
        seen.add(n.id)
        if isinstance(n, Geometry) and n.takes_normals:
            out.append(n)
        if not isinstance(n, CSG):
            stack.extend(reversed(n.children))
    return out


def set_normals(editor, undo_stack, geometries, values: dict, text: str) -> int:
    """Set the normals ``values`` (``normals``, ``crease_angle``, ``flip_normals``) on every
    geometry in ``geometries`` as one undo step named ``text``; returns how many changed.
    ``flip_normals`` may be ``"toggle"``: each geometry's own setting reversed."""
    geoms = [g for g in geometries if _differs(g, values)]
    if not geoms:
        return 0
    known = fields_of(Geometry)
    for k, v in values.items():  # validate before anything is applied
        if k not in ("normals", "crease_angle", "flip_normals"):
            raise ValueError(f"normals: {k!r} is not a normals setting of a geometry")
        if not (k == "flip_normals" and v == "toggle"):
            known[k].check(v, f"Geometry {k}")
    undo_stack.beginMacro(text)
    try:
        for g in geoms:
            vals = {k: (not g.flip_normals if v == "toggle" else v) for k, v in values.items()}
            editor.set_fields(g, vals, f"{text}: {g.name}")
    finally:
        undo_stack.endMacro()
    return len(geoms)


def _differs(g, values) -> bool:
    return any(v == "toggle" or getattr(g, k) != v for k, v in values.items())
