"""``frustum ctm``: the F1 report on the command line (issue 11 items 3 and 4)."""

import subprocess
import sys
from pathlib import Path

from renderer.examples import build_example
from renderer.scene import save_scene

ROOT = Path(__file__).resolve().parents[2]


def frustum(*args):
    return subprocess.run([sys.executable, "-m", "app.cli", *args], cwd=ROOT, capture_output=True,
                          text=True, timeout=120)


def test_ctm_prints_3b_as_the_course_message_box_does():
    out = frustum("ctm", "example:3b", "--node", "C = T(P) R(45, y) T(-P): translation (-2.0355, 0, 2.0858)")
    assert out.returncode == 0, out.stderr
    t = out.stdout
    assert "decomposition of M (local): translation [-2.0355, 0.0, 2.0858], rotation 45.000 deg about " \
           "[0.0, 1.0, 0.0]" in t
    assert "[12..15]    -2.0355     0.0000     2.0858     1.0000" in t  # glGetFloatv's order
    assert "Course note (Example 3b)" in t and "-2.74  0.00 -7.21  1.00" in t


def test_ctm_shows_1d_projection_calls_from_a_saved_scene(tmp_path):
    f = tmp_path / "1d.json"
    save_scene(build_example("1d-translate"), f)
    out = frustum("ctm", str(f), "--node", "Sphere", "--aspect", "4/3")
    assert out.returncode == 0, out.stderr
    assert "glOrtho(-1, 2, -1.5, 1.5, -1, 1);\n  glTranslatef(0.5, 0.5, 0);" in out.stdout
    assert "[12..15]     0.0000     0.3333     0.0000     1.0000" in out.stdout
    assert "pre-multiplying the modelview, P (E MV): the same product regrouped" in out.stdout


def test_ctm_bad_input_is_one_line_and_status_2():
    for args in (("example:3b", "--node", "nope"), ("example:3b", "--aspect", "0/0"), ("nofile.json",)):
        out = frustum("ctm", *args)
        assert out.returncode == 2 and out.stdout == ""
        assert len(out.stderr.strip().splitlines()) == 1, out.stderr
