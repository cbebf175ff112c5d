"""The seal model's linear solver: SuperLU against MKL pardiso on the bundled default case.

    python benchmarks/bench_linear_solver.py               # 3 runs of each, interleaved
    python benchmarks/bench_linear_solver.py --repeats 1

Each run builds the default case's seal model with ``solver.linear_solver`` set, mounts it and
runs the whole motion (the transient run of ``sealehl run``, without the stationary variant and
the outputs). Printed per backend: the median wall time (mount + motion), the median time per
accepted step, and the largest difference of the friction history from SuperLU's, relative to
its largest value. pardiso runs with ``MKL_NUM_THREADS=1`` unless set (an OpenMP clash slowed
it 6x on 2 cores, :mod:`sealehl.solver.linear`).
"""

from __future__ import annotations

import os

os.environ.setdefault("MKL_NUM_THREADS", "1")

import argparse
import statistics
import time

import numpy as np

import sealehl
from sealehl.build import build_model, step_control
from sealehl.solver.linear import pardiso_available
from sealehl.solver.stepping import run_steps


def one_run(backend: str) -> dict:
    case = sealehl.load_case(None, ["output.frames=0", f"solver.linear_solver={backend!r}"])
    model = build_model(case)
    t0 = time.perf_counter()
    times, friction = [], []
    for info in run_steps(model, model.motion.end_time, step_control(case),
                          model.motion.kinks):
        times.append(info.time)
        friction.append(model.outputs(info.state, info.time)["friction_force"])
    wall = time.perf_counter() - t0
    return {"wall": wall, "steps": len(times) - 1, "per_step": wall / max(len(times) - 1, 1),
            "time": np.array(times), "friction": np.array(friction)}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    backends = ["superlu"] + (["pardiso"] if pardiso_available() else [])
    if len(backends) == 1:
        print("pypardiso does not import: SuperLU only (pip install pypardiso)")
    runs: dict[str, list[dict]] = {b: [] for b in backends}
    for _ in range(args.repeats):
        for b in backends:  # interleaved: a load change on the machine hits both alike
            runs[b].append(one_run(b))
    ref = runs["superlu"][0]
    scale = float(np.max(np.abs(ref["friction"])))
    print(f"default case, mount + motion, {args.repeats} run(s) each, "
          f"MKL_NUM_THREADS={os.environ['MKL_NUM_THREADS']}")
    for b in backends:
        r = runs[b]
        f = r[0]["friction"]
        if len(f) == len(ref["friction"]) and np.array_equal(r[0]["time"], ref["time"]):
            diff = float(np.max(np.abs(f - ref["friction"]))) / scale
            same = "same steps"
        else:
            diff = float(np.max(np.abs(np.interp(ref["time"], r[0]["time"], f)
                                       - ref["friction"]))) / scale
            same = f"{r[0]['steps']} steps vs {ref['steps']} (interpolated)"
        walls = ", ".join(f"{x['wall']:.1f}" for x in r)
        print(f"  {b:8s} wall {statistics.median(x['wall'] for x in r):6.1f} s (runs: {walls}), "
              f"{statistics.median(x['per_step'] for x in r) * 1e3:6.1f} ms a step, "
              f"max |F - F_superlu| / max |F_superlu| = {diff:.2e} ({same})")


if __name__ == "__main__":
    main()
