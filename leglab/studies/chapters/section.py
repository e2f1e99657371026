"""One section of the report: its claims, figures and tables, and the declaration of a report figure."""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path


@dataclass(frozen=True)
class Figure:
    """A report figure, declared once by its chapter: ``file`` (the PNG's name in the report folder: the identifier
    the claims and the report use) and ``caption``."""

    file: str
    caption: str


@dataclass
class Section:
    """What a chapter's runner fills in: claims (:class:`~leglab.studies.scoring.Claim`), figures (file, caption),
    tables (title, header, rows) and the seconds it took."""

    key: str
    claims: list = field(default_factory=list)
    figures: list = field(default_factory=list)
    tables: list = field(default_factory=list)
    seconds: float = 0.0

    def figure(self, fig: Figure, out: Path) -> Path:
        """Add a declared figure to the section; returns the path to draw it to (``out / fig.file``)."""
        self.figures.append((fig.file, fig.caption))
        return Path(out) / fig.file
