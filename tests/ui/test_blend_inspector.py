"""Blending through the inspector: the RenderState panel's blend check box and blend preset
menu edit the node through the undo stack (one step each, named after the node), the viewport
shows the object see-through, and undo puts the node and the picture back."""

import os

import numpy as np
import pytest

from renderer.scene import Geometry, Material, RenderState, Transform

pytestmark = pytest.mark.skipif(not os.environ.get("DISPLAY"), reason="needs an X display (xvfb-run)")


def _glass(win):
    """A RenderState over a big red ball in front of the camera's view of Example 6."""
    rs = RenderState("Glass state")
    win.add_node(rs)
    t = Transform(translation=(0.0, 0.0, 2.0))
    win.doc.add_node(rs, t)
    win.doc.add_node(t, Geometry("sphere", "Glass ball", params={"radius": 1.5},
                                 material=Material("glass", diffuse=(0.9, 0.1, 0.1, 0.3))))
    win.selection.set([tuple(n.id for n in win.doc.scene.paths(rs)[0])])
    return rs


def _grab(win):
    """The viewport's colour buffer as the window shows it: RGB, its alpha ignored.  (Qt marks
    the grab premultiplied; a blended pixel's alpha is below its colour, so converting the image
    would divide by alpha and wrap; the pixels are reinterpreted instead.)"""
    from PySide6.QtGui import QImage

    win.viewport.repaint()
    img = win.viewport.grabFramebuffer().convertToFormat(QImage.Format_ARGB32_Premultiplied)
    raw = QImage(img.constBits(), img.width(), img.height(), img.bytesPerLine(), QImage.Format_RGB32)
    rgb = raw.convertToFormat(QImage.Format_RGB888)
    h, w = rgb.height(), rgb.width()
    return np.frombuffer(rgb.constBits(), np.uint8).reshape(h, rgb.bytesPerLine())[:, :w * 3].reshape(
        h, w, 3).copy()


def _changed(a, b):
    return (np.abs(a.astype(int) - b.astype(int)).max(axis=2) > 12).mean()


def test_blend_set_in_the_inspector_and_undone(qtbot, win):
    rs = _glass(win)
    qtbot.wait(20)
    panel = win.inspector.panel
    assert panel.node is rs
    opaque = _grab(win)
    blend_box = panel.rows["blend"][1].check
    assert rs.blend is None
    blend_box.click()  # (inherit) -> on
    qtbot.wait(20)
    assert rs.blend is True
    stack = win.doc.undo_stack
    assert "Glass state" in stack.text(stack.count() - 1)
    # on with OpenGL's factors (one, zero) the ball still looks opaque: it is drawn last, though
    assert _changed(_grab(win), opaque) < 0.002
    panel.blend_preset.activated.emit(_preset("translucent (src alpha, 1 - src alpha)"))
    qtbot.wait(20)
    assert (rs.blend_src, rs.blend_dst) == ("src_alpha", "one_minus_src_alpha")
    assert panel.rows["blend_src"][1].combo.currentText() == "src alpha"  # the rows refreshed
    assert "blending: translucent" in stack.text(stack.count() - 1)
    see_through = _grab(win)
    assert _changed(see_through, opaque) > 0.02
    o, t = opaque.astype(int), see_through.astype(int)
    red = (o[..., 0] > o[..., 1] + 60) & (o[..., 0] > o[..., 2] + 60)  # the opaque red ball
    assert red.mean() > 0.02
    dominance = lambda im: (im[..., 0] - im[..., 1:].max(axis=2))[red].mean()  # noqa: E731
    assert dominance(t) < 0.7 * dominance(o)  # 30% red over what is behind: far less red
    assert (np.abs(t - o).max(axis=2)[~red] > 12).mean() < 0.01  # only the ball changed
    stack.undo()  # the preset, one step
    qtbot.wait(20)
    assert (rs.blend, rs.blend_src, rs.blend_dst) == (True, None, None)
    stack.undo()  # the check box
    qtbot.wait(20)
    assert rs.blend is None
    assert win.inspector.panel.rows["blend"][1].check.checkState().name == "PartiallyChecked"
    assert _changed(_grab(win), opaque) < 0.002
    stack.redo()
    stack.redo()
    qtbot.wait(20)
    assert _changed(_grab(win), see_through) < 0.002


def test_scene_settings_offer_the_blend_fields_and_presets(qtbot, win):
    win.selection.clear()
    qtbot.wait(20)
    panel = win.inspector.panel
    for name in ("blend", "blend_src", "blend_dst", "blend_color", "alpha_test", "alpha_ref",
                 "depth_write"):
        assert name in panel.rows
    panel.blend_preset.activated.emit(_preset("additive (one, one)"))
    qtbot.wait(20)
    s = win.doc.scene.settings
    assert (s.blend, s.blend_src, s.blend_dst) == (True, "one", "one")
    win.doc.undo_stack.undo()
    assert (s.blend, s.blend_src, s.blend_dst) == (False, "one", "zero")


def _preset(label):
    """The preset menu's index of ``label`` (its first item is "choose...")."""
    from renderer.scene.state import BLEND_PRESETS

    return 1 + list(BLEND_PRESETS).index(label)


def test_the_preset_box_shows_the_preset_the_factors_match(qtbot, win):
    """It always read "choose...", even for src alpha / one minus src alpha."""
    rs = _glass(win)
    qtbot.wait(20)
    panel = win.inspector.panel
    assert panel.node is rs and panel.blend_preset.currentText() == "off (one, zero)"
    win.doc.edit(rs, lambda n: n.set_fields(blend=True, blend_src="src_alpha",
                                            blend_dst="one_minus_src_alpha"), "glass")
    qtbot.waitUntil(lambda: win.inspector.panel.blend_preset.currentText().startswith("translucent"),
                    timeout=3000)
    win.doc.edit(rs, lambda n: n.set_fields(blend_dst="dst_alpha"), "odd")
    qtbot.waitUntil(lambda: win.inspector.panel.blend_preset.currentText() == "custom", timeout=3000)
