"""Point Datasets stacked on a grid: every number kept as it is, time series of different
lengths on the padded ``sample`` dimension, a point without a Dataset all NaN."""

from __future__ import annotations

import numpy as np
import pytest
import xarray as xr

from sealehl.studies.combine import stack


def _point(n: int, nodes: int, scale: float) -> xr.Dataset:
    t = np.linspace(0.0, 1.0, n) ** 2  # (uneven steps, as adaptive stepping gives)
    return xr.Dataset(
        {"friction_force": ("time", scale * np.sin(7 * t), {"units": "N"}),
         "newton_iterations": ("time", np.arange(n, dtype=np.int64) % 5),
         "x": (("snapshot", "node"), scale * np.arange(2 * nodes, dtype=float).reshape(2, nodes)),
         "label": ((), f"point {scale}")},
        coords={"time": ("time", t, {"units": "s"})}, attrs={"status": "completed"})


def test_stacked_points_keep_their_numbers_and_are_padded_with_nan():
    points = [_point(5, 3, 1.0), _point(8, 4, 2.0), None, _point(2, 3, 3.0)]
    ds = stack(points, ("a", "b"), (2, 2))
    assert dict(ds.sizes) == {"a": 2, "b": 2, "sample": 8, "snapshot": 2, "node": 4}
    assert "time" in ds.coords and ds["time"].dims == ("a", "b", "sample")
    assert ds["friction_force"].attrs["units"] == "N" and ds["time"].attrs["units"] == "s"
    for i, p in enumerate(points):
        got = ds.isel(a=i // 2, b=i % 2)
        if p is None:  # an error: no Dataset, NaN throughout
            assert np.isnan(got["friction_force"]).all() and got["label"].item() == ""
            continue
        n, nodes = p.sizes["time"], p.sizes["node"]
        # identical numbers (integers exactly: float64 holds every integer below 2^53)
        for name in ("time", "friction_force", "newton_iterations"):
            np.testing.assert_array_equal(got[name].values[:n], p[name].values)
            assert np.isnan(got[name].values[n:]).all()
        np.testing.assert_array_equal(got["x"].values[:, :nodes], p["x"].values)
        assert np.isnan(got["x"].values[:, nodes:]).all()
        assert got["label"].item() == p["label"].item()


def test_a_grid_that_does_not_match_the_points_is_refused():
    with pytest.raises(ValueError, match="2 point Datasets for a grid of"):
        stack([_point(3, 2, 1.0), _point(3, 2, 1.0)], ("a",), (3,))


def test_the_stacked_dataset_survives_netcdf(tmp_path):
    ds = stack([_point(5, 3, 1.0), _point(8, 4, 2.0)], ("lubricant.kinematic_viscosity",), (2,))
    ds = ds.assign_coords({"lubricant.kinematic_viscosity": [46e-6, 137e-6]})
    ds.to_netcdf(tmp_path / "s.nc", engine="h5netcdf")
    back = xr.load_dataset(tmp_path / "s.nc", engine="h5netcdf")
    xr.testing.assert_identical(back.drop_vars("label"), ds.drop_vars("label"))
    assert list(back["label"].values) == ["point 1.0", "point 2.0"]


def test_a_zipped_sweep_with_the_stationary_variant(tmp_path):
    from sealehl.studies.combine import sweep_dataset
    from sealehl.studies.engine import Outcome, point_path
    from sealehl.studies.sweep_spec import sweep_from_dict

    spec = sweep_from_dict({"case": "journal_wedge",
                            "set": ["geometry.nodes=41", "output.compare_stationary=true"],
                            "combine": "zip",
                            "sweep": {"geometry.h_inlet": ["40 um", "60 um"],
                                      "film.cavitation": ["clamp", "mass-conserving"]}})
    assert spec.shape == (2, 2)
    outcomes = []
    for i, p in enumerate(spec.points):  # (stand-ins for the runs: 3 + i samples each)
        if i == 2:
            outcomes.append(Outcome(p.key, "error", None, "OSError: gone", False))
            continue
        path = point_path(tmp_path, p.key)
        path.parent.mkdir(parents=True, exist_ok=True)
        _point(3 + i, 2, float(i)).to_netcdf(path, engine="h5netcdf")
        outcomes.append(Outcome(p.key, "completed", path, None, False))
    ds = sweep_dataset(spec, outcomes)
    assert ds["status"].dims == ("point", "variant")
    assert ds["geometry.h_inlet"].dims == ("point",) and ds["variant"].values.tolist() == [
        "case", "stationary"]
    assert ds["geometry.h_inlet"].values == pytest.approx([40e-6, 60e-6], rel=1e-12)
    assert ds["geometry.h_inlet"].attrs["units"] == "m"
    assert ds["film.cavitation"].values.tolist() == ["clamp", "mass-conserving"]
    assert ds["status"].values.tolist() == [["completed", "completed"], ["error", "completed"]]
    assert ds["message"].values.tolist() == [["", ""], ["OSError: gone", ""]]
    assert ds["sample_count"].values.tolist() == [[3, 4], [0, 6]]
    assert ds["key"].values.tolist() == [[p.key for p in spec.points[:2]],
                                         [p.key for p in spec.points[2:]]]
    assert "relative_velocity = \"rod\"" in ds["case"].values[1, 1]  # the stationary variant
    assert ds.attrs["status"] == "failed" and ds.attrs["points_failed"] == 1
    np.testing.assert_array_equal(
        ds["friction_force"].values[1, 1, :6], _point(6, 2, 3.0)["friction_force"].values)
