"""A process killed with SIGKILL in the middle of saving a scene (the kill tests share it)."""

import signal
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
BIG_NODES = 4001  # what the killed process saves: a root and 4,000 cubes

_SAVER = """
import sys
from renderer.scene import Geometry, Group, Scene, save_scene
root = Group("Root")
for i in range(4000):
    root.add_child(Geometry("cube", f"Cube {i}"))
s = Scene(root)
print("ready", flush=True)
while True:
    save_scene(s, sys.argv[1])
"""


def kill_while_saving(path, after: float) -> None:
    """Start a process that saves a 4,001-node scene to ``path`` over and over, and ``kill -9``
    it ``after`` seconds into that."""
    proc = subprocess.Popen([sys.executable, "-c", _SAVER, str(path)], cwd=ROOT, stdout=subprocess.PIPE)
    try:
        assert proc.stdout.readline().strip() == b"ready"
        time.sleep(after)
        proc.send_signal(signal.SIGKILL)
        proc.wait()
    finally:
        proc.stdout.close()
