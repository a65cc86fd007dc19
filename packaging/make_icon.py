"""Draw Frustum's icon (a view frustum in RGB) as resources/icons/frustum.png, 256x256."""

from pathlib import Path

from PIL import Image, ImageDraw

S = 256
img = Image.new("RGBA", (S, S), (0, 0, 0, 0))
d = ImageDraw.Draw(img)
d.rounded_rectangle((8, 8, S - 8, S - 8), radius=40, fill=(28, 32, 44, 255))
near = [(96, 104), (152, 104), (152, 152), (96, 152)]
far = [(36, 44), (220, 44), (220, 212), (36, 212)]
d.polygon(far, outline=(90, 110, 140, 255), width=5)
for a, b, col in zip(near, far, [(230, 60, 60), (60, 200, 90), (70, 120, 240), (240, 200, 60)], strict=True):
    d.line([a, b], fill=col + (255,), width=7)
d.polygon(near, fill=(240, 240, 240, 255))
out = Path(__file__).resolve().parent.parent / "resources" / "icons" / "frustum.png"
out.parent.mkdir(parents=True, exist_ok=True)
img.save(out)
print(out)
