"""A geometry's own drawing state: point size, line width, and front and back polygon modes.

A core profile accepts ``glPolygonMode(GL_FRONT_AND_BACK, ...)`` only.  A shape
(``renderer.scene.shape``) whose front and back faces are drawn in different modes
(``glPolygonMode(GL_FRONT, GL_FILL); glPolygonMode(GL_BACK, GL_LINE)``) is therefore drawn as
two draw groups: one culling back faces, in the front mode; one culling front faces, in the back
mode.  Culling in scope still applies: with back faces culled only the front draw is made (and
with both culled, one draw that shows no polygon), as OpenGL culls before it applies a mode.

The back faces are drawn first, then the front faces: where a pixel of one face's points or
lines falls on a pixel of the other's at the same depth (a folded strip's shared vertex, a
non-simple polygon overlapping itself), OpenGL's primitive order decides which shows and
Frustum shows the front face's.

In a face's own draw the wireframe of triangles is ``glPolygonMode(GL_LINE)`` on them, culled
with their faces; quads and polygons draw their outlines (``MeshData.edges``) without the
diagonals, and since lines cannot be culled, the outline edges of the triangles facing that
way are chosen each frame (``renderer.gl.face_edges``; ``edge_faces`` in the state says which
face: ``"front"`` or ``"back"``).

A face in line or point mode under culling in scope is drawn the same way (the outlines, or
their vertices, of the faces not culled), also when both faces are in that mode.  The View
menu's polygon-mode override beats a node's own modes, as it beats every RenderState.
``unfilled`` in the state tells the shape that a face is not filled, which changes Mesa's split
of a quad (``Shape.mesh_for``).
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
    if front != "fill" or back != "fill":
        base["unfilled"] = True  # (Mesa splits quads along 1-3 then: Shape.mesh_for)
    cull = display.get("cull", state["cull"])  # (View > Culling beats the scene's, not the faces')
    if front == back and (cull == "none" or front == "fill"):
        return [{**base, "polygon_mode": front}]
    faces = []
    if cull in ("none", "front"):  # the back faces are drawn
        faces.append({**base, "cull": "front" if cull == "none" else cull, "polygon_mode": back,
                      "edge_faces": "back"})
    if cull in ("none", "back"):  # the front faces are drawn
        faces.append({**base, "cull": "back", "polygon_mode": front, "edge_faces": "front"})
    if cull == "front_and_back":
        faces.append({**base, "polygon_mode": front, "edge_faces": "none"})
    return faces
