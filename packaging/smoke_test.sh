#!/usr/bin/env bash
# Smoke test of the built .deb: unpack it into a clean prefix, render an example headless, open
# the GUI under Xvfb, and check both worked (colours in the PNG; first frame, then a clean exit).
set -euo pipefail
cd "$(dirname "$0")/.."
DEB=${1:-$(ls -t dist/frustum_*.deb | head -1)}
PREFIX=$(mktemp -d)
trap 'rm -rf "$PREFIX"' EXIT
dpkg -x "$DEB" "$PREFIX"
BIN="$PREFIX/opt/frustum/frustum"
test -L "$PREFIX/usr/bin/frustum" && test -f "$PREFIX/usr/share/applications/frustum.desktop" \
  && test -f "$PREFIX/usr/share/icons/hicolor/256x256/apps/frustum.png"
export FRUSTUM_DATA_DIR="$PREFIX/data"
"$BIN" --version
"$BIN" render example:1a -o "$PREFIX/tri.png" --size 200x200
# the formats that need trimesh's optional readers (pycollada, networkx/lxml) load in the bundle
.venv/bin/python -c "import sys, trimesh; b = trimesh.creation.box(); [b.export(f'{sys.argv[1]}/box.{s}') for s in ('dae', '3mf')]" "$PREFIX"
for s in dae 3mf; do "$BIN" render "$PREFIX/box.$s" -o "$PREFIX/box-$s.png" --size 64x64; done
# texturing in the bundle: the shader chunks, the built-in images (Pillow draws the UV grid's
# labels), an image file through Pillow's decoders, the mip-level debug view
"$BIN" render example:textured-model -o "$PREFIX/vase.png" --size 96x96
"$BIN" render example:mipmap -o "$PREFIX/mip.png" --size 96x96 --texture-debug levels
# the course's 2.3-2.6 in the bundle: CSG through manifold3d (and its export), the BSP painter
# and the depth view side by side, blending
"$BIN" export-mesh example:csg --node "(A - B) U (C n D)" -o "$PREFIX/csg.stl"
test -s "$PREFIX/csg.stl"
"$BIN" render example:cyclic-overlap -o "$PREFIX/hsr.png" --size 240x80 --hidden-surface compare
"$BIN" render example:zbuffer -o "$PREFIX/depth.png" --size 96x96 --depth-view linear
"$BIN" render example:blend -o "$PREFIX/blend.png" --size 96x96
.venv/bin/python -c "import sys; from PIL import Image; Image.new('RGB', (8, 8), (200, 30, 30)).save(sys.argv[1] + '/red.jpg')" "$PREFIX"
cat > "$PREFIX/tex.json" <<JSON
{"format": "frustum-scene", "version": 2, "root": "r", "nodes": [
 {"id": "r", "kind": "group", "children": ["t"]},
 {"id": "t", "kind": "texture", "image": "red.jpg", "children": ["g"]},
 {"id": "g", "kind": "geometry", "primitive": "cube", "children": []}]}
JSON
OUT=$("$BIN" render "$PREFIX/tex.json" -o "$PREFIX/tex.png" --size 64x64 2>&1)
case "$OUT" in *warning*) echo "textured scene warned: $OUT"; exit 1;; esac
python3 - "$PREFIX/tri.png" <<'PY'
import sys, zlib, struct
# read the PNG with the standard library only (no project code): RGB, 8 bits
data = open(sys.argv[1], "rb").read()
assert data[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG"
pos, idat, w = 8, b"", None
while pos < len(data):
    n, kind = struct.unpack(">I4s", data[pos:pos + 8]); body = data[pos + 8:pos + 8 + n]; pos += 12 + n
    if kind == b"IHDR":
        w, h, depth, ctype = struct.unpack(">IIBB", body[:10]); assert (depth, ctype) == (8, 2), (depth, ctype)
    elif kind == b"IDAT":
        idat += body
raw = zlib.decompress(idat); stride = 3 * w + 1
def unfilter(rows):
    prev = bytearray(3 * w)
    for r in range(h):
        f, line = raw[r * stride], bytearray(raw[r * stride + 1:(r + 1) * stride])
        for i in range(len(line)):
            a = line[i - 3] if i >= 3 else 0; b = prev[i]; c = prev[i - 3] if i >= 3 else 0
            p = {0: 0, 1: a, 2: b, 3: (a + b) // 2}.get(f)
            if p is None:
                pa, pb, pc = abs(b - c), abs(a - c), abs(a + b - 2 * c)
                p = a if pa <= pb and pa <= pc else (b if pb <= pc else c)
            line[i] = (line[i] + p) & 255
        rows.append(bytes(line)); prev = line
    return rows
rows = unfilter([])
px = lambda x, y: tuple(rows[y][3 * x:3 * x + 3])
lit = sum(1 for y in range(h) for x in range(w) if sum(px(x, y)) > 60)
apex = [px(x, y) for y in range(5, 40) for x in range(80, 120)]
assert lit > 0.1 * w * h, f"image is (almost) blank: {lit} lit pixels"
assert any(r > 200 and g < 80 and b < 80 for r, g, b in apex), "no red apex"
print(f"render ok: {lit} lit pixels of {w * h}, red apex present")
PY
T0=$(date +%s.%N)
OUT=$(xvfb-run -a -s "-screen 0 1280x1024x24" "$BIN" --quit-after 2 2>&1)
RC=$?
echo "$OUT"
test $RC -eq 0 || { echo "GUI exited with $RC"; exit 1; }
T1=$(echo "$OUT" | sed -n 's/^frustum: first frame at \([0-9.]*\).*/\1/p')
test -n "$T1" || { echo "the window never drew a frame"; exit 1; }
# the target (first frame within 3 s) is the app's own: from its main() (the bundle unpacked,
# Python started) to the first frame, as it reports; the time from exec also counts Xvfb's start
APP=$(echo "$OUT" | sed -n 's/^frustum: first frame at [0-9.]* (\([0-9.]*\) s after main).*/\1/p')
python3 -c "import sys; t=float(sys.argv[2])-float(sys.argv[1]); a=float(sys.argv[3]); print(f'startup to first frame: {t:.2f} s from exec (Xvfb included), {a:.2f} s from main'); sys.exit(0 if a < 3 else 1)" "$T0" "$T1" "$APP"
echo "smoke test passed: $DEB ($(du -sh "$DEB" | cut -f1); installed $(du -sh "$PREFIX/opt/frustum" | cut -f1))"
