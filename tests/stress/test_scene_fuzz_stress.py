"""2,500 mutated scene files: each loads (and saves and loads again equal) or is refused in one
line starting with the file name, none in more than 2 s.  Prints the numbers."""

import pytest
from scene_fuzz import assert_clean, report, run_fuzz


@pytest.mark.timeout(3600)
def test_two_thousand_five_hundred_mutated_scene_files(tmp_path):
    r = run_fuzz(tmp_path, 2500, seed=20261213)
    print(report("stress scene fuzz", r))
    assert r["tried"] == 2500 and r["loaded"] > 100 and r["refused"] > 1000
    assert_clean(r)
