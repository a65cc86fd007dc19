"""pyqtgraph plots for the light panel: intensity against distance, and the spot falloff."""

from __future__ import annotations

import numpy as np
import pyqtgraph as pg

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


class AttenuationPlot(pg.PlotWidget):
    def __init__(self, parent=None):
        super().__init__(parent)
        self.setMinimumHeight(140)
        self.setLabel("bottom", "distance")
        self.setLabel("left", "1 / (kc + kl d + kq d\u00b2)")
        self.curve = self.plot(pen=pg.mkPen("#c0392b", width=2))

    def update_curve(self, k0, k1, k2):
        d, y = attenuation_curve(k0, k1, k2)
        self.curve.setData(d, np.minimum(y, 10.0))


class SpotPlot(pg.PlotWidget):
    def __init__(self, parent=None):
        super().__init__(parent)
        self.setMinimumHeight(140)
        self.setLabel("bottom", "angle from the spot axis (degrees)")
        self.setLabel("left", "spot factor")
        self.curve = self.plot(pen=pg.mkPen("#2471a3", width=2))

    def update_curve(self, cutoff, exponent):
        a, f = spot_curve(min(cutoff, 90.0) if cutoff != 180 else 90.0, exponent)
        self.curve.setData(a, f)
