"""The animation clock: play, pause, step and speed, driving ``Scene.update(dt)``.

The course's main loop draws, then does ``theta += 1.0f`` and sleeps; here a ``QTimer`` ticks
about 60 times a second while playing and calls ``scene.update(dt)`` with the wall time since
the last tick times ``speed``, so the animation runs at its own rate (degrees per second)
whatever the frame rate.  The time itself lives in the scene (``Scene.time``): the clock keeps
none, so a seek from anywhere (a panel's "go to key", a new scene) is what the clock shows.
``step`` pauses and moves one frame (``STEP`` seconds at speed 1) forwards or backwards;
``rewind`` seeks to 0.  ``time_changed`` and ``playing_changed`` tell the toolbar.
"""

from __future__ import annotations

import time

from PySide6.QtCore import QObject, QTimer, Signal

__all__ = ["AnimationClock", "SPEEDS", "STEP"]

SPEEDS = (0.1, 0.25, 0.5, 1.0, 2.0, 4.0)
STEP = 1.0 / 30.0  # seconds a step moves (one frame of a 30 frames-a-second sequence)
TICK_MS = 16
MAX_DT = 0.25  # a stalled event loop (a modal dialog, a slow frame) does not jump the scene


class AnimationClock(QObject):
    time_changed = Signal(float)
    playing_changed = Signal(bool)

    def __init__(self, parent=None):
        super().__init__(parent)
        self.scene = None
        self.speed = 1.0
        self._timer = QTimer(self)
        self._timer.setInterval(TICK_MS)
        self._timer.timeout.connect(self._tick)
        self._last = 0.0
        self._unsub = None

    # state ------------------------------------------------------------------------------------
    @property
    def playing(self) -> bool:
        return self._timer.isActive()

    @property
    def time(self) -> float:
        return self.scene.time if self.scene is not None else 0.0

    def set_scene(self, scene) -> None:
        """Follow ``scene`` (paused; its own time).  A node added at another time is posed at
        the scene's time at once."""
        self.pause()
        if self._unsub is not None:
            self._unsub()
        self.scene = scene
        self._unsub = scene.subscribe(self._on_event) if scene is not None else None
        self.time_changed.emit(self.time)

    def _on_event(self, ev) -> None:
        if ev.kind == "inserted" and self.scene is not None and self.scene.time != 0.0:
            self.scene.seek(self.scene.time)

    def set_speed(self, speed: float) -> None:
        speed = float(speed)
        if not 0.0 < speed <= 100.0:
            raise ValueError(f"animation speed {speed:g} must be above 0 and at most 100")
        self.speed = speed

    # control ----------------------------------------------------------------------------------
    def play(self) -> None:
        if self.scene is None or self.playing:
            return
        self._last = time.perf_counter()
        self._timer.start()
        self.playing_changed.emit(True)

    def pause(self) -> None:
        if self.playing:
            self._timer.stop()
            self.playing_changed.emit(False)

    def toggle(self) -> None:
        self.pause() if self.playing else self.play()

    def step(self, frames: int = 1) -> None:
        """Pause and move ``frames`` steps (negative: backwards) through ``Scene.update``."""
        self.pause()
        self.advance(frames * STEP * self.speed)

    def rewind(self) -> None:
        self.pause()
        self.seek(0.0)

    def seek(self, t: float) -> None:
        if self.scene is not None:
            self.scene.seek(t)
            self.time_changed.emit(self.time)

    def advance(self, dt: float) -> None:
        """``scene.update(dt)`` (the course's ``updateScene(root, timeElapsed)``)."""
        if self.scene is None:
            return
        try:
            self.scene.update(dt)
        except ValueError:  # past the clock's range (11 days): stop there
            self.pause()
            return
        self.time_changed.emit(self.time)

    def _tick(self) -> None:
        now = time.perf_counter()
        dt, self._last = min(now - self._last, MAX_DT), now
        self.advance(dt * self.speed)
