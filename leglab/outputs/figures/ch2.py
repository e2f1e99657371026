"""Thesis ch. II figures: the spring-mass sweep (Fig. 5)."""
from __future__ import annotations

import os

from leglab.results import SweepResult
from leglab.util.figure import save_png, subplots


def sweep_figure(sweep: SweepResult, path: str | os.PathLike) -> str:
    """The three contour maps of a spring-mass sweep (ch. II Fig. 5: distance, leg shortening, active force) with
    the optimum marked, as one PNG (atomic).

    Args:
        sweep: the result of :func:`leglab.analytic.springmass.sweep`.
        path: the ``.png`` file.

    Returns:
        The path as text.
    """
    s = sweep
    fig, axes = subplots(1, 3, figsize=(14, 4.2), dpi=110)
    for ax, key, label, fmt in zip(axes, ("distance", "max_leg_shortening", "max_active_force"),
                                   ("jump distance (m)", "max. leg shortening (m)", "max. active force (N)"),
                                   ("%.2f", "%.2f", "%.0f")):
        c = ax.contour(s.alpha0_deg, s.k / 1e3, getattr(s, key), levels=12, cmap="viridis")
        ax.clabel(c, fmt=fmt, fontsize=7)
        ax.plot(s.optimum["alpha0_deg"], s.optimum["k"] / 1e3, "k+", ms=12, mew=2)
        ax.set_xlabel("angle of attack (deg)"), ax.set_ylabel("leg stiffness (kN/m)"), ax.set_title(label)
    edge = [name for name, v, grid in (("angle", s.optimum["alpha0_deg"], s.alpha0_deg), ("stiffness", s.optimum["k"], s.k))
            if v in (grid[0], grid[-1])]
    note = f" (on the grid's {' and '.join(edge)} edge: the maximum may lie outside)" if edge else ""
    for ax in axes:
        ax.axhline(s.minimal_stiffness / 1e3, color="k", lw=0.8, ls="--")
    fig.suptitle(f"{s.model}: optimum {s.optimum['distance']:.2f} m at {s.optimum['alpha0_deg']:.1f} deg, "
                 f"{s.optimum['k'] / 1e3:.1f} kN/m{note}; dashed: minimal stiffness (99 % of the optimum) "
                 f"{s.minimal_stiffness / 1e3:.1f} kN/m", fontsize=10)
    fig.tight_layout()
    return save_png(fig, path)
