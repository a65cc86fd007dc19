"""The main window's actions and menus (each action's shortcut is listed in Help > Keyboard)."""

from __future__ import annotations

from PySide6.QtCore import Qt
from PySide6.QtGui import QAction, QActionGroup, QKeySequence

from renderer.examples import EXAMPLES
from renderer.examples_shapes import SHAPES, make_shape
from renderer.geometry import PRIMITIVES
from renderer.scene import (
    CSG,
    Camera,
    Geometry,
    Group,
    Light,
    Material,
    RenderState,
    Switch,
    Texture,
    Transform,
)
from renderer.scene.csg import OPERATIONS

from . import csg_jobs, normals_menu
from .fileops import example_tip

__all__ = ["build_menus", "NODE_FACTORIES", "CSG_OPERATIONS"]

CSG_OPERATIONS = OPERATIONS  # (renderer.scene.csg)

NODE_FACTORIES = {
    "Group": lambda: Group("Group"),
    "Transform": lambda: Transform(name="Transform"),
    "Material": lambda: Material("Material"),
    "Texture": lambda: Texture("Texture"),
    "Point light": lambda: Light("Point light", position=(2, 3, 4, 1)),
    "Spot light": lambda: Light(
        "Spot light", position=(0, 3, 3, 1), spot_direction=(0, -1, -1), spot_cutoff=30, spot_exponent=8
    ),
    "Directional light": lambda: Light("Directional light", position=(1, 1, 1, 0)),
    "Ambient light": lambda: _ambient(),
    "Camera": lambda: Camera("Camera", eye=(0, 0, 5)),
    "Switch": lambda: Switch("Switch"),
    "Render state": lambda: RenderState("Render state"),
}


def _add(win, node) -> None:
    """Add ``node`` where the window adds nodes (``MainWindow.add_node``), except that with a
    CSG node selected it goes under it, as one more operand: a CSG node is drawn as a
    geometry, and nodes are otherwise added beside a geometry."""
    current = win.selection.current_node(win.doc.scene)
    if not isinstance(current, CSG):
        win.add_node(node)
        return
    path = tuple(win.selection.current)
    try:
        win.doc.add_node(current, node)
    except ValueError as exc:
        win.status(str(exc))
        return
    win.selection.set([path + (node.id,)])


def _ambient():
    light = Light("Ambient light")
    light.set_kind("ambient")
    return light


def _act(win, menu, text, slot, shortcut=None, checkable=False, checked=False, tip=None):
    a = QAction(text, win)
    if shortcut:
        a.setShortcut(QKeySequence(shortcut))
    if checkable:
        a.setCheckable(True)
        a.setChecked(checked)
        a.toggled.connect(slot)
    else:
        a.triggered.connect(lambda _=False: slot())
    if tip:
        a.setStatusTip(tip)
    menu.addAction(a)
    win.shortcut_list.append((text.replace("&", ""), keys_of(a)))
    return a


def pressable(seq: QKeySequence) -> bool:
    """Whether a user can press ``seq`` on an ordinary keyboard.  A standard key's bindings
    include X11's dedicated Redo, Undo, Copy ... keys, named by a bare word ("Redo"): listed
    next to Ctrl+Shift+Z it reads as if one typed the word.  Single keys (F, Home, F1, Del)
    and anything with a modifier are pressable."""
    if seq.isEmpty():
        return False
    for i in range(seq.count()):
        combo = seq[i]
        if combo.keyboardModifiers() == Qt.NoModifier and (
            combo.key() == Qt.Key_Help or combo.key().value >= Qt.Key_Back.value
        ):
            return False
    return True


def keys_of(action) -> str:
    """Every shortcut of ``action`` a user can press (a standard key such as Redo may have
    several: Ctrl+Shift+Z, Ctrl+Y)."""
    return ", ".join(k.toString() for k in action.shortcuts() if pressable(k))


def _choices(win, menu, actions, title, key, default, options) -> None:
    """A submenu of exclusive choices for display override ``key`` (None: the default, no
    override); each action is ``actions[f"{key}_{value or default}"]``."""
    sub = menu.addMenu(title)
    grp = QActionGroup(win)
    for opt, label in options:
        act = sub.addAction(label, lambda o=opt: win.set_override(key, o))
        act.setCheckable(True)
        act.setChecked(opt is None)
        grp.addAction(act)
        actions[f"{key}_{opt or default}"] = act


def build_menus(win) -> dict:
    mb = win.menuBar()
    a = {}
    # File ------------------------------------------------------------------------------------
    m = mb.addMenu("&File")
    a["new"] = _act(win, m, "&New", win.new_document, QKeySequence.New)
    a["open"] = _act(win, m, "&Open...", win.open_dialog, QKeySequence.Open)
    ex = m.addMenu("Open &example")
    ex.setToolTipsVisible(True)
    for key, example in EXAMPLES.items():
        act = ex.addAction(f"{key}: {example.title}", lambda k=key: win.open_example(k))
        act.setToolTip(example_tip(key))  # which example of the course this is
        act.setStatusTip(example_tip(key))
    win.example_menu = ex
    win.recent_menu = m.addMenu("Open &recent")
    a["save"] = _act(win, m, "&Save", win.save, QKeySequence.Save)
    a["save_as"] = _act(win, m, "Save &as...", win.save_as, QKeySequence.SaveAs)
    m.addSeparator()
    a["import"] = _act(win, m, "&Import...", win.import_dialog, "Ctrl+I")
    a["export"] = _act(win, m, "&Export...", win.export_dialog, "Ctrl+E")
    a["screenshot"] = _act(win, m, "Save screens&hot...", win.screenshot_dialog, "Ctrl+Shift+P")
    m.addSeparator()
    a["quit"] = _act(win, m, "&Quit", win.close, QKeySequence.Quit)
    # Edit ------------------------------------------------------------------------------------
    m = mb.addMenu("&Edit")
    undo = win.doc.undo_stack.createUndoAction(win, "&Undo")
    undo.setShortcut(QKeySequence.Undo)
    redo = win.doc.undo_stack.createRedoAction(win, "&Redo")
    ctrl_y = QKeySequence("Ctrl+Y")  # a second redo key everywhere, as in most editors
    redo.setShortcuts([k for k in QKeySequence.keyBindings(QKeySequence.Redo) if k != ctrl_y] + [ctrl_y])
    m.addAction(undo)
    m.addAction(redo)
    win.shortcut_list += [("Undo", keys_of(undo)), ("Redo", keys_of(redo))]
    a["undo"], a["redo"] = undo, redo
    m.addSeparator()
    add = m.addMenu("&Add")
    for name, make in NODE_FACTORIES.items():
        add.addAction(name, lambda make=make: _add(win, make()))
    prim = add.addMenu("&Geometry")
    for name in PRIMITIVES:
        prim.addAction(name.replace("_", " "),
                       lambda n=name: _add(win, Geometry(n, n.replace("_", " ").capitalize())))
    csg = add.addMenu("&CSG")  # the course's 2.3: a Union, Intersection or Difference node
    for op in CSG_OPERATIONS:
        csg.addAction(op.capitalize(), lambda op=op: _add(win, CSG(op, op.capitalize())))
    win.csg_jobs = csg_jobs.install(win)  # big CSG results are evaluated in the background
    shapes = add.addMenu("&Shape (glBegin)")  # the course's 1.3.1: a vertex list and a draw mode
    for label in [k for k in SHAPES if k.startswith("GL_")]:
        shapes.addAction(label, lambda k=label: _add(win, make_shape(k)))
    win.shape_menu = shapes
    win.add_menu = add
    a["delete"] = _act(win, m, "&Delete", win.delete_selected, QKeySequence.Delete)
    a["duplicate"] = _act(win, m, "D&uplicate", win.duplicate_selected, "Ctrl+D")
    a["instance"] = _act(
        win,
        m,
        "&Instance under the last selected",
        win.instance_selected,
        "Ctrl+L",
        tip="share the first selected node under the last selected one (a DAG)",
    )
    a["unique"] = _act(win, m, "Make uni&que", win.make_unique_selected, "Ctrl+U")
    a["rename"] = _act(win, m, "Re&name", win.tree.edit_current, "F2")
    normals_menu.add_edit_menu(win, m, a, _act)  # recompute / flip normals (course 1.6)
    # View ------------------------------------------------------------------------------------
    m = mb.addMenu("&View")
    vp = win.viewport
    a["frame_sel"] = _act(win, m, "Frame &selected", vp.frame_selection, "F")
    a["frame_all"] = _act(win, m, "Frame &all", vp.frame_all, "Home")
    a["reset_view"] = _act(win, m, "&Reset view", vp.reset_view, "Ctrl+R")
    pre = m.addMenu("&Preset")
    for name, key in (
        ("front", "1"),
        ("back", "Ctrl+1"),
        ("right", "3"),
        ("left", "Ctrl+3"),
        ("top", "7"),
        ("bottom", "Ctrl+7"),
    ):
        pre.addAction(f"{name.capitalize()}\t{key}", lambda n=name: vp.set_preset(n))
        win.shortcut_list.append((f"View {name}", key))
    proj = m.addMenu("Pro&jection")
    g = QActionGroup(win)
    for kind in ("perspective", "orthographic", "frustum"):
        act = proj.addAction(kind.capitalize(), lambda k=kind: vp.set_projection(k))
        act.setCheckable(True)
        act.setChecked(kind == "perspective")
        g.addAction(act)
    win.projection_group = g
    a["look"] = look = QAction("Look through the scene's camera", win)
    look.setCheckable(True)
    look.setShortcut(QKeySequence("Ctrl+0"))
    look.triggered.connect(win.look_through_active)
    m.addAction(look)
    win.shortcut_list.append(("Look through the scene's camera (or leave it)", keys_of(look)))
    vp.view_changed.connect(win.refresh_look_action)
    a["view_camera"] = _act(win, m, "View &camera settings...", win.show_view_camera, "Ctrl+K")
    a["fly"] = _act(win, m, "&Fly mode", lambda: vp.set_fly(not vp.fly), "Shift+F")
    m.addSeparator()
    a["grid"] = _act(win, m, "&Grid", win.set_grid, "G", checkable=True, checked=True)
    a["axes"] = _act(win, m, "A&xes", win.set_axes, "Shift+X", checkable=True, checked=True)
    for title, key, options in (
        ("Polygon &mode", "polygon_mode", ("fill", "line", "point")),
        ("S&hading", "shading", ("flat", "gouraud", "phong")),
        ("&Culling", "cull", ("none", "back", "front")),
    ):
        sub = m.addMenu(title)
        grp = QActionGroup(win)
        for opt in (None,) + options:
            act = sub.addAction(
                "as the scene says" if opt is None else opt, lambda k=key, o=opt: win.set_override(k, o)
            )
            act.setCheckable(True)
            act.setChecked(opt is None)
            grp.addAction(act)
    # the texture debug views (renderer/gl/features/texture.py): which mip level is sampled
    # where (each level tinted its own colour), and texels per pixel (blue magnified, red minified)
    _choices(win, m, a, "&Texture debug", "texture_debug", "off",
             ((None, "off"), ("levels", "mip &levels (each level its own colour)"),
              ("texel_ratio", "&texels per pixel (blue < 1 < red)")))
    # hidden-surface removal (the course's 2.6): the z-buffer, or the painter's algorithm
    # (depth test off) by depth sort or in BSP order, or the three side by side (figure 2.12)
    _choices(win, m, a, "&Hidden surfaces", "hidden_surface", "zbuffer",
             ((None, "&z-buffer (depth test)"), ("depth_sort", "painter: &depth sort"),
              ("bsp", "painter: &BSP order"), ("compare", "&compare the three side by side")))
    # view-frustum culling through the bounding-volume hierarchy (the course's 2.4)
    a["culling"] = _act(win, m, "Frustum c&ulling", win.set_culling, checkable=True, checked=True,
                        tip="skip what lies outside the view (whole subtrees, by their bounding volumes)")
    a["freeze_culling"] = _act(win, m, "&Freeze culling", win.set_freeze_culling, "Shift+C",
                               checkable=True, checked=False,
                               tip="keep what this camera culls while you orbit away to look at it")
    # the depth buffer as an image (figure 2.11)
    _choices(win, m, a, "Depth &buffer", "depth_view", "off",
             ((None, "off (colours)"), ("raw", "&raw window depth (0 near, 1 far)"),
              ("linear", "&linearised distance (near to far)")))
    # -- bounding volumes (issue 10, course 2.4): the same state as the Spatial dock's "show"
    sub = m.addMenu("Bounding &volumes")
    grp = QActionGroup(win)
    def show_volumes(kind):
        win.spatial.set_kind(kind)
        if kind != "off":  # the dock has the depth to show them at
            win.show_spatial()

    for opt, label in (("off", "off"), ("box", "&boxes"), ("sphere", "&spheres")):
        act = sub.addAction(label, lambda o=opt: show_volumes(o))
        act.setCheckable(True)
        act.setChecked(opt == win.spatial.volume_kind)
        grp.addAction(act)
        a[f"volumes_{opt}"] = act
    win.spatial.kind_actions = {k: a[f"volumes_{k}"] for k in ("off", "box", "sphere")}
    if "culling" in a:  # the panel's check boxes and View > Frustum / Freeze culling agree
        win.spatial.bind_culling_actions(a["culling"], a.get("freeze_culling"))
    sub.addSeparator()
    a["spatial_panel"] = _act(win, sub, "Spatial &panel (culling, depth, last pick)", win.show_spatial)
    # -- end of bounding volumes
    normals_menu.add_view_menu(win, m, a)  # normals as lines (course 1.6)
    a["depth"] = _act(
        win,
        m,
        "&Depth test",
        lambda on: win.set_override("depth_test", None if on else False),
        checkable=True,
        checked=True,
    )
    m.addSeparator()
    a["ctm"] = _act(win, m, "CTM &inspector", win.toggle_ctm, "F1")
    # -- the vector and frame calculator (issue 11, item 8; course 1.4)
    a["calculator"] = _act(win, m, "Vector and frame &calculator", win.show_calculator,
                           tip="dot, cross, angle, matrix product, inverse, change of frame, from the "
                           "selected node; the camera's UVN frame")
    a["camera_frame"] = _act(win, m, "Camera &UVN frame", lambda: win.show_calculator("Camera frame"),
                             tip="u, v, n and T_view = R T of the camera the view is drawn with")
    # -- end of the calculator
    m.addSeparator()
    docks = m.addMenu("&Panels")
    for d in win.docks:
        docks.addAction(d.toggleViewAction())
    a["reset_layout"] = _act(win, m, "Reset &layout", win.reset_layout)
    # Help ------------------------------------------------------------------------------------
    m = mb.addMenu("&Help")
    a["shortcuts"] = _act(win, m, "&Keyboard and mouse", win.show_shortcuts, "Ctrl+F1")
    a["about_examples"] = _act(win, m, "About the &examples", win.show_examples_help,
                               tip="each example and the course section (and figure) it comes from")
    a["course_programs"] = _act(win, m, "Course &programs", win.show_course_programs,
                                tip="what the course's Examples 2, 3, 3a and 4 print, and the "
                                    "open scene's traversal (depth first, breadth first)")
    a["about"] = _act(win, m, "&About Frustum", win.show_about)
    ctx = [win.add_menu, None, a["rename"], a["duplicate"], a["instance"], a["unique"], None, a["delete"]]
    win.tree.context_actions = ctx
    return a
