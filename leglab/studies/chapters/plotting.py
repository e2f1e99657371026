"""Small matplotlib helpers of the report's own figures (Agg backend; PNGs written atomically)."""
from __future__ import annotations


def plt():
    """matplotlib.pyplot on the Agg backend."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as pyplot
    return pyplot


def save(fig, path) -> None:
    """Write ``fig`` to ``path`` (PNG) atomically and close it."""
    from leglab.util.io import atomic_path
    with atomic_path(path, suffix=".png") as tmp:
        fig.savefig(tmp, format="png")
    plt().close(fig)
