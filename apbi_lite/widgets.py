"""Explorers: controls above a figure that redraws in place (ipywidgets and matplotlib,
imported only when one is made).

Every notebook's explorer is one :class:`Explorer`: a matplotlib figure drawn once, an
``update(fig, **values)`` that changes its artists for new control values, and the
controls. A change of a control calls ``update`` on the same figure and shows it as a PNG
in an Image widget: no figure is rebuilt, no output is replaced. Sliders redraw on release
(``continuous_update=False``). Bad values (an :class:`~apbi_lite.errors.InputError` from
``update``) become one line under the controls, and the figure keeps its last state.

Where no kernel runs, the explorer's output carries static versions beside the widget
view: ``image/png``, its first figure (what a committed notebook keeps, see
:func:`apbi_lite.book.static_explorer_outputs`), and ``text/html``, what the static book
shows. In the book, an explorer given a ``grid`` (a few values of a few controls) embeds
its figure for every combination, and the page's script swaps them as the reader picks
values (a value whose figure could not be drawn is disabled); its other controls, and
every control of an explorer without a grid, show disabled, with a caption saying the
explorer needs a running kernel. The grid is drawn
only when :data:`GRID_ENV` is set (the book sets it): a kernel in JupyterLab skips it.
"""

from __future__ import annotations

import base64
import html
import io
import itertools
import json
import os
from collections.abc import Callable, Mapping, Sequence
from typing import Any

from .errors import InputError

#: Set to "1" in the kernel's environment to draw an explorer's grid of figures (the book does).
GRID_ENV = "APBI_LITE_EXPLORER_GRID"
#: The output metadata key that marks an explorer's output.
METADATA_KEY = "apbi_lite"
#: The mimetypes of an explorer's output.
WIDGET_VIEW = "application/vnd.jupyter.widget-view+json"
#: Colours and resolution of a grid figure: line plots need few colours, and a palette
#: PNG at 72 dpi is about a sixth of the live figure's size.
GRID_COLOURS = 64
GRID_DPI = 72
#: What the book says under controls it cannot move.
NEEDS_KERNEL = ("This explorer needs a running kernel: open the notebook with <code>make lab</code> "
                "to move its controls.")
GRID_CAPTION = ("Without a kernel this page swaps in figures drawn in advance for the values in the lists; "
                "the greyed controls need a running kernel (<code>make lab</code>).")


def slider(description: str, value: float, low: float, high: float, step: float, **kwargs):
    """A float slider that redraws on release."""
    import ipywidgets as w

    return w.FloatSlider(value=value, min=low, max=high, step=step, description=description,
                         continuous_update=False, style={"description_width": "initial"}, **kwargs)


def int_slider(description: str, value: int, low: int, high: int, step: int = 1, **kwargs):
    """An integer slider that redraws on release."""
    import ipywidgets as w

    return w.IntSlider(value=value, min=low, max=high, step=step, description=description,
                       continuous_update=False, style={"description_width": "initial"}, **kwargs)


def dropdown(description: str, options: Sequence[Any], value: Any):
    """A choice among a few options (a string or a number each)."""
    import ipywidgets as w

    return w.Dropdown(options=list(options), value=value, description=description,
                      style={"description_width": "initial"})


def _canvas(fig):
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    return fig.canvas if isinstance(fig.canvas, FigureCanvasAgg) else FigureCanvasAgg(fig)


def encode(canvas, colours: int | None = None, fast: bool = False) -> bytes:
    """What an Agg canvas last drew, as PNG: with ``fast``, light compression (a live
    redraw); with ``colours``, a palette of that many (the book's grid, where size counts)."""
    from PIL import Image

    image = Image.frombuffer("RGBA", canvas.get_width_height(physical=True), canvas.buffer_rgba())
    buffer = io.BytesIO()
    if colours is None:
        image.convert("RGB").save(buffer, format="png", compress_level=1 if fast else 6)
    else:
        image.convert("RGB").quantize(colours).save(buffer, format="png", optimize=True)
    return buffer.getvalue()


def png(fig, colours: int | None = None, fast: bool = False, dpi: float | None = None) -> bytes:
    """The whole figure drawn (Agg) at its own size, at its dpi or ``dpi``, as PNG (see
    :func:`encode`)."""
    canvas = _canvas(fig)
    own = fig.dpi
    fig.dpi = dpi or own
    try:
        canvas.draw()
        return encode(canvas, colours, fast)
    finally:
        fig.dpi = own


def _text(value: Any) -> str:
    if isinstance(value, float):
        return f"{value:g}"
    if isinstance(value, tuple):
        return " to ".join(_text(v) for v in value)
    return str(value)


def fixed_control(label: str, value: Any) -> str:
    """A control as the static book shows it when it cannot act: disabled, at its value."""
    return (f'<label class="apbi-explorer-fixed">{html.escape(label)} <input type="text" disabled '
            f'value="{html.escape(_text(value))}"></label>')


def static_markup(rows: list[str], caption: str, alt: str, picture: str, after: str = "",
                  grid: bool = False) -> str:
    """The static book's markup of an explorer: its controls (``rows``), the caption, the
    figure (``picture``, base64 PNG) and what follows it (``after``); ``grid`` marks an
    explorer whose lists swap figures (the book's script looks for it)."""
    return (f'<div class="apbi-explorer"{" data-grid" if grid else ""}>'
            f'<div class="apbi-explorer-controls">{"".join(rows)}</div>'
            f'<p class="apbi-explorer-caption">{caption}</p>'
            f'<img class="apbi-explorer-figure" alt="{html.escape(alt)}" src="data:image/png;base64,{picture}">'
            f"{after}</div>")


class Explorer:
    """Controls above a figure, redrawn in place by ``update(fig, **values)``.

    ``fig`` is already drawn for the controls' values; ``controls`` maps each keyword of
    ``update`` to its widget; ``grid`` maps some of them to the few values the static book
    embeds a figure for (each control's own value among them).

    ``update`` returns the artists it changed, or None when it redrew more than it can
    name (cleared axes, new limits). Given the artists, the explorer blits: the rest of
    the figure (axes, ticks, legends) is drawn once and kept as a background, and each
    redraw draws only those artists over it.
    """

    def __init__(self, fig, update: Callable[..., Sequence[Any] | None], controls: Mapping[str, Any],
                 grid: Mapping[str, Sequence[Any]] | None = None, title: str = "explorer"):
        import ipywidgets as w
        import matplotlib.pyplot as plt

        plt.close(fig)  # drawn only through this explorer, not again by the inline backend at the cell's end
        self.fig, self.update, self.controls, self.title = fig, update, dict(controls), title
        grid = grid or {}
        for name, values in grid.items():
            if name not in self.controls or self.controls[name].value not in values:
                raise InputError("grid", f"{name!r} must be a control and hold its value {self.value(name)!r}")
        # in the controls' order, the order of the lists on the page: a figure's key (the
        # values' indices joined) means the same here and in the page's script
        self.grid = {name: list(grid[name]) for name in self.controls if name in grid}
        self.first = png(fig)
        # the layout is worked out once, for the first figure: redoing it (constrained or
        # tight) on every redraw would cost more than the drawing
        fig.set_layout_engine("none")
        self.moving: list[Any] = []  # the artists left out of the background, drawn on every redraw
        self.background: Any = None
        self.changed: Sequence[Any] | None = None  # what the last update changed
        self.last_named: list[int] = []  # the ids of the artists the update before named, drawn whole
        self.image = w.Image(value=self.first, format="png", layout=w.Layout(max_width="100%"))
        self.message = w.HTML(value="")
        self.view = w.VBox([w.HBox(list(self.controls.values()), layout=w.Layout(flex_flow="row wrap")),
                            self.message, self.image])
        for control in self.controls.values():
            control.observe(lambda _: self.redraw(), names="value")

    def value(self, name: str) -> Any:
        """The value of the control ``name``, None if there is no such control."""
        return self.controls[name].value if name in self.controls else None

    def values(self) -> dict[str, Any]:
        """Every control's value, by the keyword of ``update`` it is given as."""
        return {name: control.value for name, control in self.controls.items()}

    def draw(self, **values: Any) -> bool:
        """Update the figure for ``values``; an InputError becomes the one-line message."""
        try:
            self.changed = self.update(self.fig, **values)
        except InputError as error:
            self.message.value = f'<span style="color: #b00">cannot draw: {html.escape(str(error))}</span>'
            return False
        self.message.value = ""
        return True

    def still(self) -> None:
        """Every artist back in the background: the next figure is drawn whole."""
        for artist in self.moving:
            artist.set_animated(False)
        self.moving, self.background = [], None

    def render(self) -> bytes:
        """The figure as it now is, as PNG: blitted over the background when the last
        update named what it changed and the same artists as the update before (the
        background is made when they first repeat), whole otherwise."""
        if self.changed is None:
            self.still()
            return png(self.fig, fast=True)
        canvas = _canvas(self.fig)
        changed = list(self.changed)
        named = [id(a) for a in changed]
        if self.background is None or named != [id(a) for a in self.moving]:
            self.still()
            if named != self.last_named:  # new artists (an update that makes its own): a background would not pay
                self.last_named = named
                return png(self.fig, fast=True)
            for artist in changed:
                artist.set_animated(True)
            self.moving = changed
            canvas.draw()  # everything but the moving artists
            self.background = canvas.copy_from_bbox(self.fig.bbox)
        else:
            canvas.restore_region(self.background)
        for artist in changed:
            self.fig.draw_artist(artist)
        return encode(canvas, fast=True)

    def redraw(self) -> None:
        """What a change of a control does: the figure updated for the controls' values, shown."""
        if self.draw(**self.values()):
            self.image.value = self.render()

    def grid_figures(self) -> dict[str, str]:
        """Every combination of the grid's values (the other controls as they are) drawn,
        as base64 PNGs keyed by the values' indices joined with "|" (in the grid's order,
        the controls'); a combination that cannot be drawn has no figure, and the page
        disables the values that would pick it. The figure is left as the controls say."""
        names = list(self.grid)
        figures = {}
        self.still()  # drawn whole, at the grid's resolution
        for indices in itertools.product(*(range(len(self.grid[n])) for n in names)):
            values = {**self.values(), **{n: self.grid[n][i] for n, i in zip(names, indices)}}
            if self.draw(**values):
                drawn = png(self.fig, GRID_COLOURS, dpi=GRID_DPI)
                figures["|".join(map(str, indices))] = base64.b64encode(drawn).decode()
        self.draw(**self.values())
        return figures

    def static_html(self, with_grid: bool) -> str:
        """The explorer as the static book shows it: the grid's controls as lists that swap
        figures (``with_grid``), every other control disabled, and a caption."""
        rows = []
        for name, control in self.controls.items():
            if with_grid and name in self.grid:
                label = html.escape(control.description or name)
                options = "".join(f'<option{" selected" if v == control.value else ""}>{html.escape(_text(v))}</option>'
                                  for v in self.grid[name])
                rows.append(f'<label>{label} <select data-control="{html.escape(name)}">{options}</select></label>')
            else:
                rows.append(fixed_control(control.description or name, control.value))
        figures = self.grid_figures() if with_grid and self.grid else {}
        caption = GRID_CAPTION if figures else NEEDS_KERNEL
        data = (f'<script type="application/json" class="apbi-explorer-figures">{json.dumps(figures)}</script>'
                if figures else "")
        # with a grid, the figure shown first is the grid's own for the controls' values, so
        # that picking a value swaps a figure of the same size
        start = "|".join(str(self.grid[n].index(self.controls[n].value)) for n in self.grid)
        src = figures.get(start) or base64.b64encode(self.first).decode()
        return static_markup(rows, caption, self.title, src, after=data, grid=bool(figures))

    def _repr_mimebundle_(self, include=None, exclude=None):
        data = dict(self.view._repr_mimebundle_(include=include, exclude=exclude) or {})
        data["image/png"] = base64.b64encode(self.first).decode()
        data["text/html"] = self.static_html(with_grid=os.environ.get(GRID_ENV) == "1")
        data["text/plain"] = f"{self.title} (controls: {', '.join(self.controls)}; run the notebook to move them)"
        return data, {METADATA_KEY: {"explorer": self.title}}
