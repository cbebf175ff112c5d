"""Mesh convergence of the default case (issue 14): start-up, breakaway and the film at 30 mm/s.

    .venv/bin/python benchmarks/convergence_default_mesh.py [--mesh 80 40 20] [--dt 2.5]
        [--json FILE] [--combine A.json ...] [--save DIR] [--set KEY=VALUE ...]

Runs the bundled default case (``sealehl run`` without a case: the ground-steel rod, the 30 s
rest, the sliding-speed contact modulus, Persson flow factors) over the first second of its
history, the ramp from rest to 30 mm/s (``motion.points = [[0 s, 0], [1 s, 30 mm/s]]``), the
transient variant only, with one profile snapshot at 1 s and no frames. Each run is a fresh
process (its own compilation; a crash stays contained) at one ``geometry.contact_element_size``
and one fixed ``solver.dt_max`` (the first ``--dt``); further ``--dt`` values run at the
coarsest mesh, the time-step check (``--mesh 80 --dt 5 2.5 1.25``). The structured band under
the film keeps the case's layers unless they would be deeper than the mesher allows (then
fewer, an even number); the bulk keeps the case's grading.

Per run (:func:`measure`, which also reads a Dataset saved with ``--save``):

- breakaway: the first sample t > 5 ms with ``relative_velocity`` > 0.5 ``rod_velocity``, its
  linearly interpolated crossing time, the friction at that sample (``f_break``, the
  definition of ``convergence_default_case.py``) and the friction interpolated at the crossing
  (``f_break_cross``: less sensitive to the step, the force rises ~80 N/s there);
- start-up peak: the largest friction over 0 .. 0.5 s (sample and parabola vertex), its time,
  and whether it is interior (a local maximum, not the window's end);
- at t = 1 s (30 mm/s): the friction force (and its mean over 0.9 .. 1 s, ``f_last``), the
  solid share of the normal force, the smallest nodal film thickness (``min_film_thickness``;
  it sits at the last node before the cavitation, so it is a nodal value), and the central
  film thickness ``h_c``: the mean of the piecewise-linear film thickness over the central
  20 % of the contact, the contact being the interval where the total (fluid + solid) pressure
  exceeds 10 % of its maximum (edges interpolated linearly); also the mean film over the whole
  contact (``h_mean``), the film at the total pressure's maximum (``h_pmax``, at the vertex of
  the parabola through the largest node and its neighbours) and the node-to-node zigzag of the
  film inside the contact, mean |h_i - (h_i-1 + h_i+1)/2| / mean h (``h_zigzag``; 0 for a
  smooth profile, ~0.7 when every other node closes to half the gap).

Then for each quantity: the relative change from level to level, the observed order from the
three finest levels (Celik et al. 2008, J. Fluids Eng. 130, 078001; unequal ratios by their
fixed-point iteration), the Richardson extrapolation phi_ext = (r^p phi_1 - phi_2)/(r^p - 1)
(phi_1 the finest), the relative error of every level against phi_ext, and which levels meet
issue 14's targets: friction and h_c at 30 mm/s within 2 %, minimum film within 5 %, start-up
peak and breakaway force within 2 %. Where the changes oscillate in sign (no order) the finest
level stands in for phi_ext and the row says so.

``--json FILE`` writes every run (with the code's commit and path) and the analysis, after
each run too; ``--combine`` reads runs from earlier JSON files (results are deterministic, so
levels run in separate invocations combine), runs only the levels not in them, and reports all
together. ``--set KEY=VALUE`` (repeatable) adds case overrides to every run (for example
``--set film.couette_gap=central``, the film's former Couette gap); they are recorded with
each run, and only combined runs with the same overrides are reused.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import subprocess
import sys
import time

import numpy as np
from convergence_default_case import _breakaway, _peak, observed_order

BASE_OVERRIDES = [
    'motion.points=[["0 s", "0 mm/s"], ["1 s", "30 mm/s"]]',
    "output.frames=0",
    'output.snapshots=["1 s"]',
    "output.compare_stationary=false",
]
T_END = 1.0
T_STARTUP = 0.5
# quantity: (label, target relative error against the extrapolated value)
TARGETS = {
    "f_break": ("breakaway F [N]", 0.02),
    "f_peak": ("start-up peak F [N]", 0.02),
    "f_end": ("friction at 30 mm/s [N]", 0.02),
    "h_c": ("central film h_c [nm]", 0.02),
    "h_min": ("min film (nodal) [nm]", 0.05),
}
INFO = {
    "f_break_cross": "F at the breakaway crossing [N]",
    "t_break_cross": "breakaway t [s]",
    "t_peak": "start-up peak t [s]",
    "f_last": "mean F 0.9-1 s [N]",
    "h_mean": "mean film over the contact [nm]",
    "h_pmax": "film at p_max [nm]",
    "h_zigzag": "film zigzag (rel.)",
    "solid_share": "solid normal share",
    "width": "contact width [um]",
}


def _interp_crossing(x: np.ndarray, y: np.ndarray, i: int, j: int, level: float) -> float:
    """x where y crosses ``level`` between nodes i and j (linear)."""
    return float(x[i] + (x[j] - x[i]) * (level - y[i]) / (y[j] - y[i]))


def central_film(x: np.ndarray, h: np.ndarray, p: np.ndarray) -> dict:
    """Central and at-peak film of one profile (x sorted; p the total pressure)."""
    ok = np.isfinite(x)
    x, h, p = x[ok], h[ok], p[ok]
    order = np.argsort(x)
    x, h, p = x[order], h[order], p[order]
    k = int(np.argmax(p))
    level = 0.1 * p[k]
    lo = k
    while lo > 0 and p[lo - 1] > level:
        lo -= 1
    hi = k
    while hi < len(p) - 1 and p[hi + 1] > level:
        hi += 1
    x_lo = _interp_crossing(x, p, lo - 1, lo, level) if lo > 0 else float(x[0])
    x_hi = _interp_crossing(x, p, hi, hi + 1, level) if hi < len(p) - 1 else float(x[-1])
    xc, half = 0.5 * (x_lo + x_hi), 0.1 * (x_hi - x_lo)
    xs = np.unique(np.concatenate([[xc - half, xc + half],
                                   x[(x > xc - half) & (x < xc + half)]]))
    hc = float(np.trapezoid(np.interp(xs, x, h), xs) / (xs[-1] - xs[0]))
    xw = np.unique(np.concatenate([[x_lo, x_hi], x[(x > x_lo) & (x < x_hi)]]))
    h_mean = float(np.trapezoid(np.interp(xw, x, h), xw) / (x_hi - x_lo))
    # node-to-node zigzag inside the contact: mean |h_i - (h_i-1 + h_i+1)/2| over mean h
    # (the nodes inside whose neighbours are inside too)
    a, b = lo + 1, hi - 1
    inner = h[a:b + 1]
    mid = 0.5 * (h[a - 1:b] + h[a + 1:b + 2])
    zigzag = float(np.mean(np.abs(inner - mid)) / np.mean(inner)) if inner.size else math.nan
    xv = float(x[k])
    if 0 < k < len(p) - 1:
        a, b, _ = np.polyfit(x[k - 1:k + 2], p[k - 1:k + 2], 2)
        if a < 0.0 and x[k - 1] <= -b / (2.0 * a) <= x[k + 1]:
            xv = float(-b / (2.0 * a))
    return {"h_c": hc, "h_pmax": float(np.interp(xv, x, h)), "x_c": xc, "h_mean": h_mean,
            "h_zigzag": zigzag,
            "width": x_hi - x_lo, "x_pmax": xv, "nodes_in_contact": int(hi - lo + 1)}


def _commit() -> str:
    import sealehl

    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(sealehl.__file__))))
    try:
        out = subprocess.run(["git", "-C", root, "rev-parse", "--short", "HEAD"], check=False,
                             capture_output=True, text=True).stdout.strip()
    except OSError:
        out = ""
    return f"{out or '?'} ({os.path.dirname(sealehl.__file__)})"


def single(mesh_um: float, dt_ms: float, save: str | None = None,
           extra: list[str] | None = None) -> dict:
    """One run of the default case's first second; the measured quantities as a dict.

    ``save``: also write the run's Dataset to this NetCDF file (to look at the history);
    ``extra``: further case overrides (``--set``).
    """
    import sealehl

    overrides = [*BASE_OVERRIDES, f"geometry.contact_element_size={mesh_um * 1e-6!r}",
                 f"solver.dt_max={dt_ms * 1e-3!r}", *(extra or [])]
    g = sealehl.load_case("test_rig", overrides).geometry
    limit = 0.5 * min(g.contact_half_width, 0.5 * g.diameter)  # the band's allowed depth
    layers = g.contact_layers
    while layers > 0 and layers * g.contact_element_size > limit * (1.0 + 1e-9):
        layers -= 2
    if layers != g.contact_layers:
        overrides.append(f"geometry.contact_layers={layers}")
    t0 = time.perf_counter()
    ds = sealehl.simulate("test_rig", overrides=overrides)
    wall = time.perf_counter() - t0
    if save:
        ds.to_netcdf(save)
    return {"mesh_um": mesh_um, "dt_ms": dt_ms, "layers": layers, "growth": g.growth,
            "set": list(extra or []), "wall_s": wall, "code": _commit(), **measure(ds)}


def measure(ds) -> dict:
    """The measured quantities of one run's Dataset (also for a saved ``--save`` file)."""
    t = ds["time"].values
    f = ds["friction_force"].values
    out = {"film_nodes": int(np.isfinite(ds["x"].values[0]).sum()) if "x" in ds else 0,
           "status": ds.attrs.get("status", "?"), "failure": ds.attrs.get("failure", ""),
           "t_end": float(t[-1]) if t.size else math.nan, "steps": int(t.size - 1),
           "iterations": int(ds["newton_iterations"].values.sum())}
    if t.size < 3:
        return out
    tb, tbc, fb = _breakaway(t, ds["relative_velocity"].values, ds["rod_velocity"].values, f)
    w = t <= T_STARTUP + 1e-12
    ts, fs, tv, fv = _peak(t[w], f[w])
    i = int(np.argmax(f[w]))
    last = t >= T_END - 0.1 - 1e-12
    out.update(t_break=tb, t_break_cross=tbc, f_break=fb, t_peak=ts, f_peak=fs,
               f_break_cross=float(np.interp(tbc, t, f)) if np.isfinite(tbc) else math.nan,
               f_last=float(np.trapezoid(f[last], t[last]) / (t[last][-1] - t[last][0])),
               t_peak_fit=tv, f_peak_fit=fv, peak_interior=bool(0 < i < int(w.sum()) - 1),
               dt_used_max=float(ds["time_step"].values.max()))
    if out["status"] == "completed" and abs(t[-1] - T_END) < 1e-9:
        fn_s, fn_f = (float(ds[k].values[-1]) for k in ("normal_force_solid",
                                                        "normal_force_fluid"))
        out.update(f_end=float(f[-1]), f_end_solid=float(ds["friction_force_solid"].values[-1]),
                   fn_solid=fn_s, fn_fluid=fn_f, solid_share=fn_s / (fn_s + fn_f),
                   h_min=float(ds["min_film_thickness"].values[-1]) * 1e9)
        snap = ds.isel(snapshot=0) if "snapshot" in ds.dims else None
        if snap is not None and abs(float(snap["snapshot_time"]) - T_END) < 1e-9:
            x = snap["x"].values
            h = snap["film_thickness"].values
            p = snap["fluid_pressure"].values + snap["solid_pressure"].values
            c = central_film(x, h, p)
            out.update(h_c=c["h_c"] * 1e9, h_pmax=c["h_pmax"] * 1e9, width=c["width"] * 1e6,
                       x_c=c["x_c"], nodes_in_contact=c["nodes_in_contact"],
                       h_mean=c["h_mean"] * 1e9, h_zigzag=c["h_zigzag"],
                       p_max=float(np.nanmax(p)))
    return out


def run_isolated(mesh_um: float, dt_ms: float, save_dir: str | None = None,
                 extra: list[str] | None = None) -> dict:
    """:func:`single` in a fresh Python process (own jit compilation, crash contained)."""
    cmd = [sys.executable, os.path.abspath(__file__), "--single", str(mesh_um), str(dt_ms)]
    cmd += [f"--set={item}" for item in extra or []]
    if save_dir:
        cmd += ["--save", os.path.join(save_dir, f"mesh{mesh_um:g}um_dt{dt_ms:g}ms.nc")]
    t0 = time.perf_counter()
    proc = subprocess.run(cmd, check=False, capture_output=True, text=True)
    for line in reversed(proc.stdout.splitlines()):
        if line.startswith("{"):
            r = json.loads(line)
            r["process_s"] = time.perf_counter() - t0
            return r
    tail = (proc.stderr or proc.stdout).strip().splitlines()[-3:]
    return {"mesh_um": mesh_um, "dt_ms": dt_ms, "status": "crashed", "set": list(extra or []),
            "failure": " | ".join(tail), "layers": -1, "wall_s": math.nan, "steps": 0,
            "iterations": 0, "t_end": math.nan}


def _fmt(v, nd: int = 4) -> str:
    return "-" if v is None or (isinstance(v, float) and not math.isfinite(v)) else f"{v:.{nd}g}"


def _row(r: dict) -> str:
    head = f"{r['mesh_um']:5.0f} um {r['dt_ms']:4g} ms ({r['layers']} layers)"
    if "f_break" not in r:
        return f"{head}  {r['status']}: {r['failure']}"
    text = (f"{head}  break {_fmt(r['f_break'])} N at {r['t_break_cross']:.4f} s"
            f"  peak<=0.5s {_fmt(r['f_peak'])} N at {r['t_peak']:.3f} s"
            f"{'' if r['peak_interior'] else ' (window end)'}"
            f"  1 s: F {_fmt(r.get('f_end'))} N h_c {_fmt(r.get('h_c'))} nm"
            f" h_mean {_fmt(r.get('h_mean'))} nm h_min {_fmt(r.get('h_min'))} nm"
            f" zigzag {_fmt(r.get('h_zigzag'), 2)} solid share {_fmt(r.get('solid_share'), 3)}"
            f"  steps {r['steps']} its {r['iterations']} wall {r['wall_s']:.0f} s")
    if r["status"] != "completed":
        text += f"\n      FAILED at t = {r['t_end']:.4f} s: {r['failure']}"
    return text


def richardson(h: list[float], phi: list[float]) -> dict:
    """Observed order and extrapolation from the three finest levels (h descending)."""
    (h3, h2, h1), (f3, f2, f1) = h[-3:], phi[-3:]
    e32, e21 = f3 - f2, f2 - f1
    if e32 * e21 <= 0.0:
        return {"p": math.nan, "ext": f1, "note": "oscillating or zero change: finest level "
                "stands in"}
    p = observed_order([h3, h2, h1], [f3, f2, f1])
    r = h2 / h1
    return {"p": p, "ext": (r ** p * f1 - f2) / (r ** p - 1.0), "note": ""}


def analyse(runs: list[dict]) -> dict:
    """Changes, order, extrapolation and targets met, per quantity, over the completed runs."""
    ok = sorted((r for r in runs if r["status"] == "completed" and "h_c" in r),
                key=lambda r: -r["mesh_um"])
    result = {}
    if len(ok) < 2:
        return result
    h = [r["mesh_um"] for r in ok]
    for key in [*TARGETS, *INFO]:
        phi = [r[key] for r in ok]
        entry = {"levels": h, "values": phi}
        if len(ok) >= 3:
            entry.update(richardson(h, phi))
        else:
            entry.update(p=math.nan, ext=phi[-1], note="two levels: finest stands in")
        entry["errors"] = [(v - entry["ext"]) / entry["ext"] for v in phi]
        if key in TARGETS:
            entry["target"] = TARGETS[key][1]
            entry["meets"] = [abs(e) <= TARGETS[key][1] for e in entry["errors"]]
        result[key] = entry
    return result


def _default_mesh_um() -> float:
    """The bundled case's contact element size [um], marked as the default in the tables."""
    import sealehl

    return sealehl.load_case(None).geometry.contact_element_size * 1e6


def print_tables(runs: list[dict], analysis: dict) -> None:
    print("\nruns:")
    for r in sorted(runs, key=lambda r: (-r["mesh_um"], -r["dt_ms"])):
        print("  " + _row(r))
    if not analysis:
        return
    levels = next(iter(analysis.values()))["levels"]
    default = _default_mesh_um()
    print("\n| quantity | " + " | ".join(
        f"{m:g} um" + (" (default)" if math.isclose(m, default) else "") for m in levels)
          + " | extrapolated | p | errors vs extrapolated (target) |")
    print("|---" * (len(levels) + 4) + "|")
    for key, e in analysis.items():
        label = TARGETS.get(key, (INFO.get(key),))[0]
        errs = ", ".join(
            f"{m:g}: {err * 100:+.2f} %" + ("" if "meets" not in e else
                                            (" ok" if e["meets"][i] else " NO"))
            for i, (m, err) in enumerate(zip(levels, e["errors"], strict=True)))
        target = f" ({e['target'] * 100:g} %)" if "target" in e else ""
        note = f" [{e['note']}]" if e["note"] else ""
        print(f"| {label} | " + " | ".join(_fmt(v, 5) for v in e["values"])
              + f" | {_fmt(e['ext'], 5)} | {_fmt(e['p'], 3)} | {errs}{target}{note} |")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--mesh", type=float, nargs="*", default=[80.0, 40.0, 20.0],
                        help="contact element sizes [um], coarse to fine")
    parser.add_argument("--dt", type=float, nargs="*", default=[2.5],
                        help="solver.dt_max [ms]; the first is the mesh study's, further "
                        "values are run at the coarsest mesh (the time-step check)")
    parser.add_argument("--json", help="write runs and analysis to this file")
    parser.add_argument("--combine", nargs="*", default=[],
                        help="JSON files of earlier invocations whose runs are reused")
    parser.add_argument("--save", help="a folder for each run's Dataset (NetCDF)")
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                        help="a case override for every run (repeatable), e.g. "
                        "film.couette_gap=central")
    parser.add_argument("--single", type=float, nargs=2, metavar=("MESH_UM", "DT_MS"),
                        help=argparse.SUPPRESS)
    args = parser.parse_args()
    for item in args.set:
        if "=" not in item:
            parser.error(f"--set {item!r}: expected KEY=VALUE (a case override)")
    if args.single:
        print(json.dumps(single(*args.single, save=args.save, extra=args.set)))
        return
    done: dict[tuple[float, float], dict] = {}
    for name in args.combine:
        with open(name) as fh:
            for r in json.load(fh)["runs"]:
                if r.get("set", []) == args.set:  # runs of other overrides are not these
                    done[r["mesh_um"], r["dt_ms"]] = r
    print(f"default case, 0 .. 1 s; overrides: {'; '.join([*BASE_OVERRIDES, *args.set])}")
    wanted = [(m, args.dt[0]) for m in args.mesh]
    wanted += [(args.mesh[0] if args.mesh else 80.0, d) for d in args.dt[1:]]
    for key in wanted:
        if key not in done:
            done[key] = run_isolated(*key, save_dir=args.save, extra=args.set)
            print("  ran " + _row(done[key]), flush=True)
            if args.json:  # keep what has finished if a later level is stopped
                with open(args.json, "w") as fh:
                    json.dump({"runs": list(done.values())}, fh, indent=1)
    runs = list(done.values())
    dt0 = args.dt[0]
    mesh_runs = [r for r in runs if r["dt_ms"] == dt0]
    analysis = analyse(mesh_runs)
    print_tables(runs, analysis)
    for d in args.dt[1:]:
        a = done.get((args.mesh[0], dt0))
        b = done.get((args.mesh[0], d))
        if a and b and "h_c" in a and "h_c" in b:
            changes = ", ".join(f"{k} {(b[k] - a[k]) / a[k] * 100:+.2f} %"
                                for k in [*TARGETS, "t_break_cross"])
            print(f"\ndt_max {dt0:g} -> {d:g} ms at {args.mesh[0]:g} um: {changes}")
    if args.json:
        with open(args.json, "w") as fh:
            json.dump({"runs": runs, "dt_ms": dt0, "analysis": analysis}, fh, indent=1)


if __name__ == "__main__":
    main()
