"""Background evaluation of big CSG nodes, so that editing an operand never freezes the window.

A ``CSGJobs`` object is the ``csg_host`` of the document's scene (``renderer.scene.csg``): a CSG
node whose inputs changed asks it to ``schedule`` the evaluation.  Small inputs (up to
``THRESHOLD`` triangles in all) are evaluated at once, in place; bigger ones go to a worker
*process* (manifold3d holds Python's GIL while it computes, so a thread would stall the window
just the same).  Meanwhile the node keeps its last good result on screen and says ``pending``; its
panel shows a busy bar and the status bar says what is being evaluated.

At most one job per node runs at a time.  When it ends (a Qt signal brings it back to the main
thread) ``CSG.finish`` installs the result only if the node's inputs are still those the job was
made from; a stale result is dropped and the node asked again, so the newest inputs are the next
job, and an old result can never overwrite a newer one.  If no worker process can be started,
the job runs in place.
"""

from __future__ import annotations

import time

from PySide6.QtCore import QObject, Signal

from renderer.geometry import MeshData
from renderer.scene.csg import CSGError

__all__ = ["CSGJobs", "THRESHOLD", "install"]

THRESHOLD = 20_000  # input triangles above which a CSG node is evaluated in the background


def _work(operation: str, operands: list, name: str):
    """In the worker process: the evaluation, from plain arrays to plain arrays."""
    from renderer.scene.csg import evaluate

    ops = [(on, [(ln, MeshData(p, i, mode=mode), m) for ln, p, i, mode, m in leaves])
           for on, leaves in operands]
    r = evaluate(operation, ops, name)
    return r.positions, r.indices, r.normals


def _plain(job) -> list:
    return [(on, [(ln, m.positions, m.indices, m.mode, mat) for ln, m, mat in leaves])
            for on, leaves in job.operands]


class CSGJobs(QObject):
    """The app's ``csg_host``: background evaluation for big inputs, and every outcome reported."""

    started = Signal(object)  # the CSG node whose evaluation started in the background
    finished = Signal(object, object)  # the node, and its error (None when it succeeded)
    _done = Signal(str, object)  # (node id, future), from the pool's thread to the main thread

    def __init__(self, status=None, parent=None, threshold: int = THRESHOLD):
        super().__init__(parent)
        self.status = status or (lambda text: None)
        self.threshold = threshold
        self._executor = None
        self._running: dict[str, tuple] = {}  # node id -> (node, job, start time)
        self._done.connect(self._finished)

    def attach(self, scene) -> None:
        """Be the host of ``scene``'s CSG nodes."""
        scene.csg_host = self

    def follow_document(self) -> None:
        """Host the scene the document (``self.doc``) now shows."""
        self.attach(self.doc.scene)

    # the host interface (renderer.scene.csg) ---------------------------------------------------
    def schedule(self, node, job) -> bool:
        if job.triangles <= self.threshold:
            return False
        if node.id in self._running:
            return True  # one at a time: when it ends, a stale result asks again
        try:
            future = self._pool().submit(_work, job.operation, _plain(job), job.name)
        except Exception:  # noqa: BLE001 - no worker process here: evaluate in place
            return False
        self._running[node.id] = (node, job, time.perf_counter())
        future.add_done_callback(lambda f, nid=node.id: self._done.emit(nid, f))
        self.status(f"Evaluating CSG '{node.name}' ({job.triangles:,} triangles) in the background...")
        self.started.emit(node)
        return True

    def report(self, node, error) -> None:
        if error:
            self.status(error)
        self.finished.emit(node, error)

    @property
    def busy(self) -> bool:
        return bool(self._running)

    def wait(self, timeout: float = 30.0) -> bool:
        """Process events until no job runs (tests); False on timeout."""
        from PySide6.QtCore import QCoreApplication

        end = time.perf_counter() + timeout
        while self._running and time.perf_counter() < end:
            QCoreApplication.processEvents()
            time.sleep(0.005)
        return not self._running

    def shutdown(self) -> None:
        if self._executor is not None:
            self._executor.shutdown(wait=False, cancel_futures=True)
            self._executor = None

    # internals ----------------------------------------------------------------------------------
    def _pool(self):
        if self._executor is None:
            import multiprocessing
            from concurrent.futures import ProcessPoolExecutor

            # spawn, not fork: a forked copy of a Qt process with running threads may hang
            self._executor = ProcessPoolExecutor(
                max_workers=1, mp_context=multiprocessing.get_context("spawn"))
        return self._executor

    def _finished(self, node_id: str, future) -> None:
        node, job, t0 = self._running.pop(node_id, (None, None, 0.0))
        if node is None:
            return
        result = error = None
        try:
            pos, idx, nrm = future.result()
            result = MeshData(pos, idx, normals=nrm, name=f"{job.operation} of {len(job.operands)}")
        except CSGError as exc:
            error = str(exc)
        except Exception as exc:  # noqa: BLE001 - a crashed worker is one line, not a traceback
            error = f"CSG '{job.name}': the evaluation failed ({type(exc).__name__}: {exc})"
        if node.scene is None:  # deleted meanwhile
            return
        if node.finish(job, result, error):
            self.status(error or f"CSG '{node.name}' evaluated in {time.perf_counter() - t0:.1f} s "
                                 f"({result.triangle_count:,} triangles)")
            self.finished.emit(node, error)
        else:
            node.refresh()  # stale: the node asks again, with its newest inputs


def install(win) -> CSGJobs:
    """A ``CSGJobs`` for window ``win`` (its status bar), host of each scene its document shows."""
    jobs = CSGJobs(win.status, win)
    jobs.doc = win.doc
    jobs.follow_document()
    win.doc.scene_replaced.connect(jobs.follow_document)  # (a bound method: ends with ``jobs``)
    win.destroyed.connect(jobs.shutdown)
    return jobs
