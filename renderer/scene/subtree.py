"""A node and its subtree from a scene file's ``nodes``, with no scene around them.

A glTF written by Frustum carries a CSG node's operands this way (``extras.frustum.operands``:
see ``renderer.interchange.gltf_nodes``): the nodes are made and linked by the scene file's own
reader (``serialize``), so every check a scene file gets (kinds, fields, ids, cycles, node
count) applies.  A texture image that cannot be used is not an error here either: the texture
shows the placeholder and its ``error`` says why.
"""

from __future__ import annotations

from pathlib import Path

from .fields import quote
from .limits import MAX_NODES
from .linking import is_id as _is_id
from .linking import link as _link
from .node import Node
from .pool import POOL
from .serialize import SceneFormatError, _make_nodes

__all__ = ["subtree_from_dict"]


def subtree_from_dict(data, base_dir: Path | None = None, origin: str = "subtree") -> Node:
    """The node ``data["root"]`` with its subtree, from a scene file's ``nodes`` (no scene, no
    settings): how a glTF Frustum wrote carries a CSG's operands.  Raises ``SceneFormatError``
    as ``scene_from_dict`` does."""
    def err(msg):
        return SceneFormatError(f"{origin}: {msg}")

    if not isinstance(data, dict) or not isinstance(data.get("nodes"), list) or not data["nodes"]:
        raise err("'nodes' must be a non-empty list")
    if len(data["nodes"]) > MAX_NODES:
        raise err(f"{len(data['nodes']):,} nodes: the limit is {MAX_NODES:,}")
    textures: list = []
    with POOL.deferred():
        by_id, specs = _make_nodes(data["nodes"], base_dir, err, textures)
    rid = data.get("root")
    root = by_id.get(rid) if _is_id(rid) else None
    if root is None:
        raise err(f"'root' {quote(rid)} is not a node in this file")
    _link(by_id, specs, root, err)
    return root
