"""deltamix.marginal_figures: the paper's statements about Figs. figg0, 3 and 4, checked on
the sign of Lambda on a grid (one notebook draws the three figures)."""
from __future__ import annotations

import csv
from pathlib import Path

import numpy as np
import pytest

from deltamix import marginal_figures as MF
from deltamix.report import GALLERY_TEXT_MIME

REPO = Path(__file__).resolve().parents[1]
XS = np.linspace(0.1, 1.0, 10)
YS = np.geomspace(0.1, 10.0, 9)          # m1/m2, ascending; YS[4] = 1


def _committed_grid(figure, d=""):
    """The committed grid (figures/data/<figure>_grid.csv) as xs, ys, indicator[y, x]."""
    rows = list(csv.reader(open(REPO / "figures" / d / "data" / f"{figure}_grid.csv")))[1:]
    x = np.array([float(r[0]) for r in rows])
    y = np.array([float(r[1]) for r in rows])
    xs, ys = np.unique(x), np.unique(y)
    ind = np.array([float(r[2]) for r in rows]).reshape(ys.size, xs.size)
    curves = list(csv.reader(open(REPO / "figures" / d / "data" / f"{figure}.csv")))[1:]
    return xs, ys, ind, curves


@pytest.mark.parametrize("figure", ["fig_g0", "fig3", "fig4"])
def test_every_claim_of_the_paper_holds_on_the_committed_d2_grid(figure):
    xs, ys, ind, curves = _committed_grid(figure)
    claims, summary = MF.check_claims(figure, xs, ys, ind, curves, dim=2)
    assert claims.enforce and claims.n_hold == len(claims.claims) >= 2 and summary


def test_fig3_claims_fail_when_lambda_is_positive_somewhere_with_heavier_large_particles():
    ind = -np.ones((YS.size, XS.size))
    for i in range(4):                    # Lambda > 0 region growing as m1/m2 decreases
        ind[i, : 4 - i] = 1.0
    claims, _ = MF.check_claims("fig3", XS, YS, ind, ["a curve"], dim=2)
    assert claims.n_hold == 3
    ind[7, 3] = 1.0                       # m1/m2 > 1 with Lambda > 0
    with pytest.raises(AssertionError, match="m1 > m2"):
        MF.check_claims("fig3", XS, YS, ind, ["a curve"], dim=2)
    ind[7, 3] = -1.0
    ind[1, 4:6] = 1.0                     # the region no longer grows as m1/m2 decreases
    claims, _ = MF.check_claims("fig3", XS, YS, ind, ["a curve"], dim=3)
    assert not claims.enforce and [c.holds for c in claims.claims] == [True, True, False]


def test_fig4_and_figg0_claims_need_both_signs_and_a_curve_and_see_where_each_sign_lies():
    pos_light = np.where(YS[:, None] < 1, 1.0, -1.0) * np.ones((1, XS.size))
    claims, _ = MF.check_claims("fig4", XS, YS, pos_light, ["c"], dim=3)
    assert [c.holds for c in claims.claims] == [True, True]
    claims, _ = MF.check_claims("fig4", XS, YS, -pos_light, ["c"], dim=3)
    assert [c.holds for c in claims.claims] == [True, False]
    claims, _ = MF.check_claims("fig4", XS, YS, np.ones_like(pos_light), [], dim=3)
    assert not claims.claims[0].holds
    # figg0: Lambda < 0 at small m1/m2 and large sigma1/sigma2 (x), the rest positive
    neg_corner = np.where((YS[:, None] < 1) & (XS[None, :] > 0.5), -1.0, 1.0)
    claims, _ = MF.check_claims("fig_g0", XS, YS, neg_corner, ["c"], dim=3)
    assert [c.holds for c in claims.claims] == [True, True, True, True]
    claims, _ = MF.check_claims("fig_g0", XS, YS, neg_corner[:, ::-1], ["c"], dim=3)
    assert [c.holds for c in claims.claims] == [True, False, True, False]


def test_unknown_figure_and_a_misshapen_grid_are_refused_naming_the_parameter():
    with pytest.raises(ValueError, match="figure must be one of"):
        MF.check_claims("fig5", XS, YS, np.ones((YS.size, XS.size)), [], dim=2)
    with pytest.raises(ValueError, match="indicator must have shape"):
        MF.check_claims("fig3", XS, YS, np.ones((XS.size, YS.size)), [], dim=2)
    with pytest.raises(ValueError, match="figure must be one of"):
        MF.figure_text("fig 3")


@pytest.mark.parametrize("figure", ["fig_g0", "fig3", "fig4"])
def test_each_figure_shows_its_caption_as_a_blockquote_and_its_claims_under_a_claims_heading(figure):
    text = MF.figure_text(figure)._repr_mimebundle_()[GALLERY_TEXT_MIME]["markdown"]
    assert text.startswith("## Fig. ") and f"\n\n> *{MF.FIGURES[figure].caption}*\n\n" in text
    claims = str(MF.claims_text(figure))
    assert claims.splitlines()[0].startswith("## The paper's claims") and "Sec. IV" in claims


def test_the_committed_sonine_grids_report_which_claims_survive_without_asserting():
    """The corrected figures (figures/data/<figure>_sonine_grid.csv, d = 2, N = 4; docs/what_converges.md
    Sec. 3): check_claims(theory=...) reports instead of asserting, names the theory, and on the committed
    grids only Fig. figg0's "Lambda < 0 dominant at large diameter ratios" fails."""
    failing = {}
    for figure in ("fig_g0", "fig3", "fig4"):
        xs, ys, ind, curves = _committed_grid(f"{figure}_sonine")
        claims, _ = MF.check_claims(figure, xs, ys, ind, curves, dim=2, theory="Sonine order N = 4")
        assert not claims.enforce and "Sonine order N = 4" in claims.context
        assert "re-evaluated with Sonine order N = 4" in claims.markdown()
        failing[figure] = [c.claim for c in claims.claims if not c.holds]
    assert failing == {"fig_g0": ["$\\Lambda<0$ dominant at large diameter ratios"], "fig3": [], "fig4": []}
