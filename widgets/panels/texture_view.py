"""Pictures for the texture panel: the image as a thumbnail, and the strip of mipmap levels.

``renderer.imaging`` keeps pixels in OpenGL's row order (row 0 is the *bottom* row, t = 0), so
``to_qimage`` flips them once to show the picture the right way up.  Small images are scaled
up without smoothing, so a texel stays a crisp square (what ``GL_NEAREST`` magnification shows);
large ones are scaled down smoothly (area-filtered: a 1-texel checker is grey, never white
or black, which nearest sampling of every 4th texel would show); the mip strip's levels too.
``MipStrip`` paints every level of a mipmap chain in a row that wraps to the panel's width (it
never asks for more width than one level needs), each labelled with its size, as
the course's figure 3.5 shows 16x16, 8x8, 4x4, 2x2.
"""

from __future__ import annotations

import numpy as np
from PySide6.QtCore import QRect, QSize, Qt
from PySide6.QtGui import QColor, QImage, QPainter, QPixmap
from PySide6.QtWidgets import QLabel, QSizePolicy, QVBoxLayout, QWidget

__all__ = ["to_qimage", "fitted", "thumbnail", "ImageView", "MipStrip", "mip_levels", "cached_levels",
           "SYNC_TEXELS"]

SYNC_TEXELS = 512 * 512  # images up to this size get their levels at once, larger ones later
_LEVELS: list = []  # [(image, filter, levels)], the last few, for panels made again (reselect)
_KEEP = 2


def cached_levels(image, filter: str):
    """The mipmap levels of ``image`` made with ``filter`` if they were made lately, or None."""
    for img, f, levels in _LEVELS:
        if img is image and f == filter:
            return levels
    return None


def mip_levels(image, filter: str) -> list:
    """``renderer.imaging.mipmap_chain`` of ``image`` (a ``renderer.imaging.Image``), kept for
    the last few images so that selecting a texture again does not make them again."""
    from renderer import imaging

    levels = cached_levels(image, filter)
    if levels is None:
        levels = imaging.mipmap_chain(image.pixels, filter)
        _LEVELS.insert(0, (image, filter, levels))
        del _LEVELS[_KEEP:]
    return levels


def to_qimage(pixels) -> QImage:
    """An (h, w, 3|4) uint8 array with row 0 at the bottom, as a QImage the right way up."""
    a = np.asarray(pixels)
    if a.ndim == 2:
        a = np.repeat(a[..., None], 3, axis=2)
    if a.ndim != 3 or a.shape[2] not in (1, 2, 3, 4) or 0 in a.shape[:2]:
        return QImage()
    if a.shape[2] == 1:
        a = np.repeat(a, 3, axis=2)
    elif a.shape[2] == 2:  # luminance-alpha
        a = np.concatenate([np.repeat(a[..., :1], 3, axis=2), a[..., 1:]], axis=2)
    a = np.ascontiguousarray(a[::-1], dtype=np.uint8)
    h, w, c = a.shape
    fmt = QImage.Format_RGBA8888 if c == 4 else QImage.Format_RGB888
    return QImage(a.data, w, h, w * c, fmt).copy()  # copy: the array's memory is not kept


def fitted(img: QImage, w: int, h: int) -> QImage:
    """``img`` scaled to ``w`` x ``h``: smoothly (filtered) where it shrinks, by nearest texel
    where it grows (a texel stays a crisp square)."""
    if img.isNull() or (img.width() == w and img.height() == h):
        return img
    shrink = w < img.width() or h < img.height()
    mode = Qt.SmoothTransformation if shrink else Qt.FastTransformation
    return img.scaled(w, h, Qt.IgnoreAspectRatio, mode)


def thumbnail(img: QImage, box: int) -> QPixmap:
    """``img`` fitted into a ``box`` x ``box`` square: upscaled crisply, downscaled smoothly."""
    if img.isNull():
        return QPixmap()
    scale = box / max(img.width(), img.height())
    w, h = max(1, round(img.width() * scale)), max(1, round(img.height() * scale))
    return QPixmap.fromImage(fitted(img, w, h))


def _source_text(source_format: str) -> str:
    """The image info's last clause: ", a built-in image", ", from 640x480, RGB PNG", ""."""
    if not source_format:
        return ""
    if source_format.startswith("built in"):
        rest = source_format[len("built in"):].strip(" ()")
        return f", the built-in {rest}" if rest else ", a built-in image"
    return f", from {source_format}"


class ImageView(QWidget):
    """The image, its size and channels and source format, what decoding had to change
    (orange: ``Image.warnings``) and (red) why the placeholder is drawn instead of it."""

    BOX = 128

    def __init__(self, parent=None):
        super().__init__(parent)
        lay = QVBoxLayout(self)
        lay.setContentsMargins(0, 0, 0, 0)
        lay.setSpacing(2)
        self.picture = QLabel()
        self.picture.setAlignment(Qt.AlignCenter)
        self.picture.setMinimumHeight(self.BOX)
        # (darker than a fine checker's filtered grey, so such a picture does not vanish in it)
        self.picture.setStyleSheet("QLabel { background: #303030; border: 1px solid #555; }")
        self.picture.setSizePolicy(QSizePolicy.Ignored, QSizePolicy.Fixed)
        self.picture.setFixedHeight(self.BOX + 4)
        lay.addWidget(self.picture)
        self.info = QLabel()
        self.info.setWordWrap(True)
        lay.addWidget(self.info)
        self.warnings = QLabel()
        self.warnings.setWordWrap(True)
        self.warnings.setStyleSheet("color: #a04000;")
        self.warnings.hide()
        lay.addWidget(self.warnings)
        self.error = QLabel()
        self.error.setWordWrap(True)
        self.error.setStyleSheet("color: #c00000;")
        self.error.hide()
        lay.addWidget(self.error)
        self._image = None

    def show_image(self, image, error: str | None) -> None:
        """Show ``image`` (a ``renderer.imaging.Image``); ``error``: why it is the placeholder."""
        if image is not self._image:
            self._image = image
            self.picture.setPixmap(thumbnail(to_qimage(image.pixels), self.BOX))
            ch = {3: "RGB", 4: "RGBA"}.get(image.channels, f"{image.channels} channels")
            src = _source_text(image.source_format)
            self.info.setText(f"{image.width} x {image.height} texels, {image.channels} channels "
                              f"({ch}){src}")
            warnings = "; ".join(getattr(image, "warnings", ()) or ())
            self.warnings.setText(warnings)  # e.g. scaled down to GL_MAX_TEXTURE_SIZE
            self.warnings.setVisible(bool(warnings))
        if error:
            self.error.setText(f"placeholder drawn: {error}")
        self.error.setVisible(bool(error))


class MipStrip(QWidget):
    """Every mipmap level, level 0 shown at up to ``BOX`` pixels and each next one at half the
    size (never under ``MIN`` pixels, so a 1x1 level can still be seen), labelled "w x h";
    the cells wrap onto more rows when the panel is narrow."""

    BOX = 64
    MIN = 6
    GAP = 6

    def __init__(self, parent=None):
        super().__init__(parent)
        self.levels: list[QImage] = []
        self._scaled: dict = {}  # (level, w, h) -> the level fitted to its cell
        self.sizes: list[tuple[int, int]] = []
        sp = QSizePolicy(QSizePolicy.Preferred, QSizePolicy.Preferred)
        sp.setHeightForWidth(True)
        self.setSizePolicy(sp)

    def set_levels(self, levels) -> None:
        self.levels = [to_qimage(lv) for lv in levels]
        self._scaled = {}
        self.sizes = [(int(np.shape(lv)[1]), int(np.shape(lv)[0])) for lv in levels]
        self.updateGeometry()
        self._fit_height()
        self.update()

    def labels(self) -> list[str]:
        return [f"{w}x{h}" for w, h in self.sizes]

    def _cells(self) -> list[tuple[int, int, str]]:
        """(picture width, picture height, label) of each level as drawn."""
        if not self.sizes:
            return []
        w0, h0 = self.sizes[0]
        k = self.BOX / max(w0, h0)
        out = []
        for (w, h), text in zip(self.sizes, self.labels(), strict=True):
            out.append((max(self.MIN, round(w * k)), max(self.MIN, round(h * k)), text))
        return out

    def _layout(self, width: int) -> tuple[list[QRect], list[QRect], int]:
        """The picture and label rectangles of the levels at ``width``, and the height: cells
        flow left to right and wrap; in a row the pictures stand on one line, labels below."""
        fm = self.fontMetrics()
        th = fm.height()
        rows: list[list[tuple[int, int, int, int]]] = [[]]  # (x, cell width, pw, ph)
        x = 0
        for pw, ph, text in self._cells():
            cw = max(pw, fm.horizontalAdvance(text))
            if x > 0 and x + cw > width:
                rows.append([])
                x = 0
            rows[-1].append((x, cw, pw, ph))
            x += cw + self.GAP
        pics, texts, y = [], [], 0
        for row in rows:
            if not row:
                continue
            tallest = max(ph for *_r, ph in row)
            for x, cw, pw, ph in row:
                pics.append(QRect(x + (cw - pw) // 2, y + tallest - ph, pw, ph))
                texts.append(QRect(x, y + tallest + 2, cw, th))
            y += tallest + 2 + th + self.GAP
        return pics, texts, max(y - self.GAP, th)

    def hasHeightForWidth(self) -> bool:
        return True

    def heightForWidth(self, width: int) -> int:
        return self._layout(max(width, 1))[2]

    def sizeHint(self) -> QSize:
        return QSize(200, self.heightForWidth(200))

    def minimumSizeHint(self) -> QSize:
        fm = self.fontMetrics()
        widest = max((max(pw, fm.horizontalAdvance(t)) for pw, _ph, t in self._cells()), default=10)
        return QSize(min(widest, self.BOX), self.heightForWidth(widest))

    def _fit_height(self) -> None:
        h = self.heightForWidth(max(self.width(), 1))
        if self.minimumHeight() != h:
            self.setMinimumHeight(h)

    def resizeEvent(self, e) -> None:
        super().resizeEvent(e)
        self._fit_height()

    def level_image(self, i: int, w: int, h: int) -> QImage:
        """Level ``i`` as drawn in a ``w`` x ``h`` cell (``fitted``: filtered when shrunk)."""
        key = (i, w, h)
        if key not in self._scaled:
            self._scaled[key] = fitted(self.levels[i], w, h)
        return self._scaled[key]

    def paintEvent(self, _e) -> None:
        p = QPainter(self)
        p.setRenderHint(QPainter.SmoothPixmapTransform, False)
        pics, texts, _h = self._layout(max(self.width(), 1))
        for i, (r, t, text) in enumerate(zip(pics, texts, self.labels(), strict=True)):
            p.fillRect(r.adjusted(-1, -1, 1, 1), QColor("#555"))
            p.drawImage(r, self.level_image(i, r.width(), r.height()))
            p.setPen(self.palette().windowText().color())
            p.drawText(t, Qt.AlignHCenter | Qt.AlignTop, text)
        p.end()
