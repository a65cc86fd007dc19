"""``frustum export SCENE -o OUT [--node NAME]``: a scene (or one node's subtree) to a file other
tools open, by the output's suffix: ``.glb`` / ``.gltf`` (glTF 2.0: the scene graph with shared
meshes, materials, textures, lights and cameras), ``.obj`` (with its ``.mtl`` and textures beside
it), ``.stl`` or ``.ply`` (what is drawn, world transforms baked); see
``renderer.interchange.export``.  ``SCENE`` is anything ``frustum render`` takes.  What the format
cannot carry is listed on stderr as ``frustum: note: ...`` lines; bad input (an unreadable scene,
an unknown node, an output that cannot be written, another suffix) is one line and status 2.
"""

from __future__ import annotations

import sys

__all__ = ["cmd_export"]


def _source(spec: str, warnings: list, load_any):
    """The scene to export: a model file converted as it is (no framing camera or head-light
    added, as ``frustum FILE`` adds to look at it), anything else as ``frustum render`` loads it."""
    from pathlib import Path

    from renderer.interchange.importers import IMPORT_SUFFIXES

    from .model_scene import model_scene

    if Path(spec).suffix.lower() in IMPORT_SUFFIXES and Path(spec).exists():
        return model_scene(Path(spec), warnings, viewing=False)
    return load_any(spec, warnings)


def cmd_export(argv) -> int:
    from app.cli import _one_line, _Parser, find_node, load_any

    p = _Parser(prog="frustum export",
                description="Write a scene, or a node's subtree, as glTF 2.0 (.glb, .gltf), OBJ, STL or PLY.")
    p.add_argument("scene", help="scene file, mesh file, or example:KEY")
    p.add_argument("-o", "--output", required=True,
                   help="file to write: .glb, .gltf (+ .bin and images), .obj (+ .mtl), .stl or .ply")
    p.add_argument("--node", help="export only this node (name or id) and what is below it")
    args = p.parse_args(argv)
    from renderer.interchange.export import check_target, export_file

    try:
        out = check_target(args.output)
        warnings: list = []
        scene = _source(args.scene, warnings, load_any)
        node = find_node(scene, args.node) if args.node is not None else None
        notes = export_file(scene, out, node=node)
    except (ValueError, OSError) as exc:
        print(f"frustum: {_one_line(exc)}", file=sys.stderr)
        return 2
    for line in warnings:
        print(f"frustum: warning: {_one_line(line)}", file=sys.stderr)
    for line in notes:
        print(f"frustum: note: {_one_line(line)}", file=sys.stderr)
    what = f"node {node.name!r}" if node is not None else "the scene"
    print(f"wrote {out} ({what})")
    return 0
