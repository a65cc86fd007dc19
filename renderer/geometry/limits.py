"""Resource limits for everything geometry builds or reads: one place, documented.

A scene file is untrusted input: it can ask for a primitive, name a mesh file, or carry a mesh
inline.  These numbers bound what any one such request may cost, so that a small file can never
make Frustum allocate gigabytes, unpack an archive bomb or wait forever.  They are checked before
any work is done (``validate_params`` before a primitive is built, ``check_readable`` before a file
is opened), and a request over a limit is a ``ValueError`` naming the thing, its value and the limit.

``MAX_PRIMITIVE_VERTICES``
    Vertices one primitive may have (4 M).  A 2000 x 2000 sphere is fine; a 4096 x 4096 one
    (16.8 M vertices, about 9 GB while building) is refused.
``MAX_MESH_FILE_BYTES``
    Size of a mesh file, and of each file it references (OBJ ``mtllib``/``map_*``, glTF
    ``buffers[].uri``/``images[].uri``): 512 MB.
``MAX_DECOMPRESSED_BYTES``
    What the members of an archive-based mesh (3MF is a zip) may declare as their total
    uncompressed size: 2 GB.  A 2 MB zip that would expand to 4.2 GB is refused before extraction
    (Python's zipfile never inflates a member past its declared size, so the declaration binds).
    The same bound holds for a mesh plus every file it references (a glTF naming one 500 MB
    buffer a hundred times).
``MAX_ARCHIVE_MEMBERS``
    Members in such an archive (10 000): a zip of a million empty files is refused too.
``MAX_MESH_TRIANGLES``
    Triangles one mesh file may make once its scene graph is flattened (16 M; a 512 MB binary
    STL has 10.7 M).  A small glTF or DAE whose nodes instance one mesh a million times is
    refused before the copies are made.
``MAX_MESH_ELEMENTS``
    Vertices plus index elements that the primitives of one mesh file may declare together,
    whatever they draw (points, lines or triangles): 64 M (a 16 M triangle mesh has 48 M
    indices and some 8 M vertices).  Counted from the declared counts before anything is
    decoded, so a 2 kB glTF of 200 point primitives of 5 M vertices each is refused.
``MAX_UNBACKED_BYTES``
    Bytes that a glTF's accessors without a ``bufferView`` (all zeros, so free in the file) may
    add up to: 256 MB, checked before they are made.
``MAX_REFERENCES``
    Files one mesh may reference (256).
"""

from __future__ import annotations

__all__ = [
    "MB",
    "MAX_PRIMITIVE_VERTICES",
    "MAX_MESH_FILE_BYTES",
    "MAX_DECOMPRESSED_BYTES",
    "MAX_ARCHIVE_MEMBERS",
    "MAX_MESH_TRIANGLES",
    "MAX_MESH_ELEMENTS",
    "MAX_UNBACKED_BYTES",
    "MAX_REFERENCES",
]

MB = 1024 * 1024

MAX_PRIMITIVE_VERTICES = 4_000_000
MAX_MESH_FILE_BYTES = 512 * MB
MAX_DECOMPRESSED_BYTES = 2048 * MB
MAX_ARCHIVE_MEMBERS = 10_000
MAX_MESH_TRIANGLES = 16_000_000
MAX_MESH_ELEMENTS = 64_000_000
MAX_UNBACKED_BYTES = 256 * MB
MAX_REFERENCES = 256
