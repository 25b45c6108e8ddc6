"""Symbolic derivation of the shear-viscosity collision frequencies tau_ij* (Eq. (a5)).

Run:  PYTHONPATH=lib python docs/derivations/shear_viscosity_sympy.py
It prints the collision integrals for general dimension d and checks them against the closed
forms written in docs/shear_viscosity.md and coded in lib/deltamix/viscosity.py.

Method (see docs/shear_viscosity.md, Sec. 2):
  weak form  I[F] = sigma_ij^(d-1) int dv1 dv2 dsigma Theta(s) s f_iM(v1) f_jM(v2) F(v1, v2, v1'),
  s = sigma.g, g = v1 - v2, v1' = v1 - w sigma, w = mu_ji[(1+alpha) s + 2 Delta].
  Change variables to G = (a_i v1 + a_j v2)/(a_i + a_j) and g (unit Jacobian), a_i = m_i/(2 T_i);
  f_iM f_jM = n_i n_j (Gaussian in G, variance 1/(2A) per component, A = a_i + a_j)
              x (Gaussian in g, variance 1/(2b), b = a_i a_j/A).
  Coordinates: sigma = e1, g = s e1 + t e2, G = G1 e1 + G2 e2 + G_perp  (|G_perp|^2 = R2, d-2 dims).
  Average over G1, G2, R2 (Gaussian / chi^2 moments), then t^2 -> g^2 - s^2, then
  E_g int dsigma Theta(s) s^(n+1) g^(2m)
      = pi^((d-1)/2)/Gamma(d/2) Gamma((n+2)/2) rf((d+n+1)/2, m) b^(-(n+1+2m)/2).
"""
import sympy as sp

d = sp.Symbol("d", positive=True)
G1, G2, R2, s, t, g2 = sp.symbols("G1 G2 R2 s t g2", real=True)
A, b, c1, c2 = sp.symbols("A b c1 c2", positive=True)
mu, al, De = sp.symbols("mu_ji alpha Delta", real=True)


def gauss_moment(k, var):
    """E[X^k] for a centred Gaussian of variance var."""
    if k % 2:
        return sp.Integer(0)
    return sp.factorial2(k - 1) * var ** (k // 2)


def average_G(expr):
    """Average a polynomial over G1, G2 (variance 1/(2A)) and R2 = |G_perp|^2 (chi^2, d-2 dims)."""
    p = sp.Poly(sp.expand(expr), G1, G2, R2)
    out = 0
    for (k1, k2, k3), coef in p.terms():
        out += coef * gauss_moment(k1, 1 / (2 * A)) * gauss_moment(k2, 1 / (2 * A)) \
            * sp.rf((d - 2) / 2, k3) / A ** k3
    return sp.expand(out)


def integrate_sg(expr):
    """E_g int dsigma Theta(s) s * expr, expr polynomial in s, g2 (t eliminated);
    returned without the common factor pi^((d-1)/2)/Gamma(d/2)."""
    p = sp.Poly(sp.expand(expr), s, g2)
    out = 0
    for (n, m), coef in p.terms():
        out += coef * sp.gamma(sp.Rational(n + 2, 2)) * sp.expand_func(sp.rf((d + n + 1) / 2, m)) \
            * b ** (-sp.Rational(n + 1 + 2 * m, 2))
    return out


def dot(x, y):
    return x[0] * y[0] + x[1] * y[1] + x[2] * y[2]


# vectors as (e1, e2, perp) with the perp-perp "dot" encoded by the third slot product rule
def vec(e1, e2, perp):  # perp is 1 (G_perp present) or 0
    return (e1, e2, perp)


def dotv(x, y):
    return x[0] * y[0] + x[1] * y[1] + x[2] * y[2] * R2


w = mu * ((1 + al) * s + 2 * De)
v1 = vec(G1 + c1 * s, G2 + c1 * t, 1)
v2 = vec(G1 - c2 * s, G2 - c2 * t, 1)
v1p = vec(G1 + c1 * s - w, G2 + c1 * t, 1)


def PiPi(x, y):
    """Pi(x):Pi(y) = (x.y)^2 - x^2 y^2/d, Pi_kl(V) = V_k V_l - V^2 delta_kl/d."""
    return dotv(x, y) ** 2 - dotv(x, x) * dotv(y, y) / d


def collide(F):
    e = average_G(F)
    e = sp.expand(e)
    # t only with even powers
    pt = sp.Poly(e, t)
    assert all(k % 2 == 0 for (k,) in pt.monoms()), "odd power of t survived"
    e = sp.expand(e.subs(t**2, g2 - s**2))
    return sp.expand(integrate_sg(e))


# Bracket integrals (without n_i n_j sigma_ij^(d-1) pi^((d-1)/2)/Gamma(d/2) and without masses)
K1 = collide(PiPi(v1, v1p) - PiPi(v1, v1))   # psi = Pi(v1), phi_i = Pi(v1)
K2 = collide(PiPi(v2, v1p) - PiPi(v2, v1))   # psi = Pi(v1), phi_j = Pi(v2)
KE = collide(dotv(v1p, v1p) - dotv(v1, v1))  # psi = v1^2 (energy)

# Reduced variables: thermal speed sqrt(2T/mbar) = 1, mbar = 1 -> a_i = theta_i; m_i = M_i;
# T_i = M_i/(2 theta_i); n = sigma12 = 1 -> nu = 1.
thi, thj, Mi, Mj = sp.symbols("theta_i theta_j M_i M_j", positive=True)
sub = {A: thi + thj, b: thi * thj / (thi + thj), c1: thj / (thi + thj), c2: thi / (thi + thj)}
pref = sp.pi ** ((d - 1) / 2) / sp.gamma(d / 2)


def red(e):
    return sp.expand(e.subs(sub))


K1r, K2r, KEr = red(K1), red(K2), red(KE)


# ---------------------------------------------------------------------------------------------
# Collision frequencies.  Projection of sum_j J_ij on m_i Pi_ab (V), divided by
# (d-1)(d+2) n_j T_j^2 (the isotropic tensor delta_ak delta_bl + delta_al delta_bk - (2/d)
# delta_ab delta_kl has full contraction (d-1)(d+2)).  The first-order equation
#   2 n_i T_i S_ab = - sum_j [ eta_i K1_ij/(n_i T_i^2) + eta_j K2_ij/(n_j T_j^2) ] 2 S_ab /((d-1)(d+2))
# (K = projected integrals incl. n_i n_j sigma_ij^(d-1) m_i m_(i or j)) gives
#   n_i T_i = sum_j tau_ij eta_j,   tau_ii = -(sum_j K1_ij + K2_ii)/((d-1)(d+2) n_i T_i^2),
#   tau_ij = -K2_ij/((d-1)(d+2) n_j T_j^2);   in reduced units (n = sigma12 = mbar = 2T/mbar = 1:
#   nu = 1, p = 1/2, eta = eta*/2) this is x_i gamma_i = sum_j tau_ij* eta_j*.
x_i, x_j, s_ii, s_ij = sp.symbols("x_i x_j s_ii s_ij", positive=True)


def pair(K, th_a, th_b, M_a, M_b, mu_val):
    """bracket integral K for the pair (a, b) in reduced variables (a_i = theta_i)."""
    return K.subs({A: th_a + th_b, b: th_a * th_b / (th_a + th_b), c1: th_b / (th_a + th_b),
                   c2: th_a / (th_a + th_b)}).subs(mu, mu_val)


def taus(thi_, thj_, Mi_, Mj_, xi_, xj_, sii_, aii, aij, Dl):
    """(tau_ii*, tau_ij*) for species i in a binary mixture; s_ij = 1 (sigma12 units)."""
    Ti = Mi_ / (2 * thi_)
    Tj = Mj_ / (2 * thj_)
    norm = (d - 1) * (d + 2)
    muji = Mj_ / (Mi_ + Mj_)
    K1ii = pair(K1, thi_, thi_, Mi_, Mi_, sp.Rational(1, 2)).subs(al, aii)
    K2ii = pair(K2, thi_, thi_, Mi_, Mi_, sp.Rational(1, 2)).subs(al, aii)
    K1ij = pair(K1, thi_, thj_, Mi_, Mj_, muji).subs(al, aij)
    K2ij = pair(K2, thi_, thj_, Mi_, Mj_, muji).subs(al, aij)
    proj_ii = pref * (Mi_**2 * xi_ * xi_ * sii_ * (K1ii + K2ii) + Mi_**2 * xi_ * xj_ * K1ij)
    proj_ij = pref * Mi_ * Mj_ * xi_ * xj_ * K2ij
    tii = -proj_ii / (norm * xi_ * Ti**2)
    tij = -proj_ij / (norm * xj_ * Tj**2)
    return tii.subs(De, Dl), tij.subs(De, Dl)


def zeta_i(thi_, thj_, Mi_, Mj_, xi_, xj_, sii_, aii, aij, Dl):
    """zeta_i* = -(1/(d n_i T_i)) sum_j int m_i v^2 J_ij, Eq. (1.16.1), reduced."""
    Ti = Mi_ / (2 * thi_)
    muji = Mj_ / (Mi_ + Mj_)
    Eii = pair(KE, thi_, thi_, Mi_, Mi_, sp.Rational(1, 2)).subs(al, aii)
    Eij = pair(KE, thi_, thj_, Mi_, Mj_, muji).subs(al, aij)
    tot = pref * Mi_ * xi_ * (xi_ * sii_ * Eii + xj_ * Eij)
    return (-tot / (d * xi_ * Ti)).subs(De, Dl)


def check_against_library(ndigits=30):
    """Evaluate the symbolic tau_ij*, zeta_i* at random rational points and compare with
    deltamix.viscosity / deltamix.cooling at mpmath precision."""
    import random
    import mpmath
    from deltamix.parameters import Mixture
    from deltamix.viscosity import shear_collision_frequencies
    from deltamix.cooling import partial_cooling_rates
    mpmath.mp.dps = ndigits + 10
    rng = random.Random(12345)
    worst_tau = worst_zeta = mpmath.mpf(0)
    for trial in range(6):
        dim = [2, 3, 2, 3, 4, 5][trial]
        q = lambda lo, hi: sp.Rational(rng.randint(int(lo * 100), int(hi * 100)), 100)
        mu_r, sr, x1 = q(0.2, 5), q(0.3, 3), q(0.1, 0.9)
        a11, a22, a12 = q(0.3, 1), q(0.3, 1), q(0.3, 1)
        g1, g2, Dl = q(0.4, 2), q(0.4, 2), q(0, 1.5)
        M1, M2 = 2 * mu_r / (1 + mu_r), 2 / (1 + mu_r)
        s11, s22 = 2 * sr / (1 + sr), 2 / (1 + sr)
        th1, th2 = M1 / g1, M2 / g2
        x2 = 1 - x1
        sub_d = {d: dim}
        t11, t12 = taus(th1, th2, M1, M2, x1, x2, s11**(dim - 1), a11, a12, Dl)
        t22, t21 = taus(th2, th1, M2, M1, x2, x1, s22**(dim - 1), a22, a12, Dl)
        z1 = zeta_i(th1, th2, M1, M2, x1, x2, s11**(dim - 1), a11, a12, Dl)
        z2 = zeta_i(th2, th1, M2, M1, x2, x1, s22**(dim - 1), a22, a12, Dl)
        sym = [sp.N(e.subs(sub_d), ndigits + 5) for e in (t11, t12, t21, t22, z1, z2)]
        mpf = lambda r: mpmath.mpf(r.p) / r.q
        mix = Mixture(mpf(mu_r), mpf(sr), mpf(x1), mpf(a11), mpf(a22), mpf(a12), dim=dim)
        lib_t = shear_collision_frequencies(mix, mpf(g1), mpf(g2), mpf(Dl))
        lib_z = partial_cooling_rates(mix, mpf(g1), mpf(g2), mpf(Dl))
        for s_, l_ in zip(sym[:4], lib_t):
            worst_tau = max(worst_tau, abs(mpmath.mpf(str(s_)) - l_) / abs(l_))
        for s_, l_ in zip(sym[4:], lib_z):
            worst_zeta = max(worst_zeta, abs(mpmath.mpf(str(s_)) - l_) / max(abs(l_), 1))
    return worst_tau, worst_zeta


if __name__ == "__main__":
    sp.init_printing(use_unicode=False)
    print("K1 (psi=Pi(v1), phi_i=Pi) / [pi^((d-1)/2)/Gamma(d/2)] =")
    print(sp.collect(sp.expand(K1r), [De, al], sp.factor))
    print("\nK2 (psi=Pi(v1), phi_j=Pi) / [...] =")
    print(sp.collect(sp.expand(K2r), [De, al], sp.factor))
    print("\nKE (psi=v1^2) / [...] =")
    print(sp.collect(sp.expand(KEr), [De, al], sp.factor))

    wt, wz = check_against_library()
    print("\nmax rel. difference symbolic vs deltamix.viscosity tau_ij*: ", mpmath_str := str(wt))
    print("max difference symbolic vs deltamix.cooling (Eq. 1.29.2) zeta_i*:", str(wz))


def check_compact_forms():
    """The compact bracket integrals quoted in docs/shear_viscosity.md, Sec. 3 (difference must be 0)."""
    th_i, th_j = thi, thj
    bb = th_i * th_j / (th_i + th_j)
    cc = th_j / (th_i + th_j)
    a = 1 + al
    K1c = (d - 1) / (d * th_i**2) * (2 * mu**2 * De**2 * sp.sqrt(bb)
                                     - sp.sqrt(sp.pi) * mu * De * ((d + 2) - 2 * mu * a)
                                     - mu * a * (2 * (d + 2) + 2 * cc - 3 * mu * a) / (2 * sp.sqrt(bb)))
    K2c = (d - 1) / (d * th_j**2) * (2 * mu**2 * De**2 * sp.sqrt(bb) + 2 * sp.sqrt(sp.pi) * mu**2 * a * De
                                     + mu * a * (3 * mu * a - 2 * cc) / (2 * sp.sqrt(bb)))
    KEc = mu * (4 * mu * De**2 / sp.sqrt(bb) + 2 * sp.sqrt(sp.pi) * De * (a * mu - cc) / bb
                + a * (mu * a - 2 * cc) / bb**sp.Rational(3, 2))
    return [sp.simplify(x - y) for x, y in ((K1r, K1c), (K2r, K2c), (KEr, KEc))]


if __name__ == "__main__":
    print("compact forms of docs/shear_viscosity.md minus derived (must be [0, 0, 0]):", check_compact_forms())
    # own_ii - cross_ii/2 (viscosity.py notation) in closed form
    th = sp.Symbol("theta", positive=True)
    a = 1 + al
    rb = sp.sqrt(th / 2)
    own = sp.Rational(1, 2) * (a * (2 * (d + 2) + 1 - sp.Rational(3, 2) * a) / (2 * rb)
                               + sp.sqrt(sp.pi) * (d + 2 - a) * De - rb * De**2)
    cross = a * (sp.Rational(3, 2) * a - 1) / (2 * rb) + sp.sqrt(sp.pi) * a * De + rb * De**2
    target = a * (2 * d + 3 - 3 * al) / (2 * sp.sqrt(2 * th)) + sp.sqrt(sp.pi) / 2 * (d - 2 * al) * De \
        - sp.sqrt(th / 2) * De**2
    print("own_ii - cross_ii/2 minus closed form (must be 0):", sp.simplify(own - cross / 2 - target))
