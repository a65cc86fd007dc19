"""Fuzz: ~300 mutated scene files (every built-in example and a few rich scenes, each mutated
deterministically, see ``tests/support/scene_mutations.py``) either load, and then save and load
again equal, or are refused with one ``SceneFormatError`` line that starts with the file name; in
bounded time.  A sample of them goes through ``frustum render`` too (exit 0 or 2, one line).

Each load runs in a worker thread with a deadline: a load still running after it is a hang.  The
numbers are printed (``pytest -s`` shows them).  ``make stress`` runs the same check on 2,500 files.
"""

from __future__ import annotations

import os
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest
from scene_mutations import mutants, sources

from renderer.scene import SceneFormatError, dumps, load_scene, save_scene

ROOT = Path(__file__).resolve().parents[2]
SLOW_SECONDS = 2.0  # one file may take this long (load, save, reload)
HANG_SECONDS = 20.0  # a check still running after this is a hang


def _check_one(path: Path, box: dict) -> None:
    """Load ``path``; if it loads, save it and load it again: the two must be equal."""
    try:
        scene = load_scene(path)
    except SceneFormatError as exc:
        box["refused"] = str(exc)
        return
    except BaseException as exc:  # noqa: BLE001 - classified by the caller
        box["crash"] = f"load: {type(exc).__name__}: {str(exc)[:300]}"
        return
    try:
        first = dumps(scene)
        again = path.with_name(path.stem + ".saved.json")
        save_scene(scene, again)
        second = dumps(load_scene(again))
        again.unlink()
    except BaseException as exc:  # noqa: BLE001
        box["crash"] = f"save/reload: {type(exc).__name__}: {str(exc)[:300]}"
        return
    box["loaded"] = first == second or "differs after save and load"


def run_fuzz(folder: Path, n: int, seed: int) -> dict:
    """Check ``n`` mutants; return the counts and the problems found."""
    out = {"tried": 0, "loaded": 0, "refused": 0, "crashes": [], "hangs": [], "slow": [],
           "bad_messages": [], "lost": [], "slowest": 0.0, "slowest_file": None}
    for name, data in mutants(n, seed):
        path = folder / name
        path.write_bytes(data)
        box: dict = {}
        t0 = time.monotonic()
        worker = threading.Thread(target=_check_one, args=(path, box), daemon=True)
        worker.start()
        worker.join(HANG_SECONDS)
        took = time.monotonic() - t0
        out["tried"] += 1
        if took > out["slowest"]:
            out["slowest"], out["slowest_file"] = took, name
        if worker.is_alive():
            out["hangs"].append(name)
            continue
        if took > SLOW_SECONDS:
            out["slow"].append(f"{name}: {took:.2f} s")
        if "crash" in box:
            out["crashes"].append(f"{name}: {box['crash']}")
        elif "refused" in box:
            msg = box["refused"]
            out["refused"] += 1
            if "\n" in msg or not msg.startswith(str(path)) or len(msg) >= 400:
                out["bad_messages"].append(f"{name}: {msg[:500]!r}")
        elif box.get("loaded") is True:
            out["loaded"] += 1
        else:
            out["lost"].append(f"{name}: {box.get('loaded')}")
        path.unlink()
    return out


def report(what: str, r: dict) -> str:
    return (f"\n{what}: {r['tried']} files tried, {r['loaded']} loaded (and saved and reloaded equal), "
            f"{r['refused']} refused, {len(r['crashes'])} crashed, {len(r['hangs'])} hung, "
            f"{len(r['slow'])} slow (> {SLOW_SECONDS:g} s), {len(r['lost'])} lost data; slowest "
            f"{r['slowest']:.2f} s ({r['slowest_file']})")


def assert_clean(r: dict) -> None:
    assert not r["crashes"], r["crashes"][:20]
    assert not r["hangs"], r["hangs"]
    assert not r["lost"], r["lost"][:20]
    assert not r["bad_messages"], r["bad_messages"][:20]
    assert not r["slow"], r["slow"]
    assert r["slowest"] <= SLOW_SECONDS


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
    assert len({data for _, data in a}) == 60  # every mutant differs
    assert list(mutants(60, seed=4)) != a


@pytest.mark.timeout(300)
def test_three_hundred_mutated_scene_files_load_or_are_refused_in_one_line(tmp_path):
    r = run_fuzz(tmp_path, 300, seed=8)
    print(report("scene fuzz", r))
    assert r["tried"] == 300 and r["loaded"] > 10 and r["refused"] > 100
    assert_clean(r)


def _cli_sample(folder: Path, n: int, seed: int):
    every = list(mutants(300, seed))
    step = max(1, len(every) // n)
    return every[::step][:n]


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
            assert out.stat().st_size > 0
            out.unlink()
    print(f"\ncli fuzz: {len(sample)} files, {codes[0]} rendered, {codes[2]} refused, 0 crashed")
    assert codes[0] >= 1 and codes[2] >= 1
