"""Node matrices as glTF ``translation``/``rotation``/``scale``: one node where exact, else two.

glTF composes a node's local matrix as ``T R S``, and a ``matrix`` must decompose to one too
(the validator's NODE_MATRIX_NON_TRS), so ``matrix`` is never written.  A 4x4 is one TRS node
when it is one: an affine bottom row exactly (0, 0, 0, 1), and an upper 3x3 whose columns,
divided by their lengths (the scale, the x one negated for a mirror), are orthonormal to 1e-9.
The parts that are the identity are left out (a translation-only node says only
``translation``).  Translations and scales are written as the float64 values they are (so a
Transform's ``translation`` field is said exactly and needs no ``extras``); the rotation
quaternion is rounded to 8 decimals (5e-9, finer than the float32 a glTF reader keeps), which
keeps the 10,000 nodes of S1 small.

Any other affine ``[A t; 0 1]`` (a shear, a non-uniform scale under a rotation in another
order, a mirror that is not a TRS) is *split*: from the SVD ``A = U diag(s) V^T``, with ``U``
and ``V`` made proper rotations by moving their signs into ``s`` (glTF scales may be
negative), the node gets ``T U S`` and a second node below it (``Split.inner``, which the caller
adds and gives the children and mesh) gets the rotation ``V^T`` only, their quaternions unrounded,
so that outer * inner is the matrix to float precision.  A projective matrix (bottom row not
0 0 0 1) has no glTF form at all: its affine part (the bottom row reset) is written, and the
entry is reported in ``Split.projective`` so the caller can say so.

Everything is done for all of a file's nodes in a few numpy passes (``place_all``), so 10,000
transforms take milliseconds instead of a Python loop of small-array calls.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

__all__ = ["place_all", "quaternions", "Split"]


class Split(NamedTuple):
    """How an entry that is not one exact TRS was written: ``parts`` as ``place_all`` returns
    them for the outer node (None: nothing written on it), ``inner`` the rotation of the node to
    put below it (None: no second node needed) and whether the matrix was ``projective``."""

    parts: tuple | None
    inner: list | None
    projective: bool


_I3 = np.eye(3)


def _num(v) -> float:
    return float(v) + 0.0  # (-0.0 as 0.0)


def quaternions(r: np.ndarray) -> np.ndarray:
    """Unit quaternions (x, y, z, w), w >= 0, of rotation matrices ``r`` (N, 3, 3): Shepperd's
    method, each matrix by its largest pivot."""
    m00, m11, m22 = r[:, 0, 0], r[:, 1, 1], r[:, 2, 2]
    tr = m00 + m11 + m22
    q = np.empty((len(r), 4))
    piv = np.argmax(np.stack([tr, m00, m11, m22], 1), axis=1)
    for k in range(4):
        sel = piv == k
        if not sel.any():
            continue
        a = r[sel]
        if k == 0:
            s = np.sqrt(1.0 + a[:, 0, 0] + a[:, 1, 1] + a[:, 2, 2]) * 2
            q[sel] = np.stack([(a[:, 2, 1] - a[:, 1, 2]) / s, (a[:, 0, 2] - a[:, 2, 0]) / s,
                               (a[:, 1, 0] - a[:, 0, 1]) / s, s / 4], 1)
        elif k == 1:
            s = np.sqrt(1.0 + a[:, 0, 0] - a[:, 1, 1] - a[:, 2, 2]) * 2
            q[sel] = np.stack([s / 4, (a[:, 0, 1] + a[:, 1, 0]) / s, (a[:, 0, 2] + a[:, 2, 0]) / s,
                               (a[:, 2, 1] - a[:, 1, 2]) / s], 1)
        elif k == 2:
            s = np.sqrt(1.0 + a[:, 1, 1] - a[:, 0, 0] - a[:, 2, 2]) * 2
            q[sel] = np.stack([(a[:, 0, 1] + a[:, 1, 0]) / s, s / 4, (a[:, 1, 2] + a[:, 2, 1]) / s,
                               (a[:, 0, 2] - a[:, 2, 0]) / s], 1)
        else:
            s = np.sqrt(1.0 + a[:, 2, 2] - a[:, 0, 0] - a[:, 1, 1]) * 2
            q[sel] = np.stack([(a[:, 0, 2] + a[:, 2, 0]) / s, (a[:, 1, 2] + a[:, 2, 1]) / s, s / 4,
                               (a[:, 1, 0] - a[:, 0, 1]) / s], 1)
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    q[q[:, 3] < 0] *= -1.0
    return q


def _svd_split(a: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(U, s, Vt)`` with ``a == U @ diag(s) @ Vt``, ``U`` and ``Vt`` proper rotations."""
    u, s, vt = np.linalg.svd(a)
    if np.linalg.det(u) < 0:
        u[:, 2] *= -1.0
        s[2] *= -1.0
    if np.linalg.det(vt) < 0:
        vt[2] *= -1.0
        s[2] *= -1.0
    return u, s, vt


def place_all(entries: list) -> list:
    """Write each ``(node dict, 4x4 matrix)`` of ``entries`` into its dict; returns, per entry,
    ``(translation, rotation, scale)`` as written (None where left out) when the dict alone
    is the matrix exactly, else a ``Split``."""
    if not entries:
        return []
    m = np.array([e[1] for e in entries], dtype=np.float64).reshape(-1, 4, 4)
    projective = ~((m[:, 3, :3] == 0.0).all(axis=1) & (m[:, 3, 3] == 1.0))
    if projective.any():
        m = m.copy()
        m[projective, 3] = (0.0, 0.0, 0.0, 1.0)
    a = m[:, :3, :3]
    t = m[:, :3, 3]
    plain = (a == _I3).all(axis=(1, 2))
    s = np.linalg.norm(a, axis=1)  # the length of each column
    ok = (s > 1e-12).all(axis=1)
    det = np.linalg.det(np.where(ok[:, None, None], a, _I3))
    s[:, 0] = np.where(det < 0, -s[:, 0], s[:, 0])
    safe = np.where(ok[:, None], s, 1.0)
    r = a / safe[:, None, :]
    err = np.abs(np.einsum("nji,njk->nik", r, r) - _I3).max(axis=(1, 2))
    ok &= err < 1e-9
    q = quaternions(np.where(ok[:, None, None], r, _I3))
    q8 = (np.round(q, 8) + 0.0).tolist()
    unit_q = np.abs(q - (0.0, 0.0, 0.0, 1.0)).max(axis=1) < 1e-15
    unit_s = np.abs(s - 1.0).max(axis=1) < 1e-15
    moved = t.any(axis=1)
    out = []
    for i, (d, _) in enumerate(entries):
        tt = [_num(v) for v in t[i]] if moved[i] else None
        if tt is not None:
            d["translation"] = tt
        if not ok[i] and not plain[i]:
            u, sv, vt = _svd_split(a[i])
            qu, qv = quaternions(np.stack([u, vt]))
            rr = [_num(v) for v in qu]
            d["rotation"] = rr
            d["scale"] = ss = [_num(v) for v in sv]
            out.append(Split((tt, rr, ss), [_num(v) for v in qv], bool(projective[i])))
            continue
        rr = ss = None
        if not plain[i]:
            rr = None if unit_q[i] else q8[i]
            ss = None if unit_s[i] else [_num(v) for v in s[i]]
        if rr is not None:
            d["rotation"] = rr
        if ss is not None:
            d["scale"] = ss
        parts = (tt, rr, ss)
        out.append(Split(parts, None, True) if projective[i] else parts)
    return out
