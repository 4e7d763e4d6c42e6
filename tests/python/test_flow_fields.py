"""The dict of the extension's flow run against ``proppack.FlowResult``.

``proppack.permeability`` passes the raw dict of ``_proppack.permeability``
(the serialisation of proppack-flow's result, plus the velocity field) to
``FlowResult(**raw)``. These tests fail when a key goes missing on either
side: a field of the dataclass the dict does not fill, or a key of the dict
the dataclass has no field for, and when a value has another type than its
field says. Tiny lattices only (a slit at 6 nodes across: well under a
second each).
"""

import dataclasses
import typing

import numpy as np
import pytest

import proppack
from proppack import _proppack

FIELDS = {field.name: field for field in dataclasses.fields(proppack.FlowResult)}
#: The fields every run fills (no default).
REQUIRED = {
    name
    for name, field in FIELDS.items()
    if field.default is dataclasses.MISSING and field.default_factory is dataclasses.MISSING
}
#: Filled with ``velocity=True``.
VELOCITY = {"velocity", "velocity_origin", "velocity_spacing"}
#: Filled with ``richardson=True``.
RICHARDSON = {"k_extrapolated", "coarse_resolution"}


def slit(gap=1.0, side=0.5):
    """Plates at x = 0 and x = gap, periodic along y and z."""
    return proppack.Packing.from_arrays(np.zeros((0, 3)), np.zeros(0), (gap, side, side), periodic="yz")


def raw(pack, **options):
    """The extension's dict, called with every keyword as ``proppack.permeability`` calls it."""
    keywords = dict(
        axis="z",
        resolution=6,
        boundary=None,
        tau=None,
        tolerance=None,
        max_steps=None,
        margin=None,
        window=None,
        sample=None,
        buffer=None,
        node_limit=None,
        storage=None,
        threads=None,
        velocity=False,
        richardson=False,
        progress=None,
    )
    keywords.update(options)
    return _proppack.permeability(pack, **keywords)


def check_types(values):
    """Each value has the type its field is annotated with (lists for tuples, before the wrapper converts)."""
    hints = typing.get_type_hints(proppack.FlowResult)
    for name, value in values.items():
        hint = hints[name]
        if hint is typing.Any:
            continue
        args = typing.get_args(hint)
        if typing.get_origin(hint) is typing.Union and type(None) in args:
            if value is None:
                continue
            (hint,) = [a for a in args if a is not type(None)]
        origin = typing.get_origin(hint) or hint
        if origin is tuple:
            assert isinstance(value, (list, tuple)), (name, value)
        elif origin is bool:
            assert isinstance(value, bool), (name, value)
        elif origin is int:
            assert isinstance(value, int) and not isinstance(value, bool), (name, value)
        else:
            assert isinstance(value, origin), (name, type(value), hint)


def test_the_fields_are_the_required_ones_and_the_optional_groups():
    assert REQUIRED and set(FIELDS) == REQUIRED | VELOCITY | RICHARDSON
    assert not REQUIRED & (VELOCITY | RICHARDSON)


@pytest.mark.parametrize("boundary", ["interpolated", "halfway"])
def test_a_run_fills_exactly_the_required_fields(boundary):
    values = raw(slit(), boundary=boundary)
    assert set(values) == REQUIRED
    check_types(values)
    assert values["status"] == "converged" and values["boundary"] == boundary and values["sample"] is None
    result = proppack.permeability(slit(), resolution=6, boundary=boundary, progress=False)
    assert result.k == values["k"] and result.nodes == tuple(values["nodes"])


def test_a_run_without_permeability_fills_the_same_fields():
    values = raw(slit(), max_steps=10, tolerance=1e-13)
    assert set(values) == REQUIRED
    check_types(values)
    assert values["status"] == "step_limit" and values["converged"] is False and values["k"] is None


def test_velocity_adds_exactly_the_velocity_fields():
    values = raw(slit(), velocity=True)
    assert set(values) == REQUIRED | VELOCITY
    check_types(values)
    assert values["velocity"].shape == (*values["nodes"], 3)


def test_richardson_adds_exactly_the_extrapolation_fields():
    values = raw(slit(), boundary="halfway", richardson=True)
    assert set(values) == REQUIRED | RICHARDSON
    check_types(values)
    assert values["coarse_resolution"] < values["resolution"]
