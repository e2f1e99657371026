"""Report section vsb: the Van Soest & Bobbert squat jump against its published (Casius) reference.  Foundation
checks of the muscle model, not thesis claims (none of these numbers is in the thesis)."""
from __future__ import annotations

from pathlib import Path

from leglab.studies.chapters.section import Figure
from leglab.studies.scoring import Claim, printed

#: the section's figures, declared once: key -> (file, caption); claims refer to them by ``FIGURES[key].file``
FIGURES = {
    "squat_grf": Figure("vsb_squat_grf.png",
                    'Squat jump (Casius reference inputs): ground reaction force up to take-off'),
}


SRC = "VSB reference outcomes of the Casius inputs (docs/discussion.md; VSB §9, docs/sources.md)"


def squat_claims(r, fig: str = "") -> list:
    """The squat jump's take-off against the reference values (``r``: a squat-jump result)."""
    out = []
    for label, text, value, unit in (("take-off time", "0.287", r.takeoff_time, "s"),
                                     ("take-off COM height", "1.138", r.takeoff_com[1], "m"),
                                     ("take-off vertical velocity", "2.585", r.takeoff_velocity[1], "m/s"),
                                     ("apex height", "1.479", r.apex_height, "m"),
                                     ("peak vertical GRF", "2173", r.peak_grf_y, "N")):
        ref = float(text)
        why = f"{value - ref:+.3g} {unit} ({100 * (value / ref - 1):+.2f} %) from the reference's printed value"
        c = Claim(label, printed(text), value, unit, SRC, kind="foundation", figure=fig)
        c.reason = "" if c.verdict == "reproduced" else why
        out.append(c)
    return out


def run(out: Path, quick: bool, sec) -> None:
    from leglab.jumpers import squatjump
    from leglab.outputs import figures
    r = squatjump.simulate(**squatjump.reference_inputs("casius2013"))
    figures.grf_figure(r, sec.figure(FIGURES["squat_grf"], out), title="VSB squat jump, casius2013 inputs",
                      t_max=r.takeoff_time + 0.02,
                      peaks={"peak Fy (reference 2173 N at 89 ms)": (r.peak_grf_y, r.peak_grf_y_time)})
    sec.claims += squat_claims(r, FIGURES["squat_grf"].file)
