"""The inspector's range table (widgets.ranges, no Qt) agrees with the renderer's fields and
primitive parameters: every entry names a real field, and every default sits inside the
spin range (and the slider range, where there is one)."""

import math

from renderer.geometry import PRIMITIVES
from renderer.scene import STATE_FIELDS, Camera, Light, Material, Transform, fields_of
from widgets.ranges import FIELD_RANGES, PARAM_RANGES, int_param_range, param_range, range_for


def _all_fields():
    out = {}
    for cls in (Camera, Light, Material, Transform):
        for name, f in fields_of(cls).items():
            out.setdefault(name, []).append(f.default)
    for name, (default, _check) in STATE_FIELDS.items():
        out.setdefault(name, []).append(default)
    return out


def _inside(r, v):
    return r.lo <= v <= r.hi


def test_every_field_range_names_a_field_and_holds_its_default():
    fields = _all_fields()
    for name, r in FIELD_RANGES.items():
        assert name in fields, f"{name} is not a field"
        for d in fields[name]:
            if d is None:
                assert r.special, f"{name} can be None but its range has no 'auto' text"
                continue
            if name == "spot_cutoff" and d == 180.0:
                continue  # 180 means "not a spot": the panel hides the cutoff then
            for v in d if isinstance(d, tuple) else (d,):
                assert _inside(r, v), (name, v, r)
                if r.slider:
                    assert r.slider[0] <= v <= r.slider[1], (name, v, r.slider)


def test_every_primitive_parameter_has_a_sensible_range():
    for prim, (_build, spec) in PRIMITIVES.items():
        for name, (default, check) in spec.items():
            if isinstance(default, int):
                lo, hi = int_param_range(check)
                check(lo)
                check(hi)  # the whole spin range is valid
                assert lo <= default <= hi and hi >= 256
                for outside in (lo - 1, hi + 1):
                    try:
                        check(outside)
                    except ValueError:
                        continue
                    raise AssertionError(f"{prim}.{name}: {outside} is valid but outside the spin")
                continue
            r = param_range(name)
            assert name in PARAM_RANGES, f"{prim}.{name} falls back to the default size range"
            check(r.lo)
            check(r.hi)
            assert _inside(r, default) and r.slider[0] <= default <= r.slider[1], (prim, name)
            assert r.step is None  # steps in proportion to the value
            if r.log:  # a log slider spans at most three decades
                assert math.log10(r.slider[1] / r.slider[0]) <= 3.01


def test_unknown_fields_get_the_validators_range():
    r = range_for("no_such_field", 0.0, 64.0)
    assert (r.lo, r.hi, r.slider) == (0.0, 64.0, (0.0, 64.0))
    r = range_for("no_such_field")
    assert r.slider is None and r.lo < -1e5 and r.hi > 1e5
