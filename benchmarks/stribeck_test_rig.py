"""The Stribeck curve of the bundled test rig (issue 16): steady friction from 0.1 mm/s to 1 m/s.

    .venv/bin/python benchmarks/stribeck_test_rig.py [--out DIR] [--speeds 1e-4:1] [--points 20]
        [--mesh 80] [--workers 2] [--set KEY=VALUE ...] [--json FILE]

Runs ``sealehl.studies.stribeck.stribeck`` on the bundled default case (``sealehl run`` without
a case: the 5 mm NBR 70 cord, 31.1 N on 40 mm, the ground-steel drum, rms 0.25 um, the 30 s
rest, the sliding-speed contact modulus, Persson's flow factors) on a ``--mesh`` um contact
mesh (80 by default: the curve of docs/stribeck.md; the bundled rig's own is finer, 20 um, at
several times the cost per point) with ``film.couette_gap = "muscl"``: with the face-mean
Couette gap the 80 um mesh carries a node-to-node zigzag of the film and overstates the
friction at 30 mm/s tenfold (docs/performance.md, "Mesh convergence of the default case";
muscl: within 6 % of the converged value). Each speed runs to its steady state (``sealehl.studies.steady``) on a Dask
local cluster of ``--workers`` processes (``0``: one after another in this process). The
points are kept in ``DIR/points/`` (a rerun reuses them); ``DIR/stribeck.{nc,csv,png}``.

Prints one row per speed, the friction minimum (whether it is interior, between a falling
mixed branch and a rising full-film branch), the speed exponent of the central film over the
full-film points against Moes' formula for the same case, the wall time and the load average.
"""

from __future__ import annotations

import argparse
import json
import os
import time

import numpy as np

from sealehl.studies.stribeck import stribeck

OVERRIDES = ["film.couette_gap=muscl"]


def summary(ds) -> dict:
    """The friction minimum and the full-film speed law of a curve Dataset."""
    v, f = ds["speed"].values, ds["friction_force"].values
    ok = np.isfinite(f)
    k = int(np.nanargmin(np.where(ok, f, np.nan)))
    regimes = [str(r) for r in ds["regime"].values]
    interior = bool(0 < k < len(v) - 1 and f[:k][ok[:k]].size and f[k + 1:][ok[k + 1:]].size
                    and np.all(f[:k][ok[:k]] > f[k]) and np.all(f[k + 1:][ok[k + 1:]] > f[k]))
    full = np.array([r == "full film" for r in regimes])
    h, h_moes = ds["central_film_thickness"].values, ds["central_film_moes"].values
    return {"min_speed": float(v[k]), "min_friction": float(f[k]), "min_regime": regimes[k],
            "min_interior": interior,
            "full_film_speeds": [float(x) for x in v[full]],
            "full_film_exponent": float(ds.attrs["full_film_speed_exponent"]),
            "moes_exponent": float(ds.attrs["moes_speed_exponent"]),
            "h_c_over_moes": [float(x) for x in (h / h_moes)[full]]}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="out/stribeck_test_rig")
    ap.add_argument("--speeds", default="1e-4:1")
    ap.add_argument("--points", type=int, default=20)
    ap.add_argument("--mesh", type=float, default=80.0, help="contact element size [um]")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--set", action="append", default=[], dest="overrides")
    ap.add_argument("--json")
    a = ap.parse_args()
    load0 = os.getloadavg()
    t0 = time.perf_counter()
    overrides = [f"geometry.contact_element_size={a.mesh:g} um", *OVERRIDES, *a.overrides]
    ds = stribeck(None, a.speeds, points=a.points, overrides=overrides,
                  out_dir=a.out, workers=a.workers, progress=True)
    wall = time.perf_counter() - t0
    load1 = os.getloadavg()
    print(f"{'v [m/s]':>9} {'F [N]':>8} {'F_s [N]':>8} {'F_f [N]':>8} {'N_s/N':>8} "
          f"{'h_c [nm]':>9} {'h_min':>8} {'Moes h_c':>9} {'h_c/s':>6} {'h_min/s':>7} "
          f"{'regime':>9} st steps")
    for i in range(ds.sizes["speed"]):
        r = ds.isel(speed=i)
        print(f"{float(r.speed):9.3g} {float(r.friction_force):8.4f} "
              f"{float(r.friction_force_solid):8.4f} {float(r.friction_force_fluid):8.4f} "
              f"{float(r.solid_load_share):8.2e} {float(r.central_film_thickness) * 1e9:9.1f} "
              f"{float(r.min_film_thickness) * 1e9:8.1f} {float(r.central_film_moes) * 1e9:9.1f} "
              f"{float(r.film_ratio):6.2f} {float(r.min_film_ratio):7.2f} {r.regime.values!s:>9} "
              f"{int(r.steady):2d} {int(r.steps):5d}  {r.status.values!s} "
              f"{str(r.message.values)[:80]}")
    s = summary(ds)
    print(f"friction minimum {s['min_friction']:.4f} N at {s['min_speed']:.3g} m/s "
          f"({s['min_regime']}; interior: {s['min_interior']})")
    print(f"full film at {len(s['full_film_speeds'])} speeds: central-film speed exponent "
          f"{s['full_film_exponent']:.3f}, Moes {s['moes_exponent']:.3f}; h_c / Moes "
          + ", ".join(f"{x:.3f}" for x in s["h_c_over_moes"]))
    print(f"wall {wall:.0f} s with {a.workers} workers; load average (1 min) {load0[0]:.1f} "
          f"before, {load1[0]:.1f} after")
    if a.json:
        with open(a.json, "w") as f:
            json.dump({"summary": s, "wall_s": wall, "workers": a.workers, "load": [load0, load1],
                       "overrides": overrides,
                       "curve": ds.drop_vars(["message"]).to_dataframe().reset_index()
                       .to_dict(orient="list")}, f, indent=1, default=str)


if __name__ == "__main__":
    main()
