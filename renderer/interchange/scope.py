"""The state in scope at a node, resolved as the renderer resolves it (``renderer.gl.renderlist``).

A scope is ``(material, texture, state)``: the nearest ``Material`` node (its ``applied`` front
material; None for OpenGL's default), the nearest ``Texture`` node (or None) and the
``RenderState`` values merged from ``STATE_DEFAULTS`` and the scene settings down.  A
geometry's own material and texture beat these (the exporters apply that).  ``initial_scope``
gives the scope above a node on its first path in the scene, with the world matrix of its
parent there, so that exporting a subtree resolves what is above it as drawing does.
"""

from __future__ import annotations

import numpy as np

from ..scene.state import STATE_DEFAULTS

__all__ = ["enter", "initial_scope"]


def enter(node, scope: tuple) -> tuple:
    """The scope below ``node`` given the scope ``node`` is in."""
    mat, tex, state = scope
    kind = node.kind
    if kind == "render_state":
        ov = node.overrides()
        return (mat, tex, {**state, **ov}) if ov else scope
    if kind == "material":
        return (node.applied(mat, None)[0], tex, state)
    if kind == "texture":
        return (mat, node, state)
    return scope


def initial_scope(scene, node) -> tuple[tuple, np.ndarray]:
    """``(scope, parent world matrix)`` above ``node`` on its first path from the root."""
    state = dict(STATE_DEFAULTS)
    state.update(scene.settings.overrides())
    scope = (None, None, state)
    world = np.eye(4)
    if node is not scene.root:
        paths = scene.paths(node)
        for above in (paths[0][:-1] if paths else ()):
            scope = enter(above, scope)
            if hasattr(above, "_slot"):
                world = world @ above.local_matrix
    return scope, world
