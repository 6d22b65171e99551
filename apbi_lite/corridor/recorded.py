"""Recorded runs of the corridor at the command line's default settings, too slow for
notebook 08's budget (about 20 s each), so that the notebook can print them.

:data:`DEFAULT_RUN` is what ``apbi-lite corridor --json`` printed at its defaults
(:class:`~apbi_lite.corridor.compare.Settings`); ``tests/corridor/test_compare.py`` solves
the default again and checks every field but the times against it. The times are those
of the recording machine, under load from other work. :data:`DEFAULT_COMPONENTS_STUDY`
is :func:`~apbi_lite.corridor.compare.components_study` at the same settings (the same
beliefs and draws: each row is ``apbi-lite corridor --components K``), and
:data:`DEFAULT_GRID_STUDY` :func:`~apbi_lite.corridor.compare.grid_study` there (each row
``apbi-lite corridor --grid-points N``); their K = 20 and 400-point rows are the default run's.
:data:`DEFAULT_OPEN_GRIDS` is :func:`~apbi_lite.corridor.compare.open_grid_values` at the
defaults: the discrete solver without walls (10 units past each), and also losing value
where the observations do not cover the states, as the continuous backup does.
"""

from __future__ import annotations

from typing import Any

from .compare import StudyRow

DEFAULT_RUN: dict[str, Any] = {
    "beliefs": 200,
    "components": 20,
    "iterations": 100,
    "seed": 0,
    "grid_points": 400,
    "runs": 100,
    "steps": 30,
    "value_start": 0.8652712330956194,
    "discrete_value_start": 1.9121325161504905,
    "value_mean": 1.25994379762934,
    "value_ci": [1.2250056351961034, 1.2948819600625765],
    "discrete_value_mean": 2.559250119558948,
    "discrete_value_ci": [2.482445091841942, 2.6360551472759544],
    "value_correlation": 0.9888316703790521,
    "return_mean": 1.6231646864266462,
    "return_ci": [1.4722162066425615, 1.774113166210731],
    "discrete_return_mean": 1.5483911208797556,
    "discrete_return_ci": [1.3923207254831795, 1.7044615162763317],
    "random_return_mean": -1.6632583419967113,
    "random_return_ci": [-2.0377546407655207, -1.2887620432279019],
    "alphas": 79,
    "discrete_alphas": 44,
    "inner_product_max_error": 3.3003643931457156e-14,
    "solve_s": 14.906686099000126,
    "discrete_solve_s": 1.181163756999922,
    "wall_s": 23.13473463599985,
}

DEFAULT_COMPONENTS_STUDY = [
    StudyRow(9, 0.6073778473200584, 0.955760924270746, 0.1639787081418453, (0.005608896320088708, 0.32234851996360186),
             5.687231733000317),
    StudyRow(DEFAULT_RUN["components"], DEFAULT_RUN["value_start"], DEFAULT_RUN["value_mean"],
             DEFAULT_RUN["return_mean"], (DEFAULT_RUN["return_ci"][0], DEFAULT_RUN["return_ci"][1]),
             DEFAULT_RUN["solve_s"]),
    StudyRow(30, 1.0182032102267407, 1.527057576815, 1.5749525975069278, (1.4317617484256469, 1.7181434465882088),
             18.92571954799996),
    StudyRow(40, 1.5430150632960236, 2.192373251288785, 1.5142894658646122, (1.3674435913731133, 1.661135340356111),
             23.041847138999856),
]

DEFAULT_GRID_STUDY = [
    StudyRow(100, 1.9754799212124206, 2.6195136243905144, 1.5705970218555905, (1.4157287609951377, 1.7254652827160433),
             0.2867912779997823),
    StudyRow(200, 1.9576667710250375, 2.6058695616691505, 1.5758297061194495, (1.4213081769696836, 1.7303512352692154),
             0.48555969900007767),
    StudyRow(DEFAULT_RUN["grid_points"], DEFAULT_RUN["discrete_value_start"], DEFAULT_RUN["discrete_value_mean"],
             DEFAULT_RUN["discrete_return_mean"],
             (DEFAULT_RUN["discrete_return_ci"][0], DEFAULT_RUN["discrete_return_ci"][1]),
             DEFAULT_RUN["discrete_solve_s"]),
    StudyRow(800, 1.9182718430427248, 2.560658643312816, 1.5440680768823238, (1.3866628018878533, 1.7014733518767944),
             3.376057049999872),
]

#: (margin past each wall, leak, value at the start belief, mean value over the beliefs).
DEFAULT_OPEN_GRIDS = [
    (0.0, False, 1.9121325161504896, 2.5592501195589477),
    (10.0, False, 1.9337164783929908, 2.624529635603572),
    (10.0, True, 1.7735032224322291, 2.5539985360876933),
]
