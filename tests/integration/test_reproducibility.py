"""Two runs of the same case give bit-identical results, and results say what computed them."""

from __future__ import annotations

import numpy as np
import pytest

import sealehl

# the test rig, coarse (its former 80 um contact mesh) and short: mount, stick and the start
# of sliding
SHORT_RIG = ['geometry.contact_element_size="80 um"',
             "motion.points=[[0, 0], [0.06, 0.0018]]", "output.frames=3",
             "output.snapshots=[0.03]", "output.compare_stationary=false"]


@pytest.fixture(scope="module")
def two_runs(tmp_path_factory):
    outs = [tmp_path_factory.mktemp(f"run{i}") for i in range(2)]
    for out in outs:
        ds = sealehl.run("test_rig", out, overrides=SHORT_RIG, plots=False)
        assert ds.attrs["status"] == "completed", ds.attrs.get("failure")
    return outs


def test_two_runs_are_bit_identical(two_runs):
    a, _ = sealehl.load_results(two_runs[0])
    b, _ = sealehl.load_results(two_runs[1])
    assert a.sizes["time"] > 10
    assert set(a.variables) == set(b.variables)
    for name in a.variables:
        assert np.array_equal(a[name].values, b[name].values, equal_nan=True), name
    assert a.attrs == b.attrs
    # the files themselves too (no time stamp or host name is stored)
    for name in ("results.nc", "timeseries.csv"):
        assert (two_runs[0] / name).read_bytes() == (two_runs[1] / name).read_bytes(), name


def test_results_record_the_versions_that_computed_them(two_runs):
    ds, _ = sealehl.load_results(two_runs[0])
    import platform

    import jax
    import numpy
    import scipy

    assert ds.attrs["provenance_sealehl"] == sealehl.__version__
    assert ds.attrs["provenance_python"] == platform.python_version()
    assert ds.attrs["provenance_jax"] == jax.__version__
    assert ds.attrs["provenance_numpy"] == numpy.__version__
    assert ds.attrs["provenance_scipy"] == scipy.__version__
    for key in ("gmsh", "jaxlib", "h5py", "platform"):
        assert ds.attrs[f"provenance_{key}"] not in ("", "not installed"), key
