"""The ground reaction force of any result against time (a still figure, beside the video's GRF panel)."""
from __future__ import annotations

import os

import numpy as np

from leglab.results import SimulationResult
from leglab.util.figure import save_png, subplots
from leglab.util.io import check_writable


def grf_figure(result: SimulationResult, path: str | os.PathLike, *, title: str = "", peaks: dict | None = None,
               t_max: float | None = None, bands: dict | None = None) -> str:
    """Fx and Fy against time as PNG, written atomically.

    Args:
        result: any result with a GRF.
        path: the ``.png`` file.
        title: the figure title.
        peaks: {label: (value N, time s)} to mark (None values are skipped).
        t_max: draw up to this time (s); None for all.
        bands: {label: (low N, high N)} force ranges to shade (e.g. the thesis's stated peak ranges).

    Returns:
        The path written, as text.
    """
    path = check_writable(path)
    fig, ax = subplots(figsize=(7, 4), dpi=120)
    sel = np.ones(result.t.size, bool) if t_max is None else result.t <= t_max
    ax.plot(result.t[sel] * 1e3, result.grf[sel, 1], label="$F_y$", color="tab:blue")
    ax.plot(result.t[sel] * 1e3, result.grf[sel, 0], label="$F_x$", color="tab:orange")
    for label, (val, t) in (peaks or {}).items():
        if val is None or t is None:
            continue
        ax.plot(t * 1e3, val, "o", color="k")
        ax.annotate(f"{label}: {val:.0f} N @ {t * 1e3:.1f} ms", (t * 1e3, val), textcoords="offset points",
                    xytext=(6, 6), fontsize=8)
    for i, (label, (lo, hi)) in enumerate((bands or {}).items()):
        ax.axhspan(lo, hi, color=f"C{i + 2}", alpha=0.15, label=f"thesis: {label}")
    ax.axhline(0.0, color="0.6", lw=0.8)
    ax.set_xlabel("time (ms)")
    ax.set_ylabel("ground reaction force (N)")
    ax.set_title(title or result.model)
    ax.legend(loc="upper right", fontsize=7 if bands else None)
    fig.tight_layout()
    return save_png(fig, path)
