"""The viewport camera's settings: projection, field of view, near/far (fitted by default) and
the frustum's left/right/bottom/top.  These are view settings, not document edits."""

from __future__ import annotations

from PySide6.QtWidgets import QCheckBox, QFormLayout, QLabel, QWidget

from .controls import NumberEdit, VecEdit
from .inputs import Combo

__all__ = ["ViewCameraPanel"]


class ViewCameraPanel(QWidget):
    def __init__(self, viewport, parent=None):
        super().__init__(parent)
        self.vp = viewport
        f = QFormLayout(self)
        self.kind = Combo(12)  # (the wheel over it scrolls, never switches the projection)
        self.kind.addItems(["perspective", "orthographic", "frustum"])
        self.kind.currentTextChanged.connect(lambda k: self._do(lambda: viewport.set_projection(k)))
        f.addRow("projection", self.kind)
        self.fovy = NumberEdit(1.0, 179.0, decimals=2)
        self.fovy.edited.connect(lambda v, _k: self._do(lambda: self._cam().set_fovy(v)))
        f.addRow("field of view (y)", self.fovy)
        self.auto = QCheckBox("fit near and far to the scene")
        self.auto.toggled.connect(self._auto)
        f.addRow(self.auto)
        self.near = NumberEdit(decimals=4)
        self.far = NumberEdit(decimals=4)
        self.near.edited.connect(lambda v, _k: self._do(lambda: self._cam().set_clip(v, self._cam().far)))
        self.far.edited.connect(lambda v, _k: self._do(lambda: self._cam().set_clip(self._cam().near, v)))
        f.addRow("near", self.near)
        f.addRow("far", self.far)
        self.lrbt = VecEdit(4, ("l", "r", "b", "t"))
        self.lrbt.edited.connect(lambda v, _k: self._do(lambda: self._cam().set_frustum(*v)))
        f.addRow("frustum at near", self.lrbt)
        self.error = QLabel()
        self.error.setStyleSheet("color: #b00")
        f.addRow(self.error)
        viewport.view_changed.connect(self.refresh)
        self.refresh()

    def _cam(self):
        self.vp._take_camera()
        return self.vp.camera

    def _do(self, fn):
        try:
            fn()
            self.error.setText("")
        except ValueError as exc:
            self.error.setText(str(exc))
        self.vp.view_changed.emit()
        self.vp.update()

    def _auto(self, on):
        cam = self._cam()
        if on:
            cam.auto_clip = True
        else:
            near, far = cam.clip_planes(self.vp.scene.bounds() if self.vp.scene else None)
            cam.near, cam.far, cam.auto_clip = near, far, False
        self.vp.view_changed.emit()
        self.vp.update()

    def refresh(self):
        c = self.vp.camera
        for w in (self.kind, self.auto):
            w.blockSignals(True)
        self.kind.setCurrentText(c.projection)
        self.auto.setChecked(c.auto_clip)
        for w in (self.kind, self.auto):
            w.blockSignals(False)
        self.fovy.set_value(c.fovy)
        near, far = c.clip_planes(self.vp.scene.bounds() if self.vp.scene else None)
        self.near.set_value(near)
        self.far.set_value(far)
        self.near.setEnabled(not c.auto_clip)
        self.far.setEnabled(not c.auto_clip)
        self.lrbt.set_value(c.frustum)
        self.lrbt.setEnabled(c.projection == "frustum")
