"""One simulated corridor shared by every policy, with fixed seeds.

The true state is continuous: it starts at a draw from the start belief, moves by
s' = s + shift_a + sqrt(variance_a) * noise, stopped at the walls (the bounds), and after
each move emits observation o with probability p(o | s') / sum_o' p(o' | s'). Acting
at s pays r_a(s); a run's return is sum_t gamma^t r_t. All randomness of a batch of runs
(start states, transition noise, the uniforms that pick observations) is drawn once
from one seed (:func:`draws`), so every policy meets the same starts and the same noise
(common random numbers), and a policy's returns are reproducible.

A policy is an agent that acts in every run of a batch at once, each run with its own
belief: ``reset(runs, steps)``, ``act() -> actions`` and ``observe(actions,
observations)``, one entry per run. The runs step together, so the simulator's own work
(rewards, moves, observations) is one array operation a step rather than one per run:
:class:`ContinuousAgent` (Gaussian-mixture belief, alpha-functions), :class:`DiscreteAgent`
(grid belief, alpha-vectors) and :class:`RandomAgent`.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

import numpy as np

from ..primer.model import DiscretePOMDP
from ..ties import first_best
from .backup import AlphaSet
from .belief import BELIEF_COMPONENTS, update
from .discretise import grid_beliefs
from .mixtures import Mixture, density, padded
from .model import Corridor

#: Steps per run (Porta et al.: 30).
STEPS = 30
#: Runs per evaluation (Porta et al.: 100).
RUNS = 100


class Agent(Protocol):
    """A policy over a batch of runs, a belief per run: start over, choose, and hear what happened."""

    def reset(self, runs: int, steps: int) -> None: ...
    def act(self) -> np.ndarray: ...
    def observe(self, actions: np.ndarray, observations: np.ndarray) -> None: ...


@dataclass(frozen=True)
class Draws:
    """The randomness of ``runs`` runs of ``steps`` steps."""

    start: np.ndarray
    noise: np.ndarray
    pick: np.ndarray


@dataclass(frozen=True)
class Episodes:
    """What happened in each run: states (runs, steps + 1), actions, observations and
    rewards (runs, steps), the discounted returns (runs,) and the discount gamma."""

    states: np.ndarray
    actions: np.ndarray
    observations: np.ndarray
    rewards: np.ndarray
    returns: np.ndarray
    gamma: float

    def mean_interval(self, steps: int | None = None) -> tuple[float, tuple[float, float]]:
        """The mean return and its 95% interval (:func:`mean_interval`), over the first
        ``steps`` steps of each run (None: all of them)."""
        return mean_interval(self.returns if steps is None else self.returns_within(steps))

    def returns_within(self, steps: int) -> np.ndarray:
        """Each run's discounted return over its first ``steps`` steps: the same run cut short."""
        return self.rewards[:, :steps] @ self.gamma ** np.arange(steps)


def mean_interval(x: np.ndarray) -> tuple[float, tuple[float, float]]:
    """The mean of ``x`` and its 95% interval (normal approximation, 1.96 standard errors)."""
    mean = float(np.mean(x))
    half = 1.96 * float(np.std(x, ddof=1)) / np.sqrt(len(x)) if len(x) > 1 else 0.0
    return mean, (mean - half, mean + half)


def draws(model: Corridor, runs: int = RUNS, steps: int = STEPS, seed: int = 0) -> Draws:
    """Start states (drawn from the start belief, clamped to the bounds), transition noise
    and observation uniforms for ``runs`` runs of ``steps`` steps, from ``seed``."""
    rng = np.random.default_rng(seed)
    component = rng.choice(model.start.components, size=runs, p=model.start.weights)
    start = model.start.means[component] + np.sqrt(model.start.variances[component]) * rng.standard_normal(runs)
    return Draws(np.clip(start, *model.bounds), rng.standard_normal((runs, steps)), rng.random((runs, steps)))


def observe(model: Corridor, s: np.ndarray, u: np.ndarray) -> np.ndarray:
    """The observation at each state of ``s`` picked by the uniform beside it in ``u``:
    the first o whose cumulative probability p(0 | s) + ... + p(o | s) exceeds u."""
    p = model.observation_likelihoods(s)  # (observations, states)
    cumulative = np.cumsum(p / p.sum(axis=0), axis=0)
    return np.minimum((cumulative <= u).sum(axis=0), len(p) - 1)


def rewards_at(model: Corridor, actions: np.ndarray, s: np.ndarray) -> np.ndarray:
    """r_a(s) for each pair of ``actions`` and states ``s``."""
    out = np.zeros(len(s))
    for a in np.unique(actions):
        taken = actions == a
        out[taken] = density(model.rewards[a], s[taken])
    return out


def run(model: Corridor, agent: Agent, randomness: Draws) -> Episodes:
    """Every run of ``randomness`` with ``agent`` choosing the actions, the runs side by side."""
    runs, steps = randomness.noise.shape
    states, rewards = np.zeros((runs, steps + 1)), np.zeros((runs, steps))
    actions, observations = np.zeros((runs, steps), dtype=int), np.zeros((runs, steps), dtype=int)
    agent.reset(runs, steps)
    s = states[:, 0] = randomness.start
    for t in range(steps):
        a = actions[:, t] = agent.act()
        rewards[:, t] = rewards_at(model, a, s)
        s = states[:, t + 1] = np.clip(s + model.shifts[a] + np.sqrt(model.transition_variances[a])
                                       * randomness.noise[:, t], *model.bounds)
        observations[:, t] = observe(model, s, randomness.pick[:, t])
        agent.observe(a, observations[:, t])
    returns = rewards @ model.gamma ** np.arange(steps)
    return Episodes(states, actions, observations, rewards, returns, model.gamma)


class ContinuousAgent:
    """Acts by the alpha-function best at its Gaussian-mixture belief, updated in closed form."""

    def __init__(self, model: Corridor, value_function: AlphaSet, components: int = BELIEF_COMPONENTS):
        self.model, self.value_function, self.components = model, value_function, components
        self.beliefs = [model.start]

    def reset(self, runs: int, steps: int) -> None:
        """Every run back to the start belief."""
        self.beliefs = [self.model.start] * runs

    def act(self) -> np.ndarray:
        """In each run, the action of the alpha-function best at its belief."""
        vf = self.value_function
        return np.array([vf.actions[vf.best(b)] for b in self.beliefs])

    def observe(self, actions: np.ndarray, observations: np.ndarray) -> None:
        """The closed-form belief update of each run, compressed to ``components``."""
        self.beliefs = [update(self.model, b, int(a), int(o), self.components)
                        for b, a, o in zip(self.beliefs, actions, observations)]


class DiscreteAgent:
    """Acts by the alpha-vector best at its belief on the grid, updated by Bayes' rule there."""

    def __init__(self, pomdp: DiscretePOMDP, grid: np.ndarray, alphas: np.ndarray, actions: np.ndarray,
                 start: Mixture):
        self.pomdp, self.alphas, self.actions = pomdp, alphas, actions
        self.start = grid_beliefs(start, grid)
        self.beliefs = self.start[None]

    def reset(self, runs: int, steps: int) -> None:
        """Every run back to the start belief on the grid: (runs, grid points)."""
        self.beliefs = np.tile(self.start, (runs, 1))

    def act(self) -> np.ndarray:
        """In each run, the action of the alpha-vector best at its belief."""
        return self.actions[first_best(self.beliefs @ self.alphas.T, axis=1)]

    def observe(self, actions: np.ndarray, observations: np.ndarray) -> None:
        """Bayes' rule on the grid in each run (the primer's ``belief_update``, the runs
        that took the same action at once)."""
        pomdp = self.pomdp
        for a in np.unique(actions):
            taken = actions == a
            unnormalised = (self.beliefs[taken] @ pomdp.T[a]) * pomdp.Z[a][:, observations[taken]].T
            total = unnormalised.sum(axis=1, keepdims=True)
            if not np.all(total > 0):  # a numerical event, as in belief.update, not bad input
                raise ZeroDivisionError("an observation has probability 0 from a run's grid belief")
            self.beliefs[taken] = unnormalised / total


class RandomAgent:
    """Picks every action uniformly at random (its own seeded stream)."""

    def __init__(self, actions: int, seed: int = 0):
        self.actions = actions
        self.rng = np.random.default_rng(seed)
        self.drawn, self.step = np.zeros((0, 0), dtype=int), 0

    def reset(self, runs: int, steps: int) -> None:
        """The batch's actions, drawn now run by run (the stream goes on, so batches differ)."""
        self.drawn, self.step = self.rng.integers(self.actions, size=(runs, steps)), 0

    def act(self) -> np.ndarray:
        """Each run's action at this step, drawn uniformly."""
        self.step += 1
        return self.drawn[:, self.step - 1]

    def observe(self, actions: np.ndarray, observations: np.ndarray) -> None:
        """Ignored: the policy keeps no belief."""


def beliefs_along(model: Corridor, actions: np.ndarray, observations: np.ndarray,
                  components: int = BELIEF_COMPONENTS) -> list[Mixture]:
    """The Gaussian-mixture beliefs along one run's actions and observations (steps + 1)."""
    beliefs = [model.start]
    for a, o in zip(actions, observations):
        beliefs.append(update(model, beliefs[-1], int(a), int(o), components))
    return beliefs


def gather_beliefs(model: Corridor, count: int, seed: int = 0, steps: int = STEPS,
                   components: int = BELIEF_COMPONENTS) -> Mixture:
    """A belief set of ``count`` beliefs (count, components) met along random runs of
    ``steps`` steps from the start belief (start included), as Perseus gathers it."""
    runs = -(-count // (steps + 1))
    episodes = run(model, RandomAgent(len(model.actions), seed), draws(model, runs, steps, seed))
    beliefs = [b for a, o in zip(episodes.actions, episodes.observations)
               for b in beliefs_along(model, a, o, components)]
    return padded(beliefs[:count], components)
