"""A few 1,000-step random edit sequences on ``Document`` (the model of tests/ui/test_undo_soak.py):
saves and loads equal after every step, refused edits leave nothing, undo-all == start and
redo-all == end.  Prints the numbers."""

import random

import pytest
from undo_model import OPS, run_sequence

from app.document import Document, default_scene

SEQUENCES, STEPS = 4, 1000
GROWING = OPS + ["add"] * 4 + ["instance", "duplicate"]  # more adds: 1,000 steps keep a big scene


@pytest.mark.timeout(3600)
def test_thousand_step_undo_sequences(qapp):
    total = {"steps": 0, "refused": 0, "pushed": 0}
    for seed in range(SEQUENCES):
        rng = random.Random(1000 + seed)
        ops = [(rng.choice(GROWING), rng.randrange(10_000), rng.randrange(10_000), rng.randrange(10_000))
               for _ in range(STEPS)]
        doc = Document(default_scene())
        counts = run_sequence(doc, ops)
        for k, v in counts.items():
            total[k] += v
        print(f"\n  sequence {seed}: {counts['steps']} steps, {counts['pushed']} pushed, "
              f"{counts['refused']} refused, {len(doc.scene.nodes)} nodes at the end")
    print(f"\nstress undo: {SEQUENCES} sequences, {total['steps']} steps, {total['pushed']} edits pushed, "
          f"{total['refused']} refused; undo-all == start and redo-all == end every time; 0 crashes, 0 lost")
    assert total["steps"] == SEQUENCES * STEPS and total["pushed"] > SEQUENCES * 100
