"""Check mutated scene files (``scene_mutations.mutants``): each loads, and then saves and loads
again equal, or is refused with one ``SceneFormatError`` line starting with the file name and
under 400 characters; never another exception, never more than ``SLOW_SECONDS`` for one file.

Each file is checked in a daemon worker thread joined with a deadline, so that a hang is counted
(and reported) instead of stopping the run."""

from __future__ import annotations

import threading
import time
from pathlib import Path

from scene_mutations import mutants

from renderer.scene import SceneFormatError, dumps, load_scene, save_scene

__all__ = ["SLOW_SECONDS", "HANG_SECONDS", "run_fuzz", "report", "assert_clean"]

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
