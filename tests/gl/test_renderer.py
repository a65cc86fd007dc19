"""What the course says should appear, read back from the framebuffer; and the renderer's
own contract: stats, instancing, freed GL objects, clear errors without a usable context."""

import numpy as np
import pytest
from OpenGL import GL

from renderer import math as fm
from renderer.examples import build_example
from renderer.scene import Camera, Geometry, Group, Light, Material, RenderState, Scene, Transform


def test_rgb_triangle_apex_is_red_and_colours_blend(draw):
    scene = build_example("1a")
    scene.root.children[1].phase = 0.0  # the Spin at time 0 with no rotation: apex at (0, 1)
    img = draw(scene)
    h = img.shape[0]
    apex = img[int(h * 0.06), h // 2]
    assert apex[0] > 200 and apex[1] < 60 and apex[2] < 60
    left, right = img[int(h * 0.72), int(h * 0.1)], img[int(h * 0.72), int(h * 0.9)]
    assert left[2] > 180 and right[1] > 180  # blue bottom-left, green bottom-right
    centre = img[int(h * 0.55), h // 2]
    assert (centre > 40).all(), f"the centre should mix all three colours, got {centre}"


def test_lit_sphere_is_brighter_towards_the_light(draw):
    root = Group("Root")
    root.add_child(Light(position=(-1, 0, 0.5, 0)))  # from the front left
    root.add_child(Geometry("sphere", params={"radius": 1, "slices": 32, "stacks": 32}))
    scene = Scene(root)
    view = fm.look_at((0, 0, 4), (0, 0, 0), (0, 1, 0))
    img = draw(scene, view, fm.perspective(45, 1, 1, 10)).sum(axis=2)
    h = img.shape[0]
    assert img[h // 2, int(h * 0.35)] > img[h // 2, h // 2] > img[h // 2, int(h * 0.65)]


def test_back_faces_vanish_with_culling(draw):
    scene = build_example("1a")  # the course's triangle winds clockwise: it shows its back
    scene.root.children[1].phase = 0.0  # (the Spin at time 0: no rotation)
    assert (draw(scene).sum(axis=2) > 0).mean() > 0.1
    scene.settings.cull = "back"
    assert (draw(scene).sum(axis=2) > 0).mean() == 0
    scene.settings.cull = "front"
    assert (draw(scene).sum(axis=2) > 0).mean() > 0.1


def _two_spheres(projection):
    root = Group("Root")
    scene = Scene(root)
    scene.settings.lighting = False
    for x, z in ((-1.2, 0.0), (1.2, -4.0)):
        root.add_child(Transform(translation=(x, 0, z))).add_child(
            Geometry("sphere", params={"radius": 0.8}, color=(1, 1, 1, 1)))
    kw = dict(projection=projection, eye=(0, 0, 5), near=1, far=20, aspect=1.0)
    if projection == "orthographic":
        kw.update(left=-3, right=3, bottom=-3, top=3)
    cam = root.add_child(Camera(**kw))
    scene.active_camera = cam
    return scene


def _widths(img):
    row = img[img.shape[0] // 2].sum(axis=1) > 0
    half = len(row) // 2
    return row[:half].sum(), row[half:].sum()


def test_equal_spheres_look_equal_in_ortho_and_unequal_in_perspective(draw):
    near_w, far_w = _widths(draw(_two_spheres("orthographic")))
    assert abs(near_w - far_w) <= 1 and near_w > 10
    near_w, far_w = _widths(draw(_two_spheres("perspective")))
    assert near_w > far_w * 1.3


def test_material_change_changes_pixels_without_a_rebuild(draw):
    """A material colour is uniform-only: new pixels, but no list rebuild and no upload."""
    scene = build_example("6")
    before = draw(scene)
    green = next(n for n in scene.nodes if n.name.startswith("Primitive(SPHERE, 1.0"))
    green.material.diffuse = (0.9, 0.1, 0.9, 1)
    after = draw(scene)
    assert not draw.stats.rebuilt and draw.stats.uploaded_instances == 0
    changed = np.abs(after - before).max(axis=2) > 20
    assert 0.005 < changed.mean() < 0.2
    again = draw(scene)
    assert not draw.stats.rebuilt and np.array_equal(again, after)


def test_shading_models_differ(draw):
    scene = build_example("1j")
    for n in scene.nodes:
        if n.kind == "geometry":
            n.set_params(step=30)  # coarse polygons show the difference best
    imgs = {}
    for s in ("flat", "gouraud", "phong"):
        scene.settings.shading = s
        imgs[s] = draw(scene)
    for a, b in (("flat", "gouraud"), ("gouraud", "phong"), ("flat", "phong")):
        assert (np.abs(imgs[a] - imgs[b]).max(axis=2) > 8).mean() > 0.01, (a, b)
    # Phong keeps the highlight round and bright on a coarse mesh
    assert imgs["phong"].max() >= imgs["gouraud"].max()


def test_polygon_modes_and_depth_test(draw):
    scene = build_example("1j")
    fill = (draw(scene).sum(axis=2) > 0).mean()
    scene.settings.polygon_mode = "line"
    line = (draw(scene).sum(axis=2) > 0).mean()
    scene.settings.polygon_mode = "point"
    point = (draw(scene).sum(axis=2) > 0).mean()
    assert fill > line > point > 0
    # depth test off: the later-drawn sphere paints over the nearer one
    root = Group("Root")
    s2 = Scene(root)
    s2.settings.lighting = False
    root.add_child(Geometry("sphere", "near", params={"radius": 1}, color=(1, 0, 0, 1)))
    root.add_child(Transform(translation=(0, 0, -3))).add_child(
        Geometry("sphere", "far", params={"radius": 1}, color=(0, 0, 1, 1)))
    view, proj = fm.look_at((0, 0, 5), (0, 0, 0), (0, 1, 0)), fm.perspective(45, 1, 1, 20)
    c = draw(s2, view, proj)[100, 100]
    assert c[0] > 200 and c[2] == 0
    s2.settings.depth_test = False
    c = draw(s2, view, proj)[100, 100]
    assert c[2] > 200


def test_lights_follow_the_modelview_where_they_sit(draw):
    def scene_with(light_parent):
        root = Group("Root")
        scene = Scene(root)
        cam = root.add_child(Camera(eye=(0, 0, 5), near=1, far=20, aspect=1.0))
        scene.active_camera = cam
        parent = {"camera": cam, "world": root}[light_parent]
        parent.add_child(Light(position=(0, 0, 1, 0)))
        root.add_child(Geometry("sphere", params={"radius": 1, "slices": 32, "stacks": 32}))
        return scene, cam

    centre = lambda img: int(img[95:105, 95:105].sum())  # noqa: E731
    head, cam = scene_with("camera")
    a = centre(draw(head))
    cam.eye = (0, 0, -5)  # walk round to the back: a head-light still lights what we see
    assert abs(centre(draw(head)) - a) < a * 0.02
    world, cam = scene_with("world")
    a = centre(draw(world))
    cam.eye = (0, 0, -5)  # the world light stays at +z: the side we now see is dark
    assert centre(draw(world)) < a * 0.2
    # a light under a transform moves with the object
    root = Group("Root")
    scene = Scene(root)
    spin = root.add_child(Transform(rotation=(0, 0, 0)))
    spin.add_child(Light(position=(0, 0, 1, 0)))
    spin.add_child(Geometry("sphere", params={"radius": 1, "slices": 32, "stacks": 32}))
    view, proj = fm.look_at((0, 0, 5), (0, 0, 0), (0, 1, 0)), fm.perspective(45, 1, 1, 20)
    a = centre(draw(scene, view, proj))
    spin.rotation = (0, 180, 0)
    assert centre(draw(scene, view, proj)) < a * 0.2


def test_repeated_mesh_and_material_is_one_instanced_draw(draw):
    root = Group("Root")
    root.add_child(Light(position=(1, 1, 1, 0)))
    rs = root.add_child(RenderState(color_material=True))
    cube = Geometry("cube", params={"size": 0.8})
    rng = np.random.default_rng(0)
    for i in range(100):
        t = rs.add_child(Transform(translation=(i % 10 - 4.5, i // 10 - 4.5, 0)))
        t.add_child(Geometry("cube", params={"size": 0.8}, color=(*rng.uniform(0.2, 1, 3), 1)) if i % 2
                    else cube)
    scene = Scene(root)
    img = draw(scene)
    # one shared cube node and 50 separately made equal cubes: all one mesh, one draw
    assert draw.stats.draw_calls == 1
    assert draw.stats.instances == 100 and draw.stats.triangles == 1200
    assert (img.sum(axis=2) > 0).mean() > 0.2
    colours = {tuple(c) for c in img.reshape(-1, 3)[::97]}
    assert len(colours) > 20  # each instance keeps its own colour


def test_only_changed_matrices_are_uploaded(draw):
    scene = build_example("6")
    draw(scene)
    draw(scene)
    assert draw.stats.uploaded_instances == 0 and not draw.stats.rebuilt
    next(n for n in scene.nodes if n.kind == "transform").translation = (3, 0, 0)
    draw(scene)
    assert not draw.stats.rebuilt and draw.stats.uploaded_instances > 0


def test_deleting_nodes_frees_their_gl_objects(draw, renderer):
    root = Group("Root")
    root.add_child(Light())
    keep = root.add_child(Geometry("sphere"))
    gone = root.add_child(Geometry("torus"))
    scene = Scene(root)
    draw(scene)
    buffers = renderer.gpu.meshes[gone.mesh.id].buffers()
    assert all(GL.glIsBuffer(b) for b in buffers)
    root.remove_child(gone)
    draw(scene)
    assert gone.mesh.id not in renderer.gpu.meshes and keep.mesh.id in renderer.gpu.meshes

    def live():  # buffer names the cache holds now (GL may hand a freed name out again)
        return {b for m in renderer.gpu.meshes.values() for b in m.buffers()}

    assert not any(GL.glIsBuffer(b) and b not in live() for b in buffers)
    g = keep.mesh
    keep.set_params(radius=2.0)  # a new mesh replaces the old one, whose buffers go
    old = renderer.gpu.meshes[g.id].buffers()
    draw(scene)
    assert not any(GL.glIsBuffer(b) and b not in live() for b in old)


def test_no_current_context_is_a_clear_error(core_gl):
    from renderer.gl import ContextError, Renderer

    egl = core_gl._egl
    egl.eglMakeCurrent(core_gl._dpy, egl.EGL_NO_SURFACE, egl.EGL_NO_SURFACE, egl.EGL_NO_CONTEXT)
    try:
        with pytest.raises(ContextError, match="no current OpenGL context.*Mesa"):
            Renderer()
    finally:
        core_gl.make_current()


def test_an_old_context_is_a_clear_error(core_gl, monkeypatch):
    from renderer.gl import ContextError
    from renderer.gl import renderer as rmod

    core_gl.make_current()
    real = rmod.GL.glGetIntegerv
    monkeypatch.setattr(rmod.GL, "glGetIntegerv",
                        lambda q: {rmod.GL.GL_MAJOR_VERSION: 2, rmod.GL.GL_MINOR_VERSION: 1}.get(q, real(q)))
    with pytest.raises(ContextError, match="found OpenGL .*3.3 or newer"):
        rmod.Renderer()


def test_programs_are_cached_by_feature_key(draw, renderer):
    scene = build_example("1j")
    draw(scene)
    n = len(renderer.programs)
    draw(scene)
    assert len(renderer.programs) == n
    scene.settings.fog_mode = "exp"
    draw(scene)
    assert len(renderer.programs) == n + 1


def test_material_scope_and_defaults(draw):
    """A Material colours its subtree only; geometry outside it gets OpenGL's default material."""
    root = Group("Root")
    root.add_child(Light(position=(0, 0, 1, 0)))
    red = root.add_child(Material(diffuse=(1, 0, 0, 1), ambient=(0, 0, 0, 1), specular=(0, 0, 0, 1)))
    red.add_child(Transform(translation=(-1.2, 0, 0))).add_child(Geometry("sphere", params={"radius": 0.8}))
    root.add_child(Transform(translation=(1.2, 0, 0))).add_child(Geometry("sphere", params={"radius": 0.8}))
    view, proj = fm.look_at((0, 0, 5), (0, 0, 0), (0, 1, 0)), fm.ortho(-2.5, 2.5, -2.5, 2.5, 1, 10)
    img = draw(Scene(root), view, proj)
    left, right = img[100, 52], img[100, 148]
    assert left[0] > 200 and left[1] == 0 and left[2] == 0
    # OpenGL's default diffuse 0.8 + global ambient 0.2 x ambient 0.2 = 0.84 grey
    assert np.allclose(right, round(0.84 * 255), atol=2)


def test_wide_lines_are_clamped_to_what_the_context_allows(draw, renderer):
    root = Group("Root")
    rs = root.add_child(RenderState(polygon_mode="line", line_width=40.0, lighting=False))
    rs.add_child(Geometry("cube"))
    draw(Scene(root))  # draw() asserts that the frame raised no GL error
    assert renderer._state.max_line_width >= 1.0
