"""Each counted claim stores the thesis's words it scores: the quote matcher, and every quote of the report."""
import pytest

from leglab.studies import quotes

THESIS = quotes.thesis_text()
needs_thesis = pytest.mark.skipif(THESIS is None, reason="the thesis's text is not beside the checkout (set "
                                  "LEGLAB_THESIS to ../shared/seed/thesis.txt)")


def test_normalise_sets_aside_markup_but_keeps_every_word_digit_and_sign():
    assert quotes.normalise(r"$\Delta \lambda_B = 0.25$") == quotes.normalise("Δλ_B = 0.25") == "δλb=0.25"
    assert quotes.normalise(r"$\varphi_{12}^0 \approx 120^\circ$") == quotes.normalise("φ12⁰ ≈ 120°")
    assert quotes.normalise("10 – 80 ms") == quotes.normalise("10 - 80 ms")
    assert quotes.normalise("0.25") != quotes.normalise("0.26") and quotes.normalise("< 1") != quotes.normalise("> 1")


def test_find_takes_fragments_in_order_and_within_a_span():
    text = r"An early peak of about 1800 N ($0.55 F_{MAX}$) at 35 ms. Later: nothing."
    assert quotes.find("about 1800 N (0.55 F_MAX) at 35 ms", text) is not None
    assert quotes.find("about 1800 N … at 35 ms", text) is not None
    assert quotes.find("at 35 ms … about 1800 N", text) is None   # out of order
    assert quotes.find("about 1800 N (0.55 F_MAX) at 30 ms", text) is None   # a misquoted number
    far = "about 1800 N" + " x" * quotes.SPAN + " at 35 ms"
    assert quotes.find("about 1800 N … at 35 ms", far) is None
    with pytest.raises(ValueError, match="empty fragment"):
        quotes.find("a …  … b", text)


@needs_thesis
def test_every_stored_quote_is_the_thesis_s_words():
    missing = [(sec, name) for sec, table in quotes.QUOTES.items() for name, q in table.items()
               if quotes.find(q, THESIS) is None]
    assert not missing, missing[:5]


def test_the_quote_checks_fail_on_a_bad_quote():
    good = {"claim": "x", "kind": "thesis", "quote": "an early peak of about 1800 N", "thesis": "about 1800 N",
            "form": "about"}
    assert quotes.problems([good], None) == []
    assert quotes.problems([{**good, "quote": "an early peak"}], None)   # the stated 1800 is not quoted
    assert quotes.problems([{**good, "quote": ""}], None)
    text = "an early peak of about 1800 N at 35 ms"
    other = {**good, "claim": "y", "quote": "about 1800 N at 35 ms", "thesis": "35", "form": "printed"}
    assert any("overlapping" in p for p in quotes.problems([good, other], text))
