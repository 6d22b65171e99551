"""The check for notebook 01's exercise: the Bayes belief update (section 2.1)."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from ..primer.model import DiscretePOMDP, belief_update, tiger
from .checking import Feedback, first_mistake, run_check

BeliefUpdate = Callable[[DiscretePOMDP, np.ndarray, int, int], np.ndarray]


def _drifting_model() -> DiscretePOMDP:
    """Three states on a line, a noisy drift right and a noisy sensor: unlike Tiger, its
    T is neither the identity nor symmetric, so skipping or transposing it shows."""
    drift = np.array([[0.6, 0.4, 0.0],
                      [0.0, 0.7, 0.3],
                      [0.1, 0.0, 0.9]])
    sensor = np.array([[0.8, 0.2],
                       [0.5, 0.5],
                       [0.1, 0.9]])
    return DiscretePOMDP(states=("left", "middle", "right"), actions=("drift",),
                         observations=("low", "high"), T=drift[None], Z=sensor[None],
                         R=np.zeros((3, 1)), gamma=0.95)


#: Mistakes worth naming: what the answer would be, and what to say.
_MISTAKES: list[tuple[Callable[[DiscretePOMDP, np.ndarray, int, int], np.ndarray], str]] = [
    (lambda m, b, a, o: b @ m.T[a].T * m.Z[a, :, o],
     "it matches using T[a, s2, s] (the transpose): predict with sum_s T[a, s, s2] b(s), i.e. b @ T[a]"),
    (lambda m, b, a, o: b * m.Z[a, :, o],
     "it matches skipping the prediction through T: the state moves before it is observed"),
    (lambda m, b, a, o: b @ m.T[a],
     "it matches the prediction alone: weight it by the observation likelihood Z[a, :, o]"),
]


NOT_NORMALISED = "divide by Pr(o | b, a) so that it sums to 1"
SHAPES = ("the shapes do not fit: b is (states,) = {b}, model.T[a] is T[a, s, s'] = {t} and model.Z[a] is "
          "Z[a, s', o] = {z} (states x observations); the likelihood of hearing o in each next state s' is the "
          "column model.Z[a, :, o], shape (states,), not the row model.Z[a, o]")


def check_belief_update(answer: BeliefUpdate) -> Feedback:
    """Check ``answer(model, b, a, o)``, which should return b_o^a as an array, against
    :func:`apbi_lite.primer.model.belief_update` on Tiger and on a three-state model."""
    tiger_model, drifting = tiger(), _drifting_model()
    cases = [
        ("Tiger, b = (0.5, 0.5), listen, hear-left", tiger_model, np.array([0.5, 0.5]), 2, 0),
        ("Tiger, b = (0.85, 0.15), listen, hear-right", tiger_model, np.array([0.85, 0.15]), 2, 1),
        ("Tiger, b = (0.9, 0.1), open-left, hear-left", tiger_model, np.array([0.9, 0.1]), 0, 0),
        ("three states, b = (0.2, 0.5, 0.3), drift, high", drifting, np.array([0.2, 0.5, 0.3]), 0, 1),
    ]

    def compare() -> list[str]:
        for name, model, b, a, o in cases:
            expected = belief_update(model, b, a, o)
            try:
                got = np.asarray(answer(model, b.copy(), a, o), dtype=float)
            except (ValueError, IndexError) as exc:
                if "broadcast" not in str(exc) and "out of bounds" not in str(exc) and "mismatch" not in str(exc):
                    raise
                return [f"{name}: your code raised {type(exc).__name__} ({exc}): "
                        + SHAPES.format(b=b.shape, t=model.T[a].shape, z=model.Z[a].shape)]
            if got.shape != expected.shape:
                return [f"{name}: your belief has shape {got.shape}, expected {expected.shape}"]
            if np.allclose(got, expected, atol=1e-9):
                continue
            if abs(got.sum() - 1) > 1e-9 and np.allclose(got / got.sum(), expected, atol=1e-9):
                return [f"{name}: right direction, but it sums to {got.sum():.4g}: {NOT_NORMALISED}"]
            why = first_mistake(got, _MISTAKES, (model, b, a, o),
                                lambda got, wrong: np.allclose(got, wrong / wrong.sum(), atol=1e-9))
            if why:
                return [f"{name}: {why}"]
            return [f"{name}: expected {np.round(expected, 4)}, got {np.round(got, 4)}"]
        return []

    return run_check("belief update", compare,
                     "matches on Tiger (listening and the reset after opening) and on a drifting three-state model")


#: What the check recognises, as it says it (the teacher's guide lists them).
MISTAKES: dict[str, list[str]] = {"check_belief_update": [NOT_NORMALISED, *(m for _, m in _MISTAKES),
                                                         SHAPES.format(b="(3,)", t="(3, 3)", z="(3, 2)")]}
