"""Interactive controls for the notebooks (ipywidgets, imported only when used).

Sliders redraw once on release (``continuous_update=False``), not on every pixel.
``explorer`` wires controls to a drawing function; in the static book the controls and
the figure show in their executed state.
"""

from __future__ import annotations

from collections.abc import Callable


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


def explorer(draw: Callable[..., None], **controls):
    """Controls above the output of ``draw(**values)``, redrawn whenever a control changes.

    ``draw`` makes its figure with matplotlib and shows it (``plt.show()``).
    """
    import ipywidgets as w

    out = w.interactive_output(draw, controls)
    return w.VBox([w.HBox(list(controls.values()), layout=w.Layout(flex_flow="row wrap")), out])
