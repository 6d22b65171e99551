"""The static book, built from the notebooks and read in a real browser with no network.

The ``browser`` fixture (tests/conftest.py) needs Debian's chromium: without it these
tests skip outside CI, saying so, and fail in CI.
"""

import asyncio
import html
import os
import re
import shutil
import socket
import stat
import subprocess
import tempfile
import time
import urllib.error
import urllib.request
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path
from queue import Empty
from urllib.parse import unquote, urlparse

import nbformat
import pytest

from apbi_lite import book
from tests.conftest import free_port, open_offline, wait_for_server

ROOT = Path(__file__).resolve().parents[1]


def open_page(browser, path: Path):
    """A page opened offline (tests/conftest.py), once its widget renderer, which starts
    after the load, has run; the page and what went wrong."""
    return open_offline(browser, path, settle_ms=1000)


def test_the_book_has_a_contents_page_listing_every_notebook(built_book):
    index = (built_book / "index.html").read_text()
    for path in book.notebook_paths(ROOT / "notebooks"):
        chapter = book.Chapter.of(path, nbformat.read(path, as_version=4))
        assert f'href="{chapter.href}"' in index and (built_book / chapter.href).exists()
        assert chapter.summary and html.escape(chapter.summary) in index, f"{path.name} has no one-line summary"


def test_every_page_loads_offline_with_no_errors(book_pages):
    assert len(book_pages) == len(book.notebook_paths(ROOT / "notebooks")) + 2  # the contents and the guide
    for name, opened in book_pages.items():
        assert opened.problems == (), f"{name}: {opened.problems}"


def test_every_notebook_page_shows_its_figures_math_and_widgets(built_book, book_pages):
    for name, opened in book_pages.items():
        if name in ("index.html", book.GUIDE_HREF):
            continue
        assert opened.images and all(opened.images), f"{name}: figures not shown ({opened.images})"
        text = (built_book / name).read_text()
        if "application/vnd.jupyter.widget-state+json" in text:
            assert opened.widgets > 0, f"{name}: widgets not rendered"
        assert "$" not in opened.prose, f"{name}: math left as raw TeX"
        if "$" in text:
            assert opened.typeset > 0, f"{name}: no typeset math"


def test_every_link_in_the_book_resolves(book_pages):
    for name, opened in book_pages.items():
        for href in opened.hrefs:
            url = urlparse(href)
            if url.scheme == "file":
                assert Path(unquote(url.path)).exists(), f"{name}: broken link {href}"


@pytest.mark.notebook
def test_a_failing_notebook_fails_the_build_and_leaves_no_book(tmp_path):
    folder = tmp_path / "nb"
    folder.mkdir()
    nb = nbformat.v4.new_notebook(cells=[nbformat.v4.new_markdown_cell("# 01 · Broken\n*fails*"),
                                         nbformat.v4.new_code_cell("raise ValueError('deliberate')")])
    nbformat.write(nb, folder / "01_broken.ipynb")
    with pytest.raises(book.NotebookFailed, match="deliberate"):
        book.build_book(folder, tmp_path / "out")
    assert not (tmp_path / "out").exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == [".jupyter-cache", "nb"]  # no partial book


def test_a_page_opened_offline_has_every_request_off_the_machine_refused_and_named(browser, tmp_path):
    page_file = tmp_path / "page.html"
    page_file.write_text('<img src="https://example.invalid/a.png"><script src="http://127.0.0.1:9/b.js"></script>'
                         '<img src="missing.png"><p>text</p>')
    page, problems = open_offline(browser, page_file)
    page.context.close()
    assert "network: https://example.invalid/a.png" in problems
    assert "network: http://127.0.0.1:9/b.js" in problems  # a book is read from files: this machine's servers too
    assert any(p.startswith("missing file:") and p.endswith("missing.png") for p in problems)


def test_the_shell_channel_is_polled_in_short_slices_until_the_timeout(monkeypatch):
    """A reply one poll missed is read by the next poll, not when the cell's timeout ends."""
    monkeypatch.setattr(book, "SHELL_POLL_S", 0.05)

    class Channel:
        def __init__(self, misses: int):
            self.misses, self.polls = misses, []

        async def get_msg(self, timeout=None):
            self.polls.append(timeout)
            if len(self.polls) <= self.misses:
                await asyncio.sleep(min(timeout, 0.05))  # a poll that saw nothing
                raise Empty
            return {"msg_type": "execute_reply"}

    def run(coroutine):  # in a thread of its own: the browser's event loop may be running in this one
        with ThreadPoolExecutor(1) as pool:
            return pool.submit(asyncio.run, coroutine).result()

    late = Channel(misses=2)
    book.poll_in_slices(late)
    assert run(late.get_msg(timeout=300)) == {"msg_type": "execute_reply"}
    assert len(late.polls) == 3 and all(t <= 0.05 for t in late.polls)

    silent = Channel(misses=1000)
    book.poll_in_slices(silent)
    start = time.monotonic()
    with pytest.raises(Empty):
        run(silent.get_msg(timeout=0.3))
    assert 0.3 <= time.monotonic() - start < 1


def test_every_page_links_to_its_notebook_shipped_beside_it(built_book):
    for path in book.notebook_paths(ROOT / "notebooks"):
        chapter = book.Chapter.of(path, nbformat.read(path, as_version=4))
        links = re.findall(rf'<a [^>]*href="{re.escape(path.name)}"[^>]*>', (built_book / chapter.href).read_text())
        assert len(links) == 2 and all("download" in a for a in links), f"{chapter.href}: no link to {path.name}"
        assert (built_book / path.name).read_bytes() == path.read_bytes()


def test_the_contents_page_links_to_the_teachers_guide(built_book):
    assert f'href="{book.GUIDE_HREF}"' in (built_book / "index.html").read_text()
    assert "Learning objectives" in (built_book / book.GUIDE_HREF).read_text()


def test_the_built_book_is_readable_by_everyone(built_book):
    """Folders 0755, files 0644: the temporary folder the book is assembled in is 0700."""
    for path in [built_book, *built_book.rglob("*")]:
        mode = stat.S_IMODE(path.stat().st_mode)
        assert mode == (0o755 if path.is_dir() else 0o644), f"{path.relative_to(built_book.parent)}: {oct(mode)}"


def _served_by_nobody(root: Path, names: list[str]) -> list[int]:
    """HTTP status of each file of ``root`` served by Python's web server running as ``nobody``."""
    port = free_port()
    server = subprocess.Popen(["runuser", "-u", "nobody", "--", "/usr/bin/python3", "-m", "http.server", str(port),
                               "--bind", "127.0.0.1", "--directory", str(root)],
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
    try:
        wait_for_server(lambda: socket.create_connection(("127.0.0.1", port), timeout=0.1).close(), server,
                        timeout_s=10, what="the web server")
        statuses = []
        for name in names:
            try:
                with urllib.request.urlopen(f"http://127.0.0.1:{port}/{name}", timeout=5) as reply:
                    statuses.append(reply.status)
            except urllib.error.HTTPError as error:
                statuses.append(error.code)
        return statuses
    finally:
        os.killpg(server.pid, 9)
        server.wait()


def test_a_web_server_running_as_another_user_serves_the_book():
    """What the book's modes are for, literally: a web server running as ``nobody`` reads a
    tree assembled as the book is (mkdtemp, files written under umask 077) once
    make_readable has run, and not before."""
    if os.geteuid() != 0 or not shutil.which("runuser") or not os.path.exists("/usr/bin/python3"):
        if os.environ.get("CI"):
            pytest.fail("CI runs as root with runuser and /usr/bin/python3: this test must run there")
        pytest.skip("needs root, runuser and /usr/bin/python3 to serve files as another user")
    root = Path(tempfile.mkdtemp(prefix="apbi-book-"))
    old = os.umask(0o077)
    try:
        (root / "static").mkdir()
        (root / "index.html").write_text("<p>contents</p>")
        (root / "static" / "script.js").write_text("1;")
        names = ["index.html", "static/script.js"]
        assert all(code >= 400 for code in _served_by_nobody(root, names))
        book.make_readable(root)
        assert _served_by_nobody(root, names) == [200, 200]
    finally:
        os.umask(old)
        shutil.rmtree(root)
