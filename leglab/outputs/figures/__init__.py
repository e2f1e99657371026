"""Every figure leglab draws (PNG, written atomically with :mod:`leglab.util.figure`), one module per chapter: the
only place figures are drawn.  No force law and no analysis of its own here: a figure of an analytic model calls
that model, a figure of a jump calls :mod:`leglab.analysis` on the result.  The report's figures are declared once by
each chapter's runner (:class:`leglab.studies.chapters.section.Figure`).
"""
from leglab.outputs.figures.ch2 import sweep_figure
from leglab.outputs.figures.ch3 import (
    threeseg_asymmetric_maps,
    threeseg_configuration_map,
    threeseg_fig2,
    threeseg_fig3,
    threeseg_fig4,
    threeseg_fig5,
    threeseg_fig6_8,
    threeseg_fig7,
    threeseg_fig10a,
    threeseg_fig10b,
    threeseg_working_range_curves,
)
from leglab.outputs.figures.ch4 import twoseg_fig5, twoseg_fig6, twoseg_fig7, twoseg_figures
from leglab.outputs.figures.ch5 import longjump_analysis_figure, longjump_lengths_figure, vas_sensitivity_figure
from leglab.outputs.figures.grf import grf_figure

__all__ = [
    "sweep_figure",
    "threeseg_asymmetric_maps",
    "threeseg_configuration_map",
    "threeseg_fig10a",
    "threeseg_fig10b",
    "threeseg_fig2",
    "threeseg_fig3",
    "threeseg_fig4",
    "threeseg_fig5",
    "threeseg_fig6_8",
    "threeseg_fig7",
    "threeseg_working_range_curves",
    "twoseg_fig5",
    "twoseg_fig6",
    "twoseg_fig7",
    "twoseg_figures",
    "longjump_analysis_figure",
    "longjump_lengths_figure",
    "vas_sensitivity_figure",
    "grf_figure",
]
