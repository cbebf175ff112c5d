"""The Datasets of a study's points as one Dataset, with the study's parameters as dimensions.

:func:`stack` lays the point Datasets on a grid of points, variable by variable, with every
number kept as it is: a point's time series differ in length, so the ``time`` dimension of the
points becomes the positional dimension ``sample`` (each point's own ``time`` a coordinate over
it, NaN past its last sample), and every other dimension (``snapshot``, ``node``) is padded to
the longest point the same way. Numbers are float64 (integers such as ``newton_iterations``
exactly so, to hold the NaN padding), texts are strings ("" as padding). A point without a
Dataset (an error) is NaN throughout. :func:`sweep_dataset` adds the sweep's coordinates and,
per point, ``status``, ``message``, ``key``, ``case`` and ``sample_count``.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import xarray as xr

from .._version import __version__
from ..case import case_to_toml
from .engine import Outcome

#: The positional dimension of the points' time samples.
SAMPLE = "sample"
#: The per-point variables a sweep adds.
POINT_VARIABLES = ("status", "message", "key", "case", "sample_count")
#: Attributes of a point's Dataset that belong to that point only (not copied to the sweep's).
POINT_ATTRS = ("status", "failure", "case", "case_title", "title")


def _positional(dim: str) -> str:
    """The positional name of a point dimension that has an index: time -> sample."""
    return SAMPLE if dim == "time" else f"{dim}_{SAMPLE}"


def stack(datasets: Sequence[xr.Dataset | None], dims: tuple[str, ...],
          shape: tuple[int, ...]) -> xr.Dataset:
    """The point Datasets (C order of ``shape``; None where a point has none) as one Dataset
    over ``dims`` (the grid) and each variable's own dimensions, padded (module docstring)."""
    n = int(np.prod(shape, dtype=int))
    if len(datasets) != n:
        raise ValueError(f"{len(datasets)} point Datasets for a grid of {shape} = {n} points")
    sizes: dict[str, int] = {}
    info: dict[str, tuple[tuple[str, ...], bool, dict, bool]] = {}
    for ds in datasets:
        if ds is None:
            continue
        rename = {d: _positional(d) for d in ds.dims if d in ds.variables}
        for name, var in ds.variables.items():
            vdims = tuple(rename.get(d, d) for d in var.dims)
            text = var.dtype.kind in "USO"
            if name in info and info[name][0] != vdims:
                raise ValueError(f"variable {name!r} is over {vdims} in one point and over "
                                 f"{info[name][0]} in another")
            info.setdefault(name, (vdims, text, dict(var.attrs), name in ds.coords))
            for d, s in zip(vdims, var.shape, strict=True):
                sizes[d] = max(sizes.get(d, 0), s)
    variables, coords = {}, []
    for name, (vdims, text, attrs, is_coord) in info.items():
        full = tuple(shape) + tuple(sizes[d] for d in vdims)
        array = np.full(full, "", dtype=object) if text else np.full(full, np.nan)
        flat = array.reshape((n, *full[len(shape):]))  # (a view: C order)
        for i, ds in enumerate(datasets):
            if ds is not None and name in ds.variables:
                values = ds.variables[name].values
                flat[(i, *(slice(0, s) for s in values.shape))] = values
        variables[name] = (tuple(dims) + vdims, array, attrs)
        if is_coord:
            coords.append(name)
    return xr.Dataset(variables).set_coords(coords)


def _common_attrs(datasets: Sequence[xr.Dataset | None]) -> dict:
    """The attributes every point Dataset has with the same value (version, provenance,
    citations), without the point's own (:data:`POINT_ATTRS`)."""
    present = [ds for ds in datasets if ds is not None]
    if not present:
        return {}
    first = present[0].attrs
    return {k: v for k, v in first.items() if k not in POINT_ATTRS and all(
        k in ds.attrs and np.array_equal(ds.attrs[k], v) for ds in present[1:])}


def sweep_dataset(spec, outcomes: Sequence[Outcome]) -> xr.Dataset:
    """The combined Dataset of a sweep (:class:`~sealehl.studies.sweep_spec.SweepSpec`) from
    its points' outcomes: cartesian, the swept keys as dimensions (their SI values the
    coordinates); zip, one ``point`` dimension with the keys as coordinates over it; a
    ``variant`` dimension ("case", "stationary") when the case asks for the stationary
    comparison. Per point: ``status``, ``message`` ("" for none), ``key`` (its file
    ``points/<key>.nc``), ``case`` (TOML, SI) and ``sample_count`` (its time samples)."""
    from ..io.netcdf import read_dataset

    datasets = [read_dataset(o.path) if o.path is not None else None for o in outcomes]
    if spec.combine == "cartesian":
        dims = tuple(a.key for a in spec.axes)
        coords = {a.key: ((a.key,), np.asarray(a.labels, dtype=_dtype(a.labels)), _attrs(a))
                  for a in spec.axes}
    else:
        dims = ("point",)
        coords = {"point": (("point",), np.arange(len(spec.axes[0].values)), {})}
        coords |= {a.key: (("point",), np.asarray(a.labels, dtype=_dtype(a.labels)), _attrs(a))
                   for a in spec.axes}
    if len(spec.variants) > 1:
        dims += ("variant",)
        coords["variant"] = (("variant",), np.asarray(spec.variants, dtype=object),
                             {"long_name": "the case, or its stationary comparison model"})
    shape = spec.shape
    ds = stack(datasets, dims, shape)
    clash = [k for k in (*POINT_VARIABLES, *coords) if k in ds.variables]
    if clash:
        raise ValueError(f"the point Datasets have variables named {clash}, which the sweep "
                         "uses for its own")
    per_point = {
        "status": [o.status for o in outcomes],
        "message": [o.message or "" for o in outcomes],
        "key": [o.key for o in outcomes],
        "case": [case_to_toml(p.case) for p in spec.points],
    }
    for name, values in per_point.items():
        ds[name] = (dims, np.asarray(values, dtype=object).reshape(shape))
    ds["sample_count"] = (dims, np.asarray(
        [0 if d is None or "time" not in d.dims else d.sizes["time"] for d in datasets],
        dtype=np.int64).reshape(shape), {"long_name": "time samples of the point"})
    ds = ds.assign_coords({k: xr.Variable(*v) for k, v in coords.items()})
    failed = sum(o.status != "completed" for o in outcomes)
    ds.attrs = {"title": spec.title, "sealehl_version": __version__,
                **_common_attrs(datasets), "status": "failed" if failed else "completed",
                "points": len(outcomes), "points_failed": failed, "combine": spec.combine,
                "sweep": spec.text, "sweep_source": spec.source}
    return ds


def _dtype(labels) -> type:
    return object if any(isinstance(v, str) for v in labels) else np.float64


def _attrs(axis) -> dict:
    attrs = {"long_name": axis.key}
    if axis.units is not None:
        attrs["units"] = axis.units
    return attrs
