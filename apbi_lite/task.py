"""The paper's problem as data: axes (one horizon each), ranges, sensor intervals, gamma.

Section 5.1: the learning parameters are the X, Y and Z coordinates of the pouring
position, decided one after the other as a three-step policy tree (Fig. 3). Table 1
gives, per axis, the main sensor's interval (the demonstrator as seen by the main vision
system), three observer sensors' intervals and the state range. A task file is JSON::

    {"range":     {"x": [0, 150], "y": [0, 300], "z": [0, 150]},
     "main":      {"x": [35, 44], "y": [40, 44], "z": [36, 42]},
     "observers": [{"x": [33, 40], "y": [41, 44], "z": [33, 40]}, ...],
     "gamma": 0.95}

The axes are the keys of ``range``, in the file's order (the order of the horizons).
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from .errors import InputError
from .paper import DEFAULT_GAMMA, TABLE1

Interval = tuple[float, float]


@dataclass(frozen=True)
class Task:
    """One imitation problem: per-axis state ranges and sensor intervals, in mm."""

    axes: tuple[str, ...]
    ranges: Mapping[str, Interval]
    main: Mapping[str, Interval]
    observers: tuple[Mapping[str, Interval], ...]
    gamma: float = DEFAULT_GAMMA

    def range_array(self) -> np.ndarray:
        """State ranges as an (axes, 2) array of [min, max]."""
        return np.array([self.ranges[a] for a in self.axes], dtype=float)

    def main_array(self) -> np.ndarray:
        """Main-sensor intervals as an (axes, 2) array."""
        return np.array([self.main[a] for a in self.axes], dtype=float)

    def observer_array(self) -> np.ndarray:
        """Observer intervals as an (observers, axes, 2) array."""
        return np.array([[obs[a] for a in self.axes] for obs in self.observers], dtype=float)

    def to_dict(self) -> dict[str, Any]:
        """The task in the JSON file's shape (``task_from_dict(t.to_dict()) == t``)."""
        def as_lists(sensor: Mapping[str, Interval]) -> dict[str, list[float]]:
            return {a: list(sensor[a]) for a in self.axes}

        return {
            "range": as_lists(self.ranges),
            "main": as_lists(self.main),
            "observers": [as_lists(o) for o in self.observers],
            "gamma": self.gamma,
        }


def paper_task() -> Task:
    """Table 1 of the paper (section 5.2): the main and three observer sensors, in mm."""
    return task_from_dict(TABLE1)


def load_task(path: str | Path) -> Task:
    """Read and validate a task JSON file; bad content raises :class:`InputError`."""
    path = Path(path)
    try:
        text = path.read_text()
    except FileNotFoundError:
        raise InputError(str(path), "no such file") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError(str(path), f"cannot be read ({exc.__class__.__name__})") from None
    try:
        data = json.loads(text)
    except json.JSONDecodeError as exc:
        raise InputError(str(path), f"not valid JSON (line {exc.lineno}, column {exc.colno}: {exc.msg})") from None
    return task_from_dict(data)


def task_from_dict(data: Any) -> Task:
    """Validate a task given in the JSON file's shape and build the :class:`Task`."""
    if not isinstance(data, dict):
        raise InputError("task", "must be a JSON object with keys range, main, observers")
    unknown = sorted(set(data) - {"range", "main", "observers", "gamma"})
    if unknown:
        raise InputError(unknown[0], "unknown key (expected range, main, observers, gamma)")
    for key in ("range", "main", "observers"):
        if key not in data:
            raise InputError(key, "missing")

    ranges = _axis_map(data["range"], "range", axes=None)
    axes = tuple(ranges)
    for axis in axes:
        _check_interval(ranges[axis], f"range.{axis}")
    main = _axis_map(data["main"], "main", axes)
    observers_raw = data["observers"]
    if not isinstance(observers_raw, list) or not observers_raw:
        raise InputError("observers", "must be a non-empty list of objects")
    observers = tuple(_axis_map(o, f"observers[{i}]", axes) for i, o in enumerate(observers_raw))
    for name, sensor in [("main", main)] + [(f"observers[{i}]", o) for i, o in enumerate(observers)]:
        for axis in axes:
            _check_interval(sensor[axis], f"{name}.{axis}", within=ranges[axis])

    gamma = data.get("gamma", DEFAULT_GAMMA)
    gamma = _number(gamma, "gamma")
    if not 0.0 <= gamma < 1.0:
        raise InputError("gamma", f"must be in [0, 1), got {gamma:g}")
    return Task(axes, ranges, main, observers, gamma)


def _axis_map(value: Any, field: str, axes: tuple[str, ...] | None) -> dict[str, Interval]:
    """An object mapping each axis to a two-number list; ``axes=None`` defines the axes."""
    if not isinstance(value, dict):
        raise InputError(field, "must be an object mapping each axis to [min, max]")
    if axes is None:
        if not value:
            raise InputError(field, "needs at least one axis")
    else:
        extra = [a for a in value if a not in axes]
        if extra:
            raise InputError(f"{field}.{extra[0]}", f"unknown axis (the range defines {', '.join(axes)})")
        missing = [a for a in axes if a not in value]
        if missing:
            raise InputError(f"{field}.{missing[0]}", "missing")
    out = {}
    for axis, pair in value.items():
        where = f"{field}.{axis}"
        if not isinstance(pair, list) or len(pair) != 2:
            raise InputError(where, "must be a list of two numbers [min, max]")
        out[axis] = (_number(pair[0], f"{where}[0]"), _number(pair[1], f"{where}[1]"))
    return out


def _number(value: Any, field: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise InputError(field, f"must be a number, got {json.dumps(value)}")
    if not math.isfinite(value):
        raise InputError(field, f"must be finite, got {value}")
    return float(value)


def _check_interval(pair: Interval, field: str, within: Interval | None = None) -> None:
    lo, hi = pair
    if lo > hi:
        raise InputError(field, f"min {lo:g} is greater than max {hi:g}")
    if lo == hi:
        raise InputError(field, f"has zero width ({lo:g} to {hi:g}): a sensor interval needs min < max")
    if within is not None and (lo < within[0] or hi > within[1]):
        raise InputError(field, f"[{lo:g}, {hi:g}] lies outside the range [{within[0]:g}, {within[1]:g}]")


def with_gamma(task: Task, gamma: float) -> Task:
    """The same task with another discount factor (the paper never states its gamma)."""
    return task_from_dict({**task.to_dict(), "gamma": gamma})


def reordered(task: Task, order: Sequence[str]) -> Task:
    """The same task with the horizons decided in another order (Algorithm 1's h counts
    down and Algorithm 4 backs up from h - 1; which axis is h = 3 the paper leaves to Fig. 3)."""
    if sorted(order) != sorted(task.axes):
        raise InputError("order", f"must be a permutation of {', '.join(task.axes)}, got {', '.join(order)}")
    d = task.to_dict()

    def pick(sensor: Mapping[str, Any]) -> dict[str, Any]:
        return {a: sensor[a] for a in order}

    return task_from_dict({"range": pick(d["range"]), "main": pick(d["main"]),
                           "observers": [pick(o) for o in d["observers"]], "gamma": d["gamma"]})
