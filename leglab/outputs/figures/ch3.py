"""Thesis ch. III figures: the three-segment spring leg's configuration spaces, bifurcations and working ranges
(Figs. 2-11).  They call the models they draw (:mod:`leglab.analytic.threeseg`)."""
from __future__ import annotations

import math

import numpy as np
from scipy.optimize import brentq

from leglab.analytic import threeseg as ts
from leglab.physics import params
from leglab.util.figure import save_png, subplots
from leglab.util.progress import bar as progress_bar


def _configuration_axes(ax, design, springs_list, title):
    g = np.radians(np.linspace(1, 179, 300))
    p12, p23 = np.meshgrid(g, g)
    lam = ts.leg_length(design, p12, p23)
    cs = ax.contour(np.degrees(p12), np.degrees(p23), lam, levels=np.arange(0.2, 1.0, 0.1), colors="0.75",
                    linewidths=0.7)
    ax.clabel(cs, fmt="%.1f", fontsize=7)
    h1, h3 = ts.h_zero_lines(design, g)
    ax.plot(np.degrees(g), np.degrees(h1), "k--", lw=1.2, label="$h_1 = 0$")
    ax.plot(np.degrees(g), np.degrees(h3), "k:", lw=1.4, label="$h_3 = 0$")
    for s in springs_list:
        q = ts.q_function(design, s, p12, p23)
        ax.contour(np.degrees(p12), np.degrees(p23), q, levels=[0.0], colors="k", linewidths=0.5)
        sp = ts.shortening_path(design, s, step=0.003)
        ax.plot(np.degrees(sp.phi12), np.degrees(sp.phi23), "b-", lw=1.6)
        ax.plot(np.degrees(s.phi12_0), np.degrees(s.phi23_0), "bo", ms=4)
        if sp.ended_at_bifurcation:
            ax.plot(np.degrees(sp.phi12[-1]), np.degrees(sp.phi23[-1]), "r*", ms=9)
    ax.plot([0, 180], [0, 180], color="0.5", lw=0.6)
    ax.set_xlim(0, 180), ax.set_ylim(0, 180)
    ax.set_xlabel(r"ankle angle $\varphi_{12}$ (deg)"), ax.set_ylabel(r"knee angle $\varphi_{23}$ (deg)")
    ax.set_title(title or "torque equilibrium Q = 0", fontsize=9)
    ax.legend(loc="lower right", fontsize=7)


def threeseg_configuration_map(design, springs_list, path, title=""):
    """Fig. 2 style: Q = 0 contours in (phi12, phi23), lines of constant leg length, h = 0 lines and the
    shortening paths from each nominal configuration (bifurcations marked)."""
    fig, ax = subplots(figsize=(6, 6), dpi=110)
    _configuration_axes(ax, design, springs_list, title)
    fig.tight_layout()
    return save_png(fig, path)


def threeseg_fig2(path, lam0: float = 0.94):
    """Ch. III Fig. 2A-C: configuration spaces at the relative nominal leg length ``lam0`` for 1:1:1 (nu = 1) and
    2:5:5 (nu = 1, 2), R_C = R_lambda, three nominal configurations around the symmetric one.  (Fig. 2D, a biarticular
    spring, is not drawn: leglab's three-segment leg has no biarticular spring.)"""

    fig, axes = subplots(1, 3, figsize=(16, 5.6), dpi=100)
    for ax, (design, nu, label) in zip(axes, ((ts.LegDesign(1 / 3, 1 / 3, 1 / 3), 1.0, "A: 1:1:1, ν = 1"),
                                              (ts.HUMAN, 1.0, "B: 2:5:5, ν = 1"), (ts.HUMAN, 2.0, "C: 2:5:5, ν = 2"))):
        phi0 = brentq(lambda p, d=design: float(ts.symmetric_leg_length(p, d.lambda2)) - lam0, 1.0, 179.9)
        springs = [ts.Springs(math.radians(phi0 + d12), math.radians(phi0 + d23), design.r_lambda, nu)
                   for d12, d23 in ((-4.0, 4.0), (0.0, 0.0), (4.0, -4.0))]
        _configuration_axes(ax, design, springs, f"{label} (λ0 = {lam0:g}, R_C = R_λ)")
    fig.suptitle("ch. III Fig. 2: torque equilibrium Q = 0 and shortening paths (bifurcations: red stars)")
    fig.tight_layout()
    return save_png(fig, path)


def threeseg_working_range_curves(lambda2_grid, nus, path, progress=False):
    """Fig. 9: maximal angular and translational working range and their nominal angles against lambda2."""

    fig, axes = subplots(2, 2, figsize=(9, 7), dpi=110, sharex=True)
    data = {}
    bar = progress_bar(total=len(nus) * len(lambda2_grid), desc="working range", unit="case", enabled=progress,
                       leave=False)
    for nu in nus:
        rows = {k: [] for k in ("phi0_ang", "dphi", "phi0_tr", "dlam")}
        for l2 in lambda2_grid:
            bar.update(1)
            a = ts.maximal_working_range(l2, nu, "angular")
            t = ts.maximal_working_range(l2, nu, "translational")
            rows["phi0_ang"].append(a[0]), rows["dphi"].append(a[1])
            rows["phi0_tr"].append(t[0]), rows["dlam"].append(t[1])
        data[nu] = rows
        axes[0, 0].plot(lambda2_grid, rows["phi0_ang"], label=f"nu = {nu:g}")
        axes[0, 1].plot(lambda2_grid, rows["phi0_tr"])
        axes[1, 0].plot(lambda2_grid, rows["dphi"])
        axes[1, 1].plot(lambda2_grid, rows["dlam"])
    axes[0, 0].set_ylabel(r"$\varphi_{0,MAX}$ (deg), angular"), axes[0, 1].set_ylabel(r"$\varphi_{0,MAX}$ (deg), translational")
    axes[1, 0].set_ylabel(r"$\Delta\varphi_{MAX}$ (deg)"), axes[1, 1].set_ylabel(r"$\Delta\lambda_{MAX}$")
    for ax in axes[1]:
        ax.set_xlabel(r"$\lambda_2$")
    bar.close()
    axes[0, 0].legend(fontsize=8)
    fig.suptitle("ch. III Fig. 9: maximal working ranges (symmetric loading, Eq. A10) against λ2")
    fig.tight_layout()
    save_png(fig, path)
    return data


def threeseg_asymmetric_maps(phi12_deg, phi23_deg, maps, path, title=""):
    """Fig. 11: maximal translational working range, R_C and the flexion angle alpha_dphi over nominal angles.
    ``maps``: one map set (from :func:`leglab.analytic.threeseg.working_range_map`) or {nu: map set}, a row each."""
    rows = maps if "dlambda" not in maps else {None: maps}
    fig, axes = subplots(len(rows), 3, figsize=(14, 4.4 * len(rows)), dpi=100, squeeze=False)
    for row, (nu, m) in zip(axes, rows.items()):
        tag = "" if nu is None else f"ν = {nu:g}: "
        for ax, key, label in zip(row, ("dlambda", "r_c", "alpha_dphi_deg"),
                                  (r"$\Delta\lambda$", r"$R_C$", r"$\alpha_{\Delta\varphi}$ (deg)")):
            c = ax.contourf(phi12_deg, phi23_deg, m[key], levels=14, cmap="viridis")
            fig.colorbar(c, ax=ax, label=label)
            ax.set_xlabel(r"$\varphi^0_{12}$ (deg)"), ax.set_ylabel(r"$\varphi^0_{23}$ (deg)")
            ax.plot([phi12_deg[0], phi12_deg[-1]], [phi12_deg[0], phi12_deg[-1]], color="w", lw=0.6)
            ax.set_title(tag + label, fontsize=9)
        i, j = np.unravel_index(np.nanargmax(m["dlambda"]), m["dlambda"].shape)
        row[0].plot(phi12_deg[j], phi23_deg[i], "r+", ms=18, mew=3, label="largest Δλ")
        row[0].plot(120, 160, "wx", ms=12, mew=2, label="thesis optimum (ν = 2)")
        row[0].legend(fontsize=7, loc="lower right")
    fig.suptitle(title)
    fig.tight_layout()
    return save_png(fig, path)


def threeseg_fig3(path, ratios=(1.25, 1.5, 2.0, 2.5, 3.0)):
    """Ch. III Fig. 3A, B: the h1 = 0 (ankle on the leg axis) and h3 = 0 (knee on the leg axis) lines in
    (phi12, phi23) for several segment length ratios (Eq. 12a, b)."""
    p12 = np.radians(np.linspace(1.0, 179.0, 179))
    fig, ax = subplots(1, 2, figsize=(10, 4.4), dpi=110)
    for k in ratios:
        # h3 = 0 for lambda2/lambda1 = k (Eq. 12b); h1 = 0 for lambda2/lambda3 = k is the same curve with the roles
        # of phi12 and phi23 swapped (Eq. 12a)
        h3 = ts.h_zero_lines(ts.LegDesign.from_ratio(1.0, k, k), p12)[1]
        ax[0].plot(np.degrees(h3), np.degrees(p12), label=f"λ2/λ3 = {k:g}")
        ax[1].plot(np.degrees(p12), np.degrees(h3), label=f"λ2/λ1 = {k:g}")
    for a, name in zip(ax, ("A: h1 = 0 (ankle on the leg axis)", "B: h3 = 0 (knee on the leg axis)")):
        a.set_xlim(0, 180), a.set_ylim(0, 180), a.set_xlabel("ankle angle φ12 (deg)")
        a.set_ylabel("knee angle φ23 (deg)"), a.set_title(name, fontsize=9), a.legend(fontsize=7)
    fig.suptitle("ch. III Fig. 3 (the minimum of h3 = 0 is Tab. 1's φ23,Crit)")
    fig.tight_layout()
    save_png(fig, path)


def threeseg_fig5(path, lambda2s=(0.3, 0.4, 0.45), nus=(1.0, 2.0)):
    """Ch. III Fig. 5: the nominal angle phi0 at which a symmetric bifurcation lies at phi_B (Eq. A10)."""
    pb = np.linspace(0.5, 179.5, 719)
    fig, ax = subplots(1, len(nus), figsize=(5 * len(nus), 4.2), dpi=110)
    for a, nu in zip(np.atleast_1d(ax), nus):
        for l2 in lambda2s:
            p0 = ts.nominal_angle_at_bifurcation(pb, l2, nu)
            p0 = np.where((p0 > 0) & (p0 < 180), p0, np.nan)
            a.plot(pb, p0, label=f"λ2 = {l2:g}")
        a.plot([0, 180], [0, 180], color="0.7", lw=0.8)
        a.set_xlim(0, 180), a.set_ylim(0, 180), a.set_xlabel("bifurcation angle φB (deg)")
        a.set_ylabel("nominal angle φ0 (deg)"), a.set_title(f"ν = {nu:g}"), a.legend(fontsize=7)
    fig.suptitle("ch. III Fig. 5: φ0(φB), symmetric loading (Eq. A10)")
    fig.tight_layout()
    save_png(fig, path)


def threeseg_fig7(path, nus=np.linspace(0.1, 3.0, 30)):
    """Ch. III Fig. 7A, B: lambda2,Crit(nu) (Eq. A13) and the critical nominal and bifurcation angles (Tab. 2)."""
    def crit(nu):
        try:
            return ts.critical_nominal_angle(float(nu))
        except ValueError:  # no type II bifurcation (cos phi_B,Crit outside [-1, 1], nu near 3)
            return (np.nan, np.nan, np.nan)
    rows = np.array([crit(nu) for nu in nus])
    fig, ax = subplots(1, 3, figsize=(15, 4.2), dpi=110)
    tn = np.array([float(nu) for nu in params.CH3_TAB2])  # ch. III Tab. 2 (thesis values, for the eye)
    tv = np.array([[float(v) for v in row] for row in params.CH3_TAB2.values()])
    ax[0].plot(nus, rows[:, 0], label="leglab (Eq. A13)")
    ax[0].plot(tn, tv[:, 0], "ko", mfc="none", label="thesis Tab. 2")
    ax[0].legend(fontsize=8)
    ax[0].set_xlabel("ν"), ax[0].set_ylabel("λ2,Crit"), ax[0].set_title("A: critical middle-segment length")
    ax[1].plot(nus, rows[:, 2], label="φ0,Crit")
    ax[1].plot(nus, rows[:, 1], label="φB,Crit")
    ax[1].plot(nus, rows[:, 2] - rows[:, 1], label="Δφ,Crit")
    ax[1].plot(tn, tv[:, 2], "ko", mfc="none", label="Tab. 2 φ0,Crit")
    ax[1].plot(tn, tv[:, 1], "ks", mfc="none", label="Tab. 2 φB,Crit")
    ax[1].set_xlabel("ν"), ax[1].set_ylabel("angle (deg)"), ax[1].set_title("B: critical angles"), ax[1].legend()
    lam0 = np.array([ts.symmetric_leg_length(p, l2) if np.isfinite(p) else np.nan for p, l2 in zip(rows[:, 2], rows[:, 0])])
    lamb = np.array([ts.symmetric_leg_length(p, l2) if np.isfinite(p) else np.nan for p, l2 in zip(rows[:, 1], rows[:, 0])])
    ax[2].plot(nus, lam0, label="λ0,Crit"), ax[2].plot(nus, lamb, label="λB,Crit")
    ax[2].plot(nus, lam0 - lamb, label="Δλ,Crit")
    ax[2].set_xlabel("ν"), ax[2].set_ylabel("relative leg length"), ax[2].set_title("C: critical lengths")
    ax[2].legend()
    fig.suptitle("ch. III Fig. 7: type II bifurcation (open markers: thesis Tab. 2)")
    fig.tight_layout()
    save_png(fig, path)


def threeseg_fig6_8(path, n: int = 60):
    """Ch. III Figs. 6 and 8: over (lambda2, nu), the bifurcation angles of the extremes of phi0(phi_B)
    (cos phi_B,Extr = A +- sqrt(B), Eq. A12) with their nominal angles, and the region where a type II bifurcation
    exists (the upper extreme and its nominal angle within [0, 180 deg]), with lambda2,Crit(nu) (Eq. A13).
    Returns the type II mask (n_nu, n_lambda2) and the grids."""
    l2s = np.linspace(0.02, 0.95, n)
    nus = np.linspace(0.05, 3.95, n)
    pb = np.full((2, n, n), np.nan)
    p0 = np.full((2, n, n), np.nan)
    for i, nu in enumerate(nus):
        for j, l2 in enumerate(l2s):
            _, _, ext = ts.bifurcation_extremes(float(l2), float(nu))
            for k, e in enumerate(ext):
                if e is not None:
                    pb[k, i, j] = e
                    p0[k, i, j] = float(ts.nominal_angle_at_bifurcation(e, float(l2), float(nu)))
    type2 = np.isfinite(pb[1]) & (p0[1] > 0) & (p0[1] < 180)
    fig, axes = subplots(2, 3, figsize=(15, 8.4), dpi=100)
    ax = axes.ravel()
    panels = ((ax[0], p0[0], "Fig. 6A: φ0 at the extreme A + √B (deg)"),
              (ax[1], np.where(type2, p0[1], np.nan), "Fig. 6B: φ0 at the upper extreme A − √B (deg)"),
              (ax[3], pb[0], "Fig. 6C: φB,Extr of A + √B (deg)"),
              (ax[4], np.where(type2, pb[1], np.nan), "Fig. 6D: φB,Extr of the upper extreme (deg)"))
    for a, data, title in panels:
        im = a.pcolormesh(l2s, nus, np.where((data > 0) & (data < 180), data, np.nan), shading="auto", cmap="viridis")
        fig.colorbar(im, ax=a)
        a.set_title(title, fontsize=9)
    region = np.where(type2, 2.0, 0.0) + (l2s[None, :] < 0.5)
    ax[2].pcolormesh(l2s, nus, region, shading="auto", cmap="Greys", vmin=0, vmax=4)
    ax[2].set_title("Fig. 8: type I (λ2 < 1/2, light), type II (dark)", fontsize=9)
    crit_nu = nus[nus < 4.0]
    nu_line = np.linspace(0.26, 3.95, 200)
    for a in ax[:5]:
        a.plot([ts.lambda2_crit(float(v)) for v in crit_nu], crit_nu, "r", lw=1, label="λ2,Crit(ν)")
        a.plot(1.0 / nu_line, nu_line, "c--", lw=1, label="λ2 = 1/ν")
        low = nu_line[nu_line < 1.0]
        a.plot(1.0 / (2.0 - low), low, "m:", lw=1.2, label="λ2 = 1/(2 − ν)")
        a.axvline(0.5, color="0.4", lw=0.8)
        a.set_xlim(l2s[0], l2s[-1]), a.set_ylim(nus[0], nus[-1])
        a.set_xlabel("λ2"), a.set_ylabel("ν")
    ax[2].legend(fontsize=7, loc="upper right")
    # the lambda2,Crit curve of Fig. 7A with the thesis's Tab. 2 points
    ax[5].plot([ts.lambda2_crit(float(v)) for v in crit_nu], crit_nu, "r", label="leglab (Eq. A13)")
    ax[5].plot([0.483, 0.464, 0.442, 0.414, 0.380], [0.5, 1.0, 1.5, 2.0, 2.5], "ko", mfc="none",
               label="thesis Tab. 2")
    ax[5].set_xlabel("λ2,Crit"), ax[5].set_ylabel("ν"), ax[5].legend(fontsize=7)
    ax[5].set_title("Fig. 7A: λ2,Crit(ν)", fontsize=9)
    fig.tight_layout()
    save_png(fig, path)
    return type2, l2s, nus


def threeseg_fig4(path, n: int = 60):
    """Ch. III Fig. 4A: segment-length designs (lambda1, lambda2, lambda3), lambda1 + lambda2 + lambda3 = 1, as points
    of a triangle, coloured by the critical knee angle phi23,Crit (Tab. 1; defined where lambda2 >= lambda1) with the
    equal (1:1:1) and the human-like (2:5:5) designs marked."""
    xs, ys, cs = [], [], []
    for i in range(1, n):
        for j in range(1, n - i):
            l1, l2 = i / n, j / n
            l3 = 1.0 - l1 - l2
            if l3 <= 0:
                continue
            # barycentric -> plane: lambda1 at (0, 0), lambda3 at (1, 0), lambda2 at (0.5, sqrt(3)/2)
            xs.append(l3 + 0.5 * l2)
            ys.append(math.sqrt(3) / 2 * l2)
            cs.append(ts.knee_critical_angle(l2 / l1)[0] if l2 >= l1 else np.nan)
    fig, ax = subplots(figsize=(6, 5.2), dpi=110)
    sc = ax.scatter(xs, ys, c=cs, s=12, cmap="viridis", vmin=90, vmax=180)
    fig.colorbar(sc, ax=ax, label="φ23,Crit (deg); blank: λ2 < λ1, no focus-free limit")
    for (_l1, l2, l3), name in (((1 / 3, 1 / 3, 1 / 3), "1:1:1"), ((2 / 12, 5 / 12, 5 / 12), "2:5:5 (human)")):
        x, y = l3 + 0.5 * l2, math.sqrt(3) / 2 * l2
        ax.plot(x, y, "r*", ms=12)
        ax.annotate(name, (x, y), textcoords="offset points", xytext=(6, 4), color="r")
    ax.plot([0, 1, 0.5, 0], [0, 0, math.sqrt(3) / 2, 0], "k", lw=0.8)
    ax.text(-0.04, -0.05, "λ1 = 1"), ax.text(0.96, -0.05, "λ3 = 1"), ax.text(0.46, math.sqrt(3) / 2 + 0.03, "λ2 = 1")
    ax.set_aspect("equal"), ax.axis("off")
    ax.set_title("ch. III Fig. 4A: segment-length design triangle", fontsize=10)
    fig.tight_layout()
    save_png(fig, path)


def threeseg_fig10b(path, phi0_deg: float = 170.0, lambda2: float = 0.42, nus=np.linspace(1.0, 2.6, 33)):
    """Ch. III Fig. 10B analogue: the symmetric working range at nominal angle ``phi0_deg`` against the exponent nu.
    Returns (nus, dlambda) and the nu of the largest increase (where the range extends)."""
    rows = np.array([ts.symmetric_working_range(phi0_deg, lambda2, float(nu)) for nu in nus])
    jump = int(np.argmax(np.diff(rows[:, 1])))
    nu_crit = float(0.5 * (nus[jump] + nus[jump + 1]))
    fig, ax = subplots(figsize=(6, 4), dpi=110)
    ax.plot(nus, rows[:, 1], "o-", ms=3, label="Δλ (translational)")
    ax.axvline(nu_crit, color="C3", ls="--", label=f"largest increase at ν = {nu_crit:.2f}")
    ax.axvline(1.7, color="0.5", ls=":", label="thesis: ν ≈ 1.7")
    ax.set_xlabel("ν"), ax.set_ylabel("working range Δλ"), ax.legend(fontsize=8)
    ax.set_title(f"ch. III Fig. 10B: φ0 = {phi0_deg:g}°, λ2 = {lambda2:g}, symmetric loading (Eq. A10)", fontsize=9)
    fig.tight_layout()
    save_png(fig, path)
    return nus, rows[:, 1], nu_crit


def threeseg_fig10a(path, lambda2: float = 0.42, nu: float = 2.0, phi0s=(130.0, 150.0, 170.0),
                    lambda1s=np.linspace(0.12, 0.45, 12)):
    """Ch. III Fig. 10A: the bifurcation of a symmetric nominal configuration found by the general (asymmetric)
    solver (Q = 0, grad Q = 0, R_C free; Eqs. 6, A8) for legs of equal lambda2 and different R_lambda, against the
    closed-form symmetric value (Eq. A10).  Returns the largest difference (deg) over designs and nominal angles."""
    fig, ax = subplots(figsize=(6, 4.2), dpi=110)
    worst = 0.0
    for phi0 in phi0s:
        pb_sym = ts.symmetric_bifurcation(phi0, lambda2, nu)
        r_l, pb = [], []
        for l1 in lambda1s:
            d = ts.LegDesign(float(l1), lambda2, 1.0 - float(l1) - lambda2)
            x = ts.solve_bifurcation(d, math.radians(phi0), math.radians(phi0), nu,
                                     [math.radians(pb_sym), math.radians(pb_sym), d.r_lambda])
            if x is None:
                continue
            r_l.append(d.r_lambda)
            pb.append(math.degrees(0.5 * (x[0] + x[1])))
            worst = max(worst, abs(math.degrees(x[0]) - pb_sym), abs(math.degrees(x[1]) - pb_sym),
                        abs(x[2] - d.r_lambda) * 180.0)
        ax.plot(r_l, pb, "o", label=f"φ0 = {phi0:g}°: general solver")
        ax.axhline(pb_sym, color="0.6", lw=0.8)
    ax.set_xscale("log"), ax.set_xlabel("R_λ (= R_C, stiffness equilibrium)"), ax.set_ylabel("φB (deg)")
    ax.set_title(f"ch. III Fig. 10A: φB independent of R_λ (λ2 = {lambda2:g}, ν = {nu:g}); lines: Eq. A10", fontsize=9)
    ax.legend(fontsize=7)
    fig.tight_layout()
    save_png(fig, path)
    return worst
