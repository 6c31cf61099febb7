"""Model.replace with numbers only: the bound module is kept, the numbers get the
constructor's checks (the same errors), and nothing memoised for the old numbers survives."""

from __future__ import annotations

import math

import numpy as np
import pytest

from pdlsym import Model, Step

BAD = [
    ("nu", 0.5),
    ("nu", -1.0),
    ("nu", math.nan),
    ("E0", 0.0),
    ("E0", math.inf),
    ("h", -1.0),
    ("rho", 0.0),
    ("t0", 1e-12),
    ("b1", Model().b),  # b1 = b: no ligament
    ("b", Model().b1),
    ("b", True),  # a bool is not a number
    ("E0", 1e-30),  # eps > 1e-2
]


def _message(fn):
    with pytest.raises(ValueError) as info:
        fn()
    return type(info.value), str(info.value)


@pytest.mark.parametrize(("name", "value"), BAD)
def test_bad_number_raises_the_constructors_error(name, value):
    m = Model()
    assert _message(lambda: m.replace(**{name: value})) == _message(lambda: Model(**{name: value}))


@pytest.mark.parametrize(("name", "value"), [("E_bone", -1.0), ("nu_bone", 0.5), ("b2", 0.0)])
def test_bad_bone_number_raises_the_constructors_error(name, value):
    m = Model(outer="bone")
    assert _message(lambda: m.replace(**{name: value})) == _message(
        lambda: Model(outer="bone", **{name: value})
    )
    # a bone number for a rigid wall is refused as by the constructor
    assert _message(lambda: Model().replace(**{name: 1.0})) == _message(
        lambda: Model(**{name: 1.0})
    )


@pytest.mark.parametrize(
    "changes",
    [{"nu": 0.45}, {"b": 2.5e-3, "b1": 2.8e-3}, {"E0": 1e6, "rho": 1000.0}, {"h": 0.011}],
)
def test_replaced_numbers_equal_a_new_model(changes):
    m = Model()
    m.stress(m.b, 0.0, 3600.0, Step(1e-6))  # fill the memos with the old numbers
    new, ref = m.replace(**changes), Model(**changes)
    assert new == ref and new.eps == ref.eps and new.stiffness == ref.stiffness
    r = new.b + 0.3 * (new.b1 - new.b)
    a = new.stress(r, 0.2, [0.0, 60.0, 3600.0], Step(1e-6))
    b = ref.stress(r, 0.2, [0.0, 60.0, 3600.0], Step(1e-6))
    for k in ("rr", "pp", "rp", "zz"):
        np.testing.assert_array_equal(getattr(a, k), getattr(b, k))


def test_bone_model_keeps_its_layer():
    m = Model(outer="bone")
    new = m.replace(b1=m.b1 + 1e-4)
    ref = Model(outer="bone", b1=m.b1 + 1e-4, b2=m.b2, E_bone=m.E_bone, nu_bone=m.nu_bone)
    assert new == ref
    np.testing.assert_array_equal(
        new.stress(new.b1, 0.0, 600.0, Step(1e-6)).rr, ref.stress(ref.b1, 0.0, 600.0, Step(1e-6)).rr
    )
