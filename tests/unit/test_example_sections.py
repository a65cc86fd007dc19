"""Issue 8 item 22: each example names the course section (and figure) it comes from."""

import pathlib
import re
import subprocess
import sys

import pytest

from renderer.examples import EXAMPLES

COURSE = pathlib.Path("/work/shared/seeds/000_e77c1d945ed2620e.txt")
ROOT = pathlib.Path(__file__).parents[2]


@pytest.fixture(scope="module")
def course():
    if not COURSE.exists():
        pytest.skip("the course text is not on this machine")
    return COURSE.read_text(encoding="utf-8")


@pytest.mark.parametrize("key", sorted(EXAMPLES))
def test_every_example_names_a_section_heading_and_figure_of_the_course(key, course):
    ex = EXAMPLES[key]
    title, builder = ex  # the old (title, builder) unpacking still works
    assert title == ex.title and builder is ex.builder and callable(builder)
    assert ex.section and re.match(r"\d+(\.\d+)+ \S", ex.section)
    headings = {ln.lstrip("#").strip() for ln in course.splitlines() if ln.startswith("#")}
    assert ex.section in headings, ex.section  # a heading of the course, number and title
    if ex.figure:
        num = re.fullmatch(r"figure (\d+\.\d+)([a-z]?)", ex.figure)
        assert num, ex.figure
        caption = re.search(rf"^Figure {re.escape(num[1])}:(.*)$", course, re.M)
        assert caption, ex.figure
        if num[2]:
            assert f"({num[2]})" in caption[1] or f"({num[2]})" in course
    assert ex.course_name and ex.course_name in course
    assert ex.section in ex.where and ex.figure in ex.where


def test_frustum_examples_prints_each_section():
    out = subprocess.run([sys.executable, "-m", "app.cli", "examples"], capture_output=True,
                         text=True, cwd=ROOT, timeout=120)
    assert out.returncode == 0, out.stderr
    for key, ex in EXAMPLES.items():
        line = next(ln for ln in out.stdout.splitlines() if ln.startswith(f"example:{key} "))
        assert ex.section in line and ex.title in line
