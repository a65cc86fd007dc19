"""The limits Frustum sets on what a scene may ask of the machine.

A scene file is data from anywhere, and a few kilobytes of it can describe a graph that would
take terabytes to draw: a DAG whose nodes each use the one below twice has ``2**n`` paths
after ``n`` levels, and every path is an instance with its own world matrix.  These limits
refuse such a file (or such an edit) up front with a message that names the node and the
limit, instead of exhausting memory or hanging.  They are far above what the course's scenes
or the benchmarks need (S1 has 10,001 instances).

============================  ==========  ======================================================
name                          value       what it bounds
============================  ==========  ======================================================
``MAX_SCENE_FILE_BYTES``      256 MiB     the size of a scene file that is read
``MAX_NODES``                 1,000,000   nodes in one scene file
``MAX_PATHS``                 1,000,000   paths from the root to one node (its instances), and
                                          instances in the whole scene
============================  ==========  ======================================================

JSON nested deeper than the parser's recursion limit is refused as "nested too deeply".
Primitive parameters (vertices per primitive) and mesh files (file size, decompressed size,
regular files only) have their own limits in ``renderer.geometry``.
"""

from __future__ import annotations

__all__ = ["MAX_SCENE_FILE_BYTES", "MAX_NODES", "MAX_PATHS"]

MAX_SCENE_FILE_BYTES = 256 * 1024 * 1024
MAX_NODES = 1_000_000
MAX_PATHS = 1_000_000
