"""The architecture's import rules.

Between packages: ``renderer`` never imports Qt, ``widgets`` or ``app``; ``widgets`` never ``app``.

Inside ``renderer``: the table ``RENDERER_LAYERS`` below, lowest layer first.  A module may import
its own group and any group in a lower layer, never a higher layer and never a sibling group of
its own layer (siblings are independent of each other).  Relative imports are resolved, and
imports inside functions count (a lazy import is still a dependency).  The few allowed
exceptions are listed in ``ALLOWED`` with the reason, and each is checked to be as harmless as
its reason says.
"""

import ast
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
FORBIDDEN = {
    "renderer": {"PySide6", "shiboken6", "pyqtgraph", "PyQt5", "PyQt6", "widgets", "app"},
    "widgets": {"app"},
}

# Lowest first.  Each layer is a tuple of sibling groups; a group names renderer's subpackages
# or top-level modules (without the "renderer." prefix).
RENDERER_LAYERS = (
    # exception types and the context help text: no imports of their own
    (("errors",),),
    # matrices, projections, quaternions, MatrixStack
    (("math",),),
    # what scene nodes are built from: meshes (geometry) and images (imaging) know nothing of
    # nodes; scene/geometry.py builds meshes, scene/texture.py resolves images.  ctm (the F1
    # inspector's report) only needs math.
    (("geometry",), ("imaging",), ("ctm",)),
    # nodes, state, traversal, world-matrix cache, bounds, serialization
    (("scene",),),
    # picking, visibility, culling (BVH/BSP later): scene data and numpy, never GL
    (("spatial",),),
    # scenes in and out (glTF, OBJ, trimesh's formats): builds scene nodes, never draws
    (("interchange",),),
    # the GL backend and the headless context it runs in | the Qt-free parts of the viewport and
    # the CLI (view fitting, orbit camera, overlay geometry, the example scenes, the texture
    # debug legend drawn into a CLI image), which need no GL
    (("gl", "offscreen"), ("view", "camera", "overlay", "examples", "examples_texture", "examples_csg",
                             "examples_hsr", "examples_blend", "examples_shapes", "example_parts",
                             "bsp_overlay", "volume_overlay", "normals_overlay", "legend", "examples_course",
                             "course_programs", "traversal_print")),
)

# (importing module prefix, imported module prefix): why it is allowed
ALLOWED = {
    ("renderer.geometry.files", "renderer.scene.fileio"): (
        "one map from a file's mode to why it is refused (not_regular), shared by the scene "
        "reader and the mesh checks; scene.fileio is a leaf that imports nothing from renderer"
    ),
}


def _imports(path: Path):
    """(line, top-level package) of every absolute import in ``path``."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for a in node.names:
                yield node.lineno, a.name.split(".")[0]
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            yield node.lineno, node.module.split(".")[0]


def _module_name(path: Path, root: Path) -> str:
    parts = list(path.relative_to(root).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def _is_package_or_module(root: Path, dotted: str) -> bool:
    p = root.joinpath(*dotted.split("."))
    return (p / "__init__.py").exists() or p.with_suffix(".py").exists()


def _full_imports(path: Path, root: Path):
    """(line, dotted module) of every import in ``path``, relative ones resolved against
    ``root``; ``from pkg import name`` gives ``pkg.name`` when that is a module of its own."""
    me = _module_name(path, root)
    package = me if path.name == "__init__.py" else me.rpartition(".")[0]
    tree = ast.parse(path.read_text(encoding="utf-8"))
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for a in node.names:
                yield node.lineno, a.name
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")
                base = base[: len(base) - (node.level - 1)]
                mod = ".".join(base + ([node.module] if node.module else []))
            else:
                mod = node.module or ""
            for a in node.names:
                sub = f"{mod}.{a.name}"
                yield node.lineno, sub if _is_package_or_module(root, sub) else mod


def _group_of(module: str):
    """(layer index, group index) of a ``renderer...`` module, or None for ``renderer`` itself."""
    parts = module.split(".")
    if parts[0] != "renderer" or len(parts) < 2:
        return None
    for li, layer in enumerate(RENDERER_LAYERS):
        for gi, group in enumerate(layer):
            if parts[1] in group:
                return li, gi
    raise AssertionError(f"{module} is in no layer of RENDERER_LAYERS: add it to the table")


def _allowed(importer: str, imported: str) -> bool:
    return any(
        (importer == a or importer.startswith(a + ".")) and (imported == b or imported.startswith(b + "."))
        for a, b in ALLOWED
    )


def inner_violations(root: Path) -> list[str]:
    """Every import inside ``root/renderer`` that breaks RENDERER_LAYERS."""
    bad = []
    for f in sorted((root / "renderer").rglob("*.py")):
        me = _module_name(f, root)
        mine = _group_of(me)
        for line, mod in _full_imports(f, root):
            theirs = _group_of(mod)
            if mine is None or theirs is None or theirs == mine or _allowed(me, mod):
                continue
            if theirs[0] >= mine[0]:
                how = "a sibling" if theirs[0] == mine[0] else "a higher layer"
                bad.append(f"{f.relative_to(root)}:{line} imports {mod} ({how})")
    return bad


def test_layers_only_import_downwards():
    bad = []
    for pkg, forbidden in FORBIDDEN.items():
        for f in sorted((ROOT / pkg).rglob("*.py")):
            for line, mod in _imports(f):
                if mod in forbidden:
                    bad.append(f"{f.relative_to(ROOT)}:{line} imports {mod}")
    assert not bad, "layering violations:\n" + "\n".join(bad)


def test_the_checker_catches_a_violation(tmp_path):
    f = tmp_path / "x.py"
    f.write_text("import os\nfrom PySide6 import QtCore\n")
    assert (2, "PySide6") in list(_imports(f))


def test_renderer_layers_only_import_downwards():
    bad = inner_violations(ROOT)
    assert not bad, "renderer layering violations:\n" + "\n".join(bad)


def test_every_renderer_module_is_in_the_table():
    for f in sorted((ROOT / "renderer").rglob("*.py")):
        _group_of(_module_name(f, ROOT))  # raises for a module in no layer


def test_the_allowed_exceptions_stay_harmless():
    # scene.fileio may be imported from below scene only while it imports nothing from renderer
    fileio = ROOT / "renderer" / "scene" / "fileio.py"
    assert not [m for _, m in _full_imports(fileio, ROOT) if m.split(".")[0] == "renderer"]
    for importer, imported in ALLOWED:
        assert _is_package_or_module(ROOT, importer), importer
        assert _is_package_or_module(ROOT, imported), imported


def _fake_renderer(tmp_path, files: dict[str, str]) -> Path:
    for name, text in files.items():
        p = tmp_path / "renderer" / name
        p.parent.mkdir(parents=True, exist_ok=True)
        p.write_text(text)
    for d in [tmp_path / "renderer", *(tmp_path / "renderer").rglob("*")]:
        if d.is_dir() and not (d / "__init__.py").exists():
            (d / "__init__.py").write_text("")
    return tmp_path


def test_the_checker_catches_an_inner_order_violation(tmp_path):
    root = _fake_renderer(tmp_path, {
        "math/matrix.py": "",
        "scene/node.py": "from .. import math\nfrom ..math.matrix import x\n",  # downwards: fine
        "spatial/picking.py": "def pick():\n    from ..gl.renderlist import _visibility\n",
        "gl/renderlist.py": "from renderer.spatial import picking\n",  # downwards: fine
        "geometry/mesh.py": "from renderer import imaging\n",  # a sibling
        "imaging/image.py": "",
        "math/stack.py": "import renderer.scene.node\n",  # upwards
        "camera.py": "from .gl import renderlist\n",  # the GL-free side may not use gl
    })
    bad = inner_violations(root)
    assert len(bad) == 4, bad
    assert any(b.startswith("renderer/spatial/picking.py:2 imports renderer.gl.renderlist") for b in bad)
    assert any("geometry/mesh.py:1 imports renderer.imaging (a sibling)" in b for b in bad)
    assert any("math/stack.py:1 imports renderer.scene.node (a higher layer)" in b for b in bad)
    assert any("camera.py:1 imports renderer.gl.renderlist (a sibling)" in b for b in bad)

