"""The theory's zero-flux ratios a = D_p*/D*, b = D_T*/D* for comparison with the DSMC columns
(mpmath; part of ``deltamix.dsmc.zero_flux``): at the theory's HSS (``theory_ratios``), at
another homogeneous state such as the simulated one (``theory_ratios_at_state``) and at the
Sonine-corrected HSS of docs/sonine_hss.md (``theory_ratios_sonine_hss``).
"""
from __future__ import annotations

__all__ = ["theory_ratios", "theory_ratios_at_state", "theory_ratios_sonine_hss"]


def theory_ratios(mix, dps=30):
    """a = D_p*/D*, b = D_T*/D* of the theory (Eqs. a1-a3 at the HSS of Eq. n1; mpmath at
    ``dps`` digits, returned as floats), and the same ratios of the three-function Galerkin
    ({V, S_1 V, S_2 V}, ``heat_flux.coupled_sonine_coefficients``, docs/heat_flux.md Sec. 7:
    an ablation that feeds the heat-flux polynomials back into the mass flux;
    ``transport.coupled_coefficients``). Also
    kappa = d ln T/d x1 along the HSS (at fixed Delta, by a central difference of the mpmath
    HSS with step 1e-12): in a column at rest T follows the local composition."""
    import mpmath
    from ..steady_state import solve_hss
    from ..transport import coefficients, coupled_coefficients
    with mpmath.workdps(dps):
        m = mix.to_mp() if not mix.is_mp else mix
        c = coefficients(m, precision="mp", dps=dps)
        cc = coupled_coefficients(m, precision="mp", dps=dps)
        Dc, Dpc, DTc = cc.D, cc.D_p, cc.D_T
        h = mpmath.mpf("1e-12")
        up = solve_hss(m.replace(x1=m.x1 + h), precision="mp", dps=dps).delta_star
        dn = solve_hss(m.replace(x1=m.x1 - h), precision="mp", dps=dps).delta_star
        kappa = -2 * (mpmath.log(up) - mpmath.log(dn)) / (2 * h)
        return {"a": float(c.D_p / c.D), "b": float(c.D_T / c.D), "a_coupled": float(Dpc / Dc),
                "b_coupled": float(DTc / Dc), "D": float(c.D), "D_p": float(c.D_p),
                "D_T": float(c.D_T), "kappa": float(kappa), "T1_over_T2": float(c.T1_over_T2),
                "delta_star": float(c.Delta_star)}


def theory_ratios_at_state(mix, gamma1, delta_star, dps=30):
    """a = D_p*/D* and b = D_T*/D* of Eqs. (a1)-(a4) evaluated at another homogeneous state
    (gamma1, Delta*), e.g. the simulated HSS, with the normal-solution slopes (a11), (a14)-(a16)
    of the theory's own HSS: how much of a difference between simulation and theory the error of
    the Maxwellian HSS (n1) alone explains (the slopes are left as they are). mpmath."""
    import mpmath
    from .. import diffusion
    from ..derivatives import normal_solution
    from ..steady_state import solve_hss
    with mpmath.workdps(dps):
        m = mix.to_mp() if not mix.is_mp else mix
        ns = normal_solution(m, solve_hss(m, precision="mp", dps=dps))
        g1 = mpmath.mpf(gamma1)
        Ds = mpmath.mpf(delta_star)
        g2 = (1 - m.x1 * g1) / m.x2
        nuD = diffusion.nu_D(m, g1, g2, Ds)
        Dp = diffusion.D_p(m, g1, nuD)
        DT = diffusion.D_T(m, Ds, ns.dgamma1_ddelta, ns.dzeta0_ddelta, Dp, nuD)
        D = diffusion.D(m, g1, ns.dgamma1_dx1, ns.dzeta0_dx1, Dp, DT, nuD)
        return {"a": float(Dp / D), "b": float(DT / D)}


def theory_ratios_sonine_hss(mix, dps=30):
    """a = D_p*/D*, b = D_T*/D* of Eqs. (a1)-(a4) at the Sonine-corrected HSS (docs/sonine_hss.md,
    ``solve_hss(hss="sonine", precision="mp")``), with T1/T2, Delta*, a2_1, a2_2 of that HSS. A stated
    approximation (docs/sonine_hss.md Sec. 7): the Appendix-A expressions with the Maxwellian trial
    functions evaluated at the Sonine T1/T2 and Delta*, the normal-solution slopes those of the
    Maxwellian cooling rates at that state; no a2 corrections of the first-order collision
    frequencies. mpmath at ``dps`` digits, returned as floats."""
    import mpmath
    from ..steady_state import solve_hss
    from ..transport import coefficients
    with mpmath.workdps(dps):
        m = mix.to_mp() if not mix.is_mp else mix
        s = solve_hss(m, precision="mp", dps=dps, hss="sonine")
        c = coefficients(m, precision="mp", dps=dps, hss=s)   # at that state, not solved again
        return {"a": float(c.D_p / c.D), "b": float(c.D_T / c.D), "T1_over_T2": float(c.T1_over_T2),
                "delta_star": float(c.Delta_star), "a2_1": float(s.a2_1), "a2_2": float(s.a2_2)}
