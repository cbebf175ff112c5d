"""The figure of ``sealehl stribeck`` (``stribeck.png``), drawn from the curve Dataset alone
(:func:`sealehl.studies.stribeck.curve_dataset`): friction against speed on a log axis with
its solid and fluid parts, the film ratio h / sigma on a second axis, the regimes shaded."""

from __future__ import annotations

import numpy as np
import xarray as xr

#: Shade of each regime.
REGIME_COLOURS = {"boundary": "#f4cccc", "mixed": "#fff2cc", "full film": "#d0e0f3"}


def regime_spans(speed, regimes) -> list[tuple[float, float, str]]:
    """(from, to, regime) bands along the speed axis: each point's regime from the geometric
    mid-point to its neighbours (the ends half a spacing beyond the outer points)."""
    v = np.asarray(speed, float)
    if len(v) == 0:
        return []
    logv = np.log(v)
    step = np.diff(logv)
    pad = step[0] / 2 if len(v) > 1 else np.log(2.0)
    pad_end = step[-1] / 2 if len(v) > 1 else np.log(2.0)
    edges = np.exp(np.concatenate([[logv[0] - pad], (logv[1:] + logv[:-1]) / 2,
                                   [logv[-1] + pad_end]]))
    spans: list[tuple[float, float, str]] = []
    for i, r in enumerate(regimes):
        r = str(r)
        if spans and spans[-1][2] == r:
            spans[-1] = (spans[-1][0], float(edges[i + 1]), r)
        else:
            spans.append((float(edges[i]), float(edges[i + 1]), r))
    return spans


def stribeck_figure(ds: xr.Dataset):
    """Friction (total, solid, fluid) [N, log] against speed [m/s, log], the film ratios
    h_c / sigma and h_min / sigma on a second (log) axis, the regimes shaded; points that did
    not meet the steady-state criterion drawn hollow, failed points left out."""
    from matplotlib.figure import Figure

    fig = Figure(figsize=(7.2, 4.6), layout="constrained")
    ax = fig.add_subplot()
    v = ds["speed"].values
    for lo, hi, r in regime_spans(v, ds["regime"].values):
        if r in REGIME_COLOURS:
            ax.axvspan(lo, hi, color=REGIME_COLOURS[r], alpha=0.8, lw=0, zorder=0)
    steady = ds["steady"].values == 1
    lines = []
    for name, style, label in (("friction_force", "o-", "friction (total)"),
                               ("friction_force_solid", "s--", "solid (asperities)"),
                               ("friction_force_fluid", "^--", "fluid (shear)")):
        y = ds[name].values
        is_total = name == "friction_force"  # (drawn on top of its parts)
        (line,) = ax.semilogx(v, y, style, lw=2.0 if is_total else 1.0,
                              ms=6 if is_total else 4, label=label, zorder=5 if is_total else 3)
        lines.append(line)
        if (~steady).any():
            ax.semilogx(v[~steady], y[~steady], "o", ms=7, mfc="white",
                        mec=line.get_color(), zorder=4)
    ax.set_xlabel("rod speed [m/s]")
    ax.set_ylabel("friction force [N]")
    total = ds["friction_force"].values
    if np.isfinite(total).any() and np.nanmin(total) > 0:
        # log: the curve spans decades; the parts below a fifth of the smallest total drop out
        ax.set_yscale("log")
        ax.set_ylim(0.2 * np.nanmin(total), 2.0 * np.nanmax(total))
    ax.grid(True, which="both", alpha=0.3)
    ax2 = ax.twinx()
    sigma = float(ds.attrs.get("rms_roughness", np.nan))
    if np.isfinite(sigma) and np.isfinite(ds["film_ratio"].values).any():
        (l1,) = ax2.semilogy(v, ds["film_ratio"].values, "k-", lw=1.0,
                             label=r"$h_c/\sigma$ (right)")
        (l2,) = ax2.semilogy(v, ds["min_film_ratio"].values, "k:", lw=1.0,
                             label=r"$h_{min}/\sigma$ (right)")
        ax2.set_ylabel(rf"film / rms roughness ($\sigma$ = {sigma * 1e6:.3g} µm)")
        lines += [l1, l2]
    else:
        (l1,) = ax2.loglog(v, ds["central_film_thickness"].values * 1e9, "k-", lw=1.0,
                           label="central film [nm] (right)")
        ax2.set_ylabel("central film [nm]")
        lines.append(l1)
    from matplotlib.patches import Patch

    shaded = [Patch(color=REGIME_COLOURS[r], label=r) for r in REGIME_COLOURS
              if r in set(map(str, ds["regime"].values))]
    ax.legend(handles=lines + shaded, fontsize=8, loc="upper center", framealpha=0.9)
    title = str(ds.attrs.get("title", "Stribeck curve"))
    ax.set_title(title if len(title) < 90 else title[:87] + "...", fontsize=9)
    return fig
