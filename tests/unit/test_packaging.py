"""`pip install .` keeps working: the wheel carries the shaders and icons, and the version
comes from one place."""

import re
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


@pytest.mark.timeout(300)
def test_wheel_contains_package_data_and_the_single_version(tmp_path):
    # from a copy of the sources: a build/ folder left in the checkout (setuptools reuses it)
    # would put files into the wheel that the sources no longer have, or hide missing ones
    src = tmp_path / "src"
    import shutil

    shutil.copytree(ROOT, src, ignore=shutil.ignore_patterns(
        "build", ".venv", ".git", "*.egg-info", "__pycache__", ".pytest_cache", "dist"))
    out = subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation", "-q",
                          "-w", str(tmp_path), str(src)], capture_output=True, text=True, timeout=300)
    if out.returncode != 0 and "No module named" in out.stderr:
        pytest.skip(f"cannot build a wheel here: {out.stderr.strip().splitlines()[-1]}")
    assert out.returncode == 0, out.stderr
    wheel = next(tmp_path.glob("frustum-*.whl"))
    names = set(zipfile.ZipFile(wheel).namelist())
    shaders = {p.relative_to(ROOT).as_posix() for p in (ROOT / "renderer/gl/shaders").rglob("*")
               if p.is_file() and p.suffix in (".vert", ".frag", ".glsl")}
    assert {"renderer/gl/shaders/scene.vert", "renderer/gl/shaders/chunks/lighting.glsl"} <= shaders
    assert shaders <= names, f"missing from the wheel: {sorted(shaders - names)}"
    in_wheel = {n for n in names if n.startswith("renderer/gl/shaders/")}
    assert in_wheel == shaders, f"not in the sources: {sorted(in_wheel - shaders)}"
    assert "resources/icons/frustum.png" in names
    assert not any(n.startswith("tests/") for n in names)
    import renderer

    assert re.search(rf"frustum-{re.escape(renderer.__version__)}-", wheel.name)
    text = (ROOT / "packaging" / "frustum.spec").read_text()
    assert "__version__" in text and "0.1.0" not in text  # the spec reads it, never repeats it


def test_the_venv_runs_this_checkout(tmp_path):
    """`make run` runs the code in this folder: the project is installed editable, and building
    the package (which installs PyInstaller) must not swap it for a frozen copy."""
    out = subprocess.run([sys.executable, "-c", "import app, renderer; print(app.__file__); "
                          "print(renderer.__file__)"], cwd=tmp_path, capture_output=True, text=True,
                         timeout=60)
    assert out.returncode == 0, out.stderr
    for f in out.stdout.split():
        assert ROOT in Path(f).resolve().parents, f"{f} is not in {ROOT}"
    assert "-e \".[package]\"" in (ROOT / "packaging" / "build.sh").read_text()
