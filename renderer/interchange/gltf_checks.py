"""The node graph of a glTF, checked before anything is built.

``scene_roots(src)`` checks every node's references (``children``, ``mesh``, ``camera``, the
``KHR_lights_punctual`` light) and the scene's ``nodes``, refuses cycles ("nodes[2]: cycle
through nodes[5]": nodes[2] is reached again from nodes[5]) and returns the root node indices of
the scene to import: ``scene``, else the first of ``scenes``, else (a file with no scenes)
every node that is nobody's child.

glTF requires the node hierarchy to be a set of disjoint trees; a node that is the child of
two parents is not refused but becomes one shared node (Frustum's graph is a DAG), with a note.
"""

from __future__ import annotations

from .gltf_source import GltfSource

__all__ = ["scene_roots", "node_light"]


def node_light(src: GltfSource, i: int):
    """The ``KHR_lights_punctual`` light index of ``nodes[i]`` (checked), or None."""
    ext = (src.gltf.nodes[i].extensions or {}).get("KHR_lights_punctual")
    if ext is None:
        return None
    where = f"nodes[{i}].extensions.KHR_lights_punctual.light"
    if not isinstance(ext, dict):
        src.fail(f"nodes[{i}].extensions.KHR_lights_punctual", "is not an object")
    lights = lights_of(src)
    n = ext.get("light")
    if not isinstance(n, int) or isinstance(n, bool):
        src.fail(where, f"{n!r} is not an index into the lights")
    if not 0 <= n < len(lights):
        src.fail(where, f"{n} is out of range")
    return n


def lights_of(src: GltfSource) -> list:
    """The file's ``extensions.KHR_lights_punctual.lights`` (checked to be a list of objects)."""
    ext = (src.gltf.extensions or {}).get("KHR_lights_punctual") or {}
    lights = ext.get("lights", []) if isinstance(ext, dict) else None
    if not isinstance(lights, list) or not all(isinstance(x, dict) for x in lights):
        src.fail("extensions.KHR_lights_punctual.lights", "is not a list of objects")
    return lights


def _check_node(src: GltfSource, i: int) -> list[int]:
    node = src.gltf.nodes[i]
    where = f"nodes[{i}]"
    src.index(node.mesh, "meshes", f"{where}.mesh", optional=True)
    src.index(node.camera, "cameras", f"{where}.camera", optional=True)
    node_light(src, i)
    if node.skin is not None:
        src.index(node.skin, "skins", f"{where}.skin")
    kids = node.children or []
    if not isinstance(kids, list):
        src.fail(f"{where}.children", "is not a list")
    for k, c in enumerate(kids):
        src.index(c, "nodes", f"{where}.children[{k}]")
    if len(set(kids)) != len(kids):
        src.fail(f"{where}.children", "names a node twice")
    return kids


def scene_roots(src: GltfSource) -> tuple[list[int], list[str]]:
    """``(root node indices, notes)`` of the scene to import (see the module doc)."""
    gltf = src.gltf
    nodes = gltf.nodes or []
    children = [_check_node(src, i) for i in range(len(nodes))]
    parents = [0] * len(nodes)
    for kids in children:
        for c in kids:
            parents[c] += 1
    # cycles: an iterative depth-first search, colouring nodes on the current path
    state = [0] * len(nodes)  # 0 new, 1 on the path, 2 done
    for start in range(len(nodes)):
        if state[start]:
            continue
        stack = [(start, iter(children[start]))]
        state[start] = 1
        while stack:
            here, it = stack[-1]
            nxt = next(it, None)
            if nxt is None:
                state[here] = 2
                stack.pop()
            elif state[nxt] == 1:
                src.fail(f"nodes[{nxt}]", f"cycle through nodes[{here}]")
            elif state[nxt] == 0:
                state[nxt] = 1
                stack.append((nxt, iter(children[nxt])))
    notes = []
    shared = [i for i, n in enumerate(parents) if n > 1]
    if shared:
        notes.append(f"{src.name}: nodes[{shared[0]}] has {parents[shared[0]]} parents (glTF "
                     f"nodes have one): imported as one shared node")
    scenes = gltf.scenes or []
    if scenes:
        s = 0 if gltf.scene is None else src.index(gltf.scene, "scenes", "scene")
        roots = scenes[s].nodes or []
        for k, r in enumerate(roots):
            src.index(r, "nodes", f"scenes[{s}].nodes[{k}]")
        if len(set(roots)) != len(roots):
            src.fail(f"scenes[{s}].nodes", "names a node twice")
        return list(roots), notes
    return [i for i in range(len(nodes)) if parents[i] == 0], notes
