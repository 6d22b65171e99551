"""nbval on the book's runs (a pytest plugin, loaded by pyproject.toml's ``-p``).

Every notebook under notebooks/ is checked cell by cell as ``nbval --nbval-lax`` checks it:
a cell whose run raised fails, and a cell marked ``# NBVAL_CHECK_OUTPUT`` must show what the
committed notebook shows, compared by nbval's own rules (its stream coalescing, the
mimetypes it skips, its diff). The outputs are not those of a kernel of nbval's own but of
the run the book made of the notebook (tests/conftest.py's ``the_book``, through the book's
jupyter-cache), so that a test session executes each notebook once for both. nbval itself
(``--nbval-lax``) still runs the notebooks the old way when asked.
"""

from __future__ import annotations

from pathlib import Path

import pytest
from nbval.plugin import IPyNbCell, IPyNbFile, coalesce_streams

NOTEBOOKS = Path(__file__).resolve().parents[1] / "notebooks"


def pytest_collect_file(file_path: Path, parent: pytest.Collector):
    option = parent.config.option
    if file_path.suffix == ".ipynb" and file_path.parent == NOTEBOOKS and not (option.nbval or option.nbval_lax):
        return BookRunFile.from_parent(parent, path=file_path)
    return None


class BookRunFile(IPyNbFile):
    """A notebook whose cells are checked against the book's run of it."""

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self.compare_outputs = False  # as --nbval-lax: only the cells marked NBVAL_CHECK_OUTPUT
        self.run_cells: list = []

    def collect(self):
        for cell in super().collect():
            yield BookRunCell.from_parent(self, name=cell.name, cell_num=cell.cell_num, cell=cell.cell,
                                          options=cell.options)

    def book_run(self):
        """The run of this notebook its cells are checked against: the book's."""
        from tests.conftest import book_run

        return book_run(self.path)

    def setup(self):
        self.run_cells = [c for c in self.book_run().cells if c.cell_type == "code"]
        self.setup_sanitize_files()

    def teardown(self):
        pass  # no kernel of nbval's own to stop


class BookRunCell(IPyNbCell):
    """A code cell: nbval's checks of its outputs in the book's run."""

    def runtest(self):
        if self.options["skip"]:
            pytest.skip()
        ran = self.parent.run_cells[self.cell_num]
        assert ran.source == self.cell.source, "the book ran another version of this cell"
        outputs = coalesce_streams(ran.outputs)
        errors = [o for o in outputs if o.output_type == "error"]
        if errors and not self.options["check_exception"]:
            self.raise_cell_error("Cell execution caused an exception", "\n".join(errors[0].traceback))
        if self.options["check"] and self.cell.execution_count is not None:
            if not self.compare_outputs(outputs, coalesce_streams(self.cell.outputs)):
                self.raise_cell_error("Cell outputs differ", "\n".join(self.comparison_traceback))
