"""A geometry's own drawing state: point size, line width, and front and back polygon modes.

A core profile accepts ``glPolygonMode(GL_FRONT_AND_BACK, ...)`` only.  A shape
(``renderer.scene.shape``) whose front and back faces are drawn in different modes
(``glPolygonMode(GL_FRONT, GL_FILL); glPolygonMode(GL_BACK, GL_LINE)``) is therefore drawn as
two draw groups: one culling back faces, in the front mode; one culling front faces, in the back
mode.  Culling in scope still applies: with back faces culled only the front draw is made (and
with both culled, one draw that shows no polygon), as OpenGL culls before it applies a mode.

In a face's own draw the wireframe is ``glPolygonMode(GL_LINE)`` on the triangles (so lines are
culled with their faces), not the mesh's polygon outlines (``MeshData.edges``), which are lines
and cannot be culled: a quad or polygon drawn in line mode on one face only shows the diagonals
of its triangulation.  ``polygon_edges`` in the state says which (``passes._setup`` reads it).

The View menu's polygon-mode override beats a node's own modes, as it beats every RenderState.
Point and line primitives have no faces: their state is one draw with the node's sizes.
"""

from __future__ import annotations

__all__ = ["node_states"]


def node_states(node, state: dict, display: dict) -> list[dict]:
    """The states to draw ``node`` with: ``[state]`` for a node without its own drawing state,
    else one or two states (front and back faces) with the node's values applied.  ``display``
    holds the viewport's overrides, which win."""
    own = getattr(node, "draw_state", None)
    if own is None:
        return [state]
    own = own()
    if not own:
        return [state]
    base = {**state}
    for k in ("point_size", "line_width"):
        if k in own and k not in display:
            base[k] = own[k]
    if node.mesh.mode != "triangles":
        return [base]
    front = own.get("polygon_front", state["polygon_mode"])
    back = own.get("polygon_back", state["polygon_mode"])
    if "polygon_mode" in display:
        front = back = display["polygon_mode"]
    if front == back:
        return [{**base, "polygon_mode": front}]
    cull = state["cull"]
    faces = []
    if cull in ("none", "front"):  # the back faces are drawn
        faces.append({**base, "cull": "front" if cull == "none" else cull, "polygon_mode": back,
                      "polygon_edges": False})
    if cull in ("none", "back"):  # the front faces are drawn
        faces.append({**base, "cull": "back", "polygon_mode": front, "polygon_edges": False})
    if cull == "front_and_back":
        faces.append({**base, "polygon_mode": front, "polygon_edges": False})
    return faces
