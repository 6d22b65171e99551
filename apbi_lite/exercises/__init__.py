"""Check functions for the notebooks' exercises: each takes the student's answer and
returns a :class:`Feedback` that says what is right or specifically what is wrong."""

from .adaptive import check_cem_update
from .checking import Feedback, run_check
from .primer import check_belief_update
from .study import check_hit_probability, check_share_within, check_sigma, check_y_direction

__all__ = ["Feedback", "run_check", "check_belief_update", "check_sigma", "check_y_direction", "check_share_within", "check_hit_probability", "check_cem_update"]
