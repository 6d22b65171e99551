"""One-dimensional Gaussian mixtures with signed weights: the beliefs, alpha-functions,
observation and reward models of Porta et al.'s continuous PBVI (JMLR 7, 2006).

A mixture is f(s) = sum_k w_k N(s; m_k, v_k). Its arrays may carry leading batch axes
(a set of J alpha-functions padded to K components is one Mixture of shape (J, K); a
padding component has weight 0). Everything the method needs is closed form:

* the inner product <f, g> = sum_ik w_i u_k N(m_i; m_k, v_i + v_k) (the integral of the
  product of two Gaussians);
* the product of two mixtures, pairwise: N(s; m1, v1) N(s; m2, v2) = N(m1; m2, v1 + v2)
  N(s; c, C) with C = (1/v1 + 1/v2)^-1, c = C (m1/v1 + m2/v2);
* the convolution with a Gaussian transition N(s'; s + d, S): means + d, variances + S.

Components multiply at every backup and belief update, so :func:`compress` reduces a
mixture to K components by Goldberger and Roweis' clustering (NIPS 2004): each component
joins the cluster whose Gaussian is nearest in KL divergence, each cluster's Gaussian is
refitted by moment matching with the components' weights taken in absolute value, and
the cluster's weight is the sum of its components' signed weights. The clusters are
seeded spread out over the mixture (k-means++ style, made deterministic).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import gaussian
from ..ties import first_best

#: Goldberger-Roweis iterations at most; it stops earlier once no component changes cluster.
COMPRESS_ITERATIONS = 30


@dataclass(frozen=True)
class Mixture:
    """sum_k weights[..., k] N(s; means[..., k], variances[..., k]); the last axis holds
    the components, leading axes (if any) index mixtures of a set."""

    weights: np.ndarray
    means: np.ndarray
    variances: np.ndarray

    def __post_init__(self) -> None:
        arrays = [np.asarray(getattr(self, n), dtype=float) for n in ("weights", "means", "variances")]
        if len({a.shape for a in arrays}) > 1:
            arrays = list(np.broadcast_arrays(*arrays))
        for name, array in zip(("weights", "means", "variances"), arrays):
            object.__setattr__(self, name, array)

    @property
    def components(self) -> int:
        """How many components each mixture holds (padding included)."""
        return int(self.weights.shape[-1])

    def __getitem__(self, index) -> Mixture:
        """The mixture(s) at ``index`` of the leading axes."""
        return Mixture(self.weights[index], self.means[index], self.variances[index])

    def scaled(self, factor: float | np.ndarray) -> Mixture:
        """factor * f (``factor`` broadcasts over the leading axes)."""
        return Mixture(self.weights * np.asarray(factor)[..., None], self.means, self.variances)

    def shifted(self, shift: float, variance: float) -> Mixture:
        """The convolution with N(0 + shift, variance): where s + shift + noise lands."""
        return Mixture(self.weights, self.means + shift, self.variances + variance)

    def total(self) -> np.ndarray:
        """The integral of f over the real line: the sum of the weights."""
        return self.weights.sum(axis=-1)


def mixture(weights, means, variances) -> Mixture:
    """A Mixture from three lists or arrays (variances broadcast, e.g. one for all)."""
    return Mixture(np.asarray(weights, dtype=float), np.asarray(means, dtype=float),
                   np.asarray(variances, dtype=float))


def concatenate(parts: list[Mixture]) -> Mixture:
    """The sum of one-dimensional mixtures as one mixture (components side by side)."""
    return Mixture(*(np.concatenate([getattr(p, n) for p in parts]) for n in ("weights", "means", "variances")))


def padded(parts: list[Mixture], components: int | None = None) -> Mixture:
    """One-dimensional mixtures stacked into a set of shape (len(parts), components),
    padded with weight-0 components (mean 0, variance 1)."""
    width = components or max(p.components for p in parts)
    w, m, v = np.zeros((len(parts), width)), np.zeros((len(parts), width)), np.ones((len(parts), width))
    for i, p in enumerate(parts):
        n = p.components
        w[i, :n], m[i, :n], v[i, :n] = p.weights, p.means, p.variances
    return Mixture(w, m, v)


def density(f: Mixture, s) -> np.ndarray:
    """f at the points ``s``: shape f's leading axes + s's shape."""
    s = np.asarray(s, dtype=float)
    axes = (slice(None),) * (f.weights.ndim - 1) + (None,) * s.ndim + (slice(None),)
    w, m, v = f.weights[axes], f.means[axes], f.variances[axes]
    return np.sum(w * gaussian.pdf(s[..., None], m, np.sqrt(v)), axis=-1)


def inner(f: Mixture, g: Mixture) -> np.ndarray:
    """<f, g> = integral f(s) g(s) ds in closed form, broadcasting the leading axes."""
    overlap = gaussian.pdf(f.means[..., :, None], g.means[..., None, :],
                           np.sqrt(f.variances[..., :, None] + g.variances[..., None, :]))
    return np.einsum("...i,...k,...ik->...", f.weights, g.weights, overlap)


def inner_table(beliefs: Mixture, alphas: Mixture) -> np.ndarray:
    """<b_n, alpha_j> for every belief n of a set (N, Kb) and alpha j of a set (J, K): (N, J)."""
    return inner(beliefs[:, None], alphas[None, :])


def quadrature_inner(f: Mixture, g: Mixture, grid: np.ndarray) -> np.ndarray:
    """<f, g> by the trapezoid rule on ``grid``: the closed form's independent check,
    broadcasting the leading axes. Each side's density is taken on the grid once and the
    pairs are dot products with the rule's weights (half the spacing on either side of
    a point), not products of whole curves."""
    grid = np.asarray(grid, dtype=float)
    spacing = np.diff(grid)
    weights = np.concatenate([spacing[:1], spacing[1:] + spacing[:-1], spacing[-1:]]) / 2
    weighted = _density_in_blocks(f, grid) * weights
    return np.matmul(weighted[..., None, :], _density_in_blocks(g, grid)[..., :, None])[..., 0, 0]


#: Elements of (mixtures, points, components) taken at a time by :func:`_density_in_blocks`.
BLOCK_ELEMENTS = 2 ** 20


def _density_in_blocks(f: Mixture, s: np.ndarray) -> np.ndarray:
    """:func:`density` on a grid ``s`` (one-dimensional), a few of f's mixtures at a time:
    the same numbers, without arrays of tens of MB each step of the way (a fine
    quadrature grid against a set of alphas made them, and their first use cost more
    than the arithmetic)."""
    lead = f.weights.shape[:-1]
    rows = f.weights.reshape(-1, f.components), f.means.reshape(-1, f.components), f.variances.reshape(-1, f.components)
    step = max(1, BLOCK_ELEMENTS // (len(s) * f.components))
    blocks = [density(Mixture(*(r[i:i + step] for r in rows)), s) for i in range(0, len(rows[0]), step)]
    return np.concatenate(blocks).reshape(*lead, len(s))


def product(f: Mixture, g: Mixture) -> Mixture:
    """f(s) g(s) as a mixture of f.components * g.components components (one-dimensional
    f and g; the components of f vary slowest)."""
    scale, mean, sd = gaussian.product(f.means[:, None], np.sqrt(f.variances[:, None]),
                                       g.means[None, :], np.sqrt(g.variances[None, :]))
    weights = f.weights[:, None] * g.weights[None, :] * scale
    return Mixture(weights.ravel(), mean.ravel(), np.square(sd).ravel())


def _moments(weights: np.ndarray, f: Mixture, labels: np.ndarray, k: int) -> tuple[np.ndarray, np.ndarray]:
    """Moment-matched mean and variance of each of ``k`` clusters, components weighted
    by ``weights`` (non-negative); an empty cluster gets NaN."""
    mass = np.bincount(labels, weights, k)
    with np.errstate(invalid="ignore", divide="ignore"):
        mean = np.bincount(labels, weights * f.means, k) / mass
        second = np.bincount(labels, weights * (f.variances + f.means ** 2), k) / mass
    return mean, second - mean ** 2


def _divergences(f: Mixture, log_variances: np.ndarray, means: np.ndarray, variances: np.ndarray) -> np.ndarray:
    """KL(N(m_i, v_i) || N(m_c, v_c)) = (log(v_c / v_i) + (v_i + (m_i - m_c)^2) / v_c - 1) / 2
    for every component i of f (one-dimensional) and cluster c of ``means``, ``variances``:
    shape (f.components, clusters). ``log_variances`` is log v_i, taken once per
    :func:`compress`, whose loops call this; each step is done in place."""
    out = f.means[:, None] - means
    out *= out
    out += f.variances[:, None]
    out /= variances
    out += np.log(variances) - 1.0 - log_variances[:, None]
    out *= 0.5
    return out


def _spread(f: Mixture, strength: np.ndarray, k: int, log_variances: np.ndarray) -> np.ndarray:
    """``k`` starting components, spread out: the heaviest, then each time the one whose
    |weight| times KL divergence to the nearest chosen one is largest (a deterministic
    k-means++ seeding: seeded with the k heaviest alone, the clusters crowd where the
    weights are large and leave whole regions of f to one broad cluster)."""
    chosen = [int(first_best(strength))]
    nearest = _divergences(f, log_variances, f.means[chosen], f.variances[chosen])[:, 0]
    for _ in range(k - 1):
        i = int(first_best(strength * nearest))
        chosen.append(i)
        np.minimum(nearest, _divergences(f, log_variances, f.means[[i]], f.variances[[i]])[:, 0], out=nearest)
    return np.array(chosen)


def gram(f: Mixture, g: Mixture) -> np.ndarray:
    """<N_i, N_k> for every component i of f and k of g (one-dimensional): N(m_i; m_k, v_i + v_k)."""
    return gaussian.pdf(f.means[:, None], g.means[None, :], np.sqrt(f.variances[:, None] + g.variances[None, :]))


def least_squares_weights(f: Mixture, means: np.ndarray, variances: np.ndarray) -> np.ndarray:
    """The weights w of sum_c w_c N(m_c, v_c) nearest f in L2: the projection of f onto
    those Gaussians, G w = h with the Gram matrix G_cd = <N_c, N_d> and h_c = <N_c, f>,
    both in closed form (least squares with numpy's cutoff where G is near singular)."""
    basis = Mixture(np.ones_like(means), means, variances)
    return np.linalg.lstsq(gram(basis, basis), gram(basis, f) @ f.weights, rcond=None)[0]


#: The ways :func:`compress` weights its clusters.
COMPRESSIONS = ("goldberger-roweis", "least-squares")


def compress(f: Mixture, k: int, iterations: int = COMPRESS_ITERATIONS,
             method: str = "goldberger-roweis") -> Mixture:
    """f reduced to at most ``k`` components (Goldberger and Roweis 2004, with signed
    weights): start from ``k`` components spread over f (:func:`_spread`), then alternate
    assigning every component to the cluster Gaussian nearest in KL divergence and
    refitting each cluster by moment matching with |weights|. With ``method``
    "goldberger-roweis" a cluster's weight is the sum of its components' signed weights,
    so the total integral of f is kept exactly; with "least-squares" the weights are the
    L2 projection of f onto the clusters' Gaussians (:func:`least_squares_weights`), which
    keeps <b, f> at every belief b nearer (the value, not the integral).
    A mixture of at most ``k`` components (after dropping zero weights) is returned as is."""
    keep = f.weights != 0
    f = Mixture(f.weights[keep], f.means[keep], f.variances[keep])
    if f.components <= k:
        return f
    strength, log_variances = np.abs(f.weights), np.log(f.variances)
    centre = _spread(f, strength, k, log_variances)
    mean, var = f.means[centre], f.variances[centre]
    labels = np.full(f.components, -1)
    for _ in range(iterations):
        distances = _divergences(f, log_variances, mean, var)
        new = first_best(np.negative(distances, out=distances), axis=1)
        if np.array_equal(new, labels):
            break
        labels = new
        mean, var = _moments(strength, f, labels, k)
        used = np.bincount(labels, minlength=k) > 0
        mean, var = mean[used], np.maximum(var[used], np.finfo(float).tiny)
        labels = np.cumsum(used)[labels] - 1
    if method == "least-squares":
        return Mixture(least_squares_weights(f, mean, var), mean, var)
    return Mixture(np.bincount(labels, f.weights, len(mean)), mean, var)
