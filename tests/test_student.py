"""The teacher's copy for students (``make student``): solutions removed, still runs, and
every exercise check then says the exercise is not done yet."""

from pathlib import Path

import nbformat
import pytest

from apbi_lite import book
from apbi_lite.exercises import Feedback, run_check

ROOT = Path(__file__).resolve().parents[1]
WITH_EXERCISES = [p for p in sorted((ROOT / "notebooks").glob("[0-9][0-9]_*.ipynb"))
                  if any("solution" in c.metadata.get("tags", []) for c in nbformat.read(p, as_version=4).cells)]


def _text(cell) -> str:
    return "".join(o.get("text", "") + "".join(o.get("data", {}).get("text/plain", "")) for o in cell.outputs)


@pytest.mark.parametrize("path", WITH_EXERCISES, ids=lambda p: p.name)
def test_student_copy_runs_and_reports_exercises_not_done(path, tmp_path):
    student = book.strip_solutions(nbformat.read(path, as_version=4))
    assert not any("solution" in c.metadata.get("tags", []) for c in student.cells)
    assert any("exercise" in c.metadata.get("tags", []) for c in student.cells), "exercise stubs must stay"
    book.execute(student, path.parent)
    checks = [c for c in student.cells if c.cell_type == "code" and "exercises.check" in c.source]
    assert checks, "no check cell"
    for cell in checks:
        assert "not done yet" in _text(cell), cell.source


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
