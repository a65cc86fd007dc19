"""Every inspector panel fits the Inspector dock at the default window sizes: no horizontal
scrolling, every visible control inside the viewport (issue 8, item 13)."""

import os

import pytest
from PySide6.QtCore import Qt
from PySide6.QtWidgets import QAbstractSpinBox, QComboBox, QLineEdit, QPushButton, QSlider, QWidget

from renderer.scene import Camera, Geometry, Light, Material, RenderState, Texture, Transform

SHOTS = os.environ.get("FRUSTUM_PANEL_SHOTS")  # a folder: save a PNG of every panel there


def _nodes(scene):
    def first(pred):
        return next(n for n in scene.nodes if pred(n))

    out = {
        "transform": first(lambda n: type(n) is Transform),
        "geometry": first(lambda n: isinstance(n, Geometry) and n.material is not None),
        "light": first(lambda n: isinstance(n, Light)),
        "perspective": first(lambda n: isinstance(n, Camera)),
    }
    return out


def _add_missing(win):
    """Example 6 has no material node, render state, spot or directional light, no texture:
    add them."""
    doc = win.doc
    root = doc.scene.root
    extra = {
        "material": Material("Material"),
        "camera": Camera("Frustum camera", eye=(0, 0, 5), projection="frustum"),
        "render_state": RenderState("Render state", fog_mode="linear", shading="flat"),
        "spot": Light("Spot", position=(0, 3, 3, 1), spot_direction=(0, -1, -1), spot_cutoff=30,
                      spot_exponent=8),
        "directional": Light("Sun", position=(1, 1, 1, 0)),
        "ortho": Camera("Ortho", eye=(0, 0, 5), projection="orthographic"),
        "texture": Texture("Texture"),
        # every optional row shown: border colour, env colour and combine, all four planes, raw matrix
        "texture_all": Texture("Texture with everything", wrap_s="clamp_to_border",
                               env_mode="combine", texgen_s="object_linear", texgen_t="eye_linear",
                               texgen_r="object_linear", texgen_q="eye_linear",
                               matrix_mode="matrix"),
    }
    for node in extra.values():
        doc.add_node(root, node)
    return extra


def _check_fits(qtbot, win, key):
    insp = win.inspector
    qtbot.wait(30)  # let the layout settle
    if SHOTS:
        os.makedirs(SHOTS, exist_ok=True)
        insp.widget().grab().save(os.path.join(SHOTS, f"{win.width()}-{key}.png"))
        win.grab().save(os.path.join(SHOTS, f"{win.width()}-window-{key}.png"))
    sb = insp.horizontalScrollBar()
    vw = insp.viewport().width()
    assert sb.maximum() == 0, f"{key}: horizontal scroll range {sb.maximum()} (viewport {vw})"
    panel = insp.widget()
    kinds = (QAbstractSpinBox, QComboBox, QLineEdit, QPushButton, QSlider, QWidget)
    for w in panel.findChildren(QWidget):
        if not isinstance(w, kinds) or not w.isVisibleTo(panel) or w.width() == 0:
            continue
        if type(w) is QWidget:
            continue
        left = w.mapTo(insp.viewport(), w.rect().topLeft()).x()
        right = w.mapTo(insp.viewport(), w.rect().topRight()).x()
        assert left >= 0 and right < vw, f"{key}: {type(w).__name__} spans {left}..{right} of {vw}"


@pytest.mark.parametrize("size", [(1280, 800), (1024, 700), (1600, 1000)])
def test_every_panel_fits_the_inspector_dock(qtbot, win, size):
    win.resize(*size)
    win.reset_layout()
    win.resize(*size)
    qtbot.wait(50)
    nodes = _nodes(win.doc.scene)
    nodes.update(_add_missing(win))
    win.inspector.show_node(None)
    _check_fits(qtbot, win, "nothing-selected")
    for key, node in nodes.items():
        win.inspector.show_node(node)
        assert win.inspector.panel is not None
        _check_fits(qtbot, win, key)


def test_panels_reflow_when_the_dock_narrows(qtbot, win):
    """Dragged down to its minimum width, the dock still needs no horizontal scrolling: rows
    wrap their field below the label."""
    win.resize(1280, 800)
    nodes = _nodes(win.doc.scene)
    nodes.update(_add_missing(win))
    dock = win.docks[1]
    win.resizeDocks([dock], [win.inspector.minimumWidth()], Qt.Horizontal)
    qtbot.wait(50)
    assert dock.width() < 300
    for key in ("transform", "spot", "render_state", "geometry", "camera", "texture_all"):
        win.inspector.show_node(nodes[key])
        _check_fits(qtbot, win, f"narrow-{key}")
