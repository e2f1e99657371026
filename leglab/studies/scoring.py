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
The qualifier binds to the number it precedes ("an early peak of about 1800 N ... at 35 ms": "about" 1800 N, the
35 ms printed).  The unit is the statement: a thesis statement with several numbers is one composite claim
(:func:`composite`) that holds only if every part holds; its parts are shown beneath it and are not counted.
Verdicts: *reproduced* inside the band; *close* inside the band widened by half its width on each side (two-sided
bands only: an inequality is met or not); *not reproduced* otherwise; *not comparable* where leglab has no value
(long-jump claims count a missing value as *not reproduced*), and where the value sits on the edge of the grid it
was searched on (``edge``: it depends on where the grid stops) or where the statement holds in leglab's model by
construction (``construction``: it cannot fail).  A capability leglab lacks is a claim without a value: not
comparable (long-jump studies not run: not reproduced, the long-jump rule).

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
         "fitted": "fitted values (targets of a fit or a calibration to the thesis, with their residual; shown, never "
                   "counted)"}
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
    ``quote``: the thesis's words the claim scores (:mod:`leglab.studies.quotes` holds them, a test finds each in the
    thesis).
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
    parts: list = field(default_factory=list)
    edge: str = ""
    construction: str = ""
    quote: str = ""
    verdict: str = field(default="", init=False)

    def __post_init__(self):
        if self.kind not in KINDS:
            raise ValueError(f"kind {self.kind!r} is unknown; expected one of {list(KINDS)}")
        if self.construction:   # the statement holds in leglab's model by construction: it cannot fail, no verdict
            self.value = None if self.value is None else float(self.value)
            self.verdict = "not comparable"
            self.reason = f"cannot fail in leglab's model: {self.construction}" + ("; " + self.reason if self.reason
                                                                                   else "")
            return
        if self.edge:   # the value depends on where a grid stops: no verdict
            self.value = None if self.value is None else float(self.value)
            self.verdict = "not comparable"
            self.reason = (f"the value sits on the grid's edge ({self.edge}): not comparable until the grid contains "
                           "it" + ("; " + self.reason if self.reason else ""))
            return
        if self.parts:
            self.value = None
            self.verdict = combined([p.verdict for p in self.parts])
            return
        if self.value is not None:
            self.value = float(self.value)
        self.verdict = verdict(self.value, self.stated.lo, self.stated.hi) if self.value is not None else self.absent

    @property
    def counted(self) -> bool:
        return self.kind == "thesis"

    def to_dict(self) -> dict:
        s = self.stated
        finite = (lambda x: x if math.isfinite(x) else None)
        out = {"claim": self.claim, "thesis": s.text, "form": s.form, "lo": finite(s.lo), "hi": finite(s.hi),
               "value": self.value, "unit": self.unit, "verdict": self.verdict, "reason": self.reason,
               "source": self.source, "kind": self.kind, "figure": self.figure, "grid": self.grid, "edge": self.edge,
               "construction": self.construction, "quote": self.quote}
        if self.parts:
            out["parts"] = [p.to_dict() for p in self.parts]
        return out


def combined(verdicts) -> str:
    """The verdict of a composite statement from its parts': reproduced only if every part is; not reproduced if any
    part is not; else not comparable if a part has no value; else close."""
    verdicts = list(verdicts)
    if not verdicts:
        raise ValueError("a composite claim needs at least one part")
    if all(v == "reproduced" for v in verdicts):
        return "reproduced"
    if "not reproduced" in verdicts:
        return "not reproduced"
    return "not comparable" if "not comparable" in verdicts else "close"


def composite(claim: str, words: str, parts: list, source: str = "", reason: str = "", kind: str = "thesis",
              figure: str = "") -> Claim:
    """One thesis statement with several numbers (``words``: the thesis's words it scores) as one claim over its
    ``parts`` (claims of their own, shown beneath it, not counted).  The parts' reasons stay with the parts; the
    statement's ``reason`` is the caveat of the whole (or the first failing part's cause)."""
    if not parts:
        raise ValueError(f"composite claim {claim!r} has no parts")
    c = Claim(claim, Stated(words, math.nan, math.nan, "composite"), None, "", source, reason, kind=kind,
              figure=figure or parts[0].figure, grid="; ".join(sorted({p.grid for p in parts if p.grid})), parts=parts,
              quote=words)
    if not c.reason and c.verdict != "reproduced":
        c.reason = next((f"{p.claim}: {p.reason}" for p in parts if p.verdict == c.verdict and p.reason), "")
    return c


def grouped(claims: list, groups) -> list:
    """``claims`` with each group's parts replaced, at the first part's place, by one composite claim (:func:`composite`).

    ``groups``: (claim, words, part names, source) per thesis statement whose numbers the chapter scores as separate
    claims; a part name that is not among ``claims`` is a ValueError (a renamed claim must not leave its statement
    split)."""
    out = list(claims)
    for name, words, part_names, source in groups:
        by_name = {c.claim: c for c in out}
        missing = [n for n in part_names if n not in by_name]
        if missing:
            raise ValueError(f"statement {name!r}: no claim named {missing[0]!r}")
        parts = [by_name[n] for n in part_names]
        ids = {id(p) for p in parts}
        at = min(i for i, c in enumerate(out) if id(c) in ids)
        rest = [c for c in out if id(c) not in ids]
        rest.insert(at, composite(name, words, parts, source))
        out = rest
    return out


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
