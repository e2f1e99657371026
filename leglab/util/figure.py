"""The one figure writer: matplotlib figures without pyplot, saved as PNG atomically.

A library call never switches matplotlib's backend (a notebook user's stays as it is): figures are
:class:`matplotlib.figure.Figure` objects, which render to PNG by themselves, and nothing is left open.
"""
from __future__ import annotations

import os


def subplots(nrows: int = 1, ncols: int = 1, **kwargs: object):
    """(figure, axes) as ``pyplot.subplots`` gives them, on a pyplot-free :class:`~matplotlib.figure.Figure`.

    Args:
        nrows, ncols: the grid of axes.
        **kwargs: ``figsize`` and ``dpi`` for the figure; the rest for :meth:`Figure.subplots` (``sharex``, ...).

    Returns:
        The figure and its axes (one, or an array).
    """
    from matplotlib.figure import Figure
    fig = Figure(**{k: kwargs.pop(k) for k in ("figsize", "dpi") if k in kwargs})
    return fig, fig.subplots(nrows, ncols, **kwargs)


def save_png(fig, path: str | os.PathLike) -> str:
    """Write ``fig`` to ``path`` as PNG, atomically (:func:`leglab.util.io.atomic_path`).

    Args:
        fig: the figure.
        path: the ``.png`` file.

    Returns:
        The path as text.
    """
    from leglab.util.io import atomic_path
    with atomic_path(path, suffix=".png") as tmp:
        fig.savefig(tmp, format="png")
    return str(path)
