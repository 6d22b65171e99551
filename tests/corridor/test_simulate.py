"""The simulator runs a batch of runs side by side: each run must come out as it would
alone, and the observation it picks must be the literal inverse-CDF draw."""

import numpy as np
import pytest

from apbi_lite.corridor.discretise import grid, grid_beliefs, grid_model
from apbi_lite.corridor.model import corridor
from apbi_lite.corridor.perseus import solve
from apbi_lite.corridor.simulate import (
    ContinuousAgent,
    DiscreteAgent,
    Draws,
    RandomAgent,
    draws,
    gather_beliefs,
    observe,
    run,
)
from apbi_lite.primer.model import belief_update
from apbi_lite.primer.point_based import perseus_run

MODEL = corridor()


@pytest.fixture(scope="module")
def agents():
    """The three policies, each from a small solve (enough stages to act differently by belief)."""
    beliefs = gather_beliefs(MODEL, 30, seed=0)
    vf = solve(MODEL, beliefs, 20, 15, seed=0).value_function
    s, pomdp = grid(MODEL, 100), grid_model(MODEL, 100)
    alphas, actions, _ = perseus_run(pomdp, grid_beliefs(beliefs, s), 30, None, 0)
    return {"continuous": lambda: ContinuousAgent(MODEL, vf),
            "discrete": lambda: DiscreteAgent(pomdp, s, alphas, actions, MODEL.start),
            "random": lambda: RandomAgent(len(MODEL.actions), seed=7)}


@pytest.mark.parametrize("name", ["continuous", "discrete", "random"])
def test_each_run_of_a_batch_is_what_it_would_be_alone(agents, name):
    randomness = draws(MODEL, runs=6, steps=30, seed=3)
    together = run(MODEL, agents[name](), randomness)
    agent = agents[name]()  # one agent for the runs one by one: the random one's stream goes on run by run
    alone = [run(MODEL, agent, Draws(randomness.start[i:i + 1], randomness.noise[i:i + 1], randomness.pick[i:i + 1]))
             for i in range(6)]
    for field in ("states", "actions", "observations", "rewards"):
        assert np.array_equal(getattr(together, field), np.concatenate([getattr(e, field) for e in alone])), field
    # the discounted sums are one matrix product over the batch, whose rounding BLAS may
    # order differently for six rows than for one: equal to the last few bits
    assert np.allclose(together.returns, np.concatenate([e.returns for e in alone]), rtol=1e-12, atol=0)
    assert len(set(together.actions.ravel())) > 1 or name == "random", "a policy that never changes its action"


def test_the_observation_is_the_first_whose_cumulative_probability_exceeds_the_uniform():
    rng = np.random.default_rng(0)
    s, u = rng.uniform(*MODEL.bounds, size=500), rng.random(500)
    picked = observe(MODEL, s, u)
    for si, ui, o in zip(s, u, picked):
        p = MODEL.observation_likelihoods(np.array([si]))[:, 0]
        assert o == min(int(np.searchsorted(np.cumsum(p / p.sum()), ui, side="right")), len(p) - 1)
    assert set(picked) == set(range(len(MODEL.observations))), "every observation should turn up in 500 draws"


def test_the_discrete_agents_batched_update_is_the_primers_bayes_rule_run_by_run(agents):
    agent = agents["discrete"]()
    agent.reset(runs=5, steps=1)
    rng = np.random.default_rng(2)
    before = rng.dirichlet(np.ones(agent.beliefs.shape[1]), size=5)  # five different grid beliefs
    agent.beliefs = before.copy()
    actions, observations = np.array([0, 2, 0, 1, 2]), np.array([1, 0, 3, 2, 1])
    agent.observe(actions, observations)
    for i in range(5):
        np.testing.assert_allclose(agent.beliefs[i], belief_update(agent.pomdp, before[i], int(actions[i]),
                                                                   int(observations[i])), rtol=1e-12, atol=1e-300)
