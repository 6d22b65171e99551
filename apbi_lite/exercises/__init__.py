"""Check functions for the notebooks' exercises: each takes the student's answer and
returns a :class:`Feedback` that says what is right or specifically what is wrong."""

from .checking import Feedback, run_check

__all__ = ["Feedback", "run_check"]
