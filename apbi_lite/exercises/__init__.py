"""Check functions for the notebooks' exercises: each takes the student's answer and
returns a :class:`Feedback` that says what is right or specifically what is wrong."""

from .adaptive import check_cem_update
from .checking import Feedback, run_check
from .primer import check_belief_update

__all__ = ["Feedback", "run_check", "check_belief_update", "check_cem_update"]
