"""tests/nbval_book.py, nbval on the book's runs, can fail: a run of a notebook is handed to
its cells in place of the book's (a subclass that reads it from a file), and a checked cell
whose output differs from the committed one, or a cell whose run raised, fails, while
unchecked cells and matching outputs pass."""

import nbformat
import pytest
from nbformat.v4 import new_code_cell, new_notebook, new_output

pytest_plugins = ["pytester"]

KERNEL = {"kernelspec": {"name": "python3", "display_name": "Python 3", "language": "python"}}


def notebook(*cells) -> nbformat.NotebookNode:
    """A notebook of ``(source, printed)`` cells, each as if executed, printing ``printed``."""
    made = []
    for n, (source, printed) in enumerate(cells, start=1):
        cell = new_code_cell(source, execution_count=n)
        cell.outputs = [new_output("stream", name="stdout", text=printed)] if printed else []
        made.append(cell)
    return new_notebook(cells=made, metadata=KERNEL)


@pytest.fixture
def run_checks(pytester):
    """Check a committed notebook against a given run of it, as ``make test`` does; the outcomes."""
    pytester.makeconftest('''
import nbformat
from tests.nbval_book import BookRunFile


class GivenRun(BookRunFile):
    def book_run(self):
        return nbformat.read(self.path.with_suffix(".ran"), as_version=4)


def pytest_collect_file(file_path, parent):
    return GivenRun.from_parent(parent, path=file_path) if file_path.suffix == ".ipynb" else None
''')

    def check(committed: nbformat.NotebookNode, ran: nbformat.NotebookNode):
        nbformat.write(committed, pytester.path / "01_x.ipynb")
        nbformat.write(ran, pytester.path / "01_x.ran")
        return pytester.runpytest_inprocess("-p", "no:cacheprovider", "01_x.ipynb")

    return check


def test_matching_checked_outputs_pass_and_unchecked_ones_are_not_compared(run_checks):
    committed = notebook(("# NBVAL_CHECK_OUTPUT\nprint(42)", "42\n"), ("print('now')", "then\n"))
    ran = notebook(("# NBVAL_CHECK_OUTPUT\nprint(42)", "42\n"), ("print('now')", "now\n"))
    run_checks(committed, ran).assert_outcomes(passed=2)


def test_a_checked_output_that_differs_fails_with_nbvals_diff(run_checks):
    committed = notebook(("# NBVAL_CHECK_OUTPUT\nprint(42)", "42\n"), ("x = 1", ""))
    ran = notebook(("# NBVAL_CHECK_OUTPUT\nprint(42)", "43\n"), ("x = 1", ""))
    result = run_checks(committed, ran)
    result.assert_outcomes(passed=1, failed=1)
    assert "Cell outputs differ" in result.stdout.str()


def test_a_cell_whose_run_raised_fails(run_checks):
    committed = notebook(("1 / 0", ""))
    ran = notebook(("1 / 0", ""))
    ran.cells[0].outputs = [new_output("error", ename="ZeroDivisionError", evalue="division by zero", traceback=[])]
    result = run_checks(committed, ran)
    result.assert_outcomes(failed=1)
    assert "Cell execution caused an exception" in result.stdout.str()
