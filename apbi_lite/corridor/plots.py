"""Figures for notebook 08: the corridor's models, alpha-functions as Perseus proceeds,
a belief along a run, both solvers side by side, and what compression does to an
alpha. They take computed results and draw them; positions are in corridor units."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

from .backup import AlphaSet
from .compare import Comparison
from .mixtures import Mixture, compress, density
from .model import Corridor, observation_coverage

#: One colour per action (left, right, enter), the same in every figure.
ACTION_COLOURS = ("tab:red", "tab:blue", "tab:green")
POSITION = "position s (corridor units)"


def _states(model: Corridor, points: int = 801) -> np.ndarray:
    return np.linspace(*model.bounds, points)


def plot_model(model: Corridor) -> plt.Figure:
    """Left: p(o | s) for each observation and their sum. Right: r_a(s) for each action."""
    s = np.linspace(model.bounds[0] - 6, model.bounds[1] + 6, 1201)
    fig, (obs, rew) = plt.subplots(1, 2, figsize=(12, 3.8))
    for name, likelihood in zip(model.observations, model.observation_likelihoods(s)):
        obs.plot(s, likelihood, label=name)
    obs.plot(s, observation_coverage(model, s), color="black", lw=2, label="sum over o")
    for x in model.bounds:
        obs.axvline(x, color="0.6", ls=":")
    obs.set(xlabel=POSITION, ylabel="p(o | s)", title="observation model (dotted: the walls)")
    obs.legend(fontsize="small", loc="center right")
    for a, (name, reward) in enumerate(zip(model.actions, model.rewards)):
        rew.plot(s, density(reward, s), color=ACTION_COLOURS[a], label=name)
    rew.axhline(0, color="0.6", lw=0.8)
    rew.set(xlabel=POSITION, ylabel="r_a(s) (reward per step)", title="reward of each action")
    rew.legend(fontsize="small")
    fig.tight_layout()
    return fig


def plot_alpha_functions(model: Corridor, snapshots: dict[int, AlphaSet]) -> plt.Figure:
    """Every alpha-function of each snapshot over the corridor, coloured by its action."""
    s = _states(model)
    fig, axes = plt.subplots(1, len(snapshots), figsize=(4.2 * len(snapshots), 3.6), sharey=True)
    for ax, (stage, vf) in zip(np.atleast_1d(axes), sorted(snapshots.items())):
        for alpha, action in zip(density(vf.alphas, s), vf.actions):
            ax.plot(s, alpha, color=ACTION_COLOURS[action], lw=0.8, alpha=0.7)
        ax.set(xlabel=POSITION, title=f"after {stage} stages: {len(vf)} alphas")
        ax.grid(alpha=0.3)
    np.atleast_1d(axes)[0].set_ylabel("alpha(s) (discounted reward)")
    handles = [plt.Line2D([], [], color=c, label=n) for c, n in zip(ACTION_COLOURS, model.actions)]
    fig.legend(handles=handles, loc="upper right", fontsize="small", ncol=3)
    fig.tight_layout(rect=(0, 0, 1, 0.92))
    return fig


def plot_belief_run(model: Corridor, beliefs: list[Mixture], states: np.ndarray, actions: np.ndarray,
                    observations: np.ndarray) -> plt.Figure:
    """The belief density at every step of one run (one row a step, darker is likelier)
    with the true state on top, and each step's action and observation."""
    s = _states(model)
    image = np.array([density(b, s) for b in beliefs])
    fig, ax = plt.subplots(figsize=(11, 5))
    ax.imshow(image / image.max(axis=1, keepdims=True), aspect="auto", origin="lower", cmap="Greys",
              extent=(s[0], s[-1], -0.5, len(beliefs) - 0.5))
    ax.plot(states, np.arange(len(states)), "o", color="tab:orange", ms=4, label="true state")
    for door in model.observation_models[model.observations.index("door")].means:
        ax.axvline(door, color="tab:purple", ls=":", lw=1)
    labels = ["start"] + [f"{model.actions[a]} / {model.observations[o]}" for a, o in zip(actions, observations)]
    ax.set_yticks(range(len(labels)), labels, fontsize=7)
    ax.set(xlabel=POSITION, ylabel="step: action / observation after it",
           title="belief along one run (each row scaled to its peak; dotted: doors)")
    ax.legend(loc="upper left", fontsize="small")
    fig.tight_layout()
    return fig


def plot_comparison(result: Comparison) -> plt.Figure:
    """Left: each belief's value under both solvers. Right: mean return with its 95%
    interval for the continuous, discrete and random policies."""
    fig, (values, returns) = plt.subplots(1, 2, figsize=(11, 4.2))
    values.scatter(result.discrete_values, result.values, s=10, color="0.3")
    span = [min(result.values.min(), result.discrete_values.min()), max(result.values.max(),
                                                                        result.discrete_values.max())]
    values.plot(span, span, color="tab:red", lw=1, label="equal values")
    values.set(xlabel="discrete value V(b) (discounted reward)", ylabel="continuous value V(b) (discounted reward)",
               title=f"the {len(result.values)} beliefs under both solvers")
    values.legend(fontsize="small")
    names = ["continuous", "discrete", "random"]
    for i, episodes in enumerate([result.returns, result.discrete_returns, result.random_returns]):
        mean, (lo, hi) = episodes.mean_interval()
        returns.errorbar([i], [mean], yerr=[[mean - lo], [hi - mean]], fmt="o", capsize=6, color="0.2")
    returns.set_xticks(range(3), names)
    returns.set(ylabel=f"return over {result.settings.steps} steps (discounted reward)",
                title=f"mean return of {result.settings.runs} runs, 95% intervals")
    returns.grid(alpha=0.3, axis="y")
    fig.tight_layout()
    return fig


def plot_compression(model: Corridor, alpha: Mixture, components: list[int]) -> plt.Figure:
    """One uncompressed backed-up alpha and its compressions to each K of ``components``."""
    s = _states(model)
    fig, ax = plt.subplots(figsize=(9, 3.8))
    ax.plot(s, density(alpha, s), color="black", lw=2.5, label=f"backed up: {alpha.components} components")
    for k in components:
        ax.plot(s, density(compress(alpha, k), s), lw=1.2, label=f"compressed to K = {k}")
    ax.set(xlabel=POSITION, ylabel="alpha(s) (discounted reward)", title="what compression does to one alpha")
    ax.legend(fontsize="small")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    return fig


def plot_stages(run: dict) -> plt.Figure:
    """A run's figures (``apbi-lite corridor --json``): left, each solver's mean value over
    the beliefs after every stage; right, the backups each stage rejected for the old alpha."""
    fig, (values, rejected) = plt.subplots(1, 2, figsize=(12, 3.8))
    for key, label in (("", f"continuous (K = {run['components']}, {run['compression']})"),
                       ("discrete_", f"discrete ({run['grid_points']} points)")):
        curve = np.array(run[f"{key}value_curve"])
        values.plot(np.arange(len(curve))[1:], curve[1:], label=label)
        rejected.plot(np.arange(1, len(curve)), run[f"{key}rejected"], label=label)
    values.set(xlabel="Perseus stage", ylabel="mean value over the beliefs", title="value after each stage")
    rejected.set(xlabel="Perseus stage", ylabel="rejected backups", title="backups kept as the old alpha")
    values.legend(fontsize="small")
    fig.tight_layout()
    return fig
