"""The legend of View > Texture debug, over the viewport's bottom-left corner.

* ``levels``: one swatch per mipmap level in the tint colours the debug view draws
  (``renderer.gl.textures.tint_colors``), numbered 0 1 2 ... up to the last level the scene's
  textures have (``set_levels``; the viewport counts them with ``renderer.view.mip_level_count``
  as it draws, so the legend follows a new image or filter), captioned "mip level sampled";
* ``texel_ratio``: the blue-green-red ramp of the texels-per-pixel view (the same colours as
  the shader: blue at 1/8 texel per pixel, green at 1, red at 8), captioned with what they mean.

Transparent for the mouse (it never takes a click or a drag from the viewport); hidden while
the debug view is off.
"""

from __future__ import annotations

from PySide6.QtCore import QRect, QSize, Qt
from PySide6.QtGui import QColor, QLinearGradient, QPainter
from PySide6.QtWidgets import QWidget

__all__ = ["TextureDebugLegend", "RAMP"]

# (texels per pixel, colour) as renderer/gl/shaders/chunks/texture.frag mixes them
RAMP = ((0.125, (26, 51, 255)), (1.0, (0, 204, 0)), (8.0, (255, 26, 0)))
_TEXT = {
    "levels": "mip level sampled",
    "no_levels": "mip level sampled (nothing drawn has a texture)",
    "texel_ratio": "texels per pixel: < 1 magnified (blue), 1 (green), > 1 minified (red)",
}


class TextureDebugLegend(QWidget):
    """What the colours of the texture debug view (``mode``: levels or texel_ratio) mean."""

    SW = 18  # swatch size
    PAD = 6

    def __init__(self, parent=None):
        super().__init__(parent)
        self.setObjectName("texture-debug-legend")
        self.setAttribute(Qt.WA_TransparentForMouseEvents)
        self.mode = None
        self.levels = 0  # how many mipmap levels the scene's textures have (levels mode)
        self.colors: list[tuple[int, int, int]] = []
        self.hide()

    def text(self) -> str:
        if self.mode == "levels" and not self.levels:
            return _TEXT["no_levels"]
        return _TEXT.get(self.mode, "")

    def set_levels(self, n: int) -> None:
        """Show levels 0 .. ``n``-1 (the most levels of any texture drawn; 0: no texture)."""
        n = max(int(n), 0)
        if n == self.levels:
            return
        self.levels = n
        if self.mode == "levels":
            self._colors()
            self._relayout()

    def _colors(self) -> None:
        if self.mode == "levels":
            from renderer.gl.textures import tint_colors

            self.colors = [tuple(int(v) for v in c) for c in tint_colors(self.levels)]
        elif self.mode == "texel_ratio":
            self.colors = [c for _r, c in RAMP]
        else:
            self.colors = []

    def _relayout(self) -> None:
        self.resize(self.sizeHint())
        self.place()
        self.raise_()
        self.update()

    def set_mode(self, mode) -> None:
        """Show the legend of debug view ``mode``; hide it for None / "off"."""
        mode = mode if mode in ("levels", "texel_ratio") else None
        if mode == self.mode and self.isVisible() == (mode is not None):
            return
        self.mode = mode
        self._colors()
        self.setVisible(mode is not None)
        if mode is not None:
            self._relayout()

    def _width(self) -> int:
        fm = self.fontMetrics()
        swatches = len(self.colors) * (self.SW + 2) if self.mode == "levels" else 0
        body = max(fm.horizontalAdvance(self.text()), swatches)
        return body + 2 * self.PAD

    def _text_height(self, width: int) -> int:
        r = self.fontMetrics().boundingRect(QRect(0, 0, max(width - 2 * self.PAD, 40), 1000),
                                            Qt.TextWordWrap, self.text())
        return r.height()

    def sizeHint(self) -> QSize:
        w = self._width()
        th = self.fontMetrics().height()
        return QSize(w, self.PAD * 2 + self.SW + th + 2 + self._text_height(w))

    def place(self) -> None:
        """Bottom-left of the parent (the first-run hint sits top-left); a narrow viewport
        wraps the caption instead of cutting it off."""
        p = self.parentWidget()
        if p is None:
            return
        w = min(self._width(), max(p.width() - 24, 80))
        th = self.fontMetrics().height()
        h = self.PAD * 2 + self.SW + th + 2 + self._text_height(w)
        self.resize(w, h)
        self.move(12, max(p.height() - h - 12, 0))

    def swatch_rects(self) -> list[QRect]:
        """Where each colour is painted (levels: one square each; ratio: the ramp's stops)."""
        x0, y0, sw = self.PAD, self.PAD, self.SW
        if self.mode == "levels":
            return [QRect(x0 + i * (sw + 2), y0, sw, sw) for i in range(len(self.colors))]
        width = self.width() - 2 * self.PAD
        return [QRect(x0 + int(t * (width - 4)), y0, 4, sw) for t in (0.0, 0.5, 1.0)]

    def paintEvent(self, _e) -> None:
        if self.mode is None:
            return
        p = QPainter(self)
        p.setRenderHint(QPainter.Antialiasing, False)
        p.fillRect(self.rect(), QColor(20, 20, 20, 200))
        fm = self.fontMetrics()
        th = fm.height()
        y0, sw = self.PAD, self.SW
        p.setPen(QColor("#eee"))
        if self.mode == "levels":
            for i, (r, c) in enumerate(zip(self.swatch_rects(), self.colors, strict=True)):
                p.fillRect(r, QColor(*c))
                p.drawText(QRect(r.x() - 4, y0 + sw, sw + 8, th), Qt.AlignCenter, str(i))
        else:
            width = self.width() - 2 * self.PAD
            grad = QLinearGradient(self.PAD, 0, self.PAD + width, 0)
            for t, (_ratio, c) in zip((0.0, 0.5, 1.0), RAMP, strict=True):
                grad.setColorAt(t, QColor(*c))
            p.fillRect(QRect(self.PAD, y0, width, sw), grad)
            row = QRect(self.PAD, y0 + sw, width, th)
            p.drawText(row, Qt.AlignLeft | Qt.AlignVCenter, "1/8")
            p.drawText(row, Qt.AlignHCenter | Qt.AlignVCenter, "1")
            p.drawText(row, Qt.AlignRight | Qt.AlignVCenter, "8")
        p.drawText(QRect(self.PAD, y0 + sw + th + 2, self.width() - 2 * self.PAD,
                         self.height() - (y0 + sw + th + 2)),
                   Qt.AlignLeft | Qt.AlignTop | Qt.TextWordWrap, self.text())
        p.end()
