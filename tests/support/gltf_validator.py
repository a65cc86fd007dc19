"""Run the Khronos glTF validator (tests/tools/validate_gltf.mjs, npm gltf-validator) on files.

The validator is part of the test setup (``make setup`` installs node, npm and the pinned
package into tests/tools/node_modules), so a machine without it FAILS these tests with the
command that installs it, rather than skipping them: a skipped validation would pass silently.
"""

from __future__ import annotations

import json
import shutil
import subprocess
from pathlib import Path

import pytest

TOOLS = Path(__file__).resolve().parents[1] / "tools"
SCRIPT = TOOLS / "validate_gltf.mjs"
PACKAGE = TOOLS / "node_modules" / "gltf-validator"


def validate(paths) -> dict[str, dict]:
    """The validator's report summary (``errors``, ``warnings``, ``messages`` ...) per file."""
    node = shutil.which("node")
    if node is None:
        pytest.fail("node is not installed: run `make setup` (it installs nodejs and npm)")
    if not PACKAGE.is_dir():
        pytest.fail(f"the glTF validator is not installed in {PACKAGE.parent}: run `make setup` "
                    "(or `cd tests/tools && npm ci`)")
    files = [str(p) for p in paths]
    run = subprocess.run([node, str(SCRIPT), *files], capture_output=True, text=True, timeout=300)
    if run.returncode not in (0, 1):
        pytest.fail(f"the validator failed to run (status {run.returncode}): {run.stdout[-500:]} "
                    f"{run.stderr[-500:]}")
    out = {}
    for line in run.stdout.splitlines():
        r = json.loads(line)
        out[r["file"]] = r
    assert sorted(out) == sorted(files), run.stdout[-500:]
    return out
