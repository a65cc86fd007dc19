#!/usr/bin/env bash
# Prepare a machine to run Frustum and its tests: the Debian packages headless OpenGL and Qt's
# xcb platform need, a virtual environment in .venv, and the project installed into it.
# Safe to run again: it installs only what is missing.
set -euo pipefail
cd "$(dirname "$0")/.."

APT_PACKAGES=(
  xvfb xauth                                   # a virtual X server for the GUI and its tests
  libegl1 libegl-mesa0 libgl1 libgl1-mesa-dri libopengl0 libglu1-mesa libgbm1   # Mesa GL/EGL
  libxkbcommon0 libxkbcommon-x11-0 libxcb-cursor0 libxcb-icccm4 libxcb-keysyms1 libxcb-image0
  libxcb-render-util0 libxcb-xkb1 libxcb-shape0 libxcb-randr0 libxcb-xinerama0 libxcb-xfixes0
  libxcb-sync1 libxcb-glx0 libx11-xcb1 libfontconfig1 libfreetype6 libdbus-1-3 libglib2.0-0
  fonts-dejavu-core
)
# node and npm run the Khronos glTF validator the glTF export tests use (tests/tools); a
# machine that already has a node on its PATH (nvm, a tarball) keeps it
if ! command -v node >/dev/null 2>&1 || ! command -v npm >/dev/null 2>&1; then
  APT_PACKAGES+=(nodejs npm)
fi

missing=()
for p in "${APT_PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing Debian packages: ${missing[*]}"
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

PY=${PYTHON:-python3}
if ! "$PY" -c 'import sys; sys.exit(sys.version_info < (3, 11))'; then
  echo "setup: Frustum needs Python 3.11 or newer ($PY is $("$PY" --version 2>&1))" >&2
  exit 1
fi
if [ ! -x .venv/bin/python ]; then
  echo "setup: creating .venv"
  "$PY" -m venv .venv
fi
stamp=.venv/.frustum-installed
want=$(sha256sum pyproject.toml | cut -d' ' -f1)
if [ ! -f "$stamp" ] || [ "$(cat "$stamp")" != "$want" ]; then
  echo "setup: installing Frustum and its dependencies into .venv"
  .venv/bin/python -m pip install -q --upgrade pip
  .venv/bin/python -m pip install -q -e ".[test]"
  echo "$want" > "$stamp"
fi

# the glTF validator (npm gltf-validator, the version tests/tools/package-lock.json pins), in
# tests/tools/node_modules; again only when the lock file changed
tools=tests/tools
want_tools=$(sha256sum "$tools/package-lock.json" | cut -d' ' -f1)
if [ ! -f "$tools/node_modules/.frustum-installed" ] || \
   [ "$(cat "$tools/node_modules/.frustum-installed")" != "$want_tools" ]; then
  echo "setup: installing the glTF validator into $tools/node_modules"
  (cd "$tools" && npm ci --no-audit --no-fund --loglevel=error)
  echo "$want_tools" > "$tools/node_modules/.frustum-installed"
fi
