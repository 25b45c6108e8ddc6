"""Mixture parameters: a validated, frozen, broadcastable parameter object.

Inputs are the paper's control parameters (Sec. II C): mass ratio m1/m2, diameter ratio
sigma1/sigma2, mole fraction x1, restitution coefficients alpha11, alpha22, alpha12 and the
dimension d. One energy-injection velocity Delta for all pairs (Delta11 = Delta22 = Delta12).
Units: mbar = (m1+m2)/2 for masses, sigma12 = (sigma1+sigma2)/2 for lengths.
"""
from __future__ import annotations

from dataclasses import dataclass, fields

import mpmath
import numpy as np

from . import _backend as B

__all__ = ["Mixture", "relabel", "ParameterError"]


class ParameterError(ValueError):
    """Invalid mixture parameter: the message names the parameter and its allowed range."""


_RANGES = {
    "mass_ratio": "mass_ratio = m1/m2 must be finite and > 0",
    "diameter_ratio": "diameter_ratio = sigma1/sigma2 must be finite and > 0",
    "x1": "x1 (mole fraction of species 1) must lie in the open interval (0, 1)",
    "alpha11": "alpha11 must lie in (0, 1]",
    "alpha22": "alpha22 must lie in (0, 1]",
    "alpha12": "alpha12 must lie in (0, 1]",
}


def _check(name, value):
    if B.is_mp(value):
        ok_finite = mpmath.isfinite(value)
        v = value
        bad = not ok_finite
        if not bad:
            if name in ("mass_ratio", "diameter_ratio"):
                bad = not (v > 0)
            elif name == "x1":
                bad = not (0 < v < 1)
            else:
                bad = not (0 < v <= 1)
        if bad:
            raise ParameterError(f"{_RANGES[name]}; got {value}")
        return value
    arr = np.asarray(value, dtype=float)
    with np.errstate(invalid="ignore"):
        if name in ("mass_ratio", "diameter_ratio"):
            good = np.isfinite(arr) & (arr > 0)
        elif name == "x1":
            good = np.isfinite(arr) & (arr > 0) & (arr < 1)
        else:
            good = np.isfinite(arr) & (arr > 0) & (arr <= 1)
    if not np.all(good):
        if arr.ndim == 0:
            raise ParameterError(f"{_RANGES[name]}; got {float(arr)!r}")
        bad_idx = [tuple(i) if len(i) > 1 else int(i[0]) for i in np.argwhere(~good)[:5].tolist()]
        bad_vals = arr[~good][:5].tolist()
        raise ParameterError(f"{_RANGES[name]}; got {bad_vals} at index {bad_idx}"
                             f"{' (first 5 shown)' if (~good).sum() > 5 else ''}")
    return arr


@dataclass(frozen=True)
class Mixture:
    """A binary Delta-model mixture (or an array of them).

    Parameters broadcast against each other; ``dim`` is a single integer d >= 2.
    Derived attributes (all reduced): mu, x2, M1 = m1/mbar, M2 = m2/mbar, mu12, mu21,
    s11 = sigma11/sigma12, s22 = sigma22/sigma12, cd = pi^((d-1)/2)/(d Gamma(d/2)).
    """

    mass_ratio: object
    diameter_ratio: object
    x1: object
    alpha11: object
    alpha22: object
    alpha12: object
    dim: int = 2

    def __post_init__(self):
        d = self.dim
        if isinstance(d, bool) or not isinstance(d, (int, np.integer)) or d < 2:
            raise ParameterError(f"dim (dimension d) must be an integer >= 2; got {d!r}")
        object.__setattr__(self, "dim", int(d))
        vals = {f.name: _check(f.name, getattr(self, f.name)) for f in fields(self) if f.name != "dim"}
        if not any(B.is_mp(v) for v in vals.values()):
            try:
                arrs = np.broadcast_arrays(*vals.values())
            except ValueError as exc:
                raise ParameterError(f"mixture parameters do not broadcast to one shape: {exc}") from None
            vals = {k: np.array(a, dtype=float) for k, a in zip(vals, arrs)}
        else:
            vals = {k: (v if B.is_mp(v) else mpmath.mpf(float(np.asarray(v)))) for k, v in vals.items()}
        for k, v in vals.items():
            object.__setattr__(self, k, v)

    # ------------------------------------------------------------------ constructors
    @classmethod
    def common(cls, mass_ratio, diameter_ratio, x1, alpha, dim=2):
        """All alpha_ij equal to ``alpha`` (the paper's 'common coefficient of restitution')."""
        return cls(mass_ratio, diameter_ratio, x1, alpha, alpha, alpha, dim)

    def to_mp(self):
        """The same (scalar) mixture with mpmath parameters: the exact binary values of the floats,
        so that float-vs-mp comparisons compare the same mixture (near alpha -> 1 a decimal
        round trip would change 1 - alpha by ~1e-17/(1 - alpha) relative)."""
        if self.shape not in ((), (1,)):
            raise ParameterError("to_mp() needs a single mixture (scalar parameters)")
        conv = lambda v: v if B.is_mp(v) else mpmath.mpf(float(np.asarray(v).reshape(-1)[0]))  # exact binary value
        return Mixture(*(conv(getattr(self, f)) for f in _FIELDS), dim=self.dim)

    def at(self, index):
        """The single mixture at ``index`` of an array of mixtures."""
        return Mixture(*(np.asarray(getattr(self, f))[index] for f in _FIELDS), dim=self.dim)

    def replace(self, **changes):
        kw = {f: getattr(self, f) for f in _FIELDS}
        kw["dim"] = self.dim
        kw.update(changes)
        return Mixture(**kw)

    def as_dict(self):
        out = {}
        for f in _FIELDS:
            v = getattr(self, f)
            out[f] = float(v) if B.is_mp(v) or np.ndim(v) == 0 else np.asarray(v).tolist()
        out["dim"] = self.dim
        return out

    # ------------------------------------------------------------------ derived
    @property
    def is_mp(self) -> bool:
        return B.is_mp(self.x1)

    @property
    def shape(self):
        return () if self.is_mp else np.shape(self.x1)

    @property
    def mu(self):
        return self.mass_ratio

    @property
    def x2(self):
        return 1 - self.x1

    @property
    def M1(self):
        return 2 * self.mu / (1 + self.mu)

    @property
    def M2(self):
        return 2 / (1 + self.mu)

    @property
    def mu12(self):
        return self.mu / (1 + self.mu)

    @property
    def mu21(self):
        return 1 / (1 + self.mu)

    @property
    def s11(self):
        r = self.diameter_ratio
        return 2 * r / (1 + r)

    @property
    def s22(self):
        return 2 / (1 + self.diameter_ratio)

    @property
    def cd(self):
        return B.cd(self.dim, like=self.x1)


_FIELDS = ("mass_ratio", "diameter_ratio", "x1", "alpha11", "alpha22", "alpha12")


def relabel(mix: Mixture) -> Mixture:
    """Swap the labels of the two species (1 <-> 2): m1/m2 -> m2/m1, sigma1/sigma2 -> sigma2/sigma1,
    x1 -> x2, alpha11 <-> alpha22."""
    return Mixture(1 / mix.mass_ratio, 1 / mix.diameter_ratio, 1 - mix.x1,
                   mix.alpha22, mix.alpha11, mix.alpha12, dim=mix.dim)
