"""The point backup with Gaussian-mixture alpha-functions (Porta et al. 2006, section 4.3).

Following alpha_j after action a and observation o is worth, from state s,

    alpha_j^{a,o}(s) = integral p(s' | s, a) p(o | s') alpha_j(s') ds'
                     = sum_{k,l} w_k u_ol N(m_k; m_ol, v_k + v_ol) N(s; c_kl - shift_a, C_kl + variance_a),

C_kl = (1/v_k + 1/v_ol)^-1, c_kl = C_kl (m_k / v_k + m_ol / v_ol): the product of the alpha
and the observation mixture, moved back through the transition. These projections
depend on the alpha set only, so they are built once per Perseus stage
(:func:`project`). At a belief b (:func:`point_backup`):

    g_a = r_a + gamma sum_o alpha_{j*}^{a,o},  j* = argmax_j <b, alpha_j^{a,o}>,

and the new alpha is the g_a with the largest <b, g_a>, compressed to K components.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import gaussian
from ..ties import first_best
from .mixtures import COMPRESSIONS, Mixture, compress, concatenate, inner, inner_table, product
from .model import Corridor


@dataclass(frozen=True)
class AlphaSet:
    """A value function: alpha-functions as one Mixture of shape (J, K) and each one's action."""

    alphas: Mixture
    actions: np.ndarray

    def __len__(self) -> int:
        return len(self.actions)

    def values(self, beliefs: Mixture) -> np.ndarray:
        """V(b) = max_j <b, alpha_j> for each belief of a set (N, Kb)."""
        return inner_table(beliefs, self.alphas).max(axis=1)

    def best(self, b: Mixture) -> int:
        """The index of the alpha-function best at one belief (its action is the policy's)."""
        return int(first_best(inner(b[None], self.alphas)))


#: Components of b_a(s') p(o | s') lighter than this share of the heaviest of the same
#: observation are left out of <b, alpha_j^{a,o}>. Per observation, not overall: when
#: Pr(o | a, b) is tiny, its tails still rank the alphas for o, and which one is chosen
#: shapes the new alpha away from b (dropping them all makes every alpha tie at 0).
NEGLIGIBLE = 1e-12


@dataclass(frozen=True)
class Projections:
    """alpha_j^{a,o} for every action a and alpha j: a Mixture of shape (A, J, K * L)
    whose components are labelled by their observation o (``labels``, length K * L),
    and the alpha set they project."""

    mixtures: Mixture
    labels: np.ndarray
    alphas: Mixture

    def values(self, model: Corridor, b: Mixture) -> np.ndarray:
        """<b, alpha_j^{a,o}> for every a, j, o: shape (A, J, O). Computed from the other
        side, as <b_a p(o | .), alpha_j> with b_a the (unclamped) prediction through the
        transition: the same integral, but the product b_a p(o | .) has only
        Kb x L components, of which a localised belief makes most negligible."""
        labels = model.observation_labels
        out = np.zeros((len(model.actions), len(self.alphas.weights), len(model.observations)))
        alpha_means, alpha_variances = self.alphas.means, self.alphas.variances
        alpha_weights = self.alphas.weights / gaussian.SQRT_2PI  # the normal density's constant, out of the sum
        for a, (shift, variance) in enumerate(zip(model.shifts, model.transition_variances)):
            seen = product(model.observation_mixture, b.shifted(shift, variance))  # observations vary slowest
            strength, owner = np.abs(seen.weights), np.repeat(labels, b.components)
            heaviest = np.zeros(len(model.observations))
            np.maximum.at(heaviest, owner, strength)
            keep = strength > NEGLIGIBLE * heaviest[owner]
            w, m, v = seen.weights[keep], seen.means[keep], seen.variances[keep]
            # N(m; mean, v + V) for each kept component and alpha component (mean, V), in place in
            # two arrays (the solver's largest): exp(-(m - mean)^2 / 2 (v + V)) / sqrt(v + V)
            spread = v[:, None, None] + alpha_variances
            overlap = m[:, None, None] - alpha_means
            overlap *= overlap
            overlap /= spread
            overlap *= -0.5
            np.exp(overlap, out=overlap)
            overlap /= np.sqrt(spread, out=spread)
            per_component = w[:, None] * np.einsum("njk,jk->nj", overlap, alpha_weights)  # (kept, J)
            np.add.at(out[a].T, owner[keep], per_component)
        return out


def project(model: Corridor, alphas: Mixture) -> Projections:
    """The projections alpha_j^{a,o} of an alpha set (J, K) through every action and observation."""
    obs = model.observation_mixture
    a_sd = np.sqrt(alphas.variances[..., None])
    scale, mean, sd = gaussian.product(alphas.means[..., None], a_sd, obs.means, np.sqrt(obs.variances))
    weights = (alphas.weights[..., None] * obs.weights * scale).reshape(len(alphas.weights), -1)
    mean, var = mean.reshape(weights.shape), np.square(sd).reshape(weights.shape)
    shifts, variances = model.shifts[:, None, None], model.transition_variances[:, None, None]
    mixtures = Mixture(np.broadcast_to(weights, (len(model.actions), *weights.shape)), mean[None] - shifts,
                       var[None] + variances)
    return Projections(mixtures, np.tile(model.observation_labels, alphas.components), alphas)


def point_backup(model: Corridor, projections: Projections, b: Mixture, components: int,
                 compression: str = "goldberger-roweis", exact: bool = False) -> tuple[Mixture, int]:
    """The backed-up alpha-function at belief ``b`` (compressed to ``components`` by
    ``compression``, :func:`~apbi_lite.corridor.mixtures.compress`; ``exact``: not
    compressed) and its action."""
    values = projections.values(model, b)  # (A, J, O)
    best = first_best(values, axis=1)  # (A, O)
    rewards = np.array([float(inner(b, r)) for r in model.rewards])
    q = rewards + model.gamma * np.take_along_axis(values, best[:, None, :], axis=1)[:, 0, :].sum(axis=1)
    a = int(first_best(q))
    m = projections.mixtures
    parts = [model.rewards[a]]
    for o in range(len(model.observations)):
        chosen = projections.labels == o
        j = best[a, o]
        parts.append(Mixture(model.gamma * m.weights[a, j, chosen], m.means[a, j, chosen], m.variances[a, j, chosen]))
    alpha = concatenate(parts)
    return (alpha if exact else compress(alpha, components, method=compression)), a


def compression_losses(model: Corridor, value_function: AlphaSet, beliefs: Mixture,
                       components: int) -> dict[str, np.ndarray]:
    """The signed value each compression loses per backup at the backup's own belief:
    <b, alpha_exact> - <b, alpha_compressed> for every belief b of a set (N, Kb), backing
    up ``value_function`` there (positive: the compressed alpha is worth less at b)."""
    projections = project(model, value_function.alphas)
    losses: dict[str, list[float]] = {method: [] for method in COMPRESSIONS}
    for n in range(len(beliefs.weights)):
        b = beliefs[n]
        exact, _ = point_backup(model, projections, b, components, exact=True)
        worth = float(inner(b, exact))
        for method in COMPRESSIONS:
            losses[method].append(worth - float(inner(b, compress(exact, components, method=method))))
    return {method: np.array(v) for method, v in losses.items()}
