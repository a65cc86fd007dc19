"""File > Import... and File > Export... of the main window (and dropped model files).

Import reads any model file ``renderer.interchange.import_scene`` knows on a worker thread
(``app.importer``) behind a progress dialog with Cancel, then adds the subtree into the
selected Group (else at the root, never inside a selected object) as ONE undo command: Ctrl+Z
removes all of it.  A file that is one mesh (an STL, or an OBJ with one part and no material)
adds just that Geometry, as Blender adds one object.  A failure is one line (a dialog and the
status bar) and the document is unchanged; the summary (nodes, meshes, triangles, materials,
textures, lights, cameras, approximated) is one status-bar line and, with the notes about what
was left out, the text of the Import window (non-modal, one window reused).  Importing never
changes the active camera, and moves the view only into a scene that had nothing to see.

Export asks for a file (filters: the export suffixes; "Selected subtree only" when a node is
selected) and calls ``renderer.interchange.export.export_file``; its warnings are shown as
import notes are, a ``ValueError`` is one line.
"""

from __future__ import annotations

import dataclasses
import os
from pathlib import Path

from PySide6.QtCore import Qt
from PySide6.QtWidgets import QCheckBox, QFileDialog, QMessageBox, QProgressDialog

from renderer.interchange.importers import IMPORT_SUFFIXES
from renderer.scene import Geometry

from .commands import AddChild
from .importer import SceneImport

__all__ = ["ImportExportMixin", "IMPORT_FILTER", "EXPORT_FILTERS"]

# (all files too: a model saved under another suffix is refused with the reason)
IMPORT_FILTER = "Models (" + " ".join(f"*{s}" for s in IMPORT_SUFFIXES) + ");;All files (*)"
EXPORT_FILTERS = {  # filter -> the suffix it writes
    "glTF binary (*.glb)": ".glb",
    "glTF with separate .bin and images (*.gltf)": ".gltf",
    "Wavefront OBJ + MTL (*.obj)": ".obj",
    "STL (*.stl)": ".stl",
    "PLY (*.ply)": ".ply",
}


class ImportExportMixin:
    import_box = None  # the Import window (a QMessageBox), once something was imported
    last_import = None  # the ImportedScene last added (for tests and the summary)

    # import ------------------------------------------------------------------------------------
    def import_dialog(self) -> None:
        path, _ = QFileDialog.getOpenFileName(self, "Import", self._last_dir(), IMPORT_FILTER)
        if path:
            self.remember_dir(path)
            self.import_model(path)

    def import_model(self, path) -> SceneImport:
        """Import ``path`` on a worker thread behind a progress dialog that can cancel it."""
        job = SceneImport(str(path), self)
        progress = QProgressDialog(f"Importing {Path(path).name}...", "Cancel", 0, 100, self)
        progress.setWindowTitle("Import")
        progress.setMinimumDuration(300)
        progress.setAutoReset(False)
        progress.setValue(0)
        progress.canceled.connect(job.cancel)
        job.progress.connect(progress.setValue)
        where = tuple(self.import_group_path())  # (where the user asked: several dropped
        # files all go there, not each under the one imported before it)
        job.done.connect(lambda imported, p: self._imported(imported, p, where))
        job.failed.connect(lambda msg: self.show_error("Cannot import", msg))
        job.cancelled_.connect(lambda: self.status(f"Import of {Path(path).name} cancelled; "
                                                   "nothing was added"))
        job.finished.connect(progress.reset)
        job.finished.connect(progress.deleteLater)
        self.import_progress = progress
        self._jobs.append(job)
        job.finished.connect(lambda: self._jobs.remove(job) if job in self._jobs else None)
        job.start()
        return job

    import_mesh = import_model  # (the flattening import's name)

    def _imported(self, imported, path, where=None) -> None:
        """Add the subtree in one undo step under the group at the path ``where`` (the one
        selected when the import was asked for; the root if it is gone), select it, frame it
        when the scene had nothing to see before, and say what came in."""
        name = Path(path).name
        target, parent_path = None, None
        if where:
            try:
                nodes = [self.doc.scene.find(i) for i in where]
                if all(b in a.children for a, b in zip(nodes, nodes[1:], strict=False)):
                    target, parent_path = nodes[-1], tuple(where)
            except (KeyError, ValueError):
                pass
        if target is None:
            parent_path = self.import_group_path()
            target = self.doc.scene.find(parent_path[-1])
        node = imported.root
        if len(node.children) == 1 and isinstance(node.children[0], Geometry) \
                and len(node.children[0].parents) == 1:
            node = node.children[0]  # one mesh: that Geometry, as Blender adds one object
            imported.root.remove_child(node)
            imported = imported._replace(summary=dataclasses.replace(
                imported.summary, nodes=imported.summary.nodes - 1))  # (no root group)
        try:
            self._check_addable(target, node)
        except ValueError as exc:
            self.show_error("Cannot import", f"{name}: {' '.join(str(exc).split())}")
            return
        had_geometry = any(isinstance(n, Geometry) for n in self.doc.scene.nodes)
        self.doc.undo_stack.push(AddChild(self.doc, target.id, node, None, f"Import {name}"))
        self.last_import = imported
        self.selection.set([tuple(parent_path) + (node.id,)])
        if not had_geometry or not self._in_view(node):
            # an empty scene, or a model that landed out of sight: show it; else the view stays
            # where the user put it (Blender)
            self.viewport.frame_selection()
        self._show_in_tree(tuple(parent_path) + (node.id,), node)
        place = "" if target is self.doc.scene.root else f" into {target.name!r}"
        line = f"Imported {name}{place}: {imported.summary.line()}"
        warnings = tuple(" ".join(str(w).split()) for w in imported.warnings)
        self.last_warnings = warnings
        self.status(line + (f", {len(warnings)} note{'s' * (len(warnings) != 1)}" if warnings else ""))
        self.show_import_summary(name, imported.summary, warnings)

    def _in_view(self, node) -> bool:
        """True when some of ``node``'s bounding box is inside the current view."""
        import numpy as np

        box = self.doc.scene.bounds(node)
        if box is None:
            return True
        view, proj = self.viewport.view_projection()
        lo, hi = np.asarray(box[0], float), np.asarray(box[1], float)
        corners = np.array([[x, y, z, 1.0] for x in (lo[0], hi[0]) for y in (lo[1], hi[1])
                            for z in (lo[2], hi[2])])
        clip = corners @ (proj @ view).T
        w = clip[:, 3:4]
        ndc = clip[:, :3] / np.where(np.abs(w) < 1e-12, 1e-12, w)
        inside = (w[:, 0] > 0) & np.all(np.abs(ndc) <= 1.0, axis=1)
        return bool(inside.any())

    def import_group_path(self) -> tuple:
        """Where an import goes: into the selected group (a Group or Switch the user chose as
        the container), else at the root, as Blender and the three.js editor import: never
        inside a selected object, whose transform and state it would take on."""
        path = tuple(self.selection.current or ())
        node = self.selection.current_node(self.doc.scene)
        if node is not None and node.kind in ("group", "switch") and path:
            return path
        return (self.doc.scene.root.id,)

    def _check_addable(self, target, node) -> None:
        """Everything adding ``node`` under ``target`` could refuse, checked before the undo
        command is pushed (a refusal inside it would half-apply).  A node id the scene already
        has (a Frustum-written glTF keeps its nodes' ids: importing it into the scene it came
        from) is replaced by a fresh one: the imported nodes are new nodes."""
        from renderer.scene.limits import MAX_PATHS
        from renderer.scene.node import new_id
        from renderer.scene.scene import paths_to, subtree_instances

        scene = self.doc.scene
        target.check_can_add(node)
        for n in node.walk():
            if scene._nodes.get(n.id) is not None:
                n._id = new_id()
        added = paths_to(target, scene) * subtree_instances(node)
        if scene._instances + added > MAX_PATHS:
            raise ValueError(f"adding it under {target.name!r} would make "
                             f"{scene._instances + added:,} instances (paths from the root); "
                             f"the limit is {MAX_PATHS:,}")

    def _show_in_tree(self, path, node) -> None:
        """Unfold the imported subtree in the Scene tree (a small one whole, else one level),
        so the parts it brought in show, as Blender's outliner shows new objects."""
        tree = getattr(self, "tree", None)
        if tree is None:
            return
        try:
            idx = tree.index_of_path(path)
        except (KeyError, ValueError, AttributeError):
            return
        if idx.isValid():
            small = sum(1 for _ in node.walk()) <= 200
            tree.view.expandRecursively(idx, 4) if small else tree.view.expand(idx)

    def show_import_summary(self, name: str, summary, warnings=()) -> None:
        """The Import window: the summary's lines and the notes, one per line; it does not block."""
        lines = list(summary.lines())
        text = [f"{name} is imported: {lines[0]}"]
        if len(lines) > 1:  # "Approximated:" and one indented line each
            text += ["", lines[1]] + [f"\u2022 {a.strip()}" for a in lines[2:]]
        if warnings:
            text += ["", "Notes:"] + [f"\u2022 {w}" for w in warnings]
        box = self.import_box
        if box is None:
            box = self.import_box = QMessageBox(QMessageBox.Information, "Import", "",
                                                QMessageBox.Ok, self)
            box.setTextFormat(Qt.PlainText)  # (a file name may hold "<")
            box.setTextInteractionFlags(Qt.TextSelectableByMouse)
            box.setWindowModality(Qt.NonModal)
        box.setIcon(QMessageBox.Warning if warnings else QMessageBox.Information)
        box.setText("\n".join(text))
        box.show()

    def show_import_warnings(self, name: str, warnings) -> None:
        """The notes of a model opened as a document (``frustum FILE``)."""
        self.show_warnings("Import", f"{name} is imported, but not all of it:", warnings)

    # export ------------------------------------------------------------------------------------
    def selected_node(self):
        """The node selected (the last one), or None."""
        current = getattr(self.selection, "current", None)
        if not current:
            return None
        try:
            return self.doc.scene.find(current[-1])
        except (KeyError, ValueError):
            return None

    def ask_export(self, node) -> tuple[str | None, bool]:
        """The file to export to and whether only ``node``'s subtree goes (tests replace this)."""
        dlg = QFileDialog(self, "Export", self._last_dir())
        dlg.setAcceptMode(QFileDialog.AcceptSave)
        dlg.setOption(QFileDialog.DontUseNativeDialog)  # (for the check box)
        dlg.setNameFilters(list(EXPORT_FILTERS))
        stem = Path(self.document_label()).stem or "scene"
        dlg.selectFile(f"{stem}.glb")
        dlg.filterSelected.connect(  # the file name follows the type chosen
            lambda f: dlg.selectFile(f"{Path(dlg.selectedFiles()[0] if dlg.selectedFiles() else stem).stem}"
                                     f"{EXPORT_FILTERS.get(f, '.glb')}"))
        check = None
        if node is not None:  # (off at first, as Blender's "Selected Objects")
            check = QCheckBox(f"Selected subtree only ({node.name})")
            layout = dlg.layout()
            layout.addWidget(check, layout.rowCount(), 0, 1, -1)
        self.export_dialog_box = dlg
        if not dlg.exec() or not dlg.selectedFiles():
            return None, False
        path = dlg.selectedFiles()[0]
        if Path(path).suffix.lower() not in EXPORT_FILTERS.values():
            path += EXPORT_FILTERS.get(dlg.selectedNameFilter(), ".glb")
        return path, bool(check is not None and check.isChecked())

    def export_dialog(self) -> None:
        node = self.selected_node()
        if node is self.doc.scene.root:
            node = None
        path, only = self.ask_export(node)
        if path:
            self.export_to(path, node if only else None)

    def export_to(self, path, node=None) -> bool:
        """Write the scene (or ``node``'s subtree) to ``path``; False with a one-line error."""
        try:
            from renderer.interchange.export import export_file
        except ImportError:
            self.show_error("Cannot export", "export is not available in this build "
                                             "(renderer.interchange.export is missing)")
            return False
        try:
            warnings = export_file(self.doc.scene, os.fspath(path), node=node)
        except (ValueError, OSError) as exc:
            self.show_error("Cannot export", " ".join(str(exc).split()))
            return False
        self.remember_dir(path)
        what = f"{node.name} " if node is not None else ""
        if warnings:  # (the window lists them; the status bar says the file is written)
            self.show_warnings("Export", f"{Path(path).name} is written; note:", warnings)
        n = len(warnings)
        self.status(f"Exported {what}to {path}" + (f", {n} note{'s' * (n != 1)}: see the Export "
                                                    "window" if n else ""))
        return True
