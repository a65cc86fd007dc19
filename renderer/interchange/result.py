"""What an import gives: the subtree, its cameras and lights, a summary and one-line notes."""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

from ..scene import Camera, Group, Light

__all__ = ["ImportedScene", "ImportSummary", "ImportCancelled"]


class ImportCancelled(Exception):
    """Raised by a reader whose ``cancelled()`` callback said yes; nothing was imported."""


@dataclass(frozen=True)
class ImportSummary:
    """Counts of what a file brought in, and what was approximated on the way (one line each)."""

    nodes: int = 0
    meshes: int = 0
    triangles: int = 0
    materials: int = 0
    textures: int = 0
    lights: int = 0
    cameras: int = 0
    approximated: tuple[str, ...] = ()

    def line(self) -> str:
        """One status-bar line: ``"12 nodes, 3 meshes, 5,120 triangles, 2 materials, ..."``."""
        parts = [f"{self.nodes:,} node{'s' * (self.nodes != 1)}",
                 f"{self.meshes:,} mesh{'es' * (self.meshes != 1)}",
                 f"{self.triangles:,} triangle{'s' * (self.triangles != 1)}",
                 f"{self.materials:,} material{'s' * (self.materials != 1)}",
                 f"{self.textures:,} texture{'s' * (self.textures != 1)}"]
        if self.lights:
            parts.append(f"{self.lights} light{'s' * (self.lights != 1)}")
        if self.cameras:
            parts.append(f"{self.cameras} camera{'s' * (self.cameras != 1)}")
        if self.approximated:
            parts.append(f"{len(self.approximated)} approximated")
        return ", ".join(parts)

    def lines(self) -> list[str]:
        """The dialog's text: the counts, then each approximation on its own line."""
        out = [self.line()]
        if self.approximated:
            out.append("Approximated:")
            out.extend(f"  {a}" for a in self.approximated)
        return out


class ImportedScene(NamedTuple):
    """``root``: a ``Group`` named after the file, holding the imported subtree; ``cameras``
    (the first is the one to make active) and ``lights`` inside it; ``summary``; ``warnings``:
    one-line notes about what was left out (a missing texture image ...); ``settings``: the
    scene-wide ``RenderState`` values a Frustum-written file carries (``{}`` for others), for a
    document opened from the file (an import into a scene keeps that scene's settings)."""

    root: Group
    cameras: tuple[Camera, ...] = ()
    lights: tuple[Light, ...] = ()
    summary: ImportSummary = ImportSummary()
    warnings: tuple[str, ...] = ()
    settings: dict = {}
