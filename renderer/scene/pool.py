"""A growable array of 4x4 local matrices, one slot per Transform or Camera.

Nodes keep a slot index, not a matrix, so that world matrices can be recomputed for many nodes
in one vectorised numpy pass (``WorldCache``) and a batch of new matrices can be written in one
fancy-indexed assignment.  Slot 0 is the identity and is never written; nodes that carry no
transform (groups, geometry, lights, ...) use it.

Every write stamps the slot with a new value of a global counter, so a cache can tell what
changed since it last looked by comparing stamps, without any flag to clear (several scenes
may share the pool).

The pool is shared by every thread that makes nodes: the app imports a file on a worker thread
(``app.importer``), whose new Transforms take slots while the GUI thread writes its own.  A grow
replaces the arrays, so every change to them holds one lock (a write from one thread during
another's grow would otherwise land in the old array and be lost); ``deferred()`` queues only
the writes of the thread that opened it.
"""

from __future__ import annotations

import threading
from contextlib import contextmanager

import numpy as np

__all__ = ["MatrixPool", "POOL"]


class MatrixPool:
    def __init__(self, capacity: int = 1024):
        self.data = np.zeros((capacity, 4, 4))
        self.data[:] = np.eye(4)
        self.stamps = np.zeros(capacity, dtype=np.int64)
        self.counter = 0  # the newest stamp handed out
        self._free: list[int] = []
        self._next = 1  # slot 0 is the shared identity
        self._lock = threading.RLock()
        self._local = threading.local()  # .deferred: the queue of this thread's deferred() block

    @property
    def _deferred(self) -> list | None:
        return getattr(self._local, "deferred", None)

    def allocate(self, owner, matrix=None, write: bool = True) -> int:
        """A slot for ``owner``, set to ``matrix`` (identity); ``write=False`` leaves the slot's
        old content for a caller that writes it at once."""
        with self._lock:
            if self._free:
                slot = self._free.pop()
            else:
                slot = self._next
                self._next += 1
                if slot >= len(self.data):
                    self._grow()
            if write:
                self.write(slot, _EYE if matrix is None else matrix)
        return slot  # the owner gives it back with release() when it is collected

    def _grow(self) -> None:
        n = len(self.data)
        data = np.empty((2 * n, 4, 4))
        data[:n] = self.data
        data[n:] = np.eye(4)
        stamps = np.zeros(2 * n, dtype=np.int64)
        stamps[:n] = self.stamps
        self.data, self.stamps = data, stamps

    def release(self, slot: int) -> None:
        with self._lock:
            self._free.append(slot)

    def write(self, slot: int, matrix) -> None:
        with self._lock:
            self.data[slot] = matrix
            self.counter += 1
            self.stamps[slot] = self.counter

    def write_translation(self, slot: int, t) -> None:
        """``write(slot, translate(t))`` without building the matrix first (queued inside
        ``deferred()``)."""
        if self._deferred is not None:
            self._deferred.append((slot, t))
            return
        with self._lock:
            m = self.data[slot]
            m[:] = _EYE
            m[:3, 3] = t
            self.counter += 1
            self.stamps[slot] = self.counter

    @contextmanager
    def deferred(self):
        """Queue ``write_translation`` calls and do them in one vectorised write at the end (a
        loader placing 100,000 transforms).  Only for slots nothing else writes meanwhile."""
        if self._deferred is not None:
            yield
            return
        self._local.deferred = []
        try:
            yield
        finally:
            pending, self._local.deferred = self._local.deferred, None
            if pending:
                slots = np.fromiter((p[0] for p in pending), np.int64, len(pending))
                moved = np.array([p[1] for p in pending], dtype=np.float64)
                with self._lock:
                    self.data[slots] = _EYE
                    self.data[slots, :3, 3] = moved
                    self.counter += 1
                    self.stamps[slots] = self.counter

    def write_many(self, slots: np.ndarray, matrices: np.ndarray) -> None:
        with self._lock:
            self.data[slots] = matrices
            self.counter += 1
            self.stamps[slots] = self.counter

    def read(self, slot: int) -> np.ndarray:
        m = self.data[slot].copy()
        m.flags.writeable = False
        return m


_EYE = np.eye(4)
_EYE.flags.writeable = False
POOL = MatrixPool()
