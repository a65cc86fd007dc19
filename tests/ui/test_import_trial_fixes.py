"""What the new-user trial of import and export found (issue 12), each fixed and checked as a
person would meet it: File > Open takes a glTF, imports land at the root and leave the view
alone when they are in sight, file dialogs start where the user last was, an imported glTF
material shows its PBR origin, and a Frustum-written glTF's summary counts its materials."""

import json

import pytest
from PySide6.QtCore import QTimer
from PySide6.QtWidgets import QApplication, QFileDialog

from renderer.examples import build_example
from renderer.interchange.gltf_write import write_gltf

pytestmark = pytest.mark.timeout(120)


def _glb(tmp_path, key="6"):
    path = tmp_path / f"ex{key}.glb"
    write_gltf(build_example(key), path)
    return path


def _a_trimesh_glb(tmp_path):
    import trimesh

    box = trimesh.creation.box((1.0, 1.0, 1.0))
    box.visual = trimesh.visual.TextureVisuals(material=trimesh.visual.material.PBRMaterial(
        baseColorFactor=(200, 30, 30, 255), metallicFactor=0.8, roughnessFactor=0.3))
    s = trimesh.Scene()
    s.add_geometry(box, node_name="RedBox", geom_name="BoxMesh")
    path = tmp_path / "theirs.glb"
    s.export(path)
    return path


def test_file_open_offers_and_opens_gltf_as_a_new_scene(qtbot, win, tmp_path):
    from app.fileops import OPEN_FILTER

    assert "*.glb" in OPEN_FILTER and "*.gltf" in OPEN_FILTER and "*.obj" in OPEN_FILTER
    path = _a_trimesh_glb(tmp_path)
    assert win.open_file(str(path), ask=False)
    names = [n.name for n in win.doc.scene.nodes]
    assert "RedBox" in names and win.doc.path is None  # unsaved: Save asks for a .json
    assert "theirs.glb" in win.windowTitle()
    assert win.last_error is None


def test_an_import_in_sight_leaves_the_view_and_lands_at_the_root(qtbot, win, tmp_path):
    vp = win.viewport
    before = vp.view_projection()[0].copy()  # (the projection's near/far follow the scene)
    win.import_model(str(_a_trimesh_glb(tmp_path)))  # a unit box at the origin: in sight
    qtbot.waitUntil(lambda: any(n.name == "RedBox" for n in win.doc.scene.nodes), timeout=20000)
    qtbot.wait(50)
    assert (vp.view_projection()[0] == before).all()
    node = next(n for n in win.doc.scene.nodes if n.name == "theirs")
    assert node.parents == (win.doc.scene.root,)


def test_file_dialogs_start_in_the_folder_last_used(qtbot, win, tmp_path):
    seen = []

    def look():
        dlg = next((w for w in QApplication.topLevelWidgets()
                    if isinstance(w, QFileDialog) and w.isVisible()), None)
        if dlg is None:
            QTimer.singleShot(50, look)
            return
        seen.append(dlg.directory().absolutePath())
        dlg.reject()

    folder = tmp_path / "models"
    folder.mkdir()
    assert win.export_to(folder / "out.glb")
    QTimer.singleShot(50, look)
    win.actions["import"].trigger()
    assert seen == [str(folder)]


def test_an_imported_gltf_material_shows_its_pbr_values(qtbot, win, tmp_path):
    from tests.support.clicks import select_in_tree
    from widgets.panels.geometry import MaterialPanel

    win.import_model(str(_a_trimesh_glb(tmp_path)))
    qtbot.waitUntil(lambda: any(n.name == "RedBox" for n in win.doc.scene.nodes), timeout=20000)
    geo = next(n for n in win.doc.scene.nodes if n.kind == "geometry" and n.name == "BoxMesh")
    mat = geo.material  # (glTF materials are the geometry's own: its panel shows them)
    assert json.loads(mat.pbr)["metallicFactor"] == pytest.approx(0.8)
    select_in_tree(qtbot, win, geo)
    qtbot.wait(50)
    panel = next(p for p in win.inspector.findChildren(MaterialPanel) if p.node is mat)
    text = panel.pbr_note.text()
    assert "metallic 0.8" in text and "roughness 0.3" in text and "unchanged" in text
    panel.editor.set_fields(mat, {"diffuse": (0.1, 0.9, 0.1, 1.0)}, "edit")  # (an undo step)
    qtbot.wait(50)
    assert "edited since" in panel.pbr_note.text()


def test_a_frustum_gltf_summary_counts_its_materials(tmp_path):
    from renderer.interchange.gltf_read import read_gltf

    summary = read_gltf(_glb(tmp_path, "6")).summary
    assert summary.materials == 3, summary.line()
