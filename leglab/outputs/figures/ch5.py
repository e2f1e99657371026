"""Thesis ch. V figures of a long jump: the analysis panels (Figs. 3-5, 8), the SE and CE displacements (Fig. 6)
and the VAS sensitivity (Fig. 7).  A figure of a jump calls :mod:`leglab.analysis` on the result."""
from __future__ import annotations

import numpy as np

from leglab import analysis
from leglab.physics import params
from leglab.physics.chain import Chain
from leglab.util.figure import save_png, subplots


def longjump_analysis_figure(result, path):
    """Ch. V Figs. 3, 5, 8 and 4: leg force-length, k_LEG(t), muscle forces, joint stiffness and R_C, the
    'muscle' / 'no muscle' split of F_Y and the heel's moment M01 with the interval in which the heel is loaded."""
    mask, t_c = analysis.contact_phase(result)
    t = result.t[mask] * 1e3
    fig, ax = subplots(3, 2, figsize=(10, 10), dpi=110)
    tk, k, short = analysis.leg_stiffness(result)
    ax[0, 0].plot(1e3 * short, np.hypot(*result.grf[mask].T) / 1e3)
    ax[0, 0].set_xlabel("leg shortening l0 - l (mm)"), ax[0, 0].set_ylabel("|GRF| (kN)"), ax[0, 0].set_title("Fig. 3A")
    ax[0, 1].plot(tk * 1e3, k / 1e3)
    k_act, stv = analysis.active_stiffness(result)
    if k_act:
        ax[0, 1].axhline(k_act / 1e3, color="k", lw=0.8)
        ax[0, 1].set_title(f"Fig. 3B: k_ACT {k_act / 1e3:.1f} kN/m, STV {100 * stv:.1f} %")
    ax[0, 1].set_ylim(0, max(60, 2.5 * (k_act or 20e3) / 1e3))
    ax[0, 1].set_xlabel("time (ms)"), ax[0, 1].set_ylabel("k_LEG (kN/m)")
    for m, f in result.fse.items():
        ax[1, 0].plot(t, f[mask] / 1e3, label=m)
    ax[1, 0].set_xlabel("time (ms)"), ax[1, 0].set_ylabel("F_SE (kN)"), ax[1, 0].legend(fontsize=7, ncol=2)
    ax[1, 0].set_title("Fig. 5")
    tj, c = analysis.joint_stiffness(result)
    _, rc = analysis.stiffness_ratio(result)
    deg = np.pi / 180
    ax[1, 1].plot(tj * 1e3, c[:, 0] * deg, label="c12 (ankle)")
    ax[1, 1].plot(tj * 1e3, c[:, 1] * deg, label="c23 (knee)")
    ax[1, 1].set_ylim(0, 60), ax[1, 1].set_ylabel("N m / deg"), ax[1, 1].set_xlabel("time (ms)")
    r = ax[1, 1].twinx()
    r.plot(tj * 1e3, rc, "k:", label="R_C (right axis)")
    for level in (0.4, 0.8):
        r.axhline(level, color="0.5", lw=0.8, ls="--")
    r.axvspan(0.3 * t_c * 1e3, 0.9 * t_c * 1e3, color="0.9", zorder=0)
    finite = rc[np.isfinite(rc) & (tj >= 0.3 * t_c) & (tj <= 0.9 * t_c)]
    r.set_ylim(0, max(2.0, 1.1 * float(np.max(finite))) if finite.size else 2.0), r.set_ylabel("R_C")
    lines = ax[1, 1].get_legend_handles_labels()
    more = r.get_legend_handles_labels()
    ax[1, 1].legend(lines[0] + more[0], lines[1] + more[1], fontsize=7, loc="upper left")
    ax[1, 1].set_title("Fig. 8 (dashed: R_C = 0.4, 0.8; grey: 0.3-0.9 t_C)", fontsize=9)
    if not result.inputs.get("wobbling"):  # the inverse dynamics of Fig. 4 is the rigid chain's
        td, f_mus, f_pas = analysis.force_decomposition(result, Chain(params.ONE_LEG_SEGMENTS))
        ax[2, 0].plot(t, result.grf[mask, 1] / 1e3, "k", lw=1.2, label="F_Y (model)")
        ax[2, 0].plot(td * 1e3, f_mus / 1e3, label="'muscle' (M01 = 0, ball at rest)")
        ax[2, 0].plot(td * 1e3, f_pas / 1e3, label="'no muscle' (M12 = M23 = M34 = 0)")
        ax[2, 0].legend(fontsize=7), ax[2, 0].set_title("Fig. 4")
    else:
        ax[2, 0].text(0.5, 0.5, "Fig. 4: rigid model only", ha="center", va="center", transform=ax[2, 0].transAxes)
    ax[2, 0].set_xlabel("time (ms)"), ax[2, 0].set_ylabel("F_Y (kN)")
    ax[2, 1].plot(t, result.ball_torque[mask], "C3")
    heel = analysis.heel_load_intervals(result)
    for a, b in heel:
        ax[2, 1].axvspan(a * 1e3, b * 1e3, color="C3", alpha=0.12, lw=0)
    if heel:
        ax[2, 1].set_title("heel moment M01: loaded " + ", ".join(f"{a * 1e3:.1f}-{b * 1e3:.1f}" for a, b in heel) + " ms")
    else:
        ax[2, 1].set_title("heel moment M01: never loaded")
    ax[2, 1].set_xlabel("time (ms)"), ax[2, 1].set_ylabel("M01 (N m)")
    fig.suptitle(f"long jump: {result.distance:.2f} m, contact {t_c * 1e3:.0f} ms")
    fig.tight_layout()
    return save_png(fig, path)


def longjump_lengths_figure(r, path):
    """Ch. V Fig. 6: SE stretch l_SE − L_SE,0 and CE displacement l_CE − L_CE,OPT (cm) during contact."""
    st = r.t <= r.contact_time
    fig, ax = subplots(1, 4, figsize=(16, 3.8), dpi=100, sharey=True)
    for a, m in zip(ax, ("SOL", "VAS", "RF", "GLM")):
        _, l_opt, l_se0 = params.THESIS_MUSCLE_TABLE[m]
        t = r.t[st] * 1e3
        se, ce = 100 * (r.lse[m][st] - l_se0), 100 * (r.lce[m][st] - l_opt)
        a.plot(t, se, label="SE: l_SE − L_SE,0")
        a.plot(t, ce, label="CE: l_CE − L_CE,OPT")
        a.plot(t[np.argmax(se)], se.max(), "o", mfc="none", color="C0")
        a.plot(t[np.argmax(ce)], ce.max(), "o", color="C1")
        a.axhline(0, color="0.6", lw=0.6)
        a.set_title(f"{m} (ch. V Fig. 6)"), a.set_xlabel("time (ms)"), a.legend(fontsize=7)
    ax[0].set_ylabel("displacement (cm)")
    fig.tight_layout()
    save_png(fig, path)


def vas_sensitivity_figure(t, base, curves, peak, path):
    fig, axes = subplots(2, 3, figsize=(12, 6), dpi=100, sharex=True, sharey=True)
    for ax, (name, cs) in zip(axes.ravel(), curves.items()):
        ax.plot(t * 1e3, base / 1e3, "k", label="optimum")
        for (k, f), style in zip(cs, ("--", ":")):
            ax.plot(t * 1e3, f / 1e3, style, label=f"× {k:g}")
        ax.set_title(f"{name}: peak ±{100 * peak[name]:.1f} %", fontsize=9)
        ax.legend(fontsize=7)
    for ax in axes[1]:
        ax.set_xlabel("time (ms)")
    for ax in axes[:, 0]:
        ax.set_ylabel("VAS CE force (kN)")
    fig.suptitle("ch. V Fig. 7: VAS force sensitivity (thesis: peak set by A–D, descent by E–F)")
    fig.tight_layout()
    save_png(fig, path)
