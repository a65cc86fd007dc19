"""Mesh import on a worker thread, so a large file never freezes the window.

``MeshImport`` runs ``load_model`` in a ``QThread``; ``done(model, path)`` (a ``LoadedModel``:
the mesh, its base-colour texture or None, and one-line notes about what was left out) or
``failed(message)`` arrive on the GUI thread.  Cancelling cannot interrupt trimesh mid-parse,
but the result is then dropped and nothing changes in the document.
"""

from __future__ import annotations

from PySide6.QtCore import QObject, QThread, Signal

from renderer.scene.model import load_model

__all__ = ["MeshImport"]


class _Worker(QObject):
    done = Signal(object, str)
    failed = Signal(str)

    def __init__(self, path: str):
        super().__init__()
        self.path = path

    def run(self):
        try:
            model = load_model(self.path)
        except ValueError as exc:
            self.failed.emit(str(exc))
        except Exception as exc:  # anything trimesh or a codec throws
            reason = " ".join(str(exc).split()) or type(exc).__name__  # one line for the status bar
            self.failed.emit(f"cannot read mesh {self.path!r}: {reason}")
        else:
            if model.mesh.mode == "triangles" and model.mesh.triangle_count > 50_000:
                # the picking BVH of a big mesh is built here too (S2's 1.3 M triangles take
                # about a second), not on the first click; the GUI thread sees the mesh only
                # once it is done
                from renderer.spatial import mesh_bvh

                mesh_bvh(model.mesh)
            self.done.emit(model, self.path)


class MeshImport(QObject):
    done = Signal(object, str)
    failed = Signal(str)
    finished = Signal()

    def __init__(self, path: str, parent=None):
        super().__init__(parent)
        self.cancelled = False
        self.thread = QThread()
        self.worker = _Worker(path)
        self.worker.moveToThread(self.thread)
        self.thread.started.connect(self.worker.run)
        self.worker.done.connect(self._done)
        self.worker.failed.connect(self._failed)

    def start(self):
        self.thread.start()

    def cancel(self):
        self.cancelled = True

    def _finish(self):
        self.thread.quit()
        self.thread.wait()
        self.finished.emit()

    def _done(self, model, path):
        self._finish()
        if not self.cancelled:
            self.done.emit(model, path)

    def _failed(self, msg):
        self._finish()
        if not self.cancelled:
            self.failed.emit(msg)
