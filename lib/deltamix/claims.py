"""The paper's claims as a notebook's verdict cell checks them (bookkeeping, no physics).

In the paper's dimension (d = 2) every claim must hold: ``Claims(enforce=True).check`` raises
``AssertionError`` at the first claim that fails, exactly like the ``assert`` it replaces. In
another dimension (``snakemake --config dim=3``) the same claims are evaluated and reported:
``check`` records whether each holds, and the object shown as the cell's last expression
displays the verdict table (Markdown) together with a machine-readable copy (MIME type
``application/vnd.deltamix.claims+json``, read by the site's gallery). Checks that are not
claims of the paper (finite numbers, identities, statistical consistency of a simulation)
stay plain ``assert`` statements and fail in every dimension.
"""
from __future__ import annotations

from dataclasses import asdict, dataclass

__all__ = ["Claim", "Claims", "MIME_TYPE"]

MIME_TYPE = "application/vnd.deltamix.claims+json"


@dataclass(frozen=True)
class Claim:
    claim: str      # what the paper says, as checked
    holds: bool
    detail: str     # why not (empty when it holds)


class Claims:
    """The verdicts of one notebook; ``enforce``: fail at the first claim that does not hold;
    ``mode``: why the claims are only reported when not enforced (shown in the verdict; default:
    not the paper's dimension)."""

    def __init__(self, enforce, context="", mode=None):
        self.enforce = bool(enforce)
        self.context = context
        self.mode = mode
        self.claims: list[Claim] = []

    def check(self, claim, holds, why_not=""):
        """Record whether ``claim`` holds (``why_not``: the message if it does not)."""
        holds = bool(holds)
        self.claims.append(Claim(str(claim), holds, "" if holds else str(why_not)))
        if self.enforce and not holds:
            raise AssertionError(f"{claim}: {why_not}" if why_not else str(claim))
        return holds

    @property
    def n_hold(self):
        return sum(c.holds for c in self.claims)

    def summary(self):
        head = f"{self.context}: " if self.context else ""
        return f"{head}{self.n_hold} of {len(self.claims)} claims hold"

    def markdown(self):
        esc = lambda s: s.replace("|", "\\|").replace("\n", " ")
        mode = ("every claim asserted" if self.enforce else
                self.mode or "the claims evaluated, not asserted: this is not the paper's dimension")
        lines = [f"**Verdict** ({mode}). {self.summary()}.", "", "| claim | verdict | why not |",
                 "|---|---|---|"]
        lines += [f"| {esc(c.claim)} | {'holds' if c.holds else '**does not hold**'} | "
                  f"{esc(c.detail)} |" for c in self.claims]
        return "\n".join(lines)

    def as_dict(self):
        return {"context": self.context, "enforced": self.enforce, "mode": self.mode,
                "n_hold": self.n_hold, "n": len(self.claims),
                "claims": [asdict(c) for c in self.claims]}

    def _repr_mimebundle_(self, include=None, exclude=None):
        return {"text/markdown": self.markdown(), MIME_TYPE: self.as_dict(),
                "text/plain": self.summary()}
