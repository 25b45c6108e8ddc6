"""The stability matrices of Eqs. 2.6-2.8 re-derived symbolically (sympy) by linearising the
Navier-Stokes equations 1.23-1.26 (docs/derivations/derive_stability_matrices.py), compared with
the library (lib/deltamix/stability.py) and with the paper as printed (docs/stability_matrices.md).
"""
import importlib.util
import re
from pathlib import Path

import numpy as np
import pytest
import sympy as sp

from deltamix import stability as st

ROOT = Path(__file__).resolve().parents[1]
_spec = importlib.util.spec_from_file_location(
    "derive_stability_matrices", ROOT / "docs" / "derivations" / "derive_stability_matrices.py")
der = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(der)

NAMES = ("M0", "M1", "M2")


@pytest.fixture(scope="module")
def derived():
    M0, M1, M2, c_perp = der.derive()
    return (M0, M1, M2), c_perp


@pytest.fixture(scope="module")
def generic():
    return der.small_k_charpoly()


@pytest.fixture(scope="module")
def points():
    return der.random_points(count=6, seed=7)


def library_args(pt):
    S = der.REDUCED_SYMBOLS
    return {name: float(pt[sym]) for name, sym in S.items()}


def evaluate(mats, pt):
    return [np.array(sp.N(Mx.subs(pt), 30).tolist(), dtype=complex) for Mx in mats]


def test_sympy_linearisation_equals_library_derived_matrices(derived, points):
    mats, _ = derived
    for pt in points:
        lib = st.longitudinal_matrices(**library_args(pt), variant="derived")
        for name, a, b in zip(NAMES, evaluate(mats, pt), lib):
            assert np.allclose(a.imag, 0, atol=0), name
            assert np.allclose(a.real, b, rtol=1e-13, atol=1e-14), name


def test_library_printed_variant_is_the_printed_eqs_2_6_to_2_8(points):
    for pt in points:
        lib = st.longitudinal_matrices(**library_args(pt), variant="printed")
        for name, a, b in zip(NAMES, evaluate(der.printed(), pt), lib):
            assert np.allclose(a.real, b, rtol=1e-13, atol=1e-14), name


def test_printed_matrices_differ_from_derivation_exactly_in_the_documented_elements(derived):
    mats, _ = derived
    differing = {(name, i - 1, j - 1) for name, i, j, _, _, diff in der.compare(mats, der.printed())
                 if diff != 0}
    assert differing == set(st.PRINTED_DIFFERS_FROM_DERIVED)
    # each differs by +(1/d) x (heat-flux coefficient): printed -(2/d), derived -(1/d)
    x1, d = der.x1, der.d
    heat = {0: x1 * der.Dpps, 1: der.lams, 2: der.Ls}
    for name, i, j in differing:
        diff = sp.simplify(mats[2][i, j] - der.printed()[2][i, j])
        assert sp.simplify(diff - heat[j] / d) == 0
    # and the documentation lists exactly these elements (1-based, as "M2[i,j]")
    doc = (ROOT / "docs" / "stability_matrices.md").read_text()
    table = doc.split("<!-- differing-elements -->")[1].split("<!-- /differing-elements -->")[0]
    listed = {("M2", int(i) - 1, int(j) - 1) for i, j in re.findall(r"M2\[(\d),(\d)\]", table)}
    assert listed == differing


def test_appendix_b_element_lists_agree_with_2_8_except_b12_M44(points):
    mats_p = dict(zip(NAMES, der.printed()))
    off = set()
    for (name, i, j), val in der.appendix_b_elements().items():
        if sp.simplify(val - mats_p[name][i - 1, j - 1]) != 0:
            off.add((name, i - 1, j - 1))
            assert sp.simplify(val / mats_p[name][i - 1, j - 1] - 2) == 0   # b12 M44 = 2 x 2.8
    assert off == set(st.APPENDIX_B_DIFFERS_FROM_PRINTED)
    for pt in points:   # the library's Appendix-B matrices carry exactly those element values
        lib = st.appendix_b_matrices(**library_args(pt))
        for name, a, b in zip(NAMES, evaluate(der.appendix_b_mats(), pt), lib):
            assert np.allclose(a.real, b, rtol=1e-13, atol=1e-14), name


def test_linearised_momentum_equation_gives_longitudinal_over_transverse_damping_2_dminus1_over_d(derived):
    mats, c_perp = derived
    assert sp.simplify(c_perp - (1 + der.mu) / (4 * (1 - der.x1 + der.mu * der.x1)) * der.etas) == 0  # 2.3.2
    assert sp.simplify(-mats[2][3, 3] / c_perp - 2 * (der.d - 1) / der.d) == 0


def test_characteristic_polynomial_expansion_equals_library_perturbation_theory(derived, points, generic):
    """Order-by-order solution of det(M - s) = 0 (the paper's route to Appendix B) versus the
    library's Kato perturbation theory, for the derived and the printed matrices."""
    G0, G1, G2 = der.structured_generic()
    syms = sorted(set().union(*(Gx.free_symbols for Gx in (G0, G1, G2))) - {der.A, der.B}, key=str)
    for mats, variant in ((derived[0], "derived"), (der.printed(), "printed")):
        for pt in points[:3]:
            M0, M1, M2 = (Mx.subs(pt) for Mx in mats)
            sub = {der.A: -M0[1, 0], der.B: M0[1, 1]}
            for s_ in syms:
                name = str(s_)
                Mx, (i, j) = ((M1, (int(name[1]) - 1, int(name[2]) - 1)) if name[0] == "e"
                              else (M2, (int(name[1]) - 1, int(name[2]) - 1)))
                sub[s_] = Mx[i, j]
            lib = st.small_k_coefficients(**library_args(pt), source=variant)
            for n in range(1, 5):
                for order, arr in enumerate(lib):
                    ref = complex(sp.N(sp.sympify(generic[n][order]).subs(sub), 30))
                    assert abs(ref - arr[n - 1]) <= 1e-12 * (1 + abs(ref)), (variant, n, order)


def test_appendix_b_closed_forms_equal_characteristic_polynomial_for_generic_matrices(generic):
    """b2, b7, b8, b10, b11 hold for every matrix with the structure of 2.6-2.8 (symbolically)."""
    G = der.structured_generic()
    ck = generic
    ab = der.appendix_b_closed_forms(*G)
    e24, e34, e43 = sp.symbols("e24 e34 e43")
    probe = {e24: sp.Rational(1, 3), e34: sp.Rational(-2, 3), e43: -sp.Rational(1, 4)}
    for n in (1, 2, 3, 4):
        for order in (0, 2):
            assert sp.simplify(sp.sympify(ck[n][order]) - ab[n][order]) == 0, (n, order)
        # first order: b7's sqrt(M43 (M24 - M34)) is +- i c on the physical branch
        assert sp.simplify(sp.sympify(ck[n][1]) ** 2 - sp.sympify(ab[n][1]) ** 2) == 0
        assert sp.N(sp.sympify(ck[n][1]).subs(probe) - sp.sympify(ab[n][1]).subs(probe)) == 0


def test_first_order_equation_is_b1():
    b1, s0, a = der.b1_first_order()
    assert sp.expand(b1 - s0 ** 2 * a * (4 * s0 - 3 * der.B)) == 0
