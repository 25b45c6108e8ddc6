"""The paper's three figures of marginal segregation curves (Figs. figg0, 3 and 4): their
captions, what Sec. IV says about each, and the checks of those statements on the grid of
``segregation.marginal_curves`` (bookkeeping of the paper's text, no physics).

One notebook (``notebooks/marginal_curves.ipynb``) draws all three; the workflow runs it once
per figure with that figure's parameters (config/config.yaml, entries ``fig_g0``, ``fig3``,
``fig4``), and the notebook shows the figure's own title, caption and claims with
``figure_text`` and ``claims_text`` (read by the site's gallery) and checks them with
``check_claims``.

The checks read the sign of Lambda on the grid: ``indicator`` has rows for the y values
(``ys``, the mass ratio m1/m2 in every figure, ascending) and columns for the x values (``xs``,
ascending); ``curves`` are the branches of Lambda = 0.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .claims import Claims
from .report import GalleryText

__all__ = ["MarginalFigure", "FIGURES", "figure_text", "claims_text", "check_claims"]


@dataclass(frozen=True)
class MarginalFigure:
    title: str     # Markdown heading text of the figure
    caption: str   # the paper's caption, verbatim
    note: str      # what this figure's g* means, typos of the caption
    claims: str    # what the paper says about it, and how it is checked (Markdown)
    context: str   # name of the figure in the verdict


FIGURES = {
    "fig_g0": MarginalFigure(
        title=r"Fig. figg0: marginal segregation curve in the $(\sigma_1/\sigma_2, m_1/m_2)$ "
              r"plane, $g^*=0$",
        caption=r"Phase diagram for the marginal segregation curve ($\Lambda=0$) in the "
                r"$\left(\sigma_1/\sigma_2, m_1/m_2\right)$-plane for a two-dimensional system "
                r"with $x_1=0.5$ and a (common) coefficient of restitution $\alpha=0.5$. The "
                r"limiting case $|g^*|=0$ is considered.",
        note=r"At $g^*=0$, $\mathrm{sign}(\Lambda)=\mathrm{sign}(D_T^*)$ (Sec. IV A).",
        claims="\"The region where the thermal diffusion factor becomes negative (larger "
               "particles\nsegregate towards the hot/bottom plate) is dominant at both small "
               "mass ratios $m_1/m_2$\nand/or large diameter ratios $\\sigma_1/\\sigma_2$\" "
               "(Sec. IV A). Checked: both signs occur\nand a curve $\\Lambda=0$ separates "
               "them; $\\Lambda<0$ at the corner of smallest $m_1/m_2$ and\nlargest "
               "$\\sigma_1/\\sigma_2$; the share of $\\Lambda<0$ is larger for $m_1<m_2$ than "
               "for\n$m_1>m_2$, and larger for the larger half of the diameter ratios than for "
               "the smaller half.",
        context="Fig. figg0"),
    "fig3": MarginalFigure(
        title=r"Fig. 3: marginal segregation curve versus $\alpha_{11}$, $|g^*|\to\infty$",
        caption=r"Plot of the dependence of the marginal segregation curve ($\Lambda=0$) on the "
                r"coefficient of restitution $\alpha_{11}$ for a two-dimensional system with "
                r"$x_1=0.5$, $\sigma_1/\sigma_2=2$, $\alpha_{22}=0.9$, and "
                r"$\alpha_{12}=(\alpha_{11}+\alpha_{12})/2$. The limiting case "
                r"$|g^*|\to \infty$ is considered.",
        note=r"For $|g^*|\to\infty$ (thermalised system, Sec. IV B) "
             r"$\mathrm{sign}(\Lambda)=\mathrm{sign}(D_p^*)$. **Typo in the caption:** "
             r"$\alpha_{12}=(\alpha_{11}+\alpha_{12})/2$ must read "
             r"$\alpha_{12}=(\alpha_{11}+\alpha_{22})/2$ (as in Fig. 1(c)); that is what is "
             r"used.",
        claims="\"For a given value of the coefficient of restitution $\\alpha_{11}$, "
               "$\\Lambda$ is always\nnegative when $m_1>m_2$. However, when $m_1<m_2$, the "
               "size of the region where $\\Lambda$\nbecomes positive increases with "
               "decreasing the mass ratio\" (Sec. IV B). Checked on the grid:\n$\\Lambda<0$ "
               "for every $\\alpha_{11}$ wherever $m_1/m_2>1$; a region $\\Lambda>0$ exists; "
               "the\nfraction of $\\alpha_{11}$ values with $\\Lambda>0$ never decreases as "
               "$m_1/m_2$ decreases.",
        context="Fig. 3"),
    "fig4": MarginalFigure(
        title=r"Fig. 4: marginal segregation curve versus the common $\alpha$, $|g^*|=2$",
        caption=r"Plot of the dependence of the marginal segregation curve ($\Lambda=0$) on the "
                r"(common) coefficient of restitution $\alpha_{ij}\equiv \alpha$ for a "
                r"two-dimensional system with $x_1=0.5$, $\sigma_1/\sigma_2=2$, and $|g^*|=2$.",
        note=r"The hot plate is at the bottom and gravity points down, so $g^*<0$: $|g^*|=2$ "
             r"means $g^*=-2$.",
        claims="\"In contrast to Fig. 3, we observe that the region $\\Lambda>0$ appears "
               "essentially for both\nsmall mass ratio $m_1/m_2$ and/or moderate "
               "inelasticity\" (Sec. IV C). Checked: both signs\noccur, separated by a curve "
               "$\\Lambda=0$; the share of $\\Lambda>0$ is larger for $m_1<m_2$\nthan for "
               "$m_1>m_2$.",
        context="Fig. 4"),
}


def _figure(figure):
    try:
        return FIGURES[figure]
    except KeyError:
        raise ValueError(f"figure must be one of {sorted(FIGURES)}; got {figure!r}") from None


def figure_text(figure):
    """The figure's title, the paper's caption (a Markdown blockquote) and its note, as
    Markdown shown by the notebook (and read by the site's gallery as the caption)."""
    f = _figure(figure)
    return GalleryText(f"## {f.title}\n\n> *{f.caption}*\n\n{f.note}")


def claims_text(figure):
    """What the paper says about the figure, as checked (Markdown with a 'claims' heading)."""
    return GalleryText(f"## The paper's claims ({_figure(figure).context})\n{_figure(figure).claims}")


def check_claims(figure, xs, ys, indicator, curves, dim, theory=None):
    """The paper's statements about ``figure`` checked on the sign of Lambda on the grid
    (module docstring), asserted for d = 2 (``Claims(enforce=dim == 2)``); returns the
    ``Claims`` record and a one-line summary of the shares of the signs. ``theory``: None for
    the paper's coefficients; else the name of the theory the grid was computed with (e.g.
    "Sonine order N = 4"): the same claims are then re-evaluated with it and reported, not
    asserted."""
    f = _figure(figure)
    xs, ys = np.asarray(xs, float), np.asarray(ys, float)
    sign = np.sign(np.asarray(indicator, float))
    if sign.shape != (ys.size, xs.size):
        raise ValueError(f"indicator must have shape (len(ys), len(xs)) = {(ys.size, xs.size)}; "
                         f"got {sign.shape}")
    if theory is None:
        claims = Claims(enforce=dim == 2, context=f"{f.context}, d = {dim}")
    else:
        claims = Claims(enforce=False, context=f"{f.context}, {theory}, d = {dim}",
                        mode=f"the paper's claims re-evaluated with {theory}, not asserted")
    if figure == "fig_g0":
        claims.check("both signs of $\\Lambda$ occur, separated by a curve $\\Lambda=0$",
                     (sign > 0).any() and (sign < 0).any() and curves, "no marginal curve")
        claims.check("$\\Lambda<0$ at small $m_1/m_2$ and large $\\sigma_1/\\sigma_2$ (the corner)",
                     sign[0, -1] < 0, "Lambda must be negative at small m1/m2 and large sigma1/sigma2")
        neg = sign < 0
        claims.check("$\\Lambda<0$ dominant at small mass ratios", neg[ys < 1].mean() > neg[ys > 1].mean(),
                     "Lambda<0 not dominant at small mass ratio")
        half = xs > np.median(xs)
        claims.check("$\\Lambda<0$ dominant at large diameter ratios",
                     neg[:, half].mean() > neg[:, ~half].mean(), "Lambda<0 not dominant at large size ratio")
        summary = f"Lambda<0 on {neg.mean():.0%} of the plane; {len(curves)} branch(es)"
    elif figure == "fig3":
        claims.check("$\\Lambda<0$ for every $\\alpha_{11}$ wherever $m_1>m_2$", (sign[ys > 1] < 0).all(),
                     "Lambda >= 0 somewhere with m1 > m2")
        claims.check("a region $\\Lambda>0$ exists", (sign > 0).any() and curves, "no region Lambda > 0")
        share = (sign > 0).mean(axis=1)            # per mass ratio, ascending ys
        light = ys < 1
        claims.check("the region $\\Lambda>0$ grows as $m_1/m_2$ decreases",
                     (np.diff(share[light]) <= 0).all(), "region Lambda>0 does not grow as m1/m2 decreases")
        summary = str({f"{m:.3g}": f"{s:.0%}" for m, s in zip(ys[light][::8], share[light][::8])})
    else:  # fig4
        claims.check("both signs of $\\Lambda$ occur, separated by a curve $\\Lambda=0$",
                     (sign > 0).any() and (sign < 0).any() and curves, "no marginal curve")
        pos = sign > 0
        claims.check("$\\Lambda>0$ essentially at small $m_1/m_2$ (larger share for $m_1<m_2$)",
                     pos[ys < 1].mean() > pos[ys > 1].mean(), "Lambda>0 not concentrated at small m1/m2")
        summary = f"Lambda>0 on {pos.mean():.0%} of the plane; {len(curves)} branch(es)"
    return claims, summary
