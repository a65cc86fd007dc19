"""Fuzz: ~300 mutated scene files (every built-in example and a few rich scenes, each mutated
deterministically, see ``tests/support/scene_mutations.py``) either load, and then save and load
again equal, or are refused with one ``SceneFormatError`` line that starts with the file name; in
bounded time.  A sample of 20 (half of them files that load) goes through ``frustum render``
too: exit 0 with nothing on stderr (but a warning line for a texture image that cannot be
used), or 2 with one line.

Each file is checked in a worker thread with a deadline (``tests/support/scene_fuzz.py``): one
still running after it is a hang.  The numbers are printed (``pytest -s`` shows them).  ``make
stress`` runs the same check on 2,500 files.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest
from scene_fuzz import assert_clean, report, run_fuzz
from scene_mutations import mutants, sources

from renderer.scene import dumps

ROOT = Path(__file__).resolve().parents[2]
def test_the_sources_are_valid_and_cover_every_example():
    from renderer.examples import EXAMPLES
    from renderer.scene import loads

    srcs = sources()
    assert {f"ex{k}" for k in EXAMPLES} <= set(srcs) and len(srcs) >= len(EXAMPLES) + 2
    for text in srcs.values():
        assert dumps(loads(text)) == text


def test_mutants_are_deterministic_and_varied():
    a = list(mutants(60, seed=3))
    assert a == list(mutants(60, seed=3))
    assert len({data for _, data in a}) >= 57  # nearly every mutant differs (two cuts may meet)
    assert list(mutants(60, seed=4)) != a


@pytest.mark.timeout(300)
def test_three_hundred_mutated_scene_files_load_or_are_refused_in_one_line(tmp_path):
    r = run_fuzz(tmp_path, 300, seed=8)
    print(report("scene fuzz", r))
    assert r["tried"] == 300 and r["loaded"] > 10 and r["refused"] > 100
    assert_clean(r)


def _cli_sample(folder: Path, n: int, seed: int):
    """``n`` mutants, half of them files that load (so that they are rendered) and half refused."""
    from renderer.scene import SceneFormatError, load_scene

    loading, refused = [], []
    for name, data in mutants(300, seed):
        path = folder / name
        path.write_bytes(data)
        try:
            load_scene(path)
            loading.append((name, data))
        except SceneFormatError:
            refused.append((name, data))
        path.unlink()
    half = n // 2
    return loading[:: max(1, len(loading) // half)][:half] + refused[:: max(1, len(refused) // half)][:half]


@pytest.mark.timeout(300)
def test_the_cli_renders_or_refuses_mutated_files_in_one_line(tmp_path):
    sample = _cli_sample(tmp_path, 20, seed=8)
    codes = {0: 0, 2: 0}
    env = {**os.environ, "QT_QPA_PLATFORM": "offscreen"}
    for name, data in sample:
        path = tmp_path / name
        path.write_bytes(data)
        out = tmp_path / "out.png"
        r = subprocess.run([sys.executable, "-m", "app.cli", "render", str(path), "-o", str(out),
                            "--size", "64x48"], cwd=ROOT, capture_output=True, text=True, timeout=120,
                           env=env)
        assert r.returncode in (0, 2), f"{name}: exit {r.returncode}: {r.stderr[-2000:]}"
        assert "Traceback" not in r.stderr, f"{name}: {r.stderr[-2000:]}"
        codes[r.returncode] += 1
        if r.returncode == 2:
            assert len(r.stderr.strip().splitlines()) == 1, f"{name}: {r.stderr[:2000]!r}"
            assert not out.exists()
        else:
            # nothing on stderr but a warning line per texture whose image cannot be used
            assert all(ln.startswith("frustum: warning: ") for ln in r.stderr.splitlines()), \
                f"{name}: {r.stderr[:2000]!r}"
            assert out.stat().st_size > 0
            out.unlink()
    print(f"\ncli fuzz: {len(sample)} files, {codes[0]} rendered, {codes[2]} refused, 0 crashed")
    assert codes[0] >= 5 and codes[2] >= 5
