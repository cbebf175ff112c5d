"""Timing of the contact tables (issue 3 budget: a case's table in < 0.5 s).

    .venv/bin/python benchmarks/bench_contact.py

Prints medians of repeated runs: building the Persson table (cache cleared each time) for the
bundled ground-steel rod and for a 200-point tabulated spectrum, the case-level call (file read
+ modulus + table), and evaluating p_solid(h), A/A0(h) and dp/dh on 1000 film nodes (jitted).
"""

from __future__ import annotations

import os

import numpy as np
from _timing import median_time

from sealehl._jax import jax, jnp
from sealehl.build.contact import contact_table_for_case, ground_steel_psd
from sealehl.case import case_from_dict
from sealehl.contact import persson, table_arrays


def main() -> None:
    os.environ["SEALEHL_TABLE_CACHE"] = ""  # time the table's build, not a read from disk
    ground = ground_steel_psd()
    dense = ground.refined(50)  # ~200 points, like a measured spectrum
    E = 12.1e6

    def table(s):
        persson._CACHE.clear()
        return persson.contact_table(s, E)

    case = case_from_dict({
        "geometry": {"kind": "slider", "h_inlet": "50 um", "h_outlet": "10 um"},
        "lubricant": {"kinematic_viscosity": "137 mm^2/s"},
        "material": {"model": "mooney-rivlin", "C10": "-0.0416 MPa", "C01": "1.62 MPa",
                     "D1": "0.0257 1/MPa"},
    })

    def from_case():  # (the table cache of sealehl.table_cache is off: see main's first line)
        persson._CACHE.clear()
        table_arrays._MEMO.clear()
        return contact_table_for_case(case)

    t_ground = median_time(lambda: table(ground))
    t_dense = median_time(lambda: table(dense))
    from_case()  # import/warm-up
    t_case = median_time(from_case)
    t_cached = median_time(lambda: contact_table_for_case(case), 50)

    tab = table(ground)
    h = jnp.asarray(np.linspace(0.0, 1e-6, 1000))
    f = jax.jit(lambda x: (tab.pressure_at(x), tab.area_at(x), tab.pressure_derivative(x)))
    jax.block_until_ready(f(h))
    t_eval = median_time(lambda: jax.block_until_ready(f(h)), 50)
    g = jax.jit(jax.vmap(jax.grad(tab.pressure_at)))
    jax.block_until_ready(g(h))
    t_grad = median_time(lambda: jax.block_until_ready(g(h)), 50)

    print(f"table, ground-steel ({ground.q.size} PSD points, {tab.separation.size} rows): "
          f"{t_ground * 1e3:.1f} ms  ({t_ground / 0.5:.3f} of the 0.5 s budget)")
    print(f"table, {dense.q.size}-point PSD: {t_dense * 1e3:.1f} ms  "
          f"({t_dense / 0.5:.3f} of budget)")
    print(f"contact_table_for_case (read PSD file + modulus + table): {t_case * 1e3:.1f} ms; "
          f"cached: {t_cached * 1e6:.0f} us")
    print(f"p, A/A0, dp/dh at 1000 nodes (jit): {t_eval * 1e6:.0f} us; "
          f"jax.grad of p (vmap, jit): {t_grad * 1e6:.0f} us")


if __name__ == "__main__":
    main()
