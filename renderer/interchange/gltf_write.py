"""``write_gltf``: a Frustum scene (or a subtree) as a glTF 2.0 file that other tools open.

The document is built with pygltflib's classes (``gltf_buffers`` serialises it: pygltflib's own
``to_json`` is too slow for 20,000 nodes) in four parts, each a small module:

* ``gltf_nodes``: the hierarchy, transforms (TRS where exact, else matrix), cameras, lights
  (``KHR_lights_punctual``) and ``extras.frustum`` on every node;
* ``gltf_meshes``: each ``MeshData`` written once as accessors, glTF meshes and materials
  (``pbr``: Blinn-Phong to metallic-roughness; the blending and culling state in scope as
  ``alphaMode`` and ``doubleSided``; ``KHR_materials_unlit`` where lighting is off;
  ``KHR_texture_transform`` from the texture matrix);
* ``gltf_textures``: textures, samplers (wrap and filter modes) and images;
* ``gltf_animation``: ``Spin`` and ``Keyframes`` nodes as glTF animations;
* ``gltf_buffers``: the binary buffer (4-byte aligned views, ``min``/``max`` on positions), the
  JSON and the GLB container.

By suffix: ``.glb`` is one file with the images inside; ``.gltf`` writes the JSON, ``NAME.bin``
and the images as ``NAME_IMAGE.png`` (or ``.jpg``) beside it.  Each file is written to a
temporary file and renamed (``renderer.scene.fileio.atomic_write_bytes``), the .gltf last, so a
failure leaves no .gltf pointing at files that are not there.  ``asset.generator`` is
"Frustum VERSION", which tells Frustum's importer to trust ``extras.frustum``; the glTF scene's
``extras.frustum`` carries the scene settings, the active camera's id and the exported node's id.
A subtree (``node=``) is written with the state in scope above it resolved onto its materials,
and under one more glTF node with its parent's world matrix when that is not the identity (two,
when that matrix is not a TRS: ``gltf_placement``).
"""

from __future__ import annotations

import os
from pathlib import Path
from urllib.parse import quote

import pygltflib as g

from .gltf_animation import add_animations
from .gltf_buffers import BufferBuilder, document_json, glb_bytes
from .gltf_meshes import MeshWriter
from .gltf_nodes import NodeWriter
from .gltf_textures import TextureWriter

__all__ = ["write_gltf", "GLTF_SUFFIXES", "build_document"]

GLTF_SUFFIXES = (".glb", ".gltf")


def _generator() -> str:
    from .. import __version__

    return f"Frustum {__version__}"


def build_document(scene, *, node=None, stem: str | None = None):
    """The glTF document of ``scene`` (or the subtree at ``node``) without writing it.

    Returns ``(doc, blob, files, notes)``: the ``pygltflib.GLTF2``, its binary buffer, the image
    files to write beside a .gltf (``(name, bytes)``; ``stem`` names them, None embeds the
    images in the buffer, for a .glb) and one-line notes on what glTF could not carry."""
    top = scene.root if node is None else node
    if node is not None and node not in scene:
        raise ValueError(f"cannot export {getattr(node, 'name', node)!r}: it is not in the scene")
    notes: list[str] = []
    used: set[str] = set()
    doc = g.GLTF2(asset=g.Asset(generator=_generator(), version="2.0"))
    buffers = BufferBuilder(doc)
    textures = TextureWriter(doc, buffers, notes, stem=stem)
    meshes = MeshWriter(doc, buffers, textures, notes, used)
    writer = NodeWriter(doc, meshes, textures, notes, used, scene)
    root = writer.write(top)
    if node is not None:
        root = _placed_in_world(doc, scene, top, root, notes)
    add_animations(doc, buffers, writer.animated, notes)
    cam = scene.active_camera
    extras = {"root": top.id, "settings": {k: (list(v) if type(v) is tuple else v)
                                           for k, v in scene.settings.overrides().items()}}
    if cam is not None:
        extras["active_camera"] = cam.id
    doc.scenes = [g.Scene(name=top.name, nodes=[root], extras={"frustum": extras})]
    doc.scene = 0
    if writer.light_list:
        doc.extensions = {"KHR_lights_punctual": {"lights": writer.light_list}}
    doc.extensionsUsed = sorted(used)
    blob = buffers.blob()
    if blob:
        doc.buffers = [g.Buffer(byteLength=len(blob), uri=None if stem is None else quote(f"{stem}.bin"))]
    return doc, blob, textures.files, notes


def _placed_in_world(doc, scene, top, root: int, notes: list) -> int:
    """A subtree whose parent is not at the origin goes under one more glTF node holding the
    parent's world matrix, so other tools (and a Frustum import: a Transform) show it where it
    is in the scene, as Blender's "selected objects" export keeps their world placement."""
    import numpy as np

    from .gltf_placement import Split, place_all
    from .scope import initial_scope

    world = initial_scope(scene, top)[1]
    if np.array_equal(world, np.eye(4)):
        return root
    parent = scene.paths(top)[0][-2]
    d = {"name": f"{parent.name} (world placement)", "children": [root]}
    (split,) = place_all([(d, world)])
    if isinstance(split, Split):  # (not a TRS: a second node below, as gltf_nodes splits one)
        if split.projective:
            notes.append(f"the world placement of {top.name!r} is projective, which glTF cannot "
                         "say; written without its projective row")
        if split.inner is not None:
            doc.nodes.append({"name": f"{parent.name} (world placement rotation)",
                              "rotation": split.inner, "children": [root]})
            d["children"] = [len(doc.nodes) - 1]
    doc.nodes.append(d)
    return len(doc.nodes) - 1


def write_gltf(scene, path, *, node=None) -> list[str]:
    """Write ``scene`` (or the subtree at ``node``) to ``path``: a .glb, or a .gltf with its
    .bin and images beside it.

    Parameters
    ----------
    scene : renderer.scene.Scene
        The scene; its settings and active camera go into the glTF scene's extras.
    path : str or os.PathLike
        The file to write; its suffix (.glb or .gltf) chooses the form.
    node : renderer.scene.Node, optional
        Export only this node and what is below it, with the state in scope above it resolved
        onto its materials, under a node holding its parent's world matrix when that is not
        the identity (so it stays where it is in the scene).

    Returns
    -------
    list of str
        One-line notes on what glTF cannot carry (approximations, left-out features).

    Raises
    ------
    ValueError
        One line: a suffix that is not .glb or .gltf, a node not in the scene, or a file that
        cannot be written (``FileWriteError``); nothing is left half-written.
    """
    from ..scene.fileio import atomic_write_bytes

    path = Path(os.fspath(path))
    suffix = path.suffix.lower()
    if suffix not in GLTF_SUFFIXES:
        raise ValueError(f"cannot export to {str(path)!r}: a glTF file name ends in .glb or .gltf")
    if suffix == ".glb":
        doc, blob, _files, notes = build_document(scene, node=node)
        atomic_write_bytes(path, glb_bytes(document_json(doc), blob))
        return notes
    doc, blob, files, notes = build_document(scene, node=node, stem=path.stem)
    folder = path.parent
    if blob:
        atomic_write_bytes(folder / f"{path.stem}.bin", blob)
    for name, data in files:
        atomic_write_bytes(folder / name, data)
    atomic_write_bytes(path, (document_json(doc, indent=2) + "\n").encode("utf-8"))
    return notes
