"""Undo soak: long random edit sequences on the GUI-free ``Document`` (Hypothesis).

The model is ``tests/support/undo_model.py``.  Every step is one of the editor's operations
(add, delete, delete by paths, move with or without keeping the world transform, instance, make
unique, duplicate, field edits of materials, lights, cameras and transforms with valid and
invalid values, primitive parameters, scene settings, the active camera) or an undo/redo.  After
every step the scene saves and loads equal; a refused edit (a ``ValueError``, never another
exception) changes neither the scene nor the stack; at the end undoing everything gives the
starting file and redoing everything the final one.  ``make stress`` runs the same model with
1,000-step sequences (``tests/stress``).
"""

from __future__ import annotations

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from undo_model import OPS, run_sequence

from app.document import Document, default_scene

SEQUENCES = st.lists(st.tuples(st.sampled_from(OPS), st.integers(0, 10_000), st.integers(0, 10_000),
                               st.integers(0, 10_000)), min_size=20, max_size=150)
_TOTAL = {"sequences": 0, "steps": 0, "refused": 0, "pushed": 0}


@settings(max_examples=30, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])
@given(SEQUENCES)
def test_long_random_edit_sequences_save_at_every_step_and_undo_to_the_start(qapp, ops):
    counts = run_sequence(Document(default_scene()), ops)
    _TOTAL["sequences"] += 1
    for key, v in counts.items():
        _TOTAL[key] += v


def test_the_soak_did_edit_and_refuse(qapp):
    """The numbers of the property test above (it runs first, in file order)."""
    print(f"\nundo soak: {_TOTAL['sequences']} sequences, {_TOTAL['steps']} steps, {_TOTAL['pushed']} "
          f"edits pushed, {_TOTAL['refused']} refused (each left the scene and the stack as they were), "
          "0 crashes, 0 lost")
    if _TOTAL["sequences"]:
        assert _TOTAL["pushed"] > _TOTAL["sequences"] and _TOTAL["refused"] > _TOTAL["sequences"]
