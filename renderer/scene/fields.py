"""Validated, change-notifying node properties.

A ``Field`` is a descriptor: assigning to it checks the value (raising ``ValueError`` that names
the node, the field and the value), stores an immutable copy, and tells the node what changed
so that its version is bumped and its scene hears about it.  If the node has a
``_check_consistency`` hook that rejects the new combination of values, the old value is put
back first: an edit never half-applies.  ``fields_of(cls)`` lists a class's fields in
declaration order, for the serializer and the inspector panels.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from types import MappingProxyType

import numpy as np

__all__ = ["Field", "fields_of", "rgba", "vec", "number", "integer", "boolean", "choice", "text",
           "optional", "quote"]

QUOTE_LIMIT = 60  # characters of a rejected value that an error message repeats


def quote(value, limit: int = QUOTE_LIMIT) -> str:
    """``repr(value)`` cut to ``limit`` characters, so that a 1 MB value never fills a message."""
    if isinstance(value, list | tuple | dict | str) and len(value) > 10 * limit:
        unit = "characters" if isinstance(value, str) else "items"
        return f"<{type(value).__name__} of {len(value):,} {unit}>"
    try:
        r = repr(value)
    except Exception:  # a value whose repr fails is still named by its type
        r = f"<{type(value).__name__}>"
    return r if len(r) <= limit else r[: limit - 4] + " ..."


class Field:
    def __init__(self, default, check: Callable, doc: str = ""):
        self.check = check
        self.default = check(default, "default") if default is not None else None
        self.__doc__ = doc

    def __set_name__(self, owner, name):
        self.name = name
        self.attr = "_f_" + name

    def __get__(self, obj, owner=None):
        if obj is None:
            return self
        return getattr(obj, self.attr, self.default)

    def __set__(self, obj, value):
        new = self.check(value, Label(obj, self.name))
        old = self.__get__(obj)
        if _same(old, new):
            return
        setattr(obj, self.attr, new)
        hook = getattr(obj, "_check_consistency", None)
        if hook is not None:
            try:
                hook()
            except ValueError:
                setattr(obj, self.attr, old)
                raise
        obj._changed(self.name)


class Label:
    """``Transform 'Arm' rotation`` for error messages, formatted only when a message is made
    (building the string for every accepted value would cost more than the check itself)."""

    __slots__ = ("obj", "field")

    def __init__(self, obj, field: str):
        self.obj, self.field = obj, field

    def __str__(self) -> str:
        name = getattr(self.obj, "_f_name", None) or type(self.obj).__name__
        return f"{type(self.obj).__name__} {quote(name, 40)} {self.field}"

    __format__ = lambda self, spec: format(str(self), spec)  # noqa: E731


def _same(a, b) -> bool:
    try:
        return type(a) is type(b) and a == b
    except Exception:
        return False


def fields_of(cls) -> dict[str, Field]:
    """The class's fields in declaration order (a read-only view, computed once per class)."""
    return _FIELDS.get(cls) or _FIELDS.setdefault(cls, MappingProxyType(field_table(cls)))


def field_table(cls) -> dict[str, Field]:
    """``fields_of`` as the plain dict behind it, for hot loops in this package (not to edit)."""
    t = _TABLES.get(cls)
    if t is None:
        t = _TABLES[cls] = _collect(cls)
    return t


_FIELDS: dict[type, MappingProxyType] = {}
_TABLES: dict[type, dict] = {}


def _collect(cls) -> dict[str, Field]:
    out: dict[str, Field] = {}
    for klass in reversed(cls.__mro__):
        for k, v in vars(klass).items():
            if isinstance(v, Field):
                out[k] = v
    return out


# validators: each takes (value, label) and returns the immutable stored value ----------------
_PLAIN = {float, int}
_SEQ = (tuple, list)


def _floats(value, label, n):
    if type(value) in (tuple, list) and len(value) == n and set(map(type, value)) <= _PLAIN:
        try:  # the common case, without numpy's overhead
            t = tuple(map(float, value))
        except OverflowError:
            t = None
        if t is not None and all(map(math.isfinite, t)):
            return t
    if isinstance(value, str | bytes) or (
            isinstance(value, list | tuple) and any(isinstance(x, str | bytes | bool) for x in value)):
        raise ValueError(f"{label}: expected {n} numbers, got {quote(value)}")  # not "1" or true
    try:
        a = np.asarray(value, dtype=np.float64).reshape(-1)
    except (TypeError, ValueError, OverflowError):
        raise ValueError(f"{label}: expected {n} numbers, got {quote(value)}") from None
    if a.size != n:
        raise ValueError(f"{label}: expected {n} numbers, got {a.size}")
    if not np.all(np.isfinite(a)):
        raise ValueError(f"{label}: {quote(a.tolist())} contains NaN or infinity")
    return tuple(float(x) for x in a)


def _meta(check, kind, **info):
    """Tag a validator with what kind of control edits it (read by the inspector panels)."""
    check.kind = kind
    check.info = info
    return check


def rgba(value, label):
    v = _floats(value, label, 4) if np.size(value) != 3 else _floats(value, label, 3) + (1.0,)
    return v


rgba.kind, rgba.info = "rgba", {}


def vec(n: int):
    def check(value, label):
        if type(value) in _SEQ and len(value) == n and set(map(type, value)) <= _PLAIN:
            try:  # the common case, inline (a loaded file checks a vector per transform)
                t = tuple(map(float, value))
            except OverflowError:
                return _floats(value, label, n)
            if all(map(math.isfinite, t)):
                return t
        return _floats(value, label, n)
    return _meta(check, "vec", n=n)


def number(lo=-math.inf, hi=math.inf, lo_open=False):
    def check(value, label):
        if isinstance(value, bool):
            raise ValueError(f"{label}: expected a number, got {quote(value)}")
        try:
            v = float(value)
        except (TypeError, ValueError, OverflowError):
            raise ValueError(f"{label}: expected a number, got {quote(value)}") from None
        if not math.isfinite(v):
            raise ValueError(f"{label}: {v!r} is not a finite number")
        if v < lo or v > hi or (lo_open and v == lo):
            rng = f"({lo:g}, {hi:g}]" if lo_open else f"[{lo:g}, {hi:g}]"
            raise ValueError(f"{label}: {v:g} is outside {rng}")
        return v
    return _meta(check, "number", lo=lo, hi=hi)


def integer(lo=-(2**31), hi=2**31 - 1):
    def check(value, label):
        bad = isinstance(value, bool) or not isinstance(value, int | float | np.integer)
        if not bad and isinstance(value, float | np.floating) and not math.isfinite(value):
            bad = True
        if bad or int(value) != value:
            raise ValueError(f"{label}: expected a whole number, got {quote(value)}")
        v = int(value)
        if not lo <= v <= hi:
            raise ValueError(f"{label}: {v} is outside [{lo}, {hi}]")
        return v
    return _meta(check, "integer", lo=lo, hi=hi)


def boolean(value, label):
    if not isinstance(value, bool | np.bool_):
        raise ValueError(f"{label}: expected true or false, got {quote(value)}")
    return bool(value)


boolean.kind, boolean.info = "bool", {}


def choice(*options):
    def check(value, label):
        if not isinstance(value, str | int | float | type(None)) or value not in options:
            raise ValueError(f"{label}: {quote(value)} is not one of {', '.join(map(str, options))}")
        return value
    return _meta(check, "choice", options=options)


def text(value, label):
    if not isinstance(value, str) or not value.strip():
        raise ValueError(f"{label}: expected a non-empty name, got {quote(value)}")
    return value


text.kind, text.info = "text", {}


def optional(check):
    def opt(value, label):
        return None if value is None else check(value, label)
    return _meta(opt, getattr(check, "kind", "?"), optional=True, **getattr(check, "info", {}))
