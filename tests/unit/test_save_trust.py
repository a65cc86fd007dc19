"""Saves: atomic, keep the file's identity, clean up after kills, fail in one line.

Regression tests for issue 8's item 5: orphan temporary files after a kill, a saved file that
became mode 0600, a symlink replaced by a file, raw OSErrors from ``save_scene``.
"""

import errno
import os
import stat
import subprocess
import sys
from pathlib import Path

import pytest
from kill_saver import BIG_NODES, kill_while_saving

from renderer.scene import FileWriteError, Geometry, Group, Light, Scene, load_scene, save_scene
from renderer.scene.fileio import clean_orphan_temps

ROOT = Path(__file__).resolve().parents[2]


def _scene(n=3):
    root = Group("Root", children=[Light()])
    for i in range(n):
        root.add_child(Geometry("cube", f"Cube {i}"))
    return Scene(root)


def test_a_saved_file_keeps_its_mode_and_group(tmp_path):
    p = tmp_path / "s.json"
    save_scene(_scene(), p)
    os.chmod(p, 0o640)
    os.chown(p, -1, 100)  # the 'users' group (we run as root in CI; any gid works for root)
    save_scene(_scene(5), p)
    st = os.stat(p)
    assert stat.S_IMODE(st.st_mode) == 0o640 and st.st_gid == 100
    assert len(load_scene(p).nodes) == 7


@pytest.mark.parametrize("umask, mode", [(0o022, 0o644), (0o077, 0o600), (0o002, 0o664)])
def test_a_new_file_honours_the_umask(tmp_path, umask, mode):
    old = os.umask(umask)
    try:
        save_scene(_scene(), tmp_path / "new.json")
    finally:
        os.umask(old)
    assert stat.S_IMODE(os.stat(tmp_path / "new.json").st_mode) == mode


def test_saving_through_a_symlink_writes_the_target(tmp_path):
    real = tmp_path / "real" / "scene.json"
    real.parent.mkdir()
    save_scene(_scene(1), real)
    link = tmp_path / "link.json"
    link.symlink_to(real)
    save_scene(_scene(4), link)
    assert link.is_symlink() and os.readlink(link) == str(real)
    assert len(load_scene(real).nodes) == 6


@pytest.mark.parametrize("target, reason", [
    ("missing/folder/s.json", "the folder does not exist"),
    (".", "it is a folder"),
    ("/proc/frustum-test.json", "cannot save /proc/frustum-test.json"),
    ("", "no file name"),
])
def test_unwritable_targets_are_one_line(tmp_path, target, reason):
    p = target if target.startswith("/") or target == "" else tmp_path / target
    with pytest.raises(FileWriteError) as info:
        save_scene(_scene(), p)
    msg = str(info.value)
    assert reason in msg and "\n" not in msg and isinstance(info.value, ValueError)


def test_a_full_disk_leaves_the_old_file_and_no_temporary(tmp_path, monkeypatch):
    p = tmp_path / "s.json"
    save_scene(_scene(1), p)
    before = p.read_bytes()
    import renderer.scene.fileio as fio

    def full(fd):
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(fio.os, "fsync", full)
    with pytest.raises(FileWriteError, match="the disk is full"):
        save_scene(_scene(9), p)
    assert p.read_bytes() == before and sorted(x.name for x in tmp_path.iterdir()) == ["s.json"]


def test_orphan_temporaries_of_dead_processes_are_removed_by_the_next_save(tmp_path):
    p = tmp_path / "s.json"
    dead = subprocess.Popen([sys.executable, "-c", "pass"])
    dead.wait()
    orphan = tmp_path / f".s.json.{dead.pid}.k2j3.tmp"
    orphan.write_bytes(b"half a file")
    mine = tmp_path / f".s.json.{os.getpid()}.live.tmp"  # a save in progress in this process
    mine.write_bytes(b"")
    other = tmp_path / f".t.json.{dead.pid}.zz.tmp"  # another file's: left alone by this save
    other.write_bytes(b"")
    save_scene(_scene(), p)
    assert not orphan.exists() and mine.exists() and other.exists()
    assert clean_orphan_temps(tmp_path) == 1 and not other.exists()




@pytest.mark.timeout(120)
def test_kill_9_during_saves_never_tears_the_file_and_the_next_save_cleans_up(tmp_path):
    p = tmp_path / "s.json"
    save_scene(_scene(1), p)
    kills = 6
    for k in range(kills):
        kill_while_saving(p, 0.05 + 0.07 * k)
        n = len(load_scene(p).nodes)  # always a whole file: the old one or a new one
        assert n in (3, BIG_NODES)
    save_scene(_scene(2), p)
    assert [x.name for x in tmp_path.iterdir()] == ["s.json"]
