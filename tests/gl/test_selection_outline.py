"""The selection outline (renderer.gl.outline): a ring round the selected sphere's silhouette and
its bounding box, while every pixel of the sphere itself stays as the unselected render drew it
(the old wireframe highlight covered the interior with lines)."""

import numpy as np
import pytest

from renderer import math as fm
from renderer.gl.outline import RADIUS, partition, screen_rect
from renderer.overlay import HIGHLIGHT, Overlay
from renderer.scene import Geometry, Group, Light, RenderState, Scene, Transform

SIZE = 200
HL = np.array([round(c * 255) for c in HIGHLIGHT[:3]])


def _sphere_scene(offset=(0.0, 0.0, 0.0)):
    root = Group("root")
    root.add_child(Light("sun", position=(0.3, 0.5, 1.0, 0.0)))
    t = root.add_child(Transform(fm.translate(*offset), name="place"))
    ball = t.add_child(Geometry("sphere", "ball", params={"slices": 48, "stacks": 32}))
    scene = Scene(root)
    scene.settings.clear_color = (0.0, 0.0, 0.0, 1.0)
    return scene, ball


def _camera():
    view = fm.look_at((0, 0, 5.0), (0, 0, 0), (0, 1, 0))  # head on: the box's edges miss the ball
    return view, fm.perspective(45.0, 1.0, 1.0, 20.0)


def _frame(ctx, r, scene, paths, wireframe=False):
    """Draw as the viewport does: scene (marking the selection), overlay, outline.
    ``wireframe``: the old highlight instead (the selected meshes again as lines)."""
    view, proj = _camera()
    ctx.make_current()
    if (ctx.width, ctx.height) != (SIZE, SIZE):
        ctx.resize(SIZE, SIZE)
    ctx.bind()
    ov = Overlay()
    ov.set_visible(False, False)
    ov.update_selection(scene, paths)
    if wireframe:
        for i in ov.selected:
            t = ov.selection.add_child(Transform(scene.cache.world[i]))
            wire = t.add_child(RenderState("wire", polygon_mode="line"))
            wire.add_child(Geometry(mesh=scene.cache.nodes[i].mesh, name="highlight", color=HIGHLIGHT))
    stats = _frame.stats = r.render(scene, view, proj, selected=None if wireframe else ov.selected)
    r.render(ov.scene, view, proj, clear=False)
    errors = list(stats.gl_errors)
    if len(ov.selected) and not wireframe:
        errors += r.outline(HIGHLIGHT, ov.bounds, proj @ view)
    assert errors == []
    return ctx.read()[:, :, :3].astype(np.int16)


def _dilate(mask, radius):
    out = mask.copy()
    for dy in range(-radius, radius + 1):
        for dx in range(-radius, radius + 1):
            if dx * dx + dy * dy <= radius * radius + radius:
                out |= np.roll(np.roll(mask, dy, 0), dx, 1)
    return out


def _is_highlight(img):
    return np.all(np.abs(img - HL) <= 2, axis=-1)


def _pixel(point, view, proj):
    ndc = fm.transform_point(proj @ view, point)
    return int((1 - ndc[1]) / 2 * SIZE), int((ndc[0] + 1) / 2 * SIZE)  # row, column


@pytest.fixture()
def gl(core_gl, renderer):
    return core_gl, renderer


def _check_inside_and_ring(plain, selected):
    sphere = plain.sum(axis=-1) > 0
    assert 4000 < sphere.sum() < 20000  # the ball is there, inside the frame
    assert not _is_highlight(plain).any()
    # inside: every pixel of the sphere is exactly what the unselected render drew
    changed = np.any(selected != plain, axis=-1)
    assert not (changed & sphere).any(), f"{(changed & sphere).sum()} sphere pixels changed"
    # just outside: the ring of RADIUS pixels round the silhouette is the outline colour
    ring = _dilate(sphere, RADIUS) & ~sphere
    hl = _is_highlight(selected)
    assert hl[ring].mean() > 0.97, hl[ring].mean()
    return sphere, changed, hl


def test_outline_rings_the_silhouette_and_leaves_the_sphere_as_it_was(gl):
    ctx, r = gl
    scene, ball = _sphere_scene()
    path = tuple(n.id for n in scene.paths(ball)[0])
    plain = _frame(ctx, r, scene, [])
    selected = _frame(ctx, r, scene, [path])
    sphere, changed, hl = _check_inside_and_ring(plain, selected)
    # and no outline far from the ball except the bounding box's lines
    far = ~_dilate(sphere, RADIUS + 1)
    view, proj = _camera()
    # the box's front face (z = +1) projects outside the ball: its edge midpoints are lit
    for p in [(0, 1, 1), (0, -1, 1), (1, 0, 1), (-1, 0, 1)]:
        row, col = _pixel(p, view, proj)
        assert hl[row - 1 : row + 2, col - 1 : col + 2].any(), f"no box line at {p}"
        assert not _is_highlight(plain)[row - 1 : row + 2, col - 1 : col + 2].any()
    # everything far from the ball that changed is a box line in the outline colour
    assert np.all(hl[far & changed])
    assert (far & changed).sum() < 4 * 4 * 0.5 * SIZE  # lines, not areas


def test_the_check_fails_on_the_old_wireframe_highlight(gl):
    ctx, r = gl
    scene, ball = _sphere_scene()
    path = tuple(n.id for n in scene.paths(ball)[0])
    plain = _frame(ctx, r, scene, [])
    wire = _frame(ctx, r, scene, [path], wireframe=True)
    with pytest.raises(AssertionError, match="sphere pixels changed"):
        _check_inside_and_ring(plain, wire)


def _mask(ctx, r, scene, hide=()):
    for n in hide:
        n.visible = False
    img = _frame(ctx, r, scene, [])
    for n in hide:
        n.visible = True
    return img.sum(axis=-1) > 0


def test_outline_follows_the_visible_part_of_the_selection(gl):
    ctx, r = gl
    scene, ball = _sphere_scene(offset=(0.6, 0.0, 0.0))
    front = scene.root.add_child(Transform(fm.translate(-0.5, 0.0, 1.5), name="front"))
    cube = front.add_child(Geometry("cube", "blocker"))
    path = tuple(n.id for n in scene.paths(ball)[0])
    plain = _frame(ctx, r, scene, [])
    selected = _frame(ctx, r, scene, [path])
    cube_px = _mask(ctx, r, scene, hide=[ball])
    ball_px = _mask(ctx, r, scene, hide=[cube])
    visible_ball = ball_px & ~cube_px
    assert visible_ball.sum() > 2000 and (ball_px & cube_px).sum() > 500  # the cube hides part of it
    hl = _is_highlight(selected)
    changed = np.any(selected != plain, axis=-1)
    assert not changed[visible_ball].any()
    # the ring runs along the cube's edge where the cube hides the ball ...
    edge = cube_px & _dilate(visible_ball, RADIUS)
    assert hl[edge].mean() > 0.9
    # ... and nowhere else on the cube: the hidden part of the ball is not outlined
    assert not changed[cube_px & ~_dilate(visible_ball, RADIUS + 1)].any()


def test_one_selected_instance_of_an_instanced_group(gl):
    ctx, r = gl
    root = Group("root")
    root.add_child(Light("sun", position=(0.3, 0.5, 1.0, 0.0)))
    cubes = []
    for i in range(5):
        t = root.add_child(Transform(fm.translate(-2.0 + i, 0.0, 0.0) @ fm.scale(0.35, 0.35, 0.35)))
        cubes.append(t.add_child(Geometry("cube", f"cube {i}")))
    scene = Scene(root)
    plain = _frame(ctx, r, scene, [])
    assert _frame.stats.draw_calls == 1  # one instanced group
    third = tuple(n.id for n in scene.paths(cubes[2])[0])
    selected = _frame(ctx, r, scene, [third])
    assert _frame.stats.draw_calls == 2  # the selected instance apart: stencil 1, then the rest
    others = _mask(ctx, r, scene, hide=[cubes[2]])
    mine = _mask(ctx, r, scene, hide=[c for c in cubes if c is not cubes[2]])
    changed = np.any(selected != plain, axis=-1)
    hl = _is_highlight(selected)
    assert not changed[others].any()  # the other cubes are drawn exactly as before
    # the selected cube too, but for its bounding box's lines (its box is the cube: the edges)
    assert hl[changed & mine].all() and (changed & mine).sum() < 0.3 * mine.sum(), (
        (changed & mine).sum(), mine.sum())
    ring = _dilate(mine, RADIUS) & ~mine
    assert hl[ring].mean() > 0.97
    assert not hl[_dilate(others, RADIUS) & ~others & ~_dilate(mine, 12)].any()
    # the selected cube moves: its instance data (uploaded first) follows, so does the ring
    mover = next(n for n in scene.nodes if n.kind == "transform" and cubes[2] in n.children)
    mover.matrix = fm.translate(0.0, 1.2, 0.0) @ fm.scale(0.35, 0.35, 0.35)
    moved = _frame(ctx, r, scene, [third])
    assert _frame.stats.draw_calls == 2
    mine2 = _mask(ctx, r, scene, hide=[c for c in cubes if c is not cubes[2]])
    assert not (mine2 & mine).any()  # it did move
    assert _is_highlight(moved)[_dilate(mine2, RADIUS) & ~mine2].mean() > 0.97
    assert not _is_highlight(moved)[_dilate(mine, RADIUS) & ~mine & ~_dilate(mine2, 12)].any()
    # selecting the whole group outlines every cube: one draw, all marked
    _frame(ctx, r, scene, [(root.id,)])
    assert _frame.stats.draw_calls == 1


def test_partition_puts_selected_instances_first():
    class G:
        def __init__(self, inst):
            self.instances = inst

    a, b, c = G([3, 5, 7, 9]), G([1, 2]), G([4])
    out = partition([a, b, c], np.array([4, 5, 9]))
    assert out[id(c)] == (None, 1)
    order, k = out[id(a)]
    assert k == 2 and list(order) == [1, 3, 0, 2]
    assert id(b) not in out
    assert partition([a], np.zeros(0, dtype=np.int64)) == {}


def test_screen_rect_covers_the_projected_box():
    view, proj = _camera()
    vp = proj @ view
    x, y, w, h = screen_rect(np.array([[-1, -1, -1], [1, 1, 1.0]]), vp, SIZE, SIZE, 0)
    assert (x, y) == (SIZE - (x + w), SIZE - (y + h))  # centred
    assert 40 < w < SIZE and w == h
    assert screen_rect(np.array([[50, 50, -1], [51, 51, 1.0]]), vp, SIZE, SIZE, 3) is None
    assert screen_rect(np.array([[-1, -1, 4], [1, 1, 6.0]]), vp, SIZE, SIZE, 3) == (0, 0, SIZE, SIZE)


def test_the_axes_are_hidden_inside_a_solid_object(core_gl, renderer):
    """A cube round the origin hides the axes inside it, as in Blender and the three.js editor
    (they used to be drawn over everything, depth test off); outside it they show."""
    scene = Scene(Group("Root", children=[Geometry("cube", color=(0.5, 0.5, 0.5, 1))]))
    scene.settings.set_fields(lighting=False, clear_color=(0, 0, 0, 1))
    view = fm.look_at((2.5, 2.0, 3.0), (0, 0, 0), (0, 1, 0))
    proj = fm.perspective(40.0, 1.0, 0.5, 50.0)
    core_gl.make_current()
    if (core_gl.width, core_gl.height) != (SIZE, SIZE):
        core_gl.resize(SIZE, SIZE)
    core_gl.bind()

    def draw(size):
        scene.root.children[0].set_params(size=size)
        renderer.render(scene, view, proj)
        plain = core_gl.read()[:, :, :3].astype(np.int16)
        ov = Overlay()
        ov.set_visible(False, True)  # the axes alone
        renderer.render(ov.scene, view, proj, clear=False)
        return plain, core_gl.read()[:, :, :3].astype(np.int16)

    plain, over = draw(4.0)  # the axes (1.5 long) lie inside the cube
    assert np.array_equal(over, plain), f"{(np.abs(over - plain).max(axis=-1) > 0).sum()} pixels changed"
    plain, over = draw(1.0)  # they stick out of a smaller one
    assert (np.abs(over - plain).max(axis=-1) > 40).sum() > 50
