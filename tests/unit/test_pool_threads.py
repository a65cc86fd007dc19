"""The matrix pool shared by threads: a file imported on a worker thread takes slots (and grows
the pool) while the GUI thread writes its own nodes' matrices; no write may be lost."""

import threading
import time

import numpy as np

from renderer.scene.pool import MatrixPool


class _SlowGrow(MatrixPool):
    """A pool whose grow pauses between copying the old arrays and putting the new ones in
    place: the moment at which another thread's write would land in the old array."""

    def __init__(self, *a, **kw):
        super().__init__(*a, **kw)
        self.copied = threading.Event()

    def _grow(self):
        n = len(self.data)
        data, stamps = np.empty((2 * n, 4, 4)), np.zeros(2 * n, dtype=np.int64)
        data[:n], data[n:], stamps[:n] = self.data, np.eye(4), self.stamps
        self.copied.set()
        time.sleep(0.2)
        self.data, self.stamps = data, stamps


def test_no_write_is_lost_while_another_thread_grows_the_pool():
    pool = _SlowGrow(capacity=4)
    mine = pool.allocate(None)
    while pool._next < len(pool.data):  # fill it: the next allocation grows it
        pool.allocate(None)
    worker = threading.Thread(target=pool.allocate, args=(None,))
    worker.start()
    assert pool.copied.wait(5)
    m = np.eye(4)
    m[0, 3] = 7.0
    pool.write(mine, m)  # waits for the grow, then writes into the new array
    worker.join()
    assert pool.data[mine][0, 3] == 7.0
    assert pool.stamps[mine] == pool.counter


def test_deferred_writes_queue_only_the_opening_threads_calls():
    pool = MatrixPool(capacity=16)
    a, b = pool.allocate(None), pool.allocate(None)
    inside, done = threading.Event(), threading.Event()

    def loader():
        with pool.deferred():
            pool.write_translation(a, (1.0, 2.0, 3.0))
            inside.set()
            done.wait(5)

    t = threading.Thread(target=loader)
    t.start()
    inside.wait(5)
    pool.write_translation(b, (4.0, 5.0, 6.0))  # the GUI thread: written now, not queued
    assert tuple(pool.data[b][:3, 3]) == (4.0, 5.0, 6.0)
    assert tuple(pool.data[a][:3, 3]) == (0.0, 0.0, 0.0)  # still queued in the loader's block
    done.set()
    t.join()
    assert tuple(pool.data[a][:3, 3]) == (1.0, 2.0, 3.0)
