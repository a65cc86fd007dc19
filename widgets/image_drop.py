"""Setting a texture's image from a file: the file dialog's filter, and image files dropped on
a node (in the scene tree or the viewport).

A file dropped on a ``Texture`` node becomes its image; dropped on a ``Geometry`` it becomes
the image of the geometry's own texture, which is created if there is none.  A new own texture
starts as a copy of the texture in scope (``texture_in_scope``: the nearest Texture node above
the geometry on its path), and only the image is replaced: in OpenGL glTexEnv, glTexGen and the
texture matrix are texture-unit state that binding another texture keeps, so the geometry keeps
its env mode, texgen and matrix.  With no texture in scope it starts from OpenGL's defaults.  Either is one
undo step through the ``SceneEditor``; a file that is not an image (by its suffix, or because
it does not decode) is refused with a one-line ``ValueError`` and nothing changes.  Meshes and
scene files are not ours: the main window imports or opens them (``window_file``).

A file drop is always a copy (``accept_copy``): the drag source is told ``CopyAction``, never
``MoveAction``, so a file manager never deletes the user's file, and a refused drop is ignored
(the source is told nothing was done).  One image per drop: of several files the first is used
and the status line says the others were not (``extra_files_note``).
"""

from __future__ import annotations

import os

from PySide6.QtCore import Qt

from renderer.geometry.files import IMAGE_SUFFIXES, MESH_SUFFIXES
from renderer.scene import Texture
from renderer.scene.copy import copy_texture

from .busy import busy

__all__ = ["IMAGE_SUFFIXES", "IMAGE_FILTER", "dropped_file", "window_file", "set_image_of",
           "image_target", "DIALOG_SUFFIXES", "texture_in_scope", "new_own_texture", "accept_copy",
           "extra_files_note"]

# the file dialog offers the course's formats first; a drop takes every suffix the renderer
# knows as an image (renderer.geometry.files), and decoding says whether the file really is one
DIALOG_SUFFIXES = (".png", ".jpg", ".jpeg", ".bmp", ".tga", ".gif")
IMAGE_FILTER = ("Images (" + " ".join(f"*{s}" for s in DIALOG_SUFFIXES) + ");;"
                "All images (" + " ".join(f"*{s}" for s in IMAGE_SUFFIXES) + ");;All files (*)")


def window_file(path: str) -> bool:
    """Whether the main window takes ``path`` itself when dropped (a mesh to import, a scene)."""
    return os.path.splitext(path)[1].lower() in tuple(MESH_SUFFIXES) + (".json",)


def dropped_file(mime) -> str | None:
    """The local file a drag carries for a node (the first one), or None: no file, or one the
    main window opens or imports instead (``window_file``)."""
    if mime is None or not mime.hasUrls():
        return None
    files = [u.toLocalFile() for u in mime.urls() if u.isLocalFile()]
    if not files or window_file(files[0]):
        return None
    return files[0]


def accept_copy(event) -> bool:
    """Accept drag or drop ``event`` as a copy (never a move, which would delete the source's
    file); ignore it and return False when the source does not offer copying."""
    if not event.possibleActions() & Qt.CopyAction:
        event.ignore()
        return False
    event.setDropAction(Qt.CopyAction)
    event.accept()
    return True


def extra_files_note(mime) -> str:
    """"" for a one-file drop; else one clause saying only the first file was used."""
    files = [u for u in mime.urls() if u.isLocalFile()] if mime is not None and mime.hasUrls() else []
    if len(files) < 2:
        return ""
    more = len(files) - 1
    return (f" (one image per drop: used {os.path.basename(files[0].toLocalFile())}, "
            f"not the other {more} file{'s' if more > 1 else ''})")


def image_target(node) -> bool:
    """Whether an image can be dropped on ``node`` (a texture, or a geometry for its own)."""
    return node is not None and node.kind in ("texture", "geometry")


def _check_image_file(path: str) -> None:
    name = os.path.basename(path) or path
    if os.path.splitext(path)[1].lower() not in IMAGE_SUFFIXES:
        raise ValueError(f"{name} is not an image: drop a PNG, JPEG, BMP, TGA or GIF file")


def texture_in_scope(scope) -> Texture | None:
    """The Texture node nearest above the last node of ``scope`` (its path, root first), or
    None; the geometry's own texture is not looked at."""
    for anc in reversed(tuple(scope or ())[:-1]):
        if getattr(anc, "kind", None) == "texture":
            return anc
    return None


def new_own_texture(geometry, scope=None) -> Texture:
    """A new own texture for ``geometry``: a copy of the texture in ``scope`` (the geometry's
    path, root first; every field and the image), or OpenGL's defaults when none is."""
    inherited = texture_in_scope(scope)
    tex = Texture(f"{geometry.name} texture") if inherited is None else copy_texture(inherited)
    tex.name = f"{geometry.name} texture"
    return tex


def set_image_of(editor, node, path: str, scope=None) -> str:
    """Make the image file ``path`` the image of ``node`` (a Texture, or a Geometry's own
    texture, created if needed from the texture in ``scope``, the geometry's path, root first)
    as one undo step; return what was done, for the status bar.
    Raises ``ValueError`` (one line) when refused; then nothing has changed."""
    if not image_target(node):
        kind = getattr(node, "kind", "nothing").replace("_", " ")
        raise ValueError(f"an image can be dropped on a texture or a geometry, not on a {kind}")
    _check_image_file(path)
    name = os.path.basename(path)
    if node.kind == "texture":
        with busy():  # reading and decoding a large file takes seconds
            editor.edit(node, lambda t: t.set_image(path), f"Set {node.name} image {name}")
        return f"{node.name} now uses {name}"

    def change(g):
        tex = g.texture
        if tex is None:
            tex = new_own_texture(g, scope)
            tex.set_image(path)  # refused here: the geometry never gets the texture
            g.texture = tex
        else:
            tex.set_image(path)

    had = node.texture is not None
    with busy():
        editor.edit(node, change, f"Set {node.name} texture image {name}" if had
                    else f"Give {node.name} its own texture {name}")
    return f"{node.name}'s own texture now uses {name}"
