"""What a redraw of each notebook's explorer costs the kernel: the median over a cycle of
control changes of the time from setting the control to the new PNG in the Image widget
(the update of the figure's artists, the draw and the encoding; no browser, no network).

Target: at most 300 ms a redraw. Wall time is what a student waits for; CPU time is the
kernel's own work, the fairer figure on a shared machine. "blit" explorers redraw only
the artists that changed over a kept background; "whole" ones redraw the figure (same
figure, cleared axes).
"""

from __future__ import annotations

import statistics
from collections.abc import Callable, Sequence
from functools import partial
from typing import Any

import matplotlib

matplotlib.use("Agg")

from apbi_lite.adaptive.plots import rounds_explorer  # noqa: E402
from apbi_lite.convergence.plots import reading_explorer, sample_explorer  # noqa: E402
from apbi_lite.primer.model import tiger  # noqa: E402
from apbi_lite.primer.plots import alpha_belief_explorer  # noqa: E402
from apbi_lite.primer.value_iteration import exact_horizons  # noqa: E402
from apbi_lite.task import paper_task  # noqa: E402
from apbi_lite.walkthrough.plots import belief_reward_value_explorer, policy_tree_explorer  # noqa: E402
from apbi_lite.widgets import Explorer  # noqa: E402
from benchmarks.timing import wall_and_cpu  # noqa: E402

TARGET_MS = 300.0


def cases() -> list[tuple[str, Callable[[], Explorer], list[tuple[str, Any]]]]:
    """Each notebook's explorer, as the notebook makes it, and the changes timed."""
    model = tiger(0.95)
    steps = exact_horizons(model, 4)
    task = paper_task()
    return [
        ("01 alpha_belief_explorer", lambda: alpha_belief_explorer(model, steps),
         [("belief", b) for b in (0.1, 0.3, 0.7, 0.9)] + [("horizon", h) for h in (1, 2, 4, 3)]),
        ("02 belief_reward_value_explorer", lambda: belief_reward_value_explorer(task, "x", n=150),
         [("gamma", 0.5), ("n", 1000), ("sigma", "1-sigma"), ("main", (36.0, 43.0)), ("gamma", 0.9), ("n", 54),
          ("sigma", "2-sigma"), ("main", (35.0, 44.0))]),
        ("03 policy_tree_explorer", lambda: policy_tree_explorer(task, n=6, seed=58),
         [("seed", s) for s in (1, 2, 3, 4)] + [("n", n) for n in (8, 10, 4, 6)]),
        ("04 reading_explorer", lambda: reading_explorer(task),
         [("backup", "mean"), ("backup", "max"), ("sigma", "3-sigma"), ("observations", "max"),
          ("density", "1 per mm (the 1 mm grid)"), ("rounding", "none"), ("backup", "sum"),
          ("density", "dense limit")]),
        ("05 sample_explorer", lambda: sample_explorer(task),
         [("n", n) for n in (20, 150, 300, 600)] + [("seed", s) for s in (1, 2, 324, 0)]),
        ("06 rounds_explorer", lambda: rounds_explorer(),
         [("budget", b) for b in (10, 20, 50, 100)] + [("scheme", s) for s in ("prior", "refine", "cem", "belief")]),
    ]


def whole(explorer: Explorer) -> Explorer:
    """The explorer redrawing its whole figure every time, as if its ``update`` named no
    artists: the reference its blitting is measured against."""
    update = explorer.update

    def unnamed(fig, **values: Any) -> None:
        update(fig, **values)

    explorer.update = unnamed
    return explorer


def time_redraws(explorer: Explorer, changes: Sequence[tuple[str, Any]]) -> tuple[list[float], list[float]]:
    """Wall and CPU seconds of each change's redraw (a change's observer runs the redraw)."""

    def change(name: str, value: Any) -> None:
        explorer.controls[name].value = value
        if explorer.message.value:
            raise AssertionError(f"{name}={value!r}: {explorer.message.value}")

    return wall_and_cpu([partial(change, name, value) for name, value in changes])


def main() -> None:
    print(f"kernel time per explorer redraw, median over 8 changes of its controls (target <= {TARGET_MS:.0f} ms);")
    print("blit: the changed artists over a kept background, whole: the same figure drawn whole, in this run")
    print(f"{'explorer':<34} {'redraw':>6} {'wall (ms)':>10} {'CPU (ms)':>9} {'max wall':>9} "
          f"{'whole CPU':>10} {'whole / blit':>13}")
    for label, make, changes in cases():
        explorer = make()
        wall, cpu = time_redraws(explorer, changes)
        blits = explorer.changed is not None
        median_cpu = statistics.median(cpu) * 1e3
        if blits:
            whole_cpu = statistics.median(time_redraws(whole(make()), changes)[1]) * 1e3
            compared = f"{whole_cpu:>10.0f} {whole_cpu / median_cpu:>12.2f}x"
        else:
            compared = f"{'':>10} {'(whole)':>13}"
        print(f"{label:<34} {'blit' if blits else 'whole':>6} {statistics.median(wall) * 1e3:>10.0f} "
              f"{median_cpu:>9.0f} {max(wall) * 1e3:>9.0f} {compared}")


if __name__ == "__main__":
    main()
