"""How long opening a big scene file takes: 100,000 nodes in a flat and in a deep graph.

``python -m bench.load [N]`` writes two scene files with N nodes (default 100,000) and times
(best of 3, CPU time of this process) ``load_scene`` on each, plus saving them:

* flat: a root with N/2 transforms (each a translation), each over its own cube;
* deep: a chain of N transforms, each a small translation, with a cube at the bottom.

Issue 8's target: each load under 2 s on this machine.
"""

from __future__ import annotations

import gc
import json
import sys
import tempfile
import time
from pathlib import Path

from renderer.scene import load_scene, save_scene


def _doc(nodes) -> str:
    return json.dumps({"format": "frustum-scene", "version": 1, "root": "root", "nodes": nodes})


def flat(n: int) -> str:
    root = {"id": "root", "kind": "group", "name": "Root", "children": []}
    nodes = [root]
    for i in range(n // 2):
        root["children"].append(f"t{i}")
        nodes.append({"id": f"t{i}", "kind": "transform", "name": f"T{i}",
                      "translation": [i % 100, i // 100, 0], "children": [f"g{i}"]})
        nodes.append({"id": f"g{i}", "kind": "geometry", "name": f"Cube {i}", "primitive": "cube",
                      "params": {"size": 0.5}})
    return _doc(nodes)


def deep(n: int) -> str:
    nodes = [{"id": "root", "kind": "group", "name": "Root", "children": ["t0"]}]
    for i in range(n - 1):
        kid = f"t{i + 1}" if i < n - 2 else "cube"
        nodes.append({"id": f"t{i}", "kind": "transform", "name": f"T{i}", "translation": [0.001, 0, 0],
                      "children": [kid]})
    nodes.append({"id": "cube", "kind": "geometry", "primitive": "cube"})
    return _doc(nodes)


def _best(fn, repeats=3):
    best = float("inf")
    out = None
    for _ in range(repeats):
        out = None  # free the last run's scene before timing the next one
        gc.collect()
        t0 = time.process_time()
        out = fn()
        best = min(best, time.process_time() - t0)
    return best, out


def run(n: int = 100_000) -> dict:
    res = {}
    with tempfile.TemporaryDirectory() as d:
        for name, make in (("flat", flat), ("deep", deep)):
            p = Path(d) / f"{name}.json"
            p.write_text(make(n))
            t_load, scene = _best(lambda p=p: load_scene(p))
            assert len(scene.nodes) >= n
            out = Path(d) / f"{name}-out.json"
            t_save, _ = _best(lambda s=scene, out=out: save_scene(s, out), 1)
            res[name] = {"nodes": len(scene.nodes), "load_s": t_load, "save_s": t_save,
                         "mb": p.stat().st_size / 1e6}
    return res


def main(argv=None) -> None:
    argv = sys.argv[1:] if argv is None else argv
    r = run(int(argv[0]) if argv else 100_000)
    for name, v in r.items():
        print(f"load: {name} {v['nodes']:,} nodes ({v['mb']:.1f} MB): load {v['load_s']:.2f} s "
              f"(target < 2 s), save {v['save_s']:.2f} s")


if __name__ == "__main__":
    main()
