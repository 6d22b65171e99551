"""The teacher's copy for students (``make student``): solutions removed, the exercise stubs
and their checks kept. That the copy still runs top to bottom, with every check then saying
the exercise is not done yet, is tested where a student runs it: in JupyterLab
(tests/test_lab.py), which is why no solution may hold an explorer."""

import copy
from pathlib import Path

import nbformat
import pytest

from apbi_lite import book
from apbi_lite.exercises import Feedback, run_check
from apbi_lite.widgets import WIDGET_VIEW

ROOT = Path(__file__).resolve().parents[1]
PATHS = book.notebook_paths(ROOT / "notebooks")
WITH_EXERCISES = [p for p in PATHS
                  if any("solution" in c.metadata.get("tags", []) for c in nbformat.read(p, as_version=4).cells)]


def _is_solution(cell) -> bool:
    return "solution" in cell.metadata.get("tags", [])


@pytest.mark.parametrize("path", WITH_EXERCISES, ids=lambda p: p.name)
def test_the_student_copy_keeps_every_cell_but_the_solutions_and_no_output(path):
    full = nbformat.read(path, as_version=4)
    student = book.strip_solutions(copy.deepcopy(full))
    assert [c.id for c in student.cells] == [c.id for c in full.cells if not _is_solution(c)]
    assert any("exercise" in c.metadata.get("tags", []) for c in student.cells), "exercise stubs must stay"
    assert any(c.cell_type == "code" and "exercises.check" in c.source for c in student.cells), "no check cell"
    assert all(c.outputs == [] and c.execution_count is None for c in student.cells if c.cell_type == "code")
    assert "widgets" not in student.metadata


@pytest.mark.parametrize("path", PATHS, ids=lambda p: p.name)
def test_no_solution_shows_a_widget(path):
    """The live-kernel test runs the student's copies: a widget in a solution would go unmoved."""
    for cell in nbformat.read(path, as_version=4).cells:
        if _is_solution(cell):
            assert not any(WIDGET_VIEW in o.get("data", {}) for o in cell.outputs), cell.source[:80]
            assert "Explorer" not in cell.source and "explorer(" not in cell.source, cell.source[:80]


def test_the_full_notebooks_have_exercises():
    assert len(WITH_EXERCISES) >= 1


def test_feedback_says_what_happened():
    def stub():
        raise NotImplementedError

    assert str(run_check("belief", lambda: stub())).startswith("belief: not done yet")
    assert (str(run_check("belief", lambda: ["the mean is 40, not 39.5"]))
            == "belief: not quite\n  - the mean is 40, not 39.5")
    assert str(run_check("belief", lambda: [], "well done")) == "belief: correct\n  - well done"
    failing = run_check("belief", lambda: 1 / 0)
    assert failing.done and not failing.passed and "ZeroDivisionError" in str(failing)
    assert isinstance(failing, Feedback)
