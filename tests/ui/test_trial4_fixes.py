"""Fixes from the fourth new-user trial: combo boxes that took the inspector's wheel, the
mip-level legend's level count, importing while looking through a camera, cut-off status-bar
messages, a colour popup that made several undo steps, and the mesh filter's "*.stl_ascii"."""

import os

import pytest
from inspector_helpers import show as _show
from inspector_helpers import wheel as _wheel
from PySide6.QtCore import Qt

from renderer.scene import Texture

pytestmark = pytest.mark.skipif(not os.environ.get("DISPLAY"), reason="needs an X display (xvfb-run)")


def _texture(qtbot, win, **fields):
    tex = Texture("Tex", **fields)
    win.doc.add_node(win.doc.scene.root, tex)
    return tex, _show(qtbot, win, tex)


# 1. combo boxes and the wheel ------------------------------------------------------------------
def _pick_from_popup(qtbot, combo, steps=1):
    """What a person does: click the combo (it opens its popup and takes focus), move down
    ``steps`` rows and press Return in the popup."""
    combo.window().activateWindow()
    qtbot.mouseClick(combo, Qt.LeftButton)
    view = combo.view()
    qtbot.waitUntil(view.isVisible, timeout=2000)
    for _ in range(steps):
        qtbot.keyClick(view, Qt.Key_Down)
    qtbot.keyClick(view, Qt.Key_Return)
    qtbot.waitUntil(lambda: not view.isVisible(), timeout=2000)


def test_a_combo_just_picked_from_leaves_the_wheel_to_the_inspector(qtbot, win):
    tex, panel = _texture(qtbot, win)
    combo = panel.presets
    stack = win.doc.undo_stack
    _pick_from_popup(qtbot, combo)
    picked, n = combo.currentText(), stack.count()
    assert picked != "custom" and n >= 1
    qtbot.waitUntil(combo.hasFocus, timeout=2000)  # the click gave it focus, as in the trial
    for dy in (-120, -120, 120):
        ev = _wheel(combo, dy)
        assert not ev.isAccepted()  # passed on: the scroll area scrolls
    assert combo.currentText() == picked and stack.count() == n


def test_every_inspector_combo_ignores_the_wheel_focused_or_not(qtbot, win):
    from PySide6.QtWidgets import QComboBox

    from renderer.scene import Geometry

    tex, _panel = _texture(qtbot, win, wrap_s="clamp")
    geo = next(n for n in win.doc.scene.nodes if isinstance(n, Geometry))
    seen = 0
    for node in (tex, geo, None):
        combos = [*_show(qtbot, win, node).findChildren(QComboBox)]
        if node is None:
            combos.append(win.view_camera.kind)
        seen += len(combos)
        _check_wheel(combos)
    assert seen >= 10
    assert win.viewport.camera.projection == "perspective"


def _check_wheel(combos):
    win = combos[0].window()
    win.activateWindow()
    for c in combos:
        assert c.focusPolicy() == Qt.StrongFocus, c
        before = c.currentIndex()
        for focused in (False, True):
            if focused:
                c.setFocus(Qt.OtherFocusReason)
            ev = _wheel(c, -120)
            assert not ev.isAccepted() and c.currentIndex() == before, c


def test_the_keyboard_still_steps_a_focused_combo(qtbot, win):
    tex, panel = _texture(qtbot, win)
    combo = panel.ctls["wrap_s"].combo
    win.activateWindow()
    combo.setFocus(Qt.OtherFocusReason)
    qtbot.waitUntil(combo.hasFocus, timeout=2000)
    qtbot.keyClick(combo, Qt.Key_Down)
    assert tex.wrap_s == "clamp"
