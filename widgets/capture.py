"""The viewport's pixels as images: ``screenshot`` renders the view the window shows into a
framebuffer of any size (File > Save screenshot), with the same camera, overrides, compare
panes and time; ``opaque_image`` reads a colour buffer as the window shows it."""

from __future__ import annotations

__all__ = ["screenshot", "opaque_image"]

MAX_SIDE = 16384


def opaque_image(img):
    """The colour buffer as the window shows it: RGB, its alpha ignored.  Qt takes a
    framebuffer's pixels as premultiplied; where blending left a pixel's alpha below its
    colour, converting or saving the image would divide by that alpha (washed out, see-through
    screenshots)."""
    from PySide6.QtGui import QImage

    img = img.convertToFormat(QImage.Format_ARGB32_Premultiplied)
    raw = QImage(img.constBits(), img.width(), img.height(), img.bytesPerLine(), QImage.Format_RGB32)
    return raw.convertToFormat(QImage.Format_RGB888)  # (a copy: raw borrows img's memory)


def screenshot(vp, width: int, height: int):
    """Render ``vp``'s current view offscreen at ``width`` x ``height``; returns an opaque
    QImage.  A size out of range or a viewport without a context is a one-line ValueError."""
    from OpenGL import GL
    from PySide6.QtOpenGL import QOpenGLFramebufferObject, QOpenGLFramebufferObjectFormat

    if not (1 <= width <= MAX_SIDE and 1 <= height <= MAX_SIDE):
        raise ValueError(f"screenshot size {width}x{height} must be between 1x1 and "
                         f"{MAX_SIDE}x{MAX_SIDE}")
    if vp.renderer is None:
        raise ValueError(vp.error or "the viewport has no OpenGL context yet")
    vp.makeCurrent()
    fbo = None
    try:
        fmt = QOpenGLFramebufferObjectFormat()
        fmt.setAttachment(QOpenGLFramebufferObject.CombinedDepthStencil)
        fbo = QOpenGLFramebufferObject(width, height, fmt)
        if not fbo.isValid():
            raise ValueError(f"cannot make a {width}x{height} framebuffer")
        fbo.bind()
        GL.glViewport(0, 0, width, height)
        view, proj = vp.view_projection(width / height)
        vp.draw_scene(view, proj, width, height)
        img = opaque_image(fbo.toImage())
    finally:
        if fbo is not None:
            fbo.release()
        vp.doneCurrent()
    vp.update()
    return img
