"""Text tables of notebooks 02-04: Table 1 with its Gaussians, the product of Gaussians
checked three ways, the backup's growth with n, the trace of Algorithms 1-4, the fused
sensors beside APBI's optimum, and how much the main sensor weighs on its own axis.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np

from .. import gaussian
from ..algorithm import SensorGaussians
from ..exact import closed_form, fusion, main_sensor_response
from ..literal import LiteralTrace
from ..readings import DEFAULT, Reading
from ..task import Task
from .curves import BackupRow, axis_index, sensor_window


def sensor_table(task: Task, reading: Reading = DEFAULT) -> str:
    """Table 1 with each sensor's Gaussian (Definitions 3-4): interval, mean and sd, mm."""
    g = SensorGaussians.of(task, reading)
    names = ["main"] + [f"observer {i + 1}" for i in range(len(task.observers))]
    intervals = [task.main] + list(task.observers)
    means = [g.main_mean] + list(g.obs_mean)
    sds = [g.main_sd] + list(g.obs_sd)
    lines = [f"sigma rule {reading.sigma}: sd = (P_max - P_min) / {reading.sigma_divisor:.4g}",
             f"{'sensor':<11}" + "".join(f"{a + ': [min, max]   mean     sd':>30}" for a in task.axes)]
    for name, interval, mean, sd in zip(names, intervals, means, sds):
        cells = "".join(f"{f'[{interval[a][0]:g}, {interval[a][1]:g}]':>16}{m:>7.2f}{s:>7.3f}"
                        for a, m, s in zip(task.axes, mean, sd))
        lines.append(f"{name:<11}{cells}")
    return "\n".join(lines)


def product_table(task: Task, axis: str, scale: Callable, mean: Callable, sd: Callable,
                  reading: Reading = DEFAULT, tolerance: float = 1e-12) -> str:
    """Each observer's belief times the main sensor's reward on ``axis``, b_o(u) R(u), as
    a scaled Gaussian: its scale, mean and sd by :func:`apbi_lite.gaussian.product`; whether
    the formulas ``scale``, ``mean`` and ``sd`` (functions of (m1, s1, m2, s2), say derived
    with sympy) give the same three numbers; and whether the scaled Gaussian is b_o R
    pointwise on the axis's sensor window, both to ``tolerance`` (relative)."""
    a = axis_index(task, axis)
    g = SensorGaussians.of(task, reading)
    u = np.linspace(*sensor_window(task, axis), 4001)
    check = f"(to {tolerance:g})"
    lines = [f"{f'b_o({axis}) R({axis})':<12}{'scale':>10}{'mean':>9}{'sd':>8}  {'sympy = gaussian.product':>26}"
             f"  {'= b_o R pointwise':>18}"]
    for o in range(len(task.observers)):
        args = (g.obs_mean[o, a], g.obs_sd[o, a], g.main_mean[a], g.main_sd[a])
        k, m, s = gaussian.product(*args)
        formulas = max(abs(scale(*args) / k - 1), abs(mean(*args) / m - 1), abs(sd(*args) / s - 1)) < tolerance
        direct = g.belief(a, u)[o] * g.reward(a, u)
        pointwise = np.max(np.abs(k * gaussian.pdf(u, m, s) - direct)) / direct.max() < tolerance
        lines.append(f"observer {o + 1:<3}{k:>10.5f}{m:>9.3f}{s:>8.3f}  {f'{formulas} {check}':>26}"
                     f"  {f'{pointwise} {check}':>18}")
    return "\n".join(lines)


def backup_table(task: Task, rows: Sequence[BackupRow], axis: str = "x", reading: Reading = DEFAULT) -> str:
    """The rows of :func:`backup_growth` as text, with the limit of dense samples last."""
    obs = range(len(task.observers))
    lines = [f"alpha'_o of {axis}: summed over n samples (Algorithm 4, average over seeds), what the sum tends to "
             "(n / width x integral of R Z), and the mean",
             f"{'n':>5}  " + "".join(f"{'sum o' + str(o + 1):>10}" for o in obs) + "  "
             + "".join(f"{'expect o' + str(o + 1):>11}" for o in obs) + "  "
             + "".join(f"{'mean o' + str(o + 1):>10}" for o in obs)]
    for r in rows:
        lines.append(f"{r.n:>5}  " + "".join(f"{v:>10.4f}" for v in r.summed) + "  "
                     + "".join(f"{v:>11.4f}" for v in r.expected) + "  " + "".join(f"{v:>10.6f}" for v in r.mean))
    lines += ["", f"what it does to the objective (summed backup): share of V at {axis}'s argmax that is backup, "
                  "and the optimum at that density",
              f"{'n':>5}  {'backup share':>12}  " + "".join(f"{a + ' (mm)':>10}" for a in task.axes)]
    for r in rows:
        lines.append(f"{r.n:>5}  {r.backup_share:>12.1%}  " + "".join(f"{v:>10.2f}" for v in r.optimum))
    limit = closed_form(task, reading.with_(backup="sum"))
    lines.append(f"{'dense':>5}  {'100.0%':>12}  " + "".join(f"{v:>10.2f}" for v in limit))
    return "\n".join(lines)


def trace_table(task: Task, trace: LiteralTrace, reading: Reading = DEFAULT, digits: int = 4,
                axes: Sequence[str] | None = None, floor: float = 1e-300) -> str:
    """What :func:`apbi_lite.literal.apbi_literal` did, call by call of PBViteration, in the
    order of Algorithm 1 (observation outside, horizon inside): alpha' (Algorithm 4),
    alpha = R + gamma alpha' (Algorithm 3), b and V = b alpha (Algorithm 2) for every sample,
    and V_hor[h] after the call (lines 8-10). ``axes`` keeps only those axes' calls;
    nonzero values below ``floor`` print as "<floor" (near the subnormal range, below
    2.2e-308, the last digits are platform noise; far above it they are still noise to a reader)."""
    width = digits + 8

    def number(x: float) -> str:
        return f"{x:>{width}.{digits - 1}e}" if x == 0 or abs(x) >= floor else f"{f'<{floor:.0e}':>{width}}"

    label = "sum_o V" if reading.observations == "sum" else "max_o V"
    lines = []
    for row in trace.rows:
        if axes is not None and row["axis"] not in axes:
            continue
        h, o, axis = row["h"], row["o"], row["axis"]
        a = task.axes.index(axis)
        nxt = f"from h={h - 1} ({task.axes[a + 1]})" if h > 1 else "(last horizon: nothing after it)"
        lines.append(f"h={h} ({axis}), observation o={o + 1}: alpha' = {row['alpha_next']:.{digits - 1}e} {nxt}")
        lines.append(f"  {'u (mm)':<16}" + "".join(f"{x:>{width}g}" for x in row["u"]))
        for name, key in (("R(u)", "R"), ("alpha(u)", "alpha"), (f"b_{o + 1}(u)", "b"), ("V(u)", "V"),
                          (label + " so far", "V_combined")):
            lines.append(f"  {name:<16}" + "".join(number(x) for x in row[key]))
        v_hor = row["V_hor"]
        lines.append(f"  V_hor[{h}] = {v_hor:.{digits - 1}e}" if v_hor >= 0 else f"  V_hor[{h}] = -1 (not set yet)")
    return "\n".join(lines)


def fusion_table(task: Task, reading: Reading = DEFAULT) -> str:
    """Per axis, the fused sensors' mean and sd (:func:`apbi_lite.exact.fusion`), APBI's
    continuous optimum, and how far it sits from the fused mean, in mm and in fused sds."""
    mean, sd = fusion(task, reading)
    optimum = closed_form(task, reading)
    lines = [f"{'axis':<5}{'fused mean':>11}{'fused sd':>10}{'APBI optimum':>14}{'APBI - fused':>14}{'in sd':>8}"]
    for a, m, s_, o in zip(task.axes, mean, sd, optimum):
        lines.append(f"{a:<5}{m:>11.2f}{s_:>10.2f}{o:>14.2f}{o - m:>+14.2f}{(o - m) / s_:>+8.2f}")
    return "\n".join(lines)


def main_sensor_table(task: Task, readings: Sequence[Reading], names: Sequence[str] | None = None,
                      shift: float = 1.0, density: float | None = None) -> str:
    """Per reading, how far each axis's optimum moves (mm) when the main sensor's interval
    on that axis moves by ``shift`` mm (:func:`apbi_lite.exact.main_sensor_response`), in
    the dense limit or at ``density`` samples per mm."""
    names = [r.label() for r in readings] if names is None else list(names)
    width = max(len(n) for n in names) + 2
    lines = [f"{'reading':<{width}}" + "".join(f"{a:>8}" for a in task.axes)]
    for name, r in zip(names, readings):
        moved = main_sensor_response(task, r, shift, density) * shift
        lines.append(f"{name:<{width}}" + "".join(f"{0.0 if abs(v) < 5e-5 else v:>8.3f}" for v in moved))
    return "\n".join(lines)
