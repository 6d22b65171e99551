"""Gaussian functions: the paper's belief, reward and observation functions (Definition 4).

Every function the model uses is a normal density built from a two-valued sensor input
{P_min, P_max} (Definition 3): the mean is the interval's midpoint, the standard
deviation follows a sigma rule (:mod:`apbi_lite.readings`). The closed forms here,
the product of two Gaussians and a Gaussian's mass over an interval, are what the exact
reference (:mod:`apbi_lite.exact`) is built from.
"""

from __future__ import annotations

import numpy as np
from scipy.special import ndtr

SQRT_2PI = float(np.sqrt(2.0 * np.pi))


def pdf(u, mean, sd):
    """Normal density N(u; mean, sd^2), broadcasting over arrays (Definition 4): the
    arithmetic of exp(-z^2 / 2) / (sd sqrt(2 pi)), z = (u - mean) / sd, in two arrays
    reused in place rather than one per step."""
    u, mean, sd = (np.asarray(a, dtype=float) for a in (u, mean, sd))
    z = np.subtract(u, mean, out=np.empty(np.broadcast_shapes(u.shape, mean.shape, sd.shape)))
    z /= sd
    out = np.multiply(-0.5, z, out=np.empty_like(z))
    out *= z
    np.exp(out, out=out)
    out /= sd * SQRT_2PI
    return out[()]  # a number for numbers, as the arithmetic would give


def from_interval(lo, hi, divisor: float):
    """Mean and standard deviation of the Gaussian for a sensor interval [lo, hi]:
    the midpoint, and the width divided by ``divisor`` (the sigma rule's)."""
    lo, hi = np.asarray(lo, dtype=float), np.asarray(hi, dtype=float)
    return (lo + hi) / 2.0, (hi - lo) / divisor


def product(m1, s1, m2, s2):
    """N(x; m1, s1^2) N(x; m2, s2^2) = scale * N(x; m, s^2); returns (scale, m, s).

    scale = N(m1; m2, s1^2 + s2^2), 1/s^2 = 1/s1^2 + 1/s2^2, m = s^2 (m1/s1^2 + m2/s2^2).
    """
    v1, v2 = np.square(s1), np.square(s2)
    scale = pdf(m1, m2, np.sqrt(v1 + v2))
    v = v1 * v2 / (v1 + v2)
    return scale, v * (m1 / v1 + m2 / v2), np.sqrt(v)


def mass(mean, sd, lo, hi):
    """The probability N(mean, sd^2) gives to [lo, hi]: the integral of ``pdf`` there."""
    return ndtr((hi - mean) / sd) - ndtr((lo - mean) / sd)


def fuse(means, sds, axis: int = 0):
    """The product of Gaussians N(mean_i, sd_i^2) along ``axis``, normalised: the Bayesian
    fusion of independent measurements. Returns (mean, sd): the precision-weighted mean
    sum_i mean_i / sd_i^2 / sum_i 1 / sd_i^2, and sd = (sum_i 1 / sd_i^2)^(-1/2)."""
    precision = 1.0 / np.square(np.asarray(sds, dtype=float))
    total = precision.sum(axis=axis)
    return (precision * np.asarray(means, dtype=float)).sum(axis=axis) / total, 1.0 / np.sqrt(total)
