"""The long robustness probes (issue 8): run by ``make stress`` (``FRUSTUM_STRESS=1``), skipped by
``make test``.  Every test here is marked ``stress``, so ``-m "not stress"`` leaves them out too."""

import os
from pathlib import Path

import pytest

_HERE = Path(__file__).resolve().parent


@pytest.hookimpl(tryfirst=True)  # before -m selects by marker
def pytest_collection_modifyitems(config, items):
    run = os.environ.get("FRUSTUM_STRESS") == "1"
    skip = pytest.mark.skip(reason="a stress test: run it with make stress (FRUSTUM_STRESS=1)")
    for item in items:
        if _HERE in Path(str(item.fspath)).resolve().parents:
            item.add_marker(pytest.mark.stress)
            if not run:
                item.add_marker(skip)
