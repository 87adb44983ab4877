"""Uncertainties shared by every chapter: delete-one-block jackknife, paired differences and
the combination of independent errors.

Every ensemble in this project is reduced over *fixed* blocks of realizations, so a quantity
``f`` computed from the ensemble mean has delete-one-block replicates ``f_b`` (``f`` computed
with block ``b`` left out). Their spread gives the standard error of ``f`` whatever ``f`` is
(a pick, a fit exponent, a ratio). When two quantities are computed on the *same*
realizations (common random numbers: every xi of a chapter uses the same underlying
variates), their difference is judged with the replicates of the difference itself
(:func:`paired_se`), which removes the shared sampling noise; combining the two separate SEs
(:func:`combined_se`) is right only for independent samples.
"""

from __future__ import annotations

import numpy as np

__all__ = ["jackknife_blocks", "jackknife_se", "paired_se", "combined_se"]


def jackknife_blocks(block_sums: np.ndarray, block_counts: np.ndarray) -> np.ndarray:
    """Delete-one-block means ``(S - S_b) / (R - R_b)`` for every block ``b`` (axis 0): the
    jackknife replicates (Efron & Tibshirani 1993, *An Introduction to the Bootstrap*, Sect.
    11.2) with blocks of realizations in place of single observations.

    Parameters
    ----------
    block_sums : array (B, ...)
        Per-block sums of a per-realization quantity.
    block_counts : array (B,)
        Realizations in each block.
    """
    block_sums = np.asarray(block_sums)
    block_counts = np.asarray(block_counts)
    if block_counts.shape != (block_sums.shape[0],):
        raise ValueError(f"block_counts must have shape ({block_sums.shape[0]},), "
                         f"got {block_counts.shape}")
    total = block_sums.sum(axis=0)
    rtot = block_counts.sum()
    shape = (-1,) + (1,) * (block_sums.ndim - 1)
    return (total[None] - block_sums) / (rtot - block_counts).reshape(shape)


def jackknife_se(replicates: np.ndarray, axis: int = 0) -> np.ndarray:
    """Jackknife standard error ``sqrt((B-1)/B * sum_b (f_b - mean f)^2)`` from B delete-one
    replicates along ``axis`` (Efron & Tibshirani 1993, Sect. 11.2)."""
    replicates = np.asarray(replicates, dtype=float)
    b = replicates.shape[axis]
    mean = np.mean(replicates, axis=axis, keepdims=True)
    return np.sqrt((b - 1) / b * np.sum((replicates - mean) ** 2, axis=axis))


def paired_se(replicates_a: np.ndarray, replicates_b: np.ndarray, axis: int = 0) -> np.ndarray:
    """Jackknife SE of ``a - b`` for two quantities computed on the same realizations, from
    the replicates of the difference (not from the two SEs): :func:`jackknife_se` (Efron &
    Tibshirani 1993, Sect. 11.2) of the difference."""
    return jackknife_se(np.asarray(replicates_a, float) - np.asarray(replicates_b, float), axis)


def combined_se(*ses) -> np.ndarray:
    """``sqrt(sum se_i^2)``: the SE of a sum or difference of *independent* estimates."""
    return np.sqrt(np.sum([np.asarray(s, dtype=float) ** 2 for s in ses], axis=0))

