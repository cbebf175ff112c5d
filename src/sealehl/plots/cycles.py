"""``cycles.png``: the strokes and cycles of a stroke motion (:mod:`sealehl.cycles`) — friction
per stroke (mean while moving, and the peak: breakaway at the reversal) and the oil carried out
and back and the leakage per cycle, with the stationary comparison run dashed."""

from __future__ import annotations

from pathlib import Path

import xarray as xr

from .backend import STATIONARY_STYLE, pyplot

#: Colours of the outstroke and the instroke.
_C_OUT, _C_IN, _C_LEAK = "C3", "C0", "k"


def plot_cycles(ds: xr.Dataset, path: str | Path,
                stationary: xr.Dataset | None = None) -> Path | None:
    """Friction per stroke and oil volumes per cycle over the cycles; None without them."""
    if "leakage" not in ds or ds.sizes.get("cycle", 0) == 0:
        return None
    path = Path(path)
    plt = pyplot()
    fig, (ax_f, ax_v) = plt.subplots(1, 2, figsize=(11, 4), constrained_layout=True)
    runs = [(ds, "-", "")]
    if stationary is not None and "leakage" in stationary and stationary.sizes.get("cycle", 0):
        runs.append((stationary, STATIONARY_STYLE, " (stationary)"))
    for run, style, suffix in runs:
        c = run["cycle"].values
        for stroke, color in (("out", _C_OUT), ("in", _C_IN)):
            ax_f.plot(c, run["stroke_friction_mean"].sel(stroke=stroke), style + "o",
                      color=color, label=f"{stroke}stroke, mean" + suffix)
            ax_f.plot(c, run["stroke_friction_peak"].sel(stroke=stroke), style + "^",
                      color=color, alpha=0.6, label=f"{stroke}stroke, peak" + suffix)
        scale = 1e9  # m^3 -> mm^3
        ax_v.plot(c, run["volume_carried_out"] * scale, style + "o", color=_C_OUT,
                  label="carried out" + suffix)
        ax_v.plot(c, run["volume_carried_back"] * scale, style + "o", color=_C_IN,
                  label="carried back" + suffix)
        ax_v.plot(c, run["leakage"] * scale, style + "s", color=_C_LEAK,
                  label="leakage (out - back)" + suffix)
    ax_f.axhline(0.0, color="0.7", lw=0.8)
    ax_f.set_xlabel("cycle")
    ax_f.set_ylabel("friction force on the seal, along +x [N]")
    ax_f.set_title(ds.attrs.get("case_title", "sealehl"), fontsize=9)
    ax_f.legend(loc="best", fontsize=7)
    ax_v.axhline(0.0, color="0.7", lw=0.8)
    ax_v.set_xlabel("cycle")
    ax_v.set_ylabel("oil volume through the air-side edge [mm³]")
    ax_v.set_title("oil carried out and back per cycle", fontsize=9)
    ax_v.legend(loc="best", fontsize=7)
    for ax in (ax_f, ax_v):
        ax.set_xticks(ds["cycle"].values)
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path
