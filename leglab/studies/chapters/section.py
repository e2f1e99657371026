"""One section of the report: its claims, figures and tables."""
from __future__ import annotations

from dataclasses import dataclass, field


@dataclass
class Section:
    """What a chapter's runner fills in: claims (:class:`~leglab.studies.scoring.Claim`), figures (file, caption),
    tables (title, header, rows) and the seconds it took."""

    key: str
    claims: list = field(default_factory=list)
    figures: list = field(default_factory=list)
    tables: list = field(default_factory=list)
    seconds: float = 0.0
