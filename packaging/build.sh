#!/usr/bin/env bash
# One command: build the PyInstaller bundle (build/dist/frustum) and, on Linux, the .deb (dist/).
#   packaging/build.sh            (or: make package)
# On Windows and macOS the bundle is the same spec:  pyinstaller --noconfirm packaging/frustum.spec
set -euo pipefail
cd "$(dirname "$0")/.."
PY=${PY:-.venv/bin/python}
if ! "$PY" -c "import PyInstaller" 2>/dev/null; then
  # editable, as scripts/setup.sh installs it: a plain `pip install .` would replace the
  # developer's live checkout in .venv with a frozen copy (make run would then run old code)
  "$PY" -m pip install -q -e ".[package]" || "$PY" -m pip install -q "pyinstaller>=6.6"
fi
"$PY" - <<'CHK'
import pathlib, sys, app
here = pathlib.Path.cwd().resolve()
if here not in pathlib.Path(app.__file__).resolve().parents:
    sys.exit(f"build.sh: .venv imports app from {app.__file__}, not this checkout; run: "
             f"{sys.executable} -m pip install -e '.[test]'")
CHK
VERSION=$("$PY" -c "import renderer; print(renderer.__version__)")
rm -rf build/dist/frustum
"$PY" -m PyInstaller --noconfirm --log-level WARN --distpath build/dist --workpath build/work packaging/frustum.spec
echo "bundle: build/dist/frustum ($(du -sh build/dist/frustum | cut -f1))"

command -v dpkg-deb >/dev/null || { echo "no dpkg-deb: skipping the .deb"; exit 0; }
ARCH=$(dpkg --print-architecture)
STAGE=build/deb/frustum_${VERSION}_${ARCH}
rm -rf "$STAGE"
mkdir -p "$STAGE/DEBIAN" "$STAGE/opt" "$STAGE/usr/bin" "$STAGE/usr/share/applications" \
         "$STAGE/usr/share/icons/hicolor/256x256/apps" "$STAGE/usr/share/doc/frustum"
cp -a build/dist/frustum "$STAGE/opt/frustum"
ln -s ../../opt/frustum/frustum "$STAGE/usr/bin/frustum"
install -m 644 packaging/frustum.desktop "$STAGE/usr/share/applications/frustum.desktop"
install -m 644 resources/icons/frustum.png "$STAGE/usr/share/icons/hicolor/256x256/apps/frustum.png"
install -m 644 README.md "$STAGE/usr/share/doc/frustum/README.md"
SIZE=$(du -sk "$STAGE" | cut -f1)
cat > "$STAGE/DEBIAN/control" <<CTRL
Package: frustum
Version: ${VERSION}
Architecture: ${ARCH}
Maintainer: Frustum developers <frustum-developers@localhost>
Installed-Size: ${SIZE}
Section: graphics
Priority: optional
Depends: libc6, libegl1, libgl1, libopengl0, libegl-mesa0 | libegl1-mesa, libgl1-mesa-dri, libglib2.0-0, libfontconfig1, libfreetype6, libdbus-1-3, libx11-xcb1, libxkbcommon0, libxkbcommon-x11-0, libxcb-cursor0, libxcb-icccm4, libxcb-keysyms1, libxcb-image0, libxcb-render-util0, libxcb-xkb1, libxcb-shape0, libxcb-randr0, libxcb-xinerama0, libxcb-xfixes0, libxcb-sync1
Description: Explore and edit 3-D scenes and see how OpenGL draws them
 Frustum shows the OpenGL pipeline at work on a scene graph: the matrix stack and the
 current transformation matrix at every node, fixed-function lighting reproduced by an
 OpenGL 3.3 core renderer, projections, culling. Runs on Mesa's software renderer.
CTRL
mkdir -p dist
dpkg-deb --root-owner-group -Zzstd --build "$STAGE" "dist/frustum_${VERSION}_${ARCH}.deb" >/dev/null
echo "deb: dist/frustum_${VERSION}_${ARCH}.deb ($(du -sh "dist/frustum_${VERSION}_${ARCH}.deb" | cut -f1))"
