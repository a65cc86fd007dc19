"""The panel of a node with no specialised panel: its fields."""

from __future__ import annotations

from ..inspector import FieldsPanel
from .base import Panel

__all__ = ["GenericPanel"]


class GenericPanel(Panel):
    def __init__(self, *a):
        super().__init__(*a)
        self.add(FieldsPanel(self.node, self.editor, self.report))
        self.finish()
