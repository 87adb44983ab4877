"""Numba configuration in one place (design convention 1).

Every kernel imports ``njit`` and ``prange`` from here so that caching and math flags are set
once. ``fastmath`` stays off: results must be bit-reproducible across runs and worker counts.
"""

from functools import partial

import numba

njit = partial(numba.njit, cache=True, fastmath=False, nogil=True)
parallel_njit = partial(numba.njit, cache=True, fastmath=False, nogil=True, parallel=True)
prange = numba.prange

__all__ = ["njit", "parallel_njit", "prange"]
