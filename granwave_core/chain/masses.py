"""Random particle masses with matched first two moments (thesis Sect. 2.2.6, Eq 2.34, App. C).

Three distributions of the scaled mass b share mean 1 and variance xi^2 (App. C, Eqs C.4, C.9,
C.13-C.16):

* ``"normal"``  : b = 1 + xi z, z ~ N(0, 1). Masses must be positive, so every draw with b <= 0
  is redrawn (a new z) until positive: b follows N(1, xi^2) truncated to b > 0. App. C only says
  "for large disorder, there is a need for correction as b > 0"; the redraw rule reproduces the
  means of Table 2.2 (1.0022 at xi = 0.35, 1.0274 at xi = 0.5), the untruncated normal (mean 1)
  does not (tests/test_masses.py).
* ``"uniform"`` : b = 1 + sqrt(3) xi (2U - 1), U ~ U(0, 1), i.e. uniform on
  [1 - sqrt(3) xi, 1 + sqrt(3) xi] (Eq C.16); needs xi < 1/sqrt(3) for positive masses
  (Table 2.2 has no uniform row at xi = 0.8).
* ``"binary"``  : b = 1 + xi s, s = +-1 with probability 1/2 (Eq C.9); needs xi < 1.

Common random numbers: for a given generator state the same standard variates (z, U, s) are used
for every xi, so chains at different xi from one seed are the same realization, rescaled. The
thesis evidently did the same (Table 2.2: the binary M1 - 1 is exactly proportional to xi).

``scale=True`` divides each chain by its own sample mean ("scaled" masses of Tables 2.1 and 2.4,
mean exactly 1).
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from scipy import special

from granwave_core import _validate as V

DISTRIBUTIONS = ("normal", "uniform", "binary")
SQRT3 = math.sqrt(3.0)
#: Largest xi of normal masses: ``1 + xi z`` and the mean of a chain stay finite for every
#: variate z the generator can return (|z| < 40) and any chain that fits in memory.
XI_MAX_NORMAL = 1e100


def _generator(rng) -> np.random.Generator:
    if isinstance(rng, np.random.Generator):
        return rng
    if isinstance(rng, (int, np.integer)) and not isinstance(rng, bool):
        if int(rng) < 0:
            raise ValueError(f"rng as an int seed must be >= 0, got {int(rng)}")
        return np.random.default_rng(int(rng))
    raise ValueError(
        f"rng must be a numpy.random.Generator or an int seed (no global RNG), got {rng!r}"
    )


def _check_xi(xi, distribution):
    xi = V.finite_scalar("xi", xi, lo=0.0)
    V.choice("distribution", distribution, DISTRIBUTIONS)
    if distribution == "normal" and xi > XI_MAX_NORMAL:
        raise ValueError(f"normal masses need 0 <= xi <= {XI_MAX_NORMAL:g} for finite masses, "
                         f"got {xi!r}")
    if distribution == "uniform" and 1.0 - SQRT3 * xi <= 0.0:
        raise ValueError(
            "uniform masses need xi < 1/sqrt(3) = 0.5774 for positive masses, "
            f"got {xi!r}"
        )
    if distribution == "binary" and xi >= 1.0:
        raise ValueError(f"binary masses need xi < 1 for positive masses (1 - xi > 0), got {xi!r}")
    return xi


def sample_masses(n, xi, distribution="normal", rng=None, *, scale=False) -> np.ndarray:
    """Draw ``n`` positive scaled masses with mean 1 and standard deviation ``xi`` (App. C).

    Parameters
    ----------
    n : int
        Number of moving particles N.
    xi : float
        Disorder parameter (scaled standard deviation, Sect. 2.2.6), >= 0.
    distribution : {"normal", "uniform", "binary"}
        Mass distribution; see the module docstring. "normal" is truncated to b > 0 by redrawing.
    rng : numpy.random.Generator or int
        Random source (required; an int is used as a seed for ``numpy.random.default_rng``).
    scale : bool
        If True divide by the sample mean, so that the chain's mean mass is exactly 1
        ("scaled" masses of Tables 2.1, 2.4).

    Returns
    -------
    (n,) float64 array of positive masses b. With xi = 0 all ones (the generator is still
    advanced by the same amount, so later draws do not depend on xi).
    """
    n = V.positive_int("n", n)
    xi = _check_xi(xi, distribution)
    if rng is None:
        raise ValueError(
            "rng must be a numpy.random.Generator or an int seed (no global RNG), got None")
    g = _generator(rng)
    if distribution == "normal":
        z = g.standard_normal(n)
        b = 1.0 + xi * z
        bad = b <= 0.0
        while bad.any():  # redraw non-positive masses (truncation to b > 0)
            z[bad] = g.standard_normal(int(bad.sum()))
            b = 1.0 + xi * z
            bad = b <= 0.0
    elif distribution == "uniform":
        b = 1.0 + SQRT3 * xi * (2.0 * g.random(n) - 1.0)
    else:
        s = np.where(g.random(n) < 0.5, -1.0, 1.0)
        b = 1.0 + xi * s
    if scale:
        b = b / b.mean()
    return b


def _std_normal_tail_moments(a: float, n_max: int) -> np.ndarray:
    """E[Z^k], k = 0..n_max, for Z ~ N(0,1) truncated to Z > a (recursion
    E[Z^k] = (k-1) E[Z^(k-2)] + a^(k-1) phi(a) / Q(a))."""
    q = special.ndtr(-a)  # P(Z > a)
    h = math.exp(-0.5 * a * a) / math.sqrt(2.0 * math.pi) / q  # inverse Mills ratio
    m = np.empty(n_max + 1)
    m[0] = 1.0
    if n_max >= 1:
        m[1] = h
    for k in range(2, n_max + 1):
        m[k] = (k - 1) * m[k - 2] + a ** (k - 1) * h
    return m


def _normal_moments(xi: float, n_max: int, truncated: bool) -> np.ndarray:
    if xi == 0.0:
        return np.ones(n_max)
    if truncated:
        mz = _std_normal_tail_moments(-1.0 / xi, n_max)
    else:
        mz = np.array([0.0 if k % 2 else float(special.factorial2(k - 1, exact=True) if k else 1)
                       for k in range(n_max + 1)])
    # b = 1 + xi z  =>  E[b^n] = sum_k C(n, k) xi^k E[z^k]
    return np.array([sum(math.comb(n, k) * xi**k * mz[k] for k in range(n + 1))
                     for n in range(1, n_max + 1)])


def truncated_normal_moments(xi, n_max=5) -> np.ndarray:
    """Raw moments E[b^n], n = 1..n_max, of N(1, xi^2) truncated to b > 0 (closed form).

    This is the distribution produced by ``sample_masses(..., "normal")`` (redraw rule).
    """
    xi = V.finite_scalar("xi", xi, lo=0.0)
    n_max = V.positive_int("n_max", n_max)
    return _finite_moments(lambda: _normal_moments(xi, n_max, truncated=True), xi, n_max)


def distribution_moments(xi, distribution, n_max=5, truncated=True) -> np.ndarray:
    """Analytic raw moments E[b^n], n = 1..n_max (App. C, Eq C.1-C.2).

    Parameters
    ----------
    xi : float
        Disorder parameter.
    distribution : {"normal", "uniform", "binary"}
    n_max : int
        Highest moment.
    truncated : bool
        Only for "normal": True (default) gives the moments of the truncated normal that
        ``sample_masses`` draws, False those of the untruncated N(1, xi^2) (App. C's analysis).

    Returns
    -------
    (n_max,) array [E b, E b^2, ..., E b^n_max].
    """
    xi = _check_xi(xi, distribution)
    n_max = V.positive_int("n_max", n_max)
    return _finite_moments(lambda: _moments(xi, distribution, n_max, bool(truncated)), xi, n_max)


def _moments(xi, distribution, n_max, truncated):
    n = np.arange(1, n_max + 1, dtype=float)
    if distribution == "normal":
        return _normal_moments(xi, n_max, truncated=truncated)
    if distribution == "binary":
        return 0.5 * ((1.0 + xi) ** n + (1.0 - xi) ** n)
    a = SQRT3 * xi
    if a == 0.0:
        return np.ones(n_max)
    return ((1.0 + a) ** (n + 1) - (1.0 - a) ** (n + 1)) / (2.0 * a * (n + 1))


def _finite_moments(compute, xi, n_max):
    """``compute()``, refused (ValueError) where the moments overflow."""
    with np.errstate(over="ignore"):
        try:
            m = compute()
        except OverflowError:
            m = np.array([np.inf])
    if not np.all(np.isfinite(m)):
        raise ValueError(f"moments E[b^n], n = 1..{n_max}, overflow at xi = {xi!r}: expected "
                         "finite values; lower xi or n_max")
    return m


class SampleMoments(NamedTuple):
    """Raw sample moments and the sample standard deviation of masses (Table 2.2 columns)."""

    moments: np.ndarray  #: (..., n_max): (1/N) sum_i b_i^n, n = 1..n_max
    std: np.ndarray  #: (...,): population standard deviation Xi (ddof = 0)


def sample_moments(masses, n_max=5, axis=-1) -> SampleMoments:
    """Raw sample moments M_n = (1/N) sum_i b_i^n and standard deviation of each chain.

    Parameters
    ----------
    masses : array
        Masses; the chain runs along ``axis`` (e.g. shape (realizations, N)).
    n_max : int
        Highest moment.
    axis : int
        Axis over which the moments are taken.

    Returns
    -------
    SampleMoments(moments, std): ``moments`` has the reduced axis replaced by a trailing axis
    of length n_max; ``std`` is the population standard deviation (ddof = 0),
    Xi = sqrt(M_2 - M_1^2). Ensemble values as in Table 2.2 are means over realizations.
    """
    b = V.finite_array("masses", masses)
    n_max = V.positive_int("n_max", n_max)
    b = np.moveaxis(b, axis, -1)
    mom = np.stack([np.mean(b**n, axis=-1) for n in range(1, n_max + 1)], axis=-1)
    return SampleMoments(mom, np.std(b, axis=-1, ddof=0))


__all__ = [
    "DISTRIBUTIONS",
    "SampleMoments",
    "distribution_moments",
    "sample_masses",
    "sample_moments",
    "truncated_normal_moments",
]
