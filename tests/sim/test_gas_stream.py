"""The gas kernel's random stream (xoshiro256+): the reference algorithm, and its uniforms."""

from __future__ import annotations

import copy

import numpy as np
import pytest

from cascade_theory.sim.gas import GasState, run_gas_until
from cascade_theory.sim.gas.kernels import stream_state, uniforms

MASK = (1 << 64) - 1


def _reference(words: list[int], k: int) -> list[float]:
    """Blackman and Vigna's xoshiro256+ (prng.di.unimi.it/xoshiro256plus.c) in Python integers."""
    s = list(words)
    out = []
    for _ in range(k):
        result = (s[0] + s[3]) & MASK
        t = (s[1] << 17) & MASK
        s[2] ^= s[0]
        s[3] ^= s[1]
        s[1] ^= s[2]
        s[0] ^= s[3]
        s[2] ^= t
        s[3] = ((s[3] << 45) | (s[3] >> 19)) & MASK
        out.append((result >> 11) * 2.0**-53)
    return out


@pytest.mark.parametrize("seed", [0, 1, 12345])
def test_stream_is_the_reference_xoshiro256plus(seed):
    rs = stream_state(seed)
    words = [int(w) for w in rs]
    assert uniforms(rs, 1000).tolist() == _reference(words, 1000)


def test_stream_state_comes_from_seed_sequence_and_advances_in_place():
    """The first child of SeedSequence(seed), not the root that seeds default_rng(seed)."""
    rs = stream_state(7)
    expected = np.random.SeedSequence(7).spawn(1)[0].generate_state(4, np.uint64)
    np.testing.assert_array_equal(rs, expected)
    root = np.random.SeedSequence(7).generate_state(4, np.uint64)
    assert not np.array_equal(rs, root)
    first = uniforms(rs, 10)
    assert not np.array_equal(rs, expected)  # advanced
    assert not np.array_equal(uniforms(rs, 10), first)
    assert not np.array_equal(uniforms(stream_state(8), 10), first)


def test_uniforms_have_the_moments_and_no_lag_one_correlation():
    """n = 1e6: mean 1/2 and variance 1/12 within 5 standard errors, 64-bin chi2 within
    5 sigma of its 63 degrees of freedom, lag-1 correlation within 5/sqrt(n)."""
    n = 10**6
    u = uniforms(stream_state(3), n)
    assert abs(u.mean() - 0.5) < 5 * np.sqrt(1 / 12 / n)
    assert abs(u.var() - 1 / 12) < 5 * np.sqrt(1 / 180 / n)  # (mu_4 - sigma^4) = 1/180
    counts = np.bincount((u * 64).astype(int), minlength=64)
    chi2 = float(((counts - n / 64) ** 2 / (n / 64)).sum())
    assert abs(chi2 - 63) < 5 * np.sqrt(2 * 63)
    assert abs(np.corrcoef(u[:-1], u[1:])[0, 1]) < 5 / np.sqrt(n)


def test_the_stream_belongs_to_the_gas():
    """Two copies of one gas continue identically; a third gas in between changes neither."""
    s = GasState(300, 2, 1.0, 0.5, seed=4)
    run_gas_until(s, 5 * s.tau0, None, 0.0)
    a, b = copy.deepcopy(s), copy.deepcopy(s)
    run_gas_until(a, 10 * s.tau0, None, 0.0)
    other = GasState(300, 2, 1.0, 0.5, seed=5)
    run_gas_until(other, 5 * other.tau0, None, 0.0)
    run_gas_until(b, 10 * s.tau0, None, 0.0)
    np.testing.assert_array_equal(a.x, b.x)
    assert a.collisions == b.collisions


def test_plain_rejection_leaves_the_gas_and_its_stream_alone():
    """The benchmark's plain acceptance-rejection runs on copies of the rows and of the stream."""
    from cascade_theory.sim.gas import plain_rejection_rate

    s = GasState(300, 2, 1.0, 0.5, seed=6)
    x, rs = s.x.copy(), s.stream.copy()
    accepted, bound = plain_rejection_rate(s, 2000)
    assert 0 < accepted <= 2000 and bound > 0
    np.testing.assert_array_equal(s.x, x)
    np.testing.assert_array_equal(s.stream, rs)
