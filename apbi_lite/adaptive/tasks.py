"""Tasks harder than Table 1, built to find where each scheme fails: two peaks, a
peak at the edge of the range, and a main sensor apart from every observer.
"""

from __future__ import annotations

from collections.abc import Callable

from ..task import Task, paper_task, task_from_dict


def two_peak_task() -> Task:
    """Observers that disagree on x: two broad ones (16 mm intervals) say 34-36 mm, a
    narrow one (4 mm) says 61 mm, 25 mm away; the main sensor (50-62 mm) is between,
    nearer the lone one. On y and z everyone roughly agrees (Table 1's main y and z).

    In the continuous limit x's value is the observers' beliefs weighted by how well
    each agrees with the main sensor on the next axis (the reward term vanishes against
    the backup, :mod:`apbi_lite.exact`), so it has two peaks: the narrow one at
    61 mm, the taller, and the broad pair's at about 35 mm, 0.62 of its height but
    four times as wide, so that from a distance it looks the better."""
    return task_from_dict({
        "range": {"x": [0, 150], "y": [0, 300], "z": [0, 150]},
        "main": {"x": [50, 62], "y": [40, 44], "z": [36, 42]},
        "observers": [
            {"x": [26, 42], "y": [40, 44], "z": [37, 41]},
            {"x": [28, 44], "y": [40, 44], "z": [37, 41]},
            {"x": [59, 63], "y": [41, 45], "z": [38, 42]},
        ],
    })


def edge_task() -> Task:
    """A narrow peak near the edge of the range: on x every sensor lies within 4 mm of 0,
    on z within 5 mm of 150, with 2-3 mm intervals; y is ordinary."""
    return task_from_dict({
        "range": {"x": [0, 150], "y": [0, 300], "z": [0, 150]},
        "main": {"x": [1, 4], "y": [60, 66], "z": [146, 149]},
        "observers": [
            {"x": [0, 2], "y": [58, 64], "z": [147, 149]},
            {"x": [2, 4], "y": [62, 68], "z": [145, 148]},
            {"x": [1, 3], "y": [59, 67], "z": [148, 150]},
        ],
    })


def apart_task() -> Task:
    """The main sensor disagrees with every observer on the last axis (z): the value there
    is b times R (nothing after the last horizon), whose peak lies between the observers
    (around 47 mm) and the main sensor (63 mm), in the tail of the observers' belief."""
    return task_from_dict({
        "range": {"x": [0, 150], "y": [0, 300], "z": [0, 150]},
        "main": {"x": [35, 44], "y": [40, 44], "z": [60, 66]},
        "observers": [
            {"x": [33, 40], "y": [41, 44], "z": [44, 50]},
            {"x": [31, 47], "y": [37, 41], "z": [43, 51]},
            {"x": [32, 42], "y": [40, 47], "z": [45, 49]},
        ],
    })


#: The tasks the benchmark and the notebook measure every method on.
TASKS: dict[str, Callable[[], Task]] = {"paper": paper_task, "two-peak": two_peak_task, "edge": edge_task,
                                        "apart": apart_task}
