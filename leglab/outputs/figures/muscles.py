"""Figures of converted MuJoCo models (:mod:`leglab.muscles`): isometric moment-angle curves beside MuJoCo's muscle."""
from __future__ import annotations

import os

from leglab.util.figure import save_png, subplots


def moment_angle_figure(angles_deg, curves: dict, path: str | os.PathLike, title: str = "") -> str:
    """One panel per muscle: leglab's isometric moment and MuJoCo's (``curves``: {muscle: (leglab (n,), MuJoCo
    (n,)) in N m}) against the joint angle (deg), as one PNG (atomic).  Returns the path as text."""
    n = len(curves)
    cols = min(3, n)
    rows = (n + cols - 1) // cols
    fig, axes = subplots(rows, cols, figsize=(4 * cols, 3.2 * rows), dpi=110, squeeze=False)
    for ax, (name, (ours, theirs)) in zip(axes.ravel(), curves.items()):
        ax.plot(angles_deg, ours, "-", label="leglab, compliant SE")
        ax.plot(angles_deg, theirs, "--", label="MuJoCo <muscle>, rigid tendon")
        ax.axhline(0.0, color="0.8", lw=0.8)
        ax.set_title(name)
        ax.set_xlabel("joint angle (deg)")
        ax.set_ylabel("isometric moment (N m)")
    for ax in axes.ravel()[n:]:
        ax.set_visible(False)
    axes[0, 0].legend(fontsize=8)
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    return save_png(fig, path)
