"""The explorers (apbi_lite.widgets.Explorer and one per notebook 01-06): a redraw
updates the same figure, a blitted redraw is the figure drawn whole, pixel for pixel, bad
values are one line under the controls, and the output carries the static versions a
committed notebook and the book show (tests/test_book_explorers.py reads the book)."""

import base64
import io
import json
import re
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import nbformat  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
from PIL import Image  # noqa: E402

from apbi_lite import book, widgets  # noqa: E402
from apbi_lite.adaptive.plots import rounds_explorer  # noqa: E402
from apbi_lite.convergence.plots import reading_explorer, sample_explorer  # noqa: E402
from apbi_lite.errors import InputError  # noqa: E402
from apbi_lite.exact import closed_form  # noqa: E402
from apbi_lite.primer.model import belief_update, tiger  # noqa: E402
from apbi_lite.primer.plots import alpha_belief_explorer  # noqa: E402
from apbi_lite.primer.value_iteration import exact_horizons  # noqa: E402
from apbi_lite.readings import DEFAULT  # noqa: E402
from apbi_lite.task import paper_task  # noqa: E402
from apbi_lite.walkthrough.plots import belief_reward_value_explorer, policy_tree_explorer  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
TIGER = tiger(0.95)
STEPS = exact_horizons(TIGER, 4)

#: Each notebook's explorer and a change of one of its controls.
EXPLORERS = {
    "01": (lambda: alpha_belief_explorer(TIGER, STEPS), "belief", 0.2),
    "02": (lambda: belief_reward_value_explorer(paper_task(), "x", n=150), "gamma", 0.0),
    "03": (lambda: policy_tree_explorer(paper_task(), n=6, seed=58), "seed", 3),
    "04": (lambda: reading_explorer(paper_task()), "backup", "mean"),
    "05": (lambda: sample_explorer(paper_task()), "n", 300),
    "06": (lambda: rounds_explorer(), "budget", 50),
}


def pixels(png: bytes) -> np.ndarray:
    return np.asarray(Image.open(io.BytesIO(png)).convert("RGB"))


def whole(explorer) -> np.ndarray:
    """The explorer's figure drawn whole, as it is now, with the artists it blits drawn
    last and in its order, as a blit draws them over the background."""
    for k, artist in enumerate(explorer.moving):
        artist.set_zorder(100 + k)
    explorer.still()
    return pixels(widgets.png(explorer.fig))


def same_picture(a: np.ndarray, b: np.ndarray) -> bool:
    """Two pictures of one size whose every channel value is within 1 of the other's (as
    ``pytest.approx(abs=1)``, which compares a million pixels one by one in Python)."""
    return a.shape == b.shape and int(np.abs(a.astype(np.int16) - b).max()) <= 1


def differ(a: np.ndarray, b: np.ndarray) -> float:
    """The share of pixels that differ between two pictures of one size."""
    assert a.shape == b.shape
    return float(np.any(a != b, axis=-1).mean())


@pytest.mark.parametrize("notebook", sorted(EXPLORERS))
def test_a_redraw_updates_the_same_figure_and_equals_it_drawn_whole(notebook):
    make, name, value = EXPLORERS[notebook]
    explorer = make()
    fig, axes = explorer.fig, list(explorer.fig.axes)
    assert all(not getattr(c, "continuous_update", False) for c in explorer.controls.values())  # on release
    explorer.controls[name].value = value
    assert explorer.message.value == ""
    assert explorer.fig is fig and explorer.fig.axes == axes  # the figure kept, not rebuilt
    shown = pixels(explorer.image.value)
    assert shown.shape == pixels(explorer.first).shape
    assert differ(shown, pixels(explorer.first)) > 0.002, "the figure did not change"
    assert same_picture(whole(explorer), shown)  # blitted or whole: the same picture
    plt.close(fig)


@pytest.mark.parametrize("notebook", ["01", "04", "05", "06"])
def test_a_second_redraw_draws_only_the_changed_artists(notebook, monkeypatch):
    make, name, value = EXPLORERS[notebook]
    explorer = make()
    initial = explorer.controls[name].value
    explorer.controls[name].value = value  # drawn whole: the artists it names are new to the explorer
    explorer.controls[name].value = initial  # the same artists again: the background is drawn
    draws = []
    monkeypatch.setattr(explorer.fig.canvas, "draw", lambda *a, **k: draws.append(1))
    explorer.controls[name].value = value
    assert draws == []  # nothing drawn whole: only the changed artists, over the background
    shown = pixels(explorer.image.value)
    monkeypatch.undo()
    assert same_picture(whole(explorer), shown)
    plt.close(explorer.fig)


def toy(grid=None):
    """An explorer of one slider whose update refuses negative values, as InputError."""
    fig, ax = plt.subplots(figsize=(3, 2))
    line, = ax.plot([0, 1], [0, 0])
    ax.set_ylim(-3, 3)

    def update(fig, level: float):
        if level < 0:
            raise InputError("level", f"must be at least 0, got {level:g}")
        line.set_ydata([level, level])
        return [line]

    return widgets.Explorer(fig, update, {"level": widgets.slider("level", 0.0, -2.0, 2.0, 0.5)}, grid, title="toy")


def test_a_bad_value_is_one_line_and_the_figure_stays():
    explorer = toy()
    explorer.controls["level"].value = 1.0
    before = explorer.image.value
    explorer.controls["level"].value = -1.0  # no exception reaches the caller
    text = re.sub("<[^>]+>", "", explorer.message.value)
    assert text == "cannot draw: level: must be at least 0, got -1" and "\n" not in text
    assert explorer.image.value == before
    explorer.controls["level"].value = 2.0
    assert explorer.message.value == "" and explorer.image.value != before


def test_a_grid_must_hold_each_controls_value():
    with pytest.raises(InputError, match="grid"):
        toy(grid={"level": [1.0, 2.0]})
    with pytest.raises(InputError, match="grid"):
        toy(grid={"other": [0.0]})


def test_the_output_carries_the_static_figure_and_the_disabled_controls(monkeypatch):
    monkeypatch.delenv(widgets.GRID_ENV, raising=False)
    explorer = toy(grid={"level": [0.0, 1.0, 2.0]})
    data, metadata = explorer._repr_mimebundle_()
    assert widgets.WIDGET_VIEW in data and metadata == {widgets.METADATA_KEY: {"explorer": "toy"}}
    assert base64.b64decode(data["image/png"]) == explorer.first
    page = data["text/html"]
    assert "data-grid" not in page and "<select" not in page  # no grid outside the book
    assert re.search(r'<input type="text" disabled value="0"', page) and "needs a running kernel" in page


def test_in_the_book_the_grid_is_drawn_for_every_combination(monkeypatch):
    monkeypatch.setenv(widgets.GRID_ENV, "1")
    explorer = toy(grid={"level": [0.0, 1.0, 2.0]})
    page = explorer._repr_mimebundle_()[0]["text/html"]
    assert "data-grid" in page and '<select data-control="level">' in page
    assert "<option selected>0</option>" in page
    figures = json.loads(re.search(r'class="apbi-explorer-figures">(.*?)</script>', page).group(1))
    assert sorted(figures) == ["0", "1", "2"]
    assert f'src="data:image/png;base64,{figures["0"]}"' in page  # shown first: the grid's figure for the value
    drawn = [pixels(base64.b64decode(figures[k])) for k in ("0", "1", "2")]
    assert not np.array_equal(drawn[0], drawn[2])
    assert explorer.controls["level"].value == 0.0  # left as the controls say


def pair(grid):
    """An explorer of two controls, a level and a width, that cannot draw a width of 3 above level 0."""
    fig, ax = plt.subplots(figsize=(3, 2))
    line, = ax.plot([0, 1], [0, 0])
    ax.set_ylim(-3, 3)

    def update(fig, level: float, width: int):
        if width == 3 and level > 0:
            raise InputError("width", "3 is not drawn above level 0")
        line.set_ydata([level, level])
        line.set_linewidth(width)
        return [line]

    controls = {"level": widgets.slider("level", 0.0, -2.0, 2.0, 0.5),
                "width": widgets.dropdown("width", [1, 2, 3, 4], 1)}
    return widgets.Explorer(fig, update, controls, grid, title="pair")


def test_the_grid_follows_the_controls_order_whatever_order_it_is_given_in():
    """A figure's key is read by the page in the order of its lists, the controls' order:
    a grid given the other way round is keyed the same."""
    explorer = pair({"width": [1, 2, 4], "level": [0.0, 1.0]})
    assert list(explorer.grid) == ["level", "width"]
    figures = explorer.grid_figures()
    reference = pair({"level": [0.0, 1.0], "width": [1, 2, 4]})
    assert figures == reference.grid_figures()
    explorer.controls["level"].value, explorer.controls["width"].value = 1.0, 4
    explorer.still()
    expected = widgets.png(explorer.fig, widgets.GRID_COLOURS, dpi=widgets.GRID_DPI)
    np.testing.assert_array_equal(pixels(base64.b64decode(figures["1|2"])), pixels(expected))
    html = explorer.static_html(with_grid=True)
    assert html.index('data-control="level"') < html.index('data-control="width"')
    plt.close(explorer.fig), plt.close(reference.fig)


def test_a_combination_that_cannot_be_drawn_has_no_figure():
    explorer = pair({"level": [0.0, 1.0], "width": [1, 3]})
    assert sorted(explorer.grid_figures()) == ["0|0", "0|1", "1|0"]
    assert explorer.message.value == ""  # left as the controls say, drawn
    plt.close(explorer.fig)


def test_the_grid_figures_are_the_explorers_own(monkeypatch):
    """The book's figure for a grid value is the live explorer's figure for that value
    (at the grid's resolution and palette)."""
    explorer = sample_explorer(paper_task())
    figures = explorer.grid_figures()
    key = f"{explorer.grid['n'].index(300)}|{explorer.grid['seed'].index(324)}"
    explorer.controls["n"].value, explorer.controls["seed"].value = 300, 324
    explorer.still()
    expected = widgets.png(explorer.fig, widgets.GRID_COLOURS, dpi=widgets.GRID_DPI)
    np.testing.assert_array_equal(pixels(base64.b64decode(figures[key])), pixels(expected))
    assert "300 samples, seed 324" in explorer.fig.get_suptitle()
    plt.close(explorer.fig)


def test_the_tiger_explorer_chooses_the_best_vectors_action_and_moves_the_belief_by_bayes():
    explorer = alpha_belief_explorer(TIGER, STEPS)
    for horizon, b in ((1, 0.05), (1, 0.15), (4, 0.5), (2, 0.97)):
        explorer.controls["horizon"].value, explorer.controls["belief"].value = horizon, b
        alphas, actions = STEPS[horizon - 1]
        belief = np.array([b, 1 - b])
        chosen = int(actions[np.argmax(alphas @ belief)])
        left, right = explorer.fig.axes
        assert left.get_title().endswith(f"choose {TIGER.actions[chosen]}")
        shown = [line.get_gid() for line in left.lines if line.get_visible() and (line.get_gid() or "").startswith("h")]
        assert set(shown) == {f"horizon {horizon}"}
        for o, marker in enumerate(right.lines[2:]):
            np.testing.assert_allclose(np.ravel(marker.get_data()), belief_update(TIGER, belief, chosen, o))
    plt.close(explorer.fig)


def test_the_reading_explorer_marks_the_closed_form_optimum():
    explorer = reading_explorer(paper_task())
    explorer.controls["backup"].value = "mean"
    expected = closed_form(paper_task(), DEFAULT.with_(backup="mean"))
    for ax, x in zip(explorer.fig.axes, expected):
        assert ax.lines[3].get_xdata()[0] == pytest.approx(x)
    assert "not the paper's optimum" in explorer.fig.get_suptitle()
    explorer.controls["backup"].value = "sum"
    assert explorer.fig.get_suptitle().endswith("(37, 43, 40) mm, the paper's optimum")
    plt.close(explorer.fig)


def test_the_rounds_explorer_stars_the_best_point_it_evaluated():
    explorer = rounds_explorer()
    explorer.controls["task"].value = "two-peak"
    explorer.controls["axis"].value = "x"
    top = explorer.fig.axes[0]
    points = top.collections[0].get_offsets()
    assert len(points) == 30
    star = top.lines[1].get_xdata()[0]
    assert star in points[:, 0] and f"pick {star:.2f} mm" in top.get_title()
    plt.close(explorer.fig)


def committed():
    return [(p, nbformat.read(p, as_version=4)) for p in sorted((ROOT / "notebooks").glob("[0-9][0-9]_*.ipynb"))]


@pytest.mark.parametrize("path, nb", committed(), ids=lambda v: getattr(v, "name", ""))
def test_committed_notebooks_show_a_static_figure_for_each_explorer(path, nb):
    """What a code host and JupyterLab show before a run: a widget view with no saved
    state is "Error displaying widget: model not found", so none is committed; each
    explorer's output is its first figure."""
    outputs = [o for c in nb.cells if c.cell_type == "code" for o in c.outputs]
    assert not [o for o in outputs if widgets.WIDGET_VIEW in o.get("data", {})], "a widget view with no state"
    explorers = [o for o in outputs if widgets.METADATA_KEY in o.get("metadata", {})]
    if path.name[:2] in EXPLORERS:
        assert explorers, f"{path.name} has no explorer"
    for output in explorers:
        assert set(output.data) == set(book.COMMITTED_EXPLORER)
        assert Image.open(io.BytesIO(base64.b64decode(output.data["image/png"]))).size[0] > 300


def test_the_book_keeps_an_explorers_html_and_drops_the_state_nothing_shows():
    view = {"model_id": "aa11", "version_major": 2, "version_minor": 0}
    explorer = nbformat.v4.new_output("display_data", data={widgets.WIDGET_VIEW: view, "text/html": "<div/>",
                                                            "image/png": "iVBORw0=", "text/plain": "toy"},
                                      metadata={widgets.METADATA_KEY: {"explorer": "toy"}})
    other = nbformat.v4.new_output("display_data", data={widgets.WIDGET_VIEW: {**view, "model_id": "bb22"},
                                                         "text/plain": "slider"})
    nb = nbformat.v4.new_notebook(cells=[nbformat.v4.new_code_cell("x", outputs=[explorer, other])])
    state = {"aa11": {"state": {"children": ["IPY_MODEL_cc33"]}}, "cc33": {"state": {}},
             "bb22": {"state": {"layout": "IPY_MODEL_dd44"}}, "dd44": {"state": {}}}
    nb.metadata["widgets"] = {"application/vnd.jupyter.widget-state+json": {"state": state}}
    book.prune_widget_state(book.static_explorer_outputs(nb, book.BOOK_EXPLORER))
    assert set(nb.cells[0].outputs[0].data) == {"text/html", "text/plain"}
    assert widgets.WIDGET_VIEW in nb.cells[0].outputs[1].data  # not an explorer: left alone
    assert sorted(nb.metadata.widgets["application/vnd.jupyter.widget-state+json"]["state"]) == ["bb22", "dd44"]
    nb.cells[0].outputs.pop()
    book.prune_widget_state(nb)
    assert "widgets" not in nb.metadata


def test_same_picture_allows_one_level_per_channel_and_no_more():
    a = np.zeros((4, 4, 3), dtype=np.uint8)
    b = a.copy()
    b[1, 2, 0] = 1
    assert same_picture(a, b) and same_picture(b, a)
    b[1, 2, 0] = 2
    assert not same_picture(a, b) and not same_picture(a, a[:3])
