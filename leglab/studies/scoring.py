"""The scorecard's one band rule and its claims (``leglab reproduce``; docs/results.md states the same rule).

A claim's band follows only from how the thesis states the value:

* a printed number: ± half a unit of its last printed digit (``printed("0.464")`` → [0.4635, 0.4645]);
* a stated tolerance ``x ± d``: [x − d, x + d];
* "about", "~", "approximately", "≈", "almost": ± :data:`ABOUT` (10 %) of the value;
* a stated range "a–b": [a, b] (also when "about" precedes it);
* an inequality ("more than", "less than", "well above"): the inequality itself;
* an exact relation (an equation or identity the thesis states): ± the numerical tolerance of leglab's computation,
  given with the claim.

Qualitative statements become a measured quantity with the threshold the words imply, written in the claim text.
Verdicts: *reproduced* inside the band; *close* inside the band widened by half its width on each side (two-sided
bands only: an inequality is met or not); *not reproduced* otherwise; *not comparable* where leglab has no value
(long-jump claims count a missing value as *not reproduced*).

Why 10 % for "about": the thesis says "about" of numbers rounded to one or two significant figures ("about 10 kN/m",
"about 115 ms", "about 25 percent"); half a unit of the leading digit would give up to ±50 % ("about 10" → 5–15),
which no reader would call agreement, while the printed-number rule would treat a declared approximation as exact.
±10 % is the rounding error of a two-figure number near 10 and is used for every "about" in the thesis.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from decimal import Decimal

#: the relative half-width of an "about" band (module docstring: why 10 %)
ABOUT = 0.10
VERDICTS = ("reproduced", "close", "not reproduced", "not comparable")
#: what a claim is: thesis claims are counted; the others are shown beside them
KINDS = {"thesis": "thesis claims (counted)",
         "foundation": "foundation checks (the muscle model against its published reference; not thesis claims)",
         "self": "self-checks (leglab against itself; not thesis claims)",
         "calibrated": "calibrated values (fitted to the thesis; shown, never counted as reproduced)"}
RULE = ("printed number: ± half a unit of its last digit; x ± d: [x − d, x + d]; about/~/approximately/almost: "
        f"± {100 * ABOUT:g} %; a stated range: the range; an inequality: the inequality; an exact relation: ± the "
        "stated numerical tolerance. close: inside the band widened by half its width on each side (two-sided bands "
        "only); not comparable: no leglab value")


@dataclass(frozen=True)
class Stated:
    """How the thesis states a value, and the band the rule gives it."""

    text: str
    lo: float
    hi: float
    form: str


def printed(text: str) -> Stated:
    """A printed number (e.g. ``"-24"``, ``"0.464"``): ± half a unit of its last digit."""
    d = Decimal(text.replace("−", "-").replace("+", ""))
    half = Decimal(5) * Decimal(10) ** (d.as_tuple().exponent - 1)
    return Stated(text, float(d - half), float(d + half), "printed")


def about(value: float, text: str | None = None) -> Stated:
    """"about x": ± :data:`ABOUT` of x."""
    d = abs(value) * ABOUT
    return Stated(text or f"about {value:g}", value - d, value + d, "about")


def span(lo: float, hi: float, text: str | None = None) -> Stated:
    """A stated range lo–hi."""
    if not lo < hi:
        raise ValueError(f"span: lo = {lo} must be below hi = {hi}")
    return Stated(text or f"{lo:g}–{hi:g}", lo, hi, "range")


def plus_minus(value: float, tol: float, text: str | None = None) -> Stated:
    """A stated tolerance x ± d."""
    return Stated(text or f"{value:g} ± {tol:g}", value - tol, value + tol, "tolerance")


def above(bound: float, text: str | None = None) -> Stated:
    """An inequality: more than ``bound``."""
    return Stated(text or f"> {bound:g}", bound, math.inf, "inequality")


def below(bound: float, text: str | None = None) -> Stated:
    """An inequality: less than ``bound``."""
    return Stated(text or f"< {bound:g}", -math.inf, bound, "inequality")


def exact(value: float, tol: float, text: str | None = None) -> Stated:
    """An exact relation the thesis states, compared within leglab's numerical tolerance ``tol``."""
    return Stated(text or f"= {value:g} (exact)", value - tol, value + tol, "exact")


def verdict(value, lo, hi) -> str:
    """reproduced / close / not reproduced / not comparable for a value and its band (module docstring)."""
    if value is None or lo is None or hi is None or not math.isfinite(value):
        return "not comparable"
    if math.isinf(lo) or math.isinf(hi):   # an inequality: strict, and no "close"
        return "reproduced" if lo < value < hi else "not reproduced"
    if lo <= value <= hi:
        return "reproduced"
    half = 0.5 * (hi - lo)
    return "close" if lo - half <= value <= hi + half else "not reproduced"


@dataclass
class Claim:
    """One scored statement.

    ``reason``: the caveat of a reproduced claim or the measured cause of a miss (never cleared).  ``figure``: the
    report figure the claim belongs to.  ``grid``: non-empty when the value depends on a grid's resolution (what grid).
    """

    claim: str
    stated: Stated
    value: float | None
    unit: str = ""
    source: str = ""
    reason: str = ""
    kind: str = "thesis"
    figure: str = ""
    grid: str = ""
    absent: str = "not comparable"
    verdict: str = field(default="", init=False)

    def __post_init__(self):
        if self.kind not in KINDS:
            raise ValueError(f"kind {self.kind!r} is unknown; expected one of {list(KINDS)}")
        if self.value is not None:
            self.value = float(self.value)
        self.verdict = verdict(self.value, self.stated.lo, self.stated.hi) if self.value is not None else self.absent

    @property
    def counted(self) -> bool:
        return self.kind == "thesis"

    def to_dict(self) -> dict:
        s = self.stated
        finite = (lambda x: x if math.isfinite(x) else None)
        return {"claim": self.claim, "thesis": s.text, "form": s.form, "lo": finite(s.lo), "hi": finite(s.hi),
                "value": self.value, "unit": self.unit, "verdict": self.verdict, "reason": self.reason,
                "source": self.source, "kind": self.kind, "figure": self.figure, "grid": self.grid}


def band_text(c: dict) -> str:
    """The band of a claim dict as text ([lo, hi], > lo, < hi)."""
    lo, hi = c["lo"], c["hi"]
    if lo is None and hi is None:
        return "–"
    if hi is None:
        return f"> {lo:.4g}"
    if lo is None:
        return f"< {hi:.4g}"
    return f"[{lo:.4g}, {hi:.4g}]"


def count(claims, kind: str = "thesis") -> dict:
    """Verdict counts of the claims of one kind."""
    out = {v: 0 for v in VERDICTS}
    for c in claims:
        k = c.kind if isinstance(c, Claim) else c["kind"]
        if k == kind:
            out[c.verdict if isinstance(c, Claim) else c["verdict"]] += 1
    return out
