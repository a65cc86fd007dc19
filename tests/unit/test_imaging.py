"""renderer.imaging: decoding every format and pixel mode exactly, the one-line refusals (which
never block), fitting to a maximum size, the built-in images, and the GLU-exact mipmap chain."""

import io
import os
import struct
import threading
import time
import warnings
import zlib

import numpy as np
import pytest
from PIL import Image as PILImage
from PIL import ImageFile

from renderer import imaging
from renderer.imaging import ImageError, decode_image, image_from_pil, load_image, procedural
from renderer.imaging import mipmap as mm

pytestmark = pytest.mark.timeout(60)
RNG = np.random.default_rng(7)


def saved(im, fmt, **kw) -> bytes:
    b = io.BytesIO()
    im.save(b, fmt, **kw)
    return b.getvalue()


def chunk(kind: bytes, data: bytes) -> bytes:
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))


def png(arr: np.ndarray, color_type: int, bit_depth: int, extra: bytes = b"") -> bytes:
    """A PNG written by hand (Pillow cannot write 16-bit colour): filter 0 on every row."""
    h, w = arr.shape[:2]
    raw = arr.astype(">u2" if bit_depth == 16 else np.uint8).reshape(h, -1)
    data = b"".join(b"\x00" + raw[i].tobytes() for i in range(h))
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, bit_depth,
                                                               color_type, 0, 0, 0))
            + extra + chunk(b"IDAT", zlib.compress(data)) + chunk(b"IEND", b""))


def png_header(w: int, h: int) -> bytes:
    ihdr = chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0))
    return b"\x89PNG\r\n\x1a\n" + ihdr + chunk(b"IDAT", zlib.compress(b"\0" * 64)) + \
        chunk(b"IEND", b"")


def decoded(data, name="test.img"):
    img = decode_image(data, name)
    assert img.pixels.dtype == np.uint8 and not img.pixels.flags.writeable
    return img


def flip(a):
    return np.ascontiguousarray(a[::-1])


RGB = RNG.integers(0, 256, (20, 30, 3), dtype=np.uint8)
RGBA = RNG.integers(0, 256, (20, 30, 4), dtype=np.uint8)
GREY = RNG.integers(0, 256, (20, 30), dtype=np.uint8)
PALETTE = RNG.integers(0, 256, (16, 3), dtype=np.uint8)
INDEX = RNG.integers(0, 16, (20, 30), dtype=np.uint8)


def palette_image():
    im = PILImage.new("P", (30, 20))
    im.putpalette(PALETTE.reshape(-1).tolist())
    im.putdata(INDEX.reshape(-1).tolist())
    return im


# decoding: exact pixels --------------------------------------------------------------------------
@pytest.mark.parametrize("fmt,kw", [("PNG", {}), ("BMP", {}), ("TGA", {}),
                                    ("TGA", {"compression": "tga_rle"})])
def test_rgb_round_trips_bottom_row_first(fmt, kw):
    img = decoded(saved(PILImage.fromarray(RGB), fmt, **kw))
    assert img.format == "rgb" and img.channels == 3 and (img.width, img.height) == (30, 20)
    assert np.array_equal(img.pixels, flip(RGB))
    assert img.source_format == f"{fmt} 30x20, RGB"


@pytest.mark.parametrize("fmt", ["PNG", "TGA"])
def test_rgba_round_trips(fmt):
    img = decoded(saved(PILImage.fromarray(RGBA), fmt))
    assert img.format == "rgba" and np.array_equal(img.pixels, flip(RGBA))


@pytest.mark.parametrize("fmt", ["PNG", "BMP", "TGA"])
def test_greyscale_becomes_grey_rgb(fmt):
    img = decoded(saved(PILImage.fromarray(GREY), fmt))
    assert np.array_equal(img.pixels, flip(np.stack([GREY] * 3, axis=2)))


@pytest.mark.parametrize("fmt", ["PNG", "TGA"])
def test_greyscale_alpha_becomes_rgba(fmt):
    la = np.stack([GREY, GREY[::-1]], axis=2)
    img = decoded(saved(PILImage.fromarray(la), fmt))
    assert img.format == "rgba"
    assert np.array_equal(img.pixels, flip(np.stack([GREY, GREY, GREY, GREY[::-1]], axis=2)))
    assert "greyscale with alpha (LA)" in img.source_format


@pytest.mark.parametrize("fmt", ["PNG", "BMP"])
def test_one_bit(fmt):
    bits = GREY > 128
    img = decoded(saved(PILImage.fromarray(bits), fmt))
    assert np.array_equal(img.pixels, flip(np.stack([bits * 255] * 3, axis=2).astype(np.uint8)))
    assert "1-bit (1)" in img.source_format


@pytest.mark.parametrize("fmt", ["PNG", "BMP", "TGA", "GIF"])
def test_palette_without_transparency_is_rgb(fmt):
    img = decoded(saved(palette_image(), fmt))
    assert img.format == "rgb" and np.array_equal(img.pixels, flip(PALETTE[INDEX]))
    assert img.source_format == f"{fmt} 30x20, palette (P)"


def test_png_palette_with_per_entry_alpha():
    alpha = (np.arange(16) * 17).astype(np.uint8)
    img = decoded(saved(palette_image(), "PNG", transparency=alpha.tobytes()))
    expect = np.concatenate([PALETTE[INDEX], alpha[INDEX][..., None]], axis=2)
    assert img.format == "rgba" and np.array_equal(img.pixels, flip(expect))
    assert img.source_format == "PNG 30x20, palette (P) with transparency"


def test_gif_transparent_index_and_first_frame_only():
    first, second = palette_image(), palette_image().transpose(PILImage.Transpose.ROTATE_180)
    data = saved(first, "GIF", transparency=int(INDEX[0, 0]), save_all=True,
                 append_images=[second], optimize=False)
    img = decoded(data)
    expect = np.concatenate([PALETTE[INDEX], np.where(INDEX == INDEX[0, 0], 0, 255)
                             .astype(np.uint8)[..., None]], axis=2)
    assert np.array_equal(img.pixels, flip(expect))
    assert "with transparency, first frame of an animation" in img.source_format


def test_colour_key_transparency_for_grey_and_rgb():
    grey = decoded(saved(PILImage.fromarray(GREY), "PNG", transparency=int(GREY[3, 4])))
    assert np.array_equal(grey.pixels[..., 3], flip(np.where(GREY == GREY[3, 4], 0, 255)))
    key = tuple(int(v) for v in RGB[5, 6])
    rgb = decoded(saved(PILImage.fromarray(RGB), "PNG", transparency=key))
    assert np.array_equal(rgb.pixels[..., 3], flip(np.where((RGB == key).all(axis=2), 0, 255)))
    assert rgb.source_format == "PNG 30x20, RGB with transparency"


V16 = np.array([[0, 255, 256, 4660], [32767, 32768, 65280, 65535]], np.uint16)


def test_16_bit_grey_keeps_the_high_byte_and_its_exact_key():
    img = decoded(png(V16, 0, 16, chunk(b"tRNS", struct.pack(">H", 256))))
    hi = (V16 >> 8).astype(np.uint8)
    assert np.array_equal(img.pixels[..., :3], flip(np.stack([hi] * 3, axis=2)))
    assert np.array_equal(img.pixels[..., 3], flip(np.where(V16 == 256, 0, 255)))  # not 255
    assert img.source_format == "PNG 4x2, 16-bit greyscale (I;16) with transparency"


def test_16_bit_colour_pngs():
    rgb16 = np.stack([V16, V16[::-1], V16[:, ::-1]], axis=2)
    img = decoded(png(rgb16, 2, 16))
    assert np.array_equal(img.pixels, flip((rgb16 >> 8).astype(np.uint8)))
    assert img.source_format == "PNG 4x2, RGB, 16 bits per channel"
    rgba16 = np.concatenate([rgb16, V16[..., None]], axis=2)
    assert np.array_equal(decoded(png(rgba16, 6, 16)).pixels, flip((rgba16 >> 8).astype(np.uint8)))
    la = decoded(png(np.stack([V16, V16[::-1]], axis=2), 4, 16))
    hi = (V16 >> 8).astype(np.uint8)
    assert np.array_equal(la.pixels, flip(np.stack([hi, hi, hi, hi[::-1]], axis=2)))
    keyed = decoded(png(rgb16, 2, 16, chunk(b"tRNS", struct.pack(">HHH", *rgb16[0, 0]))))
    assert keyed.pixels[-1, 0, 3] == 0 and keyed.pixels[-1, 1, 3] == 255
    assert any("high byte" in w for w in keyed.warnings)


def test_jpeg_modes_match_pillow_and_the_source():
    for mode in ("RGB", "L", "CMYK", "YCbCr"):
        src = PILImage.fromarray(np.kron(RGB[:4, :4], np.ones((8, 8, 1), np.uint8)))
        data = saved(src.convert(mode), "JPEG", quality=95, subsampling=0)
        img = decoded(data)
        ref = np.asarray(PILImage.open(io.BytesIO(data)).convert("RGB"))
        assert np.array_equal(img.pixels, flip(ref)), mode
        if mode != "L":
            err = np.abs(img.pixels.astype(int) - flip(np.asarray(src))).mean()
            assert err < 8 < np.abs(img.pixels.astype(int) - np.asarray(src)).mean(), mode
    assert "CMYK" in decoded(saved(src.convert("CMYK"), "JPEG")).source_format


def test_jpeg_exif_orientation_is_applied():
    exif = PILImage.Exif()
    exif[0x0112] = 6  # shown rotated 90 degrees clockwise
    src = np.zeros((16, 32, 3), np.uint8)
    src[:, :16] = 255  # left half white
    img = decoded(saved(PILImage.fromarray(src), "JPEG", exif=exif, quality=95))
    assert (img.width, img.height) == (16, 32)
    assert img.pixels[-1, 0].min() > 200 and img.pixels[0, 0].max() < 60  # white went to the top
    assert "EXIF orientation 6 applied" in img.source_format


def test_modes_no_file_format_here_stores():
    ints = np.array([[-5, 0, 255, 256, 65535, 70000]], np.int32)
    g = image_from_pil(PILImage.fromarray(ints)).pixels[0, :, 0]
    assert g.tolist() == [0, 0, 0, 1, 255, 255]
    floats = np.array([[-3.0, 0.4, 1.5, 254.6, 300.0, np.nan]], np.float32)
    assert image_from_pil(PILImage.fromarray(floats)).pixels[0, :, 0].tolist() == [0, 0, 2, 255,
                                                                                    255, 0]
    c = np.zeros((2, 3, 4), np.uint8)
    c[..., 0], c[..., 1], c[..., 2] = 10, 100, 250
    cmyk = PILImage.frombytes("CMYK", (3, 2), c.tobytes())
    assert image_from_pil(cmyk).pixels[0, 0].tolist() == [245, 155, 5]
    ycc = PILImage.fromarray(RGB).convert("YCbCr")
    assert np.abs(image_from_pil(ycc).pixels.astype(int) - flip(RGB)).max() <= 3
    assert image_from_pil(ycc, "y").source_format == "30x20, YCbCr"
    cut = PILImage.open(io.BytesIO(saved(PILImage.fromarray(RGB), "PNG")[:300]))
    assert "truncated" in refused(image_from_pil, cut, "lazy.png")


# refusals: one line, naming the file, never blocking -------------------------------------------
def refused(fn, arg, name=None, seconds=10):
    box = {}

    def run():
        try:
            fn(arg) if name is None else fn(arg, name)
        except BaseException as exc:  # noqa: BLE001 - handed to the test
            box["error"] = exc

    t = threading.Thread(target=run, daemon=True)
    t.start()
    t.join(seconds)
    if t.is_alive():
        if isinstance(arg, str) and os.path.exists(arg):  # release a reader blocked on a FIFO
            try:
                os.close(os.open(arg, os.O_WRONLY | os.O_NONBLOCK))
            except OSError:
                pass
        pytest.fail(f"{fn.__name__}({arg!r}) blocked for {seconds} s")
    err = box.get("error")
    assert isinstance(err, ImageError), f"expected ImageError, got {err!r}"
    msg = str(err)
    assert "\n" not in msg and msg.startswith("image ")
    # the bare file name, as every image message has it (the full path is in the field)
    shown = name if name is not None else (os.path.basename(arg) if isinstance(arg, str) else arg)
    assert str(shown) in msg
    if name is None and isinstance(arg, str) and os.sep in arg.rstrip(os.sep):
        assert os.path.dirname(arg) not in msg
    return msg


def test_files_that_are_not_regular_files_are_refused_at_once(tmp_path):
    fifo = tmp_path / "pipe.png"
    os.mkfifo(fifo)
    t0 = time.monotonic()
    assert "a FIFO, not a regular file" in refused(load_image, str(fifo))
    assert time.monotonic() - t0 < 5
    assert "a folder" in refused(load_image, str(tmp_path))
    assert "a device" in refused(load_image, "/dev/null")
    assert "does not exist" in refused(load_image, str(tmp_path / "missing.png"))
    assert "does not exist" in refused(imaging.read_image_file, str(tmp_path / "gone.png"))
    (tmp_path / "file.png").write_bytes(b"x")
    assert "not a folder" in refused(load_image, str(tmp_path / "file.png" / "inner.png"))


def test_too_large_a_file_is_refused_before_reading(tmp_path):
    big = tmp_path / "huge.png"
    with open(big, "wb") as f:
        f.truncate(imaging.MAX_FILE_BYTES + 1)  # sparse: nothing is written
    assert "larger than the 256 MiB limit" in refused(load_image, str(big))


@pytest.mark.skipif(os.geteuid() == 0, reason="root reads any file")
def test_unreadable_file(tmp_path):
    p = tmp_path / "secret.png"
    p.write_bytes(saved(PILImage.fromarray(RGB), "PNG"))
    p.chmod(0)
    assert "permission denied" in refused(load_image, str(p))


@pytest.mark.parametrize("fmt", ["PNG", "JPEG", "BMP", "TGA", "GIF"])
def test_truncated_files_are_errors_not_half_pictures(fmt, tmp_path):
    data = saved(PILImage.fromarray(RGB), fmt)
    p = tmp_path / f"cut.{fmt.lower()}"
    p.write_bytes(data[: len(data) // 2])
    assert "truncated" in refused(load_image, str(p))


def test_bad_contents(tmp_path):
    good = saved(PILImage.fromarray(RGB), "PNG")
    i = good.index(b"IDAT") + 20
    corrupt = good[:i] + bytes(b ^ 0x5A for b in good[i:i + 40]) + good[i + 40:]
    assert "corrupt" in refused(decode_image, corrupt, "bad.png")
    assert "unknown format" in refused(decode_image, b"just some text, not an image", "a.png")
    assert "empty" in refused(decode_image, b"", "empty.png")
    assert "0x0" in refused(decode_image, png_header(0, 0), "zero.png")
    assert "16384 pixels a side" in refused(decode_image, png_header(20000, 8), "wide.png")
    assert "64 Mpixel limit" in refused(decode_image, png_header(9000, 9000), "big.png")
    gif = b"GIF89a" + struct.pack("<HH", 0, 0) + b"\0" * 30
    assert "0x0" in refused(decode_image, gif, "zero.gif")
    assert "expected the file's bytes" in refused(decode_image, "not bytes", "x.png")
    with pytest.raises(ImageError) as info:
        decode_image(b"", "two\nlines.png")
    assert "\n" not in str(info.value) and "two\\nlines.png" in str(info.value)


def jpeg_claiming(w: int, h: int) -> bytes:
    data = bytearray(saved(PILImage.fromarray(RGB), "JPEG"))
    i = data.index(b"\xff\xc0")
    data[i + 5:i + 9] = struct.pack(">HH", h, w)
    return bytes(data)


def test_decompression_bombs_are_refused_from_the_header_fast(recwarn):
    max_pixels, load_truncated = PILImage.MAX_IMAGE_PIXELS, ImageFile.LOAD_TRUNCATED_IMAGES
    t0 = time.monotonic()
    assert "100000x100000" in refused(decode_image, png_header(100000, 100000), "bomb.png")
    assert "65535x65535" in refused(decode_image, b"GIF89a" + struct.pack("<HH", 65535, 65535)
                                    + b"\0" * 30, "bomb.gif")
    assert "decompression bomb" in refused(decode_image, jpeg_claiming(60000, 60000), "b1.jpg")
    assert "decompression bomb" in refused(decode_image, jpeg_claiming(10000, 10000), "b2.jpg")
    assert "64 Mpixel limit" in refused(decode_image, jpeg_claiming(9000, 9000), "b3.jpg")
    assert time.monotonic() - t0 < 2
    # a real bomb: 8 MB of zeros compressed to a few kB, over the pixel limit
    bomb = png(np.zeros((1, 1), np.uint8), 0, 8)  # template, then a real oversized IDAT
    ihdr = chunk(b"IHDR", struct.pack(">IIBBBBB", 12000, 6000, 8, 0, 0, 0, 0))
    bomb = bomb[:8] + ihdr + chunk(b"IDAT", zlib.compress(b"\0" * (8 << 20), 9)) + \
        chunk(b"IEND", b"")
    assert "64 Mpixel limit" in refused(decode_image, bomb, "real_bomb.png")
    assert PILImage.MAX_IMAGE_PIXELS == max_pixels
    assert ImageFile.LOAD_TRUNCATED_IMAGES == load_truncated
    assert not [w for w in recwarn if issubclass(w.category, PILImage.DecompressionBombWarning)]
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # the filters decode_image set are gone again
        with pytest.raises(PILImage.DecompressionBombWarning):
            PILImage.open(io.BytesIO(jpeg_claiming(10000, 10000)))


def test_load_image_names_the_file_and_texture_falls_back(tmp_path):
    from renderer.scene import Texture

    p = tmp_path / "ok.png"
    p.write_bytes(saved(PILImage.fromarray(RGBA), "PNG"))
    img = load_image(p)
    assert img.name == "ok.png" and np.array_equal(img.pixels, flip(RGBA))
    (tmp_path / "cut.png").write_bytes(p.read_bytes()[:100])
    tex = Texture(image=str(tmp_path / "cut.png"))
    assert tex.resolve() is imaging.placeholder()
    assert "cut.png" in tex.error and "truncated" in tex.error and "\n" not in tex.error


# Image, fit_max_size, placeholder -----------------------------------------------------------------
def test_image_freezes_a_copy_and_checks_its_pixels():
    a = np.zeros((2, 3, 3), np.uint8)
    img = imaging.Image(a, "x")
    assert a.flags.writeable and not img.pixels.flags.writeable
    a[:] = 9
    assert img.pixels.max() == 0
    for bad in (np.zeros((2, 3), np.uint8), np.zeros((2, 3, 2), np.uint8),
                np.zeros((2, 3, 3), np.float32), np.zeros((0, 3, 3), np.uint8), [[1]]):
        with pytest.raises(ValueError, match="Image x: pixels must be"):
            imaging.Image(bad, "x")


def test_fit_max_size():
    img = imaging.Image(np.full((100, 300, 4), (77, 1, 254, 255), np.uint8), "wide.png",
                        "PNG 300x100, RGBA")
    assert imaging.fit_max_size(img, 300) is img
    small = imaging.fit_max_size(img, 64)
    assert (small.width, small.height, small.channels) == (64, 21, 4)
    assert (small.pixels == (77, 1, 254, 255)).all() and not small.pixels.flags.writeable
    assert small.warnings == ("300x100 is larger than the maximum texture size 64; "
                              "scaled down to 64x21",)
    assert small.source_format == img.source_format and small.name == "wide.png"
    tall = imaging.fit_max_size(imaging.Image(np.zeros((5000, 3, 3), np.uint8)), 1024)
    assert (tall.width, tall.height) == (1, 1024)
    for bad in (0, -1, 2.5, True, "64"):
        with pytest.raises(ValueError, match="max_size"):
            imaging.fit_max_size(img, bad)


def test_placeholder_is_a_magenta_and_black_checker():
    p = imaging.placeholder()
    assert (p.width, p.height, p.channels) == (64, 64, 3) and not p.pixels.flags.writeable
    colours = {tuple(c) for c in p.pixels.reshape(-1, 3).tolist()}
    assert colours == {(255, 0, 255), (0, 0, 0)}
    assert tuple(p.pixels[0, 0]) != tuple(p.pixels[0, 8]) and tuple(p.pixels[0, 0]) == tuple(
        p.pixels[8, 8])


# built-in images -------------------------------------------------------------------------------
@pytest.mark.parametrize("name", list(imaging.BUILTIN_IMAGES))
def test_builtins_are_power_of_two_read_only_and_deterministic(name):
    img = imaging.builtin_image(name)
    assert img.name == name and img.source_format == "built in"
    for side in (img.width, img.height):
        assert side & (side - 1) == 0
    assert not img.pixels.flags.writeable and imaging.builtin_image(name) is img
    assert np.array_equal(procedural._MAKERS[name](), img.pixels)  # made again: the same
    assert "\n" not in imaging.BUILTIN_IMAGES[name]
    assert len({tuple(c) for c in img.pixels.reshape(-1, img.channels)[::7].tolist()}) > 1


def test_builtin_contents():
    chk = imaging.builtin_image("checkerboard").pixels
    assert chk[0, 0].tolist() == [0, 0, 0] and chk[0, 8].tolist() == [255] * 3
    assert chk[8, 0].tolist() == [255] * 3 and chk[8, 8].tolist() == [0, 0, 0]
    grad = imaging.builtin_image("gradient").pixels
    t, s = np.mgrid[0:256, 0:256]
    assert np.array_equal(grad[..., 0], s) and np.array_equal(grad[..., 1], t)
    assert grad[..., 2].max() == 0
    fine = imaging.mipmap_chain(imaging.builtin_image("fine_checker").pixels)
    assert fine[0][0, 0, 0] != fine[0][0, 1, 0] and (fine[1] == 128).all()
    decal = imaging.builtin_image("decal")
    a = decal.pixels[..., 3]
    assert decal.format == "rgba" and a[0, 0] == 0 and a[64, 64] == 255 and (a == 128).any()


def test_uv_grid_cells_labels_and_directions():
    px = imaging.builtin_image("uv_grid").pixels.astype(int)
    red, green = (px == (220, 0, 0)).all(axis=2), (px == (0, 150, 0)).all(axis=2)
    ink = px.sum(axis=2) < 250  # the label's dark (antialiased) text
    cells = {}
    for ri in range(8):
        for ci in range(8):
            cell = np.s_[ri * 32:(ri + 1) * 32, ci * 32:(ci + 1) * 32]
            r, g = red[cell], green[cell]
            rows, cols = np.nonzero(r)
            assert rows.max() < 8 and cols.max() - cols.min() > 20  # +s along the bottom edge
            lo, hi = cols.min(), cols.max()
            assert r[:, hi - 4:hi + 1].sum() > r[:, lo:lo + 5].sum() + 8  # its head is at +s
            rows, cols = np.nonzero(g)
            assert cols.max() < 8 and rows.max() - rows.min() > 20  # +t up the left edge
            lo, hi = rows.min(), rows.max()
            assert g[hi - 4:hi + 1].sum() > g[lo:lo + 5].sum() + 8  # its head is at +t
            assert ink[cell][8:24, 8:28].sum() > 10  # a label in the middle
            cells[ri, ci] = ink[cell][8:24, 8:28]
    labels = {k: v.tobytes() for k, v in cells.items()}
    assert len(set(labels.values())) == 64  # A1..H8 all different


def test_mip_test_levels_look_different():
    levels = imaging.mipmap_chain(imaging.builtin_image("mip_test").pixels)
    assert [lv.shape[:2] for lv in levels] == [(16, 16), (8, 8), (4, 4), (2, 2), (1, 1)]
    for fine, coarse in zip(levels[:-1], levels[1:], strict=True):
        up = np.kron(coarse, np.ones((2, 2, 1), np.uint8))
        assert np.abs(up.astype(int) - fine).max() > 30  # each level loses visible detail
    assert len({tuple(c) for c in levels[3].reshape(-1, 3).tolist()}) == 4  # the quadrants


def test_unknown_builtin():
    with pytest.raises(ImageError, match="no built-in image 'nope' \\(known: checkerboard"):
        imaging.builtin_image("nope")


# mipmaps ---------------------------------------------------------------------------------------
def test_nearest_power_is_glus_rule():
    table = {1: 1, 2: 2, 3: 4, 4: 4, 5: 4, 6: 8, 7: 8, 11: 8, 12: 16, 23: 16, 24: 32, 60: 64,
             95: 64, 96: 128, 100: 128, 255: 256, 257: 256, 383: 256, 384: 512}
    assert {n: mm.nearest_power(n) for n in table} == table
    for bad in (0, -3, 1.5, True):
        with pytest.raises(ValueError, match="nearest_power"):
            mm.nearest_power(bad)


def test_sizes_and_the_proxy_halving():
    assert imaging.level_sizes(100, 60) == [(128, 64), (64, 32), (32, 16), (16, 8), (8, 4),
                                            (4, 2), (2, 1), (1, 1)]
    assert imaging.level_sizes(1, 7) == [(1, 8), (1, 4), (1, 2), (1, 1)]
    assert imaging.level_sizes(1, 1) == [(1, 1)]
    assert imaging.glu_size(5000, 100, max_size=2048) == (2048, 64)
    assert imaging.glu_size(3000, 1, max_size=1024) == (1024, 1)
    chain = imaging.mipmap_chain(np.zeros((100, 5000, 3), np.uint8), max_size=1024)
    assert [lv.shape[1::-1] for lv in chain] == imaging.level_sizes(5000, 100, 1024)
    with pytest.raises(ValueError, match="max_size"):
        imaging.glu_size(4, 4, max_size=0)


def test_box_levels_by_hand():
    a = np.array([[10, 20, 0, 255], [30, 41, 255, 255], [1, 2, 3, 4], [5, 6, 7, 9]],
                 np.uint8)[..., None]
    chain = imaging.mipmap_chain(a)
    assert chain[0] is not a and np.array_equal(chain[0], a)
    # (a + b + c + d + 2) // 4: 103 // 4, 767 // 4, 16 // 4, 25 // 4
    assert chain[1][..., 0].tolist() == [[25, 191], [4, 6]]
    assert chain[2][..., 0].tolist() == [[57]]  # 228 // 4
    col = imaging.mipmap_chain(np.array([1, 2, 4, 7], np.uint8).reshape(4, 1, 1))
    assert [lv.reshape(-1).tolist() for lv in col] == [[1, 2, 4, 7], [1, 5], [3]]  # (a+b)//2
    row = imaging.mipmap_chain(np.array([[[9, 0], [8, 255], [0, 0], [1, 1]]], np.uint8))
    assert [lv.reshape(-1, 2).tolist() for lv in row] == [[[9, 0], [8, 255], [0, 0], [1, 1]],
                                                          [[8, 127], [0, 0]], [[4, 63]]]
    wide = imaging.mipmap_chain(np.arange(8, dtype=np.uint8).reshape(2, 4, 1) * 30)
    assert [lv[..., 0].tolist() for lv in wide] == [[[0, 30, 60, 90], [120, 150, 180, 210]],
                                                    [[(0 + 30 + 120 + 150 + 2) // 4,
                                                      (60 + 90 + 180 + 210 + 2) // 4]],
                                                    [[(75 + 135) // 2]]]
    assert all(not lv.flags.writeable for lv in chain + col + row + wide)


def test_non_power_of_two_is_scaled_as_glu_does():
    px = np.array([[[10], [100], [200]]], np.uint8)  # 3x1 -> 4x1, boxes 0.75 texels wide
    # (10*.25 + 100*.5) / .75 = 70, (100*.5 + 200*.25) / .75 = 133.3 -> 133: truncated
    assert imaging.mipmap_chain(px, exact=False)[0].reshape(-1).tolist() == [10, 70, 133, 200]
    # GLU itself clamps the row index so the only row's box is empty: all zero
    assert imaging.mipmap_chain(px)[0].reshape(-1).tolist() == [0, 0, 0, 0]
    img = RNG.integers(0, 256, (64, 100, 4), dtype=np.uint8)  # a power-of-two height
    glu, fixed = imaging.mipmap_chain(img)[0], imaging.mipmap_chain(img, exact=False)[0]
    assert glu.shape == (64, 128, 4) and (glu[-1] == 0).all() and (fixed[-1] > 0).any()
    assert np.array_equal(glu[:-1], fixed[:-1])
    flat = imaging.mipmap_chain(np.full((60, 100, 3), 255, np.uint8))
    assert [lv.shape for lv in flat][:2] == [(64, 128, 3), (32, 64, 3)]
    assert all((lv == 255).all() for lv in flat)
    down = imaging.mipmap_chain(np.full((5, 5, 3), 200, np.uint8))[0]  # 5x5 -> 4x4
    assert down.shape == (4, 4, 3) and (down == 200).all()


@pytest.mark.parametrize("filt", ["bilinear", "bicubic", "lanczos"])
def test_pillow_filters(filt):
    img = RNG.integers(0, 256, (60, 100, 4), dtype=np.uint8)
    chain = imaging.mipmap_chain(img, filt)
    assert [lv.shape[1::-1] for lv in chain] == imaging.level_sizes(100, 60)
    assert all(lv.dtype == np.uint8 and lv.shape[2] == 4 for lv in chain)
    flat = imaging.mipmap_chain(np.full((16, 8, 1), 93, np.uint8), filt)
    assert [lv.shape for lv in flat][-1] == (1, 1, 1) and all((lv == 93).all() for lv in flat)
    assert not np.array_equal(chain[1], imaging.mipmap_chain(img)[1])


def test_mipmap_chain_refuses_bad_input():
    for bad, what in ((np.zeros((4, 4), np.uint8), "pixels"), (np.zeros((4, 4, 5), np.uint8),
                                                             "pixels"),
                      (np.zeros((4, 4, 3), np.float32), "pixels"), ([[[1, 2, 3]]], "pixels")):
        with pytest.raises(ValueError, match=f"mipmap_chain: {what}"):
            imaging.mipmap_chain(bad)
    with pytest.raises(ValueError, match="mipmap_chain: filter must be one of box"):
        imaging.mipmap_chain(np.zeros((2, 2, 3), np.uint8), "nearest")


def test_level_tint_colors_are_distinct_and_saturated():
    c = imaging.level_tint_colors(15)
    assert c.shape == (15, 3) and c.dtype == np.uint8 and not c.flags.writeable
    assert c[:3].tolist() == [[255, 0, 0], [0, 255, 0], [0, 0, 255]]
    assert len({tuple(x) for x in c.tolist()}) == 15
    assert (c.max(axis=1) == 255).all() and (c.min(axis=1) == 0).all()
    d = np.abs(c[:, None, :].astype(int) - c[None, :, :]).sum(axis=2)
    assert d[~np.eye(15, dtype=bool)].min() >= 60
    # neighbouring levels meet on screen: their colours differ in at least two channels fully
    # (a 2048 x 2048 texture has 12 levels)
    c12 = imaging.level_tint_colors(12).astype(int)
    assert np.abs(np.diff(c12, axis=0)).sum(axis=1).min() >= 500
    assert imaging.level_tint_colors(0).shape == (0, 3)
    assert len({tuple(x) for x in imaging.level_tint_colors(64).tolist()}) == 64
    with pytest.raises(ValueError, match="level_tint_colors"):
        imaging.level_tint_colors(-1)
