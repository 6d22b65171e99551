"""How an exercise is checked: run the student's answer, compare with the reference, and
say specifically what is wrong.

A notebook exercise is a stub the student fills in (it raises ``NotImplementedError``
until then), a folded solution cell that ``make student`` removes, and a call to a check
function that returns a :class:`Feedback`. A check never raises: an unfinished stub is
reported as "not done yet", an exception in the answer as what it raised.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any


@dataclass
class Feedback:
    """The verdict on one exercise: ``done`` once the stub is filled in, ``passed`` when
    every comparison held; ``messages`` says what was checked or what is wrong."""

    exercise: str
    done: bool
    passed: bool
    messages: list[str] = field(default_factory=list)

    def __str__(self) -> str:
        if not self.done:
            head = f"{self.exercise}: not done yet"
        elif self.passed:
            head = f"{self.exercise}: correct"
        else:
            head = f"{self.exercise}: not quite"
        return "\n".join([head, *(f"  - {m}" for m in self.messages)])

    def _repr_pretty_(self, printer, cycle) -> None:  # IPython shows the text, not the repr
        printer.text(str(self))


def run_check(exercise: str, compare: Callable[[], list[str]], passed_note: str = "") -> Feedback:
    """Run ``compare`` (which calls the student's code and returns a list of problems,
    empty when all is right) and turn what happens into a :class:`Feedback`."""
    try:
        problems = compare()
    except NotImplementedError:
        return Feedback(exercise, False, False, ["replace the `raise NotImplementedError` with your answer"])
    except Exception as exc:  # the student's code failed: say how, do not raise
        return Feedback(exercise, True, False, [f"your code raised {type(exc).__name__}: {exc}"])
    if problems:
        return Feedback(exercise, True, False, problems)
    return Feedback(exercise, True, True, [passed_note] if passed_note else [])


def diagnose(got: Any, expected: Any, matches: Callable[[Any, Any], bool],
             mistakes: Sequence[tuple[Callable[..., Any], str]], args: tuple, otherwise: str) -> str | None:
    """What is wrong with the student's ``got``: None when it ``matches`` the expected
    answer, else the message of the first known mistake it matches on ``args``, else
    ``otherwise`` (say what was expected)."""
    if matches(got, expected):
        return None
    return first_mistake(got, mistakes, args, matches) or otherwise


def first_mistake(got: Any, mistakes: Sequence[tuple[Callable[..., Any], str]], args: tuple,
                  matches: Callable[[Any, Any], bool]) -> str | None:
    """The message of the first known mistake whose answer on ``args`` the student's
    ``got`` matches (``matches(got, wrong)``), or None if it is none of them. A mistake
    that returns None does not apply to these arguments."""
    for mistake, message in mistakes:
        wrong = mistake(*args)
        if wrong is not None and matches(got, wrong):
            return message
    return None
