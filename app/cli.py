"""The ``frustum`` command.

    frustum [SCENE]                            open the app (optionally with a scene or mesh file)
    frustum render SCENE -o out.png [--size WxH] [--shading flat|gouraud|phong] [--wireframe]
    frustum examples                           list the built-in course examples

``SCENE`` is a scene file (``.json``), a mesh file trimesh reads (``.obj``, ``.stl``, ...), or a
built-in example as ``example:KEY`` (or just ``KEY``).  Rendering needs no display: it uses a
headless EGL context.  Bad input prints one line naming the problem and exits with status 2.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

__all__ = ["main", "load_any"]


def load_any(spec: str):
    """A ``Scene`` from a scene file, a mesh file or an example key; ValueError when none fits."""
    from renderer.examples import EXAMPLES, build_example
    from renderer.geometry.load import MESH_SUFFIXES
    from renderer.scene import load_scene

    key = spec[len("example:"):] if spec.startswith("example:") else None
    path = Path(spec)
    if key is None and not path.exists() and spec in EXAMPLES:
        key = spec
    if key is not None:
        return build_example(key)
    if path.suffix.lower() in MESH_SUFFIXES:
        return mesh_scene(path)
    if not path.exists():
        raise ValueError(f"{spec!r} is neither a file nor a built-in example (see 'frustum examples')")
    return load_scene(path)


def mesh_scene(path: Path):
    """A scene showing one imported mesh under a head-light."""
    from renderer.geometry.load import load_mesh
    from renderer.scene import Geometry, Group, Light, Material, Scene

    root = Group("Root")
    root.add_child(Light("Light", position=(0.3, 0.5, 1.0, 0.0)))
    mat = root.add_child(Material.preset("silver", "Material"))
    mat.add_child(Geometry(mesh=load_mesh(path), name=path.stem, source=str(path.resolve())))
    return Scene(root)


def _size(text: str) -> tuple[int, int]:
    try:
        w, h = (int(v) for v in text.lower().split("x"))
    except ValueError:
        raise argparse.ArgumentTypeError(f"size {text!r} must look like 800x600") from None
    if not (1 <= w <= 16384 and 1 <= h <= 16384):
        raise argparse.ArgumentTypeError(f"size {text!r} must be between 1x1 and 16384x16384")
    return w, h


def render_to_file(scene, out: Path, size: tuple[int, int], samples: int = 0):
    import renderer.offscreen as off  # first: it picks PyOpenGL's EGL platform
    from renderer.gl import Renderer
    from renderer.view import scene_camera_matrices

    w, h = size
    with off.OffscreenContext(w, h, samples=samples) as ctx:
        r = Renderer()
        view, proj = scene_camera_matrices(scene, w / h)
        stats = r.render(scene, view, proj)
        img = ctx.read()
        r.release()
    off.save_png(img, out)
    return stats


def _cmd_render(argv) -> int:
    p = argparse.ArgumentParser(prog="frustum render", description="Render a scene to a PNG, headless.")
    p.add_argument("scene", help="scene file, mesh file, or example:KEY")
    p.add_argument("-o", "--output", required=True, type=Path, help="PNG file to write")
    p.add_argument("--size", type=_size, default=(800, 600), help="WIDTHxHEIGHT (default 800x600)")
    p.add_argument("--shading", choices=("flat", "gouraud", "phong"), help="override the shading model")
    p.add_argument("--wireframe", action="store_true", help="draw polygons as lines")
    p.add_argument("--samples", type=int, default=0, help="multisample anti-aliasing (e.g. 4)")
    args = p.parse_args(argv)
    from renderer.errors import ContextError

    try:
        scene = load_any(args.scene)
        if args.shading:
            scene.settings.shading = args.shading
        if args.wireframe:
            scene.settings.polygon_mode = "line"
        if not args.output.parent.exists():
            raise ValueError(f"output folder {str(args.output.parent)!r} does not exist")
        stats = render_to_file(scene, args.output, args.size, args.samples)
    except (ValueError, ContextError) as exc:
        print(f"frustum: {exc}", file=sys.stderr)
        return 2
    print(f"wrote {args.output} ({args.size[0]}x{args.size[1]}, {stats.draw_calls} draw calls, "
          f"{stats.triangles:,} triangles)")
    return 0


def _cmd_examples(argv) -> int:
    from renderer.examples import EXAMPLES

    p = argparse.ArgumentParser(prog="frustum examples", description="List the built-in examples.")
    p.parse_args(argv)
    width = max(map(len, EXAMPLES))
    for key, (title, _fn) in EXAMPLES.items():
        print(f"example:{key:<{width}}  {title}")
    return 0


def main(argv=None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    if argv and argv[0] == "render":
        return _cmd_render(argv[1:])
    if argv and argv[0] == "examples":
        return _cmd_examples(argv[1:])
    if argv and argv[0] in ("-V", "--version"):
        from renderer import __version__

        print(f"frustum {__version__}")
        return 0
    p = argparse.ArgumentParser(prog="frustum", description="Explore and edit 3-D scenes.",
                                epilog="subcommands: render, examples (frustum render --help)")
    p.add_argument("scene", nargs="?", help="scene file, mesh file or example:KEY to open")
    p.add_argument("--quit-after", type=float, metavar="SECONDS",
                   help="close the window this long after its first frame (smoke tests); prints timings")
    args = p.parse_args(argv)
    from app.main import run_gui

    return run_gui(args.scene, quit_after=args.quit_after)


if __name__ == "__main__":
    sys.exit(main())
