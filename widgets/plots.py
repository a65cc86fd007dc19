"""pyqtgraph plots for the light panel: intensity against distance, and the spot falloff.

The plots sit in the scrolling inspector, so they are small and fixed in height, and the
mouse wheel scrolls the inspector unless the plot has focus (click it first to zoom, as in a
three.js/Blender side panel).
"""

from __future__ import annotations

import numpy as np
import pyqtgraph as pg
from PySide6.QtCore import QSize, Qt
from PySide6.QtWidgets import QSizePolicy

__all__ = ["AttenuationPlot", "SpotPlot", "attenuation_curve", "spot_curve"]

pg.setConfigOptions(antialias=True, background="w", foreground="k")


def attenuation_curve(k0, k1, k2, max_d=20.0, n=200):
    d = np.linspace(0.0, max_d, n)
    denom = k0 + k1 * d + k2 * d * d
    with np.errstate(divide="ignore"):
        return d, np.where(denom > 0, 1.0 / np.maximum(denom, 1e-12), np.inf)


def spot_curve(cutoff, exponent, n=361):
    """Falloff ``cos(a)^exponent`` inside the cone, 0 outside, for a in [-90, 90] degrees."""
    a = np.linspace(-90.0, 90.0, n)
    c = np.cos(np.radians(a))
    f = np.where(np.abs(a) <= cutoff, np.power(np.maximum(c, 0.0), exponent), 0.0)
    return a, f


class _PanelPlot(pg.PlotWidget):
    """A plot that takes the wheel only while focused (it gets focus from a click)."""

    HEIGHT = 150

    def __init__(self, parent=None):
        super().__init__(parent)
        self.setFocusPolicy(Qt.ClickFocus)
        self.setFixedHeight(self.HEIGHT)
        self.setMinimumWidth(120)
        self.setSizePolicy(QSizePolicy.Ignored, QSizePolicy.Fixed)

    def sizeHint(self):
        return QSize(200, self.HEIGHT)

    def minimumSizeHint(self):
        return QSize(120, self.HEIGHT)

    def wheelEvent(self, ev):
        if not self.hasFocus():
            ev.ignore()  # Qt passes it on to the scroll area
            return
        super().wheelEvent(ev)


class AttenuationPlot(_PanelPlot):
    def __init__(self, parent=None):
        super().__init__(parent)
        self.setLabel("bottom", "distance")
        self.setLabel("left", "intensity")
        self.curve = self.plot(pen=pg.mkPen("#c0392b", width=2))

    def update_curve(self, k0, k1, k2):
        d, y = attenuation_curve(k0, k1, k2)
        self.curve.setData(d, np.minimum(y, 10.0))


class SpotPlot(_PanelPlot):
    def __init__(self, parent=None):
        super().__init__(parent)
        self.setLabel("bottom", "angle from the axis (\u00b0)")
        self.setLabel("left", "spot factor")
        self.curve = self.plot(pen=pg.mkPen("#2471a3", width=2))

    def update_curve(self, cutoff, exponent):
        a, f = spot_curve(min(cutoff, 90.0) if cutoff != 180 else 90.0, exponent)
        self.curve.setData(a, f)
