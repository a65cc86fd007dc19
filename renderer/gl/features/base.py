"""``Feature``: the interface every shader feature module implements (see the package doc)."""

from __future__ import annotations

__all__ = ["Feature"]


class Feature:
    name = "feature"
    chunks: dict[str, str] = {}  # skeleton point -> chunk file in shaders/chunks
    DEFAULTS: dict[str, int] = {}  # the feature's #defines when it is off
    OFF = None  # the key's values when the feature is off (read through ProgramKey attributes)

    def key(self, ctx):
        """This feature's part of the program key for one draw, or None when it is off."""
        return None

    def defines(self, key) -> dict[str, int]:
        return {}

    def needs_eye(self, key) -> bool:
        """True when the chunks read ``v_eye`` (the lighting-frame position)."""
        return False

    def attributes(self, key) -> tuple[str, ...]:
        """Vertex attributes read besides the position: "normal", "uv", "color"."""
        return ()

    def bind(self, prog, group, frame) -> None:
        """Set this feature's uniforms and samplers for ``group`` (its program is in use)."""

    def __repr__(self) -> str:
        return f"<feature {self.name}>"
