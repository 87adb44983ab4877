"""Chapter 1 datasets: small illustrations of the introduction's concepts (thesis Sect. 1.1).

``ch1_dispersion``: the dispersion relation of the ordered chain (unit masses and springs, fixed
walls, N = 64), the example behind the definitions of phase velocity ``v = omega / k`` and group
velocity ``v_g = d omega / dk`` in Sect. 1.1. The eigenfrequencies computed numerically by
:func:`granwave_core.chain.eigenmodes` are stored beside the closed form
(:func:`granwave_core.chain.ordered_chain_modes`) and ``2 sin(k_j / 2)`` with
``k_j = j pi / (N + 1)``; the disordered counterpart is the Chapter 2 dataset ``ch2_spectral``.

The coherent-front / coda illustration of Sect. 1.4 reads the Chapter 2 and Chapter 5 datasets
(``ch2_traces``, ``ch2_traces_10000``, ``ch5_fronts``) and needs no dataset of its own.

Units are Chapter 2's scaled ones (Sect. 2.2.1, Eqs 2.38-2.39): time in t0 = sqrt(M1 / kappa0)
(Eq 2.5 with beta = 0), so frequencies in 1/t0; wavenumbers in 1/d0 with d0 the particle
spacing (k d0 is the phase advance per particle), so velocities in d0/t0 (particles per t0).
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from granwave_core.chain import eigenmodes, ordered_chain_modes
from granwave_core.datasets import DatasetSpec, Param

MODEL_VERSION = "ch1-1"
N_ORDERED = 64


def _omega_numeric(n: int) -> np.ndarray:
    """Eigenfrequencies of the ordered chain from the tridiagonal eigensolver (Eqs 2.20-2.21)."""
    return eigenmodes(np.ones(n), "unit")[0]


def dispersion_block(realizations, *, n):
    """One deterministic chain: its numerically computed spectrum (also the fingerprint)."""
    return {"fp_omega": np.stack([_omega_numeric(n) for _ in realizations])}


def dispersion_reduce(p, res):
    """Eigenfrequencies of the ordered chain against ``k_j = j pi / (N + 1)`` (Sect. 1.1).

    Also the phase velocity ``omega_j / k_j`` and the group velocity by central differences of
    the numerical eigenfrequencies (one-sided at the ends), with their closed forms
    ``2 sin(k/2) / k`` and ``cos(k/2)``.
    """
    n = int(p["n"])
    j = np.arange(1, n + 1)
    k = j * np.pi / (n + 1)
    omega = res["fp_omega"][0]
    omega_closed = ordered_chain_modes(n)[0]
    theory = 2.0 * np.sin(k / 2.0)
    dev = np.abs(omega - theory)
    vg = np.gradient(omega, k, edge_order=2)
    return xr.Dataset(
        {
            "omega": ("k", omega),
            "omega_closed": ("k", omega_closed),
            "omega_theory": ("k", theory),
            "deviation": ("k", dev),
            "v_phase": ("k", omega / k),
            "v_group": ("k", vg),
            "v_group_theory": ("k", np.cos(k / 2.0)),
            "fp_omega": (("realization", "k"), omega[None]),
        },
        coords=dict(k=k, mode=("k", j), realization=[0]),
        attrs={"realizations": 1, "n": n, "max_deviation": float(dev.max()),
               "max_deviation_closed": float(np.abs(omega - omega_closed).max()),
               "description": "Ordered-chain dispersion relation (unit masses and springs)"},
    )


_DISPERSION_VARIABLES = {
    "k": dict(long_name="wavenumber of mode j, k_j = j pi / (N + 1)", units="1/d0", symbol="k",
              reference="Sect 1.1; Eq 2.39"),
    "mode": dict(long_name="mode number j (1 = lowest frequency)", units="1", symbol="j",
                 reference="Sect 2.2.4; Eq 2.36"),
    "realization": dict(long_name="realization number (one deterministic chain)", units="1",
                        symbol="", reference="Sect 1.1"),
    "omega": dict(long_name="eigenfrequency of the ordered chain, computed numerically (the "
                            "tridiagonal eigenproblem of unit masses and springs)",
                  units="1/t0", symbol="\\omega_j", reference="Eqs 2.20-2.21, 2.36; Sect 1.1"),
    "omega_closed": dict(long_name="eigenfrequency of the ordered chain in closed form, "
                                   "2 sin(j pi / (2 (N + 1)))",
                         units="1/t0", symbol="\\omega_j",
                         reference="Eq 2.36 (eigenvalues corrected, Sect 2.2.7 erratum)"),
    "omega_theory": dict(long_name="dispersion relation of the ordered chain, 2 sin(k/2)",
                         units="1/t0", symbol="\\omega(k)", reference="Eq 2.40"),
    "deviation": dict(long_name="absolute difference between the numerical eigenfrequency and "
                                "2 sin(k/2)", units="1/t0", symbol="",
                      reference="Eq 2.40"),
    "v_phase": dict(long_name="phase velocity omega / k of the numerical eigenfrequencies",
                    units="d0/t0", symbol="v", reference="Sect 1.1"),
    "v_group": dict(long_name="group velocity d omega / dk of the numerical eigenfrequencies "
                              "(second-order finite differences, one-sided at the ends)",
                    units="d0/t0", symbol="v_g", reference="Sect 1.1; Eq 2.44"),
    "v_group_theory": dict(long_name="group velocity of the ordered chain in closed form, "
                                     "cos(k/2)", units="d0/t0", symbol="v_g",
                           reference="Eq 2.45 with Omega_pi = 2"),
    "fp_omega": dict(long_name="verification fingerprint: the numerically computed "
                               "eigenfrequencies of the chain", units="1/t0",
                     symbol="\\omega_j", reference="Eqs 2.20-2.21"),
}

_DISPERSION_PARAMETERS = {
    # >= 3: second-order one-sided differences at the ends; 4096: eigenvectors of 134 MB, 5 s
    "n": Param("chain length N: moving particles between the fixed walls (Sect 1.1; "
               "Chapter 2 uses N = 256)", "int", lo=3, hi=4096),
}


SPECS = [
    DatasetSpec(
        name="ch1_dispersion", chapter=1, model_version=MODEL_VERSION,
        description="Ordered-chain eigenfrequencies vs 2 sin(k/2), N = 64 (Sect. 1.1)",
        profiles={"quick": {"seed": 0, "n": N_ORDERED}, "thesis": {"seed": 0, "n": N_ORDERED}},
        block=dispersion_block, arguments=lambda p: {"n": int(p["n"])}, count=1, block_size=1,
        reduce=dispersion_reduce, fingerprint=("fp_omega",), figures=("Sect 1.1",),
        variables=_DISPERSION_VARIABLES, parameters=_DISPERSION_PARAMETERS,
    ),
]
