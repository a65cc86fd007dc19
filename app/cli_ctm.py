"""``frustum ctm``: the F1 inspector's report on the command line, as the course's Example 3c
message box prints it.

    frustum ctm SCENE [--node NAME] [--aspect W/H] [--vertex N]

prints, for the node (the root by default) seen through the scene's active camera (or the
framing view when it has none): the projection as the GL calls that build it and
GL_PROJECTION_MATRIX, the node's own matrix M with its decomposition, the composed model matrix
C, GL_MODELVIEW_MATRIX = V C, each in math order and in glGetFloatv's column-major order, the
stack from the root, the course's note where the path holds Example 3b's C, and a vertex walk.
Bad input is one line on stderr and status 2.
"""

from __future__ import annotations

import sys

__all__ = ["cmd_ctm"]


def _aspect(text: str) -> float:
    import argparse

    try:
        if "/" in text:
            w, h = text.split("/", 1)
            v = float(w) / float(h)
        else:
            v = float(text)
    except (ValueError, ZeroDivisionError):
        raise argparse.ArgumentTypeError(f"aspect must be a number or W/H, got {text!r}") from None
    if not v > 0 or v == float("inf"):
        raise argparse.ArgumentTypeError(f"aspect must be > 0, got {text!r}")
    return v


def cmd_ctm(argv) -> int:
    """Run ``frustum ctm`` with ``argv`` (the arguments after ``ctm``); the exit status."""
    from app.cli import _one_line, _Parser, find_node, load_any

    p = _Parser(prog="frustum ctm",
                description="Print the CTM inspector's report (F1) for one node of a scene.")
    p.add_argument("scene", help="scene file, mesh file, or example:KEY")
    p.add_argument("--node", help="the node's name (or id); default: the root")
    p.add_argument("--aspect", type=_aspect, default=1.0, help="viewport width/height (default 1)")
    p.add_argument("--vertex", type=int, default=0, help="the vertex to walk (default 0)")
    args = p.parse_args(argv)
    from renderer.ctm import ctm_report
    from renderer.view import scene_camera_matrices

    try:
        scene = load_any(args.scene)
        node = find_node(scene, args.node) if args.node else scene.root
        paths = scene.paths(node)
        if not paths:
            raise ValueError(f"node {args.node!r} is not reachable from the root")
        view, proj = scene_camera_matrices(scene, args.aspect)
        cam = scene.active_camera
        calls = cam.projection_calls(args.aspect) if cam is not None else None
        size = (round(480 * args.aspect), 480)
        report = ctm_report(scene, tuple(paths[0]), view, proj, size, args.vertex, projection_calls=calls)
    except (ValueError, OSError) as exc:
        print(f"frustum: {_one_line(exc)}", file=sys.stderr)
        return 2
    print(report.text())
    return 0
