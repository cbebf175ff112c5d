"""The standard figures of a run, drawn from the results Dataset alone.

Every function takes the run's Dataset (the layout of :mod:`sealehl.results`), a path and
optionally ``stationary``, the Dataset of the stationary comparison run (rod velocity as the
relative velocity, no dh/dt), drawn dashed. Each returns the path written, or None when the
Dataset lacks the data for that figure (never an error). From Python::

    from sealehl.io.netcdf import load_results
    from sealehl.plots import standard_plots

    ds, stationary = load_results("out/results.nc")
    standard_plots(ds, "figures/", stationary=stationary)
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import xarray as xr

from ..output_variables import FRAME_PREFIX
from .backend import STATIONARY_STYLE
from .backend import pyplot as _pyplot

#: Line colours: total friction, solid (asperity) and fluid parts, gap.
_C_FRICTION, _C_SOLID, _C_FLUID, _C_GAP = "C0", "C1", "C2", "C4"
#: Branch colours of the friction-velocity loop.
_BRANCH = {1: ("C3", "acceleration"), -1: ("C0", "deceleration"), 0: ("0.5", "constant speed")}
#: Stationary (comparison) run: dashed.
_STAT = STATIONARY_STYLE
#: Panel columns of the profile figure; more snapshots go on further pairs of rows.
_MAX_COLUMNS = 4


def _n_steps(ds: xr.Dataset | None) -> int:
    return 0 if ds is None or "time" not in ds.dims else int(ds.sizes["time"])


def _has(ds: xr.Dataset | None, *names: str) -> bool:
    return ds is not None and all(n in ds for n in names)


def _rod_velocity_at(ds: xr.Dataset, t: float) -> float | None:
    """The rod velocity at time ``t`` (linear between recorded steps), or None."""
    if not _has(ds, "rod_velocity") or _n_steps(ds) == 0:
        return None
    return float(np.interp(t, ds["time"].values, ds["rod_velocity"].values))


def _match(other: xr.Dataset | None, dim: str, t: float) -> int | None:
    """The index along ``dim`` (snapshot or frame) of ``other`` recorded at time ``t``."""
    name = f"{dim}_time"
    if other is None or name not in other:
        return None
    times = np.atleast_1d(other[name].values)
    hits = np.flatnonzero(np.abs(times - t) <= 1e-9 * max(1.0, abs(t)))
    return int(hits[0]) if hits.size else None


def _label(t: float, v: float | None) -> str:
    text = f"t = {t:.4g} s"
    return text if v is None else text + f", v rod = {v * 1e3:.3g} mm/s"


def plot_friction(ds: xr.Dataset, path: str | Path,
                  stationary: xr.Dataset | None = None) -> Path | None:
    """Friction force over time with the rod and relative velocity (like the paper's Fig. 12).

    Transient run solid (with its solid and fluid parts, thin), the stationary run dashed;
    the velocities in mm/s on the right axis. None without ``friction_force``.
    """
    if not _has(ds, "friction_force") or _n_steps(ds) == 0:
        return None
    path = Path(path)
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(7, 4), constrained_layout=True)
    t = ds["time"].values
    compare = _has(stationary, "friction_force") and _n_steps(stationary) > 0
    ax.plot(t, ds["friction_force"].values, "-", color=_C_FRICTION,
            label="friction force" + (" (transient)" if compare else ""))
    if compare:
        ax.plot(stationary["time"].values, stationary["friction_force"].values, _STAT,
                color=_C_FRICTION, label="friction force (stationary)")
    if "friction_force_solid" in ds:
        for name, color, text in (("friction_force_solid", _C_SOLID, "solid part"),
                                  ("friction_force_fluid", _C_FLUID, "fluid part")):
            if name in ds:
                ax.plot(t, ds[name].values, "-", lw=0.8, color=color, label=text)
    ax.set_xlabel("time [s]")
    ax.set_ylabel("force [N]")
    handles, labels = ax.get_legend_handles_labels()
    if "rod_velocity" in ds:
        ax2 = ax.twinx()
        ax2.plot(t, ds["rod_velocity"].values * 1e3, "k-", lw=0.8, alpha=0.7, label="v rod")
        if "relative_velocity" in ds:
            ax2.plot(t, ds["relative_velocity"].values * 1e3, "-.", color="0.4", lw=0.8,
                     label="v rel")
        ax2.set_ylabel("velocity [mm/s]")
        h2, l2 = ax2.get_legend_handles_labels()
        handles, labels = handles + h2, labels + l2
    ax.legend(handles, labels, loc="best", fontsize=8)
    ax.set_title(ds.attrs.get("case_title", "sealehl"))
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


#: The profile curves: variable, colour, legend text, panel (0 pressure, 1 gap), scale.
_CURVES = (("fluid_pressure", _C_FRICTION, "fluid pressure", 0, 1e-6),
           ("solid_pressure", _C_SOLID, "solid pressure", 0, 1e-6),
           ("film_thickness", _C_GAP, "gap h", 1, 1e6))


def _curves(prof: xr.Dataset, prefix: str = ""):
    """(variable, colour, text, panel, x in mm, value in MPa or µm) of one profile."""
    x = prof[prefix + "x"].values
    ok = np.isfinite(x)
    for name, color, text, panel, scale in _CURVES:
        if prefix + name in prof:
            yield name, color, text, panel, x[ok] * 1e3, prof[prefix + name].values[ok] * scale


def _draw_profile(ax_p, ax_h, prof: xr.Dataset, style: str, suffix: str,
                  prefix: str = "") -> dict:
    """Fluid and solid pressure (MPa) on ``ax_p`` and the gap (µm) on ``ax_h``; the lines."""
    return {name: (ax_p, ax_h)[panel].plot(x, y, style, color=color, label=text + suffix)[0]
            for name, color, text, panel, x, y in _curves(prof, prefix)}


def plot_profiles(ds: xr.Dataset, path: str | Path,
                  stationary: xr.Dataset | None = None) -> Path | None:
    """Fluid and solid pressure and gap along x at each snapshot (like the paper's Fig. 13).

    One panel column per snapshot, pressures on top, gap below, each column titled with its
    time and rod velocity (more than four snapshots: further pairs of rows); the stationary
    run's snapshot at the same time dashed. None without snapshots.
    """
    if not _has(ds, "x", "snapshot_time") or ds.sizes.get("snapshot", 0) == 0:
        return None
    path = Path(path)
    plt = _pyplot()
    n = ds.sizes["snapshot"]
    columns = min(n, _MAX_COLUMNS)
    pairs = -(-n // columns)
    fig, axes = plt.subplots(2 * pairs, columns, figsize=(max(3.3 * columns + 0.7, 6), 5.6 * pairs),
                             sharex=True, squeeze=False, constrained_layout=True)
    for k in range(pairs * columns):
        row, col = 2 * (k // columns), k % columns
        ax_p, ax_h = axes[row, col], axes[row + 1, col]
        if k >= n:
            ax_p.set_visible(False)
            ax_h.set_visible(False)
            continue
        if k:
            ax_p.sharey(axes[0, 0])
            ax_h.sharey(axes[1, 0])
        snap = ds.isel(snapshot=k)
        t = float(snap["snapshot_time"])
        j = _match(stationary, "snapshot", t)
        _draw_profile(ax_p, ax_h, snap, "-", "" if j is None else " (transient)")
        if j is not None:
            _draw_profile(ax_p, ax_h, stationary.isel(snapshot=j), _STAT, " (stationary)")
        ax_p.set_title(_label(t, _rod_velocity_at(ds, t)), fontsize=9)
        if col == 0:
            ax_p.set_ylabel("pressure [MPa]")
            ax_h.set_ylabel("gap h [µm]")
        ax_h.set_xlabel("x [mm]")
        ax_h.set_yscale("log")  # nm-to-mm gaps: the contact is invisible on a linear axis
        ax_h.tick_params(labelbottom=True)
    axes[0, 0].legend(fontsize=7)
    axes[1, 0].legend(fontsize=7)
    fig.suptitle(ds.attrs.get("case_title", "sealehl"), fontsize=10)
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def _branches(t: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Per interval between recorded steps: +1 the speed |v| grows, -1 it falls, 0 steady."""
    speed = np.abs(v)
    tol = 1e-9 * max(float(np.max(speed)), 1e-300)
    d = np.diff(speed)
    return np.where(d > tol, 1, np.where(d < -tol, -1, 0))


def _plot_loop(ax, v_mm: np.ndarray, f: np.ndarray, branch: np.ndarray, style: str,
               suffix: str, seen: set) -> None:
    """Friction over rod velocity, each run of equal branch one polyline in its colour."""
    start = 0
    for i in range(1, len(branch) + 1):
        if i == len(branch) or branch[i] != branch[start]:
            color, text = _BRANCH[int(branch[start])]
            key = (text, style)
            ax.plot(v_mm[start:i + 1], f[start:i + 1], style, color=color,
                    label=None if key in seen else text + suffix)
            seen.add(key)
            start = i


def plot_friction_cycle(ds: xr.Dataset, path: str | Path,
                        stationary: xr.Dataset | None = None) -> Path | None:
    """Friction force and rod velocity over the whole history, and friction over rod velocity
    (a Stribeck-like loop, acceleration and deceleration branches in their own colours; like
    the paper's Fig. 14). None without ``friction_force`` and ``rod_velocity`` over more than
    two steps."""
    if not _has(ds, "friction_force", "rod_velocity") or _n_steps(ds) <= 2:
        return None
    path = Path(path)
    plt = _pyplot()
    fig, (ax_t, ax_v) = plt.subplots(1, 2, figsize=(11, 4), constrained_layout=True)
    compare = _has(stationary, "friction_force", "rod_velocity") and _n_steps(stationary) > 1
    runs = [(ds, "-", " (transient)" if compare else "")]
    if compare:
        runs.append((stationary, _STAT, " (stationary)"))
    seen: set = set()
    for run, style, suffix in runs:
        t, f, v = (run[k].values for k in ("time", "friction_force", "rod_velocity"))
        ax_t.plot(t, f, style, color=_C_FRICTION, label="friction force" + suffix)
        _plot_loop(ax_v, v * 1e3, f, _branches(t, v), style, suffix, seen)
    ax_t.set_xlabel("time [s]")
    ax_t.set_ylabel("friction force [N]")
    ax_r = ax_t.twinx()
    ax_r.plot(ds["time"].values, ds["rod_velocity"].values * 1e3, "k-", lw=0.8, alpha=0.7,
              label="v rod")
    ax_r.set_ylabel("rod velocity [mm/s]")
    h1, l1 = ax_t.get_legend_handles_labels()
    h2, l2 = ax_r.get_legend_handles_labels()
    ax_t.legend(h1 + h2, l1 + l2, loc="best", fontsize=8)
    ax_t.set_title(ds.attrs.get("case_title", "sealehl"), fontsize=9)
    ax_v.set_xlabel("rod velocity [mm/s]")
    ax_v.set_ylabel("friction force [N]")
    ax_v.legend(loc="best", fontsize=8)
    ax_v.set_title("friction over rod velocity", fontsize=9)
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def _limits(arrays, floor_zero: bool) -> tuple[float, float]:
    """Axis limits holding every finite value of ``arrays`` (5 % margin)."""
    finite = [a[np.isfinite(a)] for a in arrays]
    finite = [a for a in finite if a.size]
    if not finite:
        return 0.0, 1.0
    lo = min(float(a.min()) for a in finite)
    hi = max(float(a.max()) for a in finite)
    if floor_zero:
        lo = min(lo, 0.0)
    pad = 0.05 * (hi - lo) if hi > lo else max(abs(hi), 1.0) * 0.05
    return lo - pad, hi + pad


def _log_limits(arrays) -> tuple[float, float]:
    """Log-axis limits holding every positive finite value of ``arrays`` (a factor 1.5)."""
    pos = [a[np.isfinite(a) & (a > 0)] for a in arrays]
    pos = [a for a in pos if a.size]
    if not pos:
        return 1e-3, 1.0
    return min(float(a.min()) for a in pos) / 1.5, max(float(a.max()) for a in pos) * 1.5


def animate_contact(ds: xr.Dataset, path: str | Path, stationary: xr.Dataset | None = None,
                    *, fps: int = 10, dpi: int = 100) -> Path | None:
    """An animated GIF of the contact zone: fluid and solid pressure and gap along x at each
    animation frame (``[output] frames``), labelled with time and rod velocity; the stationary
    run's frame at the same time dashed. One GIF frame per recorded frame. None without
    frames."""
    px = FRAME_PREFIX
    if not _has(ds, px + "x", "frame_time") or ds.sizes.get("frame", 0) == 0:
        return None
    from PIL import Image

    path = Path(path)
    plt = _pyplot()
    n = ds.sizes["frame"]
    times = np.atleast_1d(ds["frame_time"].values)
    pairs = [(k, _match(stationary, "frame", float(times[k]))) for k in range(n)]
    runs = [ds] + ([stationary] if any(j is not None for _, j in pairs) else [])
    x_mm = [r[px + "x"].values * 1e3 for r in runs if px + "x" in r]
    p_mpa = [r[px + name].values * 1e-6 for r in runs
             for name in ("fluid_pressure", "solid_pressure") if px + name in r]
    h_um = [r[px + "film_thickness"].values * 1e6 for r in runs if px + "film_thickness" in r]

    fig, (ax_p, ax_h) = plt.subplots(2, 1, figsize=(6.4, 4.8), sharex=True)
    ax_p.set_xlim(*_limits(x_mm, False))
    ax_p.set_ylim(*_limits(p_mpa, True))
    ax_h.set_yscale("log")  # nm-to-mm gaps: the contact is invisible on a linear axis
    ax_h.set_ylim(*_log_limits(h_um))
    ax_p.set_ylabel("pressure [MPa]")
    ax_h.set_ylabel("gap h [µm]")
    ax_h.set_xlabel("x [mm]")
    case_title = ds.attrs.get("case_title", "sealehl")

    def heading(t: float) -> str:
        return f"{case_title}\n{_label(t, _rod_velocity_at(ds, t))}"  # two lines: long titles

    title = ax_p.set_title(heading(float(times[0])), fontsize=9)  # sized for tight_layout
    # the lines are drawn once and then given each frame's data (a fixed layout: fast)
    compare = len(runs) > 1
    lines = [_draw_profile(ax_p, ax_h, ds.isel(frame=0), "-",
                           " (transient)" if compare else "", prefix=px)]
    if compare:
        j0 = next(j for _, j in pairs if j is not None)
        lines.append(_draw_profile(ax_p, ax_h, stationary.isel(frame=j0), _STAT,
                                   " (stationary)", prefix=px))
    ax_p.legend(fontsize=7, loc="upper right")
    fig.tight_layout()
    fig.set_dpi(dpi)
    # blitting: axes, ticks and legend are drawn once into a background; each frame draws
    # only its lines and title over it (a full redraw lays out every tick label again, 3 s
    # for the rig's 30 frames)
    moving = [title, *(line for drawn in lines for line in drawn.values())]
    for artist in moving:
        artist.set_animated(True)
    canvas = fig.canvas
    canvas.draw()
    background = canvas.copy_from_bbox(fig.bbox)
    images = []
    for k, j in pairs:
        for run, index, drawn in ((ds, k, lines[0]),
                                  *([(stationary, j, lines[1])] if compare else [])):
            for name, *_, x, y in (_curves(run.isel(frame=index), px)
                                   if index is not None else ()):
                drawn[name].set_data(x, y)
            for line in drawn.values():
                line.set_visible(index is not None)
        title.set_text(heading(float(times[k])))
        canvas.restore_region(background)
        for artist in moving:
            fig.draw_artist(artist)
        images.append(Image.fromarray(np.asarray(canvas.buffer_rgba())).convert("RGB"))
    plt.close(fig)
    # one palette for all frames, from the first, middle and last (quantizing each frame with
    # its own palette took 0.6 of the 1 s)
    w, h = images[0].size
    picks = [images[0], images[len(images) // 2], images[-1]]
    strip = Image.new("RGB", (w, h * len(picks)))
    for k, im in enumerate(picks):
        strip.paste(im, (0, k * h))
    palette = strip.quantize(colors=255, method=Image.Quantize.MEDIANCUT)
    frames = [im.quantize(palette=palette, dither=Image.Dither.NONE) for im in images]
    frames[0].save(path, save_all=True, append_images=frames[1:], duration=round(1000 / fps),
                   loop=0)
    return path


#: The standard figures: file name and the function drawing it.
FIGURES = (
    ("friction.png", plot_friction),
    ("profiles.png", plot_profiles),
    ("friction_cycle.png", plot_friction_cycle),
    ("contact.gif", animate_contact),
)


def standard_plots(ds: xr.Dataset, folder: str | Path,
                   stationary: xr.Dataset | None = None) -> list[Path]:
    """Every standard figure (:data:`FIGURES`, and ``cycles.png`` of a stroke motion) the
    Dataset has data for, into ``folder``."""
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    written = []
    from .cycles import plot_cycles  # (it draws with this module's backend and styles)

    for name, draw in (*FIGURES, ("cycles.png", plot_cycles)):
        out = draw(ds, folder / name, stationary=stationary)
        if out is not None:
            written.append(out)
    return written
