"""Algorithms 1-4 of the paper, transcribed line by line with plain loops.

For teaching (notebook 03 prints what it does) and as the test oracle of the vectorised
:mod:`apbi_lite.algorithm`: the two must pick the same samples. Comments give the
paper's line numbers. Deliberately slow: for n samples it evaluates the backup n times
per horizon and observation, as Algorithm 3 line 2 does, so it costs O(n^2).

Horizons count down as in Algorithm 1: h = H is the first axis (x), h = 1 the last (z),
and the backup of horizon h reads horizon h - 1; horizon 1 has nothing after it. Which
axis is h = H is the project's reading (Fig. 3 shows the tree, not the order).

Where the printed algorithms cannot run as they stand, the transcription repairs them,
and each repair is a reading (:mod:`apbi_lite.readings`): the observation o is passed
down to back and Z (``next_value``; the printed calls take none), h is reset for every
observation (``horizon_reset``; as printed only the first observation runs), and the
observations are combined as Definition 6 or Algorithm 2 says (``observations``).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

from .readings import DEFAULT, Reading
from .sampling import sample_bounds
from .task import Task


def gaussian_function(interval: tuple[float, float], divisor: float) -> Callable[[float], float]:
    """Definitions 3-4: the Gaussian whose mean is the interval's midpoint."""
    mu = (interval[0] + interval[1]) / 2
    sigma = (interval[1] - interval[0]) / divisor
    return lambda u: 1 / (sigma * math.sqrt(2 * math.pi)) * math.exp(-((u - mu) ** 2) / (2 * sigma**2))


@dataclass
class LiteralTrace:
    """What the run did, one row per call of PBViteration: h, the axis, o, the samples u,
    alpha' (Algorithm 4), R(u), b(u), alpha(u) = R + gamma alpha' (Algorithm 3),
    V(u) = b alpha (Algorithm 2), V combined over the observations so far, and V_hor[h]
    after the call (lines 8-10; -1 until set)."""

    rows: list[dict] = field(default_factory=list)


def apbi_literal(task: Task, samples: Sequence[Sequence[float]], reading: Reading = DEFAULT,
                 trace: LiteralTrace | None = None) -> tuple[list[float], list[list[float]]]:
    """Run Algorithms 1-4 on the given samples (one list per axis).

    Returns the picked sample per axis and, per axis, the value V of every sample
    (combined over observations as the reading says). With ``trace`` given, each call
    of PBViteration appends a row (see :class:`LiteralTrace`).
    """
    H = len(task.axes)
    axis = {h: task.axes[H - h] for h in range(1, H + 1)}  # horizon h -> its axis
    U = {h: [float(u) for u in samples[H - h]] for h in range(1, H + 1)}
    O = range(len(task.observers))  # noqa: E741 - the paper's set of observations O
    gamma = task.gamma
    width = {h: float(hi - lo) for h, (lo, hi) in zip(range(H, 0, -1), sample_bounds(task, reading))}
    R = {h: gaussian_function(task.main[axis[h]], reading.sigma_divisor) for h in U}
    B = {(h, o): gaussian_function(task.observers[o][axis[h]], reading.sigma_divisor) for h in U for o in O}

    def R_hor(h, u):  # reward function: the main sensor's Gaussian (Definition 4)
        return R[h](u)

    def b(h, u, o):  # belief function of observation o (Definition 4)
        return B[h, o](u)

    def Z(h, u, o):  # observation function: "the same formulation with belief function"
        return B[h, o](u)

    def T():  # section 4.2: the transition to the chosen next sample "is always equal to 1"
        return 1.0

    ran = list(O) if reading.horizon_reset == "yes" else [O[0]]  # the observations Algorithm 1 runs

    def Z_next(h, u, o):  # Z(h-1, u): the printed call takes no o; "shared" mixes the observers that run
        if reading.next_value == "per-observer":
            return Z(h, u, o)
        return sum(Z(h, u, p) for p in ran) / len(ran)

    def back(h, U, o):  # Algorithm 4
        if h - 1 == 0:
            return 0.0  # the last horizon has no next one
        alpha_ = 0.0  # line 2
        for u in U[h - 1]:  # line 3
            term = R_hor(h - 1, u) * T() * Z_next(h - 1, u, o)
            alpha_ = max(alpha_, term) if reading.backup == "max" else term + alpha_  # line 4
        if reading.backup == "mean":
            return alpha_ / len(U[h - 1])
        if reading.backup == "riemann":  # times the sample spacing: the next axis's interval over n
            return alpha_ * (width[h - 1] / len(U[h - 1]))
        return alpha_  # line 6

    def calcVal(h, u, U, o):  # Algorithm 3
        alpha_ = back(h, U, o)  # line 2
        reward = R_hor(h, u)
        if reading.reward_term == "per-sample":  # Definition 6's inner sum over U of a summand free of u
            reward = len(U[h]) * reward
        return reward + gamma * alpha_  # lines 3-4

    V_hor = {h: -1.0 for h in U}  # "initially set to be -1"
    state_hor: dict[int, float] = {}
    V_total = {h: [0.0] * len(U[h]) for h in U}  # Definition 6's sum over o

    def PBViteration(h, U, o):  # Algorithm 2
        alpha, V = [0.0] * len(U[h]), [0.0] * len(U[h])
        for i, u in enumerate(U[h]):  # line 2
            alpha[i] = calcVal(h, u, U, o)  # line 3
            V[i] = b(h, u, o) * alpha[i]  # line 4
        if reading.observations == "sum":  # Definition 6 adds this observation's V ...
            V_total[h] = [t + v for t, v in zip(V_total[h], V)]
        else:
            V_total[h] = [max(t, v) for t, v in zip(V_total[h], V)]
        if reading.observations == "max" or o == ran[-1]:  # ... and decides once all are in
            V_ = V if reading.observations == "max" else V_total[h]
            V_max = max(V_)  # line 6
            s_ = U[h][V_.index(V_max)]  # line 7: the first sample reaching the max
            if V_max > V_hor[h]:  # line 8
                state_hor[h] = s_  # line 9
                V_hor[h] = V_max  # line 10
        if trace is not None:
            trace.rows.append({
                "h": h, "axis": axis[h], "o": o, "u": list(U[h]), "alpha_next": back(h, U, o),
                "R": [R_hor(h, u) for u in U[h]], "b": [b(h, u, o) for u in U[h]], "alpha": alpha, "V": V,
                "V_combined": list(V_total[h]), "V_hor": V_hor[h],
            })
        return state_hor.get(h)  # line 12

    h = H  # "Variable h assigned as the number of total horizon"
    for o in O:  # Algorithm 1, line 3
        if reading.horizon_reset == "yes":
            h = H  # the repair: each observation runs every horizon again
        while h != 0:  # line 4
            PBViteration(h, U, o)  # line 5
            h = h - 1  # line 6

    policy = [state_hor[H - a] for a in range(H)]
    values = [V_total[H - a] for a in range(H)]
    return policy, values
