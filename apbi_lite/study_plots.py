"""Figures of the study (matplotlib, imported only when a figure is drawn)."""

from __future__ import annotations

import io

import numpy as np

from .study_engine import Study


def convergence_figure(result: Study):
    """Error against the continuous optimum as the sample count grows: median and a
    5-95% band over seeds, the drift of the objective's own optimum, and the share of
    seeds within 1 mm and 2 mm on every axis."""
    import matplotlib.pyplot as plt

    n = np.array([r.samples for r in result.rows])
    dist = np.array([r.distance for r in result.rows])
    fig, (left, right) = plt.subplots(1, 2, figsize=(11, 4.2), constrained_layout=True)
    left.fill_between(n, np.percentile(dist, 5, axis=1), np.percentile(dist, 95, axis=1), alpha=0.25,
                      label="5-95% of seeds")
    left.plot(n, np.median(dist, axis=1), "o-", label="median over seeds")
    left.plot(n, [r.drift_mm for r in result.rows], "k--", label="objective's own optimum (drift)")
    left.set(xlabel="number of samples n", ylabel="distance to the continuous optimum (mm)",
             title=f"APBI pick error, {len(result.seeds)} seeds", xscale="log")
    left.legend()
    for mm, style in ((1, "o-"), (2, "s-")):
        right.plot(n, [100 * r.within(mm) for r in result.rows], style, label=f"every axis within {mm} mm")
    right.set(xlabel="number of samples n", ylabel="share of seeds (%)", ylim=(0, 100), xscale="log",
              title="How often the pick is close")
    right.legend()
    for ax in (left, right):
        _sample_ticks(ax, n)
    return fig


def _sample_ticks(ax, n: np.ndarray) -> None:
    """Label a log sample-count axis at a few of the counts, without minor labels."""
    from matplotlib.ticker import NullLocator

    shown = [v for v in n if v in (20, 40, 54, 100, 150, 300)] or list(n)
    ax.xaxis.set_minor_locator(NullLocator())
    ax.set_xticks(shown, [str(v) for v in shown])


def png_bytes(fig) -> bytes:
    """The figure as PNG bytes (so that it can be written atomically)."""
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=110)
    return buf.getvalue()
