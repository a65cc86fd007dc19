"""The normals menus (course 1.6; issue 11 item 6): Edit > Normals recomputes or flips the
normals of the selected geometry (one undo step for the whole selection), View > Normals shows
them as lines in the viewport (``widgets.normals_tools``)."""

from __future__ import annotations

from PySide6.QtGui import QActionGroup

from widgets.normals_tools import LENGTHS, NormalsView, set_normals, target_geometries

__all__ = ["add_edit_menu", "add_view_menu", "RECOMPUTE"]

# (value of Geometry.normals, menu text)
RECOMPUTE = (
    ("average", "&Average of the faces (equation 1.80)"),
    ("area", "A&rea weighted"),
    ("angle", "An&gle weighted"),
    ("face", "&Face normals (flat)"),
    ("as built", "As &built (the mesh's own)"),
    ("auto", "A&uto (1.80 for the course sphere, else as built)"),
)
CREASES = (30.0, 45.0, 60.0, 90.0, 180.0)


def _edit(win, values: dict, text: str) -> None:
    scene = win.doc.scene
    geoms = target_geometries(scene, win.selection.nodes(scene))
    if not geoms:
        win.status("Normals: select a geometry (or a group with geometry below it) first")
        return
    try:
        n = set_normals(win.doc, win.doc.undo_stack, geoms, values, text)
    except ValueError as exc:
        win.status(str(exc))
        return
    what = f"{n} geometr{'y' if n == 1 else 'ies'} changed" if n else "nothing to change"
    win.status(f"{text}: {what}")


def _common(geoms, field):
    """The value of ``field`` shared by every geometry in ``geoms``, or None."""
    values = {getattr(g, field) for g in geoms}
    return values.pop() if len(values) == 1 else None


def _show_current(win, methods: dict, creases: dict, flip) -> None:
    """Check the method, crease angle and flip state the selected geometry has (nothing is
    checked where the selection's geometries differ or nothing is selected)."""
    geoms = target_geometries(win.doc.scene, win.selection.nodes(win.doc.scene))
    method, crease = _common(geoms, "normals"), _common(geoms, "crease_angle")
    for value, a in methods.items():
        a.setChecked(value == method)
    for c, a in creases.items():
        a.setChecked(crease is not None and abs(c - crease) < 1e-9)
    flip.setChecked(_common(geoms, "flip_normals") is True)


def add_edit_menu(win, menu, actions: dict, act) -> None:
    """Edit > Normals: recompute by a method, the crease angle, flip; the selected geometry's
    own settings are checked each time the menu opens."""
    sub = menu.addMenu("&Normals")
    sub.setToolTipsVisible(True)
    methods, creases = {}, {}
    for value, label in RECOMPUTE:
        text = "Normals: " + label.replace("&", "").split(" (")[0].lower()
        a = sub.addAction(label, lambda v=value, t=text: _edit(win, {"normals": v}, t))
        a.setCheckable(True)
        methods[value] = actions[f"normals_{value.replace(' ', '_')}"] = a
    crease = sub.addMenu("&Crease angle")
    for c in CREASES:
        a = crease.addAction(f"{c:g} degrees" + (" (all smooth)" if c == 180 else ""),
                             lambda c=c: _edit(win, {"crease_angle": c}, f"Normals: crease angle {c:g}"))
        a.setCheckable(True)
        creases[c] = actions[f"normals_crease_{int(c)}"] = a
    sub.addSeparator()
    flip = actions["flip_normals"] = act(win, sub, "F&lip normals",
                                         lambda: _edit(win, {"flip_normals": "toggle"}, "Flip normals"),
                                         "Ctrl+Shift+N",
                                         tip="turn the selected geometry inside out: normals negated, "
                                             "winding reversed")
    flip.setCheckable(True)
    sub.aboutToShow.connect(lambda: _show_current(win, methods, creases, flip))
    crease.aboutToShow.connect(lambda: _show_current(win, methods, creases, flip))


def add_view_menu(win, menu, actions: dict) -> None:
    """View > Normals: off, vertex or face normals; their length; selected only."""
    win.normals_view = view = NormalsView(win.viewport, win.selection)
    sub = menu.addMenu("&Normals")
    grp = QActionGroup(win)
    for kind, label in (("off", "&off"), ("vertex", "&vertex normals"), ("face", "&face normals")):
        a = sub.addAction(label, lambda k=kind: view.set_kind(k))
        a.setCheckable(True)
        a.setChecked(kind == view.kind)
        grp.addAction(a)
        actions[f"show_normals_{kind}"] = a
    sub.addSeparator()
    lengths = sub.addMenu("&Length")
    lgrp = QActionGroup(win)
    for f in LENGTHS:
        a = lengths.addAction(f"{f * 100:g}% of the scene's size", lambda f=f: view.set_fraction(f))
        a.setCheckable(True)
        a.setChecked(f == view.fraction)
        lgrp.addAction(a)
        actions[f"normals_length_{int(f * 100)}"] = a
    a = sub.addAction("&Selected only")
    a.setCheckable(True)
    a.toggled.connect(view.set_selected_only)
    actions["normals_selected_only"] = a
    win.selection.changed.connect(lambda *_: view.selected_only and win.viewport.update())
