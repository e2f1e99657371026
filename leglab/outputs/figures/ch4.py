"""Thesis ch. IV figures: the two-segment leg's traces and work loops (Figs. 2-4), its distance grids (Figs. 5, 6)
and the optimal angle of attack against speed (Fig. 7)."""
from __future__ import annotations

import os
from collections.abc import Sequence

import numpy as np

from leglab.analytic import twoseg
from leglab.util.figure import save_png, subplots


def twoseg_figures(result, path):
    """Ch. IV Figs. 2-4 in one PNG: GRF and MTC force, CE and SE strain, work loops, power."""
    t = result.t * 1e3
    loops = twoseg.work_loops(result)
    fig, ax = subplots(2, 2, figsize=(10, 7), dpi=110)
    ax[0, 0].plot(t, result.f_g / 1e3, label="GRF $F_G$")
    ax[0, 0].plot(t, result.fse["knee_extensor"] / 1e3, label="MTC force")
    ax[0, 0].set_ylabel("force (kN)"), ax[0, 0].legend(fontsize=8), ax[0, 0].set_title("Fig. 2A")
    ax[0, 1].plot(t, 100 * result.ce_strain, label="CE")
    ax[0, 1].plot(t, 100 * result.se_strain, label="SE")
    ax[0, 1].set_ylabel("strain (%)"), ax[0, 1].legend(fontsize=8), ax[0, 1].set_title("Fig. 2B")
    l_mtc, l_ce, l_se = result.l_mtc, result.lce["knee_extensor"], result.lse["knee_extensor"]
    for label, x, f in (("MTC", l_mtc - l_mtc[0], result.fse["knee_extensor"]), ("CE", l_ce - l_ce[0], result.f_ce),
                        ("SE", l_se - l_se[0], result.fse["knee_extensor"]), ("PE", l_ce - l_ce[0], result.f_pe)):
        ax[1, 0].plot(1e3 * x, f / 1e3, label=label)
    leg = result.leg_length
    ax2 = ax[1, 0].twiny()
    ax2.plot(1e3 * (leg[0] - leg), result.f_g / 1e3, "k--", lw=1, label="leg (top axis)")
    ax2.set_xlabel("leg shortening (mm)")
    ax[1, 0].set_xlabel("length change (mm)"), ax[1, 0].set_ylabel("force (kN)"), ax[1, 0].legend(fontsize=8)
    ax[1, 0].set_title("Fig. 3 work loops", fontsize=9)
    for k, p in loops["power"].items():
        ax[1, 1].plot(t, p / 1e3, label=f"{k} ({loops['work'][k]:.0f} J)")
    ax[1, 1].set_xlabel("time (ms)"), ax[1, 1].set_ylabel("power (kW)"), ax[1, 1].legend(fontsize=7)
    ax[1, 1].set_title("Fig. 4 power (+ = absorbed)")
    for a in (ax[0, 0], ax[0, 1]):
        a.set_xlabel("time (ms)")
    fig.tight_layout()
    return save_png(fig, path)


def _shade_no_takeoff(ax, x, y, grid):
    """Grey where the two-segment leg does not take off (the knee reaches full extension during contact)."""
    missing = np.isnan(grid)
    if missing.any():
        ax.contourf(x, y, missing.astype(float), levels=[0.5, 1.5], colors=["0.85"])
        ax.text(0.98, 0.02, "grey: no take-off\n(knee fully stretched)", transform=ax.transAxes, ha="right",
                va="bottom", fontsize=7)


def twoseg_fig5(path: str | os.PathLike, grid: np.ndarray, alphas: Sequence[float],
                speeds: Sequence[float]) -> np.ndarray:
    """Ch. IV Fig. 5: distance, take-off / touch-down energy and take-off angle over angle of attack x speed.

    Args:
        path: the ``.png`` file.
        grid: (3, n_speeds, n_alphas) from :func:`leglab.analytic.twoseg.speed_angle_grid`.
        alphas, speeds: its axes (deg, m/s).

    Returns:
        The best angle (deg) per speed.
    """
    fig, ax = subplots(1, 3, figsize=(14, 4.2), dpi=110)
    for k, (label, fmt) in enumerate((("jump distance (m)", "%.1f"), ("take-off / touch-down energy (%)", "%.0f"),
                                      ("take-off angle (deg)", "%.0f"))):
        c = ax[k].contour(alphas, speeds, grid[k], levels=10, cmap="viridis")
        ax[k].clabel(c, fmt=fmt, fontsize=7)
        _shade_no_takeoff(ax[k], alphas, speeds, grid[k])
        ax[k].set_xlabel("angle of attack (deg)"), ax[k].set_ylabel("approach speed (m/s)"), ax[k].set_title(label)
    best = np.asarray(alphas)[np.nanargmax(grid[0], axis=1)]
    ax[0].plot(best, speeds, "k+", ms=10)
    fig.suptitle("two-segment leg, ch. IV Fig. 5")
    fig.tight_layout()
    save_png(fig, path)
    return best


def twoseg_fig6(path: str | os.PathLike, grids: dict, alphas: Sequence[float]) -> dict:
    """Ch. IV Fig. 6: distance over angle of attack x muscle design (m_MTC, R_A, R_l).

    Args:
        path: the ``.png`` file.
        grids: from :func:`leglab.analytic.twoseg.design_angle_grids`: {name: (values, label, distances)}.
        alphas: the angles of attack (deg).

    Returns:
        {name: (values, best angle per value, best distance per value)}.
    """
    out = {}
    fig, ax = subplots(1, len(grids), figsize=(14, 4.2), dpi=110)
    for k, (name, (values, label, g)) in enumerate(grids.items()):
        c = ax[k].contour(alphas, values, g, levels=10, cmap="viridis")
        ax[k].clabel(c, fmt="%.1f", fontsize=7)
        _shade_no_takeoff(ax[k], alphas, values, g)
        best = np.asarray(alphas)[np.nanargmax(g, axis=1)]
        ax[k].plot(best, values, "k+", ms=10)
        ax[k].set_xlabel("angle of attack (deg)"), ax[k].set_ylabel(label)
        out[name] = (values, best, np.nanmax(g, axis=1))
    fig.suptitle("two-segment leg, ch. IV Fig. 6: jump distance (m)")
    fig.tight_layout()
    save_png(fig, path)
    return out


def twoseg_fig7(speeds, best, best_sm, best_fl, path):
    fig, ax = subplots(figsize=(7.5, 4.2), dpi=110)
    ax.axhspan(65, 70, color="C1", alpha=0.2, label="thesis (two-segment): 65–70°")
    ax.plot(speeds, best, "o-", label="two-segment leg")
    ax.plot(speeds, best_sm, "s--", label="spring-mass, k = 16 kN/m")
    ax.plot(speeds, [np.nan if b is None else b for b in best_fl], "x:", label="with force-length, ℓ_opt = 1.4 ℓ_f")
    ax.set_xlabel("approach speed (m/s)"), ax.set_ylabel("optimal angle of attack (deg)")
    ax.set_title("ch. IV Fig. 7: optimal angle of attack", fontsize=10)
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    fig.tight_layout()
    save_png(fig, path)
