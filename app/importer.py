"""Model import on a worker thread, so a large file never freezes the window.

``SceneImport`` runs ``renderer.interchange.import_scene`` in a ``QThread``: the reader builds
the whole subtree there (meshes, materials, decoded texture images, the picking BVH of a big
mesh), and ``done(imported, path)`` (an ``ImportedScene``), ``failed(message)`` or
``cancelled()`` arrive on the GUI thread, where the subtree is added in one undo step.  The
reader reports ``progress(percent)`` and asks whether it is cancelled between its steps, so
Cancel stops it at the next step; a result that arrives after a cancel is dropped.  Nothing
touches the document until ``done``.
"""

from __future__ import annotations

from PySide6.QtCore import QObject, QThread, Signal

__all__ = ["SceneImport", "MeshImport"]

BVH_TRIANGLES = 50_000  # meshes larger than this get their picking BVH built on the worker


class _Worker(QObject):
    done = Signal(object, str)
    failed = Signal(str)
    cancelled = Signal()
    progress = Signal(int)

    def __init__(self, path: str, job):
        super().__init__()
        self.path = path
        self.job = job

    def _progress(self, fraction, *_):
        try:
            self.progress.emit(max(0, min(100, int(float(fraction) * 100))))
        except (TypeError, ValueError):
            pass

    def run(self):
        from renderer.interchange.importers import import_scene
        from renderer.interchange.result import ImportCancelled

        try:
            imported = import_scene(self.path, progress=self._progress,
                                    cancelled=lambda: self.job.cancelled)
            from renderer.scene import Geometry

            for node in imported.root.walk():
                if self.job.cancelled:
                    raise ImportCancelled(self.path)
                if isinstance(node, Geometry) and node.base_mesh.mode == "triangles" \
                        and node.base_mesh.triangle_count > BVH_TRIANGLES:
                    # the picking BVH of a big mesh is built here, not on the first click
                    # (S2's 1.3 M triangles take about a second)
                    from renderer.spatial import mesh_bvh

                    mesh_bvh(node.mesh)
        except ImportCancelled:
            self.cancelled.emit()
        except ValueError as exc:
            self.failed.emit(" ".join(str(exc).split()))
        except Exception as exc:  # anything trimesh, pygltflib or a codec throws
            reason = " ".join(str(exc).split()) or type(exc).__name__  # one line for the status bar
            self.failed.emit(f"cannot import {self.path!r}: {reason}")
        else:
            self.done.emit(imported, self.path)


class SceneImport(QObject):
    """One import job: ``start()``, ``cancel()``; ``done``, ``failed``, ``cancelled_``,
    ``progress`` and ``finished`` (after any of the three) on the GUI thread."""

    done = Signal(object, str)
    failed = Signal(str)
    cancelled_ = Signal()
    progress = Signal(int)
    finished = Signal()

    def __init__(self, path: str, parent=None):
        super().__init__(parent)
        self.path = path
        self.cancelled = False
        self.thread = QThread()
        self.worker = _Worker(path, self)
        self.worker.moveToThread(self.thread)
        self.thread.started.connect(self.worker.run)
        self.worker.done.connect(self._done)
        self.worker.failed.connect(self._failed)
        self.worker.cancelled.connect(self._cancelled)
        self.worker.progress.connect(self.progress)

    def start(self):
        self.thread.start()

    def cancel(self):
        self.cancelled = True

    def stop(self):
        """Cancel and wait for the worker to return (the window is closing): its result, if
        any, is dropped."""
        self.cancelled = True
        self.thread.quit()  # (the thread's event loop ends once the reader returns)
        self.thread.wait()

    def _finish(self):
        self.thread.quit()
        self.thread.wait()
        self.finished.emit()

    def _done(self, imported, path):
        self._finish()
        if self.cancelled:
            self.cancelled_.emit()
        else:
            self.done.emit(imported, path)

    def _failed(self, msg):
        self._finish()
        if not self.cancelled:
            self.failed.emit(msg)
        else:
            self.cancelled_.emit()

    def _cancelled(self):
        self._finish()
        self.cancelled_.emit()


MeshImport = SceneImport  # (the name of the flattening import it replaced)
