"""The legend of a texture debug view, drawn onto a rendered image (``frustum render``).

The viewport has its legend as a widget (``widgets/debug_legend.py``); an image written by the
CLI carries its own, drawn with Pillow into a dark box in the bottom-left corner:

* ``levels``: one swatch per mipmap level, level 0 to N (N the highest level of any texture
  drawn), in the tint colours the debug view samples (``renderer.imaging.level_tint_colors``,
  which ``renderer.gl.textures.tint_colors`` uploads), each numbered, captioned
  "mip level sampled";
* ``texel_ratio``: the blue-green-red ramp of texels per pixel, computed as the shader
  (``renderer/gl/shaders/chunks/texture.frag``, ``TEX_DEBUG == 2``) computes it, labelled
  1/8 ... 8 at the ratios where it reaches those colours.

``legend_layout`` says where everything goes (tests read the swatches from it); ``draw_legend``
draws it.  No GL and no Qt here.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from . import imaging

__all__ = ["DEBUG_MODES", "ramp_color", "RAMP_TICKS", "LegendLayout", "legend_layout",
           "draw_legend", "draw_titles", "BACKGROUND"]

DEBUG_MODES = ("levels", "texel_ratio")
BACKGROUND = (20, 20, 20)
TEXT = (238, 238, 238)
CAPTION = {"levels": "mip level sampled",
           "texel_ratio": "texels per pixel (blue: magnified, red: minified)"}
RAMP_TICKS = ((0.125, "1/8"), (0.25, "1/4"), (0.5, "1/2"), (1.0, "1"), (2.0, "2"), (4.0, "4"),
              (8.0, "8"))
_GREEN, _BLUE, _RED = (np.array(c, np.float32) for c in ((0.0, 0.8, 0.0), (0.1, 0.2, 1.0),
                                                            (1.0, 0.1, 0.0)))
PAD, SW, GAP, MARGIN = 6, 16, 2, 8


def _lam(ratio: float) -> float:
    return min(max(math.log2(max(ratio, 1e-6)) / 3.0, -1.0), 1.0)


def ramp_color(ratio: float) -> tuple[int, int, int]:
    """The colour the texel-ratio view gives ``ratio`` texels per pixel (as the shader mixes it:
    green at 1, blue at 1/8 and below, red at 8 and above, linear in log2 between)."""
    lam = np.float32(_lam(ratio))
    c = _GREEN + (_BLUE - _GREEN) * -lam if lam < 0.0 else _GREEN + (_RED - _GREEN) * lam
    return tuple(int(v) for v in np.floor(c * np.float32(255.0) + np.float32(0.5)))  # as GL


def _font(size: int = 11):
    from PIL import ImageFont

    try:
        return ImageFont.load_default(size=size)
    except (TypeError, OSError, ImportError):  # Pillow without FreeType: its bitmap font
        return ImageFont.load_default()


@dataclass
class LegendLayout:
    """Where the legend goes in a ``width`` x ``height`` image: the box, the swatches (levels:
    one per level; texel_ratio: one per tick of the ramp, with its colour) and the labels, as
    ``(x0, y0, x1, y1)`` rectangles (x1, y1 exclusive) and ``(x, y, text)``."""

    box: tuple[int, int, int, int]
    swatches: list[tuple[tuple[int, int, int, int], tuple[int, int, int]]] = field(default_factory=list)
    ramp: tuple[int, int, int, int] | None = None
    labels: list[tuple[int, int, str]] = field(default_factory=list)


def _text_width(font, text: str) -> int:
    x0, _y0, x1, _y1 = font.getbbox(text)
    return int(math.ceil(x1 - min(x0, 0)))


def legend_layout(width: int, height: int, mode: str, levels: int, font=None) -> LegendLayout:
    """The layout of debug view ``mode``'s legend; ``levels`` is how many mip levels the
    textures drawn have at most (0 when nothing textured was drawn).  Swatches wrap into rows
    to fit the image's width."""
    if mode not in DEBUG_MODES:
        raise ValueError(f"legend: mode must be one of {', '.join(DEBUG_MODES)}, not {mode!r:.40}")
    font = font or _font()
    th = font.getbbox("Ag0")[3] + 2
    caption = CAPTION[mode] if mode == "texel_ratio" or levels else \
        "mip level sampled (nothing textured was drawn)"
    avail = max(width - 2 * MARGIN - 2 * PAD, SW)
    labels: list[tuple[int, int, str]] = []
    swatches = []
    ramp = None
    x0 = MARGIN + PAD
    if mode == "levels":
        cols = max(1, min(levels, (avail + GAP) // (SW + GAP)))
        colors = imaging.level_tint_colors(levels)
        rows = math.ceil(levels / cols) if levels else 0
        body_w = cols * (SW + GAP) - GAP if levels else 0
        body_h = rows * (SW + th)
        cells = [(i % cols, i // cols) for i in range(levels)]
    else:
        ticks = RAMP_TICKS if avail >= 7 * 26 else RAMP_TICKS[::3]
        body_w = min(avail, max(7 * 30, _text_width(font, CAPTION[mode])))
        body_h = SW + th
        cells = []
    body_w = max(body_w, min(_text_width(font, caption), avail))
    box_w = body_w + 2 * PAD
    box_h = PAD + body_h + th + PAD
    bx0 = MARGIN
    by0 = max(height - MARGIN - box_h, 0)
    y0 = by0 + PAD
    if mode == "levels":
        for i, (c, r) in enumerate(cells):
            sx, sy = x0 + c * (SW + GAP), y0 + r * (SW + th)
            swatches.append(((sx, sy, sx + SW, sy + SW), tuple(int(v) for v in colors[i])))
            labels.append((sx + SW // 2, sy + SW, str(i)))
    else:
        ramp = (x0, y0, x0 + body_w, y0 + SW)
        for ratio, text in ticks:
            t = (_lam(ratio) + 1.0) / 2.0
            sx = x0 + int(round(t * (body_w - 1)))
            swatches.append(((sx, y0, sx + 1, y0 + SW), ramp_color(ratio)))
            labels.append((sx, y0 + SW, text))
    labels.append((x0, y0 + body_h, caption))
    return LegendLayout((bx0, by0, bx0 + box_w, by0 + box_h), swatches, ramp, labels)


def draw_legend(image: np.ndarray, mode: str, levels: int) -> np.ndarray:
    """``image`` (``(h, w, 3|4)`` uint8, top row first) with debug view ``mode``'s legend in
    its bottom-left corner (see ``legend_layout``); a new array, the input is not changed."""
    from PIL import Image, ImageDraw

    a = np.ascontiguousarray(image, dtype=np.uint8)
    h, w = a.shape[:2]
    font = _font()
    lay = legend_layout(w, h, mode, levels, font)
    im = Image.fromarray(a[:, :, :3].copy())
    d = ImageDraw.Draw(im)
    bx0, by0, bx1, by1 = lay.box
    d.rectangle((bx0, by0, bx1 - 1, by1 - 1), fill=BACKGROUND)
    if lay.ramp is not None:
        rx0, ry0, rx1, ry1 = lay.ramp
        n = max(rx1 - rx0, 1)
        for i in range(n):  # the ramp, column by column, in the shader's colours
            ratio = 2.0 ** (3.0 * (2.0 * i / max(n - 1, 1) - 1.0))
            d.line((rx0 + i, ry0, rx0 + i, ry1 - 1), fill=ramp_color(ratio))
        for (x, y, text) in lay.labels[:-1]:
            tw = _text_width(font, text)
            tx = min(max(x - tw // 2, rx0), rx1 - tw)
            d.text((tx, y + 1), text, fill=TEXT, font=font)
    else:
        for (rect, color), (x, y, text) in zip(lay.swatches, lay.labels[:-1], strict=True):
            d.rectangle((rect[0], rect[1], rect[2] - 1, rect[3] - 1), fill=color)
            d.text((x - _text_width(font, text) // 2, y + 1), text, fill=TEXT, font=font)
    x, y, caption = lay.labels[-1]
    d.text((x, y + 1), caption, fill=TEXT, font=font)
    out = np.asarray(im, dtype=np.uint8)
    if a.shape[2] == 4:
        out = np.dstack([out, a[:, :, 3:]])
        out[by0:by1, bx0:bx1, 3] = 255
    return np.ascontiguousarray(out)


def draw_titles(image: np.ndarray, titles: list[tuple[int, str]]) -> np.ndarray:
    """``image`` with each ``(x, text)`` of ``titles`` written in a dark box at the top, from
    column ``x`` (the side-by-side panes of ``frustum render --hidden-surface compare``)."""
    from PIL import Image, ImageDraw

    a = np.ascontiguousarray(image, dtype=np.uint8)
    font = _font()
    im = Image.fromarray(a[:, :, :3].copy())
    d = ImageDraw.Draw(im)
    for x, text in titles:
        tw = _text_width(font, text)
        d.rectangle((x + MARGIN, MARGIN, x + MARGIN + tw + 2 * PAD, MARGIN + SW + PAD), fill=BACKGROUND)
        d.text((x + MARGIN + PAD, MARGIN + PAD // 2), text, fill=TEXT, font=font)
    out = np.asarray(im, dtype=np.uint8)
    if a.shape[2] == 4:
        out = np.concatenate([out, a[:, :, 3:]], axis=2)
    return out
