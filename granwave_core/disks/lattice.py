"""Lattice model of the TR and RT dispersion relations, thesis Eqs 4.4-4.7 (Sect. 4.4).

    omega_t(k) = c_t sqrt(f - sqrt(g)) / t0,  omega_r(k) = c_r sqrt(f + sqrt(g)) / t0,  (4.4, 4.5)
    f(k, rho) = 2 sin^2(kl) + 9 rho cos^2(kl) + 11 rho,                                 (4.6)
    g(k, rho) = 4 sin^4(kl) + rho (G rho - 4) cos^2(kl) - rho (121 rho / 4 + 21) sin^2(2kl)
                + rho (rho + 4),                                                        (4.7)

with k and l in units of d0 and omega in units of 1/t0. The thesis prints ``G = 300``. That value
contradicts three statements of the same section and one physical requirement:

* at k = 0 the printed g is 301 rho^2, so omega_t(0) = c_t sqrt((20 - sqrt 301) rho) != 0: the
  transverse branch would not be acoustic;
* the text's band edge omega_r(0) = c_r sqrt(40 rho) needs g(0) = f(0)^2 = 400 rho^2, i.e.
  ``G = 399``; with ``G = 300``, omega_r(0) = c_r sqrt((20 + sqrt 301) rho) = c_r sqrt(37.35 rho);
* the other two stated edges, omega_r(k_max) = 2 c_r sqrt(3 rho + 1) and omega_t(k_max) =
  c_t sqrt(10 rho) at k_max l = pi/2, and the crossing of omega_r(0) and omega_r(k_max) at
  rho = 1/7 hold for either G (cos(kl) = 0 there).

``G = 399`` is also what the 2x2 structure behind Eqs 4.4-4.5 gives: f and g are the trace and the
squared eigenvalue gap ``(a - c)^2 + 4 b^2`` of ``[[a, b], [b, c]]`` with a = (2 + 6 rho) sin^2(kl)
(transverse, vanishing at k = 0), c = 5 rho (1 + 3 cos^2(kl)) (rotational) and b^2 = 20 rho^2
sin^2(2kl); expanding reproduces every other printed coefficient (the 4 sin^4, the -4 rho cos^2, the
-rho (121 rho/4 + 21) sin^2(2kl) and the rho (rho + 4)) and gives 399 for the one misprinted. We use
``G = 399`` (erratum in the book); ``form="printed"`` evaluates the printed equation.
"""

from __future__ import annotations

import numpy as np

from granwave_core._validate import choice, finite_array, finite_scalar

__all__ = ["lattice_f", "lattice_g", "lattice_dispersion", "band_edges", "G_COEFFICIENT",
           "K_MAX_L"]

#: The cos^2(kl) coefficient of Eq 4.7: printed, and the value the band edges of Sect. 4.4 imply.
G_COEFFICIENT = {"printed": 300.0, "corrected": 399.0}

#: Edge of the first Brillouin zone of the model, k_max l = pi/2 (Sect. 4.4).
K_MAX_L = np.pi / 2


def _rho(rho) -> float:
    return finite_scalar("rho", rho, lo=0.0)


def _kl(k, l):  # noqa: E741
    """``k l`` for finite wavenumbers k (any shape) and a lattice length l > 0."""
    return finite_array("k", k) * finite_scalar("l", l, lo=0.0, lo_open=True)


def lattice_f(k, rho, l, form="corrected"):  # noqa: E741 (the thesis symbol)
    """f(k, rho) of Eq 4.6 (``form`` is accepted for symmetry with :func:`lattice_g`)."""
    choice("form", form, G_COEFFICIENT)
    rho = _rho(rho)
    kl = _kl(k, l)
    return 2.0 * np.sin(kl) ** 2 + 9.0 * rho * np.cos(kl) ** 2 + 11.0 * rho


def lattice_g(k, rho, l, form="corrected"):  # noqa: E741
    """g(k, rho) of Eq 4.7 with the cos^2 coefficient ``G_COEFFICIENT[form]`` (module docstring)."""
    G = G_COEFFICIENT[choice("form", form, G_COEFFICIENT)]
    rho = _rho(rho)
    kl = _kl(k, l)
    return (4.0 * np.sin(kl) ** 4 + rho * (G * rho - 4.0) * np.cos(kl) ** 2
            - rho * (121.0 / 4.0 * rho + 21.0) * np.sin(2.0 * kl) ** 2 + rho * (rho + 4.0))


def lattice_dispersion(k, rho, *, c_t, c_r, l, form="corrected"):  # noqa: E741
    """TR and RT branches of the lattice model, Eqs 4.4-4.5: ``(omega_t, omega_r)`` in 1/t0.

    Parameters
    ----------
    k : array_like
        Finite wavenumber in 1/d0 (the model is periodic in k l with period pi; the book uses
        0 <= k l <= pi/2).
    rho : float
        Stiffness ratio k_t / k_n >= 0.
    c_t, c_r : float
        Disorder prefactors (thesis: c_r ~ 0.73).
    l : float
        Lattice length in d0 (thesis: l ~ 0.446).
    form : {"corrected", "printed"}
        Eq 4.7 with G = 399 (default) or as printed (G = 300).

    A tiny negative ``f - sqrt(g)`` from rounding at k = 0 is clipped to zero; a genuinely
    negative one (the printed form never gives one, but a bad input might) gives NaN.
    """
    c_t = finite_scalar("c_t", c_t, lo=0.0)
    c_r = finite_scalar("c_r", c_r, lo=0.0)
    f = lattice_f(k, rho, l, form)
    g = lattice_g(k, rho, l, form)
    sg = np.sqrt(np.maximum(g, 0.0))
    lower = f - sg
    scale = np.maximum(np.abs(f), 1.0)
    lower = np.where((lower < 0) & (lower > -1e-12 * scale), 0.0, lower)
    with np.errstate(invalid="ignore"):
        return c_t * np.sqrt(lower), c_r * np.sqrt(f + sg)


def band_edges(rho, *, c_t, c_r):
    """The closed-form band edges stated in Sect. 4.4 (Fig 4.7), for the corrected Eq 4.7.

    Returns a dict with ``omega_r0`` = c_r sqrt(40 rho), ``omega_r_kmax`` = 2 c_r sqrt(3 rho + 1),
    ``omega_t_kmax`` = c_t sqrt(10 rho) and ``rho_cross`` = 1/7 (where omega_r0 = omega_r_kmax).
    """
    rho = np.asarray(rho, dtype=float)
    if np.any(~np.isfinite(rho)) or np.any(rho < 0):
        raise ValueError(f"rho must be finite and >= 0, got {rho!r}")
    c_t = finite_scalar("c_t", c_t, lo=0.0)
    c_r = finite_scalar("c_r", c_r, lo=0.0)
    return {"omega_r0": c_r * np.sqrt(40.0 * rho),
            "omega_r_kmax": 2.0 * c_r * np.sqrt(3.0 * rho + 1.0),
            "omega_t_kmax": c_t * np.sqrt(10.0 * rho),
            "rho_cross": 1.0 / 7.0}
