"""The stage descriptions: the load, the mount levels, the rest."""

import numpy as np
import pytest

from sealehl.protocol import Load, Mount, Rest


def test_load_is_a_force_or_a_squeeze():
    assert Load(normal_force=31.1).name == "holder force"
    assert Load(squeeze=1e-4).name == "squeeze" and not Load(squeeze=1e-4).force_controlled
    for bad in ({}, {"normal_force": 1.0, "squeeze": 1e-4}):
        with pytest.raises(ValueError, match="exactly one of normal_force or squeeze"):
            Load(**bad)


def test_mount_levels_geometric_for_a_force_linear_for_a_squeeze():
    force = Mount(steps=5).levels(Load(normal_force=1.0))
    np.testing.assert_allclose(force, [1e-4, 1e-3, 1e-2, 1e-1, 1.0])
    np.testing.assert_allclose(Mount(steps=4).levels(Load(squeeze=1e-4)), [0.25, 0.5, 0.75, 1.0])
    assert Mount(steps=10, time=0.1).first_rest_step(Rest(0.5).duration) == pytest.approx(0.01)
    assert Mount(steps=10, time=0.1).first_rest_step(0.001) == 0.001
