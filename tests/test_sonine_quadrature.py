"""omega_ik* (a10) and xi_i* (a8) against direct weak-form quadrature with the scalar Sonine
trial function inserted (hp.collision_quadrature.omega_quadrature), independent of the closed
forms in cooling_first_order and of the reduction to derivatives of Eq. (1.29.2)."""
import mpmath
import pytest

from deltamix import Mixture
from deltamix.cooling_first_order import omega_matrix, xi_coefficients, xi_coefficients_printed
from deltamix.hp.collision_quadrature import omega_quadrature

CASES = [((4.0, 2.0, 0.3, 0.5, 0.8, 0.6), "1.2", "0.9", "0.4"),
         ((0.3, 0.5, 0.7, 0.9, 0.4, 0.65), "0.8", "1.1", "0.7")]


@pytest.mark.parametrize("dim", [2, 3])
@pytest.mark.parametrize("p, g1, g2, D", CASES)
def test_omega_and_xi_closed_forms_agree_with_quadrature_to_18_digits(p, g1, g2, D, dim):
    with mpmath.workdps(22):
        mix = Mixture(*p, dim=dim).to_mp()
        g1, g2, D = mpmath.mpf(g1), mpmath.mpf(g2), mpmath.mpf(D)
        q = omega_quadrature(mix, g1, g2, D)
        c = omega_matrix(mix, g1, g2, D)
        tol = mpmath.mpf(10) ** -18
        for i in range(2):
            for k in range(2):
                assert abs(q[i][k] - c[i][k]) <= tol * abs(c[i][k]), (i, k)
        xi_q = [-(mix.x1 * q[0][k] + mix.x2 * q[1][k]) for k in range(2)]
        xi_c = xi_coefficients(mix, g1, g2, D)
        for k in range(2):
            assert abs(xi_q[k] - xi_c[k]) <= tol * abs(xi_c[k])
        # ... while (a8) as printed misses the quadrature (theta1 != theta2 here)
        xi_p = xi_coefficients_printed(mix, g1, g2, D)
        assert max(abs(xi_p[k] - xi_q[k]) / abs(xi_q[k]) for k in range(2)) > 1e-3
