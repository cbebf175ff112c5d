"""Convergence of the default case's peak friction with contact mesh size and time step.

    .venv/bin/python benchmarks/convergence_default_case.py [--quick] [--mesh 160 80 40]
                                                            [--dt 40 20 10 5] [--layers N]

Runs the bundled default case (the paper's test rig, ``sealehl run`` without a case) over the
first 0.5 s of its history: the rod accelerates from rest to 15 mm/s (the default's 30 mm/s in
1 s ramp, cut at 0.5 s), so the run holds the stick phase, the breakaway near 0.1 s and the
friction peak near 0.3 s. No frames, snapshots or stationary comparison run.

(a) contact mesh ``geometry.contact_element_size`` = 160, 80, 40 um at the default time steps
    (``solver.dt_max`` = 20 ms); the structured band under the film has the default 6 layers,
    fewer where ``contact_layers * contact_element_size`` would exceed the allowed depth
    (half of min(contact_half_width, radius) = 0.5 mm): 2 layers at 160 um;
(b) time step ``solver.dt_max`` = 40, 20, 10, 5 ms at 80 um (the default mesh).
The 80 um / 20 ms run is the default case itself and is shared by both studies.

Per run: the peak friction force (largest sample, and the vertex of the parabola through it and
its two neighbours) and its time, the breakaway (first t > 5 ms with relative_velocity >
0.5 rod_velocity; its sampled time, the linearly interpolated crossing time, and the friction
at that sample), the number of accepted steps, the Newton iterations in all, and the wall time
of ``sealehl.simulate`` (mesh, contact table, jit compilation and time stepping; each run in a
fresh process, so every one pays its own compilation). Then the relative change between
successive refinements and, for three successive levels, the observed order
p = ln(|F1 - F2| / |F2 - F3|) / ln(r) (refinement ratio r; for unequal ratios the fixed-point
form of Celik et al. 2008, J. Fluids Eng. 130, 078001).

``--quick``: only the two coarsest levels of each study (160/80 um, 40/20 ms): changes, no order.
``--mesh``/``--dt`` with other levels (none: skip that study), ``--layers N``: ask for N
structured layers instead of the case's 6, ``--growth G``: grade the mesh with G instead of the
case's 0.3 (e.g. ``--mesh 20 --dt`` runs 20 um alone).
The results are deterministic, so levels run in separate invocations may be combined by hand.
"""

from __future__ import annotations

import argparse
import itertools
import json
import math
import os
import subprocess
import sys
import time

import numpy as np

BASE_OVERRIDES = [
    "motion.points=[[0, 0], [0.5, 0.015]]",
    "output.frames=0",
    "output.snapshots=[]",
    "output.compare_stationary=false",
]
DEFAULT_MESH_UM = 80.0
DEFAULT_DT_MS = 20.0


def _peak(t: np.ndarray, f: np.ndarray) -> tuple[float, float, float, float]:
    """Largest sample (time, value) and the parabola vertex through it and its neighbours."""
    i = int(np.argmax(f))
    ts, fs = float(t[i]), float(f[i])
    if 0 < i < len(f) - 1:
        a, b, c = np.polyfit(t[i - 1:i + 2], f[i - 1:i + 2], 2)
        if a < 0.0:
            tv = -b / (2.0 * a)
            if t[i - 1] <= tv <= t[i + 1]:
                return ts, fs, float(tv), float(c - b * b / (4.0 * a))
    return ts, fs, ts, fs


def _breakaway(t, v_rel, v_rod, f) -> tuple[float, float, float]:
    """First sample t > 5 ms with v_rel > 0.5 v_rod: (time, interpolated crossing, friction)."""
    g = v_rel - 0.5 * v_rod
    idx = np.nonzero((t > 5e-3) & (g > 0.0))[0]
    if idx.size == 0:
        return math.nan, math.nan, math.nan
    i = int(idx[0])
    tc = float(t[i])
    if i > 0 and g[i - 1] <= 0.0:
        tc = float(t[i - 1] + (t[i] - t[i - 1]) * (-g[i - 1]) / (g[i] - g[i - 1]))
    return float(t[i]), tc, float(f[i])


def single(mesh_um: float, dt_ms: float, layers: int | None = None,
           growth: float | None = None) -> dict:
    """One run of the default case; the measured quantities as a dict.

    ``layers``: ``geometry.contact_layers`` to ask for (default: the case's), reduced as needed;
    ``growth``: ``geometry.growth`` (default: the case's).
    """
    import sealehl

    overrides = [*BASE_OVERRIDES, f"geometry.contact_element_size={mesh_um * 1e-6!r}",
                 f"solver.dt_max={dt_ms * 1e-3!r}"]
    if growth is not None:
        overrides.append(f"geometry.growth={growth!r}")
    g = sealehl.load_case("test_rig", overrides).geometry
    # the structured band under the film (contact_layers square cells) may be at most half of
    # min(contact_half_width, radius) deep: coarse meshes get fewer layers (an even number)
    limit = 0.5 * min(g.contact_half_width, 0.5 * g.diameter)
    layers = g.contact_layers if layers is None else int(layers)
    while layers > 0 and layers * g.contact_element_size > limit * (1.0 + 1e-9):
        layers -= 2
    if layers != g.contact_layers:
        overrides.append(f"geometry.contact_layers={layers}")
    t0 = time.perf_counter()
    ds = sealehl.simulate("test_rig", overrides=overrides)
    wall = time.perf_counter() - t0
    t = ds["time"].values
    f = ds["friction_force"].values
    out = {"mesh_um": mesh_um, "dt_ms": dt_ms, "layers": layers, "growth": g.growth,
           "wall_s": wall,
           "status": ds.attrs.get("status", "?"), "failure": ds.attrs.get("failure", ""),
           "t_end": float(t[-1]) if t.size else math.nan, "steps": int(t.size - 1),
           "iterations": int(ds["newton_iterations"].values.sum())}
    if t.size >= 3:
        ts, fs, tv, fv = _peak(t, f)
        tb, tbc, fb = _breakaway(t, ds["relative_velocity"].values, ds["rod_velocity"].values, f)
        dt = ds["time_step"].values
        dt_break = float(dt[np.searchsorted(t, tb)]) if np.isfinite(tb) else math.nan
        dt_peak = float(dt[np.searchsorted(t, ts)])
        out.update(t_peak=ts, f_peak=fs, t_peak_fit=tv, f_peak_fit=fv,
                   t_break=tb, t_break_cross=tbc, f_break=fb, dt_break=dt_break,
                   dt_peak=dt_peak, dt_used_max=float(dt.max()))
    return out


def run_isolated(mesh_um: float, dt_ms: float, layers: int | None = None,
                 growth: float | None = None) -> dict:
    """:func:`single` in a fresh Python process (own jit compilation, crash contained)."""
    cmd = [sys.executable, os.path.abspath(__file__), "--single", str(mesh_um), str(dt_ms)]
    if layers is not None:
        cmd += ["--layers", str(layers)]
    if growth is not None:
        cmd += ["--growth", str(growth)]
    proc = subprocess.run(cmd, check=False, capture_output=True, text=True)
    for line in reversed(proc.stdout.splitlines()):
        if line.startswith("{"):
            return json.loads(line)
    tail = (proc.stderr or proc.stdout).strip().splitlines()[-3:]
    return {"mesh_um": mesh_um, "dt_ms": dt_ms, "status": "crashed",
            "failure": " | ".join(tail), "layers": -1, "wall_s": math.nan, "steps": 0, "iterations": 0,
            "t_end": math.nan}


def _row(r: dict) -> str:
    head = (f"{r['mesh_um']:6.0f} um ({r['layers']} layers, growth {r.get('growth', '?')})"
            f" {r['dt_ms']:5g} ms")
    if "f_peak" not in r:
        return f"{head}  {r['status']}: {r['failure']}"
    text = (f"{head}  peak {r['f_peak']:7.4f} N at {r['t_peak']:.4f} s"
            f" (fit {r['f_peak_fit']:7.4f} N at {r['t_peak_fit']:.4f} s)"
            f"  breakaway {r['t_break']:.4f} s (crossing {r['t_break_cross']:.4f} s)"
            f" F {r['f_break']:6.3f} N  dt there/at peak/max {r['dt_break'] * 1e3:.1f}/"
            f"{r['dt_peak'] * 1e3:.1f}/{r['dt_used_max'] * 1e3:.1f} ms  steps {r['steps']:4d}  its {r['iterations']:5d}"
            f"  wall {r['wall_s']:6.1f} s")
    if r["status"] != "completed":
        text += f"\n      FAILED at t = {r['t_end']:.4f} s: {r['failure']}"
    return text


def observed_order(h: list[float], f: list[float]) -> float:
    """Observed order from three levels h1 > h2 > h3 (Celik et al. 2008 for unequal ratios)."""
    r21, r32 = h[0] / h[1], h[1] / h[2]
    e21, e32 = f[0] - f[1], f[1] - f[2]
    if e32 == 0.0 or e21 == 0.0:
        return math.nan
    ratio = abs(e21 / e32)
    if abs(r21 - r32) < 1e-12:
        return math.log(ratio) / math.log(r21)
    s = math.copysign(1.0, e21 / e32)
    p = math.log(ratio) / math.log(r32)
    for _ in range(100):
        q = math.log((r32 ** p - s) / (r21 ** p - s))
        p_new = abs(math.log(ratio) + q) / math.log(r32)
        if abs(p_new - p) < 1e-10:
            break
        p = p_new
    return p


def report(title: str, key: str, runs: list[dict]) -> None:
    print(f"\n{title}")
    for r in runs:
        print("  " + _row(r))
    ok = [r for r in runs if "f_peak" in r and r["status"] == "completed"]
    for quantity in ("f_peak", "f_peak_fit", "t_break_cross", "f_break"):
        for a, b in itertools.pairwise(ok):
            change = (b[quantity] - a[quantity]) / b[quantity]
            print(f"  {quantity}: {a[key]:g} -> {b[key]:g}: {change * 100:+.2f} %")
        for a, b, c in zip(ok, ok[1:], ok[2:]):
            p = observed_order([a[key], b[key], c[key]], [a[quantity], b[quantity], c[quantity]])
            product = (a[quantity] - b[quantity]) * (b[quantity] - c[quantity])
            note = (" (a change is zero: undefined)" if product == 0.0 else
                    " (oscillating: the changes differ in sign)" if product < 0.0 else "")
            print(f"  {quantity}: observed order from {a[key]:g}/{b[key]:g}/{c[key]:g}:"
                  f" p = {p:.2f}{note}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="two coarsest levels only")
    parser.add_argument("--mesh", type=float, nargs="*", default=[160.0, 80.0, 40.0],
                        help="contact element sizes [um], coarse to fine")
    parser.add_argument("--dt", type=float, nargs="*", default=[40.0, 20.0, 10.0, 5.0],
                        help="solver.dt_max values [ms], coarse to fine")
    parser.add_argument("--layers", type=int, default=None,
                        help="geometry.contact_layers (even; fewer where too deep)")
    parser.add_argument("--growth", type=float, default=None,
                        help="geometry.growth (the case's grading into the bulk)")
    parser.add_argument("--single", type=float, nargs=2, metavar=("MESH_UM", "DT_MS"),
                        help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.single:
        print(json.dumps(single(*args.single, layers=args.layers, growth=args.growth)))
        return
    meshes = args.mesh[:2] if args.quick else args.mesh
    dts = args.dt[:2] if args.quick else args.dt
    print(f"default case, first 0.5 s; overrides: {'; '.join(BASE_OVERRIDES)}")
    done: dict[tuple[float, float], dict] = {}

    def get(mesh_um: float, dt_ms: float) -> dict:
        if (mesh_um, dt_ms) not in done:
            done[mesh_um, dt_ms] = run_isolated(mesh_um, dt_ms, args.layers, args.growth)
            print("  ran " + _row(done[mesh_um, dt_ms]), flush=True)
        return done[mesh_um, dt_ms]

    mesh_runs = [get(m, DEFAULT_DT_MS) for m in meshes]
    dt_runs = [get(DEFAULT_MESH_UM, d) for d in dts]
    if mesh_runs:
        report(f"(a) contact mesh size [um] at dt_max = {DEFAULT_DT_MS:.0f} ms", "mesh_um",
               mesh_runs)
    if dt_runs:
        report(f"(b) dt_max [ms] at {DEFAULT_MESH_UM:.0f} um", "dt_ms", dt_runs)
    total = sum(r["wall_s"] for r in done.values() if not math.isnan(r["wall_s"]))
    print(f"\n{len(done)} runs, {total:.0f} s of simulate() wall time")


if __name__ == "__main__":
    main()
