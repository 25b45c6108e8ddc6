"""transport.coefficients: the mp path carries the requested digits through the whole chain."""
import mpmath

from deltamix import Mixture
from deltamix.hp.checks import digits
from deltamix.transport import JSON_KEYS, coefficients

FIELD = {"lambda": "lam"}


def test_mp_coefficients_carry_the_requested_digits_at_default_global_precision():
    """Every step after the HSS (normal solution, diffusion, eta*, zeta_U) must run at ``dps``
    digits, not at the caller's global mpmath precision (15 digits by default)."""
    mix = Mixture(4.0, 2.0, 0.5, 0.5, 0.6, 0.55)
    assert mpmath.mp.dps == 15
    c40 = coefficients(mix, precision="mp", dps=40)
    with mpmath.workdps(60):
        c60 = coefficients(mix, precision="mp", dps=60)
        for key in JSON_KEYS:
            a, b = getattr(c40, FIELD.get(key, key)), getattr(c60, FIELD.get(key, key))
            assert digits(a, b) > 35, (key, digits(a, b))
