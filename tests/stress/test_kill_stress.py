"""100 kill -9s of a process in the middle of saving: after each one the file loads as the old
scene or the new one, and the next save leaves no temporary file behind.  Prints the numbers."""

import pytest
from kill_saver import BIG_NODES, kill_while_saving

from renderer.scene import Geometry, Group, Light, Scene, load_scene, save_scene

KILLS = 100



def _small():
    return Scene(Group("Root", children=[Light(), Geometry("cube", "A")]))  # 3 nodes


@pytest.mark.timeout(3600)
def test_a_hundred_kill_9s_during_saves(tmp_path):
    p = tmp_path / "s.json"
    save_scene(_small(), p)
    old = new = orphans = 0
    for k in range(KILLS):
        kill_while_saving(p, 0.01 + 0.6 * ((k * 37) % 100) / 100)  # spread over the phases of a save
        n = len(load_scene(p).nodes)  # always a whole file
        assert n in (3, BIG_NODES), f"kill {k}: a file of {n} nodes"
        old += n == 3
        new += n == BIG_NODES
        orphans += sum(1 for x in tmp_path.iterdir() if x.name != "s.json")
        save_scene(_small(), p)  # the next save removes the killed one's temporary
        assert [x.name for x in tmp_path.iterdir()] == ["s.json"], f"kill {k}: left behind"
        assert len(load_scene(p).nodes) == 3
    print(f"\nstress kills: {KILLS} kill -9s during saves, the file then held the old scene {old} times "
          f"and the new one {new} times, {orphans} temporaries left by the killed saves were removed "
          "by the next save; 0 torn files, 0 lost")
    assert old + new == KILLS and new > 0 and old > 0 and orphans > 0
