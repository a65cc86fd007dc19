"""Shader programs compiled per feature key, with their uniform locations looked up once.

The GLSL sources live in ``shaders/``; ``#include "file"`` is expanded here, each
``#pragma frustum POINT`` line of a skeleton is replaced by the chunks (``shaders/chunks``) the
key's features put at that point (``ProgramKey.chunks``), and the key's defines (every
feature's, with the defaults of those that are off) are prepended after ``#version 330 core``.
A compile or link error raises ``ShaderError`` with the driver's log and the key, never a silent black frame.
"""

from __future__ import annotations

from functools import cache
from importlib import resources

from OpenGL import GL

__all__ = ["Program", "ProgramCache", "ShaderError", "compose"]


class ShaderError(RuntimeError):
    pass


@cache
def _source(name: str) -> str:
    text = resources.files("renderer.gl").joinpath("shaders", name).read_text(encoding="utf-8")
    out = []
    for line in text.splitlines():
        s = line.strip()
        if s.startswith("#include"):
            out.append(_source(s.split('"')[1]))
        else:
            out.append(line)
    return "\n".join(out)


def compose(name: str, chunks: dict[str, list[str]] | None = None) -> str:
    """The skeleton ``name`` with the chunks of each ``#pragma frustum POINT`` line in place."""
    out = []
    for line in _source(name).splitlines():
        s = line.strip()
        if s.startswith("#pragma frustum"):
            point = s.split()[2]
            for file in (chunks or {}).get(point, ()):
                out.append(f"// --- {point}: {file}")
                out.append(_source("chunks/" + file))
        else:
            out.append(line)
    return "\n".join(out)


def _compile(kind, source: str, label: str) -> int:
    sh = GL.glCreateShader(kind)
    GL.glShaderSource(sh, source)
    GL.glCompileShader(sh)
    if not GL.glGetShaderiv(sh, GL.GL_COMPILE_STATUS):
        log = GL.glGetShaderInfoLog(sh)
        GL.glDeleteShader(sh)
        log = log.decode(errors="replace") if isinstance(log, bytes) else str(log)
        raise ShaderError(f"{label} failed to compile: {log.strip()}")
    return sh


class Program:
    """A linked program and its active uniforms' locations."""

    def __init__(self, vert: str, frag: str, defines: dict[str, int], label: str, chunks=None):
        head = "#version 330 core\n" + "".join(f"#define {k} {v}\n" for k, v in defines.items())
        vs = _compile(GL.GL_VERTEX_SHADER, head + compose(vert, chunks), f"{label} vertex shader")
        fs = _compile(GL.GL_FRAGMENT_SHADER, head + compose(frag, chunks), f"{label} fragment shader")
        prog = GL.glCreateProgram()
        GL.glAttachShader(prog, vs)
        GL.glAttachShader(prog, fs)
        GL.glLinkProgram(prog)
        GL.glDeleteShader(vs)
        GL.glDeleteShader(fs)
        if not GL.glGetProgramiv(prog, GL.GL_LINK_STATUS):
            log = GL.glGetProgramInfoLog(prog)
            GL.glDeleteProgram(prog)
            raise ShaderError(f"{label} failed to link: {log}")
        self.id = prog
        self.label = label
        self.uniforms: dict[str, int] = {}
        for i in range(int(GL.glGetProgramiv(prog, GL.GL_ACTIVE_UNIFORMS))):
            name, _size, _type = GL.glGetActiveUniform(prog, i)
            name = name.decode() if isinstance(name, bytes) else name
            base = name[:-3] if name.endswith("[0]") else name
            self.uniforms[base] = GL.glGetUniformLocation(prog, base)
        self.frame_set = -1  # the frame whose view/projection were last set (Renderer's use)

    def loc(self, name: str) -> int:
        """Location of an active uniform, or -1 when the compiler removed it."""
        return self.uniforms.get(name, -1)

    def delete(self) -> None:
        if self.id:
            GL.glDeleteProgram(self.id)
            self.id = 0


class ProgramCache:
    def __init__(self):
        self._programs: dict = {}

    def get(self, key, vert="scene.vert", frag="scene.frag") -> Program:
        p = self._programs.get((key, vert, frag))
        if p is None:
            chunks = key.chunks() if hasattr(key, "chunks") else None
            p = self._programs[(key, vert, frag)] = Program(vert, frag, key.defines(), repr(key), chunks)
        return p

    def __len__(self) -> int:
        return len(self._programs)

    def delete_all(self) -> None:
        for p in self._programs.values():
            p.delete()
        self._programs.clear()
