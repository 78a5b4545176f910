"""sigma for 1e6 < d < 1e16, where mpmath's 2F1 series does not converge (c = (d + lam)/2 large).

``sigma --d 1e7 --lam 1 --r 0.5`` printed a traceback (mpmath's NoConvergence from the
double-precision start and from G itself).  Reference: Eq. (main) with its 2F1 summed
term by term here (at c ~ 5e6 the terms fall by a factor ~ z n / c each: the direct series
converges fast; mpmath's hyp2f1 transforms near z = 1 and fails), its root by findroot.
"""

import mpmath
import pytest

import cascade_theory as ct


def g_direct(s, d, lam, r):
    """Eq. (main) with the hypergeometric series summed directly (independent of hyp2f1)."""
    p = (1 - mpmath.mpf(r)) / 2
    q = 1 - p
    a, b, c, z = -s / 2, (lam + 1) / mpmath.mpf(2), (d + lam) / mpmath.mpf(2), 1 - p * p
    term, total, n = mpmath.mpf(1), mpmath.mpf(1), 0
    while abs(term) > mpmath.mpf(10) ** (-mpmath.mp.dps - 5):
        term *= (a + n) * (b + n) / ((c + n) * (n + 1)) * z
        total += term
        n += 1
    ratio = mpmath.gammaprod([(s + lam + 1) / 2, c], [(s + lam + d) / 2, b])
    return q**s * ratio + total - 1  # Eq. (main)


@pytest.mark.parametrize("d", [10**7, 10**9, 10**12])
def test_sigma_between_the_mpmath_and_the_series_range(d):
    with mpmath.workdps(40):
        s_ref = mpmath.findroot(lambda s: g_direct(s, d, 1, "0.5"), mpmath.mpf("1.95"))
    sigma = ct.sigma(d, 1, "0.5", digits=30)
    with mpmath.workdps(60):
        assert abs((sigma - d - 1) - s_ref) < mpmath.mpf(10) ** (-30 + mpmath.log10(d) + 2)


@pytest.mark.slow
def test_the_cli_answers_at_d_1e7(cli):
    out = cli.run("sigma", "--d", "1e7", "--lam", "1", "--r", "0.5", "--digits", "20")
    assert out.returncode == 0, out.stderr
    assert "Traceback" not in out.stderr
    line = next(x for x in out.stdout.splitlines() if x.startswith("s = sigma - d - lam"))
    with mpmath.workdps(40):
        s_ref = mpmath.findroot(lambda s: g_direct(s, 10**7, 1, "0.5"), mpmath.mpf("1.95"))
        assert abs(mpmath.mpf(line.split("=")[-1]) - s_ref) < 1e-19  # 20 digits printed
