"""The book's cache of executed notebooks: what a rebuild re-executes, and what it keeps.

Tiny notebooks written into tmp_path; each appends its name to a runs file whenever its
kernel runs it, so a test counts executions. The package's source is a stand-in folder
(book_cache.PACKAGE), so a test can change it, and the book's scripts are stubs.
"""

import json
import os
import re
import subprocess
import sys
from pathlib import Path

import nbformat
import pytest
from nbformat.v4 import new_code_cell, new_markdown_cell, new_notebook

from apbi_lite import book, book_cache

pytestmark = pytest.mark.notebook
WIDGET_STATE = "application/vnd.jupyter.widget-state+json"


@pytest.fixture(autouse=True)
def package(tmp_path, monkeypatch):
    """A stand-in for the package's source, whose hash keys the cache."""
    package = tmp_path / "package"
    package.mkdir()
    (package / "module.py").write_text("x = 1\n")
    monkeypatch.setattr(book_cache, "PACKAGE", package)
    return package


@pytest.fixture
def js_modules(tmp_path):
    """Stubs of the scripts the book ships (their real copies are tested in test_book.py)."""
    root = tmp_path / "node_modules"
    for rel in ("@jupyter-widgets/html-manager/dist/embed-amd.js", "requirejs/require.js", "mathjax/es5/tex-svg.js"):
        (root / rel).parent.mkdir(parents=True, exist_ok=True)
        (root / rel).write_text("// stub\n")
    return root


def write(folder: Path, name: str, *code: str, prose: str = "A test notebook.") -> Path:
    """A notebook ``name`` whose first code cell records that it ran, in ``folder/../runs.txt``."""
    folder.mkdir(exist_ok=True)
    runs = folder.parent / "runs.txt"
    nb = new_notebook(cells=[new_markdown_cell(f"# {name}\n*{prose}*"),
                             new_code_cell(f"open({str(runs)!r}, 'a').write({name!r} + '\\n')"),
                             *map(new_code_cell, code)],
                      metadata={"kernelspec": {"name": "python3", "display_name": "Python 3", "language": "python"}})
    path = folder / f"{name}.ipynb"
    nbformat.write(nb, path)
    return path


def runs(tmp_path: Path) -> list[str]:
    """The notebooks executed since the last call, in the order they started."""
    path = tmp_path / "runs.txt"
    names = path.read_text().split() if path.exists() else []
    path.unlink(missing_ok=True)
    return names


def pages(out: Path) -> dict[str, str]:
    """The book's pages, with the random ids nbconvert gives each widget view replaced."""
    uuid = re.compile(r"[0-9a-f]{8}-[0-9a-f]{4}-[0-9a-f]{4}-[0-9a-f]{4}-[0-9a-f]{12}")
    return {p.name: uuid.sub("<uuid>", p.read_text()) for p in sorted(out.glob("*.html"))}


def test_a_rebuild_with_nothing_changed_executes_nothing_and_writes_the_same_pages(tmp_path, js_modules):
    folder, out = tmp_path / "nb", tmp_path / "build" / "book"
    write(folder, "01_one", "print(6 * 7)", "")  # an empty code cell: nbclient skips it, the cache must take it
    write(folder, "02_two", "import ipywidgets\nipywidgets.IntSlider(value=3)")
    book.build_book(folder, out, js_modules)
    assert sorted(runs(tmp_path)) == ["01_one", "02_two"]
    first = pages(out)
    assert "42" in first["01_one.html"] and WIDGET_STATE in first["02_two.html"]

    book.build_book(folder, out, js_modules)
    assert runs(tmp_path) == []
    assert pages(out) == first


def test_changing_one_notebook_re_executes_only_that_one(tmp_path, js_modules):
    folder, out = tmp_path / "nb", tmp_path / "build" / "book"
    write(folder, "01_one", "print('first')")
    write(folder, "02_two", "print('second')")
    book.build_book(folder, out, js_modules)
    runs(tmp_path)

    write(folder, "02_two", "print('changed')")
    book.build_book(folder, out, js_modules)
    assert runs(tmp_path) == ["02_two"]
    assert "changed" in (out / "02_two.html").read_text()

    write(folder, "01_one", "print('first')", prose="Prose edited, code unchanged.")
    book.build_book(folder, out, js_modules)
    assert runs(tmp_path) == []
    assert "Prose edited" in (out / "01_one.html").read_text() and "first" in (out / "01_one.html").read_text()


def test_changing_the_package_source_re_executes_every_notebook(tmp_path, js_modules, package):
    folder, out = tmp_path / "nb", tmp_path / "build" / "book"
    write(folder, "01_one")
    write(folder, "02_two")
    book.build_book(folder, out, js_modules)
    runs(tmp_path)

    (package / "__pycache__").mkdir()
    (package / "__pycache__" / "module.cpython-311.pyc").write_bytes(b"compiled")
    book.build_book(folder, out, js_modules)
    assert runs(tmp_path) == []

    (package / "data").mkdir()
    (package / "data" / "table.csv").write_text("a,b\n")
    book.build_book(folder, out, js_modules)
    assert sorted(runs(tmp_path)) == ["01_one", "02_two"]
    stores = [p.name for p in (tmp_path / "build" / ".jupyter-cache").iterdir()]
    assert stores == [book_cache.store_key()], "the previous source's store should be removed"


def test_other_releases_re_execute_every_notebook(tmp_path, js_modules, monkeypatch):
    folder, out = tmp_path / "nb", tmp_path / "build" / "book"
    write(folder, "01_one")
    book.build_book(folder, out, js_modules)
    runs(tmp_path)
    monkeypatch.setattr(book_cache, "environment_key", lambda: "another-lock")
    book.build_book(folder, out, js_modules)
    assert runs(tmp_path) == ["01_one"]


def test_the_environment_key_follows_the_installed_releases(monkeypatch):
    key = book_cache.environment_key()
    assert key == book_cache.environment_key()
    real = book_cache.importlib.metadata.distributions
    monkeypatch.setattr(book_cache.importlib.metadata, "distributions", lambda: list(real())[1:])
    assert book_cache.environment_key() != key


def test_the_source_key_covers_every_file_but_compiled_ones(tmp_path, package):
    key = book_cache.source_key(package)
    (package / "__pycache__").mkdir()
    (package / "__pycache__" / "module.cpython-311.pyc").write_bytes(b"compiled")
    assert book_cache.source_key(package) == key
    (package / "module.py").write_text("x = 2\n")
    changed = book_cache.source_key(package)
    assert changed != key
    (package / "module.py").rename(package / "renamed.py")
    assert book_cache.source_key(package) not in (key, changed)


def test_a_failing_notebook_fails_the_build_keeps_the_previous_book_and_is_never_served_from_the_cache(
        tmp_path, js_modules):
    folder, out = tmp_path / "nb", tmp_path / "build" / "book"
    write(folder, "01_good")
    write(folder, "02_bad", "x = 1")
    book.build_book(folder, out, js_modules)
    runs(tmp_path)
    previous = pages(out)

    write(folder, "02_bad", "raise ValueError('deliberate')")
    for _ in range(2):  # the failure is not cached: the second build runs the notebook again
        with pytest.raises(book_cache.NotebookFailed, match=r"^02_bad.ipynb: cell 3: ValueError: deliberate$"):
            book.build_book(folder, out, js_modules)
        assert runs(tmp_path) == ["02_bad"]
        assert pages(out) == previous, "a failed build must leave the previous book as it was"
        assert sorted(p.name for p in out.parent.iterdir()) == [".jupyter-cache", "book"], "no partial book left"

    write(folder, "02_bad", "x = 2")
    book.build_book(folder, out, js_modules)
    assert runs(tmp_path) == ["02_bad"]


def test_a_failing_notebook_leaves_no_book_and_exits_with_one_line(tmp_path):
    folder, out = tmp_path / "nb", tmp_path / "build" / "book"
    write(folder, "01_good")
    write(folder, "02_bad", "1 / 0")
    done = subprocess.run([sys.executable, "-m", "apbi_lite.book", "build", str(folder), str(out)],
                          check=False, capture_output=True, text=True)
    assert done.returncode == 1
    assert done.stderr == "book: 02_bad.ipynb: cell 3: ZeroDivisionError: division by zero\n"
    assert "01_good.ipynb  executed" in done.stdout and "02_bad.ipynb  FAILED" in done.stdout
    assert [p.name for p in out.parent.iterdir()] == [".jupyter-cache"]


def test_kernels_listen_on_private_unix_sockets_so_no_other_process_can_take_their_ports(tmp_path):
    # Over TCP, jupyter_client lets each chosen port go before the kernel binds it; in CI a
    # parallel kernel took one first and the book failed ("Address already in use").
    nb = new_notebook(cells=[new_code_cell("from ipykernel import get_connection_info\nprint(get_connection_info())")])
    printed = book.execute(nb, tmp_path).cells[0].outputs[0]["text"]
    info = json.loads(printed)
    assert info["transport"] == "ipc"
    assert Path(info["ip"]).parent.name.startswith("apbi-kernel-")
    assert not Path(info["ip"]).parent.exists(), "the sockets' folder goes with the kernel"


def test_a_kernel_that_cannot_start_fails_in_one_line_and_its_own_errors_stay_out_of_the_terminal(tmp_path, capfd):
    nb = new_notebook(cells=[new_code_cell("x = 1")])
    with pytest.raises(book_cache.NotebookFailed,
                       match=r"^the kernel did not start: ModuleNotFoundError: No module named 'encodings'$"):
        book.execute(nb, tmp_path, env={"PYTHONHOME": str(tmp_path / "nowhere")})  # its Python cannot start
    assert capfd.readouterr().err == ""


def test_widget_state_survives_the_cache(tmp_path, js_modules):
    folder, out = tmp_path / "nb", tmp_path / "build" / "book"
    write(folder, "01_slider", "import ipywidgets\nipywidgets.IntSlider(value=3, description='n')")
    book.build_book(folder, out, js_modules)
    book.build_book(folder, out, js_modules)
    assert runs(tmp_path) == ["01_slider"]
    page = (out / "01_slider.html").read_text()
    assert WIDGET_STATE in page and '"description": "n"' in page


@pytest.mark.skipif((os.cpu_count() or 1) < 2, reason="one core: the notebooks run one at a time")
def test_stale_notebooks_run_at_the_same_time(tmp_path, js_modules):
    folder, times = tmp_path / "nb", tmp_path / "times.txt"
    for name in ("01_one", "02_two"):
        write(folder, name, f"import time\nstart = time.time(); time.sleep(3)\n"
                            f"open({str(times)!r}, 'a').write(f'{{start}} {{time.time()}}\\n')")
    book.build_book(folder, tmp_path / "build" / "book", js_modules)
    (start1, end1), (start2, end2) = [map(float, line.split()) for line in times.read_text().splitlines()]
    assert max(start1, start2) < min(end1, end2), "the two notebooks did not overlap"
