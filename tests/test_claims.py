"""deltamix.claims: the paper's claims are asserted in d = 2 and reported in d = 3."""
import pytest

from deltamix.claims import MIME_TYPE, Claims


def test_enforced_claims_fail_at_the_first_that_does_not_hold_like_an_assert():
    c = Claims(enforce=True, context="Fig. 1, d = 2")
    assert c.check("B < 0", True, "B >= 0 somewhere")
    with pytest.raises(AssertionError, match="monotone: not monotone"):
        c.check("monotone", False, "not monotone")


def test_reported_claims_record_which_hold_and_show_a_verdict_table():
    c = Claims(enforce=False, context="Fig. 1, d = 3")
    assert c.check("B < 0", True, "never shown") is True
    assert c.check("|B| grows", 0, "B(0.5) > B(0.4)") is False
    bundle = c._repr_mimebundle_()
    data = bundle[MIME_TYPE]
    assert data == {"context": "Fig. 1, d = 3", "enforced": False, "mode": None, "n_hold": 1, "n": 2,
                    "claims": [{"claim": "B < 0", "holds": True, "detail": ""},
                               {"claim": "|B| grows", "holds": False, "detail": "B(0.5) > B(0.4)"}]}
    md = bundle["text/markdown"]
    assert "1 of 2 claims hold" in md and "evaluated, not asserted" in md
    assert "| \\|B\\| grows | **does not hold** | B(0.5) > B(0.4) |" in md
    r = Claims(enforce=False, context="Fig. 2", mode="the paper's claims re-evaluated with X")
    assert r.as_dict()["mode"] == "the paper's claims re-evaluated with X"
    assert "re-evaluated with X" in r.markdown()


def test_a_reported_verdict_can_say_why_it_is_not_asserted():
    c = Claims(enforce=False, context="Fig. 3, Sonine", mode="re-evaluated with the Sonine Galerkin, not asserted")
    assert c.check("a claim", False, "why") is False
    md = c.markdown()
    assert "re-evaluated with the Sonine Galerkin, not asserted" in md and "this is not the paper's dimension" not in md
