"""The ``frustum`` command.

    frustum [SCENE]                            open the app (optionally with a scene or mesh file)
    frustum render SCENE -o out.png [--size WxH] [--shading flat|gouraud|phong] [--wireframe]
                   [--samples 0..16] [--texture-debug off|levels|texel_ratio [--no-legend]]
                   [--time SECONDS] [--frames N --fps F -o out_%04d.png]
    frustum examples                           list the built-in course examples
    frustum export-mesh SCENE --node NAME -o OUT.stl|obj|ply [--world]
                                               write a geometry's mesh (a CSG node's result)
    frustum export SCENE -o OUT.glb|gltf|obj|stl|ply [--node NAME]
                                               the scene (or a subtree) for other tools (cli_export)
    frustum ctm SCENE [--node NAME] [--aspect W/H] [--vertex N]
                                               print the F1 inspector's report (app/cli_ctm.py)
    frustum course 2|3|3a|4                    what the course's console program prints (cli_course)
    frustum traverse SCENE [--order dfs-pre|dfs-post|bfs|all]
                                               a scene's nodes in traversal order (Example 4)

``SCENE`` is a scene file (``.json``), a mesh file trimesh reads (``.obj``, ``.stl``, ...), or a
built-in example as ``example:KEY`` (or just ``KEY``).  Rendering needs no display: it uses a
headless EGL context.  Bad input prints one line naming the problem and exits with status 2:
an unreadable scene or mesh, an output that is empty, a folder, a device or in a missing or
read-only folder (checked before rendering; the PNG is written to a temporary file and renamed),
``--samples`` outside 0..16 (and above the GL's ``GL_MAX_SAMPLES`` it is lowered, with a note),
an unknown command or file, or no display for the GUI.  A texture whose image is missing or
corrupt is not an error: the scene renders with the placeholder image and a
``frustum: warning: ...`` line on stderr says which.
``--texture-debug`` asks the renderer for a texture view instead of the colours (``levels``:
the mipmap level each pixel samples; ``texel_ratio``: texels per pixel), passed to it as the
display override ``texture_debug``; the image then carries a legend in its bottom-left corner
(``renderer.legend``: the tint colour of each mip level 0 .. N, N the highest level of any
texture drawn, or the texels-per-pixel ramp with its ratios) unless ``--no-legend``.
``--time`` renders the scene that many seconds in: animated textures (scroll, spin) and
animation nodes (``Spin``, ``Keyframes``: ``renderer.scene.animation``), posed by
``Scene.seek``, so the same time always gives the same image.  ``--frames N --fps F`` writes
N images from ``--time`` on, one every 1/F seconds, to ``-o``'s pattern (``out_%04d.png``,
frames numbered from 0), with a progress bar on stderr (``app.sequence``).
"""

from __future__ import annotations

import argparse
import math
import os
import sys
from pathlib import Path

__all__ = ["main", "load_any"]


class _Parser(argparse.ArgumentParser):
    """argparse, but a usage error is one line (``frustum render: error: ...``) and status 2."""

    def error(self, message):
        self.exit(2, f"{self.prog}: error: {' '.join(message.split())} (see {self.prog} --help)\n")


def load_any(spec: str, warnings: list | None = None):
    """A ``Scene`` from a scene file, a mesh file or an example key; ValueError when none fits.
    ``warnings`` (a list) gets one line per texture whose image cannot be used."""
    from renderer.examples import EXAMPLES, build_example
    from renderer.geometry.files import check_readable
    from renderer.geometry.load import MESH_SUFFIXES
    from renderer.scene import load_scene

    key = spec[len("example:"):] if spec.startswith("example:") else None
    path = Path(spec)
    if key is None and not path.exists() and spec in EXAMPLES:
        key = spec
    if key is not None:
        return build_example(key)
    if path.suffix.lower() in MESH_SUFFIXES:
        return mesh_scene(path, warnings)
    if not os.path.lexists(path):
        raise ValueError(f"{spec!r} is neither a file nor a built-in example (see 'frustum examples')")
    check_readable(path, None)  # a FIFO or a device would block or never end
    return load_scene(path, warnings=warnings)


def mesh_scene(path: Path, warnings: list | None = None):
    """The model file ``path`` as a scene (``app.model_scene``: the import under a new root, its
    first camera active, else a framing camera; a head-light when it has no lights)."""
    from .model_scene import model_scene

    return model_scene(path, warnings)


def _size(text: str) -> tuple[int, int]:
    try:
        w, h = (int(v) for v in text.lower().split("x"))
    except ValueError:
        raise argparse.ArgumentTypeError(f"size {text!r} must look like 800x600") from None
    if not (1 <= w <= 16384 and 1 <= h <= 16384):
        raise argparse.ArgumentTypeError(f"size {text!r} must be between 1x1 and 16384x16384")
    return w, h


MAX_SAMPLES = 16
TEXTURE_DEBUG = ("off", "levels", "texel_ratio")  # the renderer's "texture_debug" override
# --hidden-surface: the renderer's "hidden_surface" override, or the three side by side
HIDDEN_SURFACE = ("zbuffer", "depth-sort", "bsp", "compare")
DEPTH_VIEW = ("off", "raw", "linear")


def _samples(text: str) -> int:
    try:
        n = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"samples {text!r} must be a whole number from 0 to "
                                         f"{MAX_SAMPLES}") from None
    if not 0 <= n <= MAX_SAMPLES:
        raise argparse.ArgumentTypeError(f"samples {n} must be from 0 to {MAX_SAMPLES}")
    return n


def check_output(text: str) -> Path:
    """The PNG target ``text`` as a Path, or a ValueError saying why it cannot be written:
    empty, a folder, an existing non-regular file (``/dev/full``), a missing or read-only folder."""
    import stat

    if not text.strip():
        raise ValueError("output file name is empty")
    if "\0" in text:
        raise ValueError(f"output {text!r} contains a NUL character")
    out = Path(text)
    if text.endswith(("/", os.sep)) or out.is_dir():
        raise ValueError(f"output {text!r} is a folder; give a file name such as out.png")
    try:
        st = os.stat(out)
    except FileNotFoundError:
        st = None
    except OSError as exc:
        raise ValueError(f"output {text!r} cannot be written ({exc.strerror or exc})") from None
    if st is not None and not stat.S_ISREG(st.st_mode):
        kind = ("a device" if stat.S_ISCHR(st.st_mode) or stat.S_ISBLK(st.st_mode)
                else "a FIFO" if stat.S_ISFIFO(st.st_mode) else "a socket or other special file")
        raise ValueError(f"output {text!r} is {kind}, not a regular file")
    parent = out.parent if str(out.parent) else Path(".")
    if not parent.is_dir():
        raise ValueError(f"output folder {str(parent)!r} does not exist")
    if not os.access(parent, os.W_OK | os.X_OK) or (st is not None and not os.access(out, os.W_OK)):
        raise ValueError(f"output {text!r} cannot be written (permission denied)")
    return out


def write_png(img, out: Path) -> None:
    """Write ``img`` to ``out`` through a temporary file in the same folder, then rename it, so
    a failed write never leaves half a PNG (or truncates the old one); OSError becomes ValueError."""
    import tempfile

    import renderer.offscreen as off

    parent = out.parent if str(out.parent) else Path(".")
    try:
        mode = os.stat(out).st_mode & 0o7777
    except OSError:
        umask = os.umask(0)
        os.umask(umask)
        mode = 0o666 & ~umask
    tmp = None
    try:
        fd, tmp = tempfile.mkstemp(prefix=f".{out.name}.", suffix=".tmp", dir=parent)
    except OSError as exc:
        raise ValueError(f"cannot write {str(out)!r}: cannot create a file in {str(parent)!r} "
                         f"({exc.strerror or exc})") from None
    try:
        os.close(fd)
        off.save_png(img, tmp)
        os.chmod(tmp, mode)
        os.replace(tmp, out)
        tmp = None
    except OSError as exc:
        raise ValueError(f"cannot write {str(out)!r}: {exc.strerror or exc}") from None
    finally:
        if tmp is not None:
            try:
                os.unlink(tmp)
            except OSError:
                pass


def render_to_file(scene, out: Path, size: tuple[int, int], samples: int = 0,
                   overrides: dict | None = None, time: float = 0.0, legend: bool = True,
                   compare: bool = False, overlays=()):
    """Render ``scene`` headless into the PNG ``out``.  ``samples`` above the context's
    ``GL_MAX_SAMPLES`` is lowered to it, with a note on stderr.  ``overrides`` are the
    renderer's display overrides (``Renderer.render(..., overrides=)``); with a
    ``texture_debug`` view among them the image gets that view's legend unless ``legend`` is
    false.  ``compare`` draws the z-buffer, the depth sort and the BSP order side by side,
    each pane titled (``renderer.gl.compare``).  ``overlays`` are Scenes drawn over the
    image (not over the compare panes) with the scene's camera: the normals' lines."""
    import renderer.offscreen  # noqa: F401  (first: it picks PyOpenGL's EGL platform)
    from renderer.gl import Renderer

    from .sequence import draw_frame, render_context

    w, h = size
    with render_context(w, h, samples) as ctx:
        r = Renderer()
        try:
            img, stats = draw_frame(r, ctx, scene, w, h, overrides, time, legend, compare, overlays)
        finally:
            r.release()
    write_png(img, out)
    return stats


def _cmd_render(argv) -> int:
    p = _Parser(prog="frustum render", description="Render a scene to a PNG, headless.")
    p.add_argument("scene", help="scene file, mesh file, or example:KEY")
    p.add_argument("-o", "--output", required=True, help="PNG file to write")
    p.add_argument("--size", type=_size, default=(800, 600), help="WIDTHxHEIGHT (default 800x600)")
    p.add_argument("--shading", choices=("flat", "gouraud", "phong"), help="override the shading model")
    p.add_argument("--wireframe", action="store_true", help="draw polygons as lines")
    p.add_argument("--samples", type=_samples, default=0,
                   help=f"multisample anti-aliasing, 0 to {MAX_SAMPLES} (e.g. 4)")
    p.add_argument("--texture-debug", choices=TEXTURE_DEBUG, default="off",
                   help="show textures' mipmap levels or texels per pixel instead of their colours")
    p.add_argument("--no-legend", action="store_true",
                   help="with --texture-debug: leave out the legend of the colours")
    p.add_argument("--time", type=_seconds, default=0.0,
                   help="seconds into the animation (spins, keyframes, texture scroll and spin); "
                        "default 0")
    p.add_argument("--frames", type=_frames, default=None, metavar="N",
                   help="write N frames from --time on; -o is then a pattern such as out_%%04d.png")
    p.add_argument("--fps", type=_fps, default=None, metavar="F",
                   help="with --frames: frames per second of animation time (default 30)")
    p.add_argument("--hidden-surface", choices=HIDDEN_SURFACE, default="zbuffer",
                   help="z-buffer (default), the painter's algorithm by depth sort or in BSP order "
                        "(depth test off), or the three side by side (course 2.6, figure 2.12)")
    p.add_argument("--depth-view", choices=DEPTH_VIEW, default="off",
                   help="show the depth buffer instead of the colours, raw or linearised (figure 2.11)")
    # -- normals (course 1.6; issue 11 item 6)
    p.add_argument("--normals", choices=("vertex", "face"),
                   help="draw the vertex or face normals as short lines over the image")
    p.add_argument("--normals-length", type=float, default=0.05,
                   help="their length as a share of the scene's bounding radius (default 0.05)")
    p.add_argument("--recompute-normals", choices=("average", "area", "angle", "face", "as built"),
                   help="recompute every geometry's vertex normals (average: the course's equation 1.80)")
    args = p.parse_args(argv)
    import numpy as np

    from renderer.errors import ContextError

    try:  # numpy's overflow warnings (a scene out near 1e308) are not the user's: stderr stays one line
        with np.errstate(all="ignore"):
            if args.frames is not None:  # (the pattern, before the slow scene load)
                from .sequence import check_pattern

                check_pattern(args.output)
            elif args.fps is not None:
                raise ValueError("--fps is the frame rate of --frames N; give --frames too")
            out = check_output(args.output)  # before the (slow) scene load and render
            warnings: list[str] = []
            scene = load_any(args.scene, warnings)
            for w in warnings:
                print(f"frustum: warning: {_one_line(w)}", file=sys.stderr)
            if args.shading:
                scene.settings.shading = args.shading
            if args.wireframe:
                scene.settings.polygon_mode = "line"
            if args.frames is not None and args.normals:
                raise ValueError("--normals draws over one image; it does not go with --frames")
            overlays = _normals_options(scene, args)
            if args.frames is not None:  # -- an image sequence (app.sequence)
                return _render_frames(args, scene)
            stats = render_to_file(scene, out, args.size, args.samples,
                                   render_overrides(args.texture_debug, args.hidden_surface,
                                                    args.depth_view), args.time,
                                   legend=not args.no_legend,
                                   compare=args.hidden_surface == "compare",
                                   **({"overlays": overlays} if overlays else {}))
    except (ValueError, ContextError, OSError) as exc:
        print(f"frustum: {_one_line(exc)}", file=sys.stderr)
        return 2
    for w in stats.warnings:
        print(f"frustum: warning: {_one_line(w)}", file=sys.stderr)
    print(f"wrote {out} ({args.size[0]}x{args.size[1]}, {stats.draw_calls} draw calls, "
          f"{stats.triangles:,} triangles)")
    return 0


def _normals_options(scene, args) -> list:
    """Apply ``--recompute-normals``; the overlay Scenes ``--normals`` asks for."""
    from renderer.scene import Geometry

    if args.recompute_normals:
        for n in scene.nodes:
            if isinstance(n, Geometry) and n.takes_normals:
                n.normals = args.recompute_normals
    if not args.normals:
        return []
    from renderer.normals_overlay import NormalsOverlay

    f = args.normals_length
    if not (math.isfinite(f) and 0 < f <= 1):
        raise ValueError(f"--normals-length {f!r} must be in (0, 1] (a share of the scene's size)")
    sphere = scene.bounding_sphere()
    radius = float(sphere[1]) if sphere is not None and sphere[1] > 0 else 1.0
    ov = NormalsOverlay()
    ov.set_view(args.normals, f * radius)
    scene.seek(args.time)  # (the lines of the pose drawn: --time's)
    ov.update(scene)
    return [] if ov.empty else [ov.scene]


def _frames(text: str) -> int:
    from .sequence import MAX_FRAMES

    try:
        n = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"--frames {text!r:.40} must be a whole number") from None
    if not 1 <= n <= MAX_FRAMES:
        raise argparse.ArgumentTypeError(f"--frames {n} must be from 1 to {MAX_FRAMES:,}")
    return n


def _fps(text: str) -> float:
    from .sequence import MAX_FPS

    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"--fps {text!r:.40} must be a number") from None
    if not (math.isfinite(v) and 0 < v <= MAX_FPS):
        raise argparse.ArgumentTypeError(f"--fps {text!r:.40} must be above 0 and at most {MAX_FPS:g}")
    return v


def _render_frames(args, scene) -> int:
    """``--frames N --fps F``: the image sequence (errors raise, as for one image)."""
    from .sequence import render_sequence

    paths, stats = render_sequence(
        scene, args.output, args.frames, args.fps or 30.0, args.size, args.samples,
        render_overrides(args.texture_debug, args.hidden_surface, args.depth_view), args.time,
        legend=not args.no_legend, compare=args.hidden_surface == "compare")
    for w in stats.warnings:
        print(f"frustum: warning: {_one_line(w)}", file=sys.stderr)
    print(f"wrote {len(paths)} frames {paths[0]} .. {paths[-1]} ({args.size[0]}x{args.size[1]}, "
          f"{args.fps or 30.0:g} frames a second from {args.time:g} s)")
    return 0


def _seconds(text: str) -> float:
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number of seconds, got {text!r:.40}") from None
    if not (math.isfinite(v) and abs(v) <= 1e6):
        raise argparse.ArgumentTypeError(f"{text!r:.40} is not a time between -1e6 and 1e6 seconds")
    return v


def render_overrides(texture_debug: str = "off", hidden_surface: str = "zbuffer",
                     depth_view: str = "off") -> dict:
    """The renderer's display overrides for ``frustum render``'s options (defaults add none;
    ``compare`` is not an override: ``render_to_file`` draws the three side by side)."""
    if texture_debug not in TEXTURE_DEBUG:
        raise ValueError(f"--texture-debug {texture_debug!r} is not one of {', '.join(TEXTURE_DEBUG)}")
    if hidden_surface not in HIDDEN_SURFACE:
        raise ValueError(f"--hidden-surface {hidden_surface!r} is not one of {', '.join(HIDDEN_SURFACE)}")
    if depth_view not in DEPTH_VIEW:
        raise ValueError(f"--depth-view {depth_view!r} is not one of {', '.join(DEPTH_VIEW)}")
    out = {} if texture_debug == "off" else {"texture_debug": texture_debug}
    if hidden_surface not in ("zbuffer", "compare"):
        out["hidden_surface"] = hidden_surface.replace("-", "_")
    if depth_view != "off":
        out["depth_view"] = depth_view
    return out


def _one_line(exc: BaseException) -> str:
    text = " ".join(str(exc).split())
    return text or type(exc).__name__


def _cmd_examples(argv) -> int:
    from renderer.examples import EXAMPLES

    p = _Parser(prog="frustum examples", description="List the built-in examples.")
    p.parse_args(argv)
    width = max(map(len, EXAMPLES))
    for key, ex in EXAMPLES.items():
        print(f"example:{key:<{width}}  {ex.title}  [course {ex.where}]")
    return 0


def _cmd_export_mesh(argv) -> int:
    """``frustum export-mesh``: a geometry's mesh, or a CSG node's evaluated result, as a file."""
    p = _Parser(prog="frustum export-mesh",
                description="Write the mesh of a geometry node (a CSG node's result) to STL, OBJ or PLY.")
    p.add_argument("scene", help="scene file, mesh file, or example:KEY")
    p.add_argument("--node", required=True, help="the node's name (or id)")
    p.add_argument("-o", "--output", required=True, help="file to write (.stl, .obj or .ply)")
    p.add_argument("--world", action="store_true",
                   help="in world coordinates (default: the node's own coordinates)")
    args = p.parse_args(argv)
    from renderer.scene.csg import export_mesh

    try:
        out = check_output(args.output)
        scene = load_any(args.scene)
        node = find_node(scene, args.node)
        if node.kind != "geometry":
            raise ValueError(f"node {args.node!r} is a {node.kind}, not a geometry or CSG node")
        mesh = node.mesh
        if getattr(node, "error", None):
            raise ValueError(node.error)
        matrix = scene.world_matrix(node) if args.world else None
        export_mesh(mesh, out, matrix, what=f"{args.node!r}")
    except (ValueError, OSError) as exc:
        print(f"frustum: {_one_line(exc)}", file=sys.stderr)
        return 2
    print(f"wrote {out} ({mesh.triangle_count:,} triangles)")
    return 0


def find_node(scene, name: str):
    """The one node of ``scene`` named ``name`` (or with id ``name``); ValueError otherwise."""
    found = [n for n in scene.nodes if n.name == name] or [n for n in scene.nodes if n.id == name]
    if not found:
        raise ValueError(f"no node named {name!r} in the scene")
    if len(found) > 1:
        raise ValueError(f"{len(found)} nodes are named {name!r}; give one's id ({found[0].id}, ...)")
    return found[0]


def main(argv=None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    if argv and argv[0] == "export-mesh":
        return _cmd_export_mesh(argv[1:])
    if argv and argv[0] == "export":  # glTF / OBJ / STL / PLY for other tools (issue 12)
        from app.cli_export import cmd_export

        return cmd_export(argv[1:])
    if argv and argv[0] == "render":
        return _cmd_render(argv[1:])
    if argv and argv[0] == "examples":
        return _cmd_examples(argv[1:])
    if argv and argv[0] == "ctm":  # the F1 report (issue 11 item 3)
        from app.cli_ctm import cmd_ctm

        return cmd_ctm(argv[1:])
    if argv and argv[0] in ("course", "traverse"):  # the course's console programs (cli_course)
        from app import cli_course

        return (cli_course.cmd_course if argv[0] == "course" else cli_course.cmd_traverse)(argv[1:])
    if argv and argv[0] in ("-V", "--version"):
        from renderer import __version__

        print(f"frustum {__version__}")
        return 0
    p = _Parser(prog="frustum", description="Explore and edit 3-D scenes.",
                epilog="subcommands: render, examples, export, export-mesh, ctm, course, traverse "
                       "(frustum render --help)")
    p.add_argument("scene", nargs="?", help="scene file, mesh file or example:KEY to open")
    p.add_argument("--quit-after", type=float, metavar="SECONDS",
                   help="close the window this long after its first frame (smoke tests); prints timings")
    args = p.parse_args(argv)
    problem = _gui_problem(args.scene)
    if problem:
        print(f"frustum: {problem}", file=sys.stderr)
        return 2
    from app.main import run_gui

    return run_gui(args.scene, quit_after=args.quit_after)


def _gui_problem(spec) -> str | None:
    """Why the GUI cannot start for ``spec`` (an unknown command or file, no display), or None.

    Checked before Qt loads: without a display Qt aborts the process (SIGABRT)."""

    if spec is not None:
        from renderer.examples import EXAMPLES

        key = spec[len("example:"):] if spec.startswith("example:") else spec
        if not os.path.lexists(spec) and key not in EXAMPLES:
            return (f"unknown command or file {spec!r} (commands: render, examples, export, export-mesh, "
                    "course, traverse; or a scene file, mesh file or example:KEY)")
    if sys.platform.startswith("linux") and not os.environ.get("QT_QPA_PLATFORM") and not (
            os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")):
        return ("no display (DISPLAY and WAYLAND_DISPLAY are not set); "
                "use 'frustum render SCENE -o out.png' to render without one")
    return None


if __name__ == "__main__":
    sys.exit(main())
