"""Where the paper is ambiguous, each choice is a named option of a :class:`Reading`.

The paper's definitions and Algorithms 1-4 leave eight things open. Each field below
quotes the words it resolves. ``DEFAULT`` is the reading whose continuous optimum rounds
to the paper's reported optimum (37, 43, 40) mm and whose 300-sample picks land within
1.5 mm of it (tests/test_paper.py checks both; notebook 04 tabulates the alternatives).
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, fields, replace

from .errors import InputError

#: Sigma rules: how many standard deviations the sensor interval spans on each side of
#: its midpoint (the divisor of the width is twice that), or the uniform-matched variance.
SIGMA_DIVISORS = {
    "1-sigma": 2.0,  # the interval is mean +- 1 sd
    "1.5-sigma": 3.0,
    "2-sigma": 4.0,  # mean +- 2 sd: the interval holds 95% of the mass
    "3-sigma": 6.0,
    "uniform-variance": math.sqrt(12.0),  # the variance of a uniform over the interval
}

OPTIONS = {
    "sigma": tuple(SIGMA_DIVISORS),
    "observations": ("sum", "max"),
    "backup": ("sum", "mean", "max", "riemann"),
    "rounding": ("1mm", "none"),
    "sample_sets": ("shared", "per-axis"),
    "next_value": ("per-observer", "shared"),
    "reward_term": ("once", "per-sample"),
    "horizon_reset": ("yes", "no"),
}

#: The options added to the first five (notebook 04 varies each alone from the default).
LATER_OPTIONS = ("next_value", "reward_term", "horizon_reset")


@dataclass(frozen=True)
class Reading:
    """One resolution of the paper's open choices.

    sigma:
        Definition 4: the belief is a "gaussian probability density function which
        standard deviation and mean depends on the two-valued inputs". The mean is the
        midpoint; the standard deviation is not given. ``"2-sigma"`` reads the interval
        as mean +- 2 sd (95% of the sensor's belief inside it).
    observations:
        Definition 6 sums over observations, "V(b, u_i) = sum_o sum_u b(h, u_i, o)
        R(h, u_i) + gamma alpha_h'"; Algorithm 1 instead loops "for all o in O_n" around
        the horizon loop and Algorithm 2 keeps the best, "if V_max > V_hor[h]".
        ``"sum"`` follows Definition 6; ``"max"`` follows Algorithms 1-2.
    backup:
        Algorithm 4, "alpha' <- max_u (R_hor(h-1, u) x T() x Z(h-1, u)) + alpha'" for
        all u in U, with T = 1 (section 4.2). It accumulates over every sample, so it
        does not depend on the current sample. ``"sum"`` keeps that accumulation: the
        backup then grows with the number of samples n, so the sampled objective itself
        moves with n (the more samples, the less the reward counts against the belief),
        and its limit as samples grow dense is a different point from its optimum at any
        finite n. ``"mean"`` divides by n (an n-independent estimate of the average);
        ``"max"`` takes the largest term, reading the "max_u" literally; ``"riemann"``
        multiplies the sum by the sample spacing (the width of the next axis's sampling
        interval, h_min of Definition 1 under shared sets, over n): an estimate of the
        integral of R Z, so the objective no longer moves with n, and b R (mm^-2) and
        b alpha' (mm^-2 too, where b times a bare sum of R Z is mm^-3) share units.
    rounding:
        Section 5.2: "the smallest unit is 1mm"; Table 2's outputs are whole
        millimetres. ``"1mm"`` rounds every drawn sample half up to a whole millimetre;
        ``"none"`` keeps them continuous.
    sample_sets:
        Definition 1 draws samples in "{0, h_min}", with h_min the smallest range over
        all horizons (150 mm for Table 1, so y, whose range is 0..300, is sampled on
        0..150 too). At 20 and 40 samples Table 2 gives all three axes the same value,
        which fits one set shared by every horizon: ``"shared"``. ``"per-axis"`` draws
        each axis's own set over its own range.
    next_value:
        Algorithm 3 computes "alpha' <- back(h, U)" and Algorithm 4 sums "R_hor(h-1, u)
        x T() x Z(h-1, u)": neither calcVal(h, u, U), back(h, U) nor Z(h-1, u) takes an
        observation, yet Definition 5 says the backup is "affected by observation
        function" and the observation function is one Gaussian per observer.
        ``"per-observer"`` gives observer o its own alpha'_o, with Z = observer o's
        Gaussian on the next axis, so the backup stays inside the observation loop that
        calls it (Algorithm 1, "for all o"); ``"shared"`` computes one alpha' for every
        observer, with Z the equal-weight mixture of the observers' Gaussians (still a
        density over the next axis). The default keeps the observation the loop is
        running, the only one PBViteration(h, U_n, o) has in hand.
    reward_term:
        Definition 6, "V(b, u_i) = sum_o sum_{u in U} b(h, u_i, o) R(h, u_i) + gamma
        alpha_h'": the summand of the inner sum over u does not depend on u.
        ``"once"`` counts it once per sample u_i, as Algorithm 3 does ("alpha[u] <-
        R_hor(h, u) + gamma x alpha'"); ``"per-sample"`` reads the sum literally, n times
        the reward, which cancels the summed backup's growth with n.
    horizon_reset:
        Algorithm 1 sets h once ("Variable h assigned as the number of total horizon")
        and its loop "for all o in O_n do while h != 0 do ... h <- h - 1" never sets it
        back, so as printed only the first observation runs the horizons. ``"yes"``
        resets h to the number of horizons for every observation (the repair that lets
        Definition 6's sum over o, or Algorithm 2's best over o, see every observer);
        ``"no"`` runs Algorithm 1 as printed: the first observer alone.
    """

    sigma: str = "2-sigma"
    observations: str = "sum"
    backup: str = "sum"
    rounding: str = "1mm"
    sample_sets: str = "shared"
    next_value: str = "per-observer"
    reward_term: str = "once"
    horizon_reset: str = "yes"

    def __post_init__(self) -> None:
        for f in fields(self):
            value = getattr(self, f.name)
            if value not in OPTIONS[f.name]:
                raise InputError(f"reading.{f.name}",
                                 f"unknown option {value!r}; choose from {', '.join(OPTIONS[f.name])}")

    @property
    def sigma_divisor(self) -> float:
        """The width of a sensor interval divided by this is the standard deviation."""
        return SIGMA_DIVISORS[self.sigma]

    def variations(self) -> list[Reading]:
        """This reading with one later option (:data:`LATER_OPTIONS`) or the riemann
        backup changed at a time: a row family per option, not the full product."""
        out = [] if self.backup == "riemann" else [self.with_(backup="riemann")]
        for name in LATER_OPTIONS:
            out += [self.with_(**{name: v}) for v in OPTIONS[name] if v != getattr(self, name)]
        return out

    def with_(self, **changes: str) -> Reading:
        """A copy with some choices changed."""
        return replace(self, **changes)

    def to_dict(self) -> dict[str, str]:
        return asdict(self)

    def label(self) -> str:
        """A short one-line description, e.g. for a table row or a plot title."""
        return ", ".join(f"{k}={v}" for k, v in self.to_dict().items())


#: The reading the package uses unless told otherwise (why: notebook 04, README).
DEFAULT = Reading()
