"""Independent references for collision-model tests: Eq. (root) by mpmath quadrature.

None of it is the package's code: the root function is integrated directly over the
impact measure of Eq. (g) and over the law of r.
"""

import mpmath


def root_by_quadrature(d, lam, r_weight, *, k=0, guess, dps=25):
    """sigma from Eq. (root), <(alpha^s + beta^s - 1) mu^(lam/2) w(mu)> = 0, s = sigma - d - lam.

    ``r_weight`` is a list of ``(r, weight)`` nodes (a point law: one node);
    ``w(mu) = mu^k``.  Eq. (sp): alpha = (1 - p) mu^(1/2), beta = [1 - (1 - p^2) mu]^(1/2),
    p = (1 - r)/2; Eq. (g): the measure mu^(-1/2) (1 - mu)^((d - 3)/2) dmu.
    """
    with mpmath.workdps(dps):
        d, lam, k = mpmath.mpf(d), mpmath.mpf(lam), mpmath.mpf(k)

        def G(sigma):
            s = sigma - d - lam
            total = 0
            for r, weight in r_weight:
                p = (1 - mpmath.mpf(r)) / 2

                def f(mu, p=p):
                    alpha = (1 - p) * mpmath.sqrt(mu)
                    beta = mpmath.sqrt(1 - (1 - p**2) * mu)
                    bracket = alpha**s + beta**s - 1
                    return (
                        bracket
                        * mu ** (lam / 2 + k - mpmath.mpf(1) / 2)
                        * (1 - mu) ** ((d - 3) / 2)
                    )

                total += weight * mpmath.quad(f, [0, 1])
            return total

        return mpmath.findroot(G, mpmath.mpf(guess))


def gauss_legendre_nodes(lo, hi):
    """24 Gauss-Legendre nodes and weights of the uniform law on [lo, hi] (weights sum to 1)."""
    xs, ws = [], []
    with mpmath.workdps(30):
        nodes = mpmath.calculus.quadrature.GaussLegendre(mpmath.mp).calc_nodes(4, mpmath.mp.prec)
        for x, w in nodes:  # on [-1, 1]
            xs.append(mpmath.mpf(lo) + (mpmath.mpf(hi) - mpmath.mpf(lo)) * (x + 1) / 2)
            ws.append(w / 2)
    return list(zip(xs, ws, strict=True))
