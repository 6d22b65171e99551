"""The explorers in the static book, read in a real browser with no kernel and no network:
a control either works (it swaps in a figure drawn in advance) or is visibly disabled
with a caption saying the explorer needs a running kernel. The ``built_book`` and
``browser`` fixtures are in tests/conftest.py."""

import re

import nbformat
import pytest

from apbi_lite import book, widgets
from tests.test_book import open_page
from tests.test_widgets import pair

#: The pages whose explorer embeds a grid of figures, and the lists each offers.
GRID_PAGES = {"02_belief_reward_backup.html": ["sigma", "gamma", "n"],
              "05_sample_count_study.html": ["n", "seed"],
              "06_adaptive_sampling.html": ["scheme", "budget"]}
#: The pages whose explorer needs a kernel for every control.
KERNEL_PAGES = ["01_pomdp_primer.html", "03_apbi_step_by_step.html", "04_reading_the_paper.html"]


def figure_src(page, explorer):
    return explorer.locator("img.apbi-explorer-figure").get_attribute("src")


def test_every_list_of_a_grid_explorer_swaps_the_figure(built_book, browser):
    for name, lists in GRID_PAGES.items():
        page, problems = open_page(browser, built_book / name)
        explorer = page.locator(".apbi-explorer[data-grid]")
        assert explorer.count() == 1, name
        controls = explorer.locator("select[data-control]")
        assert [controls.nth(i).get_attribute("data-control") for i in range(controls.count())] == lists
        for i in range(controls.count()):
            control = controls.nth(i)
            assert control.is_enabled()
            start = control.evaluate("e => e.selectedIndex")
            before = figure_src(page, explorer)
            for option in range(control.evaluate("e => e.options.length")):
                if option == start:
                    continue
                control.select_option(index=option)
                after = figure_src(page, explorer)
                assert after != before, f"{name}: {lists[i]} option {option} left the figure as it was"
                loaded = explorer.locator("img.apbi-explorer-figure").evaluate(
                    "img => img.decode().then(() => img.naturalWidth)")
                assert loaded > 300
            control.select_option(index=start)
            assert figure_src(page, explorer) == before  # back to the figure it started with
        fixed = explorer.locator(".apbi-explorer-fixed input")
        assert all(fixed.nth(i).is_disabled() for i in range(fixed.count()))
        assert "greyed controls need a running kernel" in explorer.locator(".apbi-explorer-caption").inner_text()
        assert problems == [], f"{name}: {problems}"
        page.context.close()


def test_a_value_whose_figure_could_not_be_drawn_is_disabled(tmp_path, browser, monkeypatch):
    """A page made as the book makes one, of an explorer whose grid was given in the other
    order than its controls and that cannot draw width 3 above level 0: each list swaps in
    the figure for both lists' values, and offers only values that have a figure."""
    monkeypatch.setenv(widgets.GRID_ENV, "1")
    explorer = pair({"width": [1, 3], "level": [0.0, 1.0]})
    figures = explorer.grid_figures()
    data, metadata = explorer._repr_mimebundle_()
    nb = nbformat.v4.new_notebook(cells=[nbformat.v4.new_code_cell(
        "explorer", outputs=[nbformat.v4.new_output("display_data", data=data, metadata=metadata)])])
    body, _ = book.exporter().from_notebook_node(
        book.static_explorer_outputs(nb, book.BOOK_EXPLORER),
        resources={"book_nav": {"prev": None, "next": None, "notebook": "toy.ipynb"}, "metadata": {"name": "toy"}})
    book.copy_assets(tmp_path / "static")
    (tmp_path / "toy.html").write_text(body, encoding="utf-8")
    page, problems = open_page(browser, tmp_path / "toy.html")
    root = page.locator(".apbi-explorer[data-grid]")
    level, width = root.locator('select[data-control="level"]'), root.locator('select[data-control="width"]')

    def disabled(control):
        return control.evaluate("s => Array.from(s.options).map(o => o.disabled)")

    def shown():
        return root.locator("img.apbi-explorer-figure").get_attribute("src").removeprefix("data:image/png;base64,")

    assert disabled(level) == [False, False] and disabled(width) == [False, False] and shown() == figures["0|0"]
    width.select_option(index=1)  # width 3 at level 0
    assert shown() == figures["0|1"] and disabled(level) == [False, True]
    width.select_option(index=0)
    level.select_option(index=1)  # level 1 at width 1
    assert shown() == figures["1|0"] and disabled(width) == [False, True]
    assert problems == [], problems
    page.context.close()


def test_an_explorer_that_needs_a_kernel_shows_its_controls_disabled_and_says_so(built_book, browser):
    for name in KERNEL_PAGES:
        page, problems = open_page(browser, built_book / name)
        explorer = page.locator(".apbi-explorer")
        assert explorer.count() == 1 and page.locator(".apbi-explorer[data-grid]").count() == 0, name
        inputs = explorer.locator("input, select")
        assert inputs.count() >= 2 and all(inputs.nth(i).is_disabled() for i in range(inputs.count()))
        caption = explorer.locator(".apbi-explorer-caption").inner_text()
        assert "needs a running kernel" in caption and "make lab" in caption
        assert explorer.locator("img.apbi-explorer-figure").evaluate("img => img.naturalWidth") > 300
        assert problems == [], f"{name}: {problems}"
        page.context.close()


def test_no_page_shows_a_widget_error_and_explorer_labels_use_the_pages_font(book_pages):
    for name, opened in book_pages.items():
        if not name[:2].isdigit():
            continue
        assert "Error displaying widget" not in opened.text, name
        if opened.explorer:
            assert opened.fonts and opened.fonts[0] == opened.fonts[1], f"{name}: labels and prose in {opened.fonts}"


@pytest.mark.parametrize("name", sorted(GRID_PAGES))
def test_a_pages_precomputed_figures_stay_within_a_megabyte(built_book, name):
    html = (built_book / name).read_text()
    figures = re.findall(r'<script[^>]*apbi-explorer-figures[^>]*>(.*?)</script>', html)
    assert figures and sum(map(len, figures)) <= 1_000_000
