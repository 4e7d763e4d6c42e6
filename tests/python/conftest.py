"""Shared fixtures: small scenes that pack in milliseconds."""

import pytest

import proppack

# A 3 x 3 x 3 box of 0.6 grains: about a hundred spheres, every rule of the
# upper layers but the rare ones.
SMALL = dict(width=3.0, height=3.0, length=3.0, diameter=0.6)


@pytest.fixture(scope="session")
def small_pack() -> proppack.Packing:
    return proppack.simulate(**SMALL, seed=1)
